/* footfe run: one load case (a stance subphase) from its case file: mesh, position, load, solve on
 * the ground by contact, and write the results (docs/cases.md, docs/output.md). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>
#include <omp.h>

#include "cli/cli.h"
#include "cli/run_job.h"
#include "cli/run_post.h"
#include "cli/run_sites.h"
#include "footfe/io.h"
#include "footfe/sites.h"

static void line_progress(void *data, const char *line) {
  const int *quiet = data;
  if (*quiet) return;
  printf("%s\n", line);
  fflush(stdout);
}

static void solve_progress(void *data, const ff_progress *p) {
  const int *quiet = data;
  if (*quiet) return;
  printf("inc %3d  load %8.4f  iter %2d %c  residual %9.3e  energy %9.3e  ls %4.2f  %7.2f s\n", p->increment,
         p->load_factor, p->iteration, p->tangent ? 'K' : 'q', p->residual, p->energy, p->line_search, p->elapsed);
  fflush(stdout);
}

/* The tissue set: the case's, else materials/tissues.yaml beside the model's directory. */
static int tissue_path(const ff_case *c, char *buf, size_t n, ff_ctx *ctx) {
  if (c->tissues) {
    snprintf(buf, n, "%s", c->tissues);
    return FF_OK;
  }
  char other[4096] = "";
  if (!ff_cli_default_tissues(c->model, buf, n, other, sizeof(other)))
    return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s: no tissue set at '%s' or '%s'; name one with 'tissues:'",
                    c->path, buf, other);
  return FF_OK;
}

int ff_run_load(const char *path, ff_surgery *extra, ff_run_job *job, ff_ctx *ctx) {
  int err = FF_OK;
  char tpath[4096];
  FF_TRY(ff_case_read(path, &job->c, ctx));
  if (extra && extra->nop) { /* the command line's operations after the case file's */
    ff_surgery *s = &job->c.surgery;
    ff_surgery_op *op = realloc(s->op, ((size_t)s->nop + extra->nop) * sizeof(*op));
    FF_CHECK(ctx, op != NULL, FF_ERR_MEMORY, "out of memory (surgery)");
    s->op = op;
    memcpy(s->op + s->nop, extra->op, (size_t)extra->nop * sizeof(*op));
    s->nop += extra->nop;
    free(extra->op);
    extra->op = NULL;
    extra->nop = 0;
  }
  FF_TRY(ff_foot_read(job->c.model, &job->f, ctx));
  FF_TRY(tissue_path(&job->c, tpath, sizeof(tpath), ctx));
  FF_TRY(ff_tissues_read(tpath, &job->t, ctx));
  if (job->c.tendons) {
    FF_TRY(ff_tendons_read(job->c.tendons, &job->f, &job->td, ctx));
    job->have_td = 1;
  }
  FF_TRY(ff_surgery_apply(&job->c.surgery, &job->f, job->have_td ? &job->td : NULL, &job->c, ctx));
  FF_TRY(ff_case_check(&job->c, &job->f, job->have_td ? &job->td : NULL, ctx));
cleanup:
  return err;
}

void ff_run_job_init(ff_run_job *job) {
  memset(job, 0, sizeof(*job));
  ff_case_init(&job->c);
  ff_foot_init(&job->f);
  ff_tissues_init(&job->t);
  ff_tendons_init(&job->td);
  ff_case_model_init(&job->cm);
}

void ff_run_job_free(ff_run_job *job) {
  ff_case_model_free(&job->cm);
  ff_tendons_free(&job->td);
  ff_tissues_free(&job->t);
  ff_foot_free(&job->f);
  ff_case_free(&job->c);
  ff_result_free(&job->r);
  ff_solve_stats_free(&job->st);
}

