/* Sites of elevated stress of a result (footfe/sites.h, docs/sites.md "Rules"): each bone split
 * into six aspects around its centroid in its principal frame (the rule of the mesher's node
 * aspects, docs/pipeline.md, applied to element centroids), the peak von Mises per (bone, aspect)
 * as the largest element value and as a robust figure -- the largest lower median over balls of
 * the bone's elements, which a single bad element cannot set -- with where it is, the nearest
 * landmark, the third of the bone and whether a load or rod is attached there. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/foot.h"
#include "footfe/mesh.h"
#include "footfe/sites.h"
#include "footfe/tensor.h"
#include "post/sites_private.h"

void ff_sites_opts_default(ff_sites_opts *o) {
  o->radius = 0;
  o->bone_share = 0.8;
  o->model_share = 0.1;
}

void ff_sites_init(ff_sites *s) { memset(s, 0, sizeof(*s)); }

void ff_sites_free(ff_sites *s) {
  if (!s) return;
  free(s->centre);
  free(s->axes);
  free(s->sd);
  free(s->bone_max);
  free(s->bone_robust);
  free(s->bone_nelem);
  free(s->centroid);
  free(s->centroid_foot);
  free(s->aspect);
  free(s->robust);
  free(s->site);
  ff_sites_init(s);
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* ---- bone frames -------------------------------------------------------------------------- */

/* Eigenvector of the largest eigenvalue of a symmetric 3x3 matrix. */
static void principal_axis(const double C[9], double e[3]) {
  double w[3], V[9];
  ff_sym3_eigen(C, w, V);
  int best = 0;
  for (int k = 1; k < 3; k++)
    if (w[k] > w[best]) best = k;
  for (int i = 0; i < 3; i++) e[i] = V[3 * i + best];
}

/* Centroid, axes (e1 long axis if within 45 deg of x, else x; e3 the vertical made orthogonal to
 * e1; e2 = e3 x e1) and standard deviations of a bone's element centroids (foot frame). */
static void bone_frame(const double *cf, const int *elems, int n, double c[3], double E[9], double sd[3]) {
  double C[9] = {0};
  c[0] = c[1] = c[2] = 0;
  for (int k = 0; k < n; k++)
    for (int i = 0; i < 3; i++) c[i] += cf[3 * elems[k] + i] / n;
  for (int k = 0; k < n; k++)
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) C[3 * i + j] += (cf[3 * elems[k] + i] - c[i]) * (cf[3 * elems[k] + j] - c[j]) / n;
  double e1[3];
  principal_axis(C, e1);
  if (e1[0] < 0) e1[0] = -e1[0], e1[1] = -e1[1], e1[2] = -e1[2];
  if (e1[0] < cos(M_PI / 4)) e1[0] = 1, e1[1] = 0, e1[2] = 0;
  double e3[3] = {-e1[2] * e1[0], -e1[2] * e1[1], 1.0 - e1[2] * e1[2]}, l3 = sqrt(dot3(e3, e3));
  for (int i = 0; i < 3; i++) e3[i] /= l3;
  double e2[3] = {e3[1] * e1[2] - e3[2] * e1[1], e3[2] * e1[0] - e3[0] * e1[2], e3[0] * e1[1] - e3[1] * e1[0]};
  memcpy(E, e1, sizeof(e1));
  memcpy(E + 3, e2, sizeof(e2));
  memcpy(E + 6, e3, sizeof(e3));
  for (int k = 0; k < 3; k++) {
    double s = 0;
    for (int q = 0; q < n; q++) {
      double d = 0;
      for (int i = 0; i < 3; i++) d += (cf[3 * elems[q] + i] - c[i]) * E[3 * k + i];
      s += d * d;
    }
    sd[k] = n > 1 ? sqrt(s / n) : 1.0;
    if (!(sd[k] > 0)) sd[k] = 1.0;
  }
}

