/* From a read model file to a labelled FE model (docs/pipeline.md): bones imported and placed
 * (scale, transform, optional sagittal positioning), hex-meshed with cartilage and fat pad,
 * materials from the tissue set, ligament bundles as T3D2 rods between surface nodes of their
 * regions, and the node / element sets every later stage refers to by name. */
#include "footfe/foot.h"
#include "footfe/surgery.h"

#include <float.h>
#include <limits.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const ff_bone_aspect_name[FF_NBONE_ASPECT] = {"dorsal", "plantar", "medial", "lateral", "anterior",
                                                          "posterior"};

void ff_foot_build_opts_default(ff_foot_build_opts *o) {
  memset(o, 0, sizeof(*o));
  ff_mesh_opts_default(&o->mesh);
  o->pivot = FF_PIVOT_HEEL;
}

void ff_foot_mesh_init(ff_foot_mesh *fm) {
  memset(fm, 0, sizeof(*fm));
  ff_hexmesh_init(&fm->hm);
  ff_model_init(&fm->model);
}

void ff_foot_mesh_free(ff_foot_mesh *fm) {
  if (!fm) return;
  ff_hexmesh_free(&fm->hm);
  ff_model_free(&fm->model);
  free(fm->rod_bundle);
  free(fm->node_region);
  free(fm->node_label);
  free(fm->node_aspect);
  free(fm->bone_xform);
  free(fm->surgery_count);
  memset(fm, 0, sizeof(*fm));
}

static void say(const ff_foot_build_opts *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void say(const ff_foot_build_opts *o, const char *fmt, ...) {
  if (!o->progress) return;
  char line[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof(line), fmt, ap);
  va_end(ap);
  o->progress(o->progress_data, line);
}

/* ------------------------------------------------------------------------------------------ */
/* Rigid motions as {A | t} (x' = A x + t, row-major 3x4, as ff_surface_transform takes them)   */

const ff_foot_axis *ff_foot_pivot(const ff_foot *f, ff_pivot pivot) {
  return pivot == FF_PIVOT_ANKLE ? &f->pos.ankle : pivot == FF_PIVOT_FOREFOOT ? &f->pos.forefoot_pivot : &f->pos.heel_pivot;
}

static void xf_identity(double *m) {
  memset(m, 0, 12 * sizeof(double));
  m[0] = m[5] = m[10] = 1.0;
}

/* Rotation by deg about the axis (unit) through point: Rodrigues' formula
 * R = cos q I + sin q [a]x + (1 - cos q) a a^T, then t = p - R p. */
void ff_foot_rotation(const double *point, const double *axis, double deg, double m[12]) {
  double q = deg * M_PI / 180.0, c = cos(q), s = sin(q), a[3] = {axis[0], axis[1], axis[2]};
  double R[9] = {c + (1 - c) * a[0] * a[0],        (1 - c) * a[0] * a[1] - s * a[2], (1 - c) * a[0] * a[2] + s * a[1],
                 (1 - c) * a[1] * a[0] + s * a[2], c + (1 - c) * a[1] * a[1],        (1 - c) * a[1] * a[2] - s * a[0],
                 (1 - c) * a[2] * a[0] - s * a[1], (1 - c) * a[2] * a[1] + s * a[0], c + (1 - c) * a[2] * a[2]};
  for (int i = 0; i < 3; i++) {
    double rp = 0;
    for (int j = 0; j < 3; j++) {
      m[4 * i + j] = R[3 * i + j];
      rp += R[3 * i + j] * point[j];
    }
    m[4 * i + 3] = point[i] - rp;
  }
}

/* m = b o a (a applied first). */
static void xf_compose(const double *b, const double *a, double *m) {
  double r[12];
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) r[4 * i + j] = b[4 * i] * a[j] + b[4 * i + 1] * a[4 + j] + b[4 * i + 2] * a[8 + j];
    r[4 * i + 3] = b[4 * i] * a[3] + b[4 * i + 1] * a[7] + b[4 * i + 2] * a[11] + b[4 * i + 3];
  }
  memcpy(m, r, sizeof(r));
}

void ff_foot_xform_point(const double m[12], const double p[3], double q[3]) {
  double r[3];
  for (int i = 0; i < 3; i++) r[i] = m[4 * i] * p[0] + m[4 * i + 1] * p[1] + m[4 * i + 2] * p[2] + m[4 * i + 3];
  memcpy(q, r, sizeof(r));
}

void ff_foot_xform_vector(const double m[12], const double v[3], double w[3]) {
  double r[3];
  for (int i = 0; i < 3; i++) r[i] = m[4 * i] * v[0] + m[4 * i + 1] * v[1] + m[4 * i + 2] * v[2];
  memcpy(w, r, sizeof(r));
}

/* ff_surfaces_validate's checks, except that a surface crossing itself is only a warning: the
 * mesher's winding-number rule voxelises it fine (docs/mesher.md), and segmented scans (the
 * OpenSim cuboid) often have a fold. */
static int validate_tolerant(const ff_foot *f, ff_surface *surf, ff_ctx *ctx) {
  int err = FF_OK;
  for (int b = 0; b < f->nbone; b++) {
    ff_surface_report rep;
    FF_TRY(ff_surface_check(&surf[b], &rep, ctx));
    int topo = ff_surface_report_topology_bad(&rep) || rep.ntri == 0;
    if (topo) FF_TRY(ff_surface_validate(&surf[b], NULL, ctx));
    if (rep.reversed) ff_surface_flip(&surf[b]);
    if (rep.nself_intersections)
      ff_log(ctx, FF_LOG_WARN, "bone '%s' (%s%s) crosses itself (%d triangle pairs, the first at (%.3f, %.3f, %.3f)); tolerated",
             f->bone[b].name, f->bone[b].file, f->bone[b].nmore ? " and the others of its files" : "", rep.nself_intersections, rep.self_intersection_at[0],
             rep.self_intersection_at[1], rep.self_intersection_at[2]);
  }
  for (int a = 0; a < f->nbone; a++)
    for (int b = a + 1; b < f->nbone; b++) {
      ff_overlap_report ov;
      FF_TRY(ff_surface_overlap(&surf[a], &surf[b], &ov, ctx));
      FF_CHECK(ctx, ov.nverts_inside == 0 && ov.ncrossing == 0, FF_ERR_INPUT,
               "bones '%s' and '%s' overlap (%d vertices inside, %d crossing triangle pairs, near (%.3f, %.3f, %.3f))",
               f->bone[a].name, f->bone[b].name, ov.nverts_inside, ov.ncrossing,
               ov.nverts_inside ? ov.vert_at[0] : ov.crossing_at[0], ov.nverts_inside ? ov.vert_at[1] : ov.crossing_at[1],
               ov.nverts_inside ? ov.vert_at[2] : ov.crossing_at[2]);
    }
cleanup:
  return err;
}