static const char *direction_name(ff_direction_kind d) {
  switch (d) {
    case FF_DIRECTION_VECTOR: return "vector";
    case FF_DIRECTION_TENDON: return "tendon";
    case FF_DIRECTION_TIBIAL_AXIS: return "tibial axis";
    case FF_DIRECTION_PULLEY: return "pulley";
    case FF_DIRECTION_PAIR: return "pair";
  }
  return "?";
}

/* The loads as applied, their sum and moment about the ankle, before solving. */
static void print_loads(const ff_run_job *job) {
  const ff_case_model *cm = &job->cm;
  const double W = job->c.body_weight;
  printf("loads (ground frame: x forward, y medial, z up; N):\n");
  printf("  %-11s %-15s %8s  %-11s %26s %5s %29s  %s\n", "load", "region", "force", "direction", "vector", "nodes",
         "moment about the ankle (N m)", "note");
  for (int i = 0; i < cm->napplied; i++) {
    const ff_case_applied *a = &cm->applied[i];
    printf("  %-11s %-15s %8.1f  %-11s (%7.3f, %7.3f, %7.3f) %5d  (%7.2f, %7.2f, %7.2f)  %s", a->load->name,
           a->load->region, a->load->force, direction_name(a->load->direction), a->dir[0], a->dir[1], a->dir[2],
           a->nnodes + a->nnodes2, a->M[0] / 1000, a->M[1] / 1000, a->M[2] / 1000, a->note);
    if (a->wrap > 0) printf("; Table 2's reaction %.0f N", a->load->force);
    printf("\n");
  }
  printf("sum of the loads: (%.1f, %.1f, %.1f) N = (%.3f, %.3f, %.3f) body weights; ", cm->F[0], cm->F[1], cm->F[2],
         cm->F[0] / W, cm->F[1] / W, cm->F[2] / W);
  if (job->c.hold_ankle & FF_HOLD_VERTICAL)
    printf(cm->F[2] <= 0 ? "the ground and the ankle (held vertically) carry %.1f N up between them\n"
                          : "they pull the foot up by %.1f N, which the ankle (held vertically) must hold down\n",
           fabs(cm->F[2]));
  else if (cm->F[2] <= 0)
    printf("the ground must carry %.1f N up\n", -cm->F[2]);
  else
    printf("they pull the foot up by %.1f N, and the ground can only push\n", cm->F[2]);
  printf("their moment about the ankle centre (%.1f, %.1f, %.1f) mm: (%.2f, %.2f, %.2f) N m\n", cm->ankle_ref[0],
         cm->ankle_ref[1], cm->ankle_ref[2], cm->M[0] / 1000, cm->M[1] / 1000, cm->M[2] / 1000);
  fflush(stdout);
}

int ff_run_build(ff_run_job *job, const ff_run_opts *o, ff_ctx *ctx) {
  int err = FF_OK;
  ff_case_build_opts bo = {.h = o->h, .nthreads = o->nthreads, .progress = line_progress,
                           .progress_data = (void *)&o->quiet};
  FF_TRY(ff_case_build(&job->c, &job->f, &job->t, job->have_td ? &job->td : NULL, &bo, &job->cm, ctx));
  if (!o->quiet) {
    printf("positioned: inclination %+.1f deg (Table 1: + heel down) about the %s pivot, toes %s, ankle %+.2f deg; "
           "ground z = 0 under the lowest skin node; %d contact candidates\n",
           job->c.inclination_deg, job->c.pivot == FF_PIVOT_HEEL ? "heel" : job->c.pivot == FF_PIVOT_FOREFOOT ? "forefoot" : "ankle",
           job->c.toes_flat ? "flat on the ground" : "aligned with the metatarsals", job->c.ankle_deg,
           job->cm.fm.model.nset[job->cm.contact_set].n);
    print_loads(job);
  }
cleanup:
  return err;
}

