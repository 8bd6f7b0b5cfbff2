/* libFuzzer target: the .npy reader (src/io/npy.c, wr_npy_info/wr_npy_read).
 * The input is written to a scratch file and read back.  Properties checked
 * besides memory safety: every failure has a detail message and one of the
 * documented statuses; a shape info accepts fits in the file (its byte
 * count neither overflows nor exceeds the input); info and read agree on
 * dtype and shape; an accepted array written again with wr_npy_write reads
 * back bit-identically. */
#include "fuzz_common.h"
#include "wrinkle.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_failure(wr_status s)
{
    if (s != WR_EFORMAT && s != WR_EIO && s != WR_EINVAL && s != WR_ENOMEM)
        abort();
    if (wr_last_error()[0] == '\0')
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_scratch(".npy");
    if (fuzz_write_file(path, data, size) != 0)
        return 0;
    wr_dtype t;
    int nd;
    size_t sh[2];
    wr_status s = wr_npy_info(path, &t, &nd, sh);
    if (s != WR_OK) {
        check_failure(s);
        return 0;
    }
    if ((nd != 1 && nd != 2) || (t != WR_DTYPE_FLOAT64 && t != WR_DTYPE_COMPLEX128))
        abort();
    /* wr_npy_info refuses a shape whose data the file cannot hold, so the
     * buffer sized by it is at most the input's size: no guard here. */
    size_t width = t == WR_DTYPE_COMPLEX128 ? 2 : 1;
    if (sh[1] != 0 && sh[0] > SIZE_MAX / 16 / sh[1])
        abort(); /* a byte count that overflows was accepted */
    size_t count = sh[0] * sh[1] * width;
    if (count > size / sizeof(double))
        abort(); /* declared more data than the file holds, and accepted */
    double *buf = malloc(count ? count * sizeof *buf : 1);
    if (!buf)
        return 0;
    int nd2;
    size_t sh2[2];
    s = wr_npy_read(path, t, &nd2, sh2, buf, count);
    if (s != WR_OK) {
        check_failure(s);
    } else {
        if (nd2 != nd || sh2[0] != sh[0] || sh2[1] != sh[1])
            abort();
        const char *out = fuzz_scratch(".out.npy");
        if (wr_npy_write(out, t, nd, sh, buf) == WR_OK) {
            double *back = malloc(count ? count * sizeof *back : 1);
            if (!back)
                abort();
            if (wr_npy_read(out, t, NULL, NULL, back, count) != WR_OK ||
                (count && memcmp(back, buf, count * sizeof *buf) != 0))
                abort();
            free(back);
            remove(out);
        }
    }
    free(buf);
    return 0;
}
