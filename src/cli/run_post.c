/* The results of one case beyond the fields (docs/cases.md, "Outputs"): plantar pressure on a
 * sensor grid with its regions and SIP (src/post/plantar_*.c), stresses per bone, cartilage
 * tension, ligament and fascia forces, pictures, and report.md. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/run_post.h"
#include "footfe/plantar.h"
#include "footfe/io.h"
#include "footfe/plot.h"

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

void ff_run_post_free(ff_run_post *p) {
  if (!p) return;
  ff_plantar_grid_free(&p->grid);
  free(p->bone);
  free(p->lig);
  free(p->joint);
  free(p->area);
  free(p->face);
  free(p->region);
  free(p->xy);
  free(p->force);
  memset(p, 0, sizeof(*p));
}

/* The plantar contact state as the grid wants it: current ground-plane positions, normal forces,
 * the skin quads that look at the ground, tributary areas of those quads, and region labels from
 * the nodes' midstance (neutral) positions in foot.yaml's boxes. */
static int plantar(const ff_run_job *job, ff_run_post *p, ff_ctx *ctx) {
  int err = FF_OK, *quad = NULL, nq = 0;
  unsigned char *cand = NULL;
  double *box = NULL, *xyn = NULL;
  const char **names = NULL;
  const ff_model *m = &job->cm.fm.model;
  const ff_result *r = &job->r;
  const ff_set *skin = &m->nset[job->cm.contact_set];
  FF_CALLOC(ctx, p->xy, 2 * (size_t)m->nnode);
  FF_CALLOC(ctx, p->force, m->nnode);
  FF_CALLOC(ctx, p->area, m->nnode);
  FF_CALLOC(ctx, p->region, m->nnode);
  FF_CALLOC(ctx, cand, m->nnode);
  FF_CALLOC(ctx, xyn, 2 * (size_t)m->nnode);
  for (int k = 0; k < skin->n; k++) cand[skin->item[k]] = 1;
  for (int v = 0; v < m->nnode; v++) {
    p->xy[2 * v] = m->x[3 * v] + r->u[3 * v];
    p->xy[2 * v + 1] = m->x[3 * v + 1] + r->u[3 * v + 1];
    p->force[v] = r->fc[3 * v + 2] > 0 ? r->fc[3 * v + 2] : 0.0;
    xyn[2 * v] = job->cm.x_neutral[3 * v];
    xyn[2 * v + 1] = job->cm.x_neutral[3 * v + 1];
  }
  FF_TRY(ff_model_skin_faces(m, &quad, NULL, &nq, ctx));
  int nsole = 0;
  FF_CALLOC(ctx, p->face, 4 * (size_t)nq);
  for (int f = 0; f < nq; f++) {
    const int *q = quad + 4 * f;
    int all = 1;
    for (int a = 0; a < 4 && all; a++) all = cand[q[a]];
    if (!all) continue;
    /* The face looks at the ground: its current outward normal points down. */
    double c[4][3];
    for (int a = 0; a < 4; a++)
      for (int i = 0; i < 3; i++) c[a][i] = m->x[3 * q[a] + i] + r->u[3 * q[a] + i];
    double d1[2] = {c[2][0] - c[0][0], c[2][1] - c[0][1]}, d2[2] = {c[3][0] - c[1][0], c[3][1] - c[1][1]};
    if (!(d1[0] * d2[1] - d1[1] * d2[0] < 0)) continue;
    int touch = 0;
    for (int a = 0; a < 4; a++) touch |= p->force[q[a]] > 0;
    if (!touch) {
      /* kept after the touching ones: the sole, should nothing touch the ground */
      memcpy(p->face + 4 * (nq - 1 - nsole), q, 4 * sizeof(int));
      nsole++;
      continue;
    }
    memcpy(p->face + 4 * p->nface, q, 4 * sizeof(int));
    p->nface++;
  }
  if (p->nface == 0 && nsole > 0) {
    /* Nothing touches (loads that lift the foot, held at the ankle): the grid over the sole,
     * every sensor at zero, so that the outputs say so instead of failing. */
    memmove(p->face, p->face + 4 * (nq - nsole), 4 * (size_t)nsole * sizeof(int));
    p->nface = nsole;
    ff_log(ctx, FF_LOG_WARN, "%s: no skin node touches the ground at the solution: the plantar pressure is zero "
           "everywhere (the ground carries nothing; the ankle hold carries the loads)", job->c.path);
  }
  const ff_foot *f = &job->f;
  FF_CALLOC(ctx, box, 4 * (size_t)(f->nplantar > 0 ? f->nplantar : 1));
  FF_CALLOC(ctx, names, f->nplantar > 0 ? f->nplantar : 1);
  for (int b = 0; b < f->nplantar; b++) {
    box[4 * b] = f->plantar[b].x[0], box[4 * b + 1] = f->plantar[b].x[1];
    box[4 * b + 2] = f->plantar[b].y[0], box[4 * b + 3] = f->plantar[b].y[1];
    names[b] = f->plantar[b].name;
  }
  ff_plantar_label_nodes(m->nnode, xyn, f->nplantar, box, p->region);
  ff_plantar_contact pc = {.nnode = m->nnode, .xy = p->xy, .force = p->force, .area = p->area, .region = p->region,
                           .nface = p->nface, .face = p->face, .nregion = f->nplantar, .region_names = names};
  FF_TRY(ff_plantar_tributary_area(&pc, p->area, ctx));
  for (int v = 0; v < m->nnode; v++)
    if (p->force[v] > 0 && !(p->area[v] > 0)) p->force[v] = 0; /* a touching node without a face on the ground */
  FF_TRY(ff_plantar_grid_compute(&pc, NULL, &p->grid, ctx));
  FF_TRY(ff_sip_compute(&p->grid, NULL, &p->sip, ctx));
cleanup:
  free(quad);
  free(cand);
  free(box);
  free(xyn);
  free(names);
  return err;
}

