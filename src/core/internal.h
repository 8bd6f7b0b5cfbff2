/* Private helpers shared by the library's modules: error recording and
 * argument checks.  Not installed. */
#ifndef WRINKLE_INTERNAL_H
#define WRINKLE_INTERNAL_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>

#include "wrinkle.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Record a detail message for the calling thread and return status. */
wr_status wr_fail(wr_status status, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Argument checks: each returns WR_OK or records a message naming the
 * function and argument and returns WR_EINVAL. */
wr_status wr_check_ptr(const void *ptr, const char *func, const char *name);
wr_status wr_check_finite(double x, const char *func, const char *name);
wr_status wr_check_positive(double x, const char *func, const char *name);

/* Result check: WR_OK if all n values are finite, else record a message
 * naming the function and result and return WR_ENUMERIC (valid inputs whose
 * result leaves the floating-point range must not return a silent Inf/NaN). */
wr_status wr_check_result(const double *v, size_t n, const char *func,
                          const char *name);

/* Memory estimates: saturating size arithmetic (SIZE_MAX = overflow) and the
 * budget check (WR_ENOMEM naming func and what if bytes overflowed or
 * exceed wr_memory_limit()). */
size_t wr_bytes(size_t count, size_t size);
size_t wr_bytes_add(size_t a, size_t b);
wr_status wr_check_memory(const char *func, const char *what, size_t bytes);

/* Monotonic wall-clock seconds (CLOCK_MONOTONIC): the one timer of the
 * library's time limits and reported durations. */
double wr_seconds(void);

/* Return from the enclosing function if a check fails. */
#define WR_TRY(expr)                 \
    do {                             \
        wr_status wr_try_s_ = (expr); \
        if (wr_try_s_ != WR_OK)      \
            return wr_try_s_;        \
    } while (0)

#endif
