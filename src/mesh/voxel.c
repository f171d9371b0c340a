/* The voxel hex8 mesher: bones by voxel-centre inclusion, bones kept one voxel apart, cartilage
 * in the joint space of each articulation, the plantar fat pad inside its smooth skin (skin.c), then
 * one hex8 per voxel (smoothed in smooth.c, graded in quality.c). See docs/mesher.md.
 *
 * Every stage is deterministic: parallel loops only write their own voxels or columns, and
 * every choice (which bone keeps a contested voxel, which component survives) is made by a
 * fixed rule on counts and indices, never by thread order. */
#include "footfe/mesh.h"
#include "mesh/mesh_internal.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ff_mesh_opts_default(ff_mesh_opts *o) {
  memset(o, 0, sizeof(*o));
  o->h = FF_MESH_DEFAULT_H;
  o->z_ground = 0.0;
  o->cartilage_slack = -1.0; /* = h */
  o->cartilage_max_gap = FF_CARTILAGE_MAX_GAP;
  o->fatpad_margin = 4.0;
  o->fatpad_xrange[0] = -HUGE_VAL;
  o->fatpad_xrange[1] = HUGE_VAL;
  o->fatpad_blur = 2;
  o->fatpad_project = 1;
  o->smooth_iters = 6;
  o->smooth_lambda = 0.5;
  o->smooth_mu = -0.53;
  o->min_scaled_jacobian = 0.3;
  o->project_bones = 1;
  o->project_rounds = 1;
  o->keep_fragments = 0;
  o->check_surfaces = 1;
  o->parallel_min = 4000000;
}

void ff_hexmesh_init(ff_hexmesh *m) { memset(m, 0, sizeof(*m)); }

void ff_hexmesh_free(ff_hexmesh *m) {
  if (!m) return;
  free(m->x);
  free(m->x0);
  free(m->node_flags);
  free(m->node_bone);
  free(m->hex);
  free(m->tissue);
  free(m->owner);
  free(m->ijk);
  ff_hexmesh_stats *s = &m->stats;
  free(s->nhex_bone);
  free(s->nhex_art);
  free(s->bone_volume_surface);
  free(s->bone_volume_voxel);
  free(s->bone_volume_mesh);
  free(s->bone_demoted);
  free(s->bone_fragments);
  free(s->bone_bridge);
  free(s->bone_components);
  free(s->art_gap_vox);
  free(s->art_components);
  memset(m, 0, sizeof(*m));
}

typedef ffm_grid grid;

static inline size_t vid(const grid *g, int i, int j, int k) { return ffm_vid(g, i, j, k); }

static const char *bone_name(const ff_mesh_input *in, int b) {
  if (in->bone_name && in->bone_name[b]) return in->bone_name[b];
  if (in->bone[b].name) return in->bone[b].name;
  return "bone";
}

/* ---- voxelisation: per grid column along x, the signed crossings of the exact ray ---- */

typedef struct {
  double x;
  int s;
} crossing;

static int cmp_crossing(const void *a, const void *b) {
  const crossing *p = a, *q = b;
  if (p->x != q->x) return p->x < q->x ? -1 : 1;
  return (p->s > q->s) - (p->s < q->s);
}

static int voxelise_bone(grid *g, const ff_surface *s, int b, int *noverlap, ff_ctx *ctx) {
  int err = FF_OK;
  int *cnt = NULL;
  size_t *start = NULL;
  crossing *cr = NULL;
  double bb[6];
  ff_surface_bbox(s, bb);
  int lo[3], hi[3];
  for (int d = 0; d < 3; d++) {
    lo[d] = (int)floor((bb[d] - g->o[d]) / g->h - 0.5);
    hi[d] = (int)ceil((bb[3 + d] - g->o[d]) / g->h - 0.5);
    if (lo[d] < 0) lo[d] = 0;
    if (hi[d] > g->n[d] - 1) hi[d] = g->n[d] - 1;
    if (lo[d] > hi[d]) return FF_OK;
  }
  int nj = hi[1] - lo[1] + 1, nk = hi[2] - lo[2] + 1;
  size_t ncol = (size_t)nj * nk;
  FF_CALLOC(ctx, cnt, ncol);
  FF_CALLOC(ctx, start, ncol + 1);
  /* Two passes over the triangles: count, then fill the crossings of each column. */
  for (int pass = 0; pass < 2; pass++) {
    if (pass == 1) {
      for (size_t c = 0; c < ncol; c++) start[c + 1] = start[c] + cnt[c], cnt[c] = 0;
      FF_CALLOC(ctx, cr, start[ncol]);
    }
    for (int t = 0; t < s->ntri; t++) {
      const double *p0 = s->x + 3 * s->tri[3 * t], *p1 = s->x + 3 * s->tri[3 * t + 1], *p2 = s->x + 3 * s->tri[3 * t + 2];
      double ylo = fmin(p0[1], fmin(p1[1], p2[1])), yhi = fmax(p0[1], fmax(p1[1], p2[1]));
      double zlo = fmin(p0[2], fmin(p1[2], p2[2])), zhi = fmax(p0[2], fmax(p1[2], p2[2]));
      int j0 = (int)floor((ylo - g->o[1]) / g->h - 0.5), j1 = (int)ceil((yhi - g->o[1]) / g->h - 0.5);
      int k0 = (int)floor((zlo - g->o[2]) / g->h - 0.5), k1 = (int)ceil((zhi - g->o[2]) / g->h - 0.5);
      if (j0 < lo[1]) j0 = lo[1];
      if (k0 < lo[2]) k0 = lo[2];
      if (j1 > hi[1]) j1 = hi[1];
      if (k1 > hi[2]) k1 = hi[2];
      for (int k = k0; k <= k1; k++)
        for (int j = j0; j <= j1; j++) {
          double u = g->o[1] + (j + 0.5) * g->h, v = g->o[2] + (k + 0.5) * g->h, xc;
          int sg = ffm_ray_cross(p0, p1, p2, u, v, &xc);
          if (!sg) continue;
          size_t c = (size_t)(k - lo[2]) * nj + (j - lo[1]);
          if (pass == 1) cr[start[c] + cnt[c]] = (crossing){xc, sg};
          cnt[c]++;
        }
    }
  }
  int nov = 0;
#pragma omp parallel for schedule(static) reduction(+ : nov) num_threads(ffm_threads(ctx)) if (start[ncol] > g->par_min / 8)
  for (long c = 0; c < (long)ncol; c++) {
    int j = lo[1] + (int)(c % nj), k = lo[2] + (int)(c / nj);
    crossing *q = cr + start[c];
    int m = (int)(start[c + 1] - start[c]);
    if (m == 0) continue;
    qsort(q, m, sizeof(*q), cmp_crossing);
    /* winding(xc) = sum of the signs of crossings beyond xc = total - prefix */
    int total = 0;
    for (int r = 0; r < m; r++) total += q[r].s;
    int r = 0, prefix = 0;
    for (int i = lo[0]; i <= hi[0]; i++) {
      double xc = g->o[0] + (i + 0.5) * g->h;
      while (r < m && q[r].x <= xc) prefix += q[r++].s;
      if (total - prefix > 0) {
        size_t v = vid(g, i, j, k);
        if (g->lab[v] == FFM_EMPTY) g->lab[v] = b;
        else nov++;
      }
    }
  }
  *noverlap += nov;
cleanup:
  free(cnt);
  free(start);
  free(cr);
  return err;
}