/* Stresses per bone: the largest element von Mises and the 99th percentile (one bad element
 * cannot set it), with where the largest is. Cartilage: the largest principal stress. */
static int bones(const ff_run_job *job, ff_run_post *p, ff_ctx *ctx) {
  int err = FF_OK;
  double *vals = NULL;
  const ff_model *m = &job->cm.fm.model;
  const ff_hexmesh *hm = &job->cm.fm.hm;
  const ff_result *r = &job->r;
  const int nb = job->f.nbone;
  FF_CALLOC(ctx, p->bone, nb);
  FF_CALLOC(ctx, vals, m->nhex);
  p->nbone = nb;
  for (int b = 0; b < nb; b++) {
    ff_run_bone *B = &p->bone[b];
    snprintf(B->name, sizeof(B->name), "%s", job->f.bone[b].name);
    int n = 0, arg = -1;
    for (int e = 0; e < m->nhex; e++) {
      if (hm->tissue[e] != FF_TISSUE_BONE || hm->owner[e] != b) continue;
      vals[n++] = r->hex_vm[e];
      if (arg < 0 || r->hex_vm[e] > r->hex_vm[arg]) arg = e;
    }
    if (!n) continue;
    qsort(vals, (size_t)n, sizeof(double), cmp_double);
    B->max_vm = vals[n - 1];
    B->p99_vm = vals[(int)floor(0.99 * (n - 1))];
    B->nelem = n;
    for (int a = 0; a < 8; a++)
      for (int i = 0; i < 3; i++) B->at[i] += 0.125 * m->x[3 * m->hex[8 * (size_t)arg + a] + i];
  }
  p->cart_max_principal = -INFINITY;
  for (int e = 0; e < m->nhex; e++) {
    if (hm->tissue[e] == FF_TISSUE_CARTILAGE) {
      double s1 = r->hex_principal[3 * (size_t)e];
      if (s1 > p->cart_max_principal) p->cart_max_principal = s1;
      p->cart_tension += s1 > 0.01; /* 10 kPa: more than round-off */
      p->ncart++;
    }
    if (hm->tissue[e] == FF_TISSUE_FAT_PAD && r->hex_vm[e] > p->pad_max_vm) p->pad_max_vm = r->hex_vm[e];
  }
cleanup:
  free(vals);
  return err;
}

