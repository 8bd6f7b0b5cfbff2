/* Status codes, per-thread detail messages and the run-time version. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "internal.h"

static _Thread_local char wr_errbuf[512];
static _Thread_local size_t wr_memlimit; /* 0: no limit */

const char *wr_strerror(wr_status status)
{
    switch (status) {
    case WR_OK: return "success";
    case WR_EINVAL: return "invalid argument";
    case WR_EDOMAIN: return "outside the domain of the model";
    case WR_ENOMEM: return "out of memory or over the memory budget";
    case WR_EIO: return "input/output error";
    case WR_EFORMAT: return "malformed, truncated, corrupt or foreign file";
    case WR_ENUMERIC: return "numerical fault (NaN, Inf or runaway value)";
    case WR_ESTOPPED: return "stopped by a callback";
    case WR_EMAXITER: return "iteration limit reached";
    case WR_EMAXTIME: return "time limit reached";
    case WR_EROUNDOFF: return "stopped by round-off before convergence";
    case WR_EFAILED: return "an underlying library failed";
    case WR_EINTERRUPT: return "interrupted";
    }
    return "unknown status";
}

const char *wr_last_error(void) { return wr_errbuf; }

double wr_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void wr_clear_error(void) { wr_errbuf[0] = '\0'; }

const char *wr_version(void) { return WR_VERSION_STRING; }

int wr_version_number(void) { return WR_VERSION_NUMBER; }

wr_status wr_fail(wr_status status, const char *fmt, ...)
{
    /* Format into a copy: callers may pass wr_last_error() itself as an
     * argument (to wrap an inner message), which must not alias the
     * destination of vsnprintf. */
    char tmp[sizeof wr_errbuf];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    memcpy(wr_errbuf, tmp, sizeof wr_errbuf);
    return status;
}

wr_status wr_check_ptr(const void *ptr, const char *func, const char *name)
{
    if (ptr == NULL)
        return wr_fail(WR_EINVAL, "%s: %s is NULL", func, name);
    return WR_OK;
}

wr_status wr_check_finite(double x, const char *func, const char *name)
{
    if (!isfinite(x))
        return wr_fail(WR_EINVAL, "%s: %s = %g is not finite", func, name, x);
    return WR_OK;
}

wr_status wr_check_positive(double x, const char *func, const char *name)
{
    WR_TRY(wr_check_finite(x, func, name));
    if (!(x > 0))
        return wr_fail(WR_EINVAL, "%s: %s = %g must be > 0", func, name, x);
    return WR_OK;
}

wr_status wr_check_result(const double *v, size_t n, const char *func,
                          const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return wr_fail(WR_ENUMERIC, "%s: %s = %g is not finite: the "
                           "inputs are outside the floating-point range of "
                           "the formula", func, name, v[i]);
    return WR_OK;
}

void wr_set_memory_limit(size_t bytes) { wr_memlimit = bytes; }

size_t wr_memory_limit(void) { return wr_memlimit; }

wr_status wr_check_memory(const char *func, const char *what, size_t bytes)
{
    if (bytes == SIZE_MAX)
        return wr_fail(WR_ENOMEM, "%s: the memory needed for %s overflows "
                       "size_t", func, what);
    if (wr_memlimit && bytes > wr_memlimit)
        return wr_fail(WR_ENOMEM, "%s: %s needs %zu bytes, more than the "
                       "memory limit of %zu bytes (wr_set_memory_limit)", func,
                       what, bytes, wr_memlimit);
    return WR_OK;
}

size_t wr_bytes(size_t count, size_t size)
{
    if (count == SIZE_MAX || size == SIZE_MAX ||
        (size != 0 && count > (SIZE_MAX - 1) / size))
        return SIZE_MAX;
    return count * size;
}

size_t wr_bytes_add(size_t a, size_t b)
{
    return (a == SIZE_MAX || b >= SIZE_MAX - a) ? SIZE_MAX : a + b;
}
