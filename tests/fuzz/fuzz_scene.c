/* levitator — libFuzzer target for the scene loader and the --set parser.
 * Build and run: make fuzz FUZZ_SECONDS=60 (clang, ASan + UBSan).
 * The input format is in fuzz_input.h. A load may succeed or fail with a
 * message; anything else (a crash, a sanitizer report, a failure without a
 * message, a hang) is a bug. Inputs that found one are kept in
 * tests/fuzz/regress/ and loaded by tests/scene/test_fuzz_regress.c. */
#include "fuzz_input.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    /* input.file: /dev/stdin must not wait for a terminal */
    int fd = open("/dev/null", O_RDONLY);
    if (fd >= 0) {
        dup2(fd, 0);
        close(fd);
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[1024];
    int rc = lev_fuzz_load(data, size, err, sizeof err);
    if (rc == -1 && err[0] == '\0') {
        fprintf(stderr, "fuzz_scene: a failed load without a message\n");
        abort();
    }
    return 0;
}
