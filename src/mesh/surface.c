/* Triangle surfaces: lifetime, weld, measures, the exact-ray winding number, and the checks
 * that a surface is a closed, manifold, consistently outward, non-degenerate and
 * non-self-intersecting solid, and that two solids do not overlap (see footfe/mesh.h). */
#include "footfe/mesh.h"
#include "mesh/mesh_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void ff_surface_init(ff_surface *s) { memset(s, 0, sizeof(*s)); }

void ff_surface_free(ff_surface *s) {
  if (!s) return;
  free(s->name);
  free(s->x);
  free(s->tri);
  memset(s, 0, sizeof(*s));
}

int ff_surface_set(ff_surface *s, const char *name, int nvert, const double *x, int ntri, const int *tri,
                   ff_ctx *ctx) {
  int err = FF_OK;
  ff_surface_init(s);
  for (int t = 0; t < 3 * ntri; t++)
    FF_CHECK(ctx, tri[t] >= 0 && tri[t] < nvert, FF_ERR_INPUT, "%s: triangle %d refers to vertex %d of %d",
             name ? name : "surface", t / 3, tri[t], nvert);
  FF_CALLOC(ctx, s->x, 3 * (size_t)nvert);
  FF_CALLOC(ctx, s->tri, 3 * (size_t)ntri);
  if (nvert) memcpy(s->x, x, 3 * (size_t)nvert * sizeof(double));
  if (ntri) memcpy(s->tri, tri, 3 * (size_t)ntri * sizeof(int));
  s->nvert = nvert;
  s->ntri = ntri;
  if (name) FF_TRY(ff_strdup(name, &s->name, ctx));
cleanup:
  if (err) ff_surface_free(s);
  return err;
}

int ff_surface_copy(const ff_surface *src, ff_surface *dst, ff_ctx *ctx) {
  return ff_surface_set(dst, src->name, src->nvert, src->x, src->ntri, src->tri, ctx);
}

int ff_surface_append(ff_surface *dst, const ff_surface *src, ff_ctx *ctx) {
  int err = FF_OK;
  double *x = realloc(dst->x, 3 * ((size_t)dst->nvert + src->nvert) * sizeof(double));
  FF_CHECK(ctx, x != NULL, FF_ERR_MEMORY, "out of memory (surface of %d + %d vertices)", dst->nvert, src->nvert);
  dst->x = x;
  int *t = realloc(dst->tri, 3 * ((size_t)dst->ntri + src->ntri) * sizeof(int));
  FF_CHECK(ctx, t != NULL, FF_ERR_MEMORY, "out of memory (surface of %d + %d triangles)", dst->ntri, src->ntri);
  dst->tri = t;
  memcpy(dst->x + 3 * (size_t)dst->nvert, src->x, 3 * (size_t)src->nvert * sizeof(double));
  for (size_t k = 0; k < 3 * (size_t)src->ntri; k++) dst->tri[3 * (size_t)dst->ntri + k] = src->tri[k] + dst->nvert;
  dst->nvert += src->nvert;
  dst->ntri += src->ntri;
cleanup:
  return err;
}

void ff_surface_transform(ff_surface *s, double scale, const double *T) {
  for (int v = 0; v < s->nvert; v++) {
    double *p = s->x + 3 * v, q[3] = {scale * p[0], scale * p[1], scale * p[2]};
    if (!T) {
      p[0] = q[0], p[1] = q[1], p[2] = q[2];
      continue;
    }
    for (int i = 0; i < 3; i++) p[i] = T[4 * i] * q[0] + T[4 * i + 1] * q[1] + T[4 * i + 2] * q[2] + T[4 * i + 3];
  }
  if (T) {
    double det = T[0] * (T[5] * T[10] - T[6] * T[9]) - T[1] * (T[4] * T[10] - T[6] * T[8]) +
                 T[2] * (T[4] * T[9] - T[5] * T[8]);
    if (det < 0.0) ff_surface_flip(s); /* a mirror turns outward normals inward */
  }
}

void ff_surface_flip(ff_surface *s) {
  for (int t = 0; t < s->ntri; t++) {
    int a = s->tri[3 * t + 1];
    s->tri[3 * t + 1] = s->tri[3 * t + 2];
    s->tri[3 * t + 2] = a;
  }
}

void ff_surface_bbox(const ff_surface *s, double bb[6]) {
  for (int i = 0; i < 3; i++) bb[i] = bb[3 + i] = 0.0;
  for (int v = 0; v < s->nvert; v++)
    for (int i = 0; i < 3; i++) {
      double c = s->x[3 * v + i];
      if (v == 0 || c < bb[i]) bb[i] = c;
      if (v == 0 || c > bb[3 + i]) bb[3 + i] = c;
    }
}

double ff_surface_volume(const ff_surface *s) {
  /* Divergence theorem: V = sum_t x0 . (x1 x x2) / 6, about the bbox centre to limit round-off. */
  double bb[6], c[3], v = 0.0;
  ff_surface_bbox(s, bb);
  for (int i = 0; i < 3; i++) c[i] = 0.5 * (bb[i] + bb[3 + i]);
  for (int t = 0; t < s->ntri; t++) {
    double a[3], b[3], d[3];
    for (int i = 0; i < 3; i++) {
      a[i] = s->x[3 * s->tri[3 * t] + i] - c[i];
      b[i] = s->x[3 * s->tri[3 * t + 1] + i] - c[i];
      d[i] = s->x[3 * s->tri[3 * t + 2] + i] - c[i];
    }
    v += a[0] * (b[1] * d[2] - b[2] * d[1]) + a[1] * (b[2] * d[0] - b[0] * d[2]) + a[2] * (b[0] * d[1] - b[1] * d[0]);
  }
  return v / 6.0;
}

static double tri_area(const double *x, const int *t) {
  double e1[3], e2[3], n[3];
  for (int i = 0; i < 3; i++) e1[i] = x[3 * t[1] + i] - x[3 * t[0] + i], e2[i] = x[3 * t[2] + i] - x[3 * t[0] + i];
  ffm_cross(e1, e2, n);
  return 0.5 * sqrt(ffm_dot(n, n));
}

double ff_surface_area(const ff_surface *s) {
  double a = 0.0;
  for (int t = 0; t < s->ntri; t++) a += tri_area(s->x, s->tri + 3 * t);
  return a;
}

/* ---- exact-ray crossing rule, shared with the voxeliser (mesh_internal.h) ---- */

/* Sign of the orientation of the directed edge (a, b) against p in the (u, v) plane, perturbed
 * symbolically as p + (eps, eps^2) when p lies on the edge's line, so that it is never zero for
 * a != b and exactly antisymmetric in (a, b): each point of a shared edge then belongs to
 * exactly one of two triangles on opposite sides (Edelsbrunner & Muecke 1990, simulation of
 * simplicity). The products are formed identically for (a, b) and (b, a), so the floating-point
 * value is exactly negated too. */
static int edge_sign(double au, double av, double bu, double bv, double pu, double pv, double *val) {
  double e = (au - pu) * (bv - pv) - (av - pv) * (bu - pu);
  *val = e;
  if (e > 0.0) return 1;
  if (e < 0.0) return -1;
  if (av != bv) return av > bv ? 1 : -1;
  if (au != bu) return bu > au ? 1 : -1;
  return 0;
}