int ff_run_solve(ff_run_job *job, const ff_run_opts *o, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_case *c = &job->c;
  ff_solver_options opt;
  ff_solver_options_default(&opt);
  opt.nthreads = o->nthreads;
  opt.method = c->method;
  if (c->tol_force > 0) opt.tol_force = c->tol_force;
  if (c->tol_energy > 0) opt.tol_energy = c->tol_energy;
  opt.path_rounds = c->path_rounds;
  opt.tol_force_path = c->tol_force_path;
  opt.max_distortion = c->max_distortion;
  opt.progress = solve_progress;
  opt.progress_data = (void *)&o->quiet;
  FF_TRY(ff_result_alloc(&job->r, &job->cm.fm.model, ctx));
  FF_TRY(ff_solve(&job->cm.fm.model, &opt, &job->r, &job->st, ctx));
cleanup:
  return err;
}

/* Ground reaction (sum of the contact forces), and the balance of everything on the foot. */
void ff_run_reactions(const ff_run_job *job, double grf[3], double hold_f[3], double hold_m[3], double *imbalance) {
  const ff_model *m = &job->cm.fm.model;
  const ff_result *r = &job->r;
  grf[0] = grf[1] = grf[2] = 0;
  for (int v = 0; v < m->nnode; v++)
    for (int i = 0; i < 3; i++) grf[i] += r->fc[3 * v + i];
  for (int i = 0; i < 3; i++) {
    hold_f[i] = r->coupling_force ? r->coupling_force[i] : 0.0;
    hold_m[i] = r->coupling_moment ? r->coupling_moment[i] : 0.0;
  }
  /* Applied loads at the state's load factor, ground and hold forces: their sum is the residual. */
  double lam = m->step[0].period > 0 ? r->time / m->step[0].period : 1.0, s = 0;
  for (int i = 0; i < 3; i++) {
    double e = lam * job->cm.F[i] + grf[i] + hold_f[i];
    s += e * e;
  }
  *imbalance = sqrt(s);
}

/* Skin nodes that pull on the ground (a contact force against the plane's normal): a node whose
 * hold the active set froze after three changes in an increment keeps it even if its force has
 * changed sign (docs/contact.md); the count and the largest pull, in N. */
void ff_run_ground_pull(const ff_run_job *job, int *npull, double *largest) {
  const ff_model *m = &job->cm.fm.model;
  *npull = 0;
  *largest = 0;
  if (m->ncontact == 0) return;
  const double *nrm = m->contact[0].normal;
  const double nl = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
  for (int v = 0; v < m->nnode; v++) {
    const double fn = (job->r.fc[3 * v] * nrm[0] + job->r.fc[3 * v + 1] * nrm[1] + job->r.fc[3 * v + 2] * nrm[2]) / nl;
    if (fn < 0) {
      (*npull)++;
      if (-fn > *largest) *largest = -fn;
    }
  }
}

/* Point fields of the contact for the VTU: pressure and traction (by current tributary area on
 * the ground) and the contact state. */
static int write_vtu(const char *path, const ff_run_job *job, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_model *m = &job->cm.fm.model;
  const ff_result *r = &job->r;
  double *p = NULL, *t = NULL;
  int32_t *state = NULL, *bone = NULL, *tissue = NULL;
  FF_CALLOC(ctx, p, m->nnode);
  FF_CALLOC(ctx, t, 3 * (size_t)m->nnode);
  FF_CALLOC(ctx, state, m->nnode);
  FF_CALLOC(ctx, bone, m->nhex + m->nrod);
  FF_CALLOC(ctx, tissue, m->nhex + m->nrod);
  for (int v = 0; v < m->nnode; v++) {
    double a = r->contact_area[v];
    state[v] = r->contact_state[v];
    if (!(a > 0)) continue;
    p[v] = r->fc[3 * v + 2] / a;
    t[3 * v] = r->fc[3 * v] / a;
    t[3 * v + 1] = r->fc[3 * v + 1] / a;
  }
  for (int e = 0; e < m->nhex; e++) {
    tissue[e] = job->cm.fm.hm.tissue[e];
    bone[e] = tissue[e] == FF_TISSUE_BONE ? job->cm.fm.hm.owner[e] : -1;
  }
  for (int q = 0; q < m->nrod; q++) tissue[m->nhex + q] = 3, bone[m->nhex + q] = -1;
  ff_field fields[] = {{"contact_pressure", 0, 1, 0, p}, {"contact_traction", 0, 3, 0, t},
                       {"contact_state", 0, 1, 1, state}, {"bone", 1, 1, 1, bone}, {"tissue", 1, 1, 1, tissue}};
  FF_TRY(ff_vtu_write(path, m, r, fields, (int)(sizeof(fields) / sizeof(fields[0])), ctx));
cleanup:
  free(p);
  free(t);
  free(state);
  free(bone);
  free(tissue);
  return err;
}