int ff_sites_aspect_of(const double p[3], const double c[3], const double E[9], const double sd[3]) {
  static const int pos_a[3] = {FF_BONE_ASPECT_ANTERIOR, FF_BONE_ASPECT_MEDIAL, FF_BONE_ASPECT_DORSAL};
  static const int neg_a[3] = {FF_BONE_ASPECT_POSTERIOR, FF_BONE_ASPECT_LATERAL, FF_BONE_ASPECT_PLANTAR};
  int best = 2;
  double bq = -1, qb = 0;
  /* Ties go to the later axis (dorsal/plantar, then medial/lateral), so that a point at the
   * centre is dorsal; the order of the test keeps it deterministic. */
  for (int k = 0; k < 3; k++) {
    double d[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]}, q = dot3(d, E + 3 * k) / sd[k];
    if (fabs(q) >= bq) bq = fabs(q), best = k, qb = q;
  }
  return qb >= 0 ? pos_a[best] : neg_a[best];
}

/* ---- element geometry --------------------------------------------------------------------- */

static const int hex_edge[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                    {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

/* Centroids (both frames) and the element size h: the median over bone hexes of their mean edge. */
static int geometry(const ff_result_dir *r, ff_sites *s, ff_ctx *ctx) {
  int err = FF_OK;
  double *len = NULL;
  FF_CALLOC(ctx, s->centroid, 3 * (size_t)r->nhex);
  FF_CALLOC(ctx, s->centroid_foot, 3 * (size_t)r->nhex);
  FF_CALLOC(ctx, len, r->nhex);
  int n = 0;
  for (int e = 0; e < r->nhex; e++) {
    const int *h = r->hex + 8 * (size_t)e;
    double *c = s->centroid + 3 * (size_t)e;
    for (int a = 0; a < 8; a++)
      for (int i = 0; i < 3; i++) c[i] += 0.125 * r->x[3 * h[a] + i];
    ff_post_to_foot(&r->labels, c, s->centroid_foot + 3 * (size_t)e);
    if (r->bone[e] < 0) continue;
    double l = 0;
    for (int k = 0; k < 12; k++) {
      const double *p = r->x + 3 * h[hex_edge[k][0]], *q = r->x + 3 * h[hex_edge[k][1]];
      l += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2])) / 12;
    }
    len[n++] = l;
  }
  if (n) {
    qsort(len, (size_t)n, sizeof(double), cmp_double);
    s->h = len[n / 2];
  }
cleanup:
  free(len);
  return err;
}

/* ---- the robust figure -------------------------------------------------------------------- */

/* For every element of one bone the lower median of von Mises over the elements of the same
 * bone and aspect whose centroids lie within radius of its own (itself included). With two or
 * more values in a ball the largest is never the lower median, so one element alone cannot set
 * any ball's figure; keeping the ball within the aspect keeps an aspect's robust figure at or
 * below its max. */
static int robust_bone(const ff_result_dir *r, ff_sites *s, const int *elems, int n, ff_ctx *ctx) {
  int err = FF_OK, *near = NULL, cap = 0, bcap = 0, in_aspect[FF_NBONE_ASPECT] = {0};
  ff_post_grid g = {0};
  double *buf = NULL;
  for (int k = 0; k < n; k++) in_aspect[s->aspect[elems[k]]]++;
  FF_TRY(ff_post_grid_build(s->centroid, elems, n, s->radius, &g, ctx));
  for (int k = 0; k < n; k++) {
    const int e = elems[k], want = in_aspect[s->aspect[e]] < 3 ? in_aspect[s->aspect[e]] : 3;
    int q = 0;
    /* At least three values where the aspect has them: the ball widens (x 1.5, up to 4 times) around
     * an element with fewer than two neighbours of its aspect within the radius. */
    for (double rr = s->radius; q < want; rr *= 1.5) {
      int m = ff_post_grid_near(&g, s->centroid + 3 * (size_t)e, rr, &near, &cap, ctx);
      if (m < 0) {
        err = -m;
        goto cleanup;
      }
      if (cap > bcap) {
        free(buf);
        bcap = cap;
        FF_CALLOC(ctx, buf, bcap);
      }
      q = 0;
      for (int i = 0; i < m; i++)
        if (s->aspect[near[i]] == s->aspect[e]) buf[q++] = r->vm[near[i]];
      if (rr > 4 * s->radius) break;
    }
    qsort(buf, (size_t)q, sizeof(double), cmp_double);
    s->robust[e] = buf[(q - 1) / 2];
  }
cleanup:
  ff_post_grid_free(&g);
  free(near);
  free(buf);
  return err;
}

