/* Crash-safe file writing: open a temporary sibling, write, flush + fsync,
 * rename over the target (and fsync the directory).  Private. */
#ifndef WRINKLE_FILEIO_H
#define WRINKLE_FILEIO_H

#include <stdio.h>

#include "internal.h"

typedef struct wr_atomic_file {
    FILE *fp;
    char *path;
    char *tmp;
} wr_atomic_file;

wr_status wr_atomic_open(wr_atomic_file *af, const char *path);
/* Flush, fsync, close and rename; on any failure the temporary is removed
 * and the target is untouched. */
wr_status wr_atomic_commit(wr_atomic_file *af);
/* Discard: close and remove the temporary. */
void wr_atomic_abort(wr_atomic_file *af);

#endif
