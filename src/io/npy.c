/* NumPy .npy reader and writer (format 1.0 written; 1.0-3.0 read).
 * Spec: numpy/lib/format.py.  float64 and complex128, 1-D or 2-D, C order.
 * The reader refuses (WR_EFORMAT) a header whose shape needs more bytes
 * than the file has, or more than size_t can count, before any caller
 * allocates for it: wr_npy_info is what callers size their buffers by. */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fileio.h"

static const char *descr_of(wr_dtype t) { return t == WR_DTYPE_COMPLEX128 ? "<c16" : "<f8"; }
static size_t width_of(wr_dtype t) { return t == WR_DTYPE_COMPLEX128 ? 2 : 1; }

static int little_endian(void)
{
    const uint16_t one = 1;
    return *(const unsigned char *)&one == 1;
}

wr_status wr_npy_write(const char *path, wr_dtype dtype, int ndim,
                       const size_t *shape, const double *data)
{
    static const char *f = "wr_npy_write";
    WR_TRY(wr_check_ptr(path, f, "path"));
    WR_TRY(wr_check_ptr(shape, f, "shape"));
    if (dtype != WR_DTYPE_FLOAT64 && dtype != WR_DTYPE_COMPLEX128)
        return wr_fail(WR_EINVAL, "%s: unknown dtype %d", f, (int)dtype);
    if (ndim != 1 && ndim != 2)
        return wr_fail(WR_EINVAL, "%s: ndim = %d must be 1 or 2", f, ndim);
    if (!little_endian())
        return wr_fail(WR_EINVAL, "%s: big-endian hosts are not supported", f);
    size_t count = shape[0];
    if (ndim == 2) {
        if (shape[1] != 0 && count > SIZE_MAX / shape[1] / 16)
            return wr_fail(WR_EINVAL, "%s: shape %zu x %zu overflows", f,
                           shape[0], shape[1]);
        count *= shape[1];
    }
    if (count > SIZE_MAX / 16)
        return wr_fail(WR_EINVAL, "%s: shape %zu overflows", f, shape[0]);
    if (count > 0)
        WR_TRY(wr_check_ptr(data, f, "data"));
    char hdr[256];
    int n;
    if (ndim == 1)
        n = snprintf(hdr, sizeof hdr, "{'descr': '%s', 'fortran_order': False, "
                     "'shape': (%zu,), }", descr_of(dtype), shape[0]);
    else
        n = snprintf(hdr, sizeof hdr, "{'descr': '%s', 'fortran_order': False, "
                     "'shape': (%zu, %zu), }", descr_of(dtype), shape[0],
                     shape[1]);
    /* Pad so that magic(6) + version(2) + len(2) + header is a multiple of 64. */
    size_t total = 10 + (size_t)n + 1;
    size_t pad = (64 - total % 64) % 64;
    memset(hdr + n, ' ', pad);
    hdr[n + pad] = '\n';
    size_t hlen = (size_t)n + pad + 1;
    unsigned char pre[10] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0,
                             (unsigned char)(hlen & 0xff),
                             (unsigned char)(hlen >> 8)};
    wr_atomic_file af;
    WR_TRY(wr_atomic_open(&af, path));
    size_t w = width_of(dtype) * count;
    if (fwrite(pre, 1, 10, af.fp) != 10 || fwrite(hdr, 1, hlen, af.fp) != hlen ||
        (w && fwrite(data, sizeof(double), w, af.fp) != w)) {
        int e = errno;
        wr_atomic_abort(&af);
        return wr_fail(WR_EIO, "%s: writing '%s' failed: %s", f, path,
                       strerror(e));
    }
    return wr_atomic_commit(&af);
}

