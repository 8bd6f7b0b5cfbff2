/* `wrinkle render`: a synthetic photograph (PGM) of a relaxed sheet: the
 * reflected-light image of the run's zeta (wr_image_render, image.h: the
 * slope across the wrinkles, one lamp's slope, the tilt, or the height),
 * with the drop dark, a lighting gradient, blur and noise; it prints the
 * geometry and the `wrinkle analyze-image` line that reads it back
 * (docs/experiments.md). */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The radial averaging (pixels) of the suggested analyze-image line. */
#define RAVG 4

static void help(FILE *f)
{
    char lights[64];
    CLI_NAMES(lights, light, wr_light);
    fprintf(f,
"usage: wrinkle render RUN_DIR --out IMG.pgm [--json] [--px N] [--view R]\n"
"                      [--center X,Y] [--light %s]\n"
"                      [--light-angle DEG] [--contrast C] [--background B]\n"
"                      [--dark D] [--gradient G] [--gradient-angle DEG]\n"
"                      [--blur PX] [--noise A] [--seed K] [--maxval M]\n"
"\n"
"Draw a synthetic photograph of the relaxed sheet in RUN_DIR (zeta.npy and\n"
"radii.npy, as written by wrinkle relax) as a PGM of N x N pixels (--px,\n"
"default 768) showing -R <= x, y <= R about the centre (--view R in the\n"
"run's units, R_in; default the outermost radius), the drop's centre at\n"
"pixel (X, Y) (--center; default the image's middle).  Intensity (image.h,\n"
"docs/experiments.md): I = B g (1 + C S / max|S|) on the sheet, D g inside\n"
"the drop (r < R_in), B g beyond the field; S by --light: hoop (default,\n"
"the slope across the radial wrinkles, (1/r) dzeta/dtheta), lamp (the\n"
"slope along one lamp's direction, --light-angle DEG from +x toward +y),\n"
"tilt (minus the squared slope: two bright bands per wrinkle) or height\n"
"(zeta, the simulations' grayscale maps); g = 1 + G (distance along\n"
"--gradient-angle DEG from the image's middle) / image size.  Defaults:\n"
"C 0.4, B 0.5, D 0.08, G 0.3 at 28.6 degrees, then a Gaussian blur of PX\n"
"pixels (1; 0: none), white noise of rms A (0.02; seeded by K, 1), clipped\n"
"to [0, 1] and written with maxval M (255: 8 bit; up to 65535: 16 bit).\n"
"Prints the geometry and the analyze-image command that reads the image\n"
"back: the annulus clear of the drop's blurred edge and of the image's\n"
"edge, radial averaging over +-4 pixels, --integrate for hoop and lamp\n"
"light, --kmin a quarter of the wrinkle number at the drop's edge (what\n"
"one counts on the photograph).\n", lights);
}

struct opts {
    const char *path, *out;
    int json, have_c, have_view;
    long px, maxval;
    double view, cx, cy, light_deg, grad_deg;
    wr_render_params p;
};

static int parse_center(const char *v, struct opts *o)
{
    if (cli_parse_pair("--center", v, "X,Y", &o->cx, &o->cy))
        return -1;
    o->have_c = 1;
    return 0;
}

static int value(const char *a, const char *v, void *user)
{
    struct opts *o = user;
    wr_render_params *p = &o->p;
    if (!strcmp(a, "--out")) {
        o->out = v;
        return 0;
    }
    if (!strcmp(a, "--px"))
        return cli_parse_long(a, v, 8, 16384, &o->px);
    if (!strcmp(a, "--maxval"))
        return cli_parse_long(a, v, 1, 65535, &o->maxval);
    if (!strcmp(a, "--center"))
        return parse_center(v, o);
    if (!strcmp(a, "--view")) {
        o->have_view = 1;
        return cli_parse_double(a, v, &o->view);
    }
    if (!strcmp(a, "--light"))
        return cli_parse_name(a, wr_light_from_name(v, &p->light));
    if (!strcmp(a, "--seed")) {
        long s;
        if (cli_parse_long(a, v, 0, 2147483647L, &s))
            return -1;
        p->seed = (unsigned long long)s;
        return 0;
    }
    static const struct {
        const char *name;
        size_t off;
    } num[] = {
        {"--light-angle", offsetof(struct opts, light_deg)},
        {"--gradient-angle", offsetof(struct opts, grad_deg)},
        {"--contrast", offsetof(struct opts, p.contrast)},
        {"--background", offsetof(struct opts, p.background)},
        {"--dark", offsetof(struct opts, p.dark)},
        {"--gradient", offsetof(struct opts, p.gradient)},
        {"--blur", offsetof(struct opts, p.blur_px)},
        {"--noise", offsetof(struct opts, p.noise)},
    };
    for (size_t k = 0; k < sizeof num / sizeof num[0]; k++)
        if (!strcmp(a, num[k].name))
            return cli_parse_double(a, v, (double *)((char *)o + num[k].off));
    return 1;
}

