/* Non-rigid registration of one closed surface onto another (footfe model's attachments,
 * docs/foot_model.md "Deformable registration").
 *
 * The source surface S (the template's bone, already carried onto the user's bone by the affine
 * map of ff_foot_map, in the two feet's aligned frames) is pulled onto the target T by a smooth
 * displacement field u of space, built coarse to fine. Its control points are S's vertices c_i;
 * at their current places x_i = c_i + D_i each iteration takes the pull of both surfaces on each
 * other:
 *   forward:  every source vertex towards its closest point on T, weighted by its area a_i
 *             (a third of its triangles');
 *   backward: every target sample (a triangle centroid, weighted by its area) towards its closest
 *             point on the moved source, that pull shared by the closest triangle's three vertices
 *             by their barycentric weights;
 * so that the field decreases the symmetric distance int_S |x - P_T(x)|^2 dA +
 * int_T |y - P_S(y)|^2 dA (the backward term stops the source from collapsing onto part of the
 * target, the forward one from leaving parts of itself behind). Each vertex's pull r_i (the mean
 * of its matches) is smoothed with a normalised Gaussian of width sigma over the control points'
 * reference places,
 *   u(p) = sum_k G(p - c_k) m_k r_k / sum_k G(p - c_k) m_k,  G(d) = exp(-|d|^2 / (2 sigma^2)),
 * m_k the vertex's mass (its area and its share of the backward area, at the level's first
 * iteration), and added: D_i += u(c_i). sigma starts at SIGMA_START_FRACTION of the bone's radius
 * of gyration (the whole bone bends as one) and shrinks by LEVEL_RATIO per level down to
 * SIGMA_MIN_FRACTION of it (a few mm on a metatarsal); a level iterates until its last step moved
 * the surface by less than LEVEL_DROP of its first step or LEVEL_TOL of sigma (RMS), at most
 * MAX_ITER_PER_LEVEL times. For the sums the vertices are gathered in cells of CELL_FRACTION sigma
 * (their masses and pulls added at the cell's mass centroid), so that a coarse level costs a few
 * dozen terms per point. With the masses fixed per level, a level's iterations add up to one
 * field (the sum of the pulls), so that the warp of any point is p + the sum of the levels'
 * fields at p: exactly the displacement the control points received. A normalised Gaussian is a weighted mean of the control points'
 * pulls: the field never overshoots them, a point off the surface moves like the surface nearest
 * it, and identical surfaces give exactly zero.
 * What surface matching cannot see it does not recover: a slide of the surface along itself
 * (along a straight shaft, say) is shared out smoothly by the field from where the shape does
 * show it (test_foot_model measures it on bones bent by a known warp). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/mesh.h"
#include "mesh/mesh_internal.h"

#define LEVEL_RATIO 0.7
#define SIGMA_START_FRACTION 1.0
#define SIGMA_MIN_FRACTION 0.1
#define MAX_ITER_PER_LEVEL 12
#define LEVEL_DROP 0.2
#define LEVEL_TOL 1e-3
#define CELL_FRACTION 0.5
#define MAX_BACKWARD 6000 /* target samples per iteration at most (a stride over the triangles) */

void ff_warp_init(ff_warp *w) { memset(w, 0, sizeof(*w)); }

void ff_warp_free(ff_warp *w) {
  if (!w) return;
  free(w->c);
  free(w->start);
  free(w->sigma);
  free(w->wr);
  free(w->w);
  ff_warp_init(w);
}

static double dist2(const double *a, const double *b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
}

/* The normalised Gaussian mean at p of the pulls wr (mass times pull, 3 per point) with masses wm
 * at the n points c: sum_k G wr_k / sum_k G wm_k, over the points within CUTOFF widths (weights
 * below exp(-CUTOFF^2 / 2) = 4e-8 left out). A p farther than that from every point gets the
 * mean of its nearest points' pulls (the exponent taken from the nearest) instead of 0/0. */