int ffm_ray_cross(const double *p0, const double *p1, const double *p2, double pu, double pv, double *xc) {
  /* The ray runs along +x through (y, z) = (pu, pv); u = y, v = z. */
  double w0, w1, w2;
  int s0 = edge_sign(p1[1], p1[2], p2[1], p2[2], pu, pv, &w0);
  int s1 = edge_sign(p2[1], p2[2], p0[1], p0[2], pu, pv, &w1);
  int s2 = edge_sign(p0[1], p0[2], p1[1], p1[2], pu, pv, &w2);
  if (s0 == 0 || s0 != s1 || s0 != s2) return 0;
  double ws = w0 + w1 + w2;
  *xc = ws != 0.0 ? (w0 * p0[0] + w1 * p1[0] + w2 * p2[0]) / ws : (p0[0] + p1[0] + p2[0]) / 3.0;
  return s0; /* +1: the triangle faces +x (the ray leaves an outward solid here) */
}

int ff_surface_winding(const ff_surface *s, const double p[3]) {
  int w = 0;
  for (int t = 0; t < s->ntri; t++) {
    const int *tr = s->tri + 3 * t;
    double xc;
    int sg = ffm_ray_cross(s->x + 3 * tr[0], s->x + 3 * tr[1], s->x + 3 * tr[2], p[1], p[2], &xc);
    if (sg && xc > p[0]) w += sg;
  }
  return w;
}

/* Closest point to p on triangle abc (Ericson 2005, Real-Time Collision Detection, 5.1.5). */
void ffm_closest_on_tri(const double *p, const double *a, const double *b, const double *c, double *q) {
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  for (int i = 0; i < 3; i++) ab[i] = b[i] - a[i], ac[i] = c[i] - a[i], ap[i] = p[i] - a[i];
  double d1 = ffm_dot(ab, ap), d2 = ffm_dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) { memcpy(q, a, 3 * sizeof(double)); return; }
  for (int i = 0; i < 3; i++) bp[i] = p[i] - b[i];
  double d3 = ffm_dot(ab, bp), d4 = ffm_dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) { memcpy(q, b, 3 * sizeof(double)); return; }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    for (int i = 0; i < 3; i++) q[i] = a[i] + v * ab[i];
    return;
  }
  for (int i = 0; i < 3; i++) cp[i] = p[i] - c[i];
  double d5 = ffm_dot(ab, cp), d6 = ffm_dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) { memcpy(q, c, 3 * sizeof(double)); return; }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    for (int i = 0; i < 3; i++) q[i] = a[i] + w * ac[i];
    return;
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    for (int i = 0; i < 3; i++) q[i] = b[i] + w * (c[i] - b[i]);
    return;
  }
  double den = 1.0 / (va + vb + vc), v = vb * den, w = vc * den;
  for (int i = 0; i < 3; i++) q[i] = a[i] + ab[i] * v + ac[i] * w;
}

double ff_surface_closest(const ff_surface *s, const double p[3], double q[3], int *tri) {
  double best = HUGE_VAL;
  if (tri) *tri = -1;
  for (int t = 0; t < s->ntri; t++) {
    double c[3];
    ffm_closest_on_tri(p, s->x + 3 * s->tri[3 * t], s->x + 3 * s->tri[3 * t + 1], s->x + 3 * s->tri[3 * t + 2], c);
    double d2 = (c[0] - p[0]) * (c[0] - p[0]) + (c[1] - p[1]) * (c[1] - p[1]) + (c[2] - p[2]) * (c[2] - p[2]);
    if (d2 < best) {
      best = d2;
      if (q) q[0] = c[0], q[1] = c[1], q[2] = c[2];
      if (tri) *tri = t;
    }
  }
  return sqrt(best);
}

/* ---- triangles binned in cells (closest-point queries within a radius) ---- */

int ffm_trigrid_build(ffm_trigrid *tg, const ff_surface *s, double r, ff_ctx *ctx) {
  int err = FF_OK;
  memset(tg, 0, sizeof(*tg));
  tg->s = s;
  tg->r = r;
  double bb[6];
  ff_surface_bbox(s, bb);
  for (int d = 0; d < 3; d++) {
    tg->lo[d] = bb[d] - r;
    tg->dim[d] = (int)((bb[3 + d] - bb[d] + 2 * r) / r) + 1;
  }
  size_t ncell = (size_t)tg->dim[0] * tg->dim[1] * tg->dim[2];
  FF_CALLOC(ctx, tg->start, ncell + 1);
  /* two passes: count per cell, then fill in triangle order */
  for (int pass = 0; pass < 2; pass++) {
    if (pass == 1) {
      for (size_t c = 0; c < ncell; c++) tg->start[c + 1] += tg->start[c];
      FF_CALLOC(ctx, tg->list, tg->start[ncell] + 1);
    }
    for (int t = 0; t < s->ntri; t++) {
      int a[3], z[3];
      for (int d = 0; d < 3; d++) {
        double tlo = 1e300, thi = -1e300;
        for (int k = 0; k < 3; k++) {
          double v = s->x[3 * s->tri[3 * t + k] + d];
          tlo = fmin(tlo, v), thi = fmax(thi, v);
        }
        a[d] = (int)floor((tlo - r - tg->lo[d]) / r), z[d] = (int)floor((thi + r - tg->lo[d]) / r);
        if (a[d] < 0) a[d] = 0;
        if (z[d] > tg->dim[d] - 1) z[d] = tg->dim[d] - 1;
      }
      for (int k = a[2]; k <= z[2]; k++)
        for (int j = a[1]; j <= z[1]; j++)
          for (int i = a[0]; i <= z[0]; i++) {
            size_t c = ((size_t)k * tg->dim[1] + j) * tg->dim[0] + i;
            if (pass == 0) tg->start[c + 1]++;
            else tg->list[tg->start[c]++] = t;
          }
    }
  }
  for (size_t c = ncell; c > 0; c--) tg->start[c] = tg->start[c - 1]; /* the fill moved each start to the next */
  tg->start[0] = 0;
cleanup:
  if (err) ffm_trigrid_free(tg);
  return err;
}

void ffm_trigrid_free(ffm_trigrid *tg) {
  free(tg->start);
  free(tg->list);
  tg->start = tg->list = NULL;
}

double ffm_trigrid_closest(const ffm_trigrid *tg, const double p[3], double q[3]) {
  double best = tg->r * tg->r;
  q[0] = p[0], q[1] = p[1], q[2] = p[2];
  int ci[3];
  for (int d = 0; d < 3; d++) {
    ci[d] = (int)floor((p[d] - tg->lo[d]) / tg->r);
    if (ci[d] < 0 || ci[d] >= tg->dim[d]) return best;
  }
  const ff_surface *s = tg->s;
  size_t c = ((size_t)ci[2] * tg->dim[1] + ci[1]) * tg->dim[0] + ci[0];
  for (int k = tg->start[c]; k < tg->start[c + 1]; k++) {
    int t = tg->list[k];
    double cq[3];
    ffm_closest_on_tri(p, s->x + 3 * s->tri[3 * t], s->x + 3 * s->tri[3 * t + 1], s->x + 3 * s->tri[3 * t + 2], cq);
    double d2 = (cq[0] - p[0]) * (cq[0] - p[0]) + (cq[1] - p[1]) * (cq[1] - p[1]) + (cq[2] - p[2]) * (cq[2] - p[2]);
    if (d2 < best) best = d2, q[0] = cq[0], q[1] = cq[1], q[2] = cq[2];
  }
  return best;
}

