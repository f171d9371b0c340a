/* Shared helpers of the subcommands (see cli.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cjson/cJSON.h>
#include <omp.h>

#include "cli/cli.h"
#include "footfe/runtime.h"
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

int ff_cli_default_tissues(const char *model, char *buf, size_t n, char *tried2, size_t n2) {
  const char *slash = strrchr(model, '/');
  int nd = slash ? (int)(slash - model) : 0;
  struct stat sb;
  snprintf(buf, n, "%.*s%smaterials/tissues.yaml", nd, model, nd ? "/../" : "../");
  if (stat(buf, &sb) == 0) return 1;
  char own[4096];
  snprintf(own, sizeof(own), "%s/materials/tissues.yaml", FF_SOURCE_DIR);
  if (tried2) snprintf(tried2, n2, "%s", own);
  if (stat(own, &sb) != 0) return 0;
  snprintf(buf, n, "%s", own);
  return 1;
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
  if (nthreads > 0) {
    omp_set_num_threads(nthreads);
    ff_runtime_blas_threads(nthreads); /* --threads N holds for the factorisations too */
  }
  /* FOOTFE_LOG=debug: the solver's debugging messages too (augmentation rounds, where each
   * Newton correction is largest). */
  const char *lv = getenv("FOOTFE_LOG");
  if (lv && !strcmp(lv, "debug")) ctx->verbosity = FF_LOG_DEBUG;
}

const char *ff_cli_value(int argc, char **argv, int *i) {
  if (*i + 1 >= argc) {
    fprintf(stderr, "footfe: error: %s expects a value\n", argv[*i]);
    return NULL;
  }
  return argv[++*i];
}

int ff_cli_parse_double(const char *opt, const char *s, double lo, double hi, int open, double *out) {
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  int ok = end != s && *end == '\0' && errno != ERANGE && isfinite(v) &&
           (open ? v > lo && v < hi : v >= lo && v <= hi);
  if (ok) {
    *out = v;
    return 0;
  }
  if (isinf(hi)) fprintf(stderr, "footfe: error: %s expects a number %s %g, got '%s'\n", opt, open ? ">" : ">=", lo, s);
  else
    fprintf(stderr, "footfe: error: %s expects a number in %c%g, %g%c, got '%s'\n", opt, open ? '(' : '[', lo, hi,
            open ? ')' : ']', s);
  return 1;
}

int ff_cli_parse_int(const char *opt, const char *s, int lo, int hi, int *out) {
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (end == s || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
    fprintf(stderr, "footfe: error: %s expects a whole number in [%d, %d], got '%s'\n", opt, lo, hi, s);
    return 1;
  }
  *out = (int)v;
  return 0;
}

int ff_cli_common_option(int argc, char **argv, int *i, ff_cli_common *c) {
  const char *a = argv[*i], *v;
  if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
    c->quiet = 1;
    return 1;
  }
  if (!strcmp(a, "-o")) {
    if (!(v = ff_cli_value(argc, argv, i))) return -1;
    c->outdir = v;
    return 1;
  }
  if (!strcmp(a, "--threads")) {
    /* 1024: beyond any machine footfe runs on; a larger number is a typing error. */
    if (!(v = ff_cli_value(argc, argv, i)) || ff_cli_parse_int(a, v, 1, 1024, &c->nthreads)) return -1;
    return 1;
  }
  return 0;
}

int ff_cli_positional(const char *cmd, const char *what, const char *arg, const char **slot) {
  if (arg[0] == '-') {
    fprintf(stderr, "footfe: error: unknown option '%s' for %s (try footfe --help)\n", arg, cmd);
    return 1;
  }
  if (*slot) {
    fprintf(stderr, "footfe: error: %s takes one %s, got a second '%s'\n", cmd, what, arg);
    return 1;
  }
  *slot = arg;
  return 0;
}

/* Where a job's log stands: its last solver line "inc I load L iter J ... T s" as
 * "load L (increment I, iteration J, T s)"; "starting" before the first. */
