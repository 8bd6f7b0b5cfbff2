/* Writes the seed inputs of the checkpoint fuzz target
 * (tests/fuzz/corpus/checkpoint/): checkpoints of the smallest relaxer (8 x 4
 * nodes, a few steps run, history kept) in the current file version, for
 * the default run (damped, preconditioned), FIRE and damped without the
 * preconditioner, each with a first byte 1 (the target recomputes the CRC
 * after mutation) and 0 (read as is).  Rebuild them after a format change:
 *   cc -std=c11 -Iinclude tests/fuzz/seeds_checkpoint.c lib/libwrinkle.a \
 *      $(pkg-config --libs gsl fftw3 nlopt zlib) -lfftw3_omp -fopenmp -lm \
 *      -o /tmp/seeds && /tmp/seeds tests/fuzz/corpus/checkpoint */
#include <stdio.h>
#include <stdlib.h>

#include "wrinkle.h"

static int seed(const char *dir, const char *name, wr_relax_precond pc,
                wr_relax_integrator in)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 3.0;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = 100.0;
    p.r_out = 3.0;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = 8;
    o.ntheta = 4;
    o.zeta_noise = 1e-3;
    o.seed = 7;
    o.precond = pc;
    o.integrator = in;
    wr_relax *rx = NULL;
    if (wr_relax_create(&p, &o, &rx) != WR_OK)
        return 1;
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.max_steps = 3;
    ro.ftol = 0.0;
    ro.history_every = 1;
    wr_relax_run(rx, &ro, NULL);
    char tmp[512], out[512];
    snprintf(tmp, sizeof tmp, "%s/.seed.wrc", dir);
    if (wr_relax_checkpoint_write(rx, tmp) != WR_OK)
        return 1;
    wr_relax_destroy(rx);
    FILE *in_f = fopen(tmp, "rb");
    if (!in_f)
        return 1;
    static unsigned char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf, in_f);
    fclose(in_f);
    remove(tmp);
    for (int mode = 0; mode < 2; mode++) {
        snprintf(out, sizeof out, "%s/%s_%s", dir, name,
                 mode ? "crcfix" : "raw");
        FILE *f = fopen(out, "wb");
        unsigned char m = (unsigned char)mode;
        if (!f || fwrite(&m, 1, 1, f) != 1 || fwrite(buf, 1, n, f) != n ||
            fclose(f) != 0)
            return 1;
        printf("%s: %zu bytes\n", out, n + 1);
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : ".";
    int bad = seed(dir, "precond", WR_RELAX_PRECOND_LINEAR,
                   WR_RELAX_AUTO) |
              seed(dir, "fire", WR_RELAX_PRECOND_NONE, WR_RELAX_FIRE) |
              seed(dir, "damped", WR_RELAX_PRECOND_NONE,
                   WR_RELAX_DAMPED);
    if (bad)
        fprintf(stderr, "seeds_checkpoint: %s\n", wr_last_error());
    return bad;
}
