/* Atomic output files (see footfe/io.h): every writer writes "<path>.tmp-<pid>" and renames it
 * onto path only after the data reached the file system without error, so an interrupted or
 * failed run (full disk, bad directory) never leaves a truncated file under the final name.
 * rename() within one directory replaces the target atomically on POSIX file systems. */
#define _POSIX_C_SOURCE 200809L
#include "footfe/io.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void outfile_release(ff_outfile *f) {
  free(f->path);
  free(f->tmp_path);
  f->fp = NULL;
  f->path = NULL;
  f->tmp_path = NULL;
}

int ff_outfile_open(ff_outfile *f, const char *path, ff_ctx *ctx) {
  int err = FF_OK;
  memset(f, 0, sizeof(*f));
  FF_CHECK(ctx, path && path[0], FF_ERR_INPUT, "output file: empty path");
  FF_TRY(ff_strdup(path, &f->path, ctx));
  size_t n = strlen(path) + 32;
  FF_CALLOC(ctx, f->tmp_path, n);
  snprintf(f->tmp_path, n, "%s.tmp-%ld", path, (long)getpid());
  errno = 0;
  f->fp = fopen(f->tmp_path, "wb");
  FF_CHECK(ctx, f->fp != NULL, FF_ERR_IO, "%s: cannot open for writing (%s)", f->path,
           errno ? strerror(errno) : "unknown error");
cleanup:
  if (err) outfile_release(f);
  return err;
}

int ff_outfile_commit(ff_outfile *f, ff_ctx *ctx) {
  int err = FF_OK;
  FILE *fp = (FILE *)f->fp;
  FF_CHECK(ctx, fp != NULL && f->path && f->tmp_path, FF_ERR_INTERNAL,
           "ff_outfile_commit: file is not open");
  /* A write error may have been buffered (ENOSPC shows up only at flush or close), so check the
   * stream's error flag, the flush and the close, in that order, before the rename. */
  int bad = ferror(fp);
  errno = 0;
  if (fflush(fp) != 0) bad = 1;
  int saved = errno;
  if (fclose(fp) != 0) {
    bad = 1;
    if (!saved) saved = errno;
  }
  f->fp = NULL;
  if (bad) {
    remove(f->tmp_path);
    FF_RAISE(ctx, FF_ERR_IO, "%s: write failed (%s); nothing written", f->path,
             saved ? strerror(saved) : "stream error");
  }
  errno = 0;
  if (rename(f->tmp_path, f->path) != 0) {
    saved = errno;
    remove(f->tmp_path);
    FF_RAISE(ctx, FF_ERR_IO, "%s: cannot rename %s onto it (%s)", f->path, f->tmp_path,
             saved ? strerror(saved) : "unknown error");
  }
cleanup:
  outfile_release(f);
  return err;
}

void ff_outfile_abort(ff_outfile *f) {
  if (!f) return;
  if (f->fp) fclose((FILE *)f->fp);
  if (f->tmp_path) remove(f->tmp_path);
  outfile_release(f);
}
