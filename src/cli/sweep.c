/* footfe sweep BASE.yaml VARIANT.yaml... -o DIR: one case and its variants (surgical
 * alternatives, cases/surgery/), each run as footfe run would into DIR/<name>/, each variant
 * compared with the base as footfe compare would into DIR/<name>/compare/, and the variants
 * ranked by how much they raise the stress of the bones: ranking.csv and ranking.md
 * (docs/surgery.md). A variant that fails is reported and ranked last; the others go on. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/run_job.h"
#include "footfe/io.h"
#include "footfe/sites.h"

typedef struct variant {
  const char *path;
  char name[256];
  char dir[4096];
  int ran, converged;
  char message[1200];
  double wall;
  /* against the base */
  int compared;
  double rise, rise_pct;     /* the largest rise of a bone's robust von Mises (MPa, and % of before) */
  char rise_bone[128];
  double fall, fall_pct;     /* the largest fall (MPa, negative) */
  char fall_bone[128];
  double mean_abs_pct;       /* mean |change| over the bones in both */
  double peak_pct, area_pct; /* plantar peak pressure and contact area */
  char bundle[128];          /* the bundle whose force changes most (N) */
  double bundle_delta;
  int appear, vanish, move;
  char surgery[4096];
  uint64_t key;              /* what it was run from (ff_run_key) */
  int resumed;               /* taken from an earlier run (--resume) */
} variant;

/* ---- a variant's record on disk ------------------------------------------------------------
 * Every case leaves its run's record in DIR/.<file stem>.variant (run_job.h: a header, then the
 * struct, whose only pointer, path, is the parent's argv and is set again on reading). The parent
 * of --jobs N reads it from there, and --resume takes a converged case from there instead of
 * solving it again if it was run by this footfe from the same files at the same --h (ff_run_key). */
static const char variant_kind[8] = {'F', 'F', 'V', 'A', 'R', 'I', 'A', '1'};
static const uint32_t variant_layout[3] = {(uint32_t)sizeof(variant), 0, 0};

static void stem(const char *path, char *out, size_t n) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  size_t len = strcspn(b, ".");
  snprintf(out, n, "%.*s", (int)(len < n ? len : n - 1), b);
}

/* DIR/.<stem of the case file>.variant */
static void record_file(const char *outdir, const char *case_path, char *path, size_t n) {
  char s[256];
  stem(case_path, s, sizeof(s));
  snprintf(path, n, "%s/.%s.variant", outdir, s);
}

static int record_save(const char *path, const variant *V) {
  FILE *f = ff_run_record_create(path, variant_kind, variant_layout, V->key);
  if (!f) return -1;
  const int ok = fwrite(V, sizeof(*V), 1, f) == 1;
  return fclose(f) == 0 && ok ? 0 : -1;
}

/* Into *V (its path kept) if the record is there, of this layout and (key not 0) of this key. */
static int record_load(const char *path, uint64_t key, variant *V) {
  FILE *f = ff_run_record_open(path, variant_kind, variant_layout, key);
  if (!f) return -1;
  variant got; /* read aside: a short record must not overwrite what the caller holds */
  const int ok = fread(&got, sizeof(got), 1, f) == 1;
  fclose(f);
  if (!ok) return -1;
  got.path = V->path;
  *V = got;
  return 0;
}

/* One case run into DIR/<name>/ (as footfe run), its record into DIR/.<stem>.variant; with
 * resume, a converged case of an earlier run of the same files taken from its record. */
