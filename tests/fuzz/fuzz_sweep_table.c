/* libFuzzer target: the sweep results table reader (src/sweep/sweep_table.c,
 * wr_sweep_table_read) and the case bookkeeping it feeds
 * (wr_sweep_pending, wr_phase_boundary, wr_phase_fit_power_law).
 * Properties checked besides memory safety: failures carry a message and a
 * documented status; an accepted table formats back (wr_sweep_row_format)
 * and, rewritten row by row with wr_sweep_table_add, reads back equal. */
#include "fuzz_common.h"
#include "wrinkle.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_failure(wr_status s)
{
    if (s != WR_EFORMAT && s != WR_EIO && s != WR_EINVAL && s != WR_ENOMEM &&
        s != WR_EDOMAIN)
        abort();
    if (wr_last_error()[0] == '\0')
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_scratch(".csv");
    if (fuzz_write_file(path, data, size) != 0)
        return 0;
    size_t n = 0;
    wr_status s = wr_sweep_table_read(path, NULL, 0, &n);
    if (s != WR_OK) {
        check_failure(s);
        return 0;
    }
    if (n > 4096)
        return 0;
    wr_sweep_row *rows = calloc(n + 1, sizeof *rows);
    wr_sweep_row *back = calloc(n + 1, sizeof *back);
    wr_phase_point *pts = calloc(n + 1, sizeof *pts);
    size_t *pending = calloc(n + 1, sizeof *pending);
    wr_sweep_case *cases = calloc(n + 1, sizeof *cases);
    if (!rows || !back || !pts || !pending || !cases)
        abort();
    size_t n2 = 0;
    if (wr_sweep_table_read(path, rows, n, &n2) != WR_OK || n2 != n)
        abort();
    char line[512];
    const char *out = fuzz_scratch(".out.csv");
    remove(out);
    for (size_t i = 0; i < n; i++) {
        if (wr_sweep_row_format(&rows[i], line, sizeof line) != WR_OK)
            abort();
        s = wr_sweep_table_add(out, &rows[i]);
        if (s != WR_OK)
            check_failure(s);
        cases[i].id = rows[i].id;
        cases[i].tau = rows[i].tau;
        cases[i].bo = rows[i].bo;
        cases[i].eps = rows[i].eps;
    }
    if (n > 0 && wr_sweep_table_read(out, back, n, &n2) == WR_OK) {
        if (n2 != n)
            abort();
        for (size_t i = 0; i < n; i++)
            if (back[i].id != rows[i].id || back[i].steps != rows[i].steps ||
                back[i].status != rows[i].status)
                abort();
    }
    remove(out);
    size_t np = 0;
    s = wr_sweep_pending(cases, n, rows, n, pending, &np);
    if (s != WR_OK)
        check_failure(s);
    else if (np != 0)
        abort(); /* every case is in the table */
    size_t npts = 0;
    s = wr_phase_boundary(rows, n, 0, pts, n + 1, &npts);
    if (s != WR_OK) {
        check_failure(s);
    } else {
        wr_phase_fit fit;
        s = wr_phase_fit_power_law(pts, npts < n + 1 ? npts : n + 1, &fit);
        if (s != WR_OK)
            check_failure(s);
    }
    free(rows);
    free(back);
    free(pts);
    free(pending);
    free(cases);
    return 0;
}
