/* Cutting a closed surface by a plane (virtual surgery: an amputation, a ray resection): the
 * triangles on the kept side are kept, those across the plane are split at their edges'
 * crossings, and each loop of the section is closed by a flat cap triangulated by ear clipping
 * in the plane. The result is again closed and outward; ff_surface_validate checks it like any
 * imported bone. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/mesh.h"
#include "mesh/mesh_internal.h"

/* An edge of the input by its two vertex indices, lower first. */
typedef struct {
  int a, b;
} edge_key;

static int key_cmp(const void *p, const void *q) {
  const edge_key *x = p, *y = q;
  if (x->a != y->a) return x->a < y->a ? -1 : 1;
  return (x->b > y->b) - (x->b < y->b);
}

static int key_find(const edge_key *k, int n, int a, int b) {
  edge_key want = {a < b ? a : b, a < b ? b : a};
  const edge_key *hit = bsearch(&want, k, (size_t)n, sizeof(*k), key_cmp);
  return hit ? (int)(hit - k) : -1;
}

/* Twice the signed area of the triangle (p, q, r) of 2-D points. */
static double area2(const double *p, const double *q, const double *r) {
  return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
}

/* 1 if point s lies inside or on the triangle (p, q, r) (counter-clockwise). */
static int in_triangle(const double *p, const double *q, const double *r, const double *s) {
  return area2(p, q, s) >= 0 && area2(q, r, s) >= 0 && area2(r, p, s) >= 0;
}

/* Ear clipping of one counter-clockwise loop of m points (2-D coordinates uv, vertex ids id);
 * the triangles are appended to tri (3 ids each, *nt of them). Returns 0, or -1 if the loop is
 * not a simple polygon (no ear can be found). */
static int ear_clip(const double *uv, const int *id, int m, int *idx, int *tri, int *nt) {
  for (int i = 0; i < m; i++) idx[i] = i;
  int n = m;
  while (n > 3) {
    int best = -1;
    double best_a = -1;
    for (int i = 0; i < n; i++) {
      const double *p = uv + 2 * idx[(i + n - 1) % n], *q = uv + 2 * idx[i], *r = uv + 2 * idx[(i + 1) % n];
      double a = area2(p, q, r);
      if (!(a > 0)) continue;
      int inside = 0;
      for (int j = 0; j < n && !inside; j++) {
        int k = idx[j];
        if (j == i || j == (i + n - 1) % n || j == (i + 1) % n) continue;
        const double *s = uv + 2 * k;
        /* a repeated position (a loop touching itself) does not block the ear */
        if ((s[0] == p[0] && s[1] == p[1]) || (s[0] == r[0] && s[1] == r[1])) continue;
        inside = in_triangle(p, q, r, s);
      }
      if (inside) continue;
      /* the fattest ear first keeps the cap's triangles well shaped */
      double l = hypot(r[0] - p[0], r[1] - p[1]);
      double shape = a / (l * l + DBL_MIN);
      if (shape > best_a) best_a = shape, best = i;
    }
    if (best < 0) return -1;
    int *t = tri + 3 * (*nt)++;
    t[0] = id[idx[(best + n - 1) % n]];
    t[1] = id[idx[best]];
    t[2] = id[idx[(best + 1) % n]];
    memmove(idx + best, idx + best + 1, (size_t)(n - best - 1) * sizeof(int));
    n--;
  }
  if (!(area2(uv + 2 * idx[0], uv + 2 * idx[1], uv + 2 * idx[2]) > 0)) return -1;
  int *t = tri + 3 * (*nt)++;
  t[0] = id[idx[0]], t[1] = id[idx[1]], t[2] = id[idx[2]];
  return 0;
}

