/* Shared helpers of the libFuzzer targets in tests/fuzz/: silence the tool's
 * stderr messages (libFuzzer and the sanitizers keep their own output) and
 * give each process a private scratch file on a RAM disk if there is one. */
#ifndef WRINKLE_FUZZ_COMMON_H
#define WRINKLE_FUZZ_COMMON_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static inline void fuzz_quiet(void)
{
    /* libFuzzer keeps a copy of the original stream; this only mutes the
     * code under test (cli_error writes "wrinkle: ..." lines). */
    FILE *null = fopen("/dev/null", "w");
    if (null)
        stderr = null;
}

/* Path of a per-process scratch file with the given suffix. */
static inline const char *fuzz_scratch(const char *suffix)
{
    static char path[256];
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(path, sizeof path, "%s/wrinkle-fuzz-%ld%s", dir, (long)getpid(),
             suffix);
    return path;
}

/* Write the fuzz input to path; returns 0 on success. */
static inline int fuzz_write_file(const char *path, const uint8_t *data,
                                  size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    size_t w = size ? fwrite(data, 1, size, f) : 0;
    return (fclose(f) == 0 && w == size) ? 0 : -1;
}

/* NUL-terminated copy of the input (malloc'd; caller frees). */
static inline char *fuzz_cstring(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1);
    if (!s)
        abort();
    memcpy(s, data, size);
    s[size] = '\0';
    return s;
}

#endif
