/* footfe stance: the six subphases of seed 001 one after the other, or --jobs N at a time in
 * processes of their own (each as footfe run writes it, into DIR/<subphase>/), then the stance
 * report: stance.csv and stance_report.md with the
 * ground reaction against the typical curve, Table 3 side by side with the seed's test, and the
 * seed's findings checked one by one (docs/cases.md, "The stance report"). A subphase that fails
 * is reported as such; the others go on. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/cli.h"
#include "cli/run_job.h"
#include "cli/run_post.h"
#include "footfe/runtime.h"
#include "footfe/io.h"
#include "footfe/plantar.h"
#include "footfe/plot.h"

static const char *const subphases[6] = {"initial_contact", "heel_strike", "midstance",
                                         "forefoot_contact", "push_off", "toe_off"};

/* What the report needs of one subphase. */
typedef struct phase {
  const char *name;
  int ran;                 /* the case was read and built */
  int converged;
  char message[1200];      /* the reason it did not converge or could not run */
  double stance_pct;
  double grf[3], hold_f[3], hold_m[3], moment_share, body_weight;
  double imbalance, largest_pull; /* N: applied + ground + hold; the largest skin node's pull on the ground */
  int npull;                      /* skin nodes pulling on the ground */
  double wall, peak_mb;
  int increments, iterations, factorisations, changes, augment;
  ff_run_post post;
  int have_post;
  uint64_t key;            /* what it was run from (ff_run_key) */
  int resumed;             /* taken from an earlier run (--resume) */
} phase;

/* ---- a subphase's figures on disk ----------------------------------------------------------
 * Every subphase leaves its figures in DIR/.<subphase>.phase: a header (what it was run from),
 * the struct with its post-processing's pointers emptied, then the bones and joints the report
 * reads. The parent of --jobs N reads them from there, and --resume takes a converged subphase
 * from there instead of solving it again, if it was run by this very footfe executable (its bytes)
 * from the same case, model, tissue and tendon files (their bytes) at the same --h. */
static const char phase_kind[8] = {'F', 'F', 'P', 'H', 'A', 'S', 'E', '2'};
static const uint32_t phase_layout[3] = {(uint32_t)sizeof(phase), (uint32_t)sizeof(ff_run_bone),
                                         (uint32_t)sizeof(ff_run_joint)};

static void phase_file(char *path, size_t n, const char *outdir, const char *name) {
  snprintf(path, n, "%s/.%s.phase", outdir, name);
}

static int phase_save(const char *path, const phase *P) {
  FILE *f = ff_run_record_create(path, phase_kind, phase_layout, P->key);
  if (!f) return -1;
  /* the struct as it is, its pointers emptied (the bones and joints follow it) */
  phase q = *P;
  q.name = NULL;
  memset(&q.post.grid, 0, sizeof(q.post.grid));
  q.post.bone = NULL, q.post.joint = NULL, q.post.lig = NULL, q.post.nlig = 0;
  q.post.xy = q.post.force = q.post.area = NULL, q.post.face = q.post.region = NULL, q.post.nface = 0;
  int ok = fwrite(&q, sizeof(q), 1, f) == 1 &&
           (q.post.nbone <= 0 || fwrite(P->post.bone, sizeof(ff_run_bone), (size_t)q.post.nbone, f) == (size_t)q.post.nbone) &&
           (q.post.njoint <= 0 || fwrite(P->post.joint, sizeof(ff_run_joint), (size_t)q.post.njoint, f) == (size_t)q.post.njoint);
  return fclose(f) == 0 && ok ? 0 : -1;
}

/* P emptied (its post-processing freed), named again. */
static void phase_reset(phase *P, const char *name) {
  ff_run_post_free(&P->post);
  memset(P, 0, sizeof(*P));
  P->name = name;
}