/* ---- bounding-box tree of triangles ---- */

typedef struct {
  double key;
  int t;
} tt_key;

static int tt_cmp(const void *a, const void *b) {
  const tt_key *u = a, *v = b;
  if (u->key != v->key) return u->key < v->key ? -1 : 1;
  return (u->t > v->t) - (u->t < v->t); /* ties by index: the tree does not depend on qsort's order */
}

static int tt_split(ffm_tritree *tt, const double *cen, tt_key *keys, int first, int count) {
  int nd = tt->nnode++;
  const ff_surface *s = tt->s;
  double *bx = tt->box + 6 * nd, clo[3] = {1e300, 1e300, 1e300}, chi[3] = {-1e300, -1e300, -1e300};
  for (int d = 0; d < 3; d++) bx[d] = 1e300, bx[3 + d] = -1e300;
  for (int q = first; q < first + count; q++) {
    int t = tt->tri[q];
    for (int k = 0; k < 3; k++)
      for (int d = 0; d < 3; d++) {
        double v = s->x[3 * s->tri[3 * t + k] + d];
        bx[d] = fmin(bx[d], v), bx[3 + d] = fmax(bx[3 + d], v);
      }
    for (int d = 0; d < 3; d++) clo[d] = fmin(clo[d], cen[3 * t + d]), chi[d] = fmax(chi[d], cen[3 * t + d]);
  }
  tt->first[nd] = first, tt->count[nd] = count, tt->right[nd] = -1;
  if (count <= 4) return nd;
  int axis = 0;
  for (int d = 1; d < 3; d++)
    if (chi[d] - clo[d] > chi[axis] - clo[axis]) axis = d;
  for (int q = 0; q < count; q++) keys[q].t = tt->tri[first + q], keys[q].key = cen[3 * keys[q].t + axis];
  qsort(keys, (size_t)count, sizeof(*keys), tt_cmp);
  for (int q = 0; q < count; q++) tt->tri[first + q] = keys[q].t;
  int half = count / 2;
  tt_split(tt, cen, keys, first, half);
  tt->right[nd] = tt_split(tt, cen, keys, first + half, count - half);
  return nd;
}

int ffm_tritree_build(ffm_tritree *tt, const ff_surface *s, ff_ctx *ctx) {
  int err = FF_OK;
  double *cen = NULL;
  tt_key *keys = NULL;
  memset(tt, 0, sizeof(*tt));
  tt->s = s;
  int n = s->ntri, maxnode = 2 * (n > 0 ? n : 1);
  FF_CALLOC(ctx, cen, 3 * (size_t)(n > 0 ? n : 1));
  FF_CALLOC(ctx, tt->box, 6 * (size_t)maxnode);
  FF_CALLOC(ctx, tt->right, maxnode);
  FF_CALLOC(ctx, tt->first, maxnode);
  FF_CALLOC(ctx, tt->count, maxnode);
  FF_CALLOC(ctx, tt->tri, n > 0 ? n : 1);
  FF_CALLOC(ctx, keys, n > 0 ? n : 1);
  for (int t = 0; t < n; t++) {
    tt->tri[t] = t;
    for (int d = 0; d < 3; d++)
      cen[3 * t + d] = (s->x[3 * s->tri[3 * t] + d] + s->x[3 * s->tri[3 * t + 1] + d] + s->x[3 * s->tri[3 * t + 2] + d]) / 3.0;
  }
  if (n > 0) tt_split(tt, cen, keys, 0, n);
cleanup:
  free(cen);
  free(keys);
  if (err) ffm_tritree_free(tt);
  return err;
}

void ffm_tritree_free(ffm_tritree *tt) {
  free(tt->box);
  free(tt->right);
  free(tt->first);
  free(tt->count);
  free(tt->tri);
  memset(tt, 0, sizeof(*tt));
}

static double box_dist2(const double *bx, const double *p) {
  double d2 = 0.0;
  for (int d = 0; d < 3; d++) {
    double e = p[d] < bx[d] ? bx[d] - p[d] : p[d] > bx[3 + d] ? p[d] - bx[3 + d] : 0.0;
    d2 += e * e;
  }
  return d2;
}

double ffm_tritree_closest(const ffm_tritree *tt, const double p[3], double cap2, double q[3]) {
  return ffm_tritree_closest_tri(tt, p, cap2, q, NULL);
}

double ffm_tritree_closest_tri(const ffm_tritree *tt, const double p[3], double cap2, double q[3], int *tri) {
  double best = cap2;
  q[0] = p[0], q[1] = p[1], q[2] = p[2];
  if (tri) *tri = -1;
  if (tt->nnode == 0) return best;
  int stack[128], ns = 0; /* depth <= log2(ntri) + 1 */
  stack[ns++] = 0;
  const ff_surface *s = tt->s;
  while (ns > 0) {
    int nd = stack[--ns];
    if (box_dist2(tt->box + 6 * nd, p) >= best) continue;
    if (tt->right[nd] < 0) {
      for (int k = tt->first[nd]; k < tt->first[nd] + tt->count[nd]; k++) {
        int t = tt->tri[k];
        double c[3];
        ffm_closest_on_tri(p, s->x + 3 * s->tri[3 * t], s->x + 3 * s->tri[3 * t + 1], s->x + 3 * s->tri[3 * t + 2], c);
        double d2 = (c[0] - p[0]) * (c[0] - p[0]) + (c[1] - p[1]) * (c[1] - p[1]) + (c[2] - p[2]) * (c[2] - p[2]);
        if (d2 < best) {
          best = d2, q[0] = c[0], q[1] = c[1], q[2] = c[2];
          if (tri) *tri = t;
        }
      }
      continue;
    }
    int a = nd + 1, b = tt->right[nd]; /* the nearer child is searched first */
    if (box_dist2(tt->box + 6 * a, p) < box_dist2(tt->box + 6 * b, p)) a = b, b = nd + 1;
    stack[ns++] = a;
    stack[ns++] = b;
  }
  return best;
}

/* ---- weld ---- */

typedef struct {
  int64_t key[3];
  int head;
} weld_slot;

static uint64_t hash3(const int64_t *k) {
  uint64_t h = (uint64_t)k[0] * 0x9E3779B97F4A7C15ull;
  h ^= (uint64_t)k[1] * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
  h ^= (uint64_t)k[2] * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
  return h;
}

