/* Outputs of the FvK relaxer: energy history (CSV), the deformed sheet as a
 * VTK XML structured grid (.vts), and simple pattern measures of zeta
 * (ring amplitude, dominant azimuthal mode, extent of the wrinkled zone)
 * that `wrinkle relax` reports; the paper's autocorrelation method is the
 * analysis module's (analysis.h, docs/theory.md Sec. 7).  All files are written with
 * src/io/fileio.h (temporary file, fsync, rename). */
#include <string.h>

#include "fileio.h"
#include "relax_state.h"

wr_status wr_relax_history(const wr_relax *rx, size_t *n, double *rows,
                           size_t cap)
{
    WR_TRY(wr_check_ptr(rx, "wr_relax_history", "rx"));
    WR_TRY(wr_check_ptr(n, "wr_relax_history", "n"));
    *n = rx->nhist;
    if (rows) {
        if (cap < rx->nhist)
            return wr_fail(WR_EINVAL, "wr_relax_history: capacity %zu < %zu rows",
                           cap, rx->nhist);
        memcpy(rows, rx->hist, rx->nhist * WR_RELAX_HCOLS * sizeof *rows);
    }
    return WR_OK;
}

static void csv_row(FILE *fp, const double *row)
{
    fprintf(fp, "%llu", (unsigned long long)row[0]);
    for (int k = 1; k < WR_RELAX_HCOLS; k++)
        fprintf(fp, ",%.17g", row[k]);
    fputc('\n', fp);
}

wr_status wr_relax_history_write_csv(const wr_relax *rx, const char *path)
{
    static const char *f = "wr_relax_history_write_csv";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    WR_TRY(wr_check_ptr(path, f, "path"));
    wr_atomic_file af;
    WR_TRY(wr_atomic_open(&af, path));
    fputs("step,stretch,bend,substrate,boundary,total,force_inf,dt\n", af.fp);
    for (size_t k = 0; k < rx->nhist; k++)
        csv_row(af.fp, rx->hist + k * WR_RELAX_HCOLS);
    /* The current state, if it is newer than the last recorded row. */
    if (rx->have_force &&
        (rx->nhist == 0 ||
         rx->hist[(rx->nhist - 1) * WR_RELAX_HCOLS] != (double)rx->step)) {
        double row[WR_RELAX_HCOLS] = {(double)rx->step, rx->e.stretch,
                                      rx->e.bend, rx->e.substrate,
                                      rx->e.boundary, rx->e.total,
                                      rx->force_inf, rx->dt};
        csv_row(af.fp, row);
    }
    if (ferror(af.fp)) {
        wr_atomic_abort(&af);
        return wr_fail(WR_EIO, "%s: cannot write '%s'", f, path);
    }
    return wr_atomic_commit(&af);
}

static void vts_array(FILE *fp, const char *name, const wr_relax *rx,
                      const double *a)
{
    fprintf(fp, "        <DataArray type=\"Float64\" Name=\"%s\" "
                "format=\"ascii\">\n", name);
    for (size_t i = 0; i < rx->nr; i++) {
        for (size_t j = 0; j <= rx->nt; j++)
            fprintf(fp, "%.17g ", a ? a[i * rx->nt + j % rx->nt] : rx->r[i]);
        fputc('\n', fp);
    }
    fputs("        </DataArray>\n", fp);
}

