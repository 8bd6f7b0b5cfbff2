/* libFuzzer target: the PGM reader (src/io/image.c, wr_pgm_decode from
 * memory, wr_pgm_read from a file).  Properties checked besides memory
 * safety: failures carry a message and a documented status; an accepted
 * header (decoded without data) declares no more pixels than the input has
 * bytes; decode and read agree; an accepted image lies in [0, 1] and,
 * written again with its maxval by wr_pgm_write, decodes back
 * bit-identically. */
#include <math.h>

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
    wr_pgm_info info;
    wr_status s = wr_pgm_decode(data, size, &info, NULL, 0);
    if (s != WR_OK) {
        check_failure(s);
        return 0;
    }
    /* An accepted header declares no more samples than the input has bytes
     * (a binary sample is 1 or 2 bytes, a plain one at least 2), so the
     * buffers sized by it are bounded by the input: no guard here. */
    size_t n = info.width * info.height;
    if (n > size)
        abort();
    double *img = malloc(n * sizeof *img), *back = malloc(n * sizeof *back);
    if (!img || !back)
        abort();
    s = wr_pgm_decode(data, size, &info, img, n);
    if (s != WR_OK) {
        check_failure(s);
        goto done;
    }
    for (size_t i = 0; i < n; i++)
        if (!(img[i] >= 0.0 && img[i] <= 1.0))
            abort();
    /* The same bytes through the file reader. */
    const char *path = fuzz_scratch(".pgm");
    if (fuzz_write_file(path, data, size) == 0) {
        wr_pgm_info i2;
        if (wr_pgm_read(path, &i2, back, n) != WR_OK ||
            i2.width != info.width || i2.height != info.height ||
            memcmp(back, img, n * sizeof *img) != 0)
            abort();
        /* Round trip through the writer. */
        if (wr_pgm_write(path, info.width, info.height, info.maxval, img) !=
                WR_OK ||
            wr_pgm_read(path, &i2, back, n) != WR_OK ||
            memcmp(back, img, n * sizeof *img) != 0)
            abort();
        remove(path);
    }
done:
    free(img);
    free(back);
    return 0;
}