int ff_foot_place_bones(const ff_foot *f, const ff_foot_build_opts *o, ff_surface *surf, double *xform,
                        ff_ctx *ctx) {
  int err = FF_OK;
  double *xf = NULL;
  for (int b = 0; b < f->nbone; b++) ff_surface_init(&surf[b]);
  FF_CALLOC(ctx, xf, 12 * (size_t)f->nbone);
  {
    double T[12];
    ff_foot_alignment al;
    FF_TRY(ff_foot_import(f, surf, T, &al, ctx));
    if (f->scan.automatic)
      ff_log(ctx, FF_LOG_INFO,
             "%s: scan aligned automatically%s: x' = [%.4f %.4f %.4f | %.2f; %.4f %.4f %.4f | %.2f; %.4f %.4f %.4f | %.2f] x; "
             "calcaneal pitch %.1f deg, first metatarsal declination %.1f deg, heel pad %.1f mm",
             f->path, al.mirrored ? " (a left foot, mirrored)" : "", T[0], T[1], T[2], T[3], T[4], T[5], T[6], T[7], T[8],
             T[9], T[10], T[11], al.calcaneal_pitch_deg, al.mt1_declination_deg, al.pad);
  }
  for (int b = 0; b < f->nbone; b++) {
    const ff_foot_bone *B = &f->bone[b];
    xf_identity(xf + 12 * b);
    /* a surgery's cuts, in the model file's frame: what lies beyond goes, the section is capped */
    for (int q = 0; o->surgery && q < o->surgery->ncut; q++) {
      const ff_surgery_cut *sc = &o->surgery->cut[q];
      if (sc->bone && !sc->bone[b]) continue;
      ff_surface cut;
      int state;
      FF_TRY(ff_surface_clip(&surf[b], sc->plane, sc->plane[3], &cut, &state, ctx));
      if (state < 0) {
        ff_surface_free(&cut);
        FF_RAISE(ctx, FF_ERR_INPUT, "%s: bone '%s' lies wholly beyond a cut plane (the surgery should have removed it)",
                 f->path, B->name);
      }
      ff_surface_free(&surf[b]);
      surf[b] = cut;
    }
  }
  /* Toes first, about their own MTP axes in the unmoved foot: by toe_turn_deg, and with
   * toes_flat by the opposite of the inclination, which the whole-foot turn then undoes so that
   * they keep their orientation to the ground. */
  const double toe_turn = o->toe_turn_deg + (o->toes_flat ? -o->incline_deg : 0.0);
  if (toe_turn != 0.0) {
    FF_CHECK(ctx, f->pos.nmtp > 0, FF_ERR_INPUT, "%s: turning the toes needs 'positioning: mtp:' in the model file",
             f->path);
    for (int k = 0; k < f->pos.nmtp; k++) {
      double r[12];
      ff_foot_rotation(f->pos.mtp[k].point, f->pos.mtp[k].axis, toe_turn, r);
      double *m = xf + 12 * f->pos.mtp_toe[k];
      xf_compose(r, m, m);
    }
  }
  if (o->incline_deg != 0.0) {
    static const char *const pname[] = {"heel_pivot", "ankle", "forefoot_pivot"};
    FF_CHECK(ctx, o->pivot >= FF_PIVOT_HEEL && o->pivot <= FF_PIVOT_FOREFOOT, FF_ERR_INPUT,
             "unknown pivot %d (expected FF_PIVOT_HEEL, FF_PIVOT_ANKLE or FF_PIVOT_FOREFOOT)", (int)o->pivot);
    const ff_foot_axis *pv = ff_foot_pivot(f, o->pivot);
    FF_CHECK(ctx, pv->set, FF_ERR_INPUT, "%s: positioning needs 'positioning: %s:' in the model file", f->path,
             pname[o->pivot]);
    double r[12];
    ff_foot_rotation(pv->point, pv->axis, o->incline_deg, r);
    for (int b = 0; b < f->nbone; b++) xf_compose(r, xf + 12 * b, xf + 12 * b);
  }
  if (toe_turn != 0.0 || o->incline_deg != 0.0)
    for (int b = 0; b < f->nbone; b++) ff_surface_transform(&surf[b], 1.0, xf + 12 * b);
  /* The cheap check first: every bone above the ground (its line, and how far below). */
  for (int b = 0; b < f->nbone; b++) {
    double bb[6];
    ff_surface_bbox(&surf[b], bb);
    FF_CHECK(ctx, bb[2] > f->fat.ground_z, FF_ERR_INPUT,
             "%s:%d: bone '%s' reaches z = %.2f mm, %.2f mm below the ground z = %g (after positioning by %g deg); "
             "footfe check lists every such problem at once",
             f->path, f->bone[b].line, f->bone[b].name, bb[2], f->fat.ground_z - bb[2], f->fat.ground_z, o->incline_deg);
  }
  /* Every bone closed and outward, no two overlapping (after positioning: a toe turned into its
   * metatarsal is caught here). */
  if (!o->tolerate_self_crossing) FF_TRY(ff_surfaces_validate(f->nbone, surf, ctx));
  else FF_TRY(validate_tolerant(f, surf, ctx));
  if (xform) memcpy(xform, xf, 12 * sizeof(double) * (size_t)f->nbone);
cleanup:
  free(xf);
  if (err)
    for (int b = 0; b < f->nbone; b++) ff_surface_free(&surf[b]);
  return err;
}

/* ------------------------------------------------------------------------------------------ */
/* Sets                                                                                        */

/* Append the set of items[count] named by the format (any length) to sets[*n]. */
static int add_set(ff_set **sets, int *n, int count, const int *items, ff_ctx *ctx, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));
static int add_set(ff_set **sets, int *n, int count, const int *items, ff_ctx *ctx, const char *fmt, ...) {
  int err = FF_OK;
  va_list ap;
  ff_set *t = NULL, *s = realloc(*sets, sizeof(ff_set) * (size_t)(*n + 1));
  FF_CHECK(ctx, s != NULL, FF_ERR_MEMORY, "out of memory (sets)");
  *sets = s;
  t = &s[*n];
  memset(t, 0, sizeof(*t));
  va_start(ap, fmt);
  int len = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  FF_CHECK(ctx, len >= 0, FF_ERR_INTERNAL, "cannot format a set name ('%s')", fmt);
  FF_CALLOC(ctx, t->name, (size_t)len + 1);
  va_start(ap, fmt);
  vsnprintf(t->name, (size_t)len + 1, fmt, ap);
  va_end(ap);
  FF_CALLOC(ctx, t->item, count);
  if (count) memcpy(t->item, items, sizeof(int) * (size_t)count);
  t->n = count;
  (*n)++;
cleanup:
  if (err && t) {
    free(t->name);
    free(t->item);
    memset(t, 0, sizeof(*t));
  }
  return err;
}

/* ------------------------------------------------------------------------------------------ */
/* Region nodes                                                                               */

typedef struct cand {
  double d;
  int node;
} cand;

static int cand_cmp(const void *a, const void *b) {
  const cand *p = a, *q = b;
  if (p->d != q->d) return p->d < q->d ? -1 : 1;
  return p->node - q->node;
}

static double dist3(const double *a, const double *b) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* Surface nodes of each bone, CSR: sn[so[b] .. so[b+1]). */
typedef struct surf_nodes {
  int *so, *sn;
} surf_nodes;

/* The surface nodes of bone within radius of p sorted by distance (then index) into c; *n the
 * count. If fewer than need lie within radius, the need nearest ones instead (*fallback = 1).
 * FF_ERR_INPUT if the nearest is farther than radius + 2h (the point is not on that bone). */
static int region_nodes(const ff_foot_mesh *fm, const surf_nodes *S, const ff_foot *f, const ff_foot_part *pt,
                        const double *p, int need, cand *c, int *n, int *fallback, const char *what, ff_ctx *ctx) {
  int err = FF_OK, b = pt->bone, nb = S->so[b + 1] - S->so[b];
  const double *x = fm->model.x;
  FF_CHECK(ctx, nb >= need && nb > 0, FF_ERR_INPUT, "%s:%d: %s: bone '%s' has %d surface nodes, %d needed", f->path,
           pt->line, what, f->bone[b].name, nb, need);
  for (int i = 0; i < nb; i++) {
    int v = S->sn[S->so[b] + i];
    c[i].d = dist3(x + 3 * v, p);
    c[i].node = v;
  }
  qsort(c, (size_t)nb, sizeof(cand), cand_cmp);
  FF_CHECK(ctx, c[0].d <= pt->radius + 2.0 * fm->hm.h, FF_ERR_INPUT,
           "%s:%d: %s: the nearest surface node of '%s' is %.2f mm from 'at' (%.2f, %.2f, %.2f), more than radius %g + 2h "
           "(footfe check lists every attachment point off its bone at once)",
           f->path, pt->line, what, f->bone[b].name, c[0].d, p[0], p[1], p[2], pt->radius);
  int k = 0;
  while (k < nb && c[k].d <= pt->radius) k++;
  *fallback = k < need;
  *n = k < need ? need : k;
cleanup:
  return err;
}

void ff_foot_spread_nodes(const double *x, const int *node, int n, int m, int *out, double *mind) {
  for (int i = 0; i < n; i++) mind[i] = DBL_MAX;
  int cur = 0;
  for (int k = 0; k < m && k < n; k++) {
    out[k] = node[cur];
    mind[cur] = -1.0;
    int best = -1;
    for (int i = 0; i < n; i++) {
      if (mind[i] < 0) continue;
      double d = dist3(x + 3 * node[i], x + 3 * node[cur]);
      if (d < mind[i]) mind[i] = d;
      if (best < 0 || mind[i] > mind[best]) best = i;
    }
    if (best < 0) break;
    cur = best;
  }
}

/* Split n rods over the parts by weight: one each, the rest by largest remainder; cnt and rem
 * hold g->npart each. */
static void split_rods(const ff_foot_region *g, int n, int *cnt, double *rem) {
  double W = 0;
  for (int k = 0; k < g->npart; k++) W += g->part[k].weight, cnt[k] = 1;
  int rest = n - g->npart, given = 0;
  for (int k = 0; k < g->npart; k++) {
    double share = rest * g->part[k].weight / W;
    cnt[k] += (int)floor(share);
    given += (int)floor(share);
    rem[k] = share - floor(share);
  }
  for (; given < rest; given++) {
    int best = 0;
    for (int k = 1; k < g->npart; k++)
      if (rem[k] > rem[best]) best = k;
    cnt[best]++;
    rem[best] = -1.0;
  }
}

/* Scratch of the ligament ends: the rods of each part (cnt, rem: as many as the largest end
 * has parts) and the candidates of one part (c, order, mind: as many as a bone has surface nodes). */
typedef struct end_scratch {
  int *cnt;
  double *rem;
  cand *c;
  int *order;
  double *mind;
} end_scratch;