#define CUTOFF 6.0
static void gauss_mean(const double *c, int n, double sigma, const double *wr, const double *wm, const double p[3],
                       double u[3]) {
  const double s2 = 2 * sigma * sigma, cut2 = CUTOFF * CUTOFF * sigma * sigma;
  double num[3] = {0, 0, 0}, den = 0, dmin = HUGE_VAL;
  for (int k = 0; k < n; k++) {
    const double d2 = dist2(p, c + 3 * k);
    dmin = fmin(dmin, d2);
    if (d2 > cut2) continue;
    const double g = exp(-d2 / s2);
    for (int i = 0; i < 3; i++) num[i] += g * wr[3 * k + i];
    den += g * wm[k];
  }
  if (!(den > 0) && dmin < HUGE_VAL)
    for (int k = 0; k < n; k++) {
      const double e = (dist2(p, c + 3 * k) - dmin) / s2;
      if (e > 0.5 * CUTOFF * CUTOFF) continue;
      const double g = exp(-e);
      for (int i = 0; i < 3; i++) num[i] += g * wr[3 * k + i];
      den += g * wm[k];
    }
  for (int i = 0; i < 3; i++) u[i] = den > 0 ? num[i] / den : 0.0;
}

void ff_warp_apply(const ff_warp *w, const double p[3], double q[3]) {
  double x[3] = {p[0], p[1], p[2]};
  for (int l = 0; l < w->nlevel; l++) {
    double u[3];
    const int s0 = w->start[l];
    gauss_mean(w->c + 3 * (size_t)s0, w->start[l + 1] - s0, w->sigma[l], w->wr + 3 * (size_t)s0, w->w + s0, p, u);
    for (int i = 0; i < 3; i++) x[i] += u[i];
  }
  memcpy(q, x, sizeof(x));
}

/* Barycentric weights of q (on or near triangle a b c) by the areas of its sub-triangles,
 * clamped to the triangle. */
static void barycentric(const double *q, const double *a, const double *b, const double *c, double l[3]) {
  double e0[3], e1[3], d[3];
  for (int i = 0; i < 3; i++) e0[i] = b[i] - a[i], e1[i] = c[i] - a[i], d[i] = q[i] - a[i];
  const double d00 = e0[0] * e0[0] + e0[1] * e0[1] + e0[2] * e0[2], d01 = e0[0] * e1[0] + e0[1] * e1[1] + e0[2] * e1[2],
               d11 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2], d20 = d[0] * e0[0] + d[1] * e0[1] + d[2] * e0[2],
               d21 = d[0] * e1[0] + d[1] * e1[1] + d[2] * e1[2], den = d00 * d11 - d01 * d01;
  if (!(den > 0)) {
    l[0] = l[1] = l[2] = 1.0 / 3;
    return;
  }
  double v = (d11 * d20 - d01 * d21) / den, t = (d00 * d21 - d01 * d20) / den;
  v = fmin(fmax(v, 0), 1), t = fmin(fmax(t, 0), 1);
  if (v + t > 1) {
    const double s = v + t;
    v /= s, t /= s;
  }
  l[0] = 1 - v - t, l[1] = v, l[2] = t;
}