int ff_surface_weld(ff_surface *s, double rel_tol, int *nmerged, ff_ctx *ctx) {
  int err = FF_OK;
  int *rep = NULL, *next = NULL, *newid = NULL;
  weld_slot *tab = NULL;
  double *xn = NULL;
  int n = s->nvert;
  if (nmerged) *nmerged = 0;
  if (n == 0) return FF_OK;
  double bb[6];
  ff_surface_bbox(s, bb);
  double diag = sqrt((bb[3] - bb[0]) * (bb[3] - bb[0]) + (bb[4] - bb[1]) * (bb[4] - bb[1]) +
                     (bb[5] - bb[2]) * (bb[5] - bb[2]));
  double tol = rel_tol * diag, cell = tol > 0.0 ? tol : 1.0;
  size_t cap = 16;
  while (cap < 2 * (size_t)n) cap <<= 1;
  FF_CALLOC(ctx, rep, n);
  FF_CALLOC(ctx, next, n);
  FF_CALLOC(ctx, newid, n);
  FF_CALLOC(ctx, tab, cap);
  for (size_t i = 0; i < cap; i++) tab[i].head = -1;
  for (int v = 0; v < n; v++) {
    const double *p = s->x + 3 * v;
    int64_t k[3];
    for (int i = 0; i < 3; i++) k[i] = (int64_t)floor((p[i] - bb[i]) / cell);
    int best = -1;
    for (int dz = -1; dz <= 1; dz++)
      for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++) {
          int64_t q[3] = {k[0] + dx, k[1] + dy, k[2] + dz};
          size_t h = hash3(q) & (cap - 1);
          while (tab[h].head >= 0 && !(tab[h].key[0] == q[0] && tab[h].key[1] == q[1] && tab[h].key[2] == q[2]))
            h = (h + 1) & (cap - 1);
          for (int r = tab[h].head; r >= 0; r = next[r]) {
            const double *pr = s->x + 3 * r;
            double d2 = (p[0] - pr[0]) * (p[0] - pr[0]) + (p[1] - pr[1]) * (p[1] - pr[1]) + (p[2] - pr[2]) * (p[2] - pr[2]);
            if (d2 <= tol * tol && (best < 0 || r < best)) best = r;
          }
        }
    if (best >= 0) {
      rep[v] = best;
      continue;
    }
    rep[v] = v;
    size_t h = hash3(k) & (cap - 1);
    while (tab[h].head >= 0 && !(tab[h].key[0] == k[0] && tab[h].key[1] == k[1] && tab[h].key[2] == k[2]))
      h = (h + 1) & (cap - 1);
    if (tab[h].head < 0) memcpy(tab[h].key, k, sizeof(k));
    next[v] = tab[h].head; /* chains are short; order does not matter as the minimum is taken */
    tab[h].head = v;
  }
  /* Keep representatives that some triangle uses, in their original order. */
  for (int v = 0; v < n; v++) newid[v] = -1;
  for (int t = 0; t < 3 * s->ntri; t++) newid[rep[s->tri[t]]] = 0;
  int m = 0;
  for (int v = 0; v < n; v++)
    if (newid[v] == 0) newid[v] = m++;
  FF_CALLOC(ctx, xn, 3 * (size_t)m);
  for (int v = 0; v < n; v++)
    if (rep[v] == v && newid[v] >= 0) memcpy(xn + 3 * newid[v], s->x + 3 * v, 3 * sizeof(double));
  for (int t = 0; t < 3 * s->ntri; t++) s->tri[t] = newid[rep[s->tri[t]]];
  free(s->x);
  s->x = xn;
  xn = NULL;
  if (nmerged) *nmerged = n - m;
  s->nvert = m;
cleanup:
  free(rep);
  free(next);
  free(newid);
  free(tab);
  free(xn);
  return err;
}

/* ---- triangle pairs through a uniform grid ---- */

typedef struct {
  const double *p[3];
  int v[3];
  int set;
  double lo[3], hi[3];
} trirec;

static double orient3d(const double *a, const double *b, const double *c, const double *d) {
  double ad[3], bd[3], cd[3], n[3];
  for (int i = 0; i < 3; i++) ad[i] = a[i] - d[i], bd[i] = b[i] - d[i], cd[i] = c[i] - d[i];
  ffm_cross(bd, cd, n);
  return ffm_dot(ad, n);
}

/* Does segment pq cross triangle abc properly? Each orientation must be clear of zero by tol
 * (a volume, mm^3): a point within about tol / L^2 of a plane counts as on it, so that the
 * rounding of nearly coplanar triangles (a finely split scan in single precision far from the
 * origin) makes no crossing. Then *at = the crossing point. */
static int seg_tri(const double *p, const double *q, const double *a, const double *b, const double *c, double tol,
                   double *at) {
  double o1 = orient3d(a, b, c, p), o2 = orient3d(a, b, c, q);
  if (!((o1 > tol && o2 < -tol) || (o1 < -tol && o2 > tol))) return 0;
  double s1 = orient3d(p, q, a, b), s2 = orient3d(p, q, b, c), s3 = orient3d(p, q, c, a);
  if (!((s1 > tol && s2 > tol && s3 > tol) || (s1 < -tol && s2 < -tol && s3 < -tol))) return 0;
  double f = o1 / (o1 - o2);
  for (int i = 0; i < 3; i++) at[i] = p[i] + f * (q[i] - p[i]);
  return 1;
}

/* Non-coplanar triangles cross iff an edge of one crosses the other. The orientations' zero
 * band: 1e-3 L^3 for the longest edge L of the two (a point within about L / 1000 of a plane is
 * on it), and never below the rounding of the coordinates' magnitude X (1e-12 X L^2). */
static int tri_tri(const trirec *A, const trirec *B, double *at) {
  double L2 = 0, X = 0;
  const trirec *T[2] = {A, B};
  for (int t = 0; t < 2; t++)
    for (int e = 0; e < 3; e++) {
      const double *u = T[t]->p[e], *w = T[t]->p[(e + 1) % 3];
      const double d[3] = {w[0] - u[0], w[1] - u[1], w[2] - u[2]};
      L2 = fmax(L2, ffm_dot(d, d));
      X = fmax(X, fmax(fabs(u[0]), fmax(fabs(u[1]), fabs(u[2]))));
    }
  const double tol = fmax(1e-3 * L2 * sqrt(L2), 1e-12 * X * L2);
  for (int e = 0; e < 3; e++) {
    if (seg_tri(A->p[e], A->p[(e + 1) % 3], B->p[0], B->p[1], B->p[2], tol, at)) return 1;
    if (seg_tri(B->p[e], B->p[(e + 1) % 3], A->p[0], A->p[1], A->p[2], tol, at)) return 1;
  }
  return 0;
}

static int cmp_pair64(const void *a, const void *b) {
  const int64_t *x = a, *y = b;
  if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
  return (x[1] > y[1]) - (x[1] < y[1]);
}

/* Count crossing pairs among recs: within set 0 when self (skipping pairs that share a vertex),
 * else between set 0 and set 1. Pairs are visited once, in the first grid cell both occupy. */