/* ---- connected components of equal labels (6-connectivity) ---- */

/* comp[v] = component id (-1 for voxels not accepted by want()); size[] of each. Components are
 * numbered in scan order, so the numbering is deterministic. */
static int label_components(const grid *g, const int *lab, int want_lo, int want_hi, int *comp, int **size_out,
                            int *ncomp_out, ff_ctx *ctx) {
  int err = FF_OK;
  size_t *queue = NULL;
  int *size = NULL, cap = 64, nc = 0;
  FF_CALLOC(ctx, queue, g->nvox);
  FF_CALLOC(ctx, size, cap);
  for (size_t v = 0; v < g->nvox; v++) comp[v] = -1;
  for (size_t v0 = 0; v0 < g->nvox; v0++) {
    int l = lab[v0];
    if (l < want_lo || l > want_hi || comp[v0] >= 0) continue;
    if (nc == cap) {
      int *ns = realloc(size, 2 * (size_t)cap * sizeof(int));
      FF_CHECK(ctx, ns != NULL, FF_ERR_MEMORY, "out of memory (components)");
      size = ns;
      cap *= 2;
    }
    size_t qh = 0, qt = 0;
    queue[qt++] = v0;
    comp[v0] = nc;
    while (qh < qt) {
      size_t v = queue[qh++];
      int i = (int)(v % g->n[0]), j = (int)((v / g->n[0]) % g->n[1]), k = (int)(v / ((size_t)g->n[0] * g->n[1]));
      const int nb[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
      for (int f = 0; f < 6; f++) {
        int a = i + nb[f][0], b = j + nb[f][1], c = k + nb[f][2];
        if (a < 0 || b < 0 || c < 0 || a >= g->n[0] || b >= g->n[1] || c >= g->n[2]) continue;
        size_t w = vid(g, a, b, c);
        if (comp[w] < 0 && lab[w] == l) {
          comp[w] = nc;
          queue[qt++] = w;
        }
      }
    }
    size[nc++] = (int)qt;
  }
  *size_out = size;
  size = NULL;
  *ncomp_out = nc;
cleanup:
  free(queue);
  free(size);
  return err;
}

/* Face-connected pieces of each bone: fragments[b] = their number; all but the largest are
 * emptied unless keep; *missing = the first bone left without any voxel, or -1. Bones with
 * skip[b] (skip may be NULL) are left as they are (fragments[b] untouched). */
static int keep_largest_pieces(grid *g, int nb, int keep, const int *skip, int *fragments, int *missing, ff_ctx *ctx) {
  int err = FF_OK;
  int *comp = NULL, *csize = NULL, *best = NULL, *cbone = NULL, ncomp = 0;
  FF_CALLOC(ctx, comp, g->nvox);
  FF_TRY(label_components(g, g->lab, 0, nb - 1, comp, &csize, &ncomp, ctx));
  FF_CALLOC(ctx, best, nb);
  FF_CALLOC(ctx, cbone, (size_t)ncomp + 1);
  for (int b = 0; b < nb; b++) best[b] = -1;
  for (int c = 0; c < ncomp; c++) cbone[c] = -1;
  for (size_t v = 0; v < g->nvox; v++) /* the first voxel of each component tells its bone */
    if (comp[v] >= 0 && cbone[comp[v]] < 0) cbone[comp[v]] = g->lab[v];
  for (int c = 0; c < ncomp; c++) { /* ties: the first in scan order */
    int b = cbone[c];
    if (skip && skip[b]) {
      best[b] = c; /* kept whole: not missing */
      continue;
    }
    fragments[b]++;
    if (best[b] < 0 || csize[c] > csize[best[b]]) best[b] = c;
  }
  *missing = -1;
  for (int b = 0; b < nb && *missing < 0; b++)
    if (best[b] < 0) *missing = b;
  if (!keep)
    for (size_t v = 0; v < g->nvox; v++)
      if (comp[v] >= 0 && comp[v] != best[g->lab[v]] && !(skip && skip[g->lab[v]])) g->lab[v] = FFM_EMPTY;
cleanup:
  free(comp);
  free(csize);
  free(best);
  free(cbone);
  return err;
}

/* ---- separation: bones of different index never share a node ---- */

static int separate_bones(grid *g, int nbone, int *demoted, ff_ctx *ctx) {
  int err = FF_OK;
  unsigned char *mark = NULL;
  long *count = NULL;
  FF_CALLOC(ctx, mark, g->nvox);
  FF_CALLOC(ctx, count, nbone);
  for (size_t v = 0; v < g->nvox; v++)
    if (g->lab[v] >= 0 && g->lab[v] < nbone) count[g->lab[v]]++;
  /* Of two touching voxels the one of the larger bone (more voxels; ties: higher index) is
   * emptied: it loses the smaller fraction of its volume, and thin bones stay whole. */
#pragma omp parallel for schedule(static) num_threads(ffm_threads(ctx)) if (g->nvox > g->par_min / 8)
  for (long k = 0; k < g->n[2]; k++)
    for (int j = 0; j < g->n[1]; j++)
      for (int i = 0; i < g->n[0]; i++) {
        size_t v = vid(g, i, j, (int)k);
        int a = g->lab[v];
        if (a < 0 || a >= nbone) continue;
        for (int dk = -1; dk <= 1 && !mark[v]; dk++)
          for (int dj = -1; dj <= 1 && !mark[v]; dj++)
            for (int di = -1; di <= 1 && !mark[v]; di++) {
              int x = i + di, y = j + dj, z = (int)k + dk;
              if (x < 0 || y < 0 || z < 0 || x >= g->n[0] || y >= g->n[1] || z >= g->n[2]) continue;
              int b = g->lab[vid(g, x, y, z)];
              if (b < 0 || b >= nbone || b == a) continue;
              int donor = (count[a] > count[b] || (count[a] == count[b] && a > b)) ? a : b;
              if (donor == a) mark[v] = 1;
            }
      }
  for (size_t v = 0; v < g->nvox; v++)
    if (mark[v]) {
      demoted[g->lab[v]]++;
      g->lab[v] = FFM_EMPTY;
    }
cleanup:
  free(mark);
  free(count);
  return err;
}

/* ---- Euclidean distance transform (Felzenszwalb & Huttenlocher 2012), squared, voxel units ---- */

#define EDT_INF FFM_EDT_INF

static void edt_1d(const double *f, int n, double *d, int *v, double *z) {
  int k = 0;
  v[0] = 0;
  z[0] = -EDT_INF;
  z[1] = EDT_INF;
  for (int q = 1; q < n; q++) {
    double s;
    for (;;) {
      int p = v[k];
      s = ((f[q] + (double)q * q) - (f[p] + (double)p * p)) / (2.0 * q - 2.0 * p);
      if (s <= z[k] && k > 0) k--;
      else break;
    }
    if (s <= z[k]) { /* k == 0 and the new parabola dominates from -inf */
      v[0] = q;
      z[0] = -EDT_INF;
      z[1] = EDT_INF;
      continue;
    }
    k++;
    v[k] = q;
    z[k] = s;
    z[k + 1] = EDT_INF;
  }
  k = 0;
  for (int q = 0; q < n; q++) {
    while (z[k + 1] < q) k++;
    d[q] = (double)(q - v[k]) * (q - v[k]) + f[v[k]];
  }
}

int ffm_edt_3d(double *f, const int n[3], size_t par_min, ff_ctx *ctx) {
  int err = FF_OK;
  int nmax = n[0] > n[1] ? n[0] : n[1];
  if (n[2] > nmax) nmax = n[2];
  int fail = 0;
  for (int axis = 0; axis < 3; axis++) {
    int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    size_t str[3] = {1, (size_t)n[0], (size_t)n[0] * n[1]};
    long nlines = (long)n[a1] * n[a2];
#pragma omp parallel reduction(| : fail) num_threads(ffm_threads(ctx)) if ((size_t)n[0] * n[1] * n[2] > par_min)
    {
      double *buf = malloc((size_t)nmax * 3 * sizeof(double) + sizeof(double));
      int *v = malloc((size_t)nmax * sizeof(int));
      if (!buf || !v) fail = 1;
      else {
#pragma omp for schedule(static)
        for (long L = 0; L < nlines; L++) {
          int p1 = (int)(L % n[a1]), p2 = (int)(L / n[a1]);
          size_t base = p1 * str[a1] + p2 * str[a2];
          double *fin = buf, *dout = buf + nmax, *z = buf + 2 * nmax;
          for (int q = 0; q < n[axis]; q++) fin[q] = f[base + q * str[axis]];
          edt_1d(fin, n[axis], dout, v, z);
          for (int q = 0; q < n[axis]; q++) f[base + q * str[axis]] = dout[q];
        }
      }
      free(buf);
      free(v);
    }
  }
  FF_CHECK(ctx, !fail, FF_ERR_MEMORY, "out of memory (distance transform)");
cleanup:
  return err;
}

/* ---- cartilage ---- */

static void label_box(const grid *g, int l, int lo[3], int hi[3]) {
  for (int d = 0; d < 3; d++) lo[d] = INT_MAX, hi[d] = -1;
  for (int k = 0; k < g->n[2]; k++)
    for (int j = 0; j < g->n[1]; j++)
      for (int i = 0; i < g->n[0]; i++)
        if (g->lab[vid(g, i, j, k)] == l) {
          int c[3] = {i, j, k};
          for (int d = 0; d < 3; d++) {
            if (c[d] < lo[d]) lo[d] = c[d];
            if (c[d] > hi[d]) hi[d] = c[d];
          }
        }
}

/* The true joint space of two bones (their surfaces' closest points) as a sentence with the h
 * that would keep it open, for the cartilage's error messages. */
static void true_gap(const ff_mesh_input *in, int p, int q, char *buf, size_t n, ff_ctx *ctx) {
  double d, pa[3], pb[3];
  ff_ctx quiet;
  ff_ctx_init(&quiet);
  (void)ctx;
  if (ff_surface_distance(&in->bone[p], &in->bone[q], 1e9, &d, pa, pb, &quiet) != FF_OK) {
    snprintf(buf, n, "their surfaces' distance could not be measured");
    return;
  }
  snprintf(buf, n, "the surfaces are %.2f mm apart at their closest, near (%.1f, %.1f, %.1f)%s", d, 0.5 * (pa[0] + pb[0]),
           0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2]), d > 0 && d < 8.0 ? "; a smaller h keeps such a joint open (about h <= the joint space)" : "");
}

