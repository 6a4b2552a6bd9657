/* The entry table of levitator-pack.so (pack_module.h). Linked into the
 * module only; its version script exports levp_module and nothing else. */
#include "pack/pack_module.h"
#include "levitator/version.h"

const LevpModule *levp_module(void)
{
    static const LevpModule m = {
        .abi = LEVP_MODULE_ABI,
        .version = LEV_VERSION,
        .layout = LEVP_MODULE_LAYOUT,
        .write_fmu = levp_write_fmu,
    };
    return &m;
}