/* n end nodes of a ligament (the parts of region g). */
static int ligament_end(ff_foot_mesh *fm, const surf_nodes *S, const ff_foot *f, const double *xform,
                        const ff_foot_region *g, int n, const char *what, int *out, end_scratch *w, ff_ctx *ctx) {
  int err = FF_OK, done = 0, *cnt = w->cnt, *order = w->order;
  cand *c = w->c;
  split_rods(g, n, cnt, w->rem);
  for (int k = 0; k < g->npart; k++) {
    const ff_foot_part *pt = &g->part[k];
    double p[3];
    ff_foot_xform_point(xform + 12 * pt->bone, pt->at, p);
    int nc, fb;
    FF_TRY(region_nodes(fm, S, f, pt, p, cnt[k], c, &nc, &fb, what, ctx));
    fm->nrod_fallback += fb;
    for (int i = 0; i < nc; i++) order[i] = c[i].node;
    ff_foot_spread_nodes(fm->model.x, order, nc, cnt[k], out + done, w->mind);
    done += cnt[k];
  }
cleanup:
  return err;
}

/* ------------------------------------------------------------------------------------------ */
/* Aspects: principal long axis (if within 45 deg of x, else x), the vertical made orthogonal
 * to it (dorsal), and their cross product (medial); a surface node goes to the direction of
 * the largest |(p - c) . e_k| / s_k, s_k the bone nodes' standard deviation along e_k. */

static void principal_axis(const double C[9], double e[3]) {
  /* Power iteration on the covariance (largest eigenvalue), started on x. */
  double v[3] = {1, 0, 0};
  for (int it = 0; it < 200; it++) {
    double w[3] = {C[0] * v[0] + C[1] * v[1] + C[2] * v[2], C[3] * v[0] + C[4] * v[1] + C[5] * v[2],
                   C[6] * v[0] + C[7] * v[1] + C[8] * v[2]};
    double l = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (!(l > 0)) break;
    for (int i = 0; i < 3; i++) v[i] = w[i] / l;
  }
  memcpy(e, v, sizeof(v));
}

static void bone_frames(const ff_foot_mesh *fm, int nbone, double *cen, double *E, double *sd) {
  const double *x = fm->model.x;
  const int *nb = fm->hm.node_bone;
  int N = fm->model.nnode;
  for (int b = 0; b < nbone; b++) {
    double c[3] = {0, 0, 0}, C[9] = {0};
    int cntn = 0;
    for (int v = 0; v < N; v++)
      if (nb[v] == b) {
        for (int i = 0; i < 3; i++) c[i] += x[3 * v + i];
        cntn++;
      }
    for (int i = 0; i < 3; i++) c[i] /= cntn ? cntn : 1;
    for (int v = 0; v < N; v++)
      if (nb[v] == b)
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) C[3 * i + j] += (x[3 * v + i] - c[i]) * (x[3 * v + j] - c[j]);
    double e1[3];
    principal_axis(C, e1);
    if (e1[0] < 0) e1[0] = -e1[0], e1[1] = -e1[1], e1[2] = -e1[2];
    if (e1[0] < cos(M_PI / 4)) e1[0] = 1, e1[1] = 0, e1[2] = 0;
    double e3[3] = {-e1[2] * e1[0], -e1[2] * e1[1], 1.0 - e1[2] * e1[2]};
    double l3 = sqrt(e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2]);
    for (int i = 0; i < 3; i++) e3[i] /= l3;
    double e2[3] = {e3[1] * e1[2] - e3[2] * e1[1], e3[2] * e1[0] - e3[0] * e1[2], e3[0] * e1[1] - e3[1] * e1[0]};
    double *Eb = E + 9 * b;
    memcpy(Eb, e1, sizeof(e1));
    memcpy(Eb + 3, e2, sizeof(e2));
    memcpy(Eb + 6, e3, sizeof(e3));
    memcpy(cen + 3 * b, c, sizeof(c));
    for (int k = 0; k < 3; k++) {
      double s = 0;
      for (int v = 0; v < N; v++)
        if (nb[v] == b) {
          double d = 0;
          for (int i = 0; i < 3; i++) d += (x[3 * v + i] - c[i]) * Eb[3 * k + i];
          s += d * d;
        }
      sd[3 * b + k] = sqrt(s / (cntn ? cntn : 1));
      if (!(sd[3 * b + k] > 0)) sd[3 * b + k] = 1.0;
    }
  }
}

/* ------------------------------------------------------------------------------------------ */
/* Dimensions                                                                                 */

/* The dimensions (ff_foot_dims) on the landmark bones; one whose bone is absent is NaN, with a
 * warning naming the landmark. */
static int measure(const ff_foot *f, ff_foot_mesh *fm, ff_ctx *ctx) {
  int err = FF_OK;
  const double *x = fm->model.x;
  const int *nb = fm->hm.node_bone;
  const int N = fm->model.nnode, nbn = f->nbone;
  ff_foot_landmarks L = f->landmarks;
  ff_foot_dims *d = &fm->dims;
  double g = f->fat.ground_z, xmin = DBL_MAX, *bmax = NULL, *bmin_z, *bmax_z;
  const struct {
    int bone;
    const char *key, *what;
  } need[] = {{L.heel, "heel", "the heel pad"},
              {L.talus, "talus", "the talar dome"},
              {L.navicular, "navicular", "the navicular height"},
              {L.hallux, "hallux", "the foot length"},
              {L.metatarsal[0] < 0 || L.metatarsal[1] < 0 || L.metatarsal[2] < 0 || L.metatarsal[3] < 0 ||
                       L.metatarsal[4] < 0
                   ? -1
                   : 0,
               "metatarsals", "a metatarsal pad"}};
  for (size_t k = 0; k < sizeof(need) / sizeof(need[0]); k++)
    if ((need[k].bone < 0 || need[k].bone >= nbn) && need[k].bone != L.hallux)
      ff_log(ctx, FF_LOG_WARN, "%s: %s is not measured: no %s bone (name it in 'landmarks: %s:')", f->path,
             need[k].what, need[k].key, need[k].key);
  if (L.hallux < 0 || L.hallux >= nbn)
    ff_log(ctx, FF_LOG_INFO, "%s: no hallux bone ('landmarks: hallux:'): the foot's length is the mesh's (a foot without "
                             "its toes is shorter)", f->path);
  int *one[] = {&L.heel, &L.talus, &L.navicular, &L.hallux, &L.metatarsal[0], &L.metatarsal[1], &L.metatarsal[2],
                &L.metatarsal[3], &L.metatarsal[4]};
  for (size_t k = 0; k < sizeof(one) / sizeof(one[0]); k++)
    if (*one[k] >= nbn) *one[k] = -1;
  FF_CALLOC(ctx, bmax, 3 * (size_t)nbn);
  bmin_z = bmax + nbn;
  bmax_z = bmin_z + nbn;
  for (int b = 0; b < nbn; b++) bmax[b] = -DBL_MAX, bmin_z[b] = DBL_MAX, bmax_z[b] = -DBL_MAX;
  for (int v = 0; v < N; v++) {
    if (x[3 * v] < xmin) xmin = x[3 * v];
    int b = nb[v];
    if (b >= 0 && b < nbn) {
      if (x[3 * v] > bmax[b]) bmax[b] = x[3 * v];
      if (x[3 * v + 2] < bmin_z[b]) bmin_z[b] = x[3 * v + 2];
      if (x[3 * v + 2] > bmax_z[b]) bmax_z[b] = x[3 * v + 2];
    }
  }
  double xmax = -DBL_MAX;
  for (int v = 0; v < N; v++) xmax = fmax(xmax, x[3 * v]);
  d->length = L.hallux >= 0 ? bmax[L.hallux] - xmin : xmax - xmin;
  d->talar_dome = L.talus >= 0 ? bmax_z[L.talus] : NAN;
  d->navicular_height = L.navicular >= 0 ? bmin_z[L.navicular] : NAN;
  d->pad_heel = L.heel >= 0 ? bmin_z[L.heel] - g : NAN;
  /* Metatarsal heads: the distal 15 mm of each metatarsal. */
  double h0 = DBL_MAX, h1 = -DBL_MAX;
  for (int i = 0; i < 5; i++) {
    const int mt = L.metatarsal[i];
    d->pad_mth[i] = NAN;
    if (mt < 0) continue;
    double zmin = DBL_MAX;
    for (int v = 0; v < N; v++)
      if (nb[v] == mt && x[3 * v] >= bmax[mt] - 15.0 && x[3 * v + 2] < zmin) zmin = x[3 * v + 2];
    d->pad_mth[i] = zmin - g;
    if (bmax[mt] - 15.0 < h0) h0 = bmax[mt] - 15.0;
    if (bmax[mt] > h1) h1 = bmax[mt];
  }
  double y0 = DBL_MAX, y1 = -DBL_MAX, w0 = DBL_MAX, w1 = -DBL_MAX;
  for (int v = 0; v < N; v++) {
    double px = x[3 * v], py = x[3 * v + 1];
    if (px >= h0 && px <= h1) y0 = fmin(y0, py), y1 = fmax(y1, py);
    if (px <= xmin + 30.0) w0 = fmin(w0, py), w1 = fmax(w1, py);
  }
  d->forefoot_width = h1 > h0 && y1 > y0 ? y1 - y0 : NAN;
  d->heel_width = w1 - w0;
cleanup:
  free(bmax);
  return err;
}

