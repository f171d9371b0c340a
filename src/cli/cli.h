/* Subcommands of the footfe program and the helpers they share. */
#ifndef FF_CLI_H
#define FF_CLI_H

#include "footfe/core.h"

enum { FF_EXIT_OK = 0, FF_EXIT_INPUT = 1, FF_EXIT_NOT_CONVERGED = 2, FF_EXIT_INTERNAL = 3 };

int ff_cli_solve(int argc, char **argv);
int ff_cli_mesh(int argc, char **argv);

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

#endif