/* key 0: any key (the parent of --jobs N reading its child's file). */
static int phase_load(const char *path, const char *name, uint64_t key, phase *P) {
  FILE *f = ff_run_record_open(path, phase_kind, phase_layout, key);
  if (!f) return -1;
  int ok = fread(P, sizeof(*P), 1, f) == 1 && P->post.nbone >= 0 && P->post.njoint >= 0 && P->post.nbone < 1000 &&
           P->post.njoint < 1000;
  P->name = name;
  const int nb = ok ? P->post.nbone : 0, nj = ok ? P->post.njoint : 0;
  P->post.nbone = P->post.njoint = 0;
  P->post.bone = nb ? calloc((size_t)nb, sizeof(ff_run_bone)) : NULL;
  P->post.joint = nj ? calloc((size_t)nj, sizeof(ff_run_joint)) : NULL;
  ok = ok && (!nb || (P->post.bone && fread(P->post.bone, sizeof(ff_run_bone), (size_t)nb, f) == (size_t)nb)) &&
       (!nj || (P->post.joint && fread(P->post.joint, sizeof(ff_run_joint), (size_t)nj, f) == (size_t)nj));
  fclose(f);
  if (!ok) {
    phase_reset(P, name);
    return -1;
  }
  P->post.nbone = nb, P->post.njoint = nj;
  return 0;
}

/* One subphase into DIR/<name>/ and its figures into P (and DIR/.<name>.phase); with resume, a
 * converged subphase of an earlier run of the same files is taken from DIR/.<name>.phase. */
static int run_phase(const char *cases, const char *name, const char *outdir, const ff_run_opts *o, int resume,
                     phase *P, ff_ctx *ctx) {
  int err = FF_OK;
  char path[4096], dir[4096], ppath[4096] = "";
  ff_run_job job;
  ff_run_job_init(&job);
  double t0 = ff_wtime();
  FF_CHECK(ctx, (size_t)snprintf(path, sizeof(path), "%s/%s.yaml", cases, name) < sizeof(path) &&
                    (size_t)snprintf(dir, sizeof(dir), "%s/%s", outdir, name) < sizeof(dir) &&
                    strlen(outdir) + strlen(name) + 16 < sizeof(ppath),
           FF_ERR_INPUT, "the case or output folder's name is too long (%s, %s)", cases, outdir);
  phase_file(ppath, sizeof(ppath), outdir, name);
  P->name = name;
  if (!o->quiet) printf("\n== %s (%s)\n", name, path);
  FF_TRY(ff_run_load(path, NULL, &job, ctx));
  const uint64_t key = ff_run_key(path, &job, o);
  if (resume) {
    if (phase_load(ppath, name, key, P) == 0 && P->converged) {
      P->resumed = 1; /* and so it tells the parent of --jobs N */
      if (!o->quiet) printf("%s: converged in an earlier run of the same files (%s), taken as it is (--resume)\n", name, dir);
      ff_run_job_free(&job);
      return phase_save(ppath, P) ? ff_error(ctx, FF_ERR_IO, __FILE__, __LINE__, "cannot write %s", ppath) : FF_OK;
    }
    phase_reset(P, name); /* an earlier run that did not converge, or none */
  }
  P->key = key;
  P->stance_pct = job.c.has_stance_pct ? job.c.stance_pct : NAN;
  P->body_weight = job.c.body_weight;
  FF_TRY(ff_run_build(&job, o, ctx));
  P->ran = 1;
  FF_TRY(ff_case_check_balance(&job.c, &job.cm, ctx));
  FF_TRY(ff_run_solve(&job, o, ctx));
  P->converged = job.st.converged;
  snprintf(P->message, sizeof(P->message), "%s", job.st.message);
  ff_run_reactions(&job, P->grf, P->hold_f, P->hold_m, &P->imbalance);
  ff_run_ground_pull(&job, &P->npull, &P->largest_pull);
  P->moment_share = sqrt(P->hold_m[0] * P->hold_m[0] + P->hold_m[1] * P->hold_m[1] + P->hold_m[2] * P->hold_m[2]) /
                    (job.c.body_weight * job.cm.foot_length);
  P->increments = job.st.nincrements;
  P->iterations = job.st.niterations;
  P->factorisations = job.st.nfactorisations;
  P->changes = job.st.contact_changes;
  P->augment = job.st.naugment;
  FF_TRY(ff_run_write(&job, dir, ff_wtime() - t0, &P->post, ctx));
  P->have_post = 1;
cleanup:
  P->wall = ff_wtime() - t0;
  P->peak_mb = ff_peak_rss() / 1048576.0;
  if (err) {
    snprintf(P->message, sizeof(P->message), "%.*s", (int)sizeof(P->message) - 1, ctx->err_msg);
    fprintf(stderr, "footfe: %s: %s\n", name, ctx->err_msg);
    ff_error_clear(ctx);
  }
  if (ppath[0] && phase_save(ppath, P)) {
    fprintf(stderr, "footfe: %s: cannot write %s\n", name, ppath);
    if (!err) err = FF_ERR_IO;
  }
  ff_run_job_free(&job);
  return err == FF_ERR_MEMORY || err == FF_ERR_INTERNAL ? err : FF_OK; /* input and IO problems of one subphase
                                                                          are reported, the others still run */
}

