/* Pattern analysis, the list of defects (analysis.h "Defects"): a growing
 * array of wr_defect, filled by the defect search (analysis_defects.c) and
 * the phase slip across buffers (analysis_buffers.c), ordered by ring, then
 * angle, then sign. */
#include <stdlib.h>

#include "analysis_internal.h"

int wr_an_push_defect(wr_an_defects *L, double r, double th, int sign,
                      size_t ir, size_t jt)
{
    if (L->n == L->cap) {
        size_t nc = L->cap ? 2 * L->cap : 64;
        wr_defect *nd = realloc(L->d, nc * sizeof *nd);
        if (!nd)
            return -1;
        L->d = nd;
        L->cap = nc;
    }
    wr_defect *d = &L->d[L->n++];
    d->r = r;
    d->theta = th;
    d->sign = sign;
    d->ir = ir;
    d->jt = jt;
    return 0;
}

static int cmp_defect(const void *x, const void *y)
{
    const wr_defect *a = x, *b = y;
    if (a->ir != b->ir)
        return a->ir < b->ir ? -1 : 1;
    if (a->jt != b->jt)
        return a->jt < b->jt ? -1 : 1;
    return (a->sign > b->sign) - (a->sign < b->sign);
}

void wr_an_sort_defects(wr_an_defects *L)
{
    if (L->n > 1)
        qsort(L->d, L->n, sizeof *L->d, cmp_defect);
}
