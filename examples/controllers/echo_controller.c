/* The smallest external controller (input.type external), for the round-trip
 * benchmark and the tests: skips the handshake line, then answers every
 * sample "t y setpoint v_prev" with a constant voltage (argv[1], default the
 * paper's hover voltage 3.2075 V).  Optional argv[2] = N: exit with status 3
 * after N samples (a dying controller); argv[2] = "garbage" answers "oops"
 * at the 10th sample; argv[2] = "silent" stops answering at the 10th. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int main(int argc, char **argv)
{
    const char *v = argc > 1 ? argv[1] : "3.2075293808551160";
    const char *mode = argc > 2 ? argv[2] : "";
    long die_after = atol(mode);
    char line[4096];
    if (!fgets(line, sizeof line, stdin))
        return 1;
    for (long n = 0; fgets(line, sizeof line, stdin); n++) {
        if (die_after > 0 && n >= die_after)
            return 3;
        if (n == 10 && !strcmp(mode, "garbage")) {
            fputs("oops\n", stdout);
            fflush(stdout);
            continue;
        }
        if (n == 10 && !strcmp(mode, "silent"))
            for (;;)
                pause();
        fputs(v, stdout);
        fputc('\n', stdout);
        fflush(stdout);
    }
    return 0;
}