/* ---- subphases in parallel (--jobs N) ------------------------------------------------------
 * Each subphase runs in a child process (fork) with its share of the threads, its lines in
 * DIR/<subphase>.log; it hands its phase to the parent through DIR/.<subphase>.phase. Results
 * do not depend on the thread count, so they are those of a run one after the other. */
typedef struct parallel {
  const char *cases, *outdir;
  const ff_run_opts *o;
  int resume;
  phase *P;
} parallel;

static void par_log(int k, void *data, char *path, size_t n) {
  const parallel *A = data;
  snprintf(path, n, "%s/%s.log", A->outdir, subphases[k]);
}

/* In the child: subphase k, its figures for the parent in DIR/.<subphase>.phase. */
static int par_child(int k, void *data, int nthreads, ff_ctx *ctx) {
  const parallel *A = data;
  ff_run_opts oc = *A->o;
  oc.nthreads = nthreads;
  phase q;
  memset(&q, 0, sizeof(q));
  const int rc = run_phase(A->cases, subphases[k], A->outdir, &oc, A->resume, &q, ctx);
  ff_run_post_free(&q.post);
  return rc;
}

static const char *par_name(int k, void *data) {
  (void)data;
  return subphases[k];
}

static void par_started(int k, void *data) {
  const parallel *A = data;
  if (!A->o->quiet) printf("stance: %s started (its lines in %s/%s.log)\n", subphases[k], A->outdir, subphases[k]);
}

static void par_done(int k, void *data, int ok, const char *how, double wall) {
  const parallel *A = data;
  phase *P = A->P;
  char path[4096];
  phase_file(path, sizeof(path), A->outdir, subphases[k]);
  if (!(ok && phase_load(path, subphases[k], 0, &P[k]) == 0)) {
    memset(&P[k], 0, sizeof(P[k]));
    P[k].name = subphases[k];
    snprintf(P[k].message, sizeof(P[k].message), "its process ended abnormally (%s; see %s/%s.log)", how, A->outdir,
             subphases[k]);
    fprintf(stderr, "footfe: %s: %s\n", subphases[k], P[k].message);
  }
  if (!A->o->quiet) {
    if (P[k].resumed) printf("stance: %s converged in an earlier run (%.0f s then), taken as it is\n", subphases[k], P[k].wall);
    else if (!ok)
      printf("stance: %s ended abnormally (%s, after %.0f s)\n", subphases[k], how, wall);
    else
      printf("stance: %s %s (%.0f s)\n", subphases[k],
             P[k].converged ? "converged" : P[k].ran ? "did not converge" : "did not run", wall);
  }
}

/* The order the subphases start in: the heaviest first, by the sum of their loads' newtons (a
 * case that cannot be read counts 0 and starts last: its process reports why). The work of a
 * subphase grows with its load (at h = 4 the solve times follow the ankle load: toe-off 14 s,
 * initial contact 23, heel strike 26, midstance 41, forefoot contact 46, push-off 64), and
 * started longest first the jobs end together instead of push-off running alone at the end. */
static void heaviest_first(const char *cases, int order[6]) {
  double w[6];
  for (int k = 0; k < 6; k++) {
    char path[4096];
    ff_case c;
    ff_ctx quiet;
    ff_ctx_init(&quiet);
    ff_case_init(&c);
    w[k] = 0;
    order[k] = k;
    if ((size_t)snprintf(path, sizeof(path), "%s/%s.yaml", cases, subphases[k]) < sizeof(path) &&
        ff_case_read(path, &c, &quiet) == FF_OK)
      for (int i = 0; i < c.nload; i++) w[k] += c.load[i].force;
    ff_case_free(&c);
  }
  for (int i = 1; i < 6; i++) /* insertion sort, stable: equal loads keep the stance's order */
    for (int j = i; j > 0 && w[order[j]] > w[order[j - 1]]; j--) {
      const int t = order[j];
      order[j] = order[j - 1];
      order[j - 1] = t;
    }
}

