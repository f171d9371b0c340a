/* The plantar soft tissue ("fat pad") and its skin: a field phi at the voxel centres, close to a
 * signed distance (mm, < 0 inside), whose zero level is a smooth skin; the empty voxels whose
 * centre lies inside it become fat pad, and smooth.c later moves the pad's free skin nodes onto
 * phi = 0 (docs/mesher.md 3.4). The pad is the union (minimum) of two kinds of field, clipped by
 * the ground (phi >= z_g - z):
 *
 *  - FILL parts (heel, metatarsal pads), all together: the core is the prism of voxel columns
 *    under the parts' footprints, from each column's lowest solid voxel down through the ground;
 *    the union of the footprints is closed by 2m (m the side margin; bridges the lateral column
 *    between the heel and the fifth metatarsal, as the margins of the voxel pad did) and shrunk
 *    by R - m, R the rounding radius (each part's pad thickness, blended between parts with
 *    weights exp(-(d/m)^2)). phi = sqrt(D^2 + max(z_g + R - z, 0)^2) - R, D the Euclidean
 *    distance to the core: a flat sole exactly on z = z_g over the core, a quarter circle of
 *    radius R from the sole up to side walls m outside the bony outline, and a cap of radius R
 *    over the top of the walls, all tangent-continuous.
 *  - LAYER parts (toes): phi = smax(d - t, D_s - (t + 1.5 h)), d the exact distance to the
 *    bone's triangles, D_s the distance to its bottom voxels (each column's lowest voxel of the
 *    bone): a layer of thickness t under the bone, however the bone is turned, that ends a little
 *    above its sides where the D_s term (rounded by construction) takes over. Joined to the rest
 *    by a smooth minimum (blend 2h), which also fills the slits between neighbouring toes.
 *
 * The union is then blurred by a few passes of the (1,2,1)/4 filter, which takes the voxel
 * staircase of the cores out of the field (a linear field, such as z_g - z under the flat sole,
 * is left unchanged).
 *
 * Deterministic: every parallel loop writes only its own voxels. */
#include "footfe/mesh.h"
#include "mesh/mesh_internal.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PHI_FAR 1e6 /* outside every part's box: far outside the skin */

void ffm_skin_free(ffm_skin *sk) {
  free(sk->phi);
  sk->phi = NULL;
}

/* A box of voxels lo..hi (inclusive) clipped to the grid. */
typedef struct {
  int lo[3], hi[3], n[3];
  size_t nv;
} vbox;

static void vbox_set(vbox *b, const ffm_grid *g, const int lo[3], const int hi[3]) {
  b->nv = 1;
  for (int d = 0; d < 3; d++) {
    b->lo[d] = lo[d] < 0 ? 0 : lo[d];
    b->hi[d] = hi[d] > g->n[d] - 1 ? g->n[d] - 1 : hi[d];
    b->n[d] = b->hi[d] >= b->lo[d] ? b->hi[d] - b->lo[d] + 1 : 0;
    b->nv *= (size_t)b->n[d];
  }
}

static inline size_t vbox_id(const vbox *b, int i, int j, int k) {
  return ((size_t)(k - b->lo[2]) * b->n[1] + (j - b->lo[1])) * b->n[0] + (i - b->lo[0]);
}

static inline double centre(const ffm_grid *g, int d, int i) { return g->o[d] + (i + 0.5) * g->h; }

/* Polynomial smooth maximum and minimum (C1; equal to max / min where |a - b| >= k; Quilez,
 * "smooth minimum", 2013). */
static double smax(double a, double b, double k) {
  double w = fmax(k - fabs(a - b), 0.0) / k;
  return fmax(a, b) + 0.25 * k * w * w;
}
static double smin(double a, double b, double k) { return -smax(-a, -b, k); }

