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
    if (lev_fuzz_batch(data, size) == -2) {
        fprintf(stderr, "fuzz_batch: refused without a message\n");
        abort();
    }
    return 0;
}