static int parse(int argc, char **argv, struct opts *o)
{
    static const cli_command cmd = {"render", help, NULL, value, 0};
    wr_render_params_default(&o->p);
    o->px = 768;
    o->maxval = 255;
    o->light_deg = 0;
    o->grad_deg = o->p.gradient_angle * 180 / M_PI;
    if (cli_parse_args(&cmd, argc, argv, o, &o->json, &o->path) != 0)
        return -1;
    if (!o->path || !o->out) {
        cli_error("render: RUN_DIR and --out IMG.pgm are required");
        return -1;
    }
    if (o->have_view && !(o->view > 0)) {
        cli_error("render: --view must be > 0 (got %g)", o->view);
        return -1;
    }
    return cli_check_out_file("render", "--out", o->out);
}

/* RUN_DIR/name as a float64 .npy of ndim dimensions: malloc'd data and its
 * shape (shape[1] = 1 for 1-D). */
static int load_npy(const char *dir, const char *name, int ndim, double **data,
                    size_t shape[2])
{
    char *path = cli_join(dir, name);
    wr_dtype dt = WR_DTYPE_FLOAT64;
    int nd = 0, rc = CLI_EXIT_FAIL;
    wr_status s;
    *data = NULL;
    if (!path) {
        cli_error("render: out of memory");
        return rc;
    }
    if ((s = wr_npy_info(path, &dt, &nd, shape))) {
        rc = cli_lib_error("render", s);
    } else if (dt != WR_DTYPE_FLOAT64 || nd != ndim) {
        cli_error("render: '%s' must be a %d-D float64 array", path, ndim);
    } else if (!(*data = malloc((shape[0] * shape[1] + 1) * sizeof **data))) {
        cli_error("render: out of memory for '%s'", path);
    } else if ((s = wr_npy_read(path, WR_DTYPE_FLOAT64, &nd, shape, *data,
                                shape[0] * shape[1]))) {
        rc = cli_lib_error("render", s);
    } else {
        rc = CLI_EXIT_OK;
    }
    if (rc != CLI_EXIT_OK) {
        free(*data);
        *data = NULL;
    }
    free(path);
    return rc;
}

/* The dominant azimuthal mode k >= 3 of one ring (direct DFT): the
 * wrinkle number one counts at the drop's edge on the photograph. */
static long ring_mode(const double *f, size_t nt)
{
    long best = 0;
    double pmax = 0;
    for (size_t k = 3; 2 * k < nt; k++) {
        double c = 0, s = 0;
        for (size_t j = 0; j < nt; j++) {
            double a = 2 * M_PI * (double)(k * j % nt) / (double)nt;
            c += f[j] * cos(a);
            s += f[j] * sin(a);
        }
        if (c * c + s * s > pmax) {
            pmax = c * c + s * s;
            best = (long)k;
        }
    }
    return best;
}