static int run_one(variant *V, const char *outdir, const ff_run_opts *o, int resume, ff_ctx *ctx) {
  int err = FF_OK;
  ff_run_job job;
  ff_run_job_init(&job);
  double t0 = ff_wtime();
  char rpath[4200];
  record_file(outdir, V->path, rpath, sizeof(rpath));
  if (!o->quiet) printf("\n== %s\n", V->path);
  FF_TRY(ff_run_load(V->path, NULL, &job, ctx));
  const uint64_t key = ff_run_key(V->path, &job, o);
  if (resume) {
    variant was = *V;
    if (record_load(rpath, key, &was) == 0 && was.converged) {
      *V = was;
      V->resumed = 1;
      if (!o->quiet) printf("%s: converged in an earlier run of the same files (%s), taken as it is (--resume)\n", V->path, V->dir);
      ff_run_job_free(&job);
      return record_save(rpath, V) ? ff_error(ctx, FF_ERR_IO, __FILE__, __LINE__, "cannot write %s", rpath) : FF_OK;
    }
  }
  V->key = key;
  snprintf(V->name, sizeof(V->name), "%s", job.c.name);
  FF_CHECK(ctx, (size_t)snprintf(V->dir + strlen(V->dir), sizeof(V->dir) - strlen(V->dir), "/%s", job.c.name) <
                    sizeof(V->dir) - strlen(V->dir),
           FF_ERR_INPUT, "the output folder's name is too long");
  FF_TRY(ff_run_build(&job, o, ctx));
  V->surgery[0] = '\0';
  for (int k = 0; k < job.c.surgery.nop; k++) {
    char done[1024];
    size_t n = strlen(V->surgery);
    ff_surgery_describe(&job.c.surgery.op[k], job.cm.fm.surgery_count ? job.cm.fm.surgery_count[k] : 0, done, sizeof(done));
    snprintf(V->surgery + n, sizeof(V->surgery) - n, "%s%s", k ? "; " : "", done);
  }
  V->ran = 1;
  FF_TRY(ff_case_check_balance(&job.c, &job.cm, ctx));
  FF_TRY(ff_run_solve(&job, o, ctx));
  V->converged = job.st.converged;
  snprintf(V->message, sizeof(V->message), "%s", job.st.message);
  FF_TRY(ff_run_write(&job, V->dir, ff_wtime() - t0, NULL, ctx));
cleanup:
  V->wall = ff_wtime() - t0;
  if (err) {
    snprintf(V->message, sizeof(V->message), "%.*s", (int)sizeof(V->message) - 1, ctx->err_msg);
    fprintf(stderr, "footfe: %s: %s\n", V->path, ctx->err_msg);
    ff_error_clear(ctx);
  }
  if (record_save(rpath, V)) {
    fprintf(stderr, "footfe: %s: cannot write %s\n", V->path, rpath);
    if (!err) err = FF_ERR_IO;
  }
  ff_run_job_free(&job);
  return err == FF_ERR_MEMORY || err == FF_ERR_INTERNAL ? err : FF_OK;
}

static double pct(double before, double after) { return before > 0 ? 100.0 * (after - before) / before : NAN; }

