/* libFuzzer target: the strict number and list parsers of the `wrinkle`
 * tool (cli/cli_util.c).  First byte selects the parser, the rest is the
 * argument string.  Properties checked besides memory safety: an accepted
 * number is finite (or +inf where allowed), an accepted integer lies in
 * [min, max], an accepted list has one finite entry per comma + 1. */
#include <math.h>

#include "cli.h"
#include "fuzz_common.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_quiet();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    char *s = fuzz_cstring(data + 1, size - 1);
    double x;
    long v;
    switch (data[0] % 4) {
    case 0:
        if (cli_parse_double("--x", s, &x) == 0 && !isfinite(x))
            abort();
        break;
    case 1:
        if (cli_parse_double_inf("--x", s, &x) == 0 &&
            (isnan(x) || x == -INFINITY))
            abort();
        break;
    case 2: {
        long lo = (long)(data[0] >> 2) - 32, hi = lo + 1000;
        if (cli_parse_long("--n", s, lo, hi, &v) == 0 && (v < lo || v > hi))
            abort();
        break;
    }
    default: {
        double *list = NULL;
        size_t n = 0, commas = 0;
        for (const char *c = s; *c; c++)
            commas += *c == ',';
        if (cli_parse_list("--r", s, &list, &n) == 0) {
            if (n != commas + 1)
                abort();
            for (size_t i = 0; i < n; i++)
                if (!isfinite(list[i]))
                    abort();
            free(list);
        }
        break;
    }
    }
    free(s);
    return 0;
}