static cJSON *vec3(const double *v, double scale) {
  double w[3] = {v[0] * scale, v[1] * scale, v[2] * scale};
  return cJSON_CreateDoubleArray(w, 3);
}

static int write_summary(const char *path, const ff_run_job *job, const ff_run_post *post, double t_wall,
                         ff_ctx *ctx) {
  int err = FF_OK;
  const ff_case *c = &job->c;
  const ff_case_model *cm = &job->cm;
  const ff_solve_stats *st = &job->st;
  const ff_model *m = &cm->fm.model;
  cJSON *root = cJSON_CreateObject();
  FF_CHECK(ctx, root != NULL, FF_ERR_MEMORY, "out of memory (summary)");
  cJSON_AddStringToObject(root, "units", "mm, N, MPa, s; angles deg; body weights (BW) where named");
  cJSON_AddStringToObject(root, "footfe_version", FF_VERSION);
  cJSON_AddStringToObject(root, "case", c->path);
  cJSON_AddStringToObject(root, "name", c->name);
  if (c->subphase) cJSON_AddStringToObject(root, "subphase", c->subphase);
  else if (ff_subphase_known(c->name)) cJSON_AddStringToObject(root, "subphase", c->name);
  else cJSON_AddNullToObject(root, "subphase");
  cJSON *sg = cJSON_AddArrayToObject(root, "surgery");
  for (int k = 0; k < c->surgery.nop; k++) {
    const ff_surgery_op *op = &c->surgery.op[k];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToArray(sg, o);
    cJSON_AddStringToObject(o, "operation", ff_surgery_kind_name[op->kind]);
    cJSON_AddStringToObject(o, "origin", op->origin ? op->origin : "");
    char done[1024];
    ff_surgery_describe(op, cm->fm.surgery_count ? cm->fm.surgery_count[k] : 0, done, sizeof(done));
    cJSON_AddStringToObject(o, "done", done);
    if (op->note) cJSON_AddStringToObject(o, "note", op->note);
  }
  cJSON_AddNumberToObject(root, "h", cm->fm.hm.h);
  cJSON_AddNumberToObject(root, "body_weight", c->body_weight);
  cJSON_AddBoolToObject(root, "converged", st->converged);
  cJSON_AddStringToObject(root, "reason", ff_reason_name(st->reason));
  cJSON_AddStringToObject(root, "message", st->message);
  cJSON *pos = cJSON_AddObjectToObject(root, "position");
  cJSON_AddNumberToObject(pos, "inclination_deg", c->inclination_deg);
  cJSON_AddNumberToObject(pos, "ankle_deg", c->ankle_deg);
  cJSON_AddBoolToObject(pos, "toes_flat", c->toes_flat);
  cJSON_AddStringToObject(root, "friction_path", c->friction_release ? "release" : "ramp");
  cJSON_AddNumberToObject(root, "elastic_slip_mm", c->elastic_slip);
  double grf[3], hf[3], hm[3], imb;
  ff_run_reactions(job, grf, hf, hm, &imb);
  cJSON *re = cJSON_AddObjectToObject(root, "reactions");
  cJSON_AddItemToObject(re, "ground_N", vec3(grf, 1.0));
  cJSON_AddItemToObject(re, "ground_BW", vec3(grf, 1.0 / c->body_weight));
  cJSON_AddItemToObject(re, "ankle_hold_force_N", vec3(hf, 1.0));
  cJSON_AddItemToObject(re, "ankle_hold_moment_Nmm", vec3(hm, 1.0));
  cJSON_AddNumberToObject(re, "ankle_hold_moment_share", sqrt(hm[0] * hm[0] + hm[1] * hm[1] + hm[2] * hm[2]) /
                                                             (c->body_weight * cm->foot_length));
  cJSON_AddItemToObject(re, "applied_loads_N", vec3(cm->F, 1.0));
  cJSON_AddItemToObject(re, "applied_moment_about_ankle_Nmm", vec3(cm->M, 1.0));
  cJSON_AddNumberToObject(re, "imbalance_N", imb);
  int npull;
  double pull;
  ff_run_ground_pull(job, &npull, &pull);
  cJSON_AddNumberToObject(re, "ground_pulling_nodes", npull);
  cJSON_AddNumberToObject(re, "ground_largest_pull_N", pull);
  cJSON *s = cJSON_AddObjectToObject(root, "solve");
  cJSON_AddNumberToObject(s, "increments", st->nincrements);
  cJSON_AddNumberToObject(s, "iterations", st->niterations);
  cJSON_AddNumberToObject(s, "factorisations", st->nfactorisations);
  cJSON_AddNumberToObject(s, "cutbacks", st->ncutbacks);
  cJSON_AddNumberToObject(s, "augmentations", st->naugment);
  cJSON_AddNumberToObject(s, "contact_state_changes", st->contact_changes);
  cJSON_AddNumberToObject(s, "shortened_corrections", st->ncapped);
  cJSON_AddNumberToObject(s, "max_penetration_mm", st->max_penetration);
  cJSON_AddNumberToObject(s, "wall_time_s", t_wall);
  cJSON_AddNumberToObject(s, "solve_time_s", st->t_total);
  cJSON *ts = cJSON_AddObjectToObject(s, "solve_time_split_s"); /* of solve_time_s */
  cJSON_AddNumberToObject(ts, "setup", st->t_setup);
  cJSON_AddNumberToObject(ts, "assembly", st->t_assembly);
  cJSON_AddNumberToObject(ts, "factorisation", st->t_factor);
  cJSON_AddNumberToObject(ts, "solution", st->t_solve);
  cJSON_AddNumberToObject(s, "factor_nonzeros", st->nnz_factor);
  cJSON_AddNumberToObject(s, "factor_flops", st->flops_factor);
  cJSON_AddNumberToObject(s, "peak_memory_bytes", (double)ff_peak_rss());
  cJSON_AddNumberToObject(s, "dofs", st->ndof);
  cJSON_AddNumberToObject(root, "nodes", m->nnode);
  cJSON_AddNumberToObject(root, "hex8_elements", m->nhex);
  cJSON_AddNumberToObject(root, "rod_elements", m->nrod);
  /* Plantar pressure and SIP (docs/plantar.md). */
  const ff_plantar_grid *g = &post->grid;
  cJSON *pl = cJSON_AddObjectToObject(root, "plantar");
  cJSON_AddNumberToObject(pl, "sensor_pitch_mm", g->pitch);
  cJSON_AddNumberToObject(pl, "vertical_force_N", g->force);
  cJSON_AddNumberToObject(pl, "contact_area_mm2", g->contact_area);
  cJSON_AddNumberToObject(pl, "peak_pressure_MPa", g->peak);
  cJSON_AddItemToObject(pl, "centre_of_pressure_mm",
                        g->grid_force > 0 ? cJSON_CreateDoubleArray(g->cop, 2) : cJSON_CreateNull());
  cJSON *regs = cJSON_AddObjectToObject(pl, "regions_N");
  for (int i = 0; i < g->nregion; i++) cJSON_AddNumberToObject(regs, g->regions[i].name, g->regions[i].force);
  cJSON *sip = cJSON_AddObjectToObject(pl, "sip");
  for (int k = 0; k < FF_NSIP; k++)
    cJSON_AddItemToObject(sip, ff_sip_name((ff_sip_kind)k),
                          post->sip.defined[k] ? cJSON_CreateNumber(post->sip.value[k]) : cJSON_CreateNull());
  cJSON *bo = cJSON_AddObjectToObject(root, "bones");
  for (int b = 0; b < post->nbone; b++) {
    const ff_run_bone *B = &post->bone[b];
    cJSON *e = cJSON_AddObjectToObject(bo, B->name);
    cJSON_AddNumberToObject(e, "max_von_mises_MPa", B->max_vm);
    cJSON_AddNumberToObject(e, "p99_von_mises_MPa", B->p99_vm);
    cJSON_AddItemToObject(e, "max_at_mm", cJSON_CreateDoubleArray(B->at, 3));
  }
  cJSON *ca = cJSON_AddObjectToObject(root, "cartilage");
  cJSON_AddNumberToObject(ca, "max_principal_MPa", post->cart_max_principal);
  cJSON_AddNumberToObject(ca, "elements_in_tension", post->cart_tension);
  cJSON_AddNumberToObject(ca, "elements", post->ncart);
  cJSON_AddNumberToObject(root, "fat_pad_max_von_mises_MPa", post->pad_max_vm);
  cJSON *li = cJSON_AddObjectToObject(root, "ligaments_N");
  for (int i = 0; i < post->nlig; i++) cJSON_AddNumberToObject(li, post->lig[i].name, post->lig[i].force);
  FF_TRY(ff_cli_write_json(path, root, ctx));
cleanup:
  cJSON_Delete(root);
  return err;
}

