/* Checkpoint of a relaxation protocol (include/wrinkle/protocol.h): the
 * current stage's relaxer in a plain relax checkpoint at PATH, the best
 * state so far in PATH.best (a relax checkpoint too) and the protocol's
 * own state in the text side file PATH.protocol:
 *   wrinkle-protocol 1
 *   spec <canonical spec>
 *   params <tau bo eps stretch r_out nu>      (C99 hex floats)
 *   seed <base seed>
 *   done <stages done> <started 0|1> <seconds of the begun stage>
 *   best <stage or -1> <stop> <steps> <stretch bend substrate boundary
 *        total force_inf energy_change dt>
 *   stage <k> <tau> <energy> <steps> <seconds> <status> <stop> <name>
 *   ...
 *   crc32 <8 hex digits of every byte before this line>
 * The relax checkpoint format (relax_checkpoint.c, CK_VERSION) is not
 * changed.  Files are written crash-safely (fileio.h); the side file
 * last, so a complete side file never names relax files older than it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "fileio.h"
#include "relax_protocol_internal.h"

#define SIDE_MAGIC "wrinkle-protocol 1"

static char *join(const char *path, const char *ext)
{
    size_t n = strlen(path) + strlen(ext) + 1;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s%s", path, ext);
    return s;
}

int wr_protocol_checkpoint_exists(const char *path)
{
    char *s = path ? join(path, ".protocol") : NULL;
    int ok = s && access(s, F_OK) == 0;
    free(s);
    return ok;
}

static size_t side_text(const wr_protocol *pr, char *b, size_t cap)
{
    char spec[160];
    wr_protocol_format(&pr->po, spec, sizeof spec);
    const wr_params *p = &pr->p;
    const wr_relax_result *r = &pr->best_res;
    size_t n = 0;
#define OUT(...) n += (size_t)snprintf(b + n, n < cap ? cap - n : 0, __VA_ARGS__)
    OUT("%s\nspec %s\nparams %a %a %a %a %a %a\nseed %llu\n", SIDE_MAGIC, spec,
        p->tau, p->bo, p->eps, p->stretch, p->r_out, p->nu,
        (unsigned long long)pr->o.seed);
    OUT("done %zu %d %a\n", pr->done, pr->started, pr->stage_seconds);
    OUT("best %ld %d %llu %a %a %a %a %a %a %a %a\n", pr->best_stage,
        (int)r->stop, (unsigned long long)r->steps, r->energy.stretch,
        r->energy.bend, r->energy.substrate, r->energy.boundary,
        r->energy.total, r->force_inf, r->energy_change, r->dt);
    for (size_t k = 0; k < pr->done; k++) {
        const wr_protocol_stage *s = &pr->rec[k];
        OUT("stage %zu %a %a %llu %a %d %d %s\n", k, s->tau, s->energy,
            (unsigned long long)s->steps, s->seconds, s->status, (int)s->stop,
            s->name);
    }
#undef OUT
    return n;
}

wr_status wr_protocol_checkpoint_write(const wr_protocol *pr, const char *path)
{
    static const char *f = "wr_protocol_checkpoint_write";
    WR_TRY(wr_check_ptr(pr, f, "pr"));
    WR_TRY(wr_check_ptr(path, f, "path"));
    const wr_relax *main_rx = wr_protocol_relaxer(pr);
    if (!main_rx)
        return wr_fail(WR_EINVAL, "%s: nothing to write (no stage begun, or "
                       "the relaxer was taken)", f);
    WR_TRY(wr_relax_checkpoint_write(main_rx, path));
    char *bp = join(path, ".best"), *sp = join(path, ".protocol");
    wr_status s = bp && sp ? WR_OK : wr_fail(WR_ENOMEM, "%s: out of memory", f);
    if (s == WR_OK && pr->best && pr->best != main_rx)
        s = wr_relax_checkpoint_write(pr->best, bp);
    size_t n = s == WR_OK ? side_text(pr, NULL, 0) : 0;
    char *text = s == WR_OK ? malloc(n + 1) : NULL;
    if (s == WR_OK && !text)
        s = wr_fail(WR_ENOMEM, "%s: out of memory", f);
    if (s == WR_OK) {
        side_text(pr, text, n + 1);
        wr_atomic_file af;
        s = wr_atomic_open(&af, sp);
        if (s == WR_OK) {
            uint32_t crc = (uint32_t)crc32(crc32(0L, Z_NULL, 0),
                                           (const Bytef *)text, (uInt)n);
            if (fwrite(text, 1, n, af.fp) != n ||
                fprintf(af.fp, "crc32 %08x\n", crc) < 0) {
                wr_atomic_abort(&af);
                s = wr_fail(WR_EIO, "%s: cannot write '%s'", f, sp);
            } else {
                s = wr_atomic_commit(&af);
            }
        }
    }
    free(text);
    free(bp);
    free(sp);
    return s;
}

/* ---- reading --------------------------------------------------------------- */

