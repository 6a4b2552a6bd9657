/* levitator — libFuzzer target for the batch layer's readers: the sweep-file
 * parser and the summary / sweep.json readers of --collect and report (the
 * input format is in fuzz_batch.h: a selector byte, then the text).
 * Build and run: make fuzz-batch FUZZ_SECONDS=600.  Inputs that found a bug
 * are kept in tests/fuzz/regress_batch/ (tests/batch/test_fuzz_batch_regress.c
 * feeds each through the same function). */
#include "fuzz_batch.h"

#include <fcntl.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
#ifdef LEV_FUZZ_SELECT
    /* one reader only (fuzz_batch_json: the summary/sweep.json readers, which
     * run thousands of times faster than a sweep load): its selector first */
    uint8_t *b = malloc(size + 1);
    if (!b)
        return 0;
    b[0] = LEV_FUZZ_SELECT;
    memcpy(b + 1, data, size);
    int rc = lev_fuzz_batch(b, size + 1);
    free(b);
    if (rc == -2) {
        fprintf(stderr, "fuzz_batch: refused without a message\n");
        abort();
    }
    return 0;
#endif
    if (lev_fuzz_batch(data, size) == -2) {
        fprintf(stderr, "fuzz_batch: refused without a message\n");
        abort();
    }
    return 0;
}