static int run_parallel(const char *cases, const char *outdir, const ff_run_opts *o, int jobs, int resume, phase *P,
                        ff_ctx *ctx) {
  parallel A = {cases, outdir, o, resume, P};
  int order[6];
  heaviest_first(cases, order);
  const ff_cli_fork_ops ops = {.child = par_child, .log = par_log, .started = par_started, .done = par_done,
                               .name = o->quiet ? NULL : par_name, .command = "stance", .order = order};
  return ff_cli_forked(6, jobs, o->nthreads, &ops, &A, ctx);
}

/* ---- reference data (cases/reference/, written by tools/make_cases.py) ----------------------- */

typedef struct grf_ref {
  int n;
  double pct[128], vert[128], ap[128];
} grf_ref;

static int next_row(FILE *f, char *line, size_t n) {
  while (fgets(line, (int)n, f))
    if (line[0] != '#' && line[0] != '\n') return 1;
  return 0;
}

static int read_grf(const char *path, grf_ref *g, ff_ctx *ctx) {
  FILE *f = fopen(path, "r");
  if (!f) return ff_error(ctx, FF_ERR_IO, __FILE__, __LINE__, "cannot open '%s' (the typical ground reaction)", path);
  char line[512];
  g->n = 0;
  next_row(f, line, sizeof(line)); /* header */
  int lineno = 0;
  while (next_row(f, line, sizeof(line)) && g->n < 128) {
    lineno++;
    double ml;
    if (sscanf(line, "%lf,%lf,%lf,%lf", &g->pct[g->n], &g->vert[g->n], &g->ap[g->n], &ml) != 4) {
      fclose(f);
      return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s: data row %d: expected 4 numbers", path, lineno);
    }
    g->n++;
  }
  fclose(f);
  return FF_OK;
}

typedef struct sip_row {
  char param[8], phase[32], sig[16];
  double mean, sd, model;
} sip_row;

static int read_table3(const char *path, sip_row *rows, int *n, ff_ctx *ctx) {
  FILE *f = fopen(path, "r");
  if (!f) return ff_error(ctx, FF_ERR_IO, __FILE__, __LINE__, "cannot open '%s' (Table 3 of seed 001)", path);
  char line[512];
  *n = 0;
  next_row(f, line, sizeof(line));
  while (next_row(f, line, sizeof(line)) && *n < 32) {
    sip_row *r = &rows[*n];
    if (sscanf(line, "%7[^,],%31[^,],%lf,%lf,%lf,%15s", r->param, r->phase, &r->mean, &r->sd, &r->model, r->sig) != 6) {
      fclose(f);
      return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s: row %d: expected parameter,subphase,mean,sd,model,significance",
                      path, *n + 1);
    }
    (*n)++;
  }
  fclose(f);
  return FF_OK;
}

static const phase *find_phase(const phase *P, const char *name) {
  for (int k = 0; k < 6; k++)
    if (!strcmp(P[k].name, name)) return &P[k];
  return NULL;
}

static int sip_index(const char *name) {
  for (int k = 0; k < FF_NSIP; k++)
    if (!strcmp(ff_sip_name((ff_sip_kind)k), name)) return k;
  return -1;
}

/* ---- the report --------------------------------------------------------------------------- */