/* Parse the header dictionary. */
static wr_status parse_header(const char *path, const char *h,
                              unsigned long long file_bytes, wr_dtype *dtype,
                              int *ndim, size_t shape[2])
{
    const char *d = strstr(h, "'descr'");
    const char *fo = strstr(h, "'fortran_order'");
    const char *sh = strstr(h, "'shape'");
    if (!d || !fo || !sh)
        return wr_fail(WR_EFORMAT, "'%s': .npy header lacks descr, "
                       "fortran_order or shape", path);
    d = strchr(d + 7, '\'');
    if (!d)
        return wr_fail(WR_EFORMAT, "'%s': malformed descr", path);
    if (!strncmp(d, "'<f8'", 5))
        *dtype = WR_DTYPE_FLOAT64;
    else if (!strncmp(d, "'<c16'", 6))
        *dtype = WR_DTYPE_COMPLEX128;
    else
        return wr_fail(WR_EFORMAT, "'%s': unsupported dtype %.8s (need "
                       "little-endian float64 '<f8' or complex128 '<c16')",
                       path, d);
    fo = strchr(fo + 15, ':');
    if (!fo)
        return wr_fail(WR_EFORMAT, "'%s': malformed fortran_order", path);
    fo++;
    while (*fo == ' ')
        fo++;
    if (strncmp(fo, "False", 5) != 0)
        return wr_fail(WR_EFORMAT, "'%s': Fortran-order arrays are not "
                       "supported", path);
    sh = strchr(sh + 7, '(');
    if (!sh)
        return wr_fail(WR_EFORMAT, "'%s': malformed shape", path);
    sh++;
    size_t dims[3];
    int k = 0;
    for (;;) {
        while (*sh == ' ')
            sh++;
        if (*sh == ')')
            break;
        if (k == 3 || *sh < '0' || *sh > '9')
            return wr_fail(WR_EFORMAT, "'%s': shape must have 1 or 2 "
                           "non-negative dimensions", path);
        errno = 0;
        char *end;
        unsigned long long v = strtoull(sh, &end, 10);
        if (errno == ERANGE || v > SIZE_MAX / 16)
            return wr_fail(WR_EFORMAT, "'%s': shape overflows: dimension "
                           "%.*s times 16 bytes does not fit in size_t (the "
                           "file has %llu bytes)", path,
                           end - sh > 40 ? 40 : (int)(end - sh), sh, file_bytes);
        dims[k++] = (size_t)v;
        sh = end;
        while (*sh == ' ')
            sh++;
        if (*sh == ',')
            sh++;
        else if (*sh != ')')
            return wr_fail(WR_EFORMAT, "'%s': malformed shape", path);
    }
    if (k != 1 && k != 2)
        return wr_fail(WR_EFORMAT, "'%s': array has %d dimensions; 1 or 2 "
                       "expected", path, k);
    *ndim = k;
    shape[0] = dims[0];
    shape[1] = k == 2 ? dims[1] : 1;
    if (shape[1] != 0 && shape[0] > SIZE_MAX / 16 / shape[1])
        return wr_fail(WR_EFORMAT, "'%s': shape overflows: %zu x %zu elements "
                       "do not fit in size_t bytes (the file has %llu bytes)",
                       path, shape[0], shape[1], (unsigned long long)file_bytes);
    return WR_OK;
}

/* The header declares data_offset + shape[0] shape[1] elements of its dtype;
 * refuse a file that cannot hold them before anyone allocates for them.
 * parse_header bounds the product by SIZE_MAX / 16, so nothing overflows. */
static wr_status check_declared(const char *path, wr_dtype t,
                                const size_t shape[2], size_t data_offset,
                                unsigned long long file_bytes)
{
    size_t data = shape[0] * shape[1] * width_of(t) * sizeof(double);
    if (data > SIZE_MAX - data_offset)
        return wr_fail(WR_EFORMAT, "'%s': shape overflows: %zu x %zu %s "
                       "elements after a %zu-byte header do not fit in size_t "
                       "bytes (the file has %llu bytes)", path, shape[0],
                       shape[1], descr_of(t), data_offset, file_bytes);
    size_t declared = data_offset + data;
    if ((unsigned long long)declared > file_bytes)
        return wr_fail(WR_EFORMAT, "'%s': truncated data: the header declares "
                       "%zu bytes (%zu x %zu %s elements after a %zu-byte "
                       "header), the file has %llu bytes", path, declared,
                       shape[0], shape[1], descr_of(t), data_offset, file_bytes);
    return WR_OK;
}

