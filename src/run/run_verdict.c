/* Exit statuses and verdicts (run_verdict.h). */
#include "run/run_verdict.h"

#include <string.h>

static const char *const NAMES[LEV_N_VERDICTS] = {LEV_VERDICT_NAMES};

LevVerdict lev_verdict_of_exit(int exit)
{
    return exit == LEV_EXIT_OK ? LEV_VERDICT_PASS
         : exit == LEV_EXIT_EXPECT ? LEV_VERDICT_FAIL : LEV_VERDICT_ERROR;
}

const char *lev_verdict_name(LevVerdict v)
{
    return v >= 0 && v < LEV_N_VERDICTS ? NAMES[v] : NAMES[LEV_VERDICT_ERROR];
}

int lev_verdict_parse(const char *name)
{
    for (int v = 0; name && v < LEV_N_VERDICTS; v++)
        if (!strcmp(name, NAMES[v]))
            return v;
    return -1;
}