/* Squared EDT of the sites marked in box b (site[v] != 0), result in mm^2. */
static int box_edt(const ffm_grid *g, const vbox *b, const unsigned char *site, double *f, ff_ctx *ctx) {
  for (size_t v = 0; v < b->nv; v++) f[v] = site[v] ? 0.0 : FFM_EDT_INF;
  int err = ffm_edt_3d(f, b->n, g->par_min, ctx);
  if (!err)
    for (size_t v = 0; v < b->nv; v++) f[v] *= g->h * g->h;
  return err;
}

/* ---- FILL parts ---- */

/* 2-D squared distances (mm^2) from each column of an nx x ny lattice of spacing h to the
 * nearest column with site[c] != 0. */
static int plan_edt2(int nx, int ny, double h, size_t par_min, const unsigned char *site, double *d2, ff_ctx *ctx) {
  int n[3] = {nx, ny, 1};
  size_t nc = (size_t)nx * ny;
  for (size_t c = 0; c < nc; c++) d2[c] = site[c] ? 0.0 : FFM_EDT_INF;
  int err = ffm_edt_3d(d2, n, par_min, ctx);
  if (!err)
    for (size_t c = 0; c < nc; c++) d2[c] *= h * h;
  return err;
}

static int plan_edt(const ffm_grid *g, const unsigned char *site, double *d2, ff_ctx *ctx) {
  return plan_edt2(g->n[0], g->n[1], g->h, g->par_min, site, d2, ctx);
}

/* closed[c] = 1 for the grid columns in the closing of the columns with top[c] != INT_MAX by cr
 * (dilation then erosion, on a lattice padded by cr so that the grid's edge does not stop the
 * dilation and leave the erosion nothing to erode from). A column not in the set must lie more
 * than cr + h from outside the dilation: on the lattice the erosion of the dilation would
 * otherwise grow convex outlines by a voxel or two. */
static int plan_closing(const ffm_grid *g, const int *top, double cr, unsigned char *closed, ff_ctx *ctx) {
  int err = FF_OK;
  int P = (int)ceil(cr / g->h) + 2, nx = g->n[0], ny = g->n[1], ex = nx + 2 * P, ey = ny + 2 * P;
  size_t ne = (size_t)ex * ey;
  unsigned char *site = NULL;
  double *d2 = NULL, tol = 1e-9 * g->h * g->h;
  FF_CALLOC(ctx, site, ne);
  FF_CALLOC(ctx, d2, ne);
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) site[(size_t)(j + P) * ex + i + P] = top[j * nx + i] != INT_MAX;
  FF_TRY(plan_edt2(ex, ey, g->h, g->par_min, site, d2, ctx));
  for (size_t c = 0; c < ne; c++) site[c] = !(d2[c] <= cr * cr + tol); /* outside the dilation */
  FF_TRY(plan_edt2(ex, ey, g->h, g->par_min, site, d2, ctx));
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++)
      closed[j * nx + i] = top[j * nx + i] != INT_MAX || d2[(size_t)(j + P) * ex + i + P] > (cr + g->h) * (cr + g->h) + tol;
cleanup:
  free(site);
  free(d2);
  return err;
}

/* The lowest top (exclusive voxel index) of the columns of `from` within r (mm) of column c,
 * capped by the column's own lowest solid voxel; INT_MAX if none. */
static int top_within(const ffm_grid *g, const int *from, const int *kmin, int c, double r) {
  int nx = g->n[0], ny = g->n[1], i = c % nx, j = c / nx, rr = (int)floor(r / g->h + 1e-9), t = INT_MAX;
  for (int dj = -rr; dj <= rr; dj++)
    for (int di = -rr; di <= rr; di++) {
      int x = i + di, y = j + dj;
      if (x < 0 || y < 0 || x >= nx || y >= ny || (di * di + dj * dj) * g->h * g->h > r * r + 1e-9) continue;
      if (from[y * nx + x] < t) t = from[y * nx + x];
    }
  return t < kmin[c] ? t : kmin[c];
}