int ff_run_write(ff_run_job *job, const char *outdir, double t_wall, ff_run_post *keep, ff_ctx *ctx) {
  int err = FF_OK;
  char path[4096];
  ff_run_post post;
  memset(&post, 0, sizeof(post));
  FF_TRY(ff_cli_mkdirs(outdir, ctx));
  snprintf(path, sizeof(path), "%s/result.vtu", outdir);
  FF_TRY(write_vtu(path, job, ctx));
  FF_TRY(ff_run_post_compute(job, &post, ctx));
  FF_TRY(ff_run_post_write(job, &post, outdir, ctx));
  snprintf(path, sizeof(path), "%s/summary.json", outdir);
  FF_TRY(write_summary(path, job, &post, t_wall, ctx));
  FF_TRY(ff_run_sites(job, outdir, ctx));
  snprintf(path, sizeof(path), "%s/report.md", outdir);
  FF_TRY(ff_run_report(path, job, &post, t_wall, ctx));
  if (keep) {
    *keep = post;
    memset(&post, 0, sizeof(post));
  }
cleanup:
  ff_run_post_free(&post);
  return err;
}

static void usage_error(void) {
  fprintf(stderr, "footfe: error: usage: footfe run CASE.yaml -o DIR [--h H] [--threads N] [--quiet] [--dry-run]\n"
                  "       [--remove BONE|BUNDLE[:RODS]] [--cut PX,PY,PZ,NX,NY,NZ] [--fuse A,B] [--scale TISSUE=F[@WHERE]]\n"
                  "       [--reattach LOAD=REGION] [--drop-load LOAD]   (virtual surgery: docs/surgery.md)\n");
}