static wr_status read_text(const char *sp, char **out, size_t *len)
{
    static const char *f = "wr_protocol_checkpoint_read";
    FILE *fp = fopen(sp, "rb");
    if (!fp)
        return wr_fail(WR_EIO, "%s: cannot open '%s'", f, sp);
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap + 1);
    while (b) {
        n += fread(b + n, 1, cap - n, fp);
        if (n < cap)
            break;
        char *nb = cap < (1u << 26) ? realloc(b, 2 * cap + 1) : NULL;
        if (!nb) {
            free(b);
            b = NULL;
            break;
        }
        b = nb;
        cap *= 2;
    }
    fclose(fp);
    if (!b)
        return wr_fail(WR_EFORMAT, "%s: '%s' is too large or out of memory",
                       f, sp);
    b[n] = '\0';
    *out = b;
    *len = n;
    return WR_OK;
}

/* Magic and CRC line; on success the text is cut before the CRC line. */
static wr_status check_text(const char *sp, char *t, size_t n)
{
    static const char *f = "wr_protocol_checkpoint_read";
    size_t m = strlen(SIDE_MAGIC);
    if (n < m + 1 || strncmp(t, SIDE_MAGIC, m) != 0 || t[m] != '\n')
        return wr_fail(WR_EFORMAT, "%s: '%s' is not a protocol side file of "
                       "version 1 (first line '%s' expected)", f, sp,
                       SIDE_MAGIC);
    char *c = n >= 16 ? t + n - 16 : NULL; /* "crc32 xxxxxxxx\n" is 15 */
    c = c ? strstr(c, "crc32 ") : NULL;
    unsigned crc_file;
    if (!c || sscanf(c, "crc32 %8x", &crc_file) != 1)
        return wr_fail(WR_EFORMAT, "%s: '%s' is truncated (no crc32 line)", f,
                       sp);
    size_t body = (size_t)(c - t);
    uint32_t crc = (uint32_t)crc32(crc32(0L, Z_NULL, 0), (const Bytef *)t,
                                   (uInt)body);
    if (crc != crc_file)
        return wr_fail(WR_EFORMAT, "%s: '%s' is corrupted (CRC32 %08x, stored "
                       "%08x)", f, sp, crc, crc_file);
    t[body] = '\0';
    return WR_OK;
}

static wr_status bad_line(const char *sp, const char *what)
{
    return wr_fail(WR_EFORMAT, "wr_protocol_checkpoint_read: '%s': bad or "
                   "missing %s line", sp, what);
}

static wr_status parse_stage(const char *sp, wr_protocol *pr, size_t k,
                             char *line)
{
    wr_protocol_stage *s = &pr->rec[k];
    size_t idx;
    unsigned long long steps;
    int st, stop, used = 0;
    char tau[64], en[64], sec[64];
    if (sscanf(line, "stage %zu %63s %63s %llu %63s %d %d %n", &idx, tau, en,
               &steps, sec, &st, &stop, &used) != 7 || idx != k || !used)
        return bad_line(sp, "stage");
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "%s", line + used);
    s->tau = strtod(tau, NULL);
    s->energy = strtod(en, NULL);
    s->steps = steps;
    s->seconds = strtod(sec, NULL);
    s->status = st;
    s->stop = (wr_relax_stop)stop;
    s->converged = st == WR_OK;
    return WR_OK;
}

