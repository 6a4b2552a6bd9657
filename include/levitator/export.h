/* LEV_API marks a function of the public API (include/levitator/): only these
 * are exported by liblevitator.so (docs/design.md, "Layers and interfaces").
 * Everything else the objects define stays inside the library. */
#ifndef LEV_EXPORT_H
#define LEV_EXPORT_H

#if defined(__GNUC__)
#define LEV_API __attribute__((visibility("default")))
#else
#define LEV_API
#endif

#endif