/* ------------------------------------------------------------------------------------------ */

/* The tissue a ligament's law takes. */
static ff_foot_material law_material(ff_foot_law law) {
  return law == FF_LAW_PLANTAR_FASCIA ? FF_FOOT_MAT_PLANTAR_FASCIA : FF_FOOT_MAT_LIGAMENT;
}

static const char *material_name(const ff_foot *f, int k) {
  return f->material[k].name ? f->material[k].name : ff_foot_material_key[k];
}

/* The tissue-set entry of each tissue the model uses into entry[] (-1: a rod law no ligament
 * takes), checked before anything is meshed: the entry exists, with a solid law for the mesh's
 * tissues and a rod law for the ligaments'. */
static int find_materials(const ff_foot *f, const ff_tissues *t, int entry[FF_FOOT_NMAT], ff_ctx *ctx) {
  static const char *const need_for[FF_FOOT_NMAT] = {"the bone elements", "the cartilage elements", "the fat pad",
                                                     "the ligaments of law 'ligament'",
                                                     "the ligaments of law 'plantar_fascia'"};
  int err = FF_OK;
  const char *tp = t->path ? t->path : "the tissue set", *fp = f->path ? f->path : "the model file";
  for (int k = 0; k < FF_FOOT_NMAT; k++) {
    int solid = k <= FF_FOOT_MAT_FAT_PAD, used = solid;
    for (int i = 0; i < f->nlig && !used; i++) used = law_material(f->lig[i].law) == (ff_foot_material)k;
    entry[k] = -1;
    if (!used) continue;
    const char *name = material_name(f, k);
    const ff_foot_name *given = &f->material[k];
    int e = ff_tissues_find(t, name);
    if (e < 0 && given->line > 0)
      FF_RAISE(ctx, FF_ERR_INPUT, "%s: no material '%s' (needed for %s, named at %s:%d:%d)", tp, name, need_for[k], fp,
               given->line, given->col);
    FF_CHECK(ctx, e >= 0, FF_ERR_INPUT, "%s: no material '%s' (needed for %s; %s may name another: 'materials: {%s: ...}')",
             tp, name, need_for[k], fp, ff_foot_material_key[k]);
    FF_CHECK(ctx, solid ? ff_solid_find(t->item[e].law) != NULL : ff_rod_find(t->item[e].law) != NULL, FF_ERR_INPUT,
             "%s: material '%s' (for %s) needs a %s law, not '%s'", t->item[e].where ? t->item[e].where : tp, name,
             need_for[k], solid ? "solid" : "rod", t->item[e].law);
    entry[k] = e;
  }
cleanup:
  return err;
}

/* The model's materials, one per tissue-set entry used: the bone's, the cartilage's and the fat
 * pad's first, then the rod laws' in the order the ligaments take them; mat_of[k] is tissue k's
 * (-1 if unused). */
static int make_materials(const ff_foot *f, const ff_tissues *t, const int entry[FF_FOOT_NMAT], ff_model *m,
                          int mat_of[FF_FOOT_NMAT], ff_ctx *ctx) {
  int err = FF_OK, order[FF_FOOT_NMAT], n = 0;
  for (int k = 0; k <= FF_FOOT_MAT_FAT_PAD; k++) order[n++] = k;
  for (int i = 0; i < f->nlig; i++) {
    int k = law_material(f->lig[i].law), seen = 0;
    for (int j = 0; j < n; j++) seen |= order[j] == k;
    if (!seen) order[n++] = k;
  }
  FF_CALLOC(ctx, m->mat, FF_FOOT_NMAT);
  for (int k = 0; k < FF_FOOT_NMAT; k++) mat_of[k] = -1;
  for (int j = 0; j < n; j++) {
    const int k = order[j];
    const ff_tissue *ti = &t->item[entry[k]];
    for (int i = 0; i < m->nmat && mat_of[k] < 0; i++)
      if (!strcmp(m->mat[i].name, ti->name)) mat_of[k] = i; /* two tissues taking one entry share it */
    if (mat_of[k] >= 0) continue;
    FF_TRY(ff_tissue_material(ti, &m->mat[m->nmat], ctx));
    FF_TRY(ff_strdup(ti->name, &m->mat[m->nmat].name, ctx));
    mat_of[k] = m->nmat++;
  }
cleanup:
  return err;
}

/* The trochlea's share of the standing load, node by node: the tibial plafond pressing on the
 * dome with a uniform pressure over its horizontal projection (ff_model_projected_weights with
 * the load straight down). Equal loads per node would weight the dome's smoothed flanks, where
 * surface nodes crowd in plan view, above its top. */

/* The standing step: one static NLGEOM step in which
 *  - every dof of the plantar skin is fixed (the ground, no sliding);
 *  - the talar trochlea (REG_AJL) is held in x and y: the tibia and fibula hold the talus in the
 *    ankle mortise, and the leg above holds the ankle over the foot, so the dome can neither slide
 *    nor tilt under the tibia; z stays free, so the whole body weight W goes through the foot to
 *    the ground (the trochlea's reactions are horizontal only). Without this hold the skeleton,
 *    loaded 80 mm above the ground, rolls sideways on the fat pad (its softest mode, tools/diag_stand);
 *  - W acts in -z on the trochlea nodes by tributary projected area (trochlea_weights). */
static int stand_step(ff_model *m, double W, const ff_set *skin, const ff_set *ajl, ff_ctx *ctx) {
  int err = FF_OK;
  double *w = NULL, sum = 0;
  FF_CALLOC(ctx, w, ajl->n);
  FF_TRY(ff_model_projected_weights(m, ajl, (const double[3]){0, 0, -1}, w, &sum, ctx));
  if (!(sum > 0)) /* no whole face on the region (a very coarse mesh): equal shares */
    for (int k = 0; k < ajl->n; k++) w[k] = 1, sum = ajl->n;
  FF_CALLOC(ctx, m->step, 1);
  ff_step *s = &m->step[0];
  m->nstep = 1;
  FF_TRY(ff_strdup("stand", &s->name, ctx));
  s->nlgeom = 1;
  /* Small first increments: the fat pad's tangent at rest (a b = 0.06 MPa) is 5-30 times softer
   * than at standing strains, so a large first step overshoots far into the exponential. */
  s->dt0 = 0.005;
  s->period = 1.0;
  s->dtmin = 1e-5;
  s->dtmax = 0.1;
  s->max_inc = 200;
  s->max_iter = 25;
  FF_CALLOC(ctx, s->bc, 3 * (size_t)skin->n + 2 * (size_t)ajl->n);
  for (int k = 0; k < skin->n; k++)
    for (int d = 0; d < 3; d++) s->bc[s->nbc++] = (ff_dof_value){skin->item[k], d, 0.0};
  for (int k = 0; k < ajl->n; k++)
    for (int d = 0; d < 2; d++) s->bc[s->nbc++] = (ff_dof_value){ajl->item[k], d, 0.0};
  FF_CALLOC(ctx, s->load, ajl->n);
  for (int k = 0; k < ajl->n; k++)
    if (w[k] > 0) s->load[s->nload++] = (ff_dof_value){ajl->item[k], 2, -W * w[k] / sum};
cleanup:
  free(w);
  return err;
}

/* ------------------------------------------------------------------------------------------ */
/* The build, stage by stage (docs/pipeline.md, "What the build does")                        */

/* What the stages of ff_foot_build share: the inputs, the placed bones and scratch sized once. */
typedef struct build {
  const ff_foot *f;
  const ff_tissues *t;
  const ff_foot_build_opts *o;
  ff_foot_mesh *fm;
  ff_ctx *ctx;
  int entry[FF_FOOT_NMAT];  /* the tissue-set entry of each tissue (find_materials) */
  int mat_of[FF_FOOT_NMAT]; /* the model material of each tissue (make_materials) */
  ff_surface *surf;         /* the placed bone surfaces, one per bone */
  surf_nodes S;             /* the surface nodes of each bone */
  end_scratch w;            /* the candidates of a ligament end or region part */
  int *part;                /* the nodes of one region part: as many as a bone has surface nodes */
  int *buf;                 /* the items of a set: max(nhex + nrod + 1, nnode) */
  double t0, t1;            /* wall clock at the start and at the end of the last timed stage */
} build;

static void build_free(build *B) {
  if (B->surf)
    for (int b = 0; b < B->f->nbone; b++) ff_surface_free(&B->surf[b]);
  free(B->surf);
  free(B->S.so);
  free(B->S.sn);
  free(B->w.cnt);
  free(B->w.rem);
  free(B->w.c);
  free(B->w.order);
  free(B->w.mind);
  free(B->part);
  free(B->buf);
}

