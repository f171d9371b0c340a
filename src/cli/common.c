/* Shared helpers of the subcommands (see cli.h). */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include <stdlib.h>

#include <cjson/cJSON.h>
#include <omp.h>

#include "cli/cli.h"
#include "footfe/io.h"

void ff_cli_log(void *data, ff_log_level level, const char *msg) {
  int quiet = data ? *(const int *)data : 0;
  if (level == FF_LOG_ERROR) fprintf(stderr, "footfe: error: %s\n", msg);
  else if (level == FF_LOG_WARN) fprintf(stderr, "footfe: warning: %s\n", msg);
  else if (!quiet) {
    fprintf(stdout, "%s\n", msg);
    fflush(stdout);
  }
}

int ff_cli_exit_code(int err) {
  switch (err) {
    case FF_OK: return FF_EXIT_OK;
    case FF_ERR_INPUT:
    case FF_ERR_IO: return FF_EXIT_INPUT;
    default: return FF_EXIT_INTERNAL;
  }
}

int ff_cli_report(const ff_ctx *ctx, int err) {
  if (err == FF_ERR_INTERNAL || err == FF_ERR_MEMORY)
    fprintf(stderr, "footfe: error: %s [%s:%d]\n", ctx->err_msg, ctx->err_src ? ctx->err_src : "?", ctx->err_line);
  else
    fprintf(stderr, "footfe: error: %s\n", ctx->err_msg[0] ? ctx->err_msg : "unknown error");
  return ff_cli_exit_code(err);
}

int ff_cli_mkdirs(const char *path, ff_ctx *ctx) {
  char buf[4096];
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof(buf)) return ff_error(ctx, FF_ERR_IO, __FILE__, __LINE__, "bad output directory '%s'", path);
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] == '/' || buf[i] == '\0') {
      char c = buf[i];
      buf[i] = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return ff_error(ctx, FF_ERR_IO, __FILE__, __LINE__, "cannot create directory '%s': %s", buf, strerror(errno));
      buf[i] = c;
    }
  }
  struct stat sb;
  if (stat(path, &sb) != 0 || !S_ISDIR(sb.st_mode))
    return ff_error(ctx, FF_ERR_IO, __FILE__, __LINE__, "'%s' is not a directory", path);
  return FF_OK;
}

int ff_cli_write_json(const char *path, const void *json, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile f = {0};
  char *text = cJSON_Print((const cJSON *)json);
  FF_CHECK(ctx, text != NULL, FF_ERR_MEMORY, "out of memory (%s)", path);
  FF_TRY(ff_outfile_open(&f, path, ctx));
  fputs(text, (FILE *)f.fp);
  fputc('\n', (FILE *)f.fp);
  FF_TRY(ff_outfile_commit(&f, ctx));
cleanup:
  if (err) ff_outfile_abort(&f);
  free(text);
  return err;
}

void ff_cli_ctx_init(ff_ctx *ctx, int *quiet, int nthreads) {
  ff_ctx_init(ctx);
  ctx->log = ff_cli_log;
  ctx->log_data = quiet;
  ctx->nthreads = nthreads;
  if (nthreads > 0) omp_set_num_threads(nthreads);
}
