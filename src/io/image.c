/* Grayscale images (image.h; paper Fig. 2 and SI Sec. 7B; docs/theory.md
 * Sec. 7): strict PGM (P5/P2) decoding and P5 writing, the Gaussian filter
 * (blur) and background subtraction, and bilinear resampling onto a polar
 * grid about a centre.
 * The header is checked against the bytes that follow it (width x height
 * samples must fit) even when only the header is asked for, so a caller
 * never allocates for an image the file cannot hold. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "internal.h"

#define PGM_MAX_PIXELS ((size_t)1 << 28)
#define PGM_MAX_FILE ((size_t)1 << 31)

typedef struct pgm_cur {
    const unsigned char *b;
    size_t len, pos;
} pgm_cur;

static int is_ws(unsigned char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' ||
           c == '\f';
}

/* Skip whitespace and comments; return the number of bytes skipped. */
static size_t skip_ws(pgm_cur *c)
{
    size_t start = c->pos;
    while (c->pos < c->len) {
        unsigned char ch = c->b[c->pos];
        if (is_ws(ch)) {
            c->pos++;
        } else if (ch == '#') {
            while (c->pos < c->len && c->b[c->pos] != '\n' && c->b[c->pos] != '\r')
                c->pos++;
        } else {
            break;
        }
    }
    return c->pos - start;
}

/* Unsigned decimal field `what` (must be preceded by whitespace). */
static wr_status read_uint(pgm_cur *c, const char *what, unsigned long max,
                           unsigned long *out)
{
    const char *fn = "wr_pgm_decode";
    if (skip_ws(c) == 0 && c->pos < c->len)
        return wr_fail(WR_EFORMAT, "%s: missing whitespace before %s at byte %zu",
                       fn, what, c->pos);
    if (c->pos >= c->len)
        return wr_fail(WR_EFORMAT, "%s: header truncated: %s missing", fn, what);
    unsigned char ch = c->b[c->pos];
    if (ch == '-' || ch == '+')
        return wr_fail(WR_EFORMAT, "%s: %s at byte %zu has a sign", fn, what,
                       c->pos);
    if (ch < '0' || ch > '9')
        return wr_fail(WR_EFORMAT, "%s: %s at byte %zu is not a decimal number "
                       "(found byte 0x%02x)", fn, what, c->pos, ch);
    unsigned long v = 0;
    size_t start = c->pos;
    while (c->pos < c->len && c->b[c->pos] >= '0' && c->b[c->pos] <= '9') {
        v = v * 10 + (unsigned long)(c->b[c->pos] - '0');
        if (v > max)
            return wr_fail(WR_EFORMAT, "%s: %s at byte %zu exceeds %lu", fn,
                           what, start, max);
        c->pos++;
    }
    if (c->pos < c->len && !is_ws(c->b[c->pos]) && c->b[c->pos] != '#')
        return wr_fail(WR_EFORMAT, "%s: %s at byte %zu is followed by byte 0x%02x "
                       "instead of whitespace", fn, what, start, c->b[c->pos]);
    *out = v;
    return WR_OK;
}

static wr_status parse_magic(const pgm_cur *c, int *plain)
{
    const char *fn = "wr_pgm_decode";
    if (c->len < 2)
        return wr_fail(WR_EFORMAT, "%s: %zu bytes: too short for a PGM header",
                       fn, c->len);
    if (c->b[0] == 'P' && (c->b[1] == '5' || c->b[1] == '2')) {
        *plain = c->b[1] == '2';
        return WR_OK;
    }
    if (c->b[0] == 'P' && c->b[1] >= '1' && c->b[1] <= '7' && c->b[1] != '5' &&
        c->b[1] != '2') {
        static const char *kind[] = {"", "plain PBM (bitmap)", "",
                                     "plain PPM (colour)", "PBM (bitmap)", "",
                                     "PPM (colour)", "PAM"};
        return wr_fail(WR_EFORMAT, "%s: magic 'P%c' is a %s file; only "
                       "grayscale PGM (P5, P2) is supported", fn, c->b[1],
                       kind[c->b[1] - '0']);
    }
    return wr_fail(WR_EFORMAT, "%s: not a PGM file: magic bytes 0x%02x 0x%02x "
                   "(expected 'P5' or 'P2')", fn, c->b[0], c->b[1]);
}