static int is_surgery_option(const char *a) {
  static const char *const opt[] = {"--remove", "--cut", "--fuse", "--scale", "--reattach", "--drop-load"};
  for (size_t k = 0; k < sizeof(opt) / sizeof(opt[0]); k++)
    if (!strcmp(a, opt[k])) return 1;
  return 0;
}

int ff_run_option(int argc, char **argv, int *i, ff_cli_common *cc, ff_run_opts *o) {
  int k = ff_cli_common_option(argc, argv, i, cc);
  if (k != 0) return k;
  const char *a = argv[*i], *v;
  if (strcmp(a, "--h")) return 0;
  if (!(v = ff_cli_value(argc, argv, i)) || ff_cli_parse_double(a, v, 0.05, 50, 0, &o->h)) return -1;
  return 1;
}

int ff_cli_run(int argc, char **argv) {
  const char *casefile = NULL;
  ff_cli_common cc = {0};
  ff_run_opts o = {0};
  ff_surgery extra;
  ff_surgery_init(&extra);
  int dry = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int k = ff_run_option(argc, argv, &i, &cc, &o);
    if (k < 0) {
      ff_surgery_free(&extra);
      return FF_EXIT_INPUT;
    }
    if (k > 0) continue;
    if (!strcmp(a, "--dry-run")) dry = 1;
    else if (is_surgery_option(a)) {
      const char *v = ff_cli_value(argc, argv, &i);
      ff_ctx pctx;
      ff_cli_ctx_init(&pctx, &cc.quiet, 1);
      if (!v) {
        ff_surgery_free(&extra);
        return FF_EXIT_INPUT;
      }
      if (ff_surgery_parse_option(&extra, a, v, &pctx)) {
        ff_surgery_free(&extra);
        return ff_cli_report(&pctx, pctx.err_code);
      }
    } else if (ff_cli_positional("run", "case file", a, &casefile)) {
      ff_surgery_free(&extra);
      return FF_EXIT_INPUT;
    }
  }
  if (!casefile || (!cc.outdir && !dry)) {
    usage_error();
    ff_surgery_free(&extra);
    return FF_EXIT_INPUT;
  }
  o.quiet = cc.quiet;
  o.nthreads = cc.nthreads;
  ff_ctx ctx;
  ff_cli_ctx_init(&ctx, &o.quiet, o.nthreads);
  double t0 = ff_wtime();
  int err = FF_OK, code = FF_EXIT_OK;
  ff_run_job job;
  ff_run_job_init(&job);
  FF_TRY(ff_run_load(casefile, &extra, &job, &ctx));
  if (!o.quiet) printf("case %s (%s): %s\n", job.c.name, casefile, job.c.description ? job.c.description : "");
  FF_TRY(ff_run_build(&job, &o, &ctx));
  FF_TRY(ff_case_check_balance(&job.c, &job.cm, &ctx));
  if (dry) goto cleanup;
  FF_TRY(ff_run_solve(&job, &o, &ctx));
  FF_TRY(ff_run_write(&job, cc.outdir, ff_wtime() - t0, NULL, &ctx));
  {
    double grf[3], hf[3], hm[3], imb;
    ff_run_reactions(&job, grf, hf, hm, &imb);
    const double W = job.c.body_weight;
    if (!o.quiet)
      printf("ground reaction (%.1f, %.1f, %.1f) N = (%.3f, %.3f, %.3f) BW; ankle hold: force (%.1f, %.1f, %.1f) N, "
             "moment (%.2f, %.2f, %.2f) N m; imbalance %.2e N\n",
             grf[0], grf[1], grf[2], grf[0] / W, grf[1] / W, grf[2] / W, hf[0], hf[1], hf[2], hm[0] / 1000, hm[1] / 1000,
             hm[2] / 1000, imb);
    int npull;
    double pull;
    ff_run_ground_pull(&job, &npull, &pull);
    const double scale = sqrt(job.cm.F[0] * job.cm.F[0] + job.cm.F[1] * job.cm.F[1] + job.cm.F[2] * job.cm.F[2]) +
                         sqrt(grf[0] * grf[0] + grf[1] * grf[1] + grf[2] * grf[2]) +
                         sqrt(hf[0] * hf[0] + hf[1] * hf[1] + hf[2] * hf[2]);
    if (job.st.converged && imb > 1e-6 * scale)
      fprintf(stderr, "footfe: warning: the ground and ankle reactions do not balance the loads: %.3g N left over "
              "(more than 1e-6 of the forces)\n", imb);
    if (npull > 0)
      fprintf(stderr, "footfe: warning: %d skin node%s on the ground (largest %.3g N): %s contact hold was frozen "
              "after repeated changes (docs/contact.md)\n", npull, npull == 1 ? " pulls" : "s pull", pull,
              npull == 1 ? "its" : "their");
  }
  if (!job.st.converged) {
    fprintf(stderr, "footfe: did not converge: %s: %s\n", ff_reason_name(job.st.reason), job.st.message);
    code = FF_EXIT_NOT_CONVERGED;
  } else if (!o.quiet) {
    printf("converged: %d increments, %d iterations, %d factorisations, %.1f s; results in %s\n", job.st.nincrements,
           job.st.niterations, job.st.nfactorisations, ff_wtime() - t0, cc.outdir);
  }