/* Bones: the materials they will take found first, then each imported, positioned and checked. */
static int stage_bones(build *B) {
  int err = FF_OK, ntri = 0;
  const ff_foot *f = B->f;
  ff_foot_mesh *fm = B->fm;
  FF_TRY(find_materials(f, B->t, B->entry, B->ctx));
  FF_CALLOC(B->ctx, B->surf, f->nbone);
  FF_CALLOC(B->ctx, fm->bone_xform, 12 * (size_t)f->nbone);
  FF_TRY(ff_foot_place_bones(f, B->o, B->surf, fm->bone_xform, B->ctx));
  for (int b = 0; b < f->nbone; b++) ntri += B->surf[b].ntri;
  B->t1 = ff_wtime();
  fm->time_import = B->t1 - B->t0;
  say(B->o, "bones read: %d surfaces, %d triangles, checked closed, outward and apart (%.2f s)%s", f->nbone, ntri,
      fm->time_import, B->o->incline_deg != 0.0 || B->o->toe_turn_deg != 0.0 ? " and positioned" : "");
cleanup:
  return err;
}

/* The share of a bone's volume the mesh may lose before the build warns (issue 10: bones lost
 * 5-6 % at h = 2 and up to 32 % at h = 4 unnoticed). */
#define VOLUME_LOSS_WARN 0.03

/* Arthrodesis: the cartilage of each fused articulation becomes bone of its first bone (its
 * elements join that bone's set and take the bone material; the joint's nodes stay). */
static int fuse_joints(build *B) {
  int err = FF_OK;
  const ff_surgery *sg = B->o->surgery;
  ff_foot_mesh *fm = B->fm;
  ff_hexmesh *hm = &fm->hm;
  for (int k = 0; k < sg->nop; k++) {
    const ff_surgery_op *op = &sg->op[k];
    if (op->kind != FF_SURGERY_FUSE) continue;
    int n = 0;
    for (int e = 0; e < hm->nhex; e++)
      if (hm->tissue[e] == FF_TISSUE_CARTILAGE && hm->owner[e] == op->art) {
        hm->tissue[e] = FF_TISSUE_BONE, hm->owner[e] = op->bone;
        n++;
      }
    FF_CHECK(B->ctx, n > 0, FF_ERR_INPUT, "%s: fuse: the joint %s - %s has no cartilage element at h = %g mm to fuse",
             op->origin, op->name, op->name2, hm->h);
    hm->stats.nhex_tissue[FF_TISSUE_CARTILAGE] -= n;
    hm->stats.nhex_tissue[FF_TISSUE_BONE] += n;
    fm->surgery_count[k] = n;
    say(B->o, "surgery: joint %s - %s fused: %d cartilage hex8 meshed as bone of %s", op->name, op->name2, n, op->name);
  }
cleanup:
  return err;
}

/* Mesh: the bones voxelised with their cartilage and fat pad, and smoothed (ff_hexmesh_build). */
static int stage_mesh(build *B) {
  int err = FF_OK;
  const ff_foot *f = B->f;
  ff_foot_mesh *fm = B->fm;
  ff_fatpad_part *fat = NULL;
  ff_mesh_cut *cut = NULL;
  ff_surface *removed = NULL;
  int nremoved = 0;
  const char **art_where = NULL;
  char *where_text = NULL;
  const char **names = NULL;
  int *pieces = NULL;
  FF_CALLOC(B->ctx, names, f->nbone);
  for (int b = 0; b < f->nbone; b++) names[b] = f->bone[b].name;
  FF_CALLOC(B->ctx, fat, f->fat.ncover);
  for (int k = 0; k < f->fat.ncover; k++) {
    fat[k].bone = f->fat.cover[k].bone;
    /* plantar: the whole bone's underside; plantar_head: its distal quarter; plantar_layer: a
     * layer under the whole bone (docs/mesher.md 3.4) */
    fat[k].from = f->fat.cover[k].aspect == FF_ASPECT_PLANTAR_HEAD ? 0.75 : 0.0;
    fat[k].to = 1.0;
    fat[k].kind = f->fat.cover[k].aspect == FF_ASPECT_PLANTAR_LAYER ? FF_FATPAD_LAYER : FF_FATPAD_FILL;
    fat[k].thickness = f->fat.cover[k].thickness;
  }
  ff_mesh_opts mo = B->o->mesh;
  mo.z_ground = f->fat.ground_z;
  mo.fatpad_margin = f->fat.side_margin;
  if (f->fat.has_x_range) mo.fatpad_xrange[0] = f->fat.x_range[0], mo.fatpad_xrange[1] = f->fat.x_range[1];
  FF_CALLOC(B->ctx, art_where, f->nart + 1);
  FF_CALLOC(B->ctx, where_text, 64 * ((size_t)f->nart + 1) + strlen(f->path ? f->path : "") * ((size_t)f->nart + 1));
  {
    char *w = where_text;
    for (int a = 0; a < f->nart; a++) {
      int k = sprintf(w, "%s:%d", f->path ? f->path : "the model file", f->art_line ? f->art_line[a] : 0);
      art_where[a] = w;
      w += k + 1;
    }
  }
  ff_mesh_input in = {.nbone = f->nbone, .bone = B->surf, .bone_name = names, .nart = f->nart, .art = f->art,
                      .art_where = f->art_line ? (const char *const *)art_where : NULL, .art_max_gap = f->art_max_gap,
                      .art_slack = f->art_slack, .nfat = f->fat.ncover, .fat = fat};
  FF_CALLOC(B->ctx, pieces, f->nbone + 1);
  for (int b = 0; b < f->nbone; b++) pieces[b] = 1 + f->bone[b].nmore;
  in.bone_pieces = pieces;
  const ff_surgery *sg = B->o->surgery;
  if (sg && sg->ncut) {
    /* the planes and the parts they take are the model file's: turned with the whole foot, as the
     * bones were (the toes' own turns do not move them) */
    int nrem = 0;
    for (int q = 0; q < sg->ncut; q++) nrem += sg->cut[q].nremoved;
    FF_CALLOC(B->ctx, cut, sg->ncut);
    FF_CALLOC(B->ctx, removed, nrem + 1);
    double r[12];
    const ff_foot_axis *pv = ff_foot_pivot(f, B->o->pivot);
    if (B->o->incline_deg != 0.0) ff_foot_rotation(pv->point, pv->axis, B->o->incline_deg, r);
    else xf_identity(r);
    for (int q = 0; q < sg->ncut; q++) {
      const double *c = sg->cut[q].plane;
      double *n = cut[q].plane;
      for (int i = 0; i < 3; i++) n[i] = r[4 * i] * c[0] + r[4 * i + 1] * c[1] + r[4 * i + 2] * c[2];
      n[3] = c[3] + n[0] * r[3] + n[1] * r[7] + n[2] * r[11];
      cut[q].removed = removed + nremoved;
      cut[q].nremoved = sg->cut[q].nremoved;
      for (int k = 0; k < sg->cut[q].nremoved; k++) {
        FF_TRY(ff_surface_copy(&sg->cut[q].removed[k], &removed[nremoved], B->ctx));
        nremoved++;
        ff_surface_transform(&removed[nremoved - 1], 1.0, r);
      }
    }
    mo.ncut = sg->ncut;
    mo.cut = cut;
  }
  FF_TRY(ff_hexmesh_build(&in, &mo, &fm->hm, B->ctx));
  fm->nbone = f->nbone;
  if (sg) {
    fm->nsurgery = sg->nop;
    FF_CALLOC(B->ctx, fm->surgery_count, sg->nop + 1);
    FF_TRY(fuse_joints(B));
  }
  const ff_hexmesh_stats *q = &fm->hm.stats;
  fm->time_mesh = ff_wtime() - B->t1;
  say(B->o, "voxelised: h = %g mm, %d bone hex8 (%.2f s)", fm->hm.h, q->nhex_tissue[FF_TISSUE_BONE], q->time_voxelise);
  say(B->o, "cartilage: %d hex8 in %d layers (%.2f s)", q->nhex_tissue[FF_TISSUE_CARTILAGE], f->nart,
      q->time_cartilage);
  say(B->o, "fat pad: %d hex8 (%.2f s)", q->nhex_tissue[FF_TISSUE_FAT_PAD], q->time_fatpad);
  say(B->o, "smoothing: %d moves (%d undone), %d bone nodes projected; min scaled Jacobian %.3f, %d inverted (%.2f s)",
      q->smooth_moved, q->smooth_rejected, q->project_moved, q->min_scaled_jacobian, q->nsj_negative, q->time_smooth);
  /* Bones the voxels shrink: one warning naming them, with the h that keeps the worst within
   * VOLUME_LOSS_WARN (on the default bones the loss grows about as h^2: 13 % at h = 4 mm, under
   * 3 % at h = 2). */
  {
    char list[1024] = "";
    double worst = 0;
    int nlost = 0;
    for (int b = 0; b < f->nbone; b++) {
      double vs = q->bone_volume_surface[b], vm = q->bone_volume_mesh[b];
      if (!(vs > 0)) continue;
      double loss = (vs - vm) / vs;
      if (!(loss > VOLUME_LOSS_WARN)) continue;
      size_t len = strlen(list);
      if (len + 64 < sizeof(list)) snprintf(list + len, sizeof(list) - len, "%s%s %.1f %%", nlost ? ", " : "", f->bone[b].name, 100 * loss);
      nlost++;
      worst = fmax(worst, loss);
    }
    if (nlost)
      ff_log(B->ctx, FF_LOG_WARN, "%s: at h = %g mm %d bone%s lose%s more than %.0f %% of %s volume (%s); h <= %.2g keeps "
                                  "every bone within %.0f %%",
             f->path, fm->hm.h, nlost, nlost > 1 ? "s" : "", nlost > 1 ? "" : "s", 100 * VOLUME_LOSS_WARN,
             nlost > 1 ? "their" : "its", list, fm->hm.h * sqrt(VOLUME_LOSS_WARN / worst), 100 * VOLUME_LOSS_WARN);
  }
  B->t1 = ff_wtime();
cleanup:
  free(names);
  free(fat);
  free(cut);
  free(art_where);
  free(pieces);
  free(where_text);
  for (int k = 0; k < nremoved; k++) ff_surface_free(&removed[k]);
  free(removed);
  return err;
}