/* Footprints of the FILL parts: top[c] = the lowest solid voxel of column c if c is in the
 * union of the footprints (the columns, centre x in the part's and the pad's x range, holding a
 * voxel of the part's bone), else INT_MAX; R[c] = the rounding radius there, the parts' radii
 * averaged with weights exp(-(d/m)^2), d the distance to each footprint, so that it changes
 * smoothly from the heel (17 mm in the default foot) to the forefoot (9.5 mm). A part's radius
 * is at most m + 0.8 times its footprint's inscribed radius. */
static int fill_footprints(const ffm_grid *g, const ff_mesh_input *in, const ff_mesh_opts *o, double zg,
                           const int *kmin, int *top, double *R, double *Rmax, ff_ctx *ctx) {
  int err = FF_OK;
  int nx = g->n[0], ny = g->n[1];
  size_t nc = (size_t)nx * ny;
  unsigned char *site = NULL;
  double *d2 = NULL, *W = NULL, sig = fmax(o->fatpad_margin, 2.0 * g->h), R0 = 0.0;
  FF_CALLOC(ctx, site, nc);
  FF_CALLOC(ctx, d2, nc);
  FF_CALLOC(ctx, W, nc);
  *Rmax = 0.0;
  for (size_t c = 0; c < nc; c++) top[c] = INT_MAX, R[c] = 0.0;
  for (int p = 0; p < in->nfat; p++) {
    const ff_fatpad_part *fp = &in->fat[p];
    if (fp->kind != FF_FATPAD_FILL) continue;
    double bb[6];
    ff_surface_bbox(&in->bone[fp->bone], bb);
    double x0 = bb[0] + fp->from * (bb[3] - bb[0]), x1 = bb[0] + fp->to * (bb[3] - bb[0]);
    double Rk = fp->radius > 0.0 ? fp->radius : fmax(bb[2] - zg, g->h);
    int any = 0;
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        int c = j * nx + i, hit = 0;
        double xc = centre(g, 0, i);
        site[c] = 0;
        if (kmin[c] == INT_MAX || xc < x0 || xc > x1 || xc < o->fatpad_xrange[0] || xc > o->fatpad_xrange[1]) continue;
        for (int k = kmin[c]; k < g->n[2] && !hit; k++) hit = g->lab[ffm_vid(g, i, j, k)] == fp->bone;
        if (!hit) continue;
        site[c] = 1, top[c] = kmin[c], any = 1;
      }
    if (!any) continue; /* no voxel of the bone in its range: no pad from this part */
    /* R - m shrinks the footprint: keep at least its inner fifth flat (a narrow part, e.g. a
     * metatarsal high above the ground with a small margin, would otherwise vanish) */
    for (size_t c = 0; c < nc; c++) site[c] = !site[c];
    FF_TRY(plan_edt(g, site, d2, ctx));
    double depth2 = 0.0;
    for (size_t c = 0; c < nc; c++)
      if (!site[c] && d2[c] > depth2) depth2 = d2[c];
    Rk = fmin(Rk, o->fatpad_margin + 0.8 * sqrt(depth2));
    for (size_t c = 0; c < nc; c++) site[c] = !site[c];
    FF_TRY(plan_edt(g, site, d2, ctx));
    for (size_t c = 0; c < nc; c++) {
      double w = exp(-d2[c] / (sig * sig));
      R[c] += w * Rk, W[c] += w;
    }
    if (Rk > *Rmax) *Rmax = Rk;
    if (R0 == 0.0) R0 = Rk;
  }
  for (size_t c = 0; c < nc; c++) R[c] = W[c] > 1e-200 ? R[c] / W[c] : R0; /* far from every footprint: any */
cleanup:
  free(site);
  free(d2);
  free(W);
  return err;
}

/* The core of the FILL pad: the union of the footprints closed by cr (= 2m; dilated, then eroded
 * by cr: gaps narrower than about 2 cr are bridged, as the lateral column under the cuboid, and
 * concave corners rounded), then shrunk by R - m (or grown by m - R). ctop[c] = top (exclusive)
 * of core column c, -1 outside. A new column ends at the lowest top of the columns within
 * reach, and never above its own lowest solid voxel. */
