/* levitator — scene loading (YAML) and `--set` overrides.  Prefix: levs_ */
#ifndef LEVITATOR_SCENE_H
#define LEVITATOR_SCENE_H

#include "levitator/export.h"
#include "levitator/model.h"

#include <stdbool.h>
#include <stdio.h>

/* Load a scene file into *out (filled with lev_model_default() first, then the
 * preset named by the file's `preset` key, then the file's keys, then each
 * override "a.b=value" in order; the value is a YAML scalar or flow sequence).
 * Validates every value and resolves `hover` and input.file.
 *
 * On error returns -1, leaves *out freed (nothing to release) and writes one
 * message to err, of the form
 *     FILE:LINE: KEY: what is wrong           (keys from the file)
 *     --set KEY: what is wrong                (overrides)
 * Returns 0 on success; the caller releases *out with lev_model_free(). */
LEV_API int levs_scene_load(const char *path, const char *const *overrides, int n_overrides,
                            LevModel *out, char *err, size_t err_size);

/* Same, from a YAML text in memory; `name` stands for the file in messages and
 * relative paths (input.file) resolve against the current directory. */
LEV_API int levs_scene_load_string(const char *name, const char *yaml_text,
                                   const char *const *overrides, int n_overrides,
                                   LevModel *out, char *err, size_t err_size);

/* Print every scene key, one a line: "name  what it takes" (kind, range or
 * choices), in the order of the key table. */
LEV_API void levs_keys_print(FILE *f);

/* True for the keys of the physical parameters (motor.*, fan.*, sphere.*,
 * tube.*, gravity numbers): those `design.KEY` and `plant.KEY` take, which
 * set the controllers' design model or the plant alone (docs/design.md,
 * "Design model and plant"). */
LEV_API bool levs_key_is_param(const char *key);
/* The value of the numeric scene key `key` ("fan.thrust_coeff") in a loaded
 * model: 0 with *value set, -1 when key is not a numeric key of the table
 * (a choice, a list, a path, or unknown). */
LEV_API int levs_key_number(const LevModel *m, const char *key, double *value);

#endif