/* Open and parse; leaves fp positioned at the data. */
static wr_status open_npy(const char *path, FILE **fpo, wr_dtype *dtype,
                          int *ndim, size_t shape[2])
{
    unsigned char pre[12];
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return wr_fail(WR_EIO, "cannot open '%s': %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(fp), &st) != 0) {
        int e = errno;
        fclose(fp);
        return wr_fail(WR_EIO, "cannot stat '%s': %s", path, strerror(e));
    }
    if (S_ISDIR(st.st_mode)) {
        fclose(fp);
        return wr_fail(WR_EIO, "cannot read '%s': is a directory", path);
    }
    /* The size check needs a known length: only regular files have one. */
    int regular = S_ISREG(st.st_mode);
    unsigned long long file_bytes = st.st_size > 0 ? (unsigned long long)st.st_size : 0;
    if (fread(pre, 1, 8, fp) != 8 || memcmp(pre, "\x93NUMPY", 6) != 0) {
        int err = ferror(fp);
        fclose(fp);
        if (err)
            return wr_fail(WR_EIO, "cannot read '%s'", path);
        return wr_fail(WR_EFORMAT, "'%s' is not a .npy file (bad magic)", path);
    }
    size_t hlen;
    if (pre[6] == 1) {
        if (fread(pre + 8, 1, 2, fp) != 2)
            goto truncated;
        hlen = pre[8] | (size_t)pre[9] << 8;
    } else if (pre[6] == 2 || pre[6] == 3) {
        if (fread(pre + 8, 1, 4, fp) != 4)
            goto truncated;
        hlen = pre[8] | (size_t)pre[9] << 8 | (size_t)pre[10] << 16 |
               (size_t)pre[11] << 24;
        if (hlen > 1 << 20) {
            fclose(fp);
            return wr_fail(WR_EFORMAT, "'%s': header length %zu is absurd",
                           path, hlen);
        }
    } else {
        fclose(fp);
        return wr_fail(WR_EFORMAT, "'%s': unsupported .npy version %u.%u",
                       path, pre[6], pre[7]);
    }
    char *h = malloc(hlen + 1);
    if (!h) {
        fclose(fp);
        return wr_fail(WR_ENOMEM, "'%s': out of memory", path);
    }
    if (fread(h, 1, hlen, fp) != hlen) {
        free(h);
        goto truncated;
    }
    h[hlen] = '\0';
    if (strlen(h) != hlen) {
        free(h);
        fclose(fp);
        return wr_fail(WR_EFORMAT, "'%s': NUL byte in header", path);
    }
    wr_status s = parse_header(path, h, file_bytes, dtype, ndim, shape);
    free(h);
    if (s == WR_OK && regular)
        s = check_declared(path, *dtype, shape, (pre[6] == 1 ? 10 : 12) + hlen,
                           file_bytes);
    if (s != WR_OK) {
        fclose(fp);
        return s;
    }
    *fpo = fp;
    return WR_OK;
truncated:
    fclose(fp);
    return wr_fail(WR_EFORMAT, "'%s': truncated .npy header", path);
}

wr_status wr_npy_info(const char *path, wr_dtype *dtype, int *ndim,
                      size_t shape[2])
{
    static const char *f = "wr_npy_info";
    FILE *fp;
    WR_TRY(wr_check_ptr(path, f, "path"));
    WR_TRY(wr_check_ptr(dtype, f, "dtype"));
    WR_TRY(wr_check_ptr(ndim, f, "ndim"));
    WR_TRY(wr_check_ptr(shape, f, "shape"));
    WR_TRY(open_npy(path, &fp, dtype, ndim, shape));
    fclose(fp);
    return WR_OK;
}

wr_status wr_npy_read(const char *path, wr_dtype dtype, int *ndim,
                      size_t shape[2], double *data, size_t count)
{
    static const char *f = "wr_npy_read";
    FILE *fp;
    wr_dtype t;
    int nd;
    size_t sh[2];
    WR_TRY(wr_check_ptr(path, f, "path"));
    if (dtype != WR_DTYPE_FLOAT64 && dtype != WR_DTYPE_COMPLEX128)
        return wr_fail(WR_EINVAL, "%s: unknown dtype %d", f, (int)dtype);
    WR_TRY(open_npy(path, &fp, &t, &nd, sh));
    if (t != dtype) {
        fclose(fp);
        return wr_fail(WR_EINVAL, "%s: '%s' holds %s, %s expected", f, path,
                       descr_of(t), descr_of(dtype));
    }
    size_t need = sh[0] * sh[1] * width_of(t);
    if (need > count) {
        fclose(fp);
        return wr_fail(WR_EINVAL, "%s: '%s' has %zu x %zu elements, buffer "
                       "holds %zu doubles", f, path, sh[0], sh[1], count);
    }
    if (need > 0 && !data) {
        fclose(fp);
        return wr_fail(WR_EINVAL, "%s: data is NULL", f);
    }
    if (need && fread(data, sizeof(double), need, fp) != need) {
        fclose(fp);
        return wr_fail(WR_EFORMAT, "'%s': truncated data (%zu doubles "
                       "expected)", path, need);
    }
    int extra = fgetc(fp);
    fclose(fp);
    if (extra != EOF)
        return wr_fail(WR_EFORMAT, "'%s': trailing bytes after the data", path);
    if (ndim)
        *ndim = nd;
    if (shape) {
        shape[0] = sh[0];
        shape[1] = sh[1];
    }
    return WR_OK;
}
