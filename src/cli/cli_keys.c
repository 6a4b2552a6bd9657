/* levitator keys: every scene key with its unit, default and what it takes
 * (the key table, src/scene/scene_keys.c). */
#include "cli/cli.h"
#include "levitator/scene.h"

#include <string.h>

int lev_cli_keys(int argc, char **argv)
{
    for (int k = 1; k < argc; k++) {
        if (!strcmp(argv[k], "--help") || !strcmp(argv[k], "-h")) {
            lev_cli_usage(stdout, "keys");
            return LEV_EXIT_OK;
        }
        fprintf(stderr, "levitator: keys: unexpected argument '%s'\n", argv[k]);
        lev_cli_usage(stderr, "keys");
        return LEV_EXIT_USAGE;
    }
    levs_keys_print(stdout);
    return fflush(stdout) == 0 ? LEV_EXIT_OK : LEV_EXIT_RUNTIME;
}