/* Model: nodes and hexes from the mesh, each hex with its tissue's material. */
static int stage_model(build *B) {
  int err = FF_OK;
  ff_model *m = &B->fm->model;
  FF_TRY(ff_hexmesh_to_model(&B->fm->hm, m, B->ctx));
  FF_TRY(ff_strdup(B->f->path, &m->source, B->ctx));
  FF_TRY(ff_strdup("footfe foot model", &m->heading, B->ctx));
  FF_TRY(make_materials(B->f, B->t, B->entry, m, B->mat_of, B->ctx));
  for (int e = 0; e < m->nhex; e++) m->hex_mat[e] = B->mat_of[B->fm->hm.tissue[e]]; /* FF_TISSUE_* = FF_FOOT_MAT_* */
cleanup:
  return err;
}

/* Element sets: BONE_<bone>, the three tissues', CART_<a>_<b> per articulation. */
static int stage_element_sets(build *B) {
  static const char *const tname[FF_NTISSUE] = {"BONE", "CARTILAGE", "FAT_PAD"};
  int err = FF_OK;
  const ff_foot *f = B->f;
  const ff_hexmesh *hm = &B->fm->hm;
  ff_model *m = &B->fm->model;
  int nmax = m->nhex + ff_foot_nrods(f) + 1, *buf;
  FF_CALLOC(B->ctx, B->buf, nmax > m->nnode ? nmax : m->nnode);
  buf = B->buf;
  for (int b = 0; b < f->nbone; b++) {
    int n = 0;
    for (int e = 0; e < m->nhex; e++)
      if (hm->tissue[e] == FF_TISSUE_BONE && hm->owner[e] == b) buf[n++] = e;
    FF_TRY(add_set(&m->elset, &m->nelset, n, buf, B->ctx, "BONE_%s", f->bone[b].name));
  }
  for (int k = 0; k < FF_NTISSUE; k++) {
    int n = 0;
    for (int e = 0; e < m->nhex; e++)
      if (hm->tissue[e] == k) buf[n++] = e;
    FF_TRY(add_set(&m->elset, &m->nelset, n, buf, B->ctx, "%s", tname[k]));
  }
  for (int a = 0; a < f->nart; a++) {
    int n = 0;
    for (int e = 0; e < m->nhex; e++)
      if (hm->tissue[e] == FF_TISSUE_CARTILAGE && hm->owner[e] == a) buf[n++] = e;
    FF_TRY(add_set(&m->elset, &m->nelset, n, buf, B->ctx, "CART_%s_%s", f->bone[f->art[2 * a]].name,
                   f->bone[f->art[2 * a + 1]].name));
  }
cleanup:
  return err;
}

/* Surface nodes of each bone (CSR), the scratch of the searches among them, the node labels. */
static int stage_surface_nodes(build *B) {
  int err = FF_OK, maxparts = 1, *fill = NULL;
  const ff_foot *f = B->f;
  const int nb = f->nbone, N = B->fm->model.nnode, *node_bone = B->fm->hm.node_bone;
  const unsigned *flags = B->fm->hm.node_flags;
  ff_foot_mesh *fm = B->fm;
  surf_nodes *S = &B->S;
  FF_CALLOC(B->ctx, S->so, nb + 1);
  for (int v = 0; v < N; v++)
    if (node_bone[v] >= 0 && (flags[v] & FF_NODE_BONE_SURFACE)) S->so[node_bone[v] + 1]++;
  for (int b = 0; b < nb; b++) S->so[b + 1] += S->so[b];
  FF_CALLOC(B->ctx, S->sn, S->so[nb]);
  FF_CALLOC(B->ctx, fill, nb);
  for (int b = 0; b < nb; b++) fill[b] = S->so[b];
  for (int v = 0; v < N; v++)
    if (node_bone[v] >= 0 && (flags[v] & FF_NODE_BONE_SURFACE)) S->sn[fill[node_bone[v]]++] = v;
  for (int i = 0; i < f->nlig; i++) {
    if (f->lig[i].from.npart > maxparts) maxparts = f->lig[i].from.npart;
    if (f->lig[i].to.npart > maxparts) maxparts = f->lig[i].to.npart;
  }
  FF_CALLOC(B->ctx, B->w.cnt, maxparts);
  FF_CALLOC(B->ctx, B->w.rem, maxparts);
  FF_CALLOC(B->ctx, B->w.c, S->so[nb] + 1);
  FF_CALLOC(B->ctx, B->w.mind, S->so[nb] + 1);
  FF_CALLOC(B->ctx, B->w.order, S->so[nb] + 1);
  FF_CALLOC(B->ctx, B->part, S->so[nb] + 1);
  FF_CALLOC(B->ctx, fm->node_label, N);
  FF_CALLOC(B->ctx, fm->node_region, N);
  FF_CALLOC(B->ctx, fm->node_aspect, N);
  for (int v = 0; v < N; v++) fm->node_region[v] = -1, fm->node_aspect[v] = -1;
cleanup:
  free(fill);
  return err;
}

/* One bundle's rods: its n ends at each side, paired, and its set LIG_<name>; ends holds 2 n,
 * used n. */
static int bundle_rods(build *B, int i, int *ends, int *used) {
  int err = FF_OK;
  const ff_foot *f = B->f;
  const ff_foot_ligament *L = &f->lig[i];
  ff_foot_mesh *fm = B->fm;
  ff_model *m = &fm->model;
  const int n = L->rods;
  int *o_end = ends, *i_end = ends + n;
  char what[200];
  snprintf(what, sizeof(what), "ligament '%s' (from)", L->name);
  FF_TRY(ligament_end(fm, &B->S, f, fm->bone_xform, &L->from, n, what, o_end, &B->w, B->ctx));
  snprintf(what, sizeof(what), "ligament '%s' (to)", L->name);
  FF_TRY(ligament_end(fm, &B->S, f, fm->bone_xform, &L->to, n, what, i_end, &B->w, B->ctx));
  /* Pair by relative position about each end's centroid, greedily in origin order: the rods of
   * a bundle then run side by side instead of crossing. */
  double co[3] = {0, 0, 0}, ci[3] = {0, 0, 0};
  for (int k = 0; k < n; k++)
    for (int j = 0; j < 3; j++) co[j] += m->x[3 * o_end[k] + j] / n, ci[j] += m->x[3 * i_end[k] + j] / n;
  for (int k = 0; k < n; k++) used[k] = 0;
  /* a partial release: the rods the surgery lists (1-based, in origin order) are not made */
  const ff_surgery_op *cut_rods = NULL;
  for (int q = 0; B->o->surgery && q < B->o->surgery->nop; q++) {
    const ff_surgery_op *op = &B->o->surgery->op[q];
    if (op->kind == FF_SURGERY_REMOVE_LIGAMENT && op->nrods > 0 && op->bundle == i) cut_rods = op;
  }
  int first = m->nrod;
  for (int k = 0; k < n; k++) {
    int best = -1;
    double bd = DBL_MAX;
    for (int j = 0; j < n; j++) {
      if (used[j]) continue;
      double d = 0;
      for (int a = 0; a < 3; a++) {
        double r = (m->x[3 * o_end[k] + a] - co[a]) - (m->x[3 * i_end[j] + a] - ci[a]);
        d += r * r;
      }
      if (d < bd) bd = d, best = j;
    }
    used[best] = 1;
    int released = 0;
    for (int j = 0; cut_rods && j < cut_rods->nrods; j++) released |= cut_rods->rods[j] == k + 1;
    if (released) {
      fm->surgery_count[cut_rods - B->o->surgery->op]++;
      continue;
    }
    int r = m->nrod++;
    m->rod[2 * r] = o_end[k];
    m->rod[2 * r + 1] = i_end[best];
    FF_CHECK(B->ctx, o_end[k] != i_end[best] && dist3(m->x + 3 * o_end[k], m->x + 3 * i_end[best]) > 1e-6,
             FF_ERR_INPUT, "%s: ligament '%s': a rod of zero length (its two ends share a node)", f->path, L->name);
    m->rod_id[r] = m->nhex + r + 1;
    m->rod_mat[r] = B->mat_of[law_material(L->law)];
    m->rod_area[r] = 1.0; /* nominal: the laws are bundle force-elongation curves (no area) */
    m->rod_share[r] = 1.0 / n;
    fm->rod_bundle[r] = i;
    fm->node_label[o_end[k]] |= FF_LABEL_LIGAMENT;
    fm->node_label[i_end[best]] |= FF_LABEL_LIGAMENT;
  }
  int k = 0;
  for (int r = first; r < m->nrod; r++) B->buf[k++] = m->nhex + r;
  FF_TRY(add_set(&m->elset, &m->nelset, k, B->buf, B->ctx, "LIG_%s", L->name));
cleanup:
  return err;
}