/* Refuse a header that declares more pixel data than the file holds, before
 * any caller sizes a buffer by it: binary samples take 1 or 2 bytes, plain
 * ones at least 2 (a separator and a digit).  w h <= 2^28, so no overflow. */
static wr_status check_declared(const pgm_cur *c, unsigned long w,
                                unsigned long h, unsigned long mv, int plain)
{
    const char *fn = "wr_pgm_decode";
    size_t n = (size_t)w * (size_t)h, have = c->len - c->pos;
    size_t bps = plain ? 2 : mv > 255 ? 2 : 1, need = n * bps;
    if (have >= need)
        return WR_OK;
    if (plain)
        return wr_fail(WR_EFORMAT, "%s: pixel data truncated: %zu plain "
                       "samples need at least %zu bytes, found %zu: the header "
                       "declares at least %zu bytes (%lu x %lu pixels after a "
                       "%zu-byte header), the file has %zu bytes", fn, n, need,
                       have, c->pos + need, w, h, c->pos, c->len);
    return wr_fail(WR_EFORMAT, "%s: pixel data truncated: expected %zu bytes, "
                   "found %zu: the header declares %zu bytes (%lu x %lu pixels "
                   "of %zu byte%s after a %zu-byte header), the file has %zu "
                   "bytes", fn, need, have, c->pos + need, w, h, bps,
                   bps == 1 ? "" : "s", c->pos, c->len);
}

static wr_status parse_header(pgm_cur *c, wr_pgm_info *info)
{
    const char *fn = "wr_pgm_decode";
    int plain = 0;
    WR_TRY(parse_magic(c, &plain));
    c->pos = 2;
    unsigned long w, h, mv;
    WR_TRY(read_uint(c, "width", PGM_MAX_PIXELS, &w));
    WR_TRY(read_uint(c, "height", PGM_MAX_PIXELS, &h));
    WR_TRY(read_uint(c, "maxval", 65535, &mv));
    if (w == 0 || h == 0)
        return wr_fail(WR_EFORMAT, "%s: image size %lu x %lu is empty", fn, w, h);
    if ((size_t)w > PGM_MAX_PIXELS / (size_t)h) /* no product that can wrap */
        return wr_fail(WR_EFORMAT, "%s: image size %lu x %lu exceeds 2^28 pixels",
                       fn, w, h);
    if (mv == 0)
        return wr_fail(WR_EFORMAT, "%s: maxval is 0 (must be 1..65535)", fn);
    if (c->pos >= c->len)
        return wr_fail(WR_EFORMAT, "%s: no pixel data after the header", fn);
    if (!plain) {
        if (!is_ws(c->b[c->pos]))
            return wr_fail(WR_EFORMAT, "%s: maxval must be followed by one "
                           "whitespace byte (found 0x%02x at byte %zu)", fn,
                           c->b[c->pos], c->pos);
        c->pos++; /* exactly one separator */
    }
    WR_TRY(check_declared(c, w, h, mv, plain));
    info->width = w;
    info->height = h;
    info->maxval = (unsigned)mv;
    info->plain = plain;
    return WR_OK;
}

static wr_status sample_check(unsigned long v, const wr_pgm_info *in, size_t q)
{
    if (v > in->maxval)
        return wr_fail(WR_EFORMAT, "wr_pgm_decode: sample %lu at (x = %zu, y = %zu) "
                       "exceeds maxval %u", v, q % in->width, q / in->width,
                       in->maxval);
    return WR_OK;
}