wr_status wr_relax_write_vts(const wr_relax *rx, const char *path)
{
    static const char *f = "wr_relax_write_vts";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    WR_TRY(wr_check_ptr(path, f, "path"));
    wr_atomic_file af;
    WR_TRY(wr_atomic_open(&af, path));
    FILE *fp = af.fp;
    const size_t nr = rx->nr, nt = rx->nt, n = rx->n;
    fprintf(fp, "<?xml version=\"1.0\"?>\n"
                "<VTKFile type=\"StructuredGrid\" version=\"0.1\" "
                "byte_order=\"LittleEndian\">\n"
                "  <StructuredGrid WholeExtent=\"0 %zu 0 %zu 0 0\">\n"
                "    <Piece Extent=\"0 %zu 0 %zu 0 0\">\n"
                "      <PointData Scalars=\"zeta\">\n", nt, nr - 1, nt, nr - 1);
    vts_array(fp, "zeta", rx, rx->x + 2 * n);
    vts_array(fp, "u_r", rx, rx->x);
    vts_array(fp, "u_theta", rx, rx->x + n);
    vts_array(fp, "radius", rx, NULL);
    fputs("      </PointData>\n      <Points>\n        <DataArray "
          "type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n", fp);
    for (size_t i = 0; i < nr; i++)
        for (size_t jj = 0; jj <= nt; jj++) {
            size_t j = jj % nt, k = i * nt + j;
            double th = rx->dth * (double)jj, c = cos(th), s = sin(th);
            double rr = rx->r[i] + rx->x[k], ut = rx->x[n + k];
            fprintf(fp, "%.17g %.17g %.17g\n", rr * c - ut * s, rr * s + ut * c,
                    rx->x[2 * n + k]);
        }
    fputs("        </DataArray>\n      </Points>\n    </Piece>\n"
          "  </StructuredGrid>\n</VTKFile>\n", fp);
    if (ferror(fp)) {
        wr_atomic_abort(&af);
        return wr_fail(WR_EIO, "%s: cannot write '%s'", f, path);
    }
    return wr_atomic_commit(&af);
}

wr_status wr_relax_measure(wr_relax *rx, double frac, double *L_measured,
                           double *zeta_max, double *amp, double *m)
{
    static const char *f = "wr_relax_measure";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    if (!(isfinite(frac) && frac >= 0.0 && frac < 1.0))
        return wr_fail(WR_EINVAL, "%s: frac = %g must lie in [0, 1)", f, frac);
    if (frac == 0.0)
        frac = 0.2;
    const size_t nr = rx->nr, nt = rx->nt;
    double *a = amp ? amp : rx->ring_e; /* ring_e has 4 nr >= nr doubles */
    double amax = 0.0, zmax = 0.0;
    for (size_t i = 0; i < nr; i++) {
        const double *z = rx->x + 2 * rx->n + i * nt;
        double mean = 0.0, var = 0.0;
        for (size_t j = 0; j < nt; j++) {
            mean += z[j];
            zmax = fmax(zmax, fabs(z[j]));
        }
        mean /= (double)nt;
        for (size_t j = 0; j < nt; j++)
            var += (z[j] - mean) * (z[j] - mean);
        a[i] = sqrt(var / (double)nt);
        amax = fmax(amax, a[i]);
        if (m) {
            /* Dominant mode k >= 1 of the ring's spectrum. */
            memcpy(rx->pn + i * nt, z, nt * sizeof *z);
            double *sp = rx->spec + 4 * i * rx->nk;
            fftw_execute_dft_r2c(rx->fwd, rx->pn + i * nt, (fftw_complex *)sp);
            size_t best = 1;
            double bp = -1.0;
            for (size_t q = 1; q < rx->nk; q++) {
                double pw = sp[2 * q] * sp[2 * q] + sp[2 * q + 1] * sp[2 * q + 1];
                if (pw > bp) {
                    bp = pw;
                    best = q;
                }
            }
            m[i] = (double)best;
        }
    }
    double L = 1.0;
    if (amax > 1e-12) {
        const double thr = frac * amax;
        size_t last = 0;
        for (size_t i = 0; i < nr; i++)
            if (a[i] >= thr)
                last = i;
        L = rx->r[last];
        if (last + 1 < nr && a[last] > a[last + 1])
            L += (a[last] - thr) / (a[last] - a[last + 1]) *
                 (rx->r[last + 1] - rx->r[last]);
    }
    if (L_measured)
        *L_measured = L;
    if (zeta_max)
        *zeta_max = zmax;
    return WR_OK;
}