static int fill_core(const ffm_grid *g, const int *kmin, const int *top, const double *R, double m, double cr,
                     int *ctop, ff_ctx *ctx) {
  int err = FF_OK;
  size_t nc = (size_t)g->n[0] * g->n[1];
  unsigned char *site = NULL;
  double *d2 = NULL, *sd = NULL;
  int *ctopc = NULL;
  FF_CALLOC(ctx, site, nc);
  FF_CALLOC(ctx, d2, nc);
  FF_CALLOC(ctx, sd, nc);
  FF_CALLOC(ctx, ctopc, nc);
  FF_TRY(plan_closing(g, top, cr, site, ctx));
  for (size_t c = 0; c < nc; c++) {
    ctopc[c] = !site[c] ? INT_MAX : top[c] != INT_MAX ? top[c] : top_within(g, top, kmin, (int)c, cr);
    site[c] = ctopc[c] == INT_MAX;
  }
  /* signed depth in the closed footprint (> 0 inside) */
  FF_TRY(plan_edt(g, site, d2, ctx));
  for (size_t c = 0; c < nc; c++) sd[c] = sqrt(d2[c]);
  for (size_t c = 0; c < nc; c++) site[c] = !site[c];
  FF_TRY(plan_edt(g, site, d2, ctx));
  double best = -HUGE_VAL;
  int ncore = 0;
  for (size_t c = 0; c < nc; c++) {
    if (ctopc[c] == INT_MAX) sd[c] = -sqrt(d2[c]);
    ctop[c] = -1;
    if (!(sd[c] > R[c] - m)) continue;
    int t = ctopc[c] != INT_MAX ? ctopc[c] : top_within(g, ctopc, kmin, (int)c, m - R[c]);
    if (t != INT_MAX) ctop[c] = t, ncore++;
  }
  if (ncore == 0) { /* shrunk away (a footprint narrower than 2 (R - m)): keep its deepest columns */
    for (size_t c = 0; c < nc; c++)
      if (ctopc[c] != INT_MAX && sd[c] - R[c] > best) best = sd[c] - R[c];
    for (size_t c = 0; c < nc; c++)
      if (ctopc[c] != INT_MAX && sd[c] - R[c] >= best) ctop[c] = ctopc[c];
  }
cleanup:
  free(site);
  free(d2);
  free(sd);
  free(ctopc);
  return err;
}

static int fill_parts(const ffm_grid *g, const ff_mesh_input *in, const ff_mesh_opts *o, int nblur, double zg,
                      double *phi, ff_ctx *ctx) {
  int err = FF_OK;
  int nx = g->n[0], ny = g->n[1];
  size_t nc = (size_t)nx * ny;
  int *kmin = NULL, *top = NULL, *ctop = NULL;
  double *R = NULL, *f = NULL, Rmax = 0.0, h = g->h;
  unsigned char *site = NULL;
  FF_CALLOC(ctx, kmin, nc);
  FF_CALLOC(ctx, top, nc);
  FF_CALLOC(ctx, ctop, nc);
  FF_CALLOC(ctx, R, nc);
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      int c = j * nx + i;
      kmin[c] = INT_MAX;
      for (int k = 0; k < g->n[2] && kmin[c] == INT_MAX; k++)
        if (g->lab[ffm_vid(g, i, j, k)] != FFM_EMPTY) kmin[c] = k;
    }
  FF_TRY(fill_footprints(g, in, o, zg, kmin, top, R, &Rmax, ctx));
  if (Rmax == 0.0) goto cleanup; /* no FILL part, or none with a voxel */
  FF_TRY(fill_core(g, kmin, top, R, o->fatpad_margin, 2.0 * o->fatpad_margin, ctop, ctx));
  int clo[2] = {INT_MAX, INT_MAX}, chi[2] = {-1, -1}, ktop = 0;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      int t = ctop[j * nx + i];
      if (t < 0) continue;
      clo[0] = i < clo[0] ? i : clo[0], clo[1] = j < clo[1] ? j : clo[1];
      chi[0] = i > chi[0] ? i : chi[0], chi[1] = j > chi[1] ? j : chi[1];
      if (t > ktop) ktop = t;
    }
  /* the box reaches Rmax + 2h beyond the core, plus the blur's reach */
  int M = (int)ceil((Rmax + 2.0 * h) / h) + nblur + 1;
  int lo[3] = {clo[0] - M, clo[1] - M, 0}, hi[3] = {chi[0] + M, chi[1] + M, ktop + M};
  vbox B;
  vbox_set(&B, g, lo, hi);
  FF_CALLOC(ctx, site, B.nv);
  FF_CALLOC(ctx, f, B.nv);
  for (int k = B.lo[2]; k <= B.hi[2]; k++)
    for (int j = B.lo[1]; j <= B.hi[1]; j++)
      for (int i = B.lo[0]; i <= B.hi[0]; i++) site[vbox_id(&B, i, j, k)] = k < ctop[j * nx + i];
  FF_TRY(box_edt(g, &B, site, f, ctx));