static int grid_pairs(trirec *recs, int n, int self, int *count, double *first_at, ff_ctx *ctx) {
  int err = FF_OK;
  int64_t *cellrec = NULL;
  *count = 0;
  if (n < 2) return FF_OK;
  double lo[3], hi[3], sumlen = 0.0;
  for (int i = 0; i < 3; i++) lo[i] = recs[0].lo[i], hi[i] = recs[0].hi[i];
  for (int r = 0; r < n; r++) {
    for (int i = 0; i < 3; i++) {
      if (recs[r].lo[i] < lo[i]) lo[i] = recs[r].lo[i];
      if (recs[r].hi[i] > hi[i]) hi[i] = recs[r].hi[i];
    }
    double d = 0.0;
    for (int i = 0; i < 3; i++) d = fmax(d, recs[r].hi[i] - recs[r].lo[i]);
    sumlen += d;
  }
  double cell = 2.0 * sumlen / n;
  if (cell <= 0.0) cell = 1.0;
  int dim[3];
  double inv[3];
#define CELLIDX(r, i, side) \
  ((int)fmin(dim[i] - 1, fmax(0.0, floor(((side ? recs[r].hi[i] : recs[r].lo[i]) - lo[i]) * inv[i]))))
  size_t total = 0;
  /* A few triangles much larger than the mean would fill many cells: coarsen until the
   * triangle-cell pairs stay within a small multiple of the triangles. */
  for (;;) {
    for (int i = 0; i < 3; i++) {
      dim[i] = (int)((hi[i] - lo[i]) / cell) + 1;
      if (dim[i] > 200) dim[i] = 200;
      inv[i] = (hi[i] > lo[i]) ? dim[i] / (hi[i] - lo[i]) : 0.0;
    }
    total = 0;
    for (int r = 0; r < n; r++) {
      size_t c = 1;
      for (int i = 0; i < 3; i++) c *= (size_t)(CELLIDX(r, i, 1) - CELLIDX(r, i, 0) + 1);
      total += c;
    }
    if (total <= 32 * (size_t)n + 4096 || (dim[0] == 1 && dim[1] == 1 && dim[2] == 1)) break;
    cell *= 2.0;
  }
  FF_CALLOC(ctx, cellrec, 2 * total);
  size_t k = 0;
  for (int r = 0; r < n; r++) {
    int a[3], b[3];
    for (int i = 0; i < 3; i++) a[i] = CELLIDX(r, i, 0), b[i] = CELLIDX(r, i, 1);
    for (int z = a[2]; z <= b[2]; z++)
      for (int y = a[1]; y <= b[1]; y++)
        for (int x = a[0]; x <= b[0]; x++) {
          cellrec[2 * k] = ((int64_t)z * dim[1] + y) * dim[0] + x;
          cellrec[2 * k + 1] = r;
          k++;
        }
  }
  qsort(cellrec, total, 2 * sizeof(int64_t), cmp_pair64);
  for (size_t s0 = 0; s0 < total;) {
    size_t s1 = s0;
    while (s1 < total && cellrec[2 * s1] == cellrec[2 * s0]) s1++;
    int64_t cid = cellrec[2 * s0];
    for (size_t i = s0; i < s1; i++)
      for (size_t j = i + 1; j < s1; j++) {
        const trirec *A = &recs[cellrec[2 * i + 1]], *B = &recs[cellrec[2 * j + 1]];
        int ra = (int)cellrec[2 * i + 1], rb = (int)cellrec[2 * j + 1];
        if (self ? (A->set != 0 || B->set != 0) : (A->set == B->set)) continue;
        int overlap = 1;
        for (int d = 0; d < 3; d++)
          if (A->lo[d] > B->hi[d] || B->lo[d] > A->hi[d]) overlap = 0;
        if (!overlap) continue;
        /* visit in the first common cell only */
        int c[3];
        for (int d = 0; d < 3; d++) c[d] = CELLIDX(ra, d, 0) > CELLIDX(rb, d, 0) ? CELLIDX(ra, d, 0) : CELLIDX(rb, d, 0);
        if (((int64_t)c[2] * dim[1] + c[1]) * dim[0] + c[0] != cid) continue;
        if (self) {
          int shared = 0;
          for (int u = 0; u < 3; u++)
            for (int w = 0; w < 3; w++) shared |= A->v[u] == B->v[w];
          if (shared) continue;
        }
        double at[3];
        if (tri_tri(A, B, at)) {
          if (*count == 0 && first_at) memcpy(first_at, at, sizeof(at));
          (*count)++;
        }
      }
    s0 = s1;
  }
#undef CELLIDX
cleanup:
  free(cellrec);
  return err;
}

static void fill_rec(trirec *r, const ff_surface *s, int t, int set) {
  for (int k = 0; k < 3; k++) {
    r->v[k] = s->tri[3 * t + k];
    r->p[k] = s->x + 3 * r->v[k];
  }
  for (int i = 0; i < 3; i++) {
    r->lo[i] = fmin(r->p[0][i], fmin(r->p[1][i], r->p[2][i]));
    r->hi[i] = fmax(r->p[0][i], fmax(r->p[1][i], r->p[2][i]));
  }
  r->set = set;
}

/* ---- topology ---- */

static int uf_find(int *p, int a) {
  while (p[a] != a) a = p[a] = p[p[a]];
  return a;
}
static void uf_union(int *p, int a, int b) {
  a = uf_find(p, a), b = uf_find(p, b);
  if (a != b) p[a < b ? b : a] = a < b ? a : b;
}

static int cmp_edge(const void *a, const void *b) {
  const int *x = a, *y = b;
  for (int i = 0; i < 3; i++)
    if (x[i] != y[i]) return x[i] < y[i] ? -1 : 1;
  return 0;
}

static void centroid(const ff_surface *s, int t, double *c) {
  for (int i = 0; i < 3; i++)
    c[i] = (s->x[3 * s->tri[3 * t] + i] + s->x[3 * s->tri[3 * t + 1] + i] + s->x[3 * s->tri[3 * t + 2] + i]) / 3.0;
}