static wr_status decode_binary(pgm_cur *c, const wr_pgm_info *in, double *data)
{
    size_t n = in->width * in->height, bps = in->maxval > 255 ? 2 : 1;
    size_t have = c->len - c->pos;
    if (have < n * bps)
        return wr_fail(WR_EFORMAT, "wr_pgm_decode: pixel data truncated: expected "
                       "%zu bytes, found %zu", n * bps, have);
    if (have > n * bps)
        return wr_fail(WR_EFORMAT, "wr_pgm_decode: %zu bytes after the pixel data "
                       "(multi-image PGM is not supported)", have - n * bps);
    const unsigned char *p = c->b + c->pos;
    for (size_t q = 0; q < n; q++) {
        unsigned long v = bps == 2 ? ((unsigned long)p[2 * q] << 8) | p[2 * q + 1]
                                   : p[q];
        WR_TRY(sample_check(v, in, q));
        data[q] = (double)v / in->maxval;
    }
    return WR_OK;
}

static wr_status decode_plain(pgm_cur *c, const wr_pgm_info *in, double *data)
{
    size_t n = in->width * in->height;
    for (size_t q = 0; q < n; q++) {
        unsigned long v;
        wr_status s = read_uint(c, "sample", 65535, &v);
        if (s != WR_OK) {
            if (c->pos >= c->len)
                return wr_fail(WR_EFORMAT, "wr_pgm_decode: pixel data truncated: "
                               "%zu of %zu samples", q, n);
            return s;
        }
        WR_TRY(sample_check(v, in, q));
        data[q] = (double)v / in->maxval;
    }
    skip_ws(c);
    if (c->pos < c->len)
        return wr_fail(WR_EFORMAT, "wr_pgm_decode: %zu bytes after the pixel data "
                       "(multi-image PGM is not supported)", c->len - c->pos);
    return WR_OK;
}

wr_status wr_pgm_decode(const void *buf, size_t len, wr_pgm_info *info,
                        double *data, size_t count)
{
    const char *fn = "wr_pgm_decode";
    WR_TRY(wr_check_ptr(buf, fn, "buf"));
    WR_TRY(wr_check_ptr(info, fn, "info"));
    pgm_cur c = {buf, len, 0};
    wr_pgm_info in;
    WR_TRY(parse_header(&c, &in));
    *info = in;
    if (!data) {
        if (count != 0)
            return wr_fail(WR_EINVAL, "%s: data is NULL but count = %zu", fn, count);
        return WR_OK;
    }
    if (count < in.width * in.height)
        return wr_fail(WR_EINVAL, "%s: count = %zu < width x height = %zu x %zu",
                       fn, count, in.width, in.height);
    return in.plain ? decode_plain(&c, &in, data) : decode_binary(&c, &in, data);
}

wr_status wr_pgm_read(const char *path, wr_pgm_info *info, double *data,
                      size_t count)
{
    const char *fn = "wr_pgm_read";
    WR_TRY(wr_check_ptr(path, fn, "path"));
    WR_TRY(wr_check_ptr(info, fn, "info"));
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return wr_fail(WR_EIO, "%s: cannot open '%s': %s", fn, path, strerror(errno));
    size_t cap = 1 << 16, len = 0;
    unsigned char *b = malloc(cap);
    wr_status s = WR_OK;
    while (b) {
        if (len == cap) {
            if (cap >= PGM_MAX_FILE) {
                s = wr_fail(WR_EFORMAT, "%s: '%s' is larger than 2^31 bytes", fn, path);
                break;
            }
            unsigned char *nb = realloc(b, cap * 2);
            if (!nb)
                break;
            b = nb;
            cap *= 2;
        }
        size_t got = fread(b + len, 1, cap - len, fp);
        len += got;
        if (got == 0) {
            if (ferror(fp))
                s = wr_fail(WR_EIO, "%s: read error on '%s'", fn, path);
            break;
        }
    }
    fclose(fp);
    if (!b)
        return wr_fail(WR_ENOMEM, "%s: out of memory reading '%s'", fn, path);
    if (s == WR_OK && len == cap && cap >= PGM_MAX_FILE)
        s = wr_fail(WR_EFORMAT, "%s: '%s' is larger than 2^31 bytes", fn, path);
    if (s == WR_OK) {
        s = wr_pgm_decode(b, len, info, data, count);
        if (s != WR_OK) {
            char msg[400];
            snprintf(msg, sizeof msg, "%s", wr_last_error());
            wr_fail(s, "%s: '%s': %s", fn, path, msg);
        }
    }
    free(b);
    return s;
}