static int write_csv(const char *path, const phase *P, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  fprintf(f, "# footfe stance: one row per subphase of seed 001. Units: N, body weights (BW), N mm, s, MB; SIP "
             "dimensionless (docs/plantar.md)\n");
  fprintf(f, "subphase,stance_pct,converged,grf_vertical_bw,grf_ap_bw,grf_ml_medial_bw,grf_vertical_n,ankle_fx_n,"
             "ankle_fy_n,ankle_mx_nmm,ankle_my_nmm,ankle_mz_nmm,ankle_moment_share,h,m,f,e_h,e_mh,wall_s,increments,"
             "iterations,factorisations,contact_changes,peak_mb,imbalance_n,pulling_nodes,largest_pull_n\n");
  for (int k = 0; k < 6; k++) {
    const phase *p = &P[k];
    const double W = p->body_weight > 0 ? p->body_weight : 600;
    fprintf(f, "%s,%.2f,%d", p->name, p->stance_pct, p->converged);
    if (p->converged)
      fprintf(f, ",%.4f,%.4f,%.4f,%.2f,%.2f,%.2f,%.1f,%.1f,%.1f,%.4f", p->grf[2] / W, p->grf[0] / W, p->grf[1] / W,
              p->grf[2], p->hold_f[0], p->hold_f[1], p->hold_m[0], p->hold_m[1], p->hold_m[2], p->moment_share);
    else
      fprintf(f, ",,,,,,,,,,");
    for (int s = 0; s < FF_NSIP; s++) {
      if (p->converged && p->have_post && p->post.sip.defined[s]) fprintf(f, ",%.4f", p->post.sip.value[s]);
      else fprintf(f, ",");
    }
    fprintf(f, ",%.1f,%d,%d,%d,%d,%.0f", p->wall, p->increments, p->iterations, p->factorisations, p->changes,
            p->peak_mb);
    if (p->converged) fprintf(f, ",%.3e,%d,%.3g\n", p->imbalance, p->npull, p->largest_pull);
    else fprintf(f, ",,,\n");
  }
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err) ff_outfile_abort(&out);
  return err;
}

static int grf_chart(const char *path, const phase *P, const grf_ref *g, ff_ctx *ctx) {
  double x[6], yv[6], ya[6];
  int n = 0;
  for (int k = 0; k < 6; k++)
    if (P[k].converged && isfinite(P[k].stance_pct)) {
      const double W = P[k].body_weight;
      x[n] = P[k].stance_pct, yv[n] = P[k].grf[2] / W, ya[n] = P[k].grf[0] / W;
      n++;
    }
  ff_chart_series s[4] = {
      {.name = "typical vertical (OpenSim subject01)", .n = g->n, .x = g->pct, .y = g->vert, .style = FF_CHART_LINE, .colour = 0},
      {.name = "typical antero-posterior", .n = g->n, .x = g->pct, .y = g->ap, .style = FF_CHART_LINE, .colour = 1, .dashed = 1},
      {.name = "footfe vertical", .n = n, .x = x, .y = yv, .style = FF_CHART_MARKERS, .marker = FF_MARKER_CIRCLE, .colour = 0},
      {.name = "footfe antero-posterior", .n = n, .x = x, .y = ya, .style = FF_CHART_MARKERS, .marker = FF_MARKER_SQUARE,
       .colour = 1}};
  ff_chart c = {.title = "Ground reaction over stance: footfe's six subphases against a typical walk",
                .xlabel = "stance (%)", .ylabel = "ground reaction (body weights)", .nseries = n ? 4 : 2, .series = s,
                .xmin = 0, .xmax = 100};
  return ff_chart_write_png(path, &c, NULL, ctx);
}

/* Linear interpolation of the typical curve at pct. */
static double interp(const double *x, const double *y, int n, double at) {
  if (n <= 0 || !isfinite(at)) return NAN;
  if (at <= x[0]) return y[0];
  for (int i = 0; i + 1 < n; i++)
    if (at <= x[i + 1]) return y[i] + (y[i + 1] - y[i]) * (at - x[i]) / (x[i + 1] - x[i]);
  return y[n - 1];
}