static int ligaments(const ff_run_job *job, ff_run_post *p, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_model *m = &job->cm.fm.model;
  const ff_foot *f = &job->f;
  FF_CALLOC(ctx, p->lig, f->nlig);
  p->nlig = f->nlig;
  for (int i = 0; i < f->nlig; i++) {
    snprintf(p->lig[i].name, sizeof(p->lig[i].name), "%s", f->lig[i].name);
    p->lig[i].fascia = f->lig[i].fascia;
  }
  for (int q = 0; q < m->nrod; q++) {
    ff_run_ligament *L = &p->lig[job->cm.fm.rod_bundle[q]];
    L->force += job->r.rod_force[q];
    L->rods++;
    L->taut += job->r.rod_force[q] > 0;
    L->overstretched += (job->r.rod_flags[q] & FF_ROD_OVERSTRETCHED) != 0;
  }
cleanup:
  return err;
}

/* Cartilage per articulation. */
static int joints(const ff_run_job *job, ff_run_post *p, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_model *m = &job->cm.fm.model;
  const ff_hexmesh *hm = &job->cm.fm.hm;
  const ff_foot *f = &job->f;
  FF_CALLOC(ctx, p->joint, f->nart);
  p->njoint = f->nart;
  for (int a = 0; a < f->nart; a++) {
    snprintf(p->joint[a].a, sizeof(p->joint[a].a), "%s", f->bone[f->art[2 * a]].name);
    snprintf(p->joint[a].b, sizeof(p->joint[a].b), "%s", f->bone[f->art[2 * a + 1]].name);
  }
  for (int e = 0; e < m->nhex; e++) {
    if (hm->tissue[e] != FF_TISSUE_CARTILAGE || hm->owner[e] < 0 || hm->owner[e] >= f->nart) continue;
    ff_run_joint *J = &p->joint[hm->owner[e]];
    double v = job->r.hex_vm[e];
    if (v > J->max_vm) J->max_vm = v;
    J->mean_vm += v;
    J->nelem++;
  }
  for (int a = 0; a < f->nart; a++)
    if (p->joint[a].nelem) p->joint[a].mean_vm /= p->joint[a].nelem;
cleanup:
  return err;
}

/* The arch's dorsal compression and plantar tension, the long plantar ligament's calcaneal
 * insertion and where metatarsal 3 peaks: the seed's findings (stance report). */
static void findings(const ff_run_job *job, ff_run_post *p) {
  const ff_model *m = &job->cm.fm.model;
  const ff_hexmesh *hm = &job->cm.fm.hm;
  const ff_foot *f = &job->f;
  const int *asp = job->cm.fm.node_aspect;
  static const char *const arch[] = {"navicular", "cuneiform_medial", "cuneiform_intermediate", "cuneiform_lateral",
                                     "cuboid", "metatarsal_1", "metatarsal_2", "metatarsal_3", "metatarsal_4",
                                     "metatarsal_5"};
  unsigned char in_arch[256] = {0};
  for (size_t k = 0; k < sizeof(arch) / sizeof(arch[0]); k++) {
    int b = ff_foot_find_bone(f, arch[k]);
    if (b >= 0 && b < 256) in_arch[b] = 1;
  }
  double sd = 0, sp = 0;
  int nd = 0, np = 0;
  for (int e = 0; e < m->nhex; e++) {
    if (hm->tissue[e] != FF_TISSUE_BONE || hm->owner[e] >= 256 || !in_arch[hm->owner[e]]) continue;
    int dors = 0, plan = 0;
    for (int a = 0; a < 8; a++) {
      int v = m->hex[8 * (size_t)e + a];
      dors |= asp[v] == FF_BONE_ASPECT_DORSAL;
      plan |= asp[v] == FF_BONE_ASPECT_PLANTAR;
    }
    const double *ps = job->r.hex_principal + 3 * (size_t)e;
    if (dors && !plan) sd += ps[2], nd++;
    if (plan && !dors) sp += ps[0], np++;
  }
  p->arch_dorsal_s3 = nd ? sd / nd : NAN;
  p->arch_plantar_s1 = np ? sp / np : NAN;
  /* Long plantar ligament: its rods' ends on the calcaneus. */
  p->lpl_insertion_vm = NAN;
  int calc = ff_foot_find_bone(f, "calcaneus");
  for (int q = 0; q < m->nrod && calc >= 0; q++) {
    const char *name = f->lig[job->cm.fm.rod_bundle[q]].name;
    if (strncmp(name, "long_plantar", 12)) continue;
    for (int k = 0; k < 2; k++) {
      int v = m->rod[2 * q + k];
      if (hm->node_bone[v] != calc) continue;
      for (int e = 0; e < m->nhex; e++) {
        if (hm->tissue[e] != FF_TISSUE_BONE || hm->owner[e] != calc) continue;
        double c[3] = {0, 0, 0};
        for (int a = 0; a < 8; a++)
          for (int i = 0; i < 3; i++) c[i] += 0.125 * m->x[3 * m->hex[8 * (size_t)e + a] + i];
        double d = sqrt((c[0] - m->x[3 * v]) * (c[0] - m->x[3 * v]) + (c[1] - m->x[3 * v + 1]) * (c[1] - m->x[3 * v + 1]) +
                        (c[2] - m->x[3 * v + 2]) * (c[2] - m->x[3 * v + 2]));
        if (d <= 5.0 && !(job->r.hex_vm[e] <= p->lpl_insertion_vm)) p->lpl_insertion_vm = job->r.hex_vm[e];
      }
    }
  }
  /* Metatarsal 3: the peak's position along the bone's x extent (its long axis, near x). */
  p->mt3_peak_at = NAN;
  int mt3 = ff_foot_find_bone(f, "metatarsal_3");
  if (mt3 >= 0) {
    double xmin = INFINITY, xmax = -INFINITY;
    for (int v = 0; v < m->nnode; v++)
      if (hm->node_bone[v] == mt3) xmin = fmin(xmin, m->x[3 * v]), xmax = fmax(xmax, m->x[3 * v]);
    for (int b = 0; b < p->nbone; b++)
      if (b == mt3 && xmax > xmin) p->mt3_peak_at = (p->bone[b].at[0] - xmin) / (xmax - xmin);
  }
}

