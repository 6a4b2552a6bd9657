/* Scene loading shared by the subcommands that take a SCENE argument. */
#include "cli.h"
#include "levitator/scene.h"

int lev_cli_load_scene(const char *path, const char *const *sets, int n_sets, LevModel *m,
                       char *err, size_t err_size)
{
    return levs_scene_load(path, sets, n_sets, m, err, err_size);
}