#pragma omp parallel for schedule(static) num_threads(ffm_threads(ctx)) if (B.nv > g->par_min)
  for (int k = B.lo[2]; k <= B.hi[2]; k++)
    for (int j = B.lo[1]; j <= B.hi[1]; j++)
      for (int i = B.lo[0]; i <= B.hi[0]; i++) {
        double Rc = R[j * nx + i], dz = fmax(zg + Rc - centre(g, 2, k), 0.0);
        double a = sqrt(f[vbox_id(&B, i, j, k)] + dz * dz) - Rc;
        size_t v = ffm_vid(g, i, j, k);
        if (a < phi[v]) phi[v] = a;
      }
cleanup:
  free(kmin);
  free(top);
  free(ctop);
  free(R);
  free(site);
  free(f);
  return err;
}

/* ---- LAYER parts ---- */

static int part_layer(const ffm_grid *g, const ff_mesh_input *in, const ff_fatpad_part *fp, int nblur, double *phi,
                      ff_ctx *ctx) {
  int err = FF_OK;
  int b = fp->bone;
  unsigned char *site = NULL;
  double *f = NULL;
  ffm_tritree tt = {0};
  double bb[6], h = g->h, t = fp->thickness;
  ff_surface_bbox(&in->bone[b], bb);
  double x0 = bb[0] + fp->from * (bb[3] - bb[0]), x1 = bb[0] + fp->to * (bb[3] - bb[0]);
  int lo[3] = {INT_MAX, INT_MAX, INT_MAX}, hi[3] = {-1, -1, -1};
  for (int k = 0; k < g->n[2]; k++)
    for (int j = 0; j < g->n[1]; j++)
      for (int i = 0; i < g->n[0]; i++)
        if (g->lab[ffm_vid(g, i, j, k)] == b) {
          int c[3] = {i, j, k};
          for (int d = 0; d < 3; d++) lo[d] = c[d] < lo[d] ? c[d] : lo[d], hi[d] = c[d] > hi[d] ? c[d] : hi[d];
        }
  if (hi[0] < 0) goto cleanup;
  int M = (int)ceil((t + 3.0 * h) / h) + nblur + 1;
  for (int d = 0; d < 3; d++) lo[d] -= M, hi[d] += M;
  vbox B;
  vbox_set(&B, g, lo, hi);
  FF_CALLOC(ctx, site, B.nv);
  FF_CALLOC(ctx, f, B.nv);
  /* the bottom voxels: the bone's voxels (in its x range) with no voxel of the bone below */
  int nsite = 0;
  for (int k = B.lo[2]; k <= B.hi[2]; k++)
    for (int j = B.lo[1]; j <= B.hi[1]; j++)
      for (int i = B.lo[0]; i <= B.hi[0]; i++) {
        double xc = centre(g, 0, i);
        int s = g->lab[ffm_vid(g, i, j, k)] == b && xc >= x0 && xc <= x1 &&
                (k == 0 || g->lab[ffm_vid(g, i, j, k - 1)] != b);
        site[vbox_id(&B, i, j, k)] = (unsigned char)s;
        nsite += s;
      }
  if (nsite == 0) goto cleanup;
  FF_TRY(box_edt(g, &B, site, f, ctx));
  double cap2 = (t + 3.0 * h) * (t + 3.0 * h);
  FF_TRY(ffm_tritree_build(&tt, &in->bone[b], ctx));
#pragma omp parallel for schedule(static) num_threads(ffm_threads(ctx)) if (B.nv > g->par_min / 8)
  for (int k = B.lo[2]; k <= B.hi[2]; k++)
    for (int j = B.lo[1]; j <= B.hi[1]; j++)
      for (int i = B.lo[0]; i <= B.hi[0]; i++) {
        double ds = sqrt(f[vbox_id(&B, i, j, k)]), a2 = ds - (t + 1.5 * h), a;
        if (a2 > 0.5 * h) a = a2; /* far from the bottom voxels: the exact term cannot win */
        else {
          double p[3] = {centre(g, 0, i), centre(g, 1, j), centre(g, 2, k)}, q[3];
          a = smax(sqrt(ffm_tritree_closest(&tt, p, cap2, q)) - t, a2, 0.5 * h);
        }
        size_t v = ffm_vid(g, i, j, k);
        phi[v] = smin(phi[v], a, 2.0 * h); /* fills the slits between neighbouring toes' layers */
      }
cleanup:
  ffm_tritree_free(&tt);
  free(site);
  free(f);
  return err;
}

