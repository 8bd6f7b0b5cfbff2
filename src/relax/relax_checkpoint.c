/* Checkpoint file of the FvK relaxer (include/wrinkle/relax.h): a
 * versioned, checksummed binary image of everything that determines the
 * future trajectory, so that a resumed run is bit-identical.
 *
 * Layout (native little-endian; the endianness tag rejects other hosts):
 *   "WRLXCKPT" | u32 version | u32 0x01020304 | u64 nr, ntheta, nhist,
 *   ewin, pc | params (6 f64) | options | integrator state | ewin f64 |
 *   radii [nr] | x [3 nr ntheta] | v [3 nr ntheta] | history [nhist][8] |
 *   (pc = 1, 2 only: u64 pc_step, pc_refreshes | ring averages of the
 *   reference [2][nr] | momentum P v [3 nr ntheta]) |
 *   (pc = 2 only: zeta of the last refresh [nr ntheta]) |
 *   u32 CRC32 (zlib) of all preceding bytes.
 * pc is 1 for a run with the preconditioner, 2 with its hoop term (precond
 * hoop): P is rebuilt from the stored reference stresses (and zeta),
 * bit-identical to the one of the writing run.
 * Written with src/io/fileio.h (temporary file, fsync, rename); a run
 * calls the writer through the handle's hook (relax_state.h).  The reader
 * checks the sizes in the header against limits and the file's length
 * before it reads the file whole or allocates a handle (relax_state.c). */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#include "fileio.h"
#include "relax_state.h"

#define CK_MAGIC "WRLXCKPT"
#define CK_VERSION 3u /* 3: u32 bending after precond_every; 2 is read
                         * too (bending laplacian, its only form) */
#define CK_ENDIAN 0x01020304u

typedef struct ck_out {
    FILE *fp;
    uLong crc;
    int err;
} ck_out;

static void put(ck_out *o, const void *p, size_t n)
{
    if (o->err || n == 0)
        return;
    o->crc = crc32(o->crc, p, (uInt)n);
    if (fwrite(p, 1, n, o->fp) != n)
        o->err = 1;
}

static void put_u32(ck_out *o, uint32_t v) { put(o, &v, sizeof v); }
static void put_u64(ck_out *o, uint64_t v) { put(o, &v, sizeof v); }
static void put_f64(ck_out *o, double v) { put(o, &v, sizeof v); }
static void put_arr(ck_out *o, const double *a, size_t n)
{
    /* crc32 takes uInt lengths: feed large arrays in chunks. */
    const size_t chunk = (size_t)1 << 26;
    for (size_t k = 0; k < n; k += chunk)
        put(o, a + k, (n - k < chunk ? n - k : chunk) * sizeof(double));
}

/* The header's pc flag of a run with options o. */
static uint64_t ck_pc_flag(const wr_relax_options *o)
{
    return o->precond == WR_RELAX_PRECOND_NONE   ? 0
           : o->precond == WR_RELAX_PRECOND_HOOP ? 2
                                                 : 1;
}