/* Rods: every ligament bundle's (bundle_rods), then the sets LIGAMENTS and FASCIA. */
static int stage_rods(build *B) {
  int err = FF_OK, maxrods = 1, *ends = NULL, *used = NULL;
  const ff_foot *f = B->f;
  ff_foot_mesh *fm = B->fm;
  ff_model *m = &fm->model;
  const int nrod = ff_foot_nrods(f);
  FF_CALLOC(B->ctx, m->rod, 2 * (size_t)nrod);
  FF_CALLOC(B->ctx, m->rod_id, nrod);
  FF_CALLOC(B->ctx, m->rod_mat, nrod);
  FF_CALLOC(B->ctx, m->rod_area, nrod);
  FF_CALLOC(B->ctx, m->rod_share, nrod);
  FF_CALLOC(B->ctx, fm->rod_bundle, nrod);
  for (int i = 0; i < f->nlig; i++)
    if (f->lig[i].rods > maxrods) maxrods = f->lig[i].rods;
  FF_CALLOC(B->ctx, ends, 2 * maxrods);
  FF_CALLOC(B->ctx, used, maxrods);
  for (int i = 0; i < f->nlig; i++) FF_TRY(bundle_rods(B, i, ends, used));
  int k = 0, kf = 0;
  for (int r = 0; r < m->nrod; r++) B->buf[k++] = m->nhex + r;
  FF_TRY(add_set(&m->elset, &m->nelset, k, B->buf, B->ctx, "LIGAMENTS"));
  for (int r = 0; r < m->nrod; r++)
    if (f->lig[fm->rod_bundle[r]].fascia) B->buf[kf++] = m->nhex + r;
  FF_TRY(add_set(&m->elset, &m->nelset, kf, B->buf, B->ctx, "FASCIA"));
  say(B->o, "rods: %d in %d ligament bundles%s", m->nrod, f->nlig,
      fm->nrod_fallback ? " (some ends took the nearest nodes beyond their radius)" : "");
cleanup:
  free(ends);
  free(used);
  return err;
}

/* Rod ends spread over patches (o->rod_patch_radius > 0): each end's bone-surface nodes within
 * the radius of its node, equal weights; an end off every bone keeps its node alone. A tendon or
 * ligament inserts over an area, and a rod's force on one node is a point load whose stress peak
 * grows without bound as h shrinks; over a patch of fixed size the traction is bounded (docs/
 * mesher.md, "Rod ends"). The patch nodes are labelled ligament nodes too (sites' attachment
 * flag). */
static int stage_rod_patches(build *B) {
  int err = FF_OK;
  ff_foot_mesh *fm = B->fm;
  ff_model *m = &fm->model;
  const double R = B->o->rod_patch_radius;
  if (!(R > 0) || m->nrod == 0) return FF_OK;
  const surf_nodes *S = &B->S;
  const int *node_bone = fm->hm.node_bone;
  long total = 0;
  for (int k = 0; k < 2 * m->nrod; k++) {
    const int v = m->rod[k], b = node_bone[v];
    int n = 1;
    if (b >= 0)
      for (int i = S->so[b]; i < S->so[b + 1]; i++) {
        const int a = S->sn[i];
        n += a != v && dist3(m->x + 3 * a, m->x + 3 * v) <= R;
      }
    total += n;
  }
  FF_CHECK(B->ctx, total < INT_MAX, FF_ERR_INPUT, "too many rod patch nodes");
  FF_CALLOC(B->ctx, m->rod_patch_start, 2 * (size_t)m->nrod + 1);
  FF_CALLOC(B->ctx, m->rod_patch_node, (size_t)total);
  FF_CALLOC(B->ctx, m->rod_patch_w, (size_t)total);
  int p = 0, nmax = 0;
  for (int k = 0; k < 2 * m->nrod; k++) {
    const int v = m->rod[k], b = node_bone[v], p0 = p;
    m->rod_patch_start[k] = p;
    m->rod_patch_node[p++] = v; /* the end's own node first */
    if (b >= 0)
      for (int i = S->so[b]; i < S->so[b + 1]; i++) {
        const int a = S->sn[i];
        if (a != v && dist3(m->x + 3 * a, m->x + 3 * v) <= R) m->rod_patch_node[p++] = a;
      }
    for (int i = p0; i < p; i++) {
      m->rod_patch_w[i] = 1.0 / (p - p0);
      fm->node_label[m->rod_patch_node[i]] |= FF_LABEL_LIGAMENT;
    }
    if (p - p0 > nmax) nmax = p - p0;
  }
  m->rod_patch_start[2 * m->nrod] = p;
  say(B->o, "rod ends: spread over the bone-surface nodes within %.2g mm (%.1f nodes each on average, at most %d)", R,
      (double)p / (2 * m->nrod), nmax);
cleanup:
  return err;
}

/* Whether element e (a hex, reference centroid c) or rod is selected by the scale op. */
static int scale_selects(const build *B, const ff_surgery_op *op, int e, const double *c) {
  const ff_hexmesh *hm = &B->fm->hm;
  switch (op->where) {
    case FF_WHERE_ALL: return 1;
    case FF_WHERE_BONE:
      if (hm->tissue[e] == FF_TISSUE_BONE) return hm->owner[e] == op->bone;
      return B->f->art[2 * hm->owner[e]] == op->bone || B->f->art[2 * hm->owner[e] + 1] == op->bone; /* cartilage */
    case FF_WHERE_BOX:
      for (int d = 0; d < 3; d++)
        if (c[d] < op->box[d] || c[d] > op->box[3 + d]) return 0;
      return 1;
    case FF_WHERE_BALL: {
      double r2 = 0;
      for (int d = 0; d < 3; d++) r2 += (c[d] - op->at[d]) * (c[d] - op->at[d]);
      return r2 <= op->radius * op->radius;
    }
    case FF_WHERE_BUNDLE: return 0; /* rods only */
  }
  return 0;
}

/* Stiffness scales: each a copy of its tissue's material, times the factor (solids: the energy;
 * rods: the force), on the elements or rods it selects, which also form SCALED_<k>. The
 * regions are in the model file's frame, the mesh's before any inclination. */
static int stage_scale(build *B) {
  int err = FF_OK;
  const ff_surgery *sg = B->o->surgery;
  ff_foot_mesh *fm = B->fm;
  ff_model *m = &fm->model;
  if (!sg) return FF_OK;
  for (int k = 0; k < sg->nop; k++) {
    const ff_surgery_op *op = &sg->op[k];
    if (op->kind != FF_SURGERY_SCALE) continue;
    const int t = op->tissue, rod = t >= FF_FOOT_MAT_LIGAMENT, old = B->mat_of[t];
    FF_CHECK(B->ctx, old >= 0, FF_ERR_INPUT, "%s: scale: the model has no %s", op->origin, ff_foot_material_key[t]);
    ff_material *mat = realloc(m->mat, ((size_t)m->nmat + 1) * sizeof(*mat));
    FF_CHECK(B->ctx, mat != NULL, FF_ERR_MEMORY, "out of memory (surgery)");
    m->mat = mat;
    mat = &m->mat[m->nmat];
    memset(mat, 0, sizeof(*mat));
    FF_TRY(ff_tissue_material(&B->t->item[B->entry[t]], mat, B->ctx));
    m->nmat++;
    char name[256];
    snprintf(name, sizeof(name), "%s_x%g_%d", B->t->item[B->entry[t]].name, op->factor, k + 1);
    FF_TRY(ff_strdup(name, &mat->name, B->ctx));
    if (rod) mat->rod_scale *= op->factor;
    else mat->solid_scale = op->factor;
    int n = 0;
    if (rod) {
      for (int r = 0; r < m->nrod; r++)
        if (m->rod_mat[r] == old && (op->where == FF_WHERE_ALL || fm->rod_bundle[r] == op->bundle))
          m->rod_mat[r] = m->nmat - 1, B->buf[n++] = m->nhex + r;
    } else {
      for (int e = 0; e < m->nhex; e++) {
        if (m->hex_mat[e] != old || (int)fm->hm.tissue[e] != t) continue;
        double c[3] = {0, 0, 0};
        for (int a = 0; a < 8; a++)
          for (int d = 0; d < 3; d++) c[d] += m->x[3 * m->hex[8 * e + a] + d] / 8;
        if (scale_selects(B, op, e, c)) m->hex_mat[e] = m->nmat - 1, B->buf[n++] = e;
      }
    }
    FF_CHECK(B->ctx, n > 0, FF_ERR_INPUT, "%s: scale: the region selects no %s element (h = %g mm)", op->origin,
             ff_foot_material_key[t], fm->hm.h);
    FF_TRY(add_set(&m->elset, &m->nelset, n, B->buf, B->ctx, "SCALED_%d_%s", k + 1, ff_foot_material_key[t]));
    fm->surgery_count[k] = n;
    say(B->o, "surgery: %s stiffness x %g on %d %s", ff_foot_material_key[t], op->factor, n, rod ? "rods" : "hex8");
  }
cleanup:
  return err;
}