static double tri_area(const double *a, const double *b, const double *c) {
  double e0[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e1[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double n[3] = {e0[1] * e1[2] - e0[2] * e1[1], e0[2] * e1[0] - e0[0] * e1[2], e0[0] * e1[1] - e0[1] * e1[0]};
  return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* Cells of size hc over the points x (from lo): cl[i] = the cell of point i, the cells numbered
 * in the order of their keys (deterministic); the number of cells. pts is scratch of n. */
typedef struct cell_point {
  int64_t key;
  int i;
} cell_point;
static int by_key(const void *a, const void *b) {
  const cell_point *p = a, *q = b;
  return p->key < q->key ? -1 : p->key > q->key ? 1 : (p->i > q->i) - (p->i < q->i);
}
static int cluster(const double *x, int n, const double lo[3], double hc, int *cl, cell_point *pts) {
  for (int i = 0; i < n; i++) {
    int64_t c[3];
    for (int k = 0; k < 3; k++) c[k] = (int64_t)floor((x[3 * i + k] - lo[k]) / hc);
    pts[i] = (cell_point){(c[2] << 42) | (c[1] << 21) | c[0], i};
  }
  qsort(pts, (size_t)n, sizeof(*pts), by_key);
  int ncell = 0;
  for (int a = 0; a < n; a++) {
    if (a > 0 && pts[a].key != pts[a - 1].key) ncell++;
    cl[pts[a].i] = ncell;
  }
  return n ? ncell + 1 : 0;
}

/* The pulls of one iteration: r (3 per source vertex) the weighted sum of its matches' pulls, m
 * their weights; forward from every vertex of moved onto `to`, backward from every target sample
 * onto moved (tt rebuilt over moved; left empty if that fails, for the caller to report). */
static void pull(const ff_surface *from, const ff_surface *moved, const ffm_tritree *tt_to, ffm_tritree *tt,
                 const double *va, const double *cen, const double *ca, int ncen, double *r, double *m) {
  const int n = from->nvert;
  for (int i = 0; i < n; i++) {
    double q[3];
    ffm_tritree_closest(tt_to, moved->x + 3 * i, HUGE_VAL, q);
    for (int k = 0; k < 3; k++) r[3 * i + k] = va[i] * (q[k] - moved->x[3 * i + k]);
    m[i] = va[i];
  }
  ffm_tritree_free(tt);
  ff_ctx quiet;
  ff_ctx_init(&quiet);
  if (ffm_tritree_build(tt, moved, &quiet)) return;
  for (int j = 0; j < ncen; j++) {
    double q[3], l[3];
    int t;
    ffm_tritree_closest_tri(tt, cen + 3 * j, HUGE_VAL, q, &t);
    if (t < 0) continue;
    const int *v = moved->tri + 3 * t;
    barycentric(q, moved->x + 3 * v[0], moved->x + 3 * v[1], moved->x + 3 * v[2], l);
    for (int a = 0; a < 3; a++) {
      const double wt = ca[j] * l[a];
      for (int k = 0; k < 3; k++) r[3 * v[a] + k] += wt * (cen[3 * j + k] - q[k]);
      m[v[a]] += wt;
    }
  }
}

/* The symmetric distances of the moved source (vertices x) and the target: area-weighted means
 * of both directions together, and the largest. */
static int measure(const ff_surface *moved, const ffm_tritree *tt_to, const double *va, const double *cen,
                   const double *ca, int ncen, double *mean, double *max, ff_ctx *ctx) {
  int err = FF_OK;
  ffm_tritree tt = {0};
  double sum = 0, wsum = 0, mx = 0, q[3];
  for (int i = 0; i < moved->nvert; i++) {
    const double d = sqrt(ffm_tritree_closest(tt_to, moved->x + 3 * i, HUGE_VAL, q));
    sum += va[i] * d, wsum += va[i], mx = fmax(mx, d);
  }
  FF_TRY(ffm_tritree_build(&tt, moved, ctx));
  for (int j = 0; j < ncen; j++) {
    const double d = sqrt(ffm_tritree_closest(&tt, cen + 3 * j, HUGE_VAL, q));
    sum += ca[j] * d, wsum += ca[j], mx = fmax(mx, d);
  }
  *mean = wsum > 0 ? sum / wsum : 0;
  *max = mx;
cleanup:
  ffm_tritree_free(&tt);
  return err;
}

int ff_surface_register(const ff_surface *from, const ff_surface *to, ff_warp *w, ff_register_report *rep, ff_ctx *ctx) {
  int err = FF_OK;
  const int n = from->nvert;
  ffm_tritree tt_to = {0}, tt = {0};
  ff_surface moved;
  ff_surface_init(&moved);
  double *va = NULL, *D = NULL, *r = NULL, *m = NULL, *wm = NULL, *cen = NULL, *ca = NULL, *u = NULL;
  int *cl = NULL;
  cell_point *cells = NULL;
  ff_warp_init(w);
  memset(rep, 0, sizeof(*rep));
  FF_CHECK(ctx, n > 0 && from->ntri > 0 && to->ntri > 0, FF_ERR_INPUT, "registration: an empty surface (%s onto %s)",
           from->name ? from->name : "?", to->name ? to->name : "?");
  FF_TRY(ff_surface_copy(from, &moved, ctx));
  FF_TRY(ffm_tritree_build(&tt_to, to, ctx));
  /* vertex areas of the source; the target's samples: triangle centroids by a stride, each
   * carrying its share of the area */
  FF_CALLOC(ctx, va, n);
  for (int t = 0; t < from->ntri; t++) {
    const int *v = from->tri + 3 * t;
    const double a = tri_area(from->x + 3 * v[0], from->x + 3 * v[1], from->x + 3 * v[2]) / 3;
    for (int k = 0; k < 3; k++) va[v[k]] += a;
  }
  const int stride = to->ntri > MAX_BACKWARD ? (to->ntri + MAX_BACKWARD - 1) / MAX_BACKWARD : 1;
  const int ncen = (to->ntri + stride - 1) / stride;
  FF_CALLOC(ctx, cen, 3 * (size_t)ncen);
  FF_CALLOC(ctx, ca, ncen);
  double area_all = 0, area_taken = 0;
  for (int t = 0, j = 0; t < to->ntri; t++) {
    const int *v = to->tri + 3 * t;
    const double *a = to->x + 3 * v[0], *b = to->x + 3 * v[1], *c = to->x + 3 * v[2], ar = tri_area(a, b, c);
    area_all += ar;
    if (t % stride) continue;
    for (int i = 0; i < 3; i++) cen[3 * j + i] = (a[i] + b[i] + c[i]) / 3;
    ca[j++] = ar;
    area_taken += ar;
  }
  if (area_taken > 0)
    for (int j = 0; j < ncen; j++) ca[j] *= area_all / area_taken;
  /* the bone's radius of gyration about its vertex centroid sets the widths */
  double mc[3] = {0, 0, 0}, rg = 0;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) mc[k] += from->x[3 * i + k] / n;
  for (int i = 0; i < n; i++) rg += dist2(from->x + 3 * i, mc) / n;
  rg = sqrt(rg);
  FF_CHECK(ctx, rg > 0, FF_ERR_INPUT, "registration: surface %s has no extent", from->name ? from->name : "?");
  FF_TRY(measure(&moved, &tt_to, va, cen, ca, ncen, &rep->before_mean, &rep->before_max, ctx));
  int nlev = 0;
  for (double f = SIGMA_START_FRACTION; f >= SIGMA_MIN_FRACTION * (1 - 1e-9); f *= LEVEL_RATIO) nlev++;
  FF_CALLOC(ctx, w->sigma, nlev);
  FF_CALLOC(ctx, w->start, nlev + 1);
  FF_CALLOC(ctx, w->c, 3 * (size_t)nlev * n);
  FF_CALLOC(ctx, w->wr, 3 * (size_t)nlev * n);
  FF_CALLOC(ctx, w->w, (size_t)nlev * n);
  FF_CALLOC(ctx, D, 3 * (size_t)n);
  FF_CALLOC(ctx, r, 3 * (size_t)n);
  FF_CALLOC(ctx, m, n);
  FF_CALLOC(ctx, wm, n);
  FF_CALLOC(ctx, u, 3 * (size_t)n);
  FF_CALLOC(ctx, cl, n);
  FF_CALLOC(ctx, cells, n);
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) lo[k] = fmin(lo[k], from->x[3 * i + k]);
  double sigma = SIGMA_START_FRACTION * rg;
  for (int L = 0; L < nlev; L++, sigma *= LEVEL_RATIO) {
    w->nlevel = L + 1;
    w->sigma[L] = sigma;
    /* the level's points: the control points gathered in cells of CELL_FRACTION sigma */
    const int ncl = cluster(from->x, n, lo, CELL_FRACTION * sigma, cl, cells);
    const int s0 = w->start[L];
    w->start[L + 1] = s0 + ncl;
    double *pc = w->c + 3 * (size_t)s0, *pr = w->wr + 3 * (size_t)s0, *pm = w->w + s0;
    double first_step = 0;
    for (int it = 0; it < MAX_ITER_PER_LEVEL; it++) {
      for (int i = 0; i < 3 * n; i++) moved.x[i] = from->x[i] + D[i];
      pull(from, &moved, &tt_to, &tt, va, cen, ca, ncen, r, m);
      FF_TRY(tt.nnode ? FF_OK : ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "registration: out of memory"));
      /* The level's masses are its first iteration's, so that its iterations add up to one
       * field: the pulls (means of each vertex's matches) times those masses are summed. */
      if (it == 0) {
        memcpy(wm, m, sizeof(double) * (size_t)n);
        for (int i = 0; i < n; i++) {
          pm[cl[i]] += wm[i];
          for (int k = 0; k < 3; k++) pc[3 * cl[i] + k] += wm[i] * from->x[3 * i + k];
        }
        for (int c = 0; c < ncl; c++)
          for (int k = 0; k < 3; k++) pc[3 * c + k] = pm[c] > 0 ? pc[3 * c + k] / pm[c] : 0.0;
      }
      double *rc = r; /* this iteration's pulls gathered per cell, into the front of r (consumed) */
      for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) u[3 * i + k] = m[i] > 0 ? wm[i] * r[3 * i + k] / m[i] : 0.0;
      memset(rc, 0, sizeof(double) * 3 * (size_t)ncl);
      for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) rc[3 * cl[i] + k] += u[3 * i + k];
      /* this iteration's field at the control points (the level's earlier ones are in D) */
#pragma omp parallel for schedule(static)
      for (int i = 0; i < n; i++) gauss_mean(pc, ncl, sigma, rc, pm, from->x + 3 * i, u + 3 * i);
      double u2 = 0, msum = 0;
      for (int c = 0; c < 3 * ncl; c++) pr[c] += rc[c];
      for (int i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) D[3 * i + k] += u[3 * i + k];
        u2 += wm[i] * (u[3 * i] * u[3 * i] + u[3 * i + 1] * u[3 * i + 1] + u[3 * i + 2] * u[3 * i + 2]);
        msum += wm[i];
      }
      rep->iterations++;
      /* the level has settled when its last step moved the surface by LEVEL_DROP of its first
       * step, or by LEVEL_TOL of its width (RMS) */
      const double step = msum > 0 ? sqrt(u2 / msum) : 0.0;
      if (it == 0) first_step = step;
      if (!(step >= LEVEL_TOL * sigma && step >= LEVEL_DROP * first_step)) break;
    }
  }
  for (int i = 0; i < 3 * n; i++) moved.x[i] = from->x[i] + D[i];
  FF_TRY(measure(&moved, &tt_to, va, cen, ca, ncen, &rep->after_mean, &rep->after_max, ctx));
cleanup:
  ffm_tritree_free(&tt_to);
  ffm_tritree_free(&tt);
  ff_surface_free(&moved);
  free(va);
  free(D);
  free(r);
  free(m);
  free(cen);
  free(ca);
  free(u);
  free(wm);
  free(cl);
  free(cells);
  if (err) ff_warp_free(w);
  return err;
}