static void write_body(ck_out *o, const wr_relax *rx)
{
    const wr_params *p = &rx->p;
    const wr_relax_options *op = &rx->o;
    put(o, CK_MAGIC, 8);
    put_u32(o, CK_VERSION);
    put_u32(o, CK_ENDIAN);
    put_u64(o, rx->nr);
    put_u64(o, rx->nt);
    put_u64(o, rx->nhist);
    put_u64(o, WR_RELAX_EWIN + 1);
    put_u64(o, ck_pc_flag(&rx->o));
    double pv[6] = {p->tau, p->bo, p->eps, p->stretch, p->r_out, p->nu};
    for (int k = 0; k < 6; k++)
        put_f64(o, pv[k]);
    put_f64(o, op->r_fine);
    put_f64(o, op->fine_fraction);
    put_u32(o, (uint32_t)op->init);
    put_u64(o, op->seed);
    put_f64(o, op->zeta_noise);
    put_u32(o, (uint32_t)op->integrator);
    put_f64(o, op->dt_init);
    put_f64(o, op->dt_max);
    put_f64(o, op->damping);
    for (int k = 0; k < 3; k++)
        put_f64(o, op->mass_scale[k]);
    put_u32(o, (uint32_t)op->precond);
    put_u64(o, op->precond_every);
    put_u32(o, (uint32_t)op->bending);
    put_u64(o, rx->step);
    put_f64(o, rx->dt);
    put_f64(o, rx->alpha);
    put_u64(o, (uint64_t)rx->npos);
    put_u64(o, (uint64_t)rx->nneg);
    put_f64(o, rx->emech_prev);
    put_u64(o, rx->ewin_count);
    put_arr(o, rx->ewin, WR_RELAX_EWIN + 1);
    put_arr(o, rx->r, rx->nr);
    put_arr(o, rx->x, 3 * rx->n);
    put_arr(o, rx->v, 3 * rx->n);
    put_arr(o, rx->hist, rx->nhist * WR_RELAX_HCOLS);
    if (rx->pm) {
        put_u64(o, rx->pc_ready ? rx->pc_step : UINT64_MAX);
        put_u64(o, rx->pc_refreshes);
        put_arr(o, rx->pc_ref, 2 * rx->nr);
        put_arr(o, rx->pm, 3 * rx->n);
    }
    if (rx->hp_zref)
        put_arr(o, rx->hp_zref, rx->n);
}

wr_status wr_relax_checkpoint_write(const wr_relax *rx, const char *path)
{
    static const char *f = "wr_relax_checkpoint_write";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    WR_TRY(wr_check_ptr(path, f, "path"));
    wr_atomic_file af;
    WR_TRY(wr_atomic_open(&af, path));
    ck_out o = {af.fp, crc32(0L, Z_NULL, 0), 0};
    write_body(&o, rx);
    uint32_t crc = (uint32_t)o.crc;
    if (!o.err && fwrite(&crc, 1, sizeof crc, af.fp) != sizeof crc)
        o.err = 1;
    if (o.err) {
        wr_atomic_abort(&af);
        return wr_fail(WR_EIO, "%s: cannot write '%s'", f, path);
    }
    return wr_atomic_commit(&af);
}

/* ---- reading ---------------------------------------------------------------- */

typedef struct ck_in {
    const unsigned char *buf;
    size_t size, pos;
} ck_in;

static void get(ck_in *in, void *p, size_t n)
{
    memcpy(p, in->buf + in->pos, n); /* bounds checked by the size test */
    in->pos += n;
}
static uint32_t get_u32(ck_in *in) { uint32_t v; get(in, &v, sizeof v); return v; }
static uint64_t get_u64(ck_in *in) { uint64_t v; get(in, &v, sizeof v); return v; }
static double get_f64(ck_in *in) { double v; get(in, &v, sizeof v); return v; }

#define HDR_BYTES (8 + 4 + 4 + 5 * 8)

static wr_status check_sizes(const char *path, const unsigned char *hdr,
                             uint64_t file_bytes, uint64_t dims[5],
                             uint32_t *version);

