/* The entry table of levitator-render.so (render_module.h), generated from
 * the list of render_api.def. Linked into the module only: its version
 * script exports levr_module and nothing else, so the module's own copies of
 * the core code it uses stay private to it. */
#include "render/render_module.h"
#include "levitator/version.h"

const LevrModule *levr_module(void)
{
    static const LevrModule m = {
        .abi = LEVR_MODULE_ABI,
        .version = LEV_VERSION,
        .layout = LEVR_MODULE_LAYOUT,
        .api = ""
#define LEVR_FN LEVR_API_TEXT_FN
#define LEVR_FREE LEVR_API_TEXT_FREE
#include "render/render_api.def"
#undef LEVR_FN
#undef LEVR_FREE
        ,
#define LEVR_FN(ret, name, params, args, gate, fail) .name = name,
#define LEVR_FREE(name, params, obj) .name = name,
#include "render/render_api.def"
#undef LEVR_FN
#undef LEVR_FREE
    };
    return &m;
}