int ff_run_post_compute(const ff_run_job *job, ff_run_post *p, ff_ctx *ctx) {
  int err = FF_OK;
  memset(p, 0, sizeof(*p));
  ff_plantar_grid_init(&p->grid);
  FF_TRY(plantar(job, p, ctx));
  FF_TRY(bones(job, p, ctx));
  FF_TRY(ligaments(job, p, ctx));
  FF_TRY(joints(job, p, ctx));
  findings(job, p);
cleanup:
  return err;
}

/* ---- pictures ------------------------------------------------------------------------------- */

/* The bones' surfaces (faces of bone elements on no other bone element), von Mises of their
 * element, with the loads as arrows onto their regions, from one view. */
static int bone_view(const char *path, const ff_run_job *job, ff_view view, ff_ctx *ctx) {
  int err = FF_OK, *quad = NULL, nq = 0, *face = NULL, nf = 0, *owner = NULL;
  double *val = NULL, *xyz = NULL;
  ff_view_arrow *arrows = NULL;
  char (*labels)[32] = NULL;
  const ff_model *m = &job->cm.fm.model;
  const ff_hexmesh *hm = &job->cm.fm.hm;
  /* Bone-only model faces: the boundary of the bone elements alone. */
  ff_model bm = *m;
  int *hex = NULL, *map = NULL;
  FF_CALLOC(ctx, hex, 8 * (size_t)m->nhex);
  FF_CALLOC(ctx, map, m->nhex);
  bm.nhex = 0;
  for (int e = 0; e < m->nhex; e++)
    if (hm->tissue[e] == FF_TISSUE_BONE) {
      memcpy(hex + 8 * (size_t)bm.nhex, m->hex + 8 * (size_t)e, 8 * sizeof(int));
      map[bm.nhex++] = e;
    }
  bm.hex = hex;
  FF_TRY(ff_model_skin_faces(&bm, &quad, &owner, &nq, ctx));
  FF_CALLOC(ctx, val, nq);
  for (int q = 0; q < nq; q++) val[q] = job->r.hex_vm[map[owner[q]]];
  face = quad;
  quad = NULL;
  nf = nq;
  FF_CALLOC(ctx, xyz, 3 * (size_t)m->nnode);
  for (int v = 0; v < 3 * m->nnode; v++) xyz[v] = m->x[v] + job->r.u[v];
  const ff_case_model *cm = &job->cm;
  FF_CALLOC(ctx, arrows, 2 * cm->napplied + 1);
  FF_CALLOC(ctx, labels, 2 * cm->napplied + 1);
  int na = 0;
  for (int i = 0; i < cm->napplied; i++) {
    const ff_case_applied *a = &cm->applied[i];
    snprintf(labels[na], sizeof(labels[na]), "%s", a->load->name);
    arrows[na] = (ff_view_arrow){{a->at[0], a->at[1], a->at[2]}, {a->F[0], a->F[1], a->F[2]}, labels[na]};
    na++;
    if (a->nnodes2) {
      snprintf(labels[na], sizeof(labels[na]), "%s", a->load->name);
      arrows[na] = (ff_view_arrow){{a->at2[0], a->at2[1], a->at2[2]}, {a->F2[0], a->F2[1], a->F2[2]}, labels[na]};
      na++;
    }
  }
  char title[256];
  snprintf(title, sizeof(title), "%s: von Mises stress in the bones, %s view, loads (N) as arrows", job->c.name,
           ff_view_name(view));
  ff_view_surface s = {.nnode = m->nnode, .xyz = xyz, .nface = nf, .face = face, .value = val};
  ff_view_opts o;
  ff_view_opts_default(&o);
  o.view = view;
  o.title = title;
  o.value_label = "von Mises stress (MPa)";
  o.arrows = arrows;
  o.narrow = na;
  o.arrow_head_at_origin = 1;
  /* Colour scale to the 99th percentile of the faces, so that a few peak elements do not wash out
   * the picture (the peaks are in the tables). */
  {
    double *tmp = NULL;
    FF_CALLOC(ctx, tmp, nf);
    memcpy(tmp, val, sizeof(double) * (size_t)nf);
    qsort(tmp, (size_t)nf, sizeof(double), cmp_double);
    o.vmin = 0;
    o.vmax = nf ? tmp[(int)floor(0.99 * (nf - 1))] : 1;
    free(tmp);
  }
  FF_TRY(ff_view_write_png(path, &s, &o, NULL, ctx));
cleanup:
  free(quad);
  free(face);
  free(val);
  free(xyz);
  free(arrows);
  free(labels);
  free(hex);
  free(map);
  free(owner);
  return err;
}