/* A converged variant against the converged base: the comparison written, the figures kept. */
static int compare_one(const ff_result_dir *rb, const ff_sites *sb, variant *V, ff_ctx *ctx) {
  int err = FF_OK;
  ff_result_dir ra;
  ff_sites sa;
  ff_compare c;
  char out[4200];
  ff_result_dir_init(&ra);
  ff_sites_init(&sa);
  ff_compare_init(&c);
  FF_TRY(ff_result_dir_read(V->dir, &ra, ctx));
  FF_TRY(ff_sites_compute(&ra, NULL, &sa, ctx));
  FF_TRY(ff_compare_compute(rb, sb, &ra, &sa, &c, ctx));
  snprintf(out, sizeof(out), "%s/compare", V->dir);
  FF_TRY(ff_cli_mkdirs(out, ctx));
  FF_TRY(ff_compare_write(out, rb, sb, &ra, &sa, &c, ctx));
  V->rise = -HUGE_VAL, V->fall = HUGE_VAL;
  double sum = 0;
  int n = 0;
  for (int b = 0; b < c.nbone; b++) {
    const ff_compare_bone *B = &c.bone[b];
    if (!B->in[0] || !B->in[1]) continue;
    double p = pct(B->robust[0], B->robust[1]), d = B->robust[1] - B->robust[0];
    if (!isfinite(p)) continue;
    sum += fabs(p), n++;
    if (d > V->rise) V->rise = d, V->rise_pct = p, snprintf(V->rise_bone, sizeof(V->rise_bone), "%s", B->name);
    if (d < V->fall) V->fall = d, V->fall_pct = p, snprintf(V->fall_bone, sizeof(V->fall_bone), "%s", B->name);
  }
  V->mean_abs_pct = n ? sum / n : NAN;
  V->peak_pct = c.has_plantar[0] && c.has_plantar[1] ? pct(c.plantar_peak[0], c.plantar_peak[1]) : NAN;
  V->area_pct = c.has_plantar[0] && c.has_plantar[1] ? pct(c.contact_area[0], c.contact_area[1]) : NAN;
  V->bundle_delta = 0;
  for (int i = 0; i < c.nbundle; i++) {
    const ff_compare_value *B = &c.bundle[i];
    if (!B->in[0] || !B->in[1]) continue;
    double d = B->v[1] - B->v[0];
    if (fabs(d) > fabs(V->bundle_delta)) V->bundle_delta = d, snprintf(V->bundle, sizeof(V->bundle), "%s", B->name);
  }
  for (int i = 0; i < c.nsite; i++) {
    V->appear += c.site[i].change == FF_SITE_APPEARS;
    V->vanish += c.site[i].change == FF_SITE_VANISHES;
    V->move += c.site[i].change == FF_SITE_MOVES;
  }
  V->compared = 1;
cleanup:
  ff_compare_free(&c);
  ff_sites_free(&sa);
  ff_result_dir_free(&ra);
  return err;
}

static int rank_cmp(const void *a, const void *b) {
  const variant *x = *(variant *const *)a, *y = *(variant *const *)b;
  if (x->compared != y->compared) return x->compared ? -1 : 1;
  if (!x->compared) return 0;
  return (x->rise > y->rise) - (x->rise < y->rise);
}