static wr_status read_file(const char *path, unsigned char **buf, size_t *size)
{
    static const char *f = "wr_relax_checkpoint_read";
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return wr_fail(WR_EIO, "%s: cannot open '%s'", f, path);
    struct stat st; /* a directory "opens" and reports a size of LONG_MAX */
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        return wr_fail(WR_EIO, "%s: '%s' is not a regular file", f, path);
    }
    long len = -1;
    if (fseek(fp, 0, SEEK_END) == 0)
        len = ftell(fp);
    if (len < 0 || fseek(fp, 0, SEEK_SET) != 0) {
        fclose(fp);
        return wr_fail(WR_EIO, "%s: cannot read '%s'", f, path);
    }
    /* A foreign file, or one whose header declares other sizes than the
     * file has, is refused before its whole content is read. */
    unsigned char hdr[HDR_BYTES];
    if ((size_t)len >= 8 &&
        (fread(hdr, 1, 8, fp) != 8 || memcmp(hdr, CK_MAGIC, 8) != 0)) {
        fclose(fp);
        return wr_fail(WR_EFORMAT, "%s: '%s' is not a libwrinkle relaxer "
                       "checkpoint (bad magic)", f, path);
    }
    if ((size_t)len >= HDR_BYTES + 4) {
        uint64_t dims[5];
        uint32_t ver;
        wr_status s = fread(hdr + 8, 1, HDR_BYTES - 8, fp) == HDR_BYTES - 8
                          ? check_sizes(path, hdr, (uint64_t)len, dims, &ver)
                          : wr_fail(WR_EIO, "%s: short read of '%s'", f, path);
        if (s != WR_OK) {
            fclose(fp);
            return s;
        }
    }
    if (fseek(fp, 0, SEEK_SET) != 0) {
        fclose(fp);
        return wr_fail(WR_EIO, "%s: cannot read '%s'", f, path);
    }
    *buf = malloc(len > 0 ? (size_t)len : 1);
    if (!*buf) {
        fclose(fp);
        return wr_fail(WR_ENOMEM, "%s: out of memory (%ld bytes)", f, len);
    }
    size_t got = fread(*buf, 1, (size_t)len, fp);
    fclose(fp);
    if (got != (size_t)len) {
        free(*buf);
        return wr_fail(WR_EIO, "%s: short read of '%s'", f, path);
    }
    *size = (size_t)len;
    return WR_OK;
}

/* Magic, version, tag and the sizes in the first HDR_BYTES bytes of a file
 * of file_bytes bytes: the sizes must be within the limits (so that no
 * product overflows) and the bytes they imply must be exactly the file's.
 * Called before the file is read whole, and again on the buffer. */
static wr_status check_sizes(const char *path, const unsigned char *hdr,
                             uint64_t file_bytes, uint64_t dims[5],
                             uint32_t *version)
{
    static const char *f = "wr_relax_checkpoint_read";
    ck_in in = {hdr, HDR_BYTES, 0};
    if (memcmp(hdr, CK_MAGIC, 8) != 0)
        return wr_fail(WR_EFORMAT, "%s: '%s' is not a libwrinkle relaxer "
                       "checkpoint (bad magic)", f, path);
    in.pos = 8;
    uint32_t ver = get_u32(&in), tag = get_u32(&in);
    if (ver != CK_VERSION && ver != 2u)
        return wr_fail(WR_EFORMAT, "%s: '%s' has checkpoint version %u; this "
                       "library reads versions 2 and %u", f, path, ver,
                       CK_VERSION);
    *version = ver;
    if (tag != CK_ENDIAN)
        return wr_fail(WR_EFORMAT, "%s: '%s' was written on a host of other "
                       "byte order", f, path);
    for (int k = 0; k < 5; k++)
        dims[k] = get_u64(&in);
    const uint64_t nr = dims[0], nt = dims[1], nh = dims[2], ew = dims[3];
    const uint64_t pc = dims[4];
    /* Each bound is tested before the product that relies on it. */
    if (nr < 8 || nt < 4 || nr > 1000000 || nt > 1000000 ||
        nr * nt > 50000000ull || ew != WR_RELAX_EWIN + 1 || nh > (1ull << 32) ||
        pc > 2)
        return wr_fail(WR_EFORMAT, "%s: '%s' has inconsistent sizes (nr %llu, "
                       "ntheta %llu, history %llu; limits 8 <= nr <= 1e6, 4 <= "
                       "ntheta <= 1e6, nr ntheta <= 5e7, history <= 2^32; the "
                       "file has %llu bytes)", f, path, (unsigned long long)nr,
                       (unsigned long long)nt, (unsigned long long)nh,
                       (unsigned long long)file_bytes);
    const uint64_t scal = 6 * 8 + (8 + 8 + 4 + 8 + 8 + 4 + 8 * 6 + 4 + 8) +
                          (ver >= 3u ? 4 : 0) + (8 + 8 + 8 + 8 + 8 + 8 + 8);
    const uint64_t pcb =
        pc ? 16 + 8 * (2 * nr + (pc == 2 ? 4 : 3) * nr * nt) : 0;
    const uint64_t want = HDR_BYTES + scal + pcb +
                          8 * (ew + nr + 6 * nr * nt + WR_RELAX_HCOLS * nh) + 4;
    if (file_bytes < want)
        return wr_fail(WR_EFORMAT, "%s: '%s' is truncated: the header declares "
                       "%llu bytes (nr %llu x ntheta %llu, history %llu), the "
                       "file has %llu bytes", f, path, (unsigned long long)want,
                       (unsigned long long)nr, (unsigned long long)nt,
                       (unsigned long long)nh, (unsigned long long)file_bytes);
    if (file_bytes > want)
        return wr_fail(WR_EFORMAT, "%s: '%s' has %llu trailing bytes: the "
                       "header declares %llu bytes, the file has %llu", f, path,
                       (unsigned long long)(file_bytes - want),
                       (unsigned long long)want, (unsigned long long)file_bytes);
    return WR_OK;
}