/* ---- the union, its blur, the ground ---- */

/* One pass of the (1,2,1)/4 filter along each axis; beyond the grid the field is continued
 * linearly from its last two values, so a linear field is left as it is. */
static int blur(const ffm_grid *g, double *phi, ff_ctx *ctx) {
  int nmax = g->n[0] > g->n[1] ? g->n[0] : g->n[1];
  if (g->n[2] > nmax) nmax = g->n[2];
  int fail = 0;
  for (int axis = 0; axis < 3; axis++) {
    int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3, n = g->n[axis];
    if (n < 2) continue;
    size_t str[3] = {1, (size_t)g->n[0], (size_t)g->n[0] * g->n[1]};
    long nlines = (long)g->n[a1] * g->n[a2];
#pragma omp parallel reduction(| : fail) num_threads(ffm_threads(ctx)) if (g->nvox > g->par_min)
    {
      double *buf = malloc(((size_t)nmax + 2) * sizeof(double));
      if (!buf) fail = 1;
      else {
#pragma omp for schedule(static)
        for (long L = 0; L < nlines; L++) {
          size_t base = (L % g->n[a1]) * str[a1] + (L / g->n[a1]) * str[a2];
          for (int q = 0; q < n; q++) buf[q + 1] = phi[base + q * str[axis]];
          buf[0] = 2.0 * buf[1] - buf[2];
          buf[n + 1] = 2.0 * buf[n] - buf[n - 1];
          for (int q = 0; q < n; q++) phi[base + q * str[axis]] = 0.25 * (buf[q] + 2.0 * buf[q + 1] + buf[q + 2]);
        }
      }
      free(buf);
    }
  }
  return fail ? ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (skin blur)") : FF_OK;
}