/* The side file's lines into a new protocol (no handles yet). */
static wr_status parse_side(const char *sp, char *t, wr_protocol **out)
{
    char *save = NULL, *line = strtok_r(t, "\n", &save);
    line = strtok_r(NULL, "\n", &save); /* after the magic */
    if (!line || strncmp(line, "spec ", 5) != 0)
        return bad_line(sp, "spec");
    wr_protocol_options po;
    if (wr_protocol_parse(line + 5, &po) != WR_OK)
        return wr_fail(WR_EFORMAT, "wr_protocol_checkpoint_read: '%s': %s", sp,
                       wr_last_error());
    /* side files of lowest written before its seeded key (canonical specs
     * without it) hold the plan without the seeded start */
    if (po.kind == WR_PROTOCOL_LOWEST && !strstr(line + 5, "seeded="))
        po.seeded = 0;
    line = strtok_r(NULL, "\n", &save);
    char v[6][64];
    if (!line || sscanf(line, "params %63s %63s %63s %63s %63s %63s", v[0],
                        v[1], v[2], v[3], v[4], v[5]) != 6)
        return bad_line(sp, "params");
    wr_params p;
    double *pv[6] = {&p.tau, &p.bo, &p.eps, &p.stretch, &p.r_out, &p.nu};
    for (int k = 0; k < 6; k++)
        *pv[k] = strtod(v[k], NULL);
    unsigned long long seed;
    line = strtok_r(NULL, "\n", &save);
    if (!line || sscanf(line, "seed %llu", &seed) != 1)
        return bad_line(sp, "seed");
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.seed = seed;
    wr_protocol *pr = NULL;
    if (wr_protocol_create(&p, &o, &po, &pr) != WR_OK)
        return wr_fail(WR_EFORMAT, "wr_protocol_checkpoint_read: '%s': %s", sp,
                       wr_last_error());
    *out = pr;
    size_t done;
    int started, stop;
    unsigned long long bsteps;
    char ss[64], b[8][64];
    line = strtok_r(NULL, "\n", &save);
    if (!line || sscanf(line, "done %zu %d %63s", &done, &started, ss) != 3 ||
        done > pr->nplan || (started && done == pr->nplan) ||
        (started != 0 && started != 1))
        return bad_line(sp, "done");
    pr->stage_seconds = strtod(ss, NULL);
    pr->started = started;
    line = strtok_r(NULL, "\n", &save);
    if (!line || sscanf(line, "best %ld %d %llu %63s %63s %63s %63s %63s %63s "
                        "%63s %63s", &pr->best_stage, &stop, &bsteps, b[0],
                        b[1], b[2], b[3], b[4], b[5], b[6], b[7]) != 11 ||
        pr->best_stage < -1 || pr->best_stage >= (long)done ||
        (done == pr->nplan && pr->best_stage < 0))
        return bad_line(sp, "best");
    wr_relax_result *r = &pr->best_res;
    r->stop = (wr_relax_stop)stop;
    r->steps = bsteps;
    double *rv[8] = {&r->energy.stretch, &r->energy.bend, &r->energy.substrate,
                     &r->energy.boundary, &r->energy.total, &r->force_inf,
                     &r->energy_change, &r->dt};
    for (int k = 0; k < 8; k++)
        *rv[k] = strtod(b[k], NULL);
    for (size_t k = 0; k < done; k++) {
        line = strtok_r(NULL, "\n", &save);
        if (!line)
            return bad_line(sp, "stage");
        WR_TRY(parse_stage(sp, pr, k, line));
    }
    pr->done = done;
    return WR_OK;
}

/* The relax checkpoints: the current stage's (or, done, the kept one) and
 * the best; the protocol's options are the handles' own. */
static wr_status read_handles(const char *path, wr_protocol *pr)
{
    wr_relax *main_rx = NULL;
    WR_TRY(wr_relax_checkpoint_read(path, &main_rx));
    uint64_t seed = pr->o.seed;
    wr_relax_params(main_rx, NULL, &pr->o);
    pr->o.seed = seed;
    wr_protocol_resolve_r_fine(pr);
    if (pr->done == pr->nplan) {
        pr->best = main_rx;
        return WR_OK;
    }
    pr->cur = main_rx;
    if (pr->best_stage >= 0) {
        char *bp = join(path, ".best");
        if (!bp)
            return wr_fail(WR_ENOMEM, "wr_protocol_checkpoint_read: out of "
                           "memory");
        wr_status s = wr_relax_checkpoint_read(bp, &pr->best);
        free(bp);
        WR_TRY(s);
    }
    if (!pr->started) /* written between stages: restart this one */
        return wr_fail(WR_EFORMAT, "wr_protocol_checkpoint_read: '%s': a "
                       "stage that has not begun", path);
    return WR_OK;
}

wr_status wr_protocol_checkpoint_read(const char *path, wr_protocol **out)
{
    static const char *f = "wr_protocol_checkpoint_read";
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    WR_TRY(wr_check_ptr(path, f, "path"));
    char *sp = join(path, ".protocol"), *t = NULL;
    size_t n = 0;
    if (!sp)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    wr_protocol *pr = NULL;
    wr_status s = read_text(sp, &t, &n);
    if (s == WR_OK)
        s = check_text(sp, t, n);
    if (s == WR_OK)
        s = parse_side(sp, t, &pr);
    if (s == WR_OK)
        s = read_handles(path, pr);
    free(t);
    free(sp);
    if (s != WR_OK) {
        wr_protocol_destroy(pr);
        return s;
    }
    *out = pr;
    return WR_OK;
}