int ff_surface_check(const ff_surface *s, ff_surface_report *rep, ff_ctx *ctx) {
  int err = FF_OK;
  int *edge = NULL, *cpar = NULL, *tpar = NULL, *vroot = NULL;
  trirec *recs = NULL;
  memset(rep, 0, sizeof(*rep));
  rep->nvert = s->nvert;
  rep->ntri = s->ntri;
  if (s->ntri == 0) return FF_OK;
  int nt = s->ntri;
  /* Directed edges as (min, max, 2*tri + dir) sorted: equal keys are the uses of one edge. */
  FF_CALLOC(ctx, edge, 9 * (size_t)nt);
  for (int t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      int a = s->tri[3 * t + k], b = s->tri[3 * t + (k + 1) % 3];
      int *e = edge + 3 * (3 * t + k);
      e[0] = a < b ? a : b;
      e[1] = a < b ? b : a;
      e[2] = 2 * (3 * t + k) + (a < b ? 0 : 1);
    }
  qsort(edge, 3 * (size_t)nt, 3 * sizeof(int), cmp_edge);
  FF_CALLOC(ctx, cpar, 3 * (size_t)nt); /* corners 3t+k */
  FF_CALLOC(ctx, tpar, nt);
  for (int i = 0; i < 3 * nt; i++) cpar[i] = i;
  for (int t = 0; t < nt; t++) tpar[t] = t;
  for (int i = 0; i < 3 * nt;) {
    int j = i;
    while (j < 3 * nt && edge[3 * j] == edge[3 * i] && edge[3 * j + 1] == edge[3 * i + 1]) j++;
    int m = j - i;
    double mid[3];
    for (int d = 0; d < 3; d++) mid[d] = 0.5 * (s->x[3 * edge[3 * i] + d] + s->x[3 * edge[3 * i + 1] + d]);
    int fwd = 0;
    for (int q = i; q < j; q++) fwd += (edge[3 * q + 2] & 1) == 0;
    if (edge[3 * i] != edge[3 * i + 1] && 2 * fwd != m && rep->nunbalanced_edges++ == 0)
      memcpy(rep->unbalanced_at, mid, sizeof(mid));
    if (edge[3 * i] == edge[3 * i + 1]) {
      /* an edge from a vertex to itself: counted as a degenerate face below */
    } else if (m == 1) {
      if (rep->nboundary_edges++ == 0) memcpy(rep->boundary_at, mid, sizeof(mid));
    } else if (m > 2) {
      if (rep->nnonmanifold_edges++ == 0) memcpy(rep->nonmanifold_at, mid, sizeof(mid));
    } else {
      int h0 = edge[3 * i + 2], h1 = edge[3 * (i + 1) + 2];
      if ((h0 & 1) == (h1 & 1)) {
        if (rep->ninconsistent_edges++ == 0) memcpy(rep->inconsistent_at, mid, sizeof(mid));
      }
      int t0 = (h0 >> 1) / 3, t1 = (h1 >> 1) / 3;
      uf_union(tpar, t0, t1);
      /* join the corners of each end vertex across the edge (fan connectivity) */
      for (int end = 0; end < 2; end++) {
        int v = edge[3 * i + end], c0 = -1, c1 = -1;
        for (int q = 0; q < 3; q++) {
          if (s->tri[3 * t0 + q] == v) c0 = 3 * t0 + q;
          if (s->tri[3 * t1 + q] == v) c1 = 3 * t1 + q;
        }
        if (c0 >= 0 && c1 >= 0) uf_union(cpar, c0, c1);
      }
    }
    i = j;
  }
  /* A vertex whose corners fall into several fans is a pinch point. */
  FF_CALLOC(ctx, vroot, s->nvert);
  for (int v = 0; v < s->nvert; v++) vroot[v] = -1;
  for (int c = 0; c < 3 * nt; c++) {
    int v = s->tri[c], r = uf_find(cpar, c);
    if (vroot[v] == -1) vroot[v] = r;
    else if (vroot[v] != r && vroot[v] >= 0) {
      if (rep->nnonmanifold_verts++ == 0) memcpy(rep->nonmanifold_vert_at, s->x + 3 * v, 3 * sizeof(double));
      vroot[v] = -2; /* count each vertex once */
    }
  }
  for (int t = 0; t < nt; t++)
    if (uf_find(tpar, t) == t) rep->ncomponents++;
  /* Degenerate faces: repeated vertex, or area below 1e-10 of the squared longest edge. */
  for (int t = 0; t < nt; t++) {
    const int *tr = s->tri + 3 * t;
    int bad = tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2];
    if (!bad) {
      double lmax = 0.0;
      for (int k = 0; k < 3; k++) {
        double e[3];
        for (int d = 0; d < 3; d++) e[d] = s->x[3 * tr[(k + 1) % 3] + d] - s->x[3 * tr[k] + d];
        lmax = fmax(lmax, ffm_dot(e, e));
      }
      bad = tri_area(s->x, tr) <= 1e-10 * lmax;
    }
    if (bad && rep->ndegenerate++ == 0) centroid(s, t, rep->degenerate_at);
  }
  rep->volume = ff_surface_volume(s);
  rep->area = ff_surface_area(s);
  ff_surface_bbox(s, rep->bbox);
  rep->reversed = rep->ninconsistent_edges == 0 && rep->nboundary_edges == 0 && rep->nnonmanifold_edges == 0 &&
                  rep->volume < 0.0;
  FF_CALLOC(ctx, recs, nt);
  for (int t = 0; t < nt; t++) fill_rec(&recs[t], s, t, 0);
  FF_TRY(grid_pairs(recs, nt, 1, &rep->nself_intersections, rep->self_intersection_at, ctx));
cleanup:
  free(edge);
  free(cpar);
  free(tpar);
  free(vroot);
  free(recs);
  return err;
}

int ff_surface_validate(ff_surface *s, ff_surface_report *rep_out, ff_ctx *ctx) {
  int err = FF_OK;
  ff_surface_report rep;
  const char *nm = s->name ? s->name : "surface";
  FF_TRY(ff_surface_check(s, &rep, ctx));
  if (rep_out) *rep_out = rep;
  FF_CHECK(ctx, rep.ntri > 0, FF_ERR_INPUT, "%s: the surface has no triangles", nm);
  FF_CHECK(ctx, rep.nboundary_edges == 0, FF_ERR_INPUT,
           "%s: surface is not closed: %d boundary edges (edges of one triangle only), the first at (%.3f, %.3f, %.3f)",
           nm, rep.nboundary_edges, rep.boundary_at[0], rep.boundary_at[1], rep.boundary_at[2]);
  FF_CHECK(ctx, rep.nnonmanifold_edges == 0, FF_ERR_INPUT,
           "%s: surface is not manifold: %d edges shared by more than two triangles, the first at (%.3f, %.3f, %.3f)",
           nm, rep.nnonmanifold_edges, rep.nonmanifold_at[0], rep.nonmanifold_at[1], rep.nonmanifold_at[2]);
  FF_CHECK(ctx, rep.nnonmanifold_verts == 0, FF_ERR_INPUT,
           "%s: surface is not manifold: %d vertices where separate sheets touch, the first at (%.3f, %.3f, %.3f)", nm,
           rep.nnonmanifold_verts, rep.nonmanifold_vert_at[0], rep.nonmanifold_vert_at[1], rep.nonmanifold_vert_at[2]);
  FF_CHECK(ctx, rep.ndegenerate == 0, FF_ERR_INPUT,
           "%s: %d degenerate triangles (repeated vertex or zero area), the first at (%.3f, %.3f, %.3f)", nm,
           rep.ndegenerate, rep.degenerate_at[0], rep.degenerate_at[1], rep.degenerate_at[2]);
  FF_CHECK(ctx, rep.ninconsistent_edges == 0, FF_ERR_INPUT,
           "%s: inconsistently oriented triangles: %d edges are traversed in the same direction by both their "
           "triangles, the first at (%.3f, %.3f, %.3f)",
           nm, rep.ninconsistent_edges, rep.inconsistent_at[0], rep.inconsistent_at[1], rep.inconsistent_at[2]);
  FF_CHECK(ctx, rep.nself_intersections == 0, FF_ERR_INPUT,
           "%s: surface intersects itself: %d crossing triangle pairs, the first at (%.3f, %.3f, %.3f)", nm,
           rep.nself_intersections, rep.self_intersection_at[0], rep.self_intersection_at[1],
           rep.self_intersection_at[2]);
  if (rep.reversed) {
    ff_surface_flip(s);
    if (rep_out) rep_out->volume = -rep.volume;
    ff_log(ctx, FF_LOG_INFO, "%s: all triangles faced inward; flipped", nm);
  }
  FF_CHECK(ctx, fabs(rep.volume) > 0.0, FF_ERR_INPUT, "%s: the surface encloses no volume", nm);
cleanup:
  return err;
}

/* Triangles binned by their (y, z) box on a 2-D grid: the ray of ff_surface_winding runs along x,
 * so it meets only triangles listed in its point's cell, and a winding number costs the cell's
 * triangles instead of all of them (the same crossings, so the same number). */
typedef struct {
  double lo[2], cell;
  int n[2];
  int *start, *list; /* CSR: cell c holds list[start[c] .. start[c+1]) */
} wind_grid;