int ff_run_post_write(const ff_run_job *job, const ff_run_post *p, const char *outdir, ff_ctx *ctx) {
  int err = FF_OK;
  char path[4096];
  snprintf(path, sizeof(path), "%s/plantar_pressure.csv", outdir);
  FF_TRY(ff_plantar_write_csv(path, &p->grid, ctx));
  snprintf(path, sizeof(path), "%s/regions.csv", outdir);
  FF_TRY(ff_plantar_write_regions_csv(path, &p->grid, ctx));
  snprintf(path, sizeof(path), "%s/sip.csv", outdir);
  {
    const char *sub = job->c.name;
    FF_TRY(ff_sip_write_csv(path, 1, &sub, &p->sip, ctx));
  }
  ff_plantar_png_opts po;
  ff_plantar_png_opts_default(&po);
  char title[256];
  snprintf(title, sizeof(title), "%s: plantar pressure (5 mm sensors)", job->c.name);
  po.title = title;
  po.sip = &p->sip;
  snprintf(path, sizeof(path), "%s/plantar_pressure.png", outdir);
  FF_TRY(ff_plantar_write_png(path, &p->grid, &po, NULL, ctx));
  static const ff_view views[] = {FF_VIEW_MEDIAL, FF_VIEW_LATERAL, FF_VIEW_DORSAL};
  for (int k = 0; k < 3; k++) {
    snprintf(path, sizeof(path), "%s/von_mises_%s.png", outdir, ff_view_name(views[k]));
    FF_TRY(bone_view(path, job, views[k], ctx));
  }
cleanup:
  return err;
}

/* ---- report.md ------------------------------------------------------------------------------- */

static const char *dir_name(ff_direction_kind d) {
  static const char *const names[] = {"vector", "tendon", "tibial axis", "pulley", "pair"};
  return (int)d >= 0 && (int)d < 5 ? names[d] : "?";
}