/* The lens of free voxels between the voxels labelled p and those labelled q: the empty voxels
 * within max_gap of both (EDTs over the two boxes widened by max_gap) that touch no third bone,
 * with d_p + d_q <= the narrowest gap + slack, the largest face-connected piece of them that
 * touches both by a face (the slack widened a voxel at a time until one does). Those voxels get
 * `label` (and mark[v] = 1 where mark is given). *status: 0 the lens was made (*gap_out: the
 * narrowest space in voxels), 1 no free voxel lies within max_gap of both, 2 none of the pieces
 * touches both. Used for the cartilage of an articulation and for the bridges between the pieces
 * of one bone. */
static int lens(grid *g, int p, int q, int nb, double max_gap, double slack_mm, const int plo[3], const int phi[3],
                const int qlo[3], const int qhi[3], int label, unsigned char *mark, int *status, int *gap_out,
                ff_ctx *ctx) {
  int err = FF_OK;
  double *da = NULL, *db = NULL;
  int *cand = NULL, *queue = NULL;
  int R = (int)ceil(max_gap / g->h) + 1;
  int lo[3], hi[3], n[3];
  *status = 0;
  for (int d = 0; d < 3; d++) {
    lo[d] = (plo[d] < qlo[d] ? plo[d] : qlo[d]) - R;
    hi[d] = (phi[d] > qhi[d] ? phi[d] : qhi[d]) + R;
    if (lo[d] < 0) lo[d] = 0;
    if (hi[d] > g->n[d] - 1) hi[d] = g->n[d] - 1;
    n[d] = hi[d] - lo[d] + 1;
  }
  size_t nb_box = (size_t)n[0] * n[1] * n[2];
  FF_CALLOC(ctx, da, nb_box);
  FF_CALLOC(ctx, db, nb_box);
  FF_CALLOC(ctx, cand, nb_box);
  FF_CALLOC(ctx, queue, nb_box);
#define BID(i, j, k) (((size_t)(k) * n[1] + (j)) * n[0] + (i))
  for (int k = 0; k < n[2]; k++)
    for (int j = 0; j < n[1]; j++)
      for (int i = 0; i < n[0]; i++) {
        int l = g->lab[vid(g, lo[0] + i, lo[1] + j, lo[2] + k)];
        da[BID(i, j, k)] = l == p ? 0.0 : EDT_INF;
        db[BID(i, j, k)] = l == q ? 0.0 : EDT_INF;
      }
  FF_TRY(ffm_edt_3d(da, n, g->par_min, ctx));
  FF_TRY(ffm_edt_3d(db, n, g->par_min, ctx));
  /* Candidates: empty voxels within max_gap of both and not touching a third bone. */
  double maxg = max_gap / g->h, gmin = EDT_INF;
  for (int k = 0; k < n[2]; k++)
    for (int j = 0; j < n[1]; j++)
      for (int i = 0; i < n[0]; i++) {
        size_t b = BID(i, j, k);
        cand[b] = 0;
        int gi = lo[0] + i, gj = lo[1] + j, gk = lo[2] + k;
        if (g->lab[vid(g, gi, gj, gk)] != FFM_EMPTY) continue;
        double sa = sqrt(da[b]), sb = sqrt(db[b]);
        if (sa > maxg || sb > maxg) continue;
        int third = 0;
        for (int dk = -1; dk <= 1 && !third; dk++)
          for (int dj = -1; dj <= 1 && !third; dj++)
            for (int di = -1; di <= 1 && !third; di++) {
              int x = gi + di, y = gj + dj, z = gk + dk;
              if (x < 0 || y < 0 || z < 0 || x >= g->n[0] || y >= g->n[1] || z >= g->n[2]) continue;
              int l = g->lab[vid(g, x, y, z)];
              if (l >= 0 && l < nb && l != p && l != q) third = 1;
            }
        if (third) continue;
        cand[b] = 1;
        da[b] = sa;
        db[b] = sb;
        if (sa + sb < gmin) gmin = sa + sb;
      }
  if (!(gmin < EDT_INF)) {
    *status = 1;
    goto cleanup;
  }
  *gap_out = (int)lround(gmin) - 1;
  double slack = slack_mm / g->h;
  /* The layer: candidates with d_p + d_q <= narrowest gap + slack, i.e. the lens of the space
   * around its narrowest part. Keep the largest face-connected piece that touches both by a
   * face; widen the slack a voxel at a time if none does. */
  int best_seed = -1;
  for (double T = gmin + slack; T <= 2.0 * maxg + 1e-9 && best_seed < 0; T += 1.0) {
    for (size_t b = 0; b < nb_box; b++)
      if (cand[b]) cand[b] = (da[b] + db[b] <= T + 1e-9) ? 1 : 2; /* 1 in, 2 candidate but out */
    int best = 0, id = 3;
    for (size_t b0 = 0; b0 < nb_box; b0++) {
      if (cand[b0] != 1) continue;
      size_t qh = 0, qt = 0;
      queue[qt++] = (int)b0;
      cand[b0] = id;
      int tp = 0, tq = 0;
      while (qh < qt) {
        size_t b = (size_t)queue[qh++];
        int i = (int)(b % n[0]), j = (int)((b / n[0]) % n[1]), k = (int)(b / ((size_t)n[0] * n[1]));
        const int nbh[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
        for (int f = 0; f < 6; f++) {
          int x = i + nbh[f][0], y = j + nbh[f][1], z = k + nbh[f][2];
          int gx = lo[0] + x, gy = lo[1] + y, gz = lo[2] + z;
          if (gx < 0 || gy < 0 || gz < 0 || gx >= g->n[0] || gy >= g->n[1] || gz >= g->n[2]) continue;
          int l = g->lab[vid(g, gx, gy, gz)];
          if (l == p) tp = 1;
          if (l == q) tq = 1;
          if (x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2]) continue;
          size_t w = BID(x, y, z);
          if (cand[w] == 1) {
            cand[w] = id;
            queue[qt++] = (int)w;
          }
        }
      }
      if (tp && tq && (int)qt > best) {
        best = (int)qt;
        best_seed = id;
      }
      id++;
    }
    if (best_seed < 0)
      for (size_t b = 0; b < nb_box; b++)
        if (cand[b]) cand[b] = 1;
  }
  if (best_seed < 0) {
    *status = 2;
    goto cleanup;
  }
  for (int k = 0; k < n[2]; k++)
    for (int j = 0; j < n[1]; j++)
      for (int i = 0; i < n[0]; i++)
        if (cand[BID(i, j, k)] == best_seed) {
          size_t v = vid(g, lo[0] + i, lo[1] + j, lo[2] + k);
          g->lab[v] = label;
          if (mark) mark[v] = 1;
        }
#undef BID
cleanup:
  free(da);
  free(db);
  free(cand);
  free(queue);
  return err;
}