/* ---- sites ------------------------------------------------------------------------------- */

static double dist3(const double *a, const double *b) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* Nearest landmark to p, on the bone if it has any. */
static void nearest_landmark(const ff_result_labels *L, int bone, const double p[3], int *best, double *bd) {
  *best = -1, *bd = INFINITY;
  for (int pass = 0; pass < 2 && *best < 0; pass++)
    for (int k = 0; k < L->nlandmark; k++) {
      if (pass == 0 && L->landmark[k].bone != bone) continue;
      double d = dist3(p, L->landmark[k].at);
      if (d < *bd) *bd = d, *best = k;
    }
}

/* An active landmark of the bone with a node within tol of p: the nearest such, -1 if none. */
static int attachment_at(const ff_result_dir *r, int bone, const double p[3], double tol, double *dbest) {
  const ff_result_labels *L = &r->labels;
  int best = -1;
  for (int k = 0; k < L->nlandmark; k++) {
    const ff_landmark *m = &L->landmark[k];
    if (!m->active || (m->bone >= 0 && m->bone != bone)) continue;
    for (int i = 0; i < m->nnode; i++) {
      double d = dist3(p, r->x + 3 * (size_t)m->node[i]);
      if (d <= tol && d < *dbest) *dbest = d, best = k;
    }
  }
  return best;
}

static int cmp_site(const void *a, const void *b) {
  const ff_site *x = a, *y = b;
  if (x->robust_vm != y->robust_vm) return x->robust_vm < y->robust_vm ? 1 : -1;
  if (x->max_vm != y->max_vm) return x->max_vm < y->max_vm ? 1 : -1;
  if (x->bone != y->bone) return x->bone - y->bone;
  return x->aspect - y->aspect;
}

/* One bone's frame, aspects, robust figures and its (up to six) sites appended to s->site. */
static int bone_sites(const ff_result_dir *r, ff_sites *s, int b, const int *elems, int n, ff_ctx *ctx) {
  int err = FF_OK;
  double *c = s->centre + 3 * b, *E = s->axes + 9 * b, *sd = s->sd + 3 * b;
  bone_frame(s->centroid_foot, elems, n, c, E, sd);
  double lo = DBL_MAX, hi = -DBL_MAX;
  for (int k = 0; k < n; k++) {
    const double *p = s->centroid_foot + 3 * (size_t)elems[k];
    s->aspect[elems[k]] = ff_sites_aspect_of(p, c, E, sd);
    double t = dot3(p, E);
    lo = fmin(lo, t), hi = fmax(hi, t);
  }
  FF_TRY(robust_bone(r, s, elems, n, ctx));
  ff_site *site = s->site + s->nsite;
  for (int a = 0; a < FF_NBONE_ASPECT; a++) {
    ff_site *S = &site[a];
    memset(S, 0, sizeof(*S));
    S->bone = b, S->aspect = a, S->max_elem = S->robust_elem = -1, S->landmark = S->attachment = -1;
  }
  for (int k = 0; k < n; k++) {
    int e = elems[k];
    ff_site *S = &site[s->aspect[e]];
    S->nelem++;
    if (S->max_elem < 0 || r->vm[e] > S->max_vm) S->max_vm = r->vm[e], S->max_elem = e;
    /* ties: the element of the larger own value, then the first */
    if (S->robust_elem < 0 || s->robust[e] > S->robust_vm ||
        (s->robust[e] == S->robust_vm && r->vm[e] > r->vm[S->robust_elem]))
      S->robust_vm = s->robust[e], S->robust_elem = e;
    s->bone_max[b] = fmax(s->bone_max[b], r->vm[e]);
    s->bone_robust[b] = fmax(s->bone_robust[b], s->robust[e]);
  }
  int kept = 0;
  for (int a = 0; a < FF_NBONE_ASPECT; a++) {
    ff_site S = site[a];
    if (!S.nelem) continue;
    memcpy(S.at, s->centroid + 3 * (size_t)S.robust_elem, sizeof(S.at));
    memcpy(S.at_foot, s->centroid_foot + 3 * (size_t)S.robust_elem, sizeof(S.at_foot));
    double t = hi > lo ? (dot3(S.at_foot, E) - lo) / (hi - lo) : 0.5;
    S.third = t < 1.0 / 3 ? FF_THIRD_POSTERIOR : t < 2.0 / 3 ? FF_THIRD_MIDDLE : FF_THIRD_ANTERIOR;
    nearest_landmark(&r->labels, b, S.at, &S.landmark, &S.landmark_dist);
    double d = INFINITY;
    S.attachment = attachment_at(r, b, S.at, s->h, &d);
    int at_max = attachment_at(r, b, s->centroid + 3 * (size_t)S.max_elem, s->h, &d);
    if (at_max >= 0) S.attachment = at_max;
    site[kept++] = S;
  }
  s->nsite += kept;
cleanup:
  return err;
}