wr_status wr_pgm_write(const char *path, size_t width, size_t height,
                       unsigned maxval, const double *img)
{
    const char *fn = "wr_pgm_write";
    WR_TRY(wr_check_ptr(path, fn, "path"));
    WR_TRY(wr_check_ptr(img, fn, "img"));
    if (width == 0 || height == 0 || width > PGM_MAX_PIXELS / height)
        return wr_fail(WR_EINVAL, "%s: size %zu x %zu must be >= 1 and <= 2^28 "
                       "pixels", fn, width, height);
    if (maxval < 1 || maxval > 65535)
        return wr_fail(WR_EINVAL, "%s: maxval = %u must be in 1..65535", fn, maxval);
    size_t n = width * height;
    for (size_t q = 0; q < n; q++)
        if (isnan(img[q]))
            return wr_fail(WR_EINVAL, "%s: img[%zu][%zu] is NaN", fn, q / width,
                           q % width);
    wr_atomic_file af;
    WR_TRY(wr_atomic_open(&af, path));
    fprintf(af.fp, "P5\n%zu %zu\n%u\n", width, height, maxval);
    for (size_t q = 0; q < n; q++) {
        double v = img[q] < 0 ? 0 : img[q] > 1 ? 1 : img[q];
        unsigned long s = (unsigned long)lround(v * maxval);
        if (maxval > 255)
            fputc((int)(s >> 8), af.fp);
        fputc((int)(s & 255), af.fp);
    }
    return wr_atomic_commit(&af);
}

/* Mirror index into [0, n) (half-sample symmetric, period 2n). */
static size_t mirror(long i, size_t n)
{
    long p = 2 * (long)n;
    long k = i % p;
    if (k < 0)
        k += p;
    return (size_t)(k < (long)n ? k : p - 1 - k);
}

/* y[k*stride] = sum_t g[|t|] x[mirror(k+t)*stride], k < n. */
static void gauss_line(const double *x, size_t n, size_t stride,
                       const double *g, long rad, double *y)
{
    for (size_t k = 0; k < n; k++) {
        double s = g[0] * x[k * stride];
        for (long t = 1; t <= rad; t++)
            s += g[t] * (x[mirror((long)k + t, n) * stride] +
                         x[mirror((long)k - t, n) * stride]);
        y[k] = s;
    }
}

/* Check an image's size and samples for function fn. */
static wr_status check_image(const char *fn, const double *img, size_t width,
                             size_t height, double sigma_px)
{
    if (width == 0 || height == 0 || width > PGM_MAX_PIXELS / height)
        return wr_fail(WR_EINVAL, "%s: size %zu x %zu must be >= 1 and <= 2^28 "
                       "pixels", fn, width, height);
    if (!(sigma_px > 0 && sigma_px <= 1e5))
        return wr_fail(WR_EINVAL, "%s: sigma_px = %g must be in (0, 1e5]", fn,
                       sigma_px);
    size_t n = width * height;
    for (size_t q = 0; q < n; q++)
        if (!isfinite(img[q]))
            return wr_fail(WR_EINVAL, "%s: img[%zu][%zu] = %g is not finite", fn,
                           q / width, q % width, img[q]);
    return WR_OK;
}