static int cartilage(grid *g, const ff_mesh_input *in, const ff_mesh_opts *o, int a, const int (*blo)[3],
                     const int (*bhi)[3], int *gap_out, ff_ctx *ctx) {
  int err = FF_OK, status = 0;
  int p = in->art[2 * a], q = in->art[2 * a + 1], nb = in->nbone;
  /* the joint's own cartilage options, where the input gives them */
  const double max_gap = in->art_max_gap && in->art_max_gap[a] > 0 ? in->art_max_gap[a] : o->cartilage_max_gap;
  const double slack_mm = in->art_slack && in->art_slack[a] >= 0 ? in->art_slack[a]
                          : o->cartilage_slack >= 0.0         ? o->cartilage_slack
                                                              : g->h;
  FF_TRY(lens(g, p, q, nb, max_gap, slack_mm, blo[p], bhi[p], blo[q], bhi[q], nb + a, NULL, &status, gap_out, ctx));
  if (status) {
    char gap[256];
    true_gap(in, p, q, gap, sizeof(gap), ctx);
    if (status == 1)
      FF_RAISE(ctx, FF_ERR_INPUT,
               "%s%sarticulation %d [%s, %s]: no free voxel lies within max_gap = %g mm of both bones at h = %g mm; %s",
               in->art_where ? in->art_where[a] : "", in->art_where ? ": " : "", a + 1, bone_name(in, p),
               bone_name(in, q), max_gap, g->h, gap);
    FF_RAISE(ctx, FF_ERR_INPUT,
             "%s%sarticulation %d [%s, %s]: no connected cartilage layer touches both bones at h = %g mm (the voxels of "
             "the two bones meet, or another bone's lie between them); %s",
             in->art_where ? in->art_where[a] : "", in->art_where ? ": " : "", a + 1, bone_name(in, p), bone_name(in, q),
             g->h, gap);
  }
cleanup:
  return err;
}

/* A bone given as several surfaces (a toe as its phalanges, ff_mesh_input.bone_pieces): its
 * pieces joined into one body, the way an arthrodesis fuses a joint. While the bone's voxels
 * are in more than one face-connected piece, the largest is bridged to the nearest of the
 * others by the lens of the space between them (as cartilage would fill it, slack h), meshed
 * as bone and marked in bridge[] (its nodes are not projected onto the surfaces: they lie
 * between them). Pieces farther than the cartilage's max_gap from the rest stay apart (and
 * keep_largest_pieces drops them with its warning). *nvox_out: the bridges' voxels. */
