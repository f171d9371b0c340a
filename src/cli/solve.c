/* footfe solve: read a deck, solve every step, write the results (see usage in main.c). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <omp.h>

#include "cli/cli.h"
#include "footfe/diag.h"
#include "footfe/io.h"
#include "footfe/solver.h"

typedef struct solve_job {
  const char *outdir;
  int series;        /* write a VTU per converged increment and result.pvd */
  int quiet;
  int nfiles, cap;
  char **files;      /* series file names relative to outdir */
  double *times;
  double t_output;
  ff_csv_requests req; /* print-request files of the step in progress (NULL between steps) */
  int last_increment;  /* increment count of the last converged increment passed to increment_done */
  ff_ctx *ctx;
} solve_job;

static void progress(void *data, const ff_progress *p) {
  const solve_job *job = data;
  if (job->quiet) return;
  printf("step %d  inc %3d  load %8.4f  iter %2d %c  residual %9.3e  energy %9.3e  ls %4.2f  %7.2f s\n", p->step,
         p->increment, p->load_factor, p->iteration, p->tangent ? 'K' : 'q', p->residual, p->energy, p->line_search,
         p->elapsed);
  fflush(stdout);
}

static int write_pvd(solve_job *job) {
  char path[4096];
  snprintf(path, sizeof(path), "%s/result.pvd", job->outdir);
  return ff_pvd_write(path, job->nfiles, (const char *const *)job->files, job->times, job->ctx);
}