/* blur = G_sigma * img (blur may equal img), checked by the caller. */
static wr_status gauss_blur(const char *fn, const double *img, size_t width,
                            size_t height, double sigma_px, double *blur)
{
    long rad = (long)ceil(4 * sigma_px);
    size_t line = width > height ? width : height;
    double *g = malloc(((size_t)rad + 1) * sizeof *g);
    double *tmp = malloc(line * sizeof *tmp);
    if (!g || !tmp) {
        free(g);
        free(tmp);
        return wr_fail(WR_ENOMEM, "%s: out of memory", fn);
    }
    double sum = 0;
    for (long t = 0; t <= rad; t++) {
        g[t] = exp(-0.5 * (double)(t * t) / (sigma_px * sigma_px));
        sum += t ? 2 * g[t] : g[t];
    }
    for (long t = 0; t <= rad; t++)
        g[t] /= sum;
    for (size_t y = 0; y < height; y++) {
        gauss_line(img + y * width, width, 1, g, rad, tmp);
        memcpy(blur + y * width, tmp, width * sizeof *tmp);
    }
    for (size_t x = 0; x < width; x++) {
        gauss_line(blur + x, height, width, g, rad, tmp);
        for (size_t y = 0; y < height; y++)
            blur[y * width + x] = tmp[y];
    }
    free(g);
    free(tmp);
    return WR_OK;
}

wr_status wr_image_blur(const double *img, size_t width, size_t height,
                        double sigma_px, double *out)
{
    const char *fn = "wr_image_blur";
    WR_TRY(wr_check_ptr(img, fn, "img"));
    WR_TRY(wr_check_ptr(out, fn, "out"));
    WR_TRY(check_image(fn, img, width, height, sigma_px));
    return gauss_blur(fn, img, width, height, sigma_px, out);
}

wr_status wr_image_subtract_background(const double *img, size_t width,
                                       size_t height, double sigma_px,
                                       double *out)
{
    const char *fn = "wr_image_subtract_background";
    WR_TRY(wr_check_ptr(img, fn, "img"));
    WR_TRY(wr_check_ptr(out, fn, "out"));
    WR_TRY(check_image(fn, img, width, height, sigma_px));
    size_t n = width * height;
    double *blur = malloc(n * sizeof *blur);
    if (!blur)
        return wr_fail(WR_ENOMEM, "%s: out of memory", fn);
    wr_status s = gauss_blur(fn, img, width, height, sigma_px, blur);
    if (s == WR_OK)
        for (size_t q = 0; q < n; q++)
            out[q] = img[q] - blur[q];
    free(blur);
    return s;
}

static double bilinear(const double *img, size_t w, size_t h, double x, double y)
{
    size_t x0 = (size_t)floor(x), y0 = (size_t)floor(y);
    if (x0 >= w - 1)
        x0 = w > 1 ? w - 2 : 0;
    if (y0 >= h - 1)
        y0 = h > 1 ? h - 2 : 0;
    double fx = w > 1 ? x - (double)x0 : 0, fy = h > 1 ? y - (double)y0 : 0;
    size_t x1 = w > 1 ? x0 + 1 : x0, y1 = h > 1 ? y0 + 1 : y0;
    return (1 - fy) * ((1 - fx) * img[y0 * w + x0] + fx * img[y0 * w + x1]) +
           fy * ((1 - fx) * img[y1 * w + x0] + fx * img[y1 * w + x1]);
}

/* Checks shared by the polar resamplers. */
static wr_status check_polar(const char *fn, const double *img, size_t width,
                             size_t height, double cx, double cy,
                             const double *r_px, size_t nr, size_t ntheta,
                             const double *out)
{
    WR_TRY(wr_check_ptr(img, fn, "img"));
    WR_TRY(wr_check_ptr(r_px, fn, "r_px"));
    WR_TRY(wr_check_ptr(out, fn, "out"));
    WR_TRY(wr_check_finite(cx, fn, "cx"));
    WR_TRY(wr_check_finite(cy, fn, "cy"));
    if (width == 0 || height == 0 || width > PGM_MAX_PIXELS / height)
        return wr_fail(WR_EINVAL, "%s: size %zu x %zu must be >= 1 and <= 2^28 "
                       "pixels", fn, width, height);
    if (nr == 0 || ntheta == 0 || ntheta > ((size_t)1 << 24))
        return wr_fail(WR_EINVAL, "%s: nr = %zu, ntheta = %zu must be >= 1 "
                       "(ntheta <= 2^24)", fn, nr, ntheta);
    for (size_t i = 0; i < nr; i++) {
        if (!isfinite(r_px[i]) || r_px[i] < 0 || (i > 0 && !(r_px[i] > r_px[i - 1])))
            return wr_fail(WR_EINVAL, "%s: r_px[%zu] = %g: radii must be finite, "
                           ">= 0 and strictly increasing", fn, i, r_px[i]);
    }
    return WR_OK;
}

