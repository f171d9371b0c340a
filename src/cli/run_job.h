/* One case run, shared by footfe run and footfe stance (run.c): the case with its model, tissue
 * and tendon files, the built model, the solve and its result. */
#ifndef FF_RUN_JOB_H
#define FF_RUN_JOB_H

#include <stdint.h>
#include <stdio.h>

#include "cli/cli.h"
#include "footfe/case.h"
#include "footfe/result.h"
#include "footfe/solver.h"

typedef struct ff_run_opts {
  double h;        /* > 0: the mesh size instead of the case's */
  int nthreads;
  int quiet;
} ff_run_opts;

typedef struct ff_run_job {
  ff_case c;
  ff_foot f;
  ff_tissues t;
  ff_tendons td;
  int have_td;
  ff_case_model cm;
  ff_result r;
  ff_solve_stats st;
} ff_run_job;

void ff_run_job_init(ff_run_job *job);
void ff_run_job_free(ff_run_job *job);
/* Read the case and the files it names, add the operations of extra (may be NULL; they are
 * moved, extra is left empty) to its surgery, apply it, and check the case against the files. */
int ff_run_load(const char *path, ff_surgery *extra, ff_run_job *job, ff_ctx *ctx);
/* Build the model (progress lines and the load table unless quiet). */
/* The options footfe run and footfe stance share (the common ones and --h): 1 if argv[*i] was
 * one (and its value taken), 0 if not, -1 on a bad value (reported). */
int ff_run_option(int argc, char **argv, int *i, ff_cli_common *cc, ff_run_opts *o);
int ff_run_build(ff_run_job *job, const ff_run_opts *o, ff_ctx *ctx);
int ff_run_solve(ff_run_job *job, const ff_run_opts *o, ff_ctx *ctx);
/* Ground reaction, the ankle hold's force and moment, and the norm of the unbalanced force. */
void ff_run_ground_pull(const ff_run_job *job, int *npull, double *largest);
void ff_run_reactions(const ff_run_job *job, double grf[3], double hold_f[3], double hold_m[3], double *imbalance);
/* The result files into outdir; keep (may be NULL) receives the post-processed figures (free
 * with ff_run_post_free). */
struct ff_run_post;
int ff_run_write(ff_run_job *job, const char *outdir, double t_wall, struct ff_run_post *keep, ff_ctx *ctx);

/* A case run's figures kept on disk as a record (footfe stance and sweep: what a child of --jobs N
 * hands its parent, and what --resume takes instead of solving again). The record starts with a
 * header: its kind, the footfe version, the layout (the sizes of the caller's structs) and the key
 * of what the run depends on; the caller writes and reads the rest. */
/* The key of a run of the case at path (loaded in job): the bytes of the footfe executable, of the
 * case, model, tissue and tendon files, and --h. Never 0. */
uint64_t ff_run_key(const char *path, const ff_run_job *job, const ff_run_opts *o);
/* Create the record file with its header; NULL if it cannot be written. */
FILE *ff_run_record_create(const char *path, const char kind[8], const uint32_t layout[3], uint64_t key);
/* Open a record file, positioned after its header, if the header is of this kind, version and
 * layout and (key not 0) of this key; else NULL. */
FILE *ff_run_record_open(const char *path, const char kind[8], const uint32_t layout[3], uint64_t key);

#endif
