/* Scene loading shared by the subcommands that take a SCENE argument. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

int lev_cli_load_scene(const char *path, const char *const *sets, int n_sets, LevModel *m,
                       char *err, size_t err_size)
{
    /* Until the scene loader (levs_scene_load) lands: the file must exist, the
     * model is the `paper` preset with its defaults. */
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, err_size, "%s: cannot open the scene", path);
        return -1;
    }
    fclose(f);
    if (n_sets > 0) {
        snprintf(err, err_size, "--set %s: overrides need the scene loader", sets[0]);
        return -1;
    }
    lev_model_default(m);
    snprintf(m->source, sizeof m->source, "%s", path);
    return 0;
}
