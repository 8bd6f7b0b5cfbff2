/* NumPy .npy files (format version 1.0): read and write C-contiguous arrays
 * of float64 ('<f8') or complex128 ('<c16'), 1-D or 2-D, readable by
 * numpy.load.  Writes go to a temporary file in the same directory, are
 * flushed and fsync'ed, then renamed over the target: an existing file is
 * never left half-written. */
#ifndef WRINKLE_NPY_H
#define WRINKLE_NPY_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_dtype {
    WR_DTYPE_FLOAT64 = 0,   /* '<f8'  */
    WR_DTYPE_COMPLEX128 = 1 /* '<c16', interleaved (re, im) doubles */
} wr_dtype;

/* Write ndim (1 or 2) array of shape[0] x shape[1] elements. */
WR_API wr_status wr_npy_write(const char *path, wr_dtype dtype, int ndim,
                              const size_t *shape, const double *data);

/* Inspect a file: dtype, ndim (1 or 2) and shape (shape[1] = 1 if 1-D). */
WR_API wr_status wr_npy_info(const char *path, wr_dtype *dtype, int *ndim,
                             size_t shape[2]);

/* Read into caller memory of capacity `count` doubles (complex: 2 per
 * element); fails with WR_EINVAL if the file holds a different dtype or does
 * not fit.  Accepts little-endian, C-order files of version 1.0-3.0;
 * big-endian or Fortran-order files are rejected with WR_EFORMAT. */
WR_API wr_status wr_npy_read(const char *path, wr_dtype dtype, int *ndim,
                             size_t shape[2], double *data, size_t count);

#ifdef __cplusplus
}
#endif
#endif