cleanup:
  if (err) code = ff_cli_report(&ctx, err);
  ff_run_job_free(&job);
  ff_surgery_free(&extra);
  return code;
}

/* ---- run records ------------------------------------------------------------------------- */

typedef struct record_header {
  char kind[8];
  char version[24];
  uint32_t layout[3];
  uint64_t key;
} record_header;

/* FNV-1a over the bytes of a file (a missing file hashes as its absence). */
static uint64_t fnv_file(uint64_t h, const char *path) {
  FILE *f = path ? fopen(path, "rb") : NULL;
  if (!f) return (h ^ 0xffu) * 1099511628211ull;
  int c;
  while ((c = getc(f)) != EOF) h = (h ^ (uint64_t)(unsigned char)c) * 1099511628211ull;
  fclose(f);
  return h;
}

uint64_t ff_run_key(const char *path, const ff_run_job *job, const ff_run_opts *o) {
  uint64_t h = 14695981039346656037ull;
  h = fnv_file(h, "/proc/self/exe");
  h = fnv_file(h, path);
  h = fnv_file(h, job->c.model);
  h = fnv_file(h, job->c.tissues);
  h = fnv_file(h, job->c.tendons);
  unsigned char b[sizeof(double)];
  memcpy(b, &o->h, sizeof(b));
  for (size_t i = 0; i < sizeof(b); i++) h = (h ^ b[i]) * 1099511628211ull;
  return h ? h : 1;
}

