/* `wrinkle analyze-image`: pattern analysis of a grayscale photograph (PGM,
 * P5 8/16 bit or P2) of a wrinkled sheet: Gaussian background subtraction
 * (paper Fig. 2), bilinear resampling onto a polar grid about the drop
 * centre, optionally the integration of a slope image along each ring
 * (--integrate), then the analysis of docs/theory.md Sec. 7 (image.h,
 * analysis.h). */
#include <stdlib.h>
#include <string.h>

#include "report.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void help(FILE *f)
{
    fputs(
"usage: wrinkle analyze-image IMG.pgm --center X,Y --rin PX --rout PX [--json]\n"
"                             [--sigma PX] [--nr N] [--ntheta N]\n"
"                             [--ravg PX] [--integrate] [--kmin K]\n"
"                             [--threshold T] [--split K]\n"
"\n"
"Analyse the wrinkles of a grayscale PGM image in the annulus\n"
"rin <= r <= rout (pixels) about the centre (X, Y) (pixels; x = column,\n"
"y = row from the top, pixel centres at integers; theta from +x toward +y).\n"
"--sigma: width of the Gaussian background filter in pixels (default\n"
"(rout - rin) / 8; 0 disables the subtraction).  --nr: rings (default one\n"
"per pixel, floor(rout - rin) + 1); --ntheta: angles (default the power of\n"
"two >= 2 pi rout, at least 64).  --ravg PX: each ring is the mean of the\n"
"rings r - n .. r + n pixels, n = floor(PX) (the paper's radial averaging\n"
"against noise; default 0).  --integrate: the intensity is the slope\n"
"across the wrinkles (reflected light; wrinkle render --light hoop or\n"
"lamp): each ring is integrated along theta (wr_polar_integrate_theta)\n"
"before the analysis, so that mode k is not weighted by k.  Output as for\n"
"wrinkle analyze, radii in pixels.\n", f);
    report_help(f);
}

struct opts {
    const char *path;
    double cx, cy, rin, rout, sigma, ravg;
    int have_c, have_rin, have_rout, have_sigma, json, integrate;
    long nr, nt;
    wr_analysis_params p;
};

static int parse_center(const char *v, struct opts *o)
{
    if (cli_parse_pair("--center", v, "X,Y", &o->cx, &o->cy))
        return -1;
    o->have_c = 1;
    return 0;
}

static int flag(const char *a, void *user)
{
    struct opts *o = user;
    if (strcmp(a, "--integrate"))
        return 0;
    o->integrate = 1;
    return 1;
}

static int value(const char *a, const char *v, void *user)
{
    struct opts *o = user;
    if (!strcmp(a, "--center"))
        return parse_center(v, o);
    if (!strcmp(a, "--rin")) {
        o->have_rin = 1;
        return cli_parse_double(a, v, &o->rin);
    }
    if (!strcmp(a, "--rout")) {
        o->have_rout = 1;
        return cli_parse_double(a, v, &o->rout);
    }
    if (!strcmp(a, "--sigma")) {
        o->have_sigma = 1;
        return cli_parse_double(a, v, &o->sigma);
    }
    if (!strcmp(a, "--ravg"))
        return cli_parse_double(a, v, &o->ravg);
    if (!strcmp(a, "--nr"))
        return cli_parse_long(a, v, 2, 1L << 20, &o->nr);
    if (!strcmp(a, "--ntheta"))
        return cli_parse_long(a, v, 16, 1L << 22, &o->nt);
    return report_parse_value(a, v, &o->p);
}

static int parse(int argc, char **argv, struct opts *o)
{
    static const cli_command cmd = {"analyze-image", help, flag, value, 0};
    wr_analysis_params_default(&o->p);
    if (cli_parse_args(&cmd, argc, argv, o, &o->json, &o->path) != 0)
        return -1;
    if (!o->path || !o->have_c || !o->have_rin || !o->have_rout) {
        cli_error("analyze-image: IMG.pgm, --center, --rin and --rout are required");
        return -1;
    }
    if (!(o->rin >= 0 && o->rout > o->rin + 1)) {
        cli_error("analyze-image: need 0 <= --rin and --rout > --rin + 1 "
                  "(got %g, %g)", o->rin, o->rout);
        return -1;
    }
    if (!(o->ravg >= 0 && o->ravg <= 1e4)) {
        cli_error("analyze-image: --ravg must be in [0, 1e4] (got %g)", o->ravg);
        return -1;
    }
    if (o->have_sigma && o->sigma < 0) {
        cli_error("analyze-image: --sigma must be >= 0 (got %g)", o->sigma);
        return -1;
    }
    return 0;
}

static long default_ntheta(double rout)
{
    long n = 64;
    while ((double)n < 2 * M_PI * rout && n < (1L << 22))
        n *= 2;
    return n;
}

int cmd_analyze_image(int argc, char **argv)
{
    struct opts o;
    memset(&o, 0, sizeof o);
    if (parse(argc, argv, &o))
        return CLI_EXIT_USAGE;
    wr_pgm_info in;
    wr_status s = wr_pgm_read(o.path, &in, NULL, 0);
    if (s)
        return cli_lib_error("analyze-image", s);
    size_t npx = in.width * in.height;
    size_t nr = o.nr ? (size_t)o.nr : (size_t)(o.rout - o.rin) + 1;
    size_t nt = o.nt ? (size_t)o.nt : (size_t)default_ntheta(o.rout);
    double sigma = o.have_sigma ? o.sigma : (o.rout - o.rin) / 8;
    double *img = malloc(npx * sizeof *img), *r = malloc(nr * sizeof *r);
    double *polar = malloc(nr * nt * sizeof *polar);
    int rc = CLI_EXIT_FAIL;
    if (!img || !r || !polar) {
        cli_error("analyze-image: out of memory");
        goto out;
    }
    for (size_t i = 0; i < nr; i++)
        r[i] = o.rin + (o.rout - o.rin) * (double)i / (double)(nr - 1);
    if ((s = wr_pgm_read(o.path, &in, img, npx)) ||
        (sigma > 0 &&
         (s = wr_image_subtract_background(img, in.width, in.height, sigma, img))) ||
        (s = wr_image_to_polar_mean(img, in.width, in.height, o.cx, o.cy, r,
                                    nr, nt, o.ravg, polar))) {
        rc = cli_lib_error("analyze-image", s);
        goto out;
    }
    if (r[0] == 0) /* the analysis needs r > 0: the centre is one point */
        r[0] = 1e-3 * (r[1] - r[0]);
    if (o.integrate && (s = wr_polar_integrate_theta(polar, nr, nt, r, polar))) {
        rc = cli_lib_error("analyze-image", s);
        goto out;
    }
    rc = report_analysis("analyze-image", polar, r, nr, nt, &o.p, o.json);
out:
    free(img);
    free(r);
    free(polar);
    return rc;
}