static int increment_done(void *data, const ff_model *m, const ff_result *r, int last_of_step) {
  solve_job *job = data;
  double t0 = ff_wtime();
  int err = FF_OK;
  /* Print requests: a step's files are open from its first converged increment to its last,
   * collecting the increments their FREQUENCY asks for (and the last); for a step that fails,
   * finish_requests adds the last converged state after the solve. */
  if (!job->req) FF_TRY(ff_csv_requests_open(job->outdir, m, r->step, &job->req, job->ctx));
  FF_TRY(ff_csv_requests_add(job->req, r, last_of_step, job->ctx));
  job->last_increment = r->increment;
  if (last_of_step) {
    FF_TRY(ff_csv_requests_commit(job->req, job->ctx));
    ff_csv_requests_destroy(&job->req);
  }
  if (!job->series) goto cleanup;
  if (job->nfiles >= job->cap) {
    int cap = job->cap ? 2 * job->cap : 32;
    char **f = realloc(job->files, sizeof(char *) * (size_t)cap);
    if (!f) return ff_error(job->ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory");
    job->files = f;
    double *t = realloc(job->times, sizeof(double) * (size_t)cap);
    if (!t) return ff_error(job->ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory");
    job->times = t;
    job->cap = cap;
  }
  char name[64], path[4096];
  snprintf(name, sizeof(name), "series/result_%04d.vtu", job->nfiles + 1);
  snprintf(path, sizeof(path), "%s/%s", job->outdir, name);
  FF_TRY(ff_vtu_write(path, m, r, NULL, 0, job->ctx));
  FF_TRY(ff_strdup(name, &job->files[job->nfiles], job->ctx));
  /* Time of the series: step index plus the fraction of the step reached. */
  double period = m->step[r->step].period > 0 ? m->step[r->step].period : 1.0;
  job->times[job->nfiles] = r->step + r->time / period;
  job->nfiles++;
  FF_TRY(write_pvd(job));
cleanup:
  job->t_output += ff_wtime() - t0;
  return err;
}

/* After a solve that failed in step s (the first not completed): the last converged state closes
 * the step's print-request files. It is the last increment that converged in s or, when none
 * did, the state s started from (written as increment 0 at time 0 of s, as Abaqus writes its zero
 * increment). r is the solver's final result, whose counters are not those of the step. */
static int finish_requests(solve_job *job, const ff_model *m, const ff_result *r, int s) {
  int err = FF_OK;
  if (s < 0 || s >= m->nstep) return FF_OK;
  ff_result last = *r; /* same arrays, the step's own counters */
  last.step = s;
  if (job->req) last.increment = job->last_increment;
  else {
    last.increment = 0;
    last.time = 0;
    FF_TRY(ff_csv_requests_open(job->outdir, m, s, &job->req, job->ctx));
  }
  FF_TRY(ff_csv_requests_add(job->req, &last, 1, job->ctx));
  FF_TRY(ff_csv_requests_commit(job->req, job->ctx));
cleanup:
  ff_csv_requests_destroy(&job->req);
  return err;
}

/* v as the name of a linear-solver backend (its registered spelling), or NULL after an error. */
static const char *linear_solver_name(const char *v) {
  char list[256] = "";
  for (int i = 0; i < ff_diag_linsol_count(); i++) {
    const char *name = ff_diag_linsol_name(i);
    if (!strcmp(v, name)) return name;
    snprintf(list + strlen(list), sizeof(list) - strlen(list), "%s%s", i ? " or " : "", name);
  }
  fprintf(stderr, "footfe: error: --linear-solver expects %s, got '%s'\n", list, v);
  return NULL;
}

/* The name of an iteration method in summary.json and on the command line. */
static const char *method_name(int method) { return method == FF_METHOD_NEWTON ? "newton" : "bfgs"; }

static int write_summary(const char *path, const ff_model *m, const ff_solver_options *opt, const ff_solve_stats *st,
                         double t_output, double t_read, ff_ctx *ctx) {
  int err = FF_OK;
  cJSON *root = cJSON_CreateObject();
  FF_CHECK(ctx, root != NULL, FF_ERR_MEMORY, "out of memory (summary)");
  cJSON_AddStringToObject(root, "units", "mm, N, MPa, s");
  cJSON_AddStringToObject(root, "footfe_version", FF_VERSION);
  cJSON_AddStringToObject(root, "model", m->source ? m->source : "");
  cJSON_AddBoolToObject(root, "converged", st->converged);
  cJSON_AddStringToObject(root, "reason", ff_reason_name(st->reason));
  cJSON_AddStringToObject(root, "message", st->message);
  cJSON_AddNumberToObject(root, "steps", m->nstep);
  cJSON_AddNumberToObject(root, "steps_completed", st->nsteps_done);
  cJSON_AddNumberToObject(root, "load_increments", st->nincrements);
  cJSON_AddStringToObject(root, "method", method_name(opt->method));
  cJSON_AddStringToObject(root, "linear_solver", opt->linear_solver ? opt->linear_solver : "cholmod");
  cJSON_AddNumberToObject(root, "newton_iterations", st->niterations);
  cJSON_AddNumberToObject(root, "factorisations", st->nfactorisations);
  cJSON_AddNumberToObject(root, "quasi_newton_iterations", st->nquasi);
  cJSON_AddNumberToObject(root, "quasi_newton_rejected", st->nrejected);
  cJSON_AddNumberToObject(root, "newton_retries", st->nretries);
  cJSON_AddNumberToObject(root, "cutbacks", st->ncutbacks);
  cJSON *inc = cJSON_AddArrayToObject(root, "increments");
  for (int i = 0; i < st->nincrements; i++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "step", st->inc[i].step + 1);
    cJSON_AddNumberToObject(o, "time", st->inc[i].time);
    cJSON_AddNumberToObject(o, "iterations", st->inc[i].iterations);
    cJSON_AddNumberToObject(o, "cutbacks", st->inc[i].cutbacks);
    cJSON_AddItemToArray(inc, o);
  }
  cJSON *res = cJSON_AddArrayToObject(root, "residual_history");
  for (int i = 0; i < st->niterations; i++) cJSON_AddItemToArray(res, cJSON_CreateNumber(st->residuals[i]));
  cJSON *t = cJSON_AddObjectToObject(root, "wall_time_s");
  cJSON_AddNumberToObject(t, "read", t_read);
  cJSON_AddNumberToObject(t, "setup", st->t_setup);
  cJSON_AddNumberToObject(t, "assembly", st->t_assembly);
  cJSON_AddNumberToObject(t, "factorisation", st->t_factor);
  cJSON_AddNumberToObject(t, "solve", st->t_solve);
  cJSON_AddNumberToObject(t, "output", t_output);
  cJSON_AddNumberToObject(t, "total", st->t_total + t_output + t_read);
  cJSON_AddNumberToObject(root, "dofs", st->ndof);
  cJSON_AddNumberToObject(root, "free_dofs", st->nfree);
  cJSON_AddNumberToObject(root, "factor_nonzeros", st->nnz_factor);
  cJSON_AddNumberToObject(root, "factor_flops", st->flops_factor);
  cJSON_AddStringToObject(root, "ordering", st->ordering ? st->ordering : "");
  cJSON_AddBoolToObject(root, "ldlt_fallback_used", st->used_ldl);
  cJSON_AddNumberToObject(root, "ldlt_factorisations", st->nldl);
  cJSON_AddNumberToObject(root, "damped_factorisations", st->ndamped);
  cJSON_AddNumberToObject(root, "extrapolated_increments", st->nextrapolated);
  cJSON_AddNumberToObject(root, "shortened_corrections", st->ncapped);
  cJSON_AddNumberToObject(root, "overstretched_rods", st->overstretched_rods);
  cJSON_AddNumberToObject(root, "threads", st->nthreads);
  cJSON_AddNumberToObject(root, "peak_memory_bytes", (double)ff_peak_rss());
  cJSON_AddNumberToObject(root, "nodes", m->nnode);
  cJSON_AddNumberToObject(root, "hex8_elements", m->nhex);
  cJSON_AddNumberToObject(root, "rod_elements", m->nrod);
  FF_TRY(ff_cli_write_json(path, root, ctx));
cleanup:
  cJSON_Delete(root);
  return err;
}

int ff_cli_solve(int argc, char **argv) {
  const char *deck = NULL;
  ff_cli_common c = {0};
  int series = 1, method = -1; /* -1: the library's default */
  const char *linear_solver = NULL; /* NULL: the library's default */
  double tol_force = -1, tol_energy = -1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v;
    int k = ff_cli_common_option(argc, argv, &i, &c);
    if (k < 0) return FF_EXIT_INPUT;
    if (k > 0) continue;
    if (!strcmp(a, "--tol-force") || !strcmp(a, "--tol-energy")) {
      double t;
      if (!(v = ff_cli_value(argc, argv, &i)) || ff_cli_parse_double(a, v, 0, 1, 1, &t)) return FF_EXIT_INPUT;
      if (!strcmp(a, "--tol-force")) tol_force = t;
      else tol_energy = t;
    } else if (!strcmp(a, "--method")) {
      if (!(v = ff_cli_value(argc, argv, &i))) return FF_EXIT_INPUT;
      if (!strcmp(v, "newton")) method = FF_METHOD_NEWTON;
      else if (!strcmp(v, "bfgs")) method = FF_METHOD_BFGS;
      else {
        fprintf(stderr, "footfe: error: --method expects newton or bfgs, got '%s'\n", v);
        return FF_EXIT_INPUT;
      }
    } else if (!strcmp(a, "--linear-solver")) {
      if (!(v = ff_cli_value(argc, argv, &i)) || !(linear_solver = linear_solver_name(v))) return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--no-series")) series = 0;
    else if (ff_cli_positional("solve", "deck", a, &deck)) return FF_EXIT_INPUT;
  }
  const char *outdir = c.outdir;
  int quiet = c.quiet, nthreads = c.nthreads;
  if (!deck || !outdir) {
    fprintf(stderr, "footfe: error: usage: footfe solve DECK.inp -o DIR [--threads N] [--quiet] [--no-series] "
                    "[--method newton|bfgs] [--tol-force R] [--tol-energy E] [--linear-solver cholmod|umfpack]\n");
    return FF_EXIT_INPUT;
  }
  ff_ctx ctx;
  ff_cli_ctx_init(&ctx, &quiet, nthreads);

  int err = FF_OK, code = FF_EXIT_OK;
  ff_model m;
  ff_model_init(&m);
  ff_result r = {0};
  ff_solve_stats st = {0};
  solve_job job = {.outdir = outdir, .series = series, .quiet = quiet, .ctx = &ctx};
  char path[4096];

  double t0 = ff_wtime();
  FF_TRY(ff_inp_read(deck, &m, &ctx));
  double t_read = ff_wtime() - t0;
  FF_TRY(ff_cli_mkdirs(outdir, &ctx));
  if (series) {
    snprintf(path, sizeof(path), "%s/series", outdir);
    FF_TRY(ff_cli_mkdirs(path, &ctx));
  }
  ff_log(&ctx, FF_LOG_INFO, "footfe %s: %s: %d nodes, %d hex8, %d rods, %d steps, %d threads", FF_VERSION, deck,
         m.nnode, m.nhex, m.nrod, m.nstep, nthreads > 0 ? nthreads : omp_get_max_threads());
  FF_TRY(ff_result_alloc(&r, &m, &ctx));
  ff_solver_options opt;
  ff_solver_options_default(&opt);
  opt.nthreads = nthreads;
  if (method >= 0) opt.method = method;
  if (tol_force > 0) opt.tol_force = tol_force;
  if (tol_energy > 0) opt.tol_energy = tol_energy;
  opt.linear_solver = linear_solver;
  if (getenv("FF_NO_DAMPED")) opt.damped_fallback = 0;
  opt.progress = progress;
  opt.progress_data = &job;
  opt.increment_done = increment_done;
  opt.increment_data = &job;
  FF_TRY(ff_solve(&m, &opt, &r, &st, &ctx));

  double t1 = ff_wtime();
  snprintf(path, sizeof(path), "%s/result.vtu", outdir);
  FF_TRY(ff_vtu_write(path, &m, &r, NULL, 0, &ctx));
  snprintf(path, sizeof(path), "%s/nodes.csv", outdir);
  FF_TRY(ff_csv_write_nodes(path, &m, &r, &ctx));
  snprintf(path, sizeof(path), "%s/elements.csv", outdir);
  FF_TRY(ff_csv_write_elements(path, &m, &r, &ctx));
  if (!st.converged) FF_TRY(finish_requests(&job, &m, &r, st.nsteps_done));
  job.t_output += ff_wtime() - t1;
  snprintf(path, sizeof(path), "%s/summary.json", outdir);
  FF_TRY(write_summary(path, &m, &opt, &st, job.t_output, t_read, &ctx));

  if (st.converged) {
    ff_log(&ctx, FF_LOG_INFO, "converged: %d increments, %d Newton iterations, %.2f s; results in %s",
           st.nincrements, st.niterations, st.t_total + job.t_output + t_read, outdir);
  } else {
    fprintf(stderr, "footfe: did not converge: %s: %s\n", ff_reason_name(st.reason), st.message);
    fprintf(stderr, "footfe: the last converged state (load factor %.4g of step %d) is written to %s\n",
            m.step[r.step].period > 0 ? r.time / m.step[r.step].period : r.time, r.step + 1, outdir);
    code = FF_EXIT_NOT_CONVERGED;
  }

cleanup:
  if (err) code = ff_cli_report(&ctx, err);
  ff_csv_requests_destroy(&job.req);
  for (int i = 0; i < job.nfiles; i++) free(job.files[i]);
  free(job.files);
  free(job.times);
  ff_solve_stats_free(&st);
  ff_result_free(&r);
  ff_model_free(&m);
  return code;
}