int ff_run_report(const char *path, const ff_run_job *job, const ff_run_post *p, double t_wall, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  const ff_case *c = &job->c;
  const ff_case_model *cm = &job->cm;
  const ff_solve_stats *st = &job->st;
  const ff_model *m = &cm->fm.model;
  const double W = c->body_weight;
  fprintf(f, "# %s\n\n", c->name);
  fprintf(f, "%s\n\n", c->description ? c->description : "");
  fprintf(f, "Case `%s`, model `%s`, h = %g mm: %d nodes, %d hex8, %d rods. Units mm, N, MPa (kPa where "
             "named), s.\n\n", c->path, c->model, cm->fm.hm.h, m->nnode, m->nhex, m->nrod);
  fprintf(f, "**%s** (%s): %d increments, %d iterations, %d factorisations, %d augmentation rounds, %d contact "
             "state changes, %.1f s wall time, %.0f MB peak memory.\n\n",
          st->converged ? "Converged" : "Did not converge", st->message, st->nincrements, st->niterations,
          st->nfactorisations, st->naugment, st->contact_changes, t_wall, ff_peak_rss() / 1048576.0);
  if (c->surgery.nop) {
    fprintf(f, "## Surgery\n\nApplied to the model before meshing (docs/surgery.md), in this order:\n\n");
    for (int k = 0; k < c->surgery.nop; k++) {
      char done[1024];
      ff_surgery_describe(&c->surgery.op[k], cm->fm.surgery_count ? cm->fm.surgery_count[k] : 0, done, sizeof(done));
      fprintf(f, "%d. `%s` (%s): %s.%s%s\n", k + 1, ff_surgery_kind_name[c->surgery.op[k].kind], c->surgery.op[k].origin,
              done, c->surgery.op[k].note ? " " : "", c->surgery.op[k].note ? c->surgery.op[k].note : "");
    }
    fprintf(f, "\n");
  }
  fprintf(f, "## Position\n\nInclination %+.1f deg (Table 1 convention: + heel down) about the %s pivot, toes %s, "
             "shank at %+.2f deg to the foot (+ dorsiflexion; %s). The ground is z = 0 under the lowest skin node; "
             "friction %.2f, %s.\n\n",
          c->inclination_deg, c->pivot == FF_PIVOT_HEEL ? "heel" : c->pivot == FF_PIVOT_FOREFOOT ? "forefoot" : "ankle",
          c->toes_flat ? "flat on the ground" : "aligned with the metatarsals", c->ankle_deg,
          c->shank_source ? c->shank_source : "no source given", c->mu,
          c->friction_release ? "the skin sticking through the load ramp and friction released at the full load"
                              : "acting along the load ramp (from its second increment on)");
  fprintf(f, "## Loads\n\nGround frame (x forward, y medial, z up); each load's moment about the ankle centre.\n\n"
             "| load | region | N | direction | vector | nodes | moment (N m) | source and line of action |\n"
             "|---|---|---:|---|---|---:|---|---|\n");
  for (int i = 0; i < cm->napplied; i++) {
    const ff_case_applied *a = &cm->applied[i];
    fprintf(f, "| %s | %s%s%s | %.1f | %s | (%.3f, %.3f, %.3f) | %d | (%.2f, %.2f, %.2f) | %s; %s |\n", a->load->name,
            a->load->region, a->load->region_to ? " / " : "", a->load->region_to ? a->load->region_to : "",
            a->load->force, dir_name(a->load->direction), a->dir[0], a->dir[1], a->dir[2], a->nnodes + a->nnodes2,
            a->M[0] / 1e3, a->M[1] / 1e3, a->M[2] / 1e3, a->load->source ? a->load->source : "", a->note);
  }
  fprintf(f, "\nSum of the loads (%.1f, %.1f, %.1f) N = (%.3f, %.3f, %.3f) BW; their moment about the ankle centre "
             "(%.2f, %.2f, %.2f) N m.\n\n",
          cm->F[0], cm->F[1], cm->F[2], cm->F[0] / W, cm->F[1] / W, cm->F[2] / W, cm->M[0] / 1e3, cm->M[1] / 1e3,
          cm->M[2] / 1e3);
  double grf[3] = {0, 0, 0}, hf[3] = {0, 0, 0}, hm[3] = {0, 0, 0};
  for (int v = 0; v < m->nnode; v++)
    for (int i = 0; i < 3; i++) grf[i] += job->r.fc[3 * v + i];
  if (job->r.coupling_force)
    for (int i = 0; i < 3; i++) hf[i] = job->r.coupling_force[i], hm[i] = job->r.coupling_moment[i];
  const double mh = sqrt(hm[0] * hm[0] + hm[1] * hm[1] + hm[2] * hm[2]);
  fprintf(f, "## Reactions\n\n| | x | y | z |\n|---|---:|---:|---:|\n");
  fprintf(f, "| ground (N) | %.1f | %.1f | %.1f |\n| ground (BW) | %.3f | %.3f | %.3f |\n", grf[0], grf[1], grf[2],
          grf[0] / W, grf[1] / W, grf[2] / W);
  fprintf(f, "| ankle hold, force (N) | %.1f | %.1f | %.1f |\n| ankle hold, moment (N m) | %.2f | %.2f | %.2f |\n\n",
          hf[0], hf[1], hf[2], hm[0] / 1e3, hm[1] / 1e3, hm[2] / 1e3);
  fprintf(f, "The ankle's moment is %.1f %% of body weight x foot length (%.0f N x %.0f mm; the goal of a consistent "
             "load set is below 5 %%).\n\n",
          100 * mh / (W * cm->foot_length), W, cm->foot_length);
  const ff_plantar_grid *g = &p->grid;
  fprintf(f, "## Plantar pressure\n\n![plantar pressure](plantar_pressure.png)\n\n");
  if (g->grid_force > 0)
    fprintf(f, "Sensors of %g mm (`plantar_pressure.csv`); contact area %.0f mm^2, peak %.0f kPa, centre of pressure "
               "(%.1f, %.1f) mm; vertical force %.1f N (grid %.1f N).\n\n",
            g->pitch, g->contact_area, 1e3 * g->peak, g->cop[0], g->cop[1], g->force, g->grid_force);
  else
    fprintf(f, "Sensors of %g mm (`plantar_pressure.csv`): **nothing touches the ground**; the loads, which the ankle "
               "hold carries, do not press the foot onto it. No centre of pressure and no SIP.\n\n", g->pitch);
  fprintf(f, "| region | N | share | peak (kPa) |\n|---|---:|---:|---:|\n");
  for (int i = 0; i < g->nregion; i++)
    fprintf(f, "| %s | %.1f | %.3f | %.0f |\n", g->regions[i].name, g->regions[i].force, g->regions[i].share,
            1e3 * g->regions[i].peak);
  fprintf(f, "\nStress Intensity Parameters (seed 001, eqs. 3-7; docs/plantar.md):\n\n| SIP | value |\n|---|---:|\n");
  for (int k = 0; k < FF_NSIP; k++) {
    if (p->sip.defined[k]) fprintf(f, "| %s | %.3f |\n", ff_sip_name((ff_sip_kind)k), p->sip.value[k]);
    else fprintf(f, "| %s | absent: %s |\n", ff_sip_name((ff_sip_kind)k), p->sip.why[k] ? p->sip.why[k] : "");
  }
  fprintf(f, "\n## Stress in the bones\n\n![medial](von_mises_medial.png)\n![lateral](von_mises_lateral.png)\n"
             "![dorsal](von_mises_dorsal.png)\n\n");
  fprintf(f, "| bone | elements | max von Mises (MPa) | 99th percentile (MPa) | where the max is (mm) |\n"
             "|---|---:|---:|---:|---|\n");
  for (int b = 0; b < p->nbone; b++) {
    const ff_run_bone *B = &p->bone[b];
    fprintf(f, "| %s | %d | %.2f | %.2f | (%.0f, %.0f, %.0f) |\n", B->name, B->nelem, B->max_vm, B->p99_vm, B->at[0],
            B->at[1], B->at[2]);
  }
  fprintf(f, "\nCartilage: largest principal stress %.3f MPa; %d of %d elements above 10 kPa of tension (the seed chose "
             "the fascia's 70 %% so that cartilage carries no tension). Fat pad: largest von Mises %.3f MPa.\n\n",
          p->cart_max_principal, p->cart_tension, p->ncart, p->pad_max_vm);
  fprintf(f, "## Ligaments and fascia\n\n| bundle | rods | taut | force (N) |\n|---|---:|---:|---:|\n");
  for (int i = 0; i < p->nlig; i++)
    fprintf(f, "| %s%s | %d | %d | %.1f |\n", p->lig[i].name, p->lig[i].fascia ? " (fascia)" : "", p->lig[i].rods,
            p->lig[i].taut, p->lig[i].force);
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err) ff_outfile_abort(&out);
  return err;
}