static int write_ranking(const char *outdir, const variant *base, variant **order, int n, ff_ctx *ctx) {
  int err = FF_OK;
  char path[4200];
  ff_outfile csv = {0}, md = {0};
  snprintf(path, sizeof(path), "%s/ranking.csv", outdir);
  FF_TRY(ff_outfile_open(&csv, path, ctx));
  fprintf(csv.fp, "# footfe sweep: variants of %s ranked by the largest rise of a bone's robust von Mises stress "
                  "(docs/surgery.md). Units: %%, N, s.\n", base->path);
  fprintf(csv.fp, "rank,variant,case,converged,largest_rise_mpa,largest_rise_pct,rise_bone,largest_fall_mpa,largest_fall_pct,"
                  "fall_bone,mean_abs_change_pct,"
                  "plantar_peak_change_pct,contact_area_change_pct,bundle_most_changed,bundle_change_n,sites_appear,"
                  "sites_vanish,sites_move,wall_s,surgery\n");
  for (int i = 0; i < n; i++) {
    const variant *V = order[i];
    fprintf(csv.fp, "%d,", V->compared ? i + 1 : 0);
    ff_csv_put_text(csv.fp, V->name[0] ? V->name : V->path);
    fprintf(csv.fp, ",");
    ff_csv_put_text(csv.fp, V->path);
    fprintf(csv.fp, ",%d,", V->converged);
    if (V->compared)
      fprintf(csv.fp, "%.3f,%.2f,%s,%.3f,%.2f,%s,%.2f,%.2f,%.2f,%s,%.1f,%d,%d,%d,", V->rise, V->rise_pct, V->rise_bone,
              V->fall, V->fall_pct, V->fall_bone, V->mean_abs_pct, V->peak_pct, V->area_pct, V->bundle, V->bundle_delta,
              V->appear, V->vanish, V->move);
    else fprintf(csv.fp, ",,,,,,,,,,,,,,");
    fprintf(csv.fp, "%.1f,", V->wall);
    ff_csv_put_text(csv.fp, V->surgery);
    fprintf(csv.fp, "\n");
  }
  FF_TRY(ff_outfile_commit(&csv, ctx));
  snprintf(path, sizeof(path), "%s/ranking.md", outdir);
  FF_TRY(ff_outfile_open(&md, path, ctx));
  FILE *f = md.fp;
  fprintf(f, "# Surgical alternatives ranked\n\nBase case `%s` (%s, %s in %.1f s). Each variant is compared with it "
             "(its `compare/compare.md`); they are ranked by the **largest rise of a bone's robust peak von Mises "
             "stress** in MPa (the robust figure of docs/sites.md: one bad element cannot make it; the %% of the bone's "
             "own figure beside it): the variant that overloads no bone ranks first. Units: MPa, %%, N, s.\n\n",
          base->path, base->name, base->converged ? "converged" : "did not converge", base->wall);
  fprintf(f, "| rank | variant | largest rise | largest fall | mean abs. change | plantar peak | contact area | "
             "bundle most changed | sites +/-/moved | time |\n|---:|---|---|---|---:|---:|---:|---|---|---:|\n");
  for (int i = 0; i < n; i++) {
    const variant *V = order[i];
    if (!V->compared) {
      fprintf(f, "| - | %s | %s | | | | | | | %.1f s |\n", V->name[0] ? V->name : V->path,
              V->ran ? (V->converged ? "not compared" : "did not converge") : "failed", V->wall);
      continue;
    }
    fprintf(f, "| %d | %s | %+.2f MPa, %+.0f %% (%s) | %+.2f MPa, %+.0f %% (%s) | %.1f %% | %+.1f %% | %+.1f %% | %s %+.1f N "
               "| %d / %d / %d | %.1f s |\n",
            i + 1, V->name, V->rise, V->rise_pct, V->rise_bone, V->fall, V->fall_pct, V->fall_bone, V->mean_abs_pct, V->peak_pct,
            V->area_pct, V->bundle[0] ? V->bundle : "-", V->bundle_delta, V->appear, V->vanish, V->move, V->wall);
  }
  fprintf(f, "\n## The variants\n\n");
  for (int i = 0; i < n; i++) {
    const variant *V = order[i];
    fprintf(f, "- **%s** (`%s`): %s%s%s\n", V->name[0] ? V->name : V->path, V->path, V->surgery[0] ? V->surgery : "no surgery",
            V->converged ? "" : "; ", V->converged ? "" : V->message);
  }
  FF_TRY(ff_outfile_commit(&md, ctx));
cleanup:
  ff_outfile_abort(&csv);
  ff_outfile_abort(&md);
  return err;
}

/* ---- variants in parallel (--jobs N) -------------------------------------------------------
 * Each case runs in a child process (ff_cli_forked) with its lines in DIR/<file stem>.log and
 * hands its variant record to the parent through DIR/.<file stem>.variant. The comparisons then
 * run in the parent, on the results the children wrote, as after a run one after the other. */
typedef struct sweep_par {
  variant *V;
  const ff_run_opts *o;
  const char *outdir;
  int resume;
} sweep_par;

static void sp_log(int k, void *data, char *path, size_t n) {
  const sweep_par *A = data;
  char s[256];
  stem(A->V[k].path, s, sizeof(s));
  snprintf(path, n, "%s/%s.log", A->outdir, s);
}

static int sp_child(int k, void *data, int nthreads, ff_ctx *ctx) {
  const sweep_par *A = data;
  ff_run_opts oc = *A->o;
  oc.nthreads = nthreads;
  return run_one(&A->V[k], A->outdir, &oc, A->resume, ctx);
}