static void print_result(const struct opts *o, const double *r, size_t nr,
                         double rin, double rout, long kmin)
{
    const wr_render_params *p = &o->p;
    const char *light = wr_light_name(p->light);
    int integ = p->light == WR_LIGHT_HOOP || p->light == WR_LIGHT_LAMP;
    if (o->json) {
        printf("{\"out\": ");
        json_string(stdout, o->out);
        printf(", \"width\": %zu, \"height\": %zu, \"maxval\": %ld, "
               "\"center\": [%.17g, %.17g], \"scale\": %.17g, \"light\": ",
               p->width, p->height, o->maxval, p->cx, p->cy, p->scale);
        json_string(stdout, light);
        printf(", \"light_angle_deg\": %.17g, \"contrast\": %.17g, "
               "\"background\": %.17g, \"dark\": %.17g, \"gradient\": %.17g, "
               "\"gradient_angle_deg\": %.17g, \"blur_px\": %.17g, "
               "\"noise\": %.17g, \"seed\": %llu, \"r_in_px\": %.17g, "
               "\"r_field_px\": %.17g, \"analyze_rin\": %.17g, "
               "\"analyze_rout\": %.17g, \"analyze_ravg\": %d, "
               "\"analyze_kmin\": %ld, \"integrate\": %s}\n",
               o->light_deg, p->contrast, p->background, p->dark, p->gradient,
               o->grad_deg, p->blur_px, p->noise, p->seed, r[0] * p->scale,
               r[nr - 1] * p->scale, rin, rout, RAVG, kmin,
               integ ? "true" : "false");
        return;
    }
    printf("render: %s, %zu x %zu pixels (maxval %ld), centre (%g, %g), "
           "%g pixels per unit of r\n", o->out, p->width, p->height, o->maxval,
           p->cx, p->cy, p->scale);
    printf("  light %s", light);
    if (p->light == WR_LIGHT_LAMP)
        printf(" from %g deg", o->light_deg);
    printf(", contrast %g, background %g (gradient %g toward %g deg), dark %g, "
           "blur %g px, noise %g (seed %llu)\n", p->contrast, p->background,
           p->gradient, o->grad_deg, p->dark, p->blur_px, p->noise, p->seed);
    printf("  drop edge r = %g -> %g px; field to r = %g -> %g px\n", r[0],
           r[0] * p->scale, r[nr - 1], r[nr - 1] * p->scale);
    printf("analyse with (then --rout at its L_fit, docs/experiments.md):\n"
           "  wrinkle analyze-image %s --center %g,%g --rin %g --rout %g "
           "--ravg %d%s --kmin %ld\n", o->out, p->cx, p->cy, rin, rout, RAVG,
           integ ? " --integrate" : "", kmin);
}

int cmd_render(int argc, char **argv)
{
    struct opts o;
    memset(&o, 0, sizeof o);
    if (parse(argc, argv, &o))
        return CLI_EXIT_USAGE;
    double *zeta = NULL, *r = NULL, *img = NULL;
    size_t zs[2], rs[2];
    int rc = load_npy(o.path, "zeta.npy", 2, &zeta, zs);
    if (!rc)
        rc = load_npy(o.path, "radii.npy", 1, &r, rs);
    if (!rc && rs[0] != zs[0]) {
        cli_error("render: '%s' has %zu radii for %zu rings", o.path, rs[0],
                  zs[0]);
        rc = CLI_EXIT_FAIL;
    }
    if (rc)
        goto out;
    wr_render_params *p = &o.p;
    size_t nr = zs[0], nt = zs[1];
    double view = o.have_view ? o.view : r[nr - 1];
    p->width = p->height = (size_t)o.px;
    p->scale = 0.5 * (double)(o.px - 1) / view;
    p->cx = o.have_c ? o.cx : 0.5 * (double)(o.px - 1);
    p->cy = o.have_c ? o.cy : 0.5 * (double)(o.px - 1);
    p->light_angle = o.light_deg * M_PI / 180;
    p->gradient_angle = o.grad_deg * M_PI / 180;
    /* the annulus to analyse with --ravg RAVG: clear of the drop's blurred
     * edge, inside the image and the field */
    double edge = fmin(fmin(p->cx, (double)(o.px - 1) - p->cx),
                       fmin(p->cy, (double)(o.px - 1) - p->cy));
    double rin = ceil(r[0] * p->scale + 3 * p->blur_px + 2 + RAVG);
    double rout = floor(fmin(r[nr - 1] * p->scale, edge - 1 - RAVG));
    img = malloc(p->width * p->height * sizeof *img);
    if (!img) {
        cli_error("render: out of memory");
        rc = CLI_EXIT_FAIL;
        goto out;
    }
    wr_status s = wr_image_render(zeta, nr, nt, r, p, img);
    if (!s)
        s = wr_pgm_write(o.out, p->width, p->height, (unsigned)o.maxval, img);
    if (s) {
        rc = cli_lib_error("render", s);
        goto out;
    }
    if (!(rout > rin + 1))
        fprintf(stderr, "wrinkle: render: warning: no annulus to analyse "
                "between the drop (%g px) and the image's edge (%g px)\n", rin,
                rout);
    /* --kmin: a quarter of the wrinkle number at the drop (the integration
     * weighs mode k, and the noise in it, by 1/k) */
    long m0 = ring_mode(zeta, nt), kmin = m0 / 4 > 3 ? m0 / 4 : 3;
    print_result(&o, r, nr, rin, rout, kmin);
out:
    free(zeta);
    free(r);
    free(img);
    return rc;
}
