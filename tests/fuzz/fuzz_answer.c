/* levitator — libFuzzer target for the external controller's answer parser
 * (levc_parse_answer, src/control/control_external.c): the bytes a
 * controller writes on its stdout, split into lines at '\n' as the reader
 * does, each line parsed as one answer.
 * Build and run: make fuzz-answer FUZZ_SECONDS=600 (clang, ASan + UBSan).
 * Invariants: a line is accepted only when it holds one finite number with
 * blanks around it and no NUL byte, and then the value is the one strtod
 * reads from the trimmed text (computed here independently).  Anything else
 * (a crash, a sanitizer report, an accepted NUL, a non-finite value, another
 * value) aborts.  Inputs that found a bug go to tests/fuzz/regress_answer/
 * (tests/control/test_answer.c parses each). */
#include "control/control_law.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The independent reading: trim [ \t] in front and [ \t\r] behind, then the
 * whole rest must be one strtod number. */
static int reference(const char *line, size_t n, double *v)
{
    if (memchr(line, '\0', n) || n >= 4096)
        return -1;
    size_t a = 0, z = n;
    while (a < z && (line[a] == ' ' || line[a] == '\t'))
        a++;
    while (z > a && (line[z - 1] == ' ' || line[z - 1] == '\t' || line[z - 1] == '\r'))
        z--;
    if (a == z)
        return -1;
    char buf[4096];
    memcpy(buf, line + a, z - a);
    buf[z - a] = '\0';
    char *end;
    double x = strtod(buf, &end);
    if (*end != '\0' || !isfinite(x))
        return -1;
    *v = x;
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *p = (const char *)data, *stop = p + size;
    while (p < stop) {
        const char *nl = memchr(p, '\n', (size_t)(stop - p));
        size_t n = nl ? (size_t)(nl - p) : (size_t)(stop - p);
        double v = 12345.0, r = -1.0;
        int rc = levc_parse_answer(p, n, &v);
        int rr = reference(p, n, &r);
        if (rc == 0 && (!isfinite(v) || memchr(p, '\0', n))) {
            fprintf(stderr, "fuzz_answer: accepted a NUL or a non-finite value\n");
            abort();
        }
        /* ERANGE: strtod's underflow (1e-400) is refused by the parser, not here */
        if (rc == 0 && (rr != 0 || memcmp(&v, &r, sizeof v) != 0)) {
            fprintf(stderr, "fuzz_answer: accepted %.17g, the reference reads %s %.17g\n", v,
                    rr ? "nothing" : "", r);
            abort();
        }
        if (rc != 0 && rr == 0 && fabs(r) > 1e-300) {
            fprintf(stderr, "fuzz_answer: refused a line the reference reads as %.17g\n", r);
            abort();
        }
        p += n + (nl ? 1 : 0);
    }
    return 0;
}