/* PLANTAR_SKIN: the fat-pad nodes kept on the ground plane. */
static int stage_plantar_skin(build *B) {
  ff_foot_mesh *fm = B->fm;
  ff_model *m = &fm->model;
  int nskin = 0;
  for (int v = 0; v < m->nnode; v++)
    if (fm->hm.node_flags[v] & FF_NODE_GROUND) B->buf[nskin++] = v, fm->node_label[v] |= FF_LABEL_PLANTAR_SKIN;
  return add_set(&m->nset, &m->nnset, nskin, B->buf, B->ctx, "PLANTAR_SKIN");
}

/* Load regions: the surface nodes of each part's bone within radius of 'at' (the nearest node if
 * none lies within radius), REG_<name> for the union and REG_<name>_<k> per part. */
static int stage_load_regions(build *B) {
  int err = FF_OK;
  const ff_foot *f = B->f;
  ff_foot_mesh *fm = B->fm;
  ff_model *m = &fm->model;
  int *buf = B->buf, *part = B->part;
  cand *c = B->w.c;
  for (int g = 0; g < f->nregion; g++) {
    const ff_foot_region *R = &f->region[g];
    int n = 0;
    for (int k = 0; k < R->npart; k++) {
      const ff_foot_part *pt = &R->part[k];
      double p[3];
      ff_foot_xform_point(fm->bone_xform + 12 * pt->bone, pt->at, p);
      int nc, fb;
      char what[200];
      snprintf(what, sizeof(what), "region '%s'", R->name);
      FF_TRY(region_nodes(fm, &B->S, f, pt, p, 1, c, &nc, &fb, what, B->ctx));
      for (int j = 0; j < nc; j++) {
        part[j] = c[j].node;
        int dup = 0;
        for (int l = 0; l < n && !dup; l++) dup = buf[l] == c[j].node;
        if (!dup) buf[n++] = c[j].node;
        if (fm->node_region[c[j].node] < 0) fm->node_region[c[j].node] = g;
        fm->node_label[c[j].node] |= FF_LABEL_LOAD_REGION;
      }
      if (R->npart > 1) FF_TRY(add_set(&m->nset, &m->nnset, nc, part, B->ctx, "REG_%s_%d", R->name, k + 1));
    }
    FF_TRY(add_set(&m->nset, &m->nnset, n, buf, B->ctx, "REG_%s", R->name));
  }
cleanup:
  return err;
}

/* Plantar footprint regions PLANTAR_<box>: the plantar skin nodes whose (x, y) lie in the box. */
static int stage_plantar_regions(build *B) {
  int err = FF_OK;
  const ff_foot *f = B->f;
  ff_foot_mesh *fm = B->fm;
  ff_model *m = &fm->model;
  for (int p = 0; p < f->nplantar; p++) {
    const ff_foot_box *box = &f->plantar[p];
    int n = 0;
    for (int v = 0; v < m->nnode; v++) {
      if (!(fm->hm.node_flags[v] & FF_NODE_GROUND)) continue;
      double px = m->x[3 * v], py = m->x[3 * v + 1];
      if (px >= box->x[0] && px <= box->x[1] && py >= box->y[0] && py <= box->y[1])
        B->buf[n++] = v, fm->node_label[v] |= FF_LABEL_PLANTAR_REGION;
    }
    FF_TRY(add_set(&m->nset, &m->nnset, n, B->buf, B->ctx, "PLANTAR_%s", box->name));
  }
cleanup:
  return err;
}

/* Bone aspects: each bone-surface node's (bone_frames), and ASPECT_<bone>_<aspect>. */
static int stage_aspects(build *B) {
  /* k = 0 long axis (anterior +), 1 medial (+), 2 dorsal (+) */
  static const int pos_a[3] = {FF_BONE_ASPECT_ANTERIOR, FF_BONE_ASPECT_MEDIAL, FF_BONE_ASPECT_DORSAL};
  static const int neg_a[3] = {FF_BONE_ASPECT_POSTERIOR, FF_BONE_ASPECT_LATERAL, FF_BONE_ASPECT_PLANTAR};
  int err = FF_OK;
  const ff_foot *f = B->f;
  const int nb = f->nbone;
  const surf_nodes *S = &B->S;
  ff_foot_mesh *fm = B->fm;
  ff_model *m = &fm->model;
  double *cen = NULL, *E = NULL, *sd = NULL;
  FF_CALLOC(B->ctx, cen, 3 * (size_t)nb);
  FF_CALLOC(B->ctx, E, 9 * (size_t)nb);
  FF_CALLOC(B->ctx, sd, 3 * (size_t)nb);
  bone_frames(fm, nb, cen, E, sd);
  for (int b = 0; b < nb; b++) {
    for (int i = S->so[b]; i < S->so[b + 1]; i++) {
      int v = S->sn[i], best = 0;
      double bq = 0, qk[3];
      for (int k = 0; k < 3; k++) {
        double d = 0;
        for (int j = 0; j < 3; j++) d += (m->x[3 * v + j] - cen[3 * b + j]) * E[9 * b + 3 * k + j];
        qk[k] = d / sd[3 * b + k];
        if (fabs(qk[k]) > bq) bq = fabs(qk[k]), best = k;
      }
      fm->node_aspect[v] = qk[best] >= 0 ? pos_a[best] : neg_a[best];
    }
    for (int a = 0; a < FF_NBONE_ASPECT; a++) {
      int n = 0;
      for (int i = S->so[b]; i < S->so[b + 1]; i++)
        if (fm->node_aspect[S->sn[i]] == a) B->buf[n++] = S->sn[i];
      FF_TRY(add_set(&m->nset, &m->nnset, n, B->buf, B->ctx, "ASPECT_%s_%s", f->bone[b].name, ff_bone_aspect_name[a]));
    }
  }
cleanup:
  free(cen);
  free(E);
  free(sd);
  return err;
}

/* The standing step, if asked: on the talar trochlea (the region AJL, an anatomical landmark the
 * load needs by name) and the plantar skin (docs/pipeline.md, "Standing step"). */
static int stage_standing(build *B) {
  int err = FF_OK;
  ff_model *m = &B->fm->model;
  if (!(B->o->stand_load > 0)) return FF_OK;
  int ajl = ff_model_find_nset(m, "REG_AJL"), skin = ff_model_find_nset(m, "PLANTAR_SKIN");
  FF_CHECK(B->ctx, ajl >= 0, FF_ERR_INPUT, "%s: standing needs the region 'AJL' (talar trochlea)", B->f->path);
  FF_CHECK(B->ctx, skin >= 0 && m->nset[skin].n > 0, FF_ERR_INPUT,
           "%s: standing needs a fat pad on the ground (no plantar skin nodes)", B->f->path);
  FF_TRY(stand_step(m, B->o->stand_load, &m->nset[skin], &m->nset[ajl], B->ctx));
cleanup:
  return err;
}

int ff_foot_build(const ff_foot *f, const ff_tissues *t, const ff_foot_build_opts *o, ff_foot_mesh *fm,
                  ff_ctx *ctx) {
  int err = FF_OK;
  build B = {.f = f, .t = t, .o = o, .fm = fm, .ctx = ctx, .t0 = ff_wtime()};
  ff_foot_mesh_init(fm);
  FF_TRY(stage_bones(&B));
  FF_TRY(stage_mesh(&B));
  FF_TRY(stage_model(&B));
  FF_TRY(stage_element_sets(&B));
  FF_TRY(stage_surface_nodes(&B));
  FF_TRY(stage_rods(&B));
  FF_TRY(stage_rod_patches(&B));
  FF_TRY(stage_scale(&B));
  FF_TRY(stage_plantar_skin(&B));
  FF_TRY(stage_load_regions(&B));
  FF_TRY(stage_plantar_regions(&B));
  FF_TRY(stage_aspects(&B));
  FF_TRY(stage_standing(&B));
  FF_TRY(measure(f, fm, ctx));
  fm->time_label = ff_wtime() - B.t1;
  fm->time_total = ff_wtime() - B.t0;
  say(o, "labelled: %d element sets, %d node sets (%.2f s)", fm->model.nelset, fm->model.nnset, fm->time_label);
cleanup:
  build_free(&B);
  if (err) ff_foot_mesh_free(fm);
  return err;
}