static const char *sp_name(int k, void *data) {
  const sweep_par *A = data;
  return A->V[k].path;
}

static void sp_started(int k, void *data) {
  const sweep_par *A = data;
  char log[4200];
  sp_log(k, data, log, sizeof(log));
  if (!A->o->quiet) printf("sweep: %s started (its lines in %s)\n", A->V[k].path, log);
}

static void sp_done(int k, void *data, int ok, const char *how, double wall) {
  const sweep_par *A = data;
  variant *V = &A->V[k];
  char path[4200], log[4200];
  record_file(A->outdir, V->path, path, sizeof(path));
  sp_log(k, data, log, sizeof(log));
  if (!(ok && record_load(path, 0, V) == 0)) {
    V->ran = V->converged = 0;
    V->wall = wall;
    snprintf(V->message, sizeof(V->message), "its process ended abnormally (%s; see %.900s)", how, log);
    fprintf(stderr, "footfe: %s: %s\n", V->path, V->message);
  }
  if (!A->o->quiet) {
    if (V->resumed) printf("sweep: %s converged in an earlier run (%.0f s then), taken as it is\n", V->path, V->wall);
    else
      printf("sweep: %s %s (%.0f s)\n", V->path, V->converged ? "converged" : V->ran ? "did not converge" : "did not run",
             V->wall);
  }
}

static void usage_error(void) {
  fprintf(stderr, "footfe: error: usage: footfe sweep BASE.yaml VARIANT.yaml... -o DIR [--h H] [--threads N] [--jobs N] [--resume] [--quiet]\n");
}