static void findings_md(FILE *f, const phase *P) {
  const phase *ms = find_phase(P, "midstance"), *po = find_phase(P, "push_off");
  fprintf(f, "## The seed's findings, one by one\n\n| finding (seed 001, Results) | footfe | agrees |\n|---|---|---|\n");
  /* 1. subtalar joint the most loaded at midstance */
  if (ms->converged && ms->have_post && ms->post.njoint) {
    int best = 0;
    for (int a = 1; a < ms->post.njoint; a++)
      if (ms->post.joint[a].mean_vm > ms->post.joint[best].mean_vm) best = a;
    const ff_run_joint *J = &ms->post.joint[best];
    int subtalar = (!strcmp(J->a, "talus") && !strcmp(J->b, "calcaneus")) || (!strcmp(J->b, "talus") && !strcmp(J->a, "calcaneus"));
    fprintf(f, "| the subtalar joint is the most loaded at midstance | the most loaded cartilage (mean von Mises) is %s-%s, "
               "%.2f MPa | %s |\n", J->a, J->b, J->mean_vm, subtalar ? "yes" : "no");
  } else {
    fprintf(f, "| the subtalar joint is the most loaded at midstance | midstance not available | - |\n");
  }
  /* 2. the highest stress at the centre of the third metatarsal in push-off */
  if (po->converged && po->have_post) {
    int best = 0;
    for (int b = 1; b < po->post.nbone; b++)
      if (po->post.bone[b].p99_vm > po->post.bone[best].p99_vm) best = b;
    double at = po->post.mt3_peak_at;
    int centre = isfinite(at) && at > 0.3 && at < 0.7;
    fprintf(f, "| the highest stress is at the centre of the third metatarsal in push-off | the highest 99th-percentile von Mises "
               "is in %s (%.2f MPa); metatarsal 3's peak lies at %.2f of its length | %s |\n",
            po->post.bone[best].name, po->post.bone[best].p99_vm, at,
            !strcmp(po->post.bone[best].name, "metatarsal_3") && centre ? "yes" : "no");
  } else {
    fprintf(f, "| the highest stress is at the centre of the third metatarsal in push-off | push-off not available | - |\n");
  }
  /* 3. dorsal compression and plantar tension of the arch at midstance */
  if (ms->converged && ms->have_post)
    fprintf(f, "| dorsal compression and plantar tension of the arch at midstance | mean most compressive principal stress "
               "on the arch bones' dorsal aspects %.2f MPa, mean most tensile on their plantar aspects %.2f MPa | %s |\n",
            ms->post.arch_dorsal_s3, ms->post.arch_plantar_s1,
            ms->post.arch_dorsal_s3 < 0 && ms->post.arch_plantar_s1 > 0 ? "yes" : "no");
  else
    fprintf(f, "| dorsal compression and plantar tension of the arch at midstance | midstance not available | - |\n");
  /* 4. the long plantar ligament's insertion on the calcaneus at about 1.12 MPa */
  if (ms->converged && ms->have_post)
    fprintf(f, "| the long plantar ligament's calcaneal insertion at about 1.12 MPa (midstance) | %.2f MPa within 5 mm of its rod "
               "ends | %s |\n",
            ms->post.lpl_insertion_vm, fabs(ms->post.lpl_insertion_vm - 1.12) < 0.5 * 1.12 ? "within 50 %" : "no");
  else
    fprintf(f, "| the long plantar ligament's calcaneal insertion at about 1.12 MPa (midstance) | midstance not available | - |\n");
  /* 5. cuboid and lateral cuneiform about half their midstance stresses from forefoot contact on */
  fprintf(f, "| the cuboid and the lateral cuneiform carry about half their midstance stresses from forefoot contact on |");
  int ok = ms->converged && ms->have_post, any = 0, all_half = 1;
  static const char *const later[3] = {"forefoot_contact", "push_off", "toe_off"};
  static const char *const bones[2] = {"cuboid", "cuneiform_lateral"};
  for (int b = 0; ok && b < 2; b++) {
    double m0 = NAN;
    for (int i = 0; i < ms->post.nbone; i++)
      if (!strcmp(ms->post.bone[i].name, bones[b])) m0 = ms->post.bone[i].p99_vm;
    for (int k = 0; k < 3; k++) {
      const phase *q = find_phase(P, later[k]);
      if (!q->converged || !q->have_post) continue;
      for (int i = 0; i < q->post.nbone; i++)
        if (!strcmp(q->post.bone[i].name, bones[b])) {
          double ratio = q->post.bone[i].p99_vm / m0;
          fprintf(f, " %s %s %.2f;", bones[b], later[k], ratio);
          all_half &= ratio > 0.3 && ratio < 0.7;
          any = 1;
        }
    }
  }
  fprintf(f, "%s | %s |\n\n", any ? " (99th-percentile von Mises over midstance's)" : " not available",
          any ? (all_half ? "yes" : "no") : "-");
}

