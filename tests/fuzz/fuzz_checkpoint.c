/* libFuzzer target: the relaxer checkpoint reader (src/relax/relax_checkpoint.c,
 * wr_relax_checkpoint_read).  The first input byte selects the mode: odd
 * -- the CRC32 at the end of the rest is recomputed before reading, so that
 * mutations reach the content checks behind the checksum; even -- the
 * bytes are read as they are.  Properties checked besides memory safety:
 * failures carry a message and a documented status (a tampered file is
 * WR_EFORMAT, never a crash); an accepted checkpoint gives a handle whose
 * energy is finite, that runs a step without a crash and writes a
 * checkpoint that reads back. */
#include <math.h>
#include <zlib.h>

#include "fuzz_common.h"
#include "wrinkle.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_failure(wr_status s)
{
    if (s != WR_EFORMAT && s != WR_EIO && s != WR_ENOMEM && s != WR_EFAILED)
        abort();
    if (wr_last_error()[0] == '\0')
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    uint8_t *buf = malloc(size);
    if (!buf)
        abort();
    memcpy(buf, data + 1, size - 1);
    size_t n = size - 1;
    if ((data[0] & 1) && n >= 4) {
        uint32_t crc = (uint32_t)crc32(crc32(0L, Z_NULL, 0), buf, (uInt)(n - 4));
        memcpy(buf + n - 4, &crc, 4);
    }
    const char *path = fuzz_scratch(".wrc");
    int w = fuzz_write_file(path, buf, n);
    free(buf);
    if (w != 0)
        return 0;
    wr_relax *rx = NULL;
    wr_status s = wr_relax_checkpoint_read(path, &rx);
    if (s != WR_OK) {
        check_failure(s);
        if (rx)
            abort();
        return 0;
    }
    size_t nr, nt;
    if (wr_relax_shape(rx, &nr, &nt) != WR_OK)
        abort();
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.max_steps = 0;
    wr_relax_result res;
    s = wr_relax_run(rx, &ro, &res); /* the loaded state's energy */
    if (s == WR_EMAXITER && !isfinite(res.energy.total))
        abort();
    if (s == WR_EMAXITER || s == WR_OK) {
        ro.max_steps = res.steps + 1;
        wr_relax_run(rx, &ro, &res);
    }
    const char *out = fuzz_scratch(".out.wrc");
    if (wr_relax_checkpoint_write(rx, out) == WR_OK) {
        wr_relax *back = NULL;
        if (wr_relax_checkpoint_read(out, &back) != WR_OK)
            abort();
        wr_relax_destroy(back);
        remove(out);
    }
    wr_relax_destroy(rx);
    return 0;
}