/* The sizes again on the whole buffer, then the checksum. */
static wr_status check_header(const char *path, ck_in *in, uint64_t dims[5],
                              uint32_t *version)
{
    static const char *f = "wr_relax_checkpoint_read";
    if (in->size < HDR_BYTES + 4)
        return wr_fail(WR_EFORMAT, "%s: '%s' is truncated (%zu bytes, not a "
                       "complete checkpoint header)", f, path, in->size);
    WR_TRY(check_sizes(path, in->buf, in->size, dims, version));
    in->pos = HDR_BYTES;
    uint32_t crc_file;
    memcpy(&crc_file, in->buf + in->size - 4, 4);
    uint32_t crc = (uint32_t)crc32_z(crc32(0L, Z_NULL, 0), in->buf,
                                     (z_size_t)(in->size - 4));
    if (crc != crc_file)
        return wr_fail(WR_EFORMAT, "%s: '%s' is corrupted (CRC32 %08x, stored "
                       "%08x)", f, path, crc, crc_file);
    return WR_OK;
}

static void read_arr(ck_in *in, double *a, size_t n)
{
    get(in, a, n * sizeof(double));
}

/* The preconditioner's part: reference stresses, momentum; P rebuilt. */
static wr_status parse_pc(const char *path, ck_in *in, wr_relax *rx)
{
    uint64_t st = get_u64(in);
    rx->pc_refreshes = get_u64(in);
    read_arr(in, rx->pc_ref, 2 * rx->nr);
    read_arr(in, rx->pm, 3 * rx->n);
    for (size_t k = 0; k < 3 * rx->n; k++)
        if (!isfinite(rx->pm[k]))
            return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': "
                           "momentum value %zu is not finite", path, k);
    if (rx->hp_zref) {
        read_arr(in, rx->hp_zref, rx->n);
        for (size_t k = 0; k < rx->n; k++)
            if (!isfinite(rx->hp_zref[k]))
                return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': "
                               "reference zeta value %zu is not finite", path,
                               k);
    }
    if (st == UINT64_MAX) /* written before the first P: built at run */
        return WR_OK;
    if (st > rx->step)
        return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': "
                       "preconditioner step %llu after the state's step %llu",
                       path, (unsigned long long)st,
                       (unsigned long long)rx->step);
    for (size_t c = 0; c < 2 * rx->nr; c++)
        if (!isfinite(rx->pc_ref[c]))
            return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': "
                           "reference stress %zu is not finite", path, c);
    rx->pc_step = st;
    wr_status s = wr_relax_pc_build(rx);
    if (s != WR_OK)
        return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': %s", path,
                       wr_last_error());
    return WR_OK;
}