static int write_report(const char *path, const phase *P, const grf_ref *g, const sip_row *t3, int nt3, double wall,
                        ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  fprintf(f, "# footfe stance report: the six subphases of seed 001\n\nUnits: N, body weights (BW), MPa, s. "
             "Each subphase's own report is `<subphase>/report.md`; `stance.csv` has the figures below.\n\n");
  fprintf(f, "| subphase | stance %% | converged | wall (s) | increments | iterations | factorisations | contact "
             "changes | peak MB |\n|---|---:|---|---:|---:|---:|---:|---:|---:|\n");
  int nconv = 0;
  for (int k = 0; k < 6; k++) {
    const phase *p = &P[k];
    nconv += p->converged;
    fprintf(f, "| %s | %.1f | %s | %.1f | %d | %d | %d | %d | %.0f |\n", p->name, p->stance_pct,
            p->converged ? (p->resumed ? "yes (an earlier run's)" : "yes") : "**no**", p->wall, p->increments, p->iterations, p->factorisations, p->changes,
            p->peak_mb);
  }
  int nres = 0;
  for (int k = 0; k < 6; k++) nres += P[k].resumed;
  if (nres)
    fprintf(f, "\n%d of 6 subphases converged; this run took %.1f s, and %d of them were taken from an earlier run of "
               "the same footfe, files and --h (--resume; their wall times are that run's).\n\n", nconv, wall, nres);
  else
    fprintf(f, "\n%d of 6 subphases converged; the whole stance took %.1f s.\n\n", nconv, wall);
  for (int k = 0; k < 6; k++)
    if (!P[k].converged) fprintf(f, "- %s: %s\n", P[k].name, P[k].message);
  fprintf(f, "\n## Ground reaction\n\n![ground reaction](stance_grf.png)\n\n");
  fprintf(f, "| subphase | vertical (BW) | typical (BW) | difference (BW) | antero-posterior (BW) | typical (BW) | ankle "
             "hold (N) | ankle moment (%% BW x foot length) | imbalance (N) | skin nodes pulling |\n"
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  double worst = 0;
  for (int k = 0; k < 6; k++) {
    const phase *p = &P[k];
    double tv = interp(g->pct, g->vert, g->n, p->stance_pct), ta = interp(g->pct, g->ap, g->n, p->stance_pct);
    if (!p->converged) {
      fprintf(f, "| %s | - | %.3f | - | - | %.3f | - | - | - | - |\n", p->name, tv, ta);
      continue;
    }
    const double W = p->body_weight, v = p->grf[2] / W;
    if (fabs(v - tv) > worst) worst = fabs(v - tv);
    fprintf(f, "| %s | %.3f | %.3f | %+.3f | %.3f | %.3f | (%.0f, %.0f) | %.1f | %.1e | %d |\n", p->name, v, tv,
            v - tv, p->grf[0] / W, ta, p->hold_f[0], p->hold_f[1], 100 * p->moment_share, p->imbalance, p->npull);
  }
  fprintf(f, "\nLargest difference of the vertical reaction from the typical curve: %.3f BW (the seed's figure: within "
             "0.08 BW of its measured curves). The typical curve is OpenSim's subject01 walk1 (body weight 712 N), "
             "`cases/reference/grf_typical.csv`; each subphase is placed at its Table 1 timing as a share of a 0.575 s "
             "stance.\n\n", worst);
  /* Table 3 */
  fprintf(f, "## Table 3 of seed 001, side by side\n\nThe seed's test: one-sample t test of the model value against "
             "the mean of 36 stance phases at 5 %%: no significant difference when |model - mean| < t(0.975, 35) sd / "
             "sqrt(36) = 0.34 sd.\n\n| SIP | subphase | measured mean +- sd | seed model | footfe | footfe - mean "
             "(sd) | footfe: significant? |\n|---|---|---|---:|---:|---:|---|\n");
  int ns = 0, compared = 0;
  for (int i = 0; i < nt3; i++) {
    const sip_row *r = &t3[i];
    const phase *p = find_phase(P, r->phase);
    int s = sip_index(r->param);
    fprintf(f, "| %s | %s | %.2f +- %.2f | %.2f (%s) |", r->param, r->phase, r->mean, r->sd, r->model, r->sig);
    if (p && p->converged && p->have_post && s >= 0 && p->post.sip.defined[s]) {
      ff_sip_comparison cmp;
      ff_ctx c2;
      ff_ctx_init(&c2);
      if (ff_sip_compare(p->post.sip.value[s], r->mean, r->sd, 36, &cmp, &c2) == FF_OK) {
        fprintf(f, " %.3f | %+.2f | %s |\n", p->post.sip.value[s], cmp.diff_sd, cmp.significant ? "yes (P < 0.05)" : "no (NS)");
        ns += !cmp.significant;
        compared++;
        continue;
      }
    }
    fprintf(f, " - | - | not available |\n");
  }
  fprintf(f, "\nfootfe: %d of %d criteria without significant difference (%d compared); the seed's model: 11 of 14.\n\n",
          ns, nt3, compared);
  findings_md(f, P);
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err) ff_outfile_abort(&out);
  return err;
}