static void wind_grid_free(wind_grid *w) {
  free(w->start);
  free(w->list);
  memset(w, 0, sizeof(*w));
}

static void wind_cells(const wind_grid *w, const ff_surface *s, int t, int c0[2], int c1[2]) {
  for (int d = 0; d < 2; d++) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int k = 0; k < 3; k++) {
      double x = s->x[3 * s->tri[3 * t + k] + 1 + d];
      lo = fmin(lo, x), hi = fmax(hi, x);
    }
    c0[d] = (int)floor((lo - w->lo[d]) / w->cell), c1[d] = (int)floor((hi - w->lo[d]) / w->cell);
    if (c0[d] < 0) c0[d] = 0;
    if (c1[d] > w->n[d] - 1) c1[d] = w->n[d] - 1;
  }
}

static int wind_grid_build(const ff_surface *s, wind_grid *w, ff_ctx *ctx) {
  int err = FF_OK;
  memset(w, 0, sizeof(*w));
  double bb[6];
  ff_surface_bbox(s, bb);
  double dy = bb[4] - bb[1], dz = bb[5] - bb[2];
  /* about one cell per two triangles: a column then holds a few triangles per layer of surface;
   * at most 4096 cells a side */
  double ext[2] = {dy + 2e-9 * (1 + fabs(bb[1])), dz + 2e-9 * (1 + fabs(bb[2]))};
  w->cell = sqrt(fmax(ext[0] * ext[1], 1e-30) / fmax(0.5 * s->ntri, 1.0));
  w->cell = fmax(w->cell, fmax(ext[0], ext[1]) / 4095.0);
  if (!(w->cell > 0)) w->cell = 1.0;
  for (int d = 0; d < 2; d++) {
    w->lo[d] = bb[1 + d] - 1e-9 * (1 + fabs(bb[1 + d]));
    w->n[d] = (int)floor(ext[d] / w->cell) + 1;
  }
  size_t nc = (size_t)w->n[0] * w->n[1];
  FF_CALLOC(ctx, w->start, nc + 1);
  for (int t = 0; t < s->ntri; t++) {
    int c0[2], c1[2];
    wind_cells(w, s, t, c0, c1);
    for (int j = c0[1]; j <= c1[1]; j++)
      for (int i = c0[0]; i <= c1[0]; i++) w->start[(size_t)j * w->n[0] + i + 1]++;
  }
  for (size_t c = 0; c < nc; c++) w->start[c + 1] += w->start[c];
  FF_CALLOC(ctx, w->list, (size_t)w->start[nc] + 1);
  {
    int *fill = NULL;
    FF_CALLOC(ctx, fill, nc);
    for (int t = 0; t < s->ntri; t++) {
      int c0[2], c1[2];
      wind_cells(w, s, t, c0, c1);
      for (int j = c0[1]; j <= c1[1]; j++)
        for (int i = c0[0]; i <= c1[0]; i++) {
          size_t c = (size_t)j * w->n[0] + i;
          w->list[w->start[c] + fill[c]++] = t;
        }
    }
    free(fill);
  }
cleanup:
  if (err) wind_grid_free(w);
  return err;
}

static int wind_grid_winding(const ff_surface *s, const wind_grid *w, const double p[3]) {
  int i = (int)floor((p[1] - w->lo[0]) / w->cell), j = (int)floor((p[2] - w->lo[1]) / w->cell);
  if (i < 0 || j < 0 || i >= w->n[0] || j >= w->n[1]) return 0;
  size_t c = (size_t)j * w->n[0] + i;
  int wn = 0;
  for (int q = w->start[c]; q < w->start[c + 1]; q++) {
    const int *tr = s->tri + 3 * w->list[q];
    double xc;
    int sg = ffm_ray_cross(s->x + 3 * tr[0], s->x + 3 * tr[1], s->x + 3 * tr[2], p[1], p[2], &xc);
    if (sg && xc > p[0]) wn += sg;
  }
  return wn;
}

/* ff_surface_overlap with the (y, z) grids of a and b given. */
static int overlap_with(const ff_surface *a, const ff_surface *b, const wind_grid *wa, const wind_grid *wb,
                        ff_overlap_report *rep, ff_ctx *ctx) {
  int err = FF_OK;
  trirec *recs = NULL;
  memset(rep, 0, sizeof(*rep));
  double ba[6], bb[6], lo[3], hi[3];
  ff_surface_bbox(a, ba);
  ff_surface_bbox(b, bb);
  for (int i = 0; i < 3; i++) {
    lo[i] = fmax(ba[i], bb[i]);
    hi[i] = fmin(ba[3 + i], bb[3 + i]);
    if (lo[i] > hi[i]) return FF_OK; /* disjoint boxes */
  }
  for (int pass = 0; pass < 2; pass++) {
    const ff_surface *p = pass ? b : a, *q = pass ? a : b;
    const wind_grid *wg = pass ? wa : wb;
    for (int v = 0; v < p->nvert; v++) {
      const double *x = p->x + 3 * v;
      if (x[0] < lo[0] || x[1] < lo[1] || x[2] < lo[2] || x[0] > hi[0] || x[1] > hi[1] || x[2] > hi[2]) continue;
      if (wind_grid_winding(q, wg, x) != 0 && rep->nverts_inside++ == 0) memcpy(rep->vert_at, x, 3 * sizeof(double));
    }
  }
  FF_CALLOC(ctx, recs, (size_t)a->ntri + b->ntri);
  int n = 0;
  for (int pass = 0; pass < 2; pass++) {
    const ff_surface *p = pass ? b : a;
    for (int t = 0; t < p->ntri; t++) {
      fill_rec(&recs[n], p, t, pass);
      int in = 1;
      for (int i = 0; i < 3; i++)
        if (recs[n].lo[i] > hi[i] || recs[n].hi[i] < lo[i]) in = 0;
      n += in;
    }
  }
  FF_TRY(grid_pairs(recs, n, 0, &rep->ncrossing, rep->crossing_at, ctx));
cleanup:
  free(recs);
  return err;
}

int ff_surface_overlap(const ff_surface *a, const ff_surface *b, ff_overlap_report *rep, ff_ctx *ctx) {
  int err = FF_OK;
  wind_grid wa = {0}, wb = {0};
  memset(rep, 0, sizeof(*rep));
  double ba[6], bb[6];
  ff_surface_bbox(a, ba);
  ff_surface_bbox(b, bb);
  for (int i = 0; i < 3; i++)
    if (fmax(ba[i], bb[i]) > fmin(ba[3 + i], bb[3 + i])) return FF_OK; /* disjoint boxes */
  FF_TRY(wind_grid_build(a, &wa, ctx));
  FF_TRY(wind_grid_build(b, &wb, ctx));
  FF_TRY(overlap_with(a, b, &wa, &wb, rep, ctx));
cleanup:
  wind_grid_free(&wa);
  wind_grid_free(&wb);
  return err;
}

