/* Subcommands of the footfe program and the helpers they share. */
#ifndef FF_CLI_H
#define FF_CLI_H

#include "footfe/core.h"

enum { FF_EXIT_OK = 0, FF_EXIT_INPUT = 1, FF_EXIT_NOT_CONVERGED = 2, FF_EXIT_INTERNAL = 3 };

int ff_cli_solve(int argc, char **argv);
int ff_cli_mesh(int argc, char **argv);
int ff_cli_run(int argc, char **argv);
int ff_cli_stance(int argc, char **argv);
int ff_cli_sites(int argc, char **argv);
int ff_cli_compare(int argc, char **argv);
int ff_cli_sweep(int argc, char **argv);
int ff_cli_check(int argc, char **argv);
int ff_cli_model(int argc, char **argv);

/* Terminal logging: errors and warnings to stderr, info to stdout unless quiet. */
void ff_cli_log(void *data, ff_log_level level, const char *msg);
/* A context logging to the terminal (quiet: no info lines; read through the pointer, so it
 * must outlive ctx) with nthreads OpenMP threads (<= 0: the runtime default). */
void ff_cli_ctx_init(ff_ctx *ctx, int *quiet, int nthreads);
/* Exit code for a library error code. */
int ff_cli_exit_code(int err);
/* Print the context's error as "footfe: error: ..." and return its exit code. */
int ff_cli_report(const ff_ctx *ctx, int err);
/* Write a cJSON tree (passed as const void * to keep cJSON out of this header) to path,
 * atomically (temporary name, then rename). */
int ff_cli_write_json(const char *path, const void *json, ff_ctx *ctx);
/* mkdir -p. */
int ff_cli_mkdirs(const char *path, ff_ctx *ctx);

/* n jobs, `jobs` at a time (at most n), each in a child process (fork) with its share of
 * `threads` (<= 0: the OpenMP runtime's default) for OpenMP and OpenBLAS, and its stdout and
 * stderr in the file log(k) names: child(k) runs there and its return (0: done) is the child's
 * exit code (non-zero: 3); done(k, ok, how, wall) runs in the parent as each ends, ok when it
 * exited with 0, how its end in words ("exit code 3", "signal 11"). With a name (not NULL), a
 * progress line every FOOTFE_PROGRESS_S seconds (default 300; 0: none) while jobs run: for each,
 * where its log's last solver line ("inc ...") stands. Returns FF_OK, or FF_ERR_IO if a process
 * cannot be started or waited for (those still running are left). */
typedef struct ff_cli_fork_ops {
  int (*child)(int k, void *data, int nthreads, ff_ctx *ctx);
  void (*log)(int k, void *data, char *path, size_t n);
  void (*started)(int k, void *data); /* may be NULL */
  void (*done)(int k, void *data, int ok, const char *how, double wall);
  const char *(*name)(int k, void *data); /* may be NULL: no progress lines */
  const char *command;                    /* the progress lines' prefix ("stance") */
  const int *order;                       /* the jobs in the order they start (NULL: 0, 1, ..., n-1) */
} ff_cli_fork_ops;
int ff_cli_forked(int n, int jobs, int threads, const ff_cli_fork_ops *ops, void *data, ff_ctx *ctx);

/* The default tissue set of a model file: materials/tissues.yaml beside the model's directory
 * (meshes/../materials, as in the repository), else footfe's own (FF_SOURCE_DIR/materials), so
 * that a model written anywhere (footfe model) meshes with seed 001's tissues. Writes the path to
 * buf; 0 if neither exists (buf then names the first tried, tried2 (if not NULL) the second). */
int ff_cli_default_tissues(const char *model, char *buf, size_t n, char *tried2, size_t n2);

/* Option parsing shared by the subcommands. Each parser prints "footfe: error: ..." naming the
 * option and the value it got, and returns nonzero on a bad value, so that a subcommand returns
 * FF_EXIT_INPUT at once. */

/* The options every subcommand takes. */
typedef struct ff_cli_common {
  const char *outdir;   /* -o DIR */
  int nthreads;         /* --threads N (0: the runtime default) */
  int quiet;            /* --quiet / -q */
} ff_cli_common;

/* argv[*i] as a common option: 1 if it is one (*i then indexes its last word), 0 if it is
 * not, -1 after an error (a missing or bad value). */
int ff_cli_common_option(int argc, char **argv, int *i, ff_cli_common *c);
/* The value of option argv[*i] (advancing *i to it); NULL after an error if there is none. */
const char *ff_cli_value(int argc, char **argv, int *i);
/* s as a finite number in [lo, hi] ((lo, hi) when open; hi = INFINITY for no upper bound). */
int ff_cli_parse_double(const char *opt, const char *s, double lo, double hi, int open, double *out);
/* s as a whole decimal number in [lo, hi]. */
int ff_cli_parse_int(const char *opt, const char *s, int lo, int hi, int *out);
/* A word that is no option: into *slot (the subcommand's one positional argument, what it is
 * called in the message); an error if it starts with '-' (an unknown option of cmd) or if
 * *slot is already taken. */
int ff_cli_positional(const char *cmd, const char *what, const char *arg, const char **slot);

#endif
