/* Seed mixing for the run's random streams (see levitator/model.h). */
#include "levitator/model.h"

unsigned long lev_seed32(uint64_t seed, uint64_t stream)
{
    /* splitmix64 (Steele, Lea, Flood 2014) of seed and stream, folded to 32
     * bits: GSL's mt19937 keeps 32 bits of its seed and maps 0 to 4357 */
    uint64_t z = seed + 0x9e3779b97f4a7c15ull * (stream + 1);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    unsigned long s32 = (unsigned long)((z ^ (z >> 32)) & 0xffffffffu);
    return s32 ? s32 : 1;
}