int ffm_skin_build(ffm_grid *g, const ff_mesh_input *in, const ff_mesh_opts *o, int kground, const uint32_t *zone,
                   ffm_skin *sk, ff_ctx *ctx) {
  int err = FF_OK;
  memset(sk, 0, sizeof(*sk));
  if (in->nfat == 0) return FF_OK;
  for (int d = 0; d < 3; d++) sk->n[d] = g->n[d], sk->o[d] = g->o[d];
  sk->h = g->h;
  sk->zg = g->o[2] + kground * g->h;
  int nblur = o->fatpad_blur > 0 ? o->fatpad_blur : 0;
  FF_CALLOC(ctx, sk->phi, g->nvox);
  for (size_t v = 0; v < g->nvox; v++) sk->phi[v] = PHI_FAR;
  FF_TRY(fill_parts(g, in, o, nblur, sk->zg, sk->phi, ctx));
  for (int p = 0; p < in->nfat; p++)
    if (in->fat[p].kind == FF_FATPAD_LAYER) FF_TRY(part_layer(g, in, &in->fat[p], nblur, sk->phi, ctx));
  for (int it = 0; it < nblur; it++) FF_TRY(blur(g, sk->phi, ctx));
  int lfat = in->nbone + in->nart;
  for (int k = 0; k < g->n[2]; k++) {
    double below = sk->zg - centre(g, 2, k); /* the ground's own field: the pad stays above it */
    for (int j = 0; j < g->n[1]; j++)
      for (int i = 0; i < g->n[0]; i++) {
        size_t v = ffm_vid(g, i, j, k);
        if (sk->phi[v] < below) sk->phi[v] = below;
        for (int q = 0; q < o->ncut; q++) {
          /* a cut plane's own field: the skin closes flat on it (everywhere, or where it cuts) */
          const double *c = o->cut[q].plane;
          if (o->cut[q].nremoved > 0 && !(zone[v] & (1u << q))) continue;
          double beyond = c[0] * centre(g, 0, i) + c[1] * centre(g, 1, j) + c[2] * centre(g, 2, k) - c[3];
          if (sk->phi[v] < beyond) sk->phi[v] = beyond;
        }
        if (k >= kground && g->lab[v] == FFM_EMPTY && sk->phi[v] <= 0.0) g->lab[v] = lfat;
      }
  }
cleanup:
  if (err) ffm_skin_free(sk);
  return err;
}

double ffm_skin_eval(const ffm_skin *sk, const double p[3], double grad[3]) {
  int i0[3];
  double t[3];
  for (int d = 0; d < 3; d++) {
    double u = (p[d] - sk->o[d]) / sk->h - 0.5;
    int i = (int)floor(u);
    if (i > sk->n[d] - 2) i = sk->n[d] - 2;
    if (i < 0) i = 0;
    i0[d] = i;
    t[d] = sk->n[d] > 1 ? u - i : 0.0; /* outside [0, 1] beyond the outermost centres: linear */
  }
  double c[2][2][2];
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 2; b++)
      for (int e = 0; e < 2; e++) {
        int x = i0[0] + e, y = i0[1] + b, z = i0[2] + a;
        if (x > sk->n[0] - 1) x = sk->n[0] - 1;
        if (y > sk->n[1] - 1) y = sk->n[1] - 1;
        if (z > sk->n[2] - 1) z = sk->n[2] - 1;
        c[a][b][e] = sk->phi[((size_t)z * sk->n[1] + y) * sk->n[0] + x];
      }
  double wx[2] = {1.0 - t[0], t[0]}, wy[2] = {1.0 - t[1], t[1]}, wz[2] = {1.0 - t[2], t[2]};
  double f = 0.0, g[3] = {0.0, 0.0, 0.0};
  const double sgn[2] = {-1.0, 1.0};
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 2; b++)
      for (int e = 0; e < 2; e++) {
        double v = c[a][b][e];
        f += wz[a] * wy[b] * wx[e] * v;
        g[0] += wz[a] * wy[b] * sgn[e] * v;
        g[1] += wz[a] * sgn[b] * wx[e] * v;
        g[2] += sgn[a] * wy[b] * wx[e] * v;
      }
  if (grad)
    for (int d = 0; d < 3; d++) grad[d] = g[d] / sk->h;
  return f;
}