static void header_fill(record_header *hd, const char kind[8], const uint32_t layout[3], uint64_t key) {
  memset(hd, 0, sizeof(*hd));
  memcpy(hd->kind, kind, sizeof(hd->kind));
  snprintf(hd->version, sizeof(hd->version), "%s", FF_VERSION);
  memcpy(hd->layout, layout, sizeof(hd->layout));
  hd->key = key;
}

FILE *ff_run_record_create(const char *path, const char kind[8], const uint32_t layout[3], uint64_t key) {
  FILE *f = fopen(path, "wb");
  if (!f) return NULL;
  record_header hd;
  header_fill(&hd, kind, layout, key);
  if (fwrite(&hd, sizeof(hd), 1, f) != 1) {
    fclose(f);
    return NULL;
  }
  return f;
}

FILE *ff_run_record_open(const char *path, const char kind[8], const uint32_t layout[3], uint64_t key) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  record_header hd, want;
  header_fill(&want, kind, layout, key);
  if (fread(&hd, sizeof(hd), 1, f) != 1 || memcmp(hd.kind, want.kind, sizeof(hd.kind)) ||
      memcmp(hd.version, want.version, sizeof(hd.version)) || memcmp(hd.layout, want.layout, sizeof(hd.layout)) ||
      (key && hd.key != key)) {
    fclose(f);
    return NULL;
  }
  return f;
}