int ff_surface_clip(const ff_surface *s, const double normal[3], double d, ff_surface *out, int *state,
                    ff_ctx *ctx) {
  int err = FF_OK, nkey = 0, nt = 0, nv = 0;
  double *sd = NULL, *x = NULL, *uv = NULL;
  int *vmap = NULL, *tri = NULL, *next = NULL, *prev = NULL, *seen = NULL, *loop = NULL, *idx = NULL;
  int *lid = NULL;
  edge_key *key = NULL;
  const char *name = s->name ? s->name : "surface";
  ff_surface_init(out);
  *state = 0;
  double nn = sqrt(ffm_dot(normal, normal));
  FF_CHECK(ctx, nn > 0 && isfinite(nn), FF_ERR_INPUT, "cutting %s: the plane's normal is zero", name);
  double n[3] = {normal[0] / nn, normal[1] / nn, normal[2] / nn};
  d /= nn;
  double bb[6];
  ff_surface_bbox(s, bb);
  const double diag = sqrt((bb[3] - bb[0]) * (bb[3] - bb[0]) + (bb[4] - bb[1]) * (bb[4] - bb[1]) +
                           (bb[5] - bb[2]) * (bb[5] - bb[2]));
  /* No vertex on the plane: the plane moves by a tiny fraction of the size towards the kept side
   * until none is (every crossing is then strictly inside its edge). */
  const double tol = 1e-9 * (diag + 1.0);
  FF_CALLOC(ctx, sd, s->nvert);
  int nkept = 0;
  for (int attempt = 0;; attempt++) {
    int close = 0;
    nkept = 0;
    for (int v = 0; v < s->nvert; v++) {
      sd[v] = ffm_dot(n, s->x + 3 * v) - d;
      close |= fabs(sd[v]) < tol;
      nkept += sd[v] < 0;
    }
    if (!close) break;
    FF_CHECK(ctx, attempt < 20, FF_ERR_INTERNAL, "cutting %s: vertices stay on the plane", name);
    d -= 7.3 * tol;
  }
  if (nkept == s->nvert) {
    FF_TRY(ff_surface_copy(s, out, ctx));
    goto cleanup;
  }
  if (nkept == 0) {
    *state = -1;
    goto cleanup;
  }
  *state = 1;
  /* The edges the plane crosses, each once, sorted: crossing vertex k is key[k]'s. */
  FF_CALLOC(ctx, key, 3 * (size_t)s->ntri);
  for (int t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++) {
      int a = s->tri[3 * t + e], b = s->tri[3 * t + (e + 1) % 3];
      if ((sd[a] < 0) != (sd[b] < 0)) key[nkey++] = (edge_key){a < b ? a : b, a < b ? b : a};
    }
  qsort(key, (size_t)nkey, sizeof(*key), key_cmp);
  int nu = 0;
  for (int k = 0; k < nkey; k++)
    if (nu == 0 || key_cmp(&key[nu - 1], &key[k])) key[nu++] = key[k];
  nkey = nu;
  /* Vertices: the kept ones in their order, then the crossings. */
  FF_CALLOC(ctx, vmap, s->nvert);
  FF_CALLOC(ctx, x, 3 * ((size_t)nkept + nkey));
  for (int v = 0; v < s->nvert; v++) {
    vmap[v] = -1;
    if (sd[v] < 0) {
      memcpy(x + 3 * nv, s->x + 3 * v, 3 * sizeof(double));
      vmap[v] = nv++;
    }
  }
  const int c0 = nv;
  for (int k = 0; k < nkey; k++) {
    const double *p = s->x + 3 * key[k].a, *q = s->x + 3 * key[k].b;
    double t = sd[key[k].a] / (sd[key[k].a] - sd[key[k].b]);
    for (int i = 0; i < 3; i++) x[3 * nv + i] = p[i] + t * (q[i] - p[i]);
    nv++;
  }
  /* Triangles: at most two per input triangle, plus the caps (at most nkey - 2 per loop). */
  FF_CALLOC(ctx, tri, 3 * (2 * (size_t)s->ntri + nkey));
  FF_CALLOC(ctx, next, nkey);
  FF_CALLOC(ctx, prev, nkey);
  for (int k = 0; k < nkey; k++) next[k] = prev[k] = -1;
  for (int t = 0; t < s->ntri; t++) {
    const int *v = s->tri + 3 * t;
    int kept = (sd[v[0]] < 0) + (sd[v[1]] < 0) + (sd[v[2]] < 0);
    if (kept == 0) continue;
    if (kept == 3) {
      for (int i = 0; i < 3; i++) tri[3 * nt + i] = vmap[v[i]];
      nt++;
      continue;
    }
    /* Rotate so that v[r] is the odd one out: the single kept vertex (kept 1) or the single
     * vertex beyond (kept 2); the order (and so the orientation) is preserved. */
    int r = 0;
    for (int i = 0; i < 3; i++)
      if ((sd[v[i]] < 0) == (kept == 1)) r = i;
    int a = v[r], b = v[(r + 1) % 3], c = v[(r + 2) % 3];
    int cab = key_find(key, nkey, a, b), cca = key_find(key, nkey, c, a), from, to;
    if (kept == 1) { /* a kept: (a, c_ab, c_ca); its new edge runs c_ab -> c_ca */
      int *q = tri + 3 * nt++;
      q[0] = vmap[a], q[1] = c0 + cab, q[2] = c0 + cca;
      from = cab, to = cca;
    } else { /* a beyond: (b, c, c_ca, c_ab); its new edge runs c_ca -> c_ab */
      int *q = tri + 3 * nt++;
      q[0] = vmap[b], q[1] = vmap[c], q[2] = c0 + cca;
      q = tri + 3 * nt++;
      q[0] = vmap[b], q[1] = c0 + cca, q[2] = c0 + cab;
      from = cca, to = cab;
    }
    /* the cap runs along the new edge the other way */
    FF_CHECK(ctx, next[to] < 0 && prev[from] < 0, FF_ERR_INPUT,
             "cutting %s: the section is not a set of simple loops (the surface is not a closed manifold there, "
             "near (%.3f, %.3f, %.3f))",
             name, x[3 * (c0 + to)], x[3 * (c0 + to) + 1], x[3 * (c0 + to) + 2]);
    next[to] = from;
    prev[from] = to;
  }
  /* A basis of the plane with u x w = n: a counter-clockwise cap in (u, w) faces +n, outwards. */
  double u[3], w[3], a0[3] = {1, 0, 0};
  if (fabs(n[0]) > 0.9) a0[0] = 0, a0[1] = 1;
  ffm_cross(n, a0, u);
  double un = sqrt(ffm_dot(u, u));
  for (int i = 0; i < 3; i++) u[i] /= un;
  ffm_cross(n, u, w);
  FF_CALLOC(ctx, seen, nkey);
  FF_CALLOC(ctx, loop, nkey);
  FF_CALLOC(ctx, lid, nkey);
  FF_CALLOC(ctx, idx, nkey);
  FF_CALLOC(ctx, uv, 2 * (size_t)nkey);
  for (int k0 = 0; k0 < nkey; k0++) {
    if (seen[k0]) continue;
    int m = 0, k = k0;
    do {
      FF_CHECK(ctx, k >= 0 && !seen[k], FF_ERR_INPUT,
               "cutting %s: a section loop does not close (the surface is open or not manifold near (%.3f, %.3f, %.3f))",
               name, x[3 * (c0 + k0)], x[3 * (c0 + k0) + 1], x[3 * (c0 + k0) + 2]);
      seen[k] = 1;
      loop[m++] = k;
      k = next[k];
    } while (k != k0);
    double area = 0;
    for (int i = 0; i < m; i++) {
      const double *p = x + 3 * (c0 + loop[i]);
      uv[2 * i] = ffm_dot(p, u), uv[2 * i + 1] = ffm_dot(p, w);
      lid[i] = c0 + loop[i];
    }
    for (int i = 0; i < m; i++) {
      const double *p = uv + 2 * i, *q = uv + 2 * ((i + 1) % m);
      area += p[0] * q[1] - p[1] * q[0];
    }
    FF_CHECK(ctx, m >= 3 && area > 0, FF_ERR_INPUT,
             "cutting %s: the section near (%.3f, %.3f, %.3f) has a hole or is reversed (a hollow bone cannot be "
             "capped); choose another plane",
             name, x[3 * (c0 + k0)], x[3 * (c0 + k0) + 1], x[3 * (c0 + k0) + 2]);
    FF_CHECK(ctx, ear_clip(uv, lid, m, idx, tri, &nt) == 0, FF_ERR_INPUT,
             "cutting %s: the section loop near (%.3f, %.3f, %.3f) crosses itself and cannot be capped; choose "
             "another plane",
             name, x[3 * (c0 + k0)], x[3 * (c0 + k0) + 1], x[3 * (c0 + k0) + 2]);
  }
  FF_TRY(ff_surface_set(out, s->name, nv, x, nt, tri, ctx));
cleanup:
  if (err) ff_surface_free(out);
  free(sd);
  free(x);
  free(uv);
  free(vmap);
  free(tri);
  free(next);
  free(prev);
  free(seen);
  free(loop);
  free(lid);
  free(idx);
  free(key);
  return err;
}