static void usage_error(void) {
  fprintf(stderr, "footfe: error: usage: footfe stance -o DIR [--h H] [--cases DIR] [--jobs N] [--resume] [--threads N] [--quiet]\n");
}

int ff_cli_stance(int argc, char **argv) {
  ff_cli_common cc = {0};
  ff_run_opts o = {0};
  const char *cases = NULL;
  int jobs = 1, resume = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int k = ff_run_option(argc, argv, &i, &cc, &o);
    if (k < 0) return FF_EXIT_INPUT;
    if (k > 0) continue;
    if (!strcmp(a, "--resume")) {
      resume = 1;
    } else if (!strcmp(a, "--cases")) {
      if (!(cases = ff_cli_value(argc, argv, &i))) return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--jobs")) {
      const char *v = ff_cli_value(argc, argv, &i);
      if (!v || ff_cli_parse_int(a, v, 1, 6, &jobs)) return FF_EXIT_INPUT;
    } else {
      fprintf(stderr, "footfe: error: stance: unknown option '%s'\n", a);
      return FF_EXIT_INPUT;
    }
  }
  if (!cc.outdir) {
    usage_error();
    return FF_EXIT_INPUT;
  }
  /* The case files: --cases, else the source tree's cases/ (where footfe was built), else ./cases. */
  char cdir[4096];
  struct stat sb;
  if (!cases) {
    snprintf(cdir, sizeof(cdir), "%s/cases", FF_SOURCE_DIR);
    cases = stat(cdir, &sb) == 0 ? cdir : "cases";
  }
  o.quiet = cc.quiet;
  o.nthreads = cc.nthreads;
  ff_ctx ctx;
  ff_cli_ctx_init(&ctx, &o.quiet, o.nthreads);
  int err = FF_OK, code = FF_EXIT_OK;
  phase P[6];
  memset(P, 0, sizeof(P));
  grf_ref g;
  sip_row t3[32];
  int nt3 = 0;
  char path[4096];
  double t0 = ff_wtime();
  FF_CHECK(&ctx, strlen(cases) + 64 < sizeof(path), FF_ERR_INPUT, "the cases folder's name is too long: %s", cases);
  snprintf(path, sizeof(path), "%s/reference/grf_typical.csv", cases);
  FF_TRY(read_grf(path, &g, &ctx));
  snprintf(path, sizeof(path), "%s/reference/sip_table3.csv", cases);
  FF_TRY(read_table3(path, t3, &nt3, &ctx));
  FF_TRY(ff_cli_mkdirs(cc.outdir, &ctx));
  if (jobs > 1) FF_TRY(run_parallel(cases, cc.outdir, &o, jobs, resume, P, &ctx));
  else
    for (int k = 0; k < 6; k++) FF_TRY(run_phase(cases, subphases[k], cc.outdir, &o, resume, &P[k], &ctx));
  snprintf(path, sizeof(path), "%s/stance.csv", cc.outdir);
  FF_TRY(write_csv(path, P, &ctx));
  snprintf(path, sizeof(path), "%s/stance_grf.png", cc.outdir);
  FF_TRY(grf_chart(path, P, &g, &ctx));
  snprintf(path, sizeof(path), "%s/stance_report.md", cc.outdir);
  FF_TRY(write_report(path, P, &g, t3, nt3, ff_wtime() - t0, &ctx));
  {
    int nconv = 0;
    for (int k = 0; k < 6; k++) nconv += P[k].converged;
    if (!o.quiet) printf("\nstance: %d of 6 subphases converged in %.1f s; report in %s/stance_report.md\n", nconv,
                         ff_wtime() - t0, cc.outdir);
    if (nconv < 6) code = FF_EXIT_NOT_CONVERGED;
  }
cleanup:
  if (err) code = ff_cli_report(&ctx, err);
  for (int k = 0; k < 6; k++) ff_run_post_free(&P[k].post);
  return code;
}