static wr_status parse(const char *path, ck_in *in, const uint64_t dims[5],
                       uint32_t version, wr_relax *rx)
{
    wr_params *p = &rx->p;
    wr_relax_options *o = &rx->o;
    double pv[6];
    for (int k = 0; k < 6; k++)
        pv[k] = get_f64(in);
    *p = (wr_params){pv[0], pv[1], pv[2], pv[3], pv[4], pv[5]};
    o->nr = rx->nr = (size_t)dims[0];
    o->ntheta = rx->nt = (size_t)dims[1];
    o->r_fine = get_f64(in);
    o->fine_fraction = get_f64(in);
    o->init = (wr_relax_init)get_u32(in);
    o->seed = get_u64(in);
    o->zeta_noise = get_f64(in);
    o->integrator = (wr_relax_integrator)get_u32(in);
    o->integrator = wr_relax_integrator_of(o); /* files hold it resolved */
    o->dt_init = get_f64(in);
    o->dt_max = get_f64(in);
    o->damping = get_f64(in);
    for (int k = 0; k < 3; k++)
        o->mass_scale[k] = get_f64(in);
    o->precond = (wr_relax_precond)get_u32(in);
    o->precond_every = get_u64(in);
    o->bending = version >= 3u ? (wr_relax_bending)get_u32(in)
                               : WR_RELAX_BENDING_LAPLACIAN;
    wr_status s = wr_params_validate(p);
    if (s == WR_OK)
        s = wr_relax_check_options(p, o);
    if (s == WR_OK && ck_pc_flag(o) != dims[4])
        return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': the "
                       "preconditioner flag disagrees with the options", path);
    if (s != WR_OK)
        return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s' holds invalid "
                       "parameters: %s", path, wr_last_error());
    rx->step = get_u64(in);
    rx->dt = get_f64(in);
    rx->alpha = get_f64(in);
    rx->npos = (int64_t)get_u64(in);
    rx->nneg = (int64_t)get_u64(in);
    rx->emech_prev = get_f64(in);
    rx->ewin_count = get_u64(in);
    read_arr(in, rx->ewin, WR_RELAX_EWIN + 1);
    double *radii = malloc(rx->nr * sizeof *radii);
    if (!radii)
        return wr_fail(WR_ENOMEM, "wr_relax_checkpoint_read: out of memory");
    read_arr(in, radii, rx->nr);
    if (!(radii[0] == 1.0 && radii[rx->nr - 1] == p->r_out)) {
        free(radii);
        return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': radii do "
                       "not span [1, r_out]", path);
    }
    s = wr_relax_alloc(rx, radii);
    free(radii);
    if (s == WR_EINVAL) /* e.g. radii not increasing: the file is bad */
        return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': invalid "
                       "radii: %s", path, wr_last_error());
    if (s != WR_OK)
        return s;
    read_arr(in, rx->x, 3 * rx->n);
    read_arr(in, rx->v, 3 * rx->n);
    for (size_t k = 0; k < 3 * rx->n; k++)
        if (!isfinite(rx->x[k]) || !isfinite(rx->v[k]))
            return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': state "
                           "or velocity value %zu is not finite", path, k);
    rx->nhist = rx->hcap = (size_t)dims[2];
    if (rx->nhist) {
        rx->hist = malloc(rx->nhist * WR_RELAX_HCOLS * sizeof(double));
        if (!rx->hist)
            return wr_fail(WR_ENOMEM, "wr_relax_checkpoint_read: out of memory");
        read_arr(in, rx->hist, rx->nhist * WR_RELAX_HCOLS);
    }
    if (!(rx->dt > 0.0 && isfinite(rx->dt)))
        return wr_fail(WR_EFORMAT, "wr_relax_checkpoint_read: '%s': invalid "
                       "step size %g", path, rx->dt);
    if (dims[4])
        return parse_pc(path, in, rx);
    rx->have_force = 0;
    return WR_OK;
}

wr_status wr_relax_checkpoint_read(const char *path, wr_relax **out)
{
    static const char *f = "wr_relax_checkpoint_read";
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    WR_TRY(wr_check_ptr(path, f, "path"));
    unsigned char *buf = NULL;
    size_t size = 0;
    WR_TRY(read_file(path, &buf, &size));
    ck_in in = {buf, size, 0};
    uint64_t dims[5];
    uint32_t version = 0;
    wr_status s = check_header(path, &in, dims, &version);
    wr_relax *rx = NULL;
    if (s == WR_OK) {
        rx = calloc(1, sizeof *rx);
        s = rx ? parse(path, &in, dims, version, rx)
               : wr_fail(WR_ENOMEM, "%s: out of memory", f);
    }
    free(buf);
    if (s != WR_OK) {
        wr_relax_destroy(rx);
        return s;
    }
    rx->checkpoint_write = wr_relax_checkpoint_write;
    *out = rx;
    return WR_OK;
}