static int bridge_pieces(grid *g, const ff_mesh_input *in, const ff_mesh_opts *o, int b, unsigned char *bridge,
                         int *nvox_out, ff_ctx *ctx) {
  int err = FF_OK, nb = in->nbone, tmp = nb + in->nart + 1; /* a label no voxel has (the pad's is nb + nart) */
  int *comp = NULL, *csize = NULL, ncomp = 0;
  FF_CALLOC(ctx, comp, g->nvox);
  for (int round = 0; round < 64; round++) {
    free(csize);
    csize = NULL;
    FF_TRY(label_components(g, g->lab, b, b, comp, &csize, &ncomp, ctx));
    if (ncomp <= 1) break;
    int big = 0;
    for (int c = 1; c < ncomp; c++)
      if (csize[c] > csize[big]) big = c;
    for (size_t v = 0; v < g->nvox; v++)
      if (comp[v] >= 0 && comp[v] != big) g->lab[v] = tmp;
    int plo[3], phi[3], qlo[3], qhi[3], status = 0, gap = 0, after = 0;
    label_box(g, b, plo, phi);
    label_box(g, tmp, qlo, qhi);
    FF_TRY(lens(g, b, tmp, nb, o->cartilage_max_gap, g->h, plo, phi, qlo, qhi, b, bridge, &status, &gap, ctx));
    for (size_t v = 0; v < g->nvox; v++) {
      if (g->lab[v] == tmp) g->lab[v] = b;
      else if (g->lab[v] == b && comp[v] < 0) after++;
    }
    if (status) {
      ff_log(ctx, FF_LOG_WARN, "bone %s: %d of its pieces lie farther than %g mm from the rest at h = %g mm and are not joined",
             bone_name(in, b), ncomp - 1, o->cartilage_max_gap, g->h);
      break;
    }
    *nvox_out += after;
  }
cleanup:
  free(comp);
  free(csize);
  return err;
}

/* ---- fat pad ---- */

/* Pad voxels that touch no bone or cartilage voxel through a face, even through other pad
 * voxels, would be loose bodies (a bit of skin envelope beyond a bone's edge): emptied. */