int ff_surfaces_validate(int n, ff_surface *s, ff_ctx *ctx) {
  int err = FF_OK;
  for (int i = 0; i < n; i++) FF_TRY(ff_surface_validate(&s[i], NULL, ctx));
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      ff_overlap_report o;
      FF_TRY(ff_surface_overlap(&s[i], &s[j], &o, ctx));
      const char *ni = s[i].name ? s[i].name : "surface", *nj = s[j].name ? s[j].name : "surface";
      FF_CHECK(ctx, o.nverts_inside == 0 && o.ncrossing == 0, FF_ERR_INPUT,
               "%s and %s overlap: %d vertices of one lie inside the other (the first at (%.3f, %.3f, %.3f)) and %d "
               "triangle pairs cross (the first at (%.3f, %.3f, %.3f))",
               ni, nj, o.nverts_inside, o.vert_at[0], o.vert_at[1], o.vert_at[2], o.ncrossing, o.crossing_at[0],
               o.crossing_at[1], o.crossing_at[2]);
    }
cleanup:
  return err;
}

/* ff_surface_distance with the trees of a and b given. */
static void distance_with(const ff_surface *a, const ff_surface *b, const ffm_tritree *ta, const ffm_tritree *tb,
                          double cap, double *dist, double pa[3], double pb[3]) {
  *dist = cap;
  double ba[6], bb[6], gap2 = 0;
  ff_surface_bbox(a, ba);
  ff_surface_bbox(b, bb);
  for (int d = 0; d < 3; d++) {
    double g = fmax(0.0, fmax(ba[d] - bb[3 + d], bb[d] - ba[3 + d]));
    gap2 += g * g;
  }
  if (gap2 >= cap * cap) return; /* the boxes alone are that far apart */
  /* The closest pair of points has a vertex at one end, or crosses two edges; the vertices of
   * each against the other's triangles find the first kind exactly and the second to within the
   * triangles' size, enough for a joint space. */
  double best = cap * cap;
  for (int pass = 0; pass < 2; pass++) {
    const ff_surface *p = pass ? b : a;
    const ffm_tritree *t = pass ? ta : tb;
    const double *ob = pass ? ba : bb; /* the other's box: a vertex farther from it than the best cannot do better */
    for (int v = 0; v < p->nvert; v++) {
      const double *x = p->x + 3 * v;
      double o2 = 0;
      for (int d = 0; d < 3; d++) {
        double g = fmax(0.0, fmax(ob[d] - x[d], x[d] - ob[3 + d]));
        o2 += g * g;
      }
      if (o2 >= best) continue;
      double q[3];
      double d2 = ffm_tritree_closest(t, x, best, q);
      if (d2 < best) {
        best = d2;
        if (pa && pb) {
          memcpy(pass ? pb : pa, x, 3 * sizeof(double));
          memcpy(pass ? pa : pb, q, 3 * sizeof(double));
        }
      }
    }
  }
  *dist = sqrt(best);
}

int ff_surface_distance(const ff_surface *a, const ff_surface *b, double cap, double *dist, double pa[3], double pb[3],
                        ff_ctx *ctx) {
  int err = FF_OK;
  ffm_tritree ta = {0}, tb = {0};
  FF_TRY(ffm_tritree_build(&ta, a, ctx));
  FF_TRY(ffm_tritree_build(&tb, b, ctx));
  distance_with(a, b, &ta, &tb, cap, dist, pa, pb);
cleanup:
  ffm_tritree_free(&ta);
  ffm_tritree_free(&tb);
  return err;
}

int ff_surfaces_pairs(int n, const ff_surface *s, const double *cap, ff_pair_report *out, ff_ctx *ctx) {
  int err = FF_OK;
  wind_grid *wg = NULL;
  ffm_tritree *tt = NULL;
  FF_CALLOC(ctx, wg, n + 1);
  FF_CALLOC(ctx, tt, n + 1);
  for (int i = 0; i < n; i++) FF_TRY(wind_grid_build(&s[i], &wg[i], ctx));
  for (int i = 0; i < n; i++) FF_TRY(ffm_tritree_build(&tt[i], &s[i], ctx));
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      ff_pair_report *r = &out[(size_t)i * n + j];
      memset(r, 0, sizeof(*r));
      FF_TRY(overlap_with(&s[i], &s[j], &wg[i], &wg[j], &r->overlap, ctx));
      r->dist = 0;
      if (r->overlap.nverts_inside || r->overlap.ncrossing) continue;
      distance_with(&s[i], &s[j], &tt[i], &tt[j], cap[(size_t)i * n + j], &r->dist, r->pa, r->pb);
    }
cleanup:
  for (int i = 0; wg && i < n; i++) wind_grid_free(&wg[i]);
  for (int i = 0; tt && i < n; i++) ffm_tritree_free(&tt[i]);
  free(wg);
  free(tt);
  return err;
}

void ff_surface_long_axis(const ff_surface *s, double e[3]) {
  double c[3] = {0, 0, 0}, C[9] = {0};
  for (int v = 0; v < s->nvert; v++)
    for (int i = 0; i < 3; i++) c[i] += s->x[3 * v + i] / s->nvert;
  for (int v = 0; v < s->nvert; v++)
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) C[3 * i + j] += (s->x[3 * v + i] - c[i]) * (s->x[3 * v + j] - c[j]);
  e[0] = 1, e[1] = 0.3, e[2] = 0.1; /* power iteration: the largest eigenvalue's vector */
  for (int it = 0; it < 200; it++) {
    double f[3];
    for (int i = 0; i < 3; i++) f[i] = C[3 * i] * e[0] + C[3 * i + 1] * e[1] + C[3 * i + 2] * e[2];
    double n = sqrt(ffm_dot(f, f));
    if (!(n > 0) || !isfinite(n)) break;
    for (int i = 0; i < 3; i++) e[i] = f[i] / n;
  }
}

/* Volume, volume centroid and volume covariance C = (1/V) int (x - c)(x - c)^T dV of a closed
 * surface (divergence theorem over the tetrahedra from a reference point, the vertex mean). */
void ff_surface_volume_moments(const ff_surface *s, double c[3], double *vol, double C[9]) {
  double r[3] = {0, 0, 0}, V = 0, m1[3] = {0, 0, 0}, m2[9] = {0};
  for (int v = 0; v < s->nvert; v++)
    for (int i = 0; i < 3; i++) r[i] += s->x[3 * v + i] / (s->nvert ? s->nvert : 1);
  for (int k = 0; k < s->ntri; k++) {
    double p[3][3];
    for (int j = 0; j < 3; j++)
      for (int i = 0; i < 3; i++) p[j][i] = s->x[3 * s->tri[3 * k + j] + i] - r[i];
    const double *a = p[0], *b = p[1], *d = p[2];
    double v = (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) + a[2] * (b[0] * d[1] - b[1] * d[0])) / 6;
    V += v;
    double sum[3];
    for (int i = 0; i < 3; i++) sum[i] = a[i] + b[i] + d[i], m1[i] += v * sum[i] / 4;
    /* int x x^T over the tetrahedron (0, a, b, d) = v / 20 (a a^T + b b^T + d d^T + s s^T) */
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) m2[3 * i + j] += v / 20 * (a[i] * a[j] + b[i] * b[j] + d[i] * d[j] + sum[i] * sum[j]);
  }
  for (int i = 0; i < 3; i++) c[i] = V != 0 ? m1[i] / V : 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) C[3 * i + j] = V != 0 ? m2[3 * i + j] / V - c[i] * c[j] : 0;
  for (int i = 0; i < 3; i++) c[i] += r[i];
  *vol = V;
}