static void log_stand(const char *path, char *out, size_t n) {
  snprintf(out, n, "starting");
  FILE *f = fopen(path, "rb");
  if (!f) return;
  char buf[16384];
  long size = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
  long from = size > (long)sizeof(buf) - 1 ? size - (long)sizeof(buf) + 1 : 0;
  size_t got = size >= 0 && fseek(f, from, SEEK_SET) == 0 ? fread(buf, 1, sizeof(buf) - 1, f) : 0;
  fclose(f);
  buf[got] = '\0';
  const char *last = NULL;
  for (const char *c = buf; (c = strstr(c, "inc ")) != NULL; c++)
    if (c == buf || c[-1] == '\n') last = c;
  int inc, it;
  double load, t;
  char kind[4];
  if (last && sscanf(last, "inc %d load %lf iter %d %3s residual %*s energy %*s ls %*s %lf", &inc, &load, &it, kind, &t) == 5)
    snprintf(out, n, "load %.4f (increment %d, iteration %d, %.0f s)", load, inc, it, t);
}

static void progress_line(int n, const pid_t *pid, const int *over, const ff_cli_fork_ops *ops, void *data,
                          double since) {
  char line[4096], stand[256], path[4096];
  int len = snprintf(line, sizeof(line), "%s: after %.1f min:", ops->command ? ops->command : "footfe", since / 60.0);
  for (int k = 0; k < n; k++) {
    if (pid[k] <= 0 || over[k]) continue;
    ops->log(k, data, path, sizeof(path));
    log_stand(path, stand, sizeof(stand));
    if (len < (int)sizeof(line))
      len += snprintf(line + len, sizeof(line) - (size_t)len, " %s at %s;", ops->name(k, data), stand);
  }
  if (len > 0 && len < (int)sizeof(line) && line[len - 1] == ';') line[len - 1] = '\0';
  printf("%s\n", line);
  fflush(stdout);
}

int ff_cli_forked(int n, int jobs, int threads, const ff_cli_fork_ops *ops, void *data, ff_ctx *ctx) {
  int err = FF_OK;
  pid_t *pid = NULL;
  double *t0 = NULL;
  int *over = NULL;
  FF_CALLOC(ctx, pid, n);
  FF_CALLOC(ctx, t0, n);
  FF_CALLOC(ctx, over, n);
  if (jobs > n) jobs = n;
  if (threads <= 0) threads = omp_get_max_threads();
  const int share = threads / jobs > 1 ? threads / jobs : 1;
  const char *ps = getenv("FOOTFE_PROGRESS_S");
  const double every = ops->name ? (ps ? atof(ps) : 300.0) : 0.0, tstart = ff_wtime();
  double next_line = tstart + every;
  int next = 0, running = 0, finished = 0;
  while (finished < n) {
    while (running < jobs && next < n) {
      const int k = ops->order ? ops->order[next] : next;
      next++;
      fflush(stdout);
      fflush(stderr);
      t0[k] = ff_wtime();
      pid[k] = fork();
      FF_CHECK(ctx, pid[k] >= 0, FF_ERR_IO, "cannot start a process (fork failed)");
      if (pid[k] == 0) { /* the child: its job, its lines in its log, its share of the threads */
        char path[4096];
        ops->log(k, data, path, sizeof(path));
        if (!freopen(path, "w", stdout) || dup2(fileno(stdout), fileno(stderr)) < 0) _exit(3);
        omp_set_num_threads(share);
        ff_runtime_blas_threads(share);
        ctx->nthreads = share;
        const int rc = ops->child(k, data, share, ctx);
        fflush(stdout);
        _exit(rc == 0 ? 0 : 3);
      }
      running++;
      if (ops->started) ops->started(k, data);
      fflush(stdout); /* the line is out now, also into a file */
    }
    int status = 0;
    pid_t w;
    if (every > 0) { /* poll, a progress line now and then */
      while ((w = waitpid(-1, &status, WNOHANG)) == 0) {
        if (ff_wtime() >= next_line) {
          progress_line(n, pid, over, ops, data, ff_wtime() - tstart);
          next_line += every * ceil((ff_wtime() - next_line) / every + 1e-9);
        }
        usleep(200000);
      }
    } else {
      w = waitpid(-1, &status, 0);
    }
    FF_CHECK(ctx, w > 0, FF_ERR_IO, "waiting for the processes failed");
    int k = 0;
    while (k < n && pid[k] != w) k++;
    if (k == n) continue;
    running--, finished++;
    over[k] = 1;
    char how[64];
    snprintf(how, sizeof(how), "%s %d", WIFSIGNALED(status) ? "signal" : "exit code",
             WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
    ops->done(k, data, WIFEXITED(status) && WEXITSTATUS(status) == 0, how, ff_wtime() - t0[k]);
    fflush(stdout);
  }
cleanup:
  free(pid);
  free(t0);
  free(over);
  return err;
}
