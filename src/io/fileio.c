/* Crash-safe writes: temporary file, fsync, rename (see fileio.h). */
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fileio.h"

wr_status wr_atomic_open(wr_atomic_file *af, const char *path)
{
    WR_TRY(wr_check_ptr(af, "wr_atomic_open", "file"));
    memset(af, 0, sizeof *af);
    WR_TRY(wr_check_ptr(path, "file write", "path"));
    if (!*path)
        return wr_fail(WR_EINVAL, "file write: empty path");
    size_t n = strlen(path);
    af->path = malloc(n + 1);
    af->tmp = malloc(n + 16);
    if (!af->path || !af->tmp) {
        free(af->path);
        free(af->tmp);
        return wr_fail(WR_ENOMEM, "file write: out of memory");
    }
    memcpy(af->path, path, n + 1);
    snprintf(af->tmp, n + 16, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(af->tmp);
    if (fd < 0) {
        int e = errno;
        free(af->path);
        free(af->tmp);
        af->path = af->tmp = NULL;
        return wr_fail(WR_EIO, "cannot create a temporary file next to '%s': %s",
                       path, strerror(e));
    }
    fchmod(fd, 0644);
    af->fp = fdopen(fd, "wb");
    if (!af->fp) {
        int e = errno;
        close(fd);
        unlink(af->tmp);
        free(af->path);
        free(af->tmp);
        af->path = af->tmp = NULL;
        return wr_fail(WR_EIO, "cannot open '%s': %s", path, strerror(e));
    }
    return WR_OK;
}

static void sync_dir(const char *path)
{
    char *copy = strdup(path);
    if (!copy)
        return;
    int fd = open(dirname(copy), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
    free(copy);
}

wr_status wr_atomic_commit(wr_atomic_file *af)
{
    wr_status s = WR_OK;
    int e = 0;
    if (!af || !af->fp)
        return wr_fail(WR_EINVAL, "file write: not open");
    if (ferror(af->fp) || fflush(af->fp) != 0 || fsync(fileno(af->fp)) != 0)
        e = errno ? errno : EIO;
    if (fclose(af->fp) != 0 && !e)
        e = errno ? errno : EIO;
    af->fp = NULL;
    if (!e && rename(af->tmp, af->path) != 0)
        e = errno;
    if (e) {
        unlink(af->tmp);
        s = wr_fail(WR_EIO, "writing '%s' failed: %s", af->path, strerror(e));
    } else {
        sync_dir(af->path);
    }
    free(af->path);
    free(af->tmp);
    af->path = af->tmp = NULL;
    return s;
}

void wr_atomic_abort(wr_atomic_file *af)
{
    if (!af)
        return;
    if (af->fp)
        fclose(af->fp);
    if (af->tmp)
        unlink(af->tmp);
    free(af->path);
    free(af->tmp);
    memset(af, 0, sizeof *af);
}