/* out[j] = img at radius rho about (cx, cy), theta_j = 2 pi j / ntheta
 * (add: accumulate w times the samples instead); WR_EDOMAIN outside. */
static wr_status sample_ring(const char *fn, const double *img, size_t width,
                             size_t height, double cx, double cy,
                             const double *r_px, size_t i, long t,
                             size_t ntheta, double w, double *out)
{
    const double rho = r_px[i] + (double)t;
    const double eps = 1e-9;
    for (size_t j = 0; j < ntheta; j++) {
        double th = 2 * M_PI * (double)j / (double)ntheta;
        double x = cx + rho * cos(th), y = cy + rho * sin(th);
        if (x < -eps || y < -eps || x > (double)(width - 1) + eps ||
            y > (double)(height - 1) + eps) {
            if (t)
                return wr_fail(WR_EDOMAIN, "%s: ring r_px[%zu] = %g averaged "
                               "out to %g px about (%g, %g) leaves the %zu x "
                               "%zu image at theta = %g", fn, i, r_px[i], rho,
                               cx, cy, width, height, th);
            return wr_fail(WR_EDOMAIN, "%s: radius r_px[%zu] = %g about "
                           "(%g, %g) leaves the %zu x %zu image at theta = %g",
                           fn, i, rho, cx, cy, width, height, th);
        }
        x = x < 0 ? 0 : x;
        y = y < 0 ? 0 : y;
        out[j] += w * bilinear(img, width, height, x, y);
    }
    return WR_OK;
}

static wr_status polar_mean(const char *fn, const double *img, size_t width,
                            size_t height, double cx, double cy,
                            const double *r_px, size_t nr, size_t ntheta,
                            double half_px, double *out)
{
    WR_TRY(check_polar(fn, img, width, height, cx, cy, r_px, nr, ntheta, out));
    if (!(isfinite(half_px) && half_px >= 0 && half_px <= 1e4))
        return wr_fail(WR_EINVAL, "%s: half_px = %g must be in [0, 1e4]", fn,
                       half_px);
    long nh = (long)floor(half_px);
    double w = 1.0 / (double)(2 * nh + 1);
    for (size_t i = 0; i < nr; i++) {
        if (r_px[i] - (double)nh < 0)
            return wr_fail(WR_EDOMAIN, "%s: ring %zu at %g px averaged over "
                           "+-%ld px reaches below r = 0", fn, i, r_px[i], nh);
        double *row = out + i * ntheta;
        memset(row, 0, ntheta * sizeof *row);
        for (long t = -nh; t <= nh; t++)
            WR_TRY(sample_ring(fn, img, width, height, cx, cy, r_px, i, t,
                               ntheta, w, row));
    }
    return WR_OK;
}

wr_status wr_image_to_polar(const double *img, size_t width, size_t height,
                            double cx, double cy, const double *r_px, size_t nr,
                            size_t ntheta, double *out)
{
    return polar_mean("wr_image_to_polar", img, width, height, cx, cy, r_px,
                      nr, ntheta, 0, out);
}

wr_status wr_image_to_polar_mean(const double *img, size_t width,
                                 size_t height, double cx, double cy,
                                 const double *r_px, size_t nr, size_t ntheta,
                                 double half_px, double *out)
{
    return polar_mean("wr_image_to_polar_mean", img, width, height, cx, cy,
                      r_px, nr, ntheta, half_px, out);
}