int ff_sites_compute(const ff_result_dir *r, const ff_sites_opts *o, ff_sites *s, ff_ctx *ctx) {
  int err = FF_OK;
  int *start = NULL, *elems = NULL, *fill = NULL;
  ff_sites_opts def;
  ff_sites_opts_default(&def);
  if (!o) o = &def;
  ff_sites_init(s);
  const int nb = r->labels.nbone;
  s->nbone = nb;
  FF_CALLOC(ctx, s->centre, 3 * (size_t)nb);
  FF_CALLOC(ctx, s->axes, 9 * (size_t)nb);
  FF_CALLOC(ctx, s->sd, 3 * (size_t)nb);
  FF_CALLOC(ctx, s->bone_max, nb);
  FF_CALLOC(ctx, s->bone_robust, nb);
  FF_CALLOC(ctx, s->bone_nelem, nb);
  FF_CALLOC(ctx, s->aspect, r->nhex);
  FF_CALLOC(ctx, s->robust, r->nhex);
  FF_CALLOC(ctx, s->site, FF_NBONE_ASPECT * (size_t)nb);
  FF_TRY(geometry(r, s, ctx));
  s->radius = o->radius > 0 ? o->radius : fmax(3.0, 1.5 * s->h);
  /* The bones' elements, grouped. */
  FF_CALLOC(ctx, start, nb + 1);
  FF_CALLOC(ctx, elems, r->nhex);
  FF_CALLOC(ctx, fill, nb);
  for (int e = 0; e < r->nhex; e++) {
    s->aspect[e] = -1;
    if (r->bone[e] >= 0) start[r->bone[e] + 1]++;
  }
  for (int b = 0; b < nb; b++) start[b + 1] += start[b], fill[b] = start[b];
  for (int e = 0; e < r->nhex; e++)
    if (r->bone[e] >= 0) elems[fill[r->bone[e]]++] = e;
  for (int b = 0; b < nb; b++) {
    s->bone_nelem[b] = start[b + 1] - start[b];
    if (s->bone_nelem[b]) FF_TRY(bone_sites(r, s, b, elems + start[b], s->bone_nelem[b], ctx));
  }
  qsort(s->site, (size_t)s->nsite, sizeof(ff_site), cmp_site);
  double top = s->nsite ? s->site[0].robust_vm : 0;
  for (int k = 0; k < s->nsite; k++) {
    ff_site *S = &s->site[k];
    S->rank = k + 1;
    S->elevated = S->robust_vm > 0 && S->robust_vm >= o->bone_share * s->bone_robust[S->bone] &&
                  S->robust_vm >= o->model_share * top;
  }
cleanup:
  free(start);
  free(elems);
  free(fill);
  if (err) ff_sites_free(s);
  return err;
}

const ff_site *ff_sites_find(const ff_sites *s, int bone, int aspect) {
  for (int k = 0; k < s->nsite; k++)
    if (s->site[k].bone == bone && s->site[k].aspect == aspect) return &s->site[k];
  return NULL;
}

int ff_sites_bone_loaded(const ff_sites *s, int bone) {
  double top = s->nsite ? s->site[0].robust_vm : 0;
  return bone >= 0 && bone < s->nbone && s->bone_nelem[bone] > 0 && top > 0 && s->bone_robust[bone] >= 0.1 * top;
}