static int drop_loose_pad(grid *g, int lfat, int *ndropped, ff_ctx *ctx) {
  int err = FF_OK;
  int *comp = NULL, *csize = NULL, ncomp = 0;
  unsigned char *held = NULL;
  FF_CALLOC(ctx, comp, g->nvox);
  FF_TRY(label_components(g, g->lab, lfat, lfat, comp, &csize, &ncomp, ctx));
  FF_CALLOC(ctx, held, (size_t)ncomp + 1);
  for (int k = 0; k < g->n[2]; k++)
    for (int j = 0; j < g->n[1]; j++)
      for (int i = 0; i < g->n[0]; i++) {
        int c = comp[vid(g, i, j, k)];
        if (c < 0 || held[c]) continue;
        const int nb[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
        for (int f = 0; f < 6; f++) {
          int x = i + nb[f][0], y = j + nb[f][1], z = k + nb[f][2];
          if (x < 0 || y < 0 || z < 0 || x >= g->n[0] || y >= g->n[1] || z >= g->n[2]) continue;
          int l = g->lab[vid(g, x, y, z)];
          if (l != FFM_EMPTY && l != lfat) held[c] = 1;
        }
      }
  *ndropped = 0;
  for (size_t v = 0; v < g->nvox; v++)
    if (comp[v] >= 0 && !held[comp[v]]) g->lab[v] = FFM_EMPTY, (*ndropped)++;
cleanup:
  free(comp);
  free(csize);
  free(held);
  return err;
}

/* ---- the driver ---- */

/* A node of the ground plane is on the flat sole (FF_NODE_GROUND, kept on the plane) when the
 * skin there is within this fraction of h of the plane: where the rounded edge leaves the ground
 * it rises as d^2 / 2R, so the nodes it flags lie within sqrt(0.1 R h) of the flat part. */
#define FLAT_SOLE_TOL 0.05

static int alloc_stats(ff_hexmesh *m, ff_ctx *ctx) {
  int err = FF_OK;
  ff_hexmesh_stats *s = &m->stats;
  FF_CALLOC(ctx, s->nhex_bone, m->nbone);
  FF_CALLOC(ctx, s->nhex_art, m->nart);
  FF_CALLOC(ctx, s->bone_volume_surface, m->nbone);
  FF_CALLOC(ctx, s->bone_volume_voxel, m->nbone);
  FF_CALLOC(ctx, s->bone_volume_mesh, m->nbone);
  FF_CALLOC(ctx, s->bone_demoted, m->nbone);
  FF_CALLOC(ctx, s->bone_fragments, m->nbone);
  FF_CALLOC(ctx, s->bone_bridge, m->nbone);
  FF_CALLOC(ctx, s->bone_components, m->nbone);
  FF_CALLOC(ctx, s->art_gap_vox, m->nart);
  FF_CALLOC(ctx, s->art_components, m->nart);
cleanup:
  return err;
}

/* The voxels each cut takes, as bit q of zone[v] for cut q: every voxel centre beyond a plane
 * without removed surfaces; beyond a plane with them, the centres within reach of one (the pad's
 * margin plus two voxels) that are nearer to it than to every bone meshed. */
static int cut_zones(const grid *g, const ff_mesh_input *in, const ff_mesh_opts *o, uint32_t **zone_out,
                     ff_ctx *ctx) {
  int err = FF_OK, ntree = 0;
  uint32_t *zone = NULL;
  ffm_tritree *tree = NULL;
  FF_CHECK(ctx, o->ncut <= 32 && o->cut, FF_ERR_INPUT, "mesher: %d cut planes (at most 32)", o->ncut);
  int maxrem = 0;
  for (int q = 0; q < o->ncut; q++) maxrem = o->cut[q].nremoved > maxrem ? o->cut[q].nremoved : maxrem;
  FF_CALLOC(ctx, zone, g->nvox);
  FF_CALLOC(ctx, tree, in->nbone + maxrem + 1);
  for (int b = 0; b < in->nbone; b++, ntree++) FF_TRY(ffm_tritree_build(&tree[b], &in->bone[b], ctx));
  double reach = o->fatpad_margin + 2.0 * g->h;
  for (int f = 0; f < in->nfat; f++)
    if (in->fat[f].kind == FF_FATPAD_LAYER) reach = fmax(reach, in->fat[f].thickness + 2.0 * g->h);
  for (int q = 0; q < o->ncut; q++) {
    const ff_mesh_cut *c = &o->cut[q];
    const uint32_t bit = 1u << q;
    for (int r = 0; r < c->nremoved; r++, ntree++) FF_TRY(ffm_tritree_build(&tree[in->nbone + r], &c->removed[r], ctx));
#pragma omp parallel for schedule(dynamic, 4) num_threads(ffm_threads(ctx)) if (g->nvox > g->par_min)
    for (int k = 0; k < g->n[2]; k++)
      for (int j = 0; j < g->n[1]; j++)
        for (int i = 0; i < g->n[0]; i++) {
          const size_t v = vid(g, i, j, k);
          double p[3] = {g->o[0] + (i + 0.5) * g->h, g->o[1] + (j + 0.5) * g->h, g->o[2] + (k + 0.5) * g->h}, qp[3];
          if (c->plane[0] * p[0] + c->plane[1] * p[1] + c->plane[2] * p[2] <= c->plane[3]) continue;
          if (c->nremoved == 0) {
            zone[v] |= bit;
            continue;
          }
          double d2 = reach * reach;
          for (int r = 0; r < c->nremoved; r++) d2 = fmin(d2, ffm_tritree_closest(&tree[in->nbone + r], p, d2, qp));
          if (!(d2 < reach * reach)) continue;
          int nearer_kept = 0;
          for (int b = 0; b < in->nbone && !nearer_kept; b++) nearer_kept = ffm_tritree_closest(&tree[b], p, d2, qp) < d2;
          if (!nearer_kept) zone[v] |= bit;
        }
    for (int r = 0; r < c->nremoved; r++) ffm_tritree_free(&tree[in->nbone + r]);
    ntree = in->nbone;
  }
  *zone_out = zone;
  zone = NULL;
cleanup:
  for (int t = 0; t < ntree && tree; t++) ffm_tritree_free(&tree[t]);
  free(tree);
  free(zone);
  return err;
}

int ff_hexmesh_build(const ff_mesh_input *in, const ff_mesh_opts *opts, ff_hexmesh *out, ff_ctx *ctx) {
  int err = FF_OK;
  double t_start = ff_wtime(), t;
  ff_mesh_opts o;
  grid g;
  memset(&g, 0, sizeof(g));
  int *node_of = NULL, (*blo)[3] = NULL, (*bhi)[3] = NULL;
  uint32_t *zone = NULL;
  unsigned char *bridge = NULL;
  int *several = NULL;
  ffm_skin sk = {0};
  ff_hexmesh m;
  ff_hexmesh_init(&m);
  ff_hexmesh_init(out);
  if (opts) o = *opts;
  else ff_mesh_opts_default(&o);
  FF_CHECK(ctx, in && in->nbone > 0 && in->bone, FF_ERR_INPUT, "mesher: no bone surfaces given");
  FF_CHECK(ctx, o.h > 0.0, FF_ERR_INPUT, "mesher: resolution h must be positive (got %g)", o.h);
  FF_CHECK(ctx, o.cartilage_max_gap > 0.0 && o.fatpad_margin >= 0.0 && o.smooth_iters >= 0 && o.project_rounds >= 0,
           FF_ERR_INPUT, "mesher: cartilage_max_gap > 0, fatpad_margin >= 0, smooth_iters >= 0 and project_rounds >= 0 required");
  int nb = in->nbone, na = in->nart;
  FF_CHECK(ctx, na >= 0 && (na == 0 || in->art) && in->nfat >= 0 && (in->nfat == 0 || in->fat), FF_ERR_INPUT,
           "mesher: %d articulations and %d fat-pad parts announced but not given", na, in->nfat);
  for (int a = 0; a < na; a++) {
    int p = in->art[2 * a], q = in->art[2 * a + 1];
    FF_CHECK(ctx, p >= 0 && p < nb && q >= 0 && q < nb && p != q, FF_ERR_INPUT,
             "articulation %d: bone indices (%d, %d) must be two different bones of 0..%d", a, p, q, nb - 1);
    for (int c = 0; c < a; c++) {
      int r = in->art[2 * c], t = in->art[2 * c + 1];
      FF_CHECK(ctx, !((p == r && q == t) || (p == t && q == r)), FF_ERR_INPUT,
               "articulation %d (%s - %s) repeats articulation %d", a, bone_name(in, p), bone_name(in, q), c);
    }
  }
  for (int f = 0; f < in->nfat; f++) {
    const ff_fatpad_part *fp = &in->fat[f];
    FF_CHECK(ctx, fp->bone >= 0 && fp->bone < nb && fp->from <= fp->to, FF_ERR_INPUT,
             "fat-pad part %d: bone %d must be in 0..%d and from <= to", f, fp->bone, nb - 1);
    FF_CHECK(ctx, fp->kind == FF_FATPAD_FILL || (fp->kind == FF_FATPAD_LAYER && fp->thickness > 0.0), FF_ERR_INPUT,
             "fat-pad part %d (%s): kind %d must be FF_FATPAD_FILL or FF_FATPAD_LAYER with a thickness > 0 (got %g)", f,
             bone_name(in, fp->bone), fp->kind, fp->thickness);
  }
  m.nbone = nb;
  m.nart = na;
  m.h = o.h;
  FF_TRY(alloc_stats(&m, ctx));
  for (int b = 0; b < nb; b++) {
    const ff_surface *s = &in->bone[b];
    FF_CHECK(ctx, s->ntri > 0, FF_ERR_INPUT, "bone %d (%s): empty surface", b, bone_name(in, b));
    if (o.check_surfaces) {
      ff_surface_report r;
      FF_TRY(ff_surface_check(s, &r, ctx));
      /* The voxeliser needs a well-defined winding number: every edge used as often in each
       * direction (non-manifold but closed surfaces, e.g. pieces touching along an edge, pass). */
      FF_CHECK(ctx, r.nboundary_edges == 0, FF_ERR_INPUT,
               "bone %d (%s): surface is not closed (%d boundary edges, the first at (%.3f, %.3f, %.3f)); it cannot "
               "be voxelised",
               b, bone_name(in, b), r.nboundary_edges, r.boundary_at[0], r.boundary_at[1], r.boundary_at[2]);
      FF_CHECK(ctx, r.nunbalanced_edges == 0 && r.volume > 0.0, FF_ERR_INPUT,
               "bone %d (%s): surface is not consistently outward (%d edges traversed unevenly, the first at (%.3f, "
               "%.3f, %.3f); signed volume %.6g mm^3); run ff_surface_validate first",
               b, bone_name(in, b), r.nunbalanced_edges, r.unbalanced_at[0], r.unbalanced_at[1], r.unbalanced_at[2],
               r.volume);
    }
    m.stats.bone_volume_surface[b] = ff_surface_volume(s);
  }
  /* Grid: the bones' box with room for cartilage and the pad, x and y corners on multiples of
   * h, a z plane on the ground. */
  double lo[3], hi[3];
  for (int b = 0; b < nb; b++) {
    double bb[6];
    ff_surface_bbox(&in->bone[b], bb);
    for (int d = 0; d < 3; d++) {
      if (b == 0 || bb[d] < lo[d]) lo[d] = bb[d];
      if (b == 0 || bb[3 + d] > hi[d]) hi[d] = bb[3 + d];
    }
  }
  /* room for the pad's side walls and for the toe layers with their rounded edges */
  double reach = o.fatpad_margin;
  for (int f = 0; f < in->nfat; f++)
    if (in->fat[f].kind == FF_FATPAD_LAYER) reach = fmax(reach, in->fat[f].thickness + 2.0 * o.h);
  double pad = reach + 2.0 * o.h;
  g.h = o.h;
  g.par_min = o.parallel_min;
  for (int d = 0; d < 2; d++) {
    g.o[d] = floor((lo[d] - pad) / o.h) * o.h;
    g.n[d] = (int)ceil((hi[d] + pad - g.o[d]) / o.h);
  }
  double zlo = fmin(lo[2] - 2.0 * o.h, o.z_ground);
  g.o[2] = o.z_ground - ceil((o.z_ground - zlo) / o.h) * o.h;
  g.n[2] = (int)ceil((hi[2] + 2.0 * o.h - g.o[2]) / o.h);
  int kground = (int)lround((o.z_ground - g.o[2]) / o.h);
  g.nvox = (size_t)g.n[0] * g.n[1] * g.n[2];
  FF_CHECK(ctx, g.nvox < (size_t)INT_MAX / 2, FF_ERR_INPUT,
           "mesher: h = %g mm gives %d x %d x %d voxels; too fine for this geometry", o.h, g.n[0], g.n[1], g.n[2]);
  FF_CALLOC(ctx, g.lab, g.nvox);
  for (size_t v = 0; v < g.nvox; v++) g.lab[v] = FFM_EMPTY;
  for (int d = 0; d < 3; d++) m.origin[d] = g.o[d], m.dims[d] = g.n[d];

  /* 1. bones */
  t = ff_wtime();
  for (int b = 0; b < nb; b++) FF_TRY(voxelise_bone(&g, &in->bone[b], b, &m.stats.noverlap_voxels, ctx));
  for (size_t v = 0; v < g.nvox; v++)
    if (g.lab[v] >= 0) m.stats.bone_volume_voxel[g.lab[v]] += o.h * o.h * o.h;
  FF_TRY(separate_bones(&g, nb, m.stats.bone_demoted, ctx));
  /* every bone one piece: drop what is not in its largest component (a bone of several surfaces
   * after its bridges, below) */
  int missing = -1;
  for (int b = 0; b < nb; b++)
    if (in->bone_pieces && in->bone_pieces[b] > 1) {
      if (!several) FF_CALLOC(ctx, several, nb);
      several[b] = 1;
    }
  FF_TRY(keep_largest_pieces(&g, nb, o.keep_fragments, several, m.stats.bone_fragments, &missing, ctx));
  FF_CHECK(ctx, missing < 0, FF_ERR_INPUT,
           "bone %d (%s): no voxel centre lies inside it at h = %g mm (thinner than the resolution, or hidden by "
           "overlapping bones); use a smaller h",
           missing, bone_name(in, missing), o.h);
  m.stats.time_voxelise = ff_wtime() - t;

  /* 2. cartilage */
  t = ff_wtime();
  FF_CALLOC(ctx, blo, nb);
  FF_CALLOC(ctx, bhi, nb);
  for (int b = 0; b < nb; b++) label_box(&g, b, blo[b], bhi[b]);
  for (int a = 0; a < na; a++) FF_TRY(cartilage(&g, in, &o, a, (const int(*)[3])blo, (const int(*)[3])bhi,
                                                &m.stats.art_gap_vox[a], ctx));
  /* a bone of several surfaces: its pieces joined where no cartilage lies, then only what the
   * bridges reached kept */
  if (several) {
    for (int b = 0; b < nb; b++) {
      if (!several[b]) continue;
      if (!bridge) FF_CALLOC(ctx, bridge, g.nvox);
      FF_TRY(bridge_pieces(&g, in, &o, b, bridge, &m.stats.bone_bridge[b], ctx));
      ff_log(ctx, FF_LOG_INFO, "bone %s: %d surfaces joined by %d bridging hex8", bone_name(in, b), in->bone_pieces[b],
             m.stats.bone_bridge[b]);
    }
    for (int b = 0; b < nb; b++) several[b] = !several[b]; /* now the others are left alone */
    FF_TRY(keep_largest_pieces(&g, nb, o.keep_fragments, several, m.stats.bone_fragments, &missing, ctx));
  }
  /* the cut planes of a virtual surgery: what they take (cut_zones), the cartilage now, the pad
   * by its skin (skin.c), the bones by their cut surfaces (the caller) */
  if (o.ncut > 0) {
    FF_TRY(cut_zones(&g, in, &o, &zone, ctx));
    for (size_t v = 0; v < g.nvox; v++)
      if (zone[v] && g.lab[v] >= nb) g.lab[v] = FFM_EMPTY;
  }
  m.stats.time_cartilage = ff_wtime() - t;

  /* 3. fat pad */
  t = ff_wtime();
  if (in->nfat > 0) {
    int nloose = 0;
    FF_TRY(ffm_skin_build(&g, in, &o, kground, zone, &sk, ctx));
    FF_TRY(drop_loose_pad(&g, nb + na, &nloose, ctx));
    if (nloose) ff_log(ctx, FF_LOG_INFO, "fat pad: %d voxels touching no bone or cartilage dropped", nloose);
  }
  m.stats.time_fatpad = ff_wtime() - t;

  /* 4. hexes and nodes */
  t = ff_wtime();
  int cx = g.n[0] + 1, cy = g.n[1] + 1, cz = g.n[2] + 1;
  size_t ncorner = (size_t)cx * cy * cz;
  FF_CALLOC(ctx, node_of, ncorner);
  for (size_t c = 0; c < ncorner; c++) node_of[c] = -1;
  int nhex = 0;
  for (size_t v = 0; v < g.nvox; v++)
    if (g.lab[v] != FFM_EMPTY) nhex++;
  FF_CHECK(ctx, nhex > 0, FF_ERR_INPUT, "mesher: no element at h = %g mm", o.h);
#define CID(i, j, k) (((size_t)(k) * cy + (j)) * cx + (i))
  for (int k = 0; k < g.n[2]; k++)
    for (int j = 0; j < g.n[1]; j++)
      for (int i = 0; i < g.n[0]; i++)
        if (g.lab[vid(&g, i, j, k)] != FFM_EMPTY)
          for (int c = 0; c < 8; c++) node_of[CID(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2))] = 0;
  int nn = 0;
  for (size_t c = 0; c < ncorner; c++)
    if (node_of[c] == 0) node_of[c] = nn++;
  m.nnode = nn;
  m.nhex = nhex;
  FF_CALLOC(ctx, m.x, 3 * (size_t)nn);
  FF_CALLOC(ctx, m.x0, 3 * (size_t)nn);
  FF_CALLOC(ctx, m.node_flags, nn);
  FF_CALLOC(ctx, m.node_bone, nn);
  FF_CALLOC(ctx, m.hex, 8 * (size_t)nhex);
  FF_CALLOC(ctx, m.tissue, nhex);
  FF_CALLOC(ctx, m.owner, nhex);
  FF_CALLOC(ctx, m.ijk, 3 * (size_t)nhex);
  for (int k = 0; k < cz; k++)
    for (int j = 0; j < cy; j++)
      for (int i = 0; i < cx; i++) {
        int n = node_of[CID(i, j, k)];
        if (n < 0) continue;
        m.x0[3 * n] = g.o[0] + i * o.h;
        m.x0[3 * n + 1] = g.o[1] + j * o.h;
        m.x0[3 * n + 2] = g.o[2] + k * o.h;
        m.node_bone[n] = -1;
        /* flags from the labels of the 8 voxels around the corner */
        int labs[8], nl = 0, empty = 0, bone = 0, fat = 0, bridged = 0;
        for (int c = 0; c < 8; c++) {
          int x = i - 1 + (c & 1), y = j - 1 + ((c >> 1) & 1), z = k - 1 + (c >> 2);
          const int out = x < 0 || y < 0 || z < 0 || x >= g.n[0] || y >= g.n[1] || z >= g.n[2];
          int l = out ? FFM_EMPTY : g.lab[vid(&g, x, y, z)];
          if (!out && bridge && bridge[vid(&g, x, y, z)] && l >= 0 && l < nb) bridged = 1;
          if (l == FFM_EMPTY) empty = 1;
          else if (l < nb) bone = 1;
          else if (l == nb + na) fat = 1;
          int seen = 0;
          for (int q = 0; q < nl; q++) seen |= labs[q] == l;
          if (!seen) labs[nl++] = l;
        }
        unsigned fl = 0;
        int nsolid = nl - empty;
        if (empty) fl |= FF_NODE_SKIN;
        if (nsolid >= 2) fl |= FF_NODE_INTERFACE;
        if (bone && nl >= 2) fl |= FF_NODE_BONE_SURFACE;
        if (bridged) fl |= FF_NODE_BRIDGE;
        if (fat && k == kground && ffm_skin_eval(&sk, m.x0 + 3 * n, NULL) <= FLAT_SOLE_TOL * o.h) fl |= FF_NODE_GROUND;
        m.node_flags[n] = fl;
      }
  {
    static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                     {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}; /* C3D8 order */
    int e = 0;
    for (int k = 0; k < g.n[2]; k++)
      for (int j = 0; j < g.n[1]; j++)
        for (int i = 0; i < g.n[0]; i++) {
          int l = g.lab[vid(&g, i, j, k)];
          if (l == FFM_EMPTY) continue;
          for (int c = 0; c < 8; c++) m.hex[8 * e + c] = node_of[CID(i + corner[c][0], j + corner[c][1], k + corner[c][2])];
          m.ijk[3 * e] = i, m.ijk[3 * e + 1] = j, m.ijk[3 * e + 2] = k;
          if (l < nb) {
            m.tissue[e] = FF_TISSUE_BONE, m.owner[e] = l;
            for (int c = 0; c < 8; c++) m.node_bone[m.hex[8 * e + c]] = l;
          } else if (l < nb + na) {
            m.tissue[e] = FF_TISSUE_CARTILAGE, m.owner[e] = l - nb;
          } else {
            m.tissue[e] = FF_TISSUE_FAT_PAD, m.owner[e] = -1;
          }
          e++;
        }
  }
#undef CID
  memcpy(m.x, m.x0, 3 * (size_t)nn * sizeof(double));
  m.stats.time_extract = ff_wtime() - t;

  /* 5. smoothing */
  t = ff_wtime();
  FF_TRY(ffm_smooth(&m, g.lab, node_of, &o, kground, ctx));
  if (o.project_bones) FF_TRY(ffm_project(&m, in, &o, ctx));
  if (o.fatpad_project) FF_TRY(ffm_skin_project(&m, &sk, &o, ctx));
  ffm_mark_moved(&m);
  m.stats.time_smooth = ff_wtime() - t;

  /* 6. quality */
  FF_TRY(ff_hexmesh_quality(&m, ctx));
  m.stats.time_total = ff_wtime() - t_start;
  for (int b = 0; b < nb; b++)
    if (m.stats.bone_components[b] != 1)
      ff_log(ctx, FF_LOG_WARN, "bone %d (%s) is in %d pieces in the mesh", b, bone_name(in, b), m.stats.bone_components[b]);
  for (int b = 0; b < nb; b++)
    if (m.stats.bone_fragments[b] > 1)
      ff_log(ctx, FF_LOG_WARN, "bone %d (%s): %d voxel fragments at h = %g mm; %s", b, bone_name(in, b),
             m.stats.bone_fragments[b], o.h, o.keep_fragments ? "kept" : "only the largest kept");
  if (m.stats.noverlap_voxels)
    ff_log(ctx, FF_LOG_WARN, "%d voxel centres lie inside more than one bone (given to the lower-numbered bone)",
           m.stats.noverlap_voxels);
  if (m.stats.nbody_components != 1)
    ff_log(ctx, FF_LOG_WARN, "the mesh is %d separate bodies", m.stats.nbody_components);
  m.stats.peak_rss = ff_peak_rss();
  *out = m;
  ff_hexmesh_init(&m);
cleanup:
  ff_hexmesh_free(&m);
  free(g.lab);
  ffm_skin_free(&sk);
  free(node_of);
  free(blo);
  free(bhi);
  free(zone);
  free(bridge);
  free(several);
  return err;
}

int ff_hexmesh_to_model(const ff_hexmesh *m, ff_model *md, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CALLOC(ctx, md->x, 3 * (size_t)m->nnode);
  FF_CALLOC(ctx, md->node_id, m->nnode);
  FF_CALLOC(ctx, md->hex, 8 * (size_t)m->nhex);
  FF_CALLOC(ctx, md->hex_id, m->nhex);
  FF_CALLOC(ctx, md->hex_mat, m->nhex);
  FF_CALLOC(ctx, md->hex_form, m->nhex);
  memcpy(md->x, m->x, 3 * (size_t)m->nnode * sizeof(double));
  memcpy(md->hex, m->hex, 8 * (size_t)m->nhex * sizeof(int));
  for (int n = 0; n < m->nnode; n++) md->node_id[n] = n + 1;
  for (int e = 0; e < m->nhex; e++) md->hex_id[e] = e + 1, md->hex_mat[e] = -1, md->hex_form[e] = FF_HEX_DEFAULT;
  md->nnode = m->nnode;
  md->nhex = m->nhex;
cleanup:
  return err;
}