int ff_cli_sweep(int argc, char **argv) {
  ff_cli_common cc = {0};
  ff_run_opts o = {0};
  int n = 0, err = FF_OK, code = FF_EXIT_OK;
  variant *V = calloc((size_t)argc, sizeof(*V));
  variant **order = calloc((size_t)argc, sizeof(*order));
  ff_result_dir rb;
  ff_sites sb;
  ff_result_dir_init(&rb);
  ff_sites_init(&sb);
  if (!V || !order) {
    fprintf(stderr, "footfe: error: out of memory\n");
    free(V);
    free(order);
    return FF_EXIT_INPUT;
  }
  int jobs = 1, resume = 0;
  for (int i = 1; i < argc; i++) {
    int k = ff_run_option(argc, argv, &i, &cc, &o);
    if (k < 0) {
      code = FF_EXIT_INPUT;
      goto done;
    }
    if (k > 0) continue;
    if (!strcmp(argv[i], "--jobs")) {
      const char *v = ff_cli_value(argc, argv, &i);
      if (!v || ff_cli_parse_int("--jobs", v, 1, 64, &jobs)) {
        code = FF_EXIT_INPUT;
        goto done;
      }
      continue;
    }
    if (!strcmp(argv[i], "--resume")) {
      resume = 1;
      continue;
    }
    if (argv[i][0] == '-') {
      fprintf(stderr, "footfe: error: sweep: unknown option '%s'\n", argv[i]);
      usage_error();
      code = FF_EXIT_INPUT;
      goto done;
    }
    V[n++].path = argv[i];
  }
  if (n < 2 || !cc.outdir) {
    usage_error();
    code = FF_EXIT_INPUT;
    goto done;
  }
  o.quiet = cc.quiet;
  o.nthreads = cc.nthreads;
  ff_ctx ctx;
  ff_cli_ctx_init(&ctx, &o.quiet, o.nthreads);
  /* every case read and checked first: a typo in the last one should not cost the others' runs */
  for (int i = 0; i < n; i++) {
    ff_run_job job;
    ff_run_job_init(&job);
    err = ff_run_load(V[i].path, NULL, &job, &ctx);
    if (!err) snprintf(V[i].name, sizeof(V[i].name), "%s", job.c.name);
    ff_run_job_free(&job);
    FF_TRY(err);
    /* each case has a folder DIR/<name>/, a log and a record DIR/.<file stem>.*: none shared */
    char si[256], sj[256];
    stem(V[i].path, si, sizeof(si));
    for (int j = 0; j < i; j++) {
      stem(V[j].path, sj, sizeof(sj));
      FF_CHECK(&ctx, strcmp(V[i].name, V[j].name), FF_ERR_INPUT,
               "%s and %s are both named '%s' (their results would share %s/%s/): give each case a name of its own",
               V[j].path, V[i].path, V[i].name, cc.outdir, V[i].name);
      FF_CHECK(&ctx, strcmp(si, sj), FF_ERR_INPUT,
               "%s and %s have the same file name stem '%s' (their logs and records in %s would be one): rename one",
               V[j].path, V[i].path, si, cc.outdir);
    }
  }
  FF_TRY(ff_cli_mkdirs(cc.outdir, &ctx));
  for (int i = 0; i < n; i++) snprintf(V[i].dir, sizeof(V[i].dir), "%s", cc.outdir);
  if (jobs > 1) {
    sweep_par A = {V, &o, cc.outdir, resume};
    const ff_cli_fork_ops ops = {.child = sp_child, .log = sp_log, .started = sp_started, .done = sp_done,
                                 .name = o.quiet ? NULL : sp_name, .command = "sweep"};
    FF_TRY(ff_cli_forked(n, jobs, o.nthreads, &ops, &A, &ctx));
  } else
    for (int i = 0; i < n; i++) FF_TRY(run_one(&V[i], cc.outdir, &o, resume, &ctx));
  if (V[0].converged) {
    FF_TRY(ff_result_dir_read(V[0].dir, &rb, &ctx));
    FF_TRY(ff_sites_compute(&rb, NULL, &sb, &ctx));
    for (int i = 1; i < n; i++)
      if (V[i].converged) {
        err = compare_one(&rb, &sb, &V[i], &ctx);
        if (err == FF_ERR_MEMORY || err == FF_ERR_INTERNAL) goto cleanup;
        if (err) {
          snprintf(V[i].message, sizeof(V[i].message), "%.*s", (int)sizeof(V[i].message) - 1, ctx.err_msg);
          fprintf(stderr, "footfe: comparing %s: %s\n", V[i].path, ctx.err_msg);
          ff_error_clear(&ctx);
          err = FF_OK;
        }
      }
  }
  for (int i = 1; i < n; i++) order[i - 1] = &V[i];
  qsort(order, (size_t)n - 1, sizeof(*order), rank_cmp);
  FF_TRY(write_ranking(cc.outdir, &V[0], order, n - 1, &ctx));
  if (!o.quiet) {
    printf("\nranking (largest rise of a bone's robust von Mises against %s):\n", V[0].name);
    for (int i = 0; i < n - 1; i++) {
      const variant *W = order[i];
      if (W->compared)
        printf("  %d. %-30s %+6.2f MPa (%+.0f %%, %s)  %.1f s\n", i + 1, W->name, W->rise, W->rise_pct, W->rise_bone,
               W->wall);
      else printf("  -. %-32s %s  %.1f s\n", W->name[0] ? W->name : W->path, W->ran ? "did not converge" : "failed", W->wall);
    }
    printf("in %s/ranking.md\n", cc.outdir);
  }
  if (!V[0].converged) {
    fprintf(stderr, "footfe: the base case %s did not converge: nothing to compare with\n", V[0].path);
    code = FF_EXIT_NOT_CONVERGED;
  }
  for (int i = 1; i < n; i++)
    if (!V[i].converged) code = FF_EXIT_NOT_CONVERGED;
cleanup:
  if (err) code = ff_cli_report(&ctx, err);
done:
  ff_sites_free(&sb);
  ff_result_dir_free(&rb);
  free(V);
  free(order);
  return code;
}
