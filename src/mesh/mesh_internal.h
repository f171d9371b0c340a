/* Helpers shared by the files of src/mesh (not public API). */
#ifndef FOOTFE_MESH_INTERNAL_H
#define FOOTFE_MESH_INTERNAL_H

#include "footfe/mesh.h"

#include <stdint.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Threads for the parallel loops: ctx->nthreads if set, else the OpenMP default. The loops only
 * write their own items, so results do not depend on it. */
static inline int ffm_threads(const ff_ctx *ctx) {
#ifdef _OPENMP
  return ctx && ctx->nthreads > 0 ? ctx->nthreads : omp_get_max_threads();
#else
  (void)ctx;
  return 1;
#endif
}

static inline double ffm_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void ffm_cross(const double *a, const double *b, double *c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Crossing of the ray {(t, u, v): t real} (parallel to x through y = u, z = v) with triangle
 * p0 p1 p2 under the symbolic-perturbation rule of surface.c: returns +1 if it crosses a
 * triangle facing +x, -1 facing -x, 0 if it misses; *xc = x of the crossing. */
int ffm_ray_cross(const double *p0, const double *p1, const double *p2, double u, double v, double *xc);

/* Closest point q to p on triangle abc (surface.c). */
void ffm_closest_on_tri(const double *p, const double *a, const double *b, const double *c, double *q);

/* Label of a voxel: FFM_EMPTY, a bone index b (0 <= b < nbone), nbone + a for the cartilage
 * of articulation a, nbone + nart for the fat pad. */
#define FFM_EMPTY (-1)

/* The working voxel grid of the mesher: n voxels per axis, corner (0,0,0) at o, edge h, one
 * label per voxel (x fastest). */
typedef struct ffm_grid {
  int n[3];
  double o[3], h;
  size_t nvox;
  int *lab;
  size_t par_min; /* opts->parallel_min */
} ffm_grid;

static inline size_t ffm_vid(const ffm_grid *g, int i, int j, int k) {
  return ((size_t)k * g->n[1] + j) * g->n[0] + i;
}

/* In-place squared Euclidean distance transform (voxel units) of f on an n[0] x n[1] x n[2] box:
 * f is 0 on the sites and FFM_EDT_INF elsewhere (voxel.c; Felzenszwalb & Huttenlocher 2012). */
#define FFM_EDT_INF 1e20
int ffm_edt_3d(double *f, const int n[3], size_t par_min, ff_ctx *ctx);

/* Triangles of a surface binned in a uniform grid of cells of edge r over its box grown by r;
 * each triangle is listed in every cell its own box grown by r touches, so the triangles within
 * r of a point are all listed in the point's cell (surface.c). */
typedef struct ffm_trigrid {
  const ff_surface *s;
  double r, lo[3];
  int dim[3];
  int *start, *list; /* CSR: cell c holds list[start[c] .. start[c+1]) */
} ffm_trigrid;
int ffm_trigrid_build(ffm_trigrid *tg, const ff_surface *s, double r, ff_ctx *ctx);
void ffm_trigrid_free(ffm_trigrid *tg);
/* Closest point q of the surface to p among the triangles of p's cell, if closer than r:
 * returns the squared distance, or r*r with q = p when none is (or p is outside the grid). */
double ffm_trigrid_closest(const ffm_trigrid *tg, const double p[3], double q[3]);

/* A bounding-box tree over the triangles of a surface (median splits, leaves of <= 4
 * triangles) for exact closest-point queries at any distance (surface.c). */
typedef struct ffm_tritree {
  const ff_surface *s;
  int nnode;
  double *box;    /* 6 per node: lo[3], hi[3] */
  int *right;     /* per node: index of the second child (the first is node + 1), -1 for a leaf */
  int *first, *count; /* per node: its triangles are tri[first .. first + count) */
  int *tri;
} ffm_tritree;
int ffm_tritree_build(ffm_tritree *tt, const ff_surface *s, ff_ctx *ctx);
void ffm_tritree_free(ffm_tritree *tt);
/* Squared distance from p to the surface if below cap2 (q = the closest point), else cap2 and
 * q = p. */
double ffm_tritree_closest(const ffm_tritree *tt, const double p[3], double cap2, double q[3]);
/* The same, with the closest point's triangle in *tri (-1 when none is closer than the cap). */
double ffm_tritree_closest_tri(const ffm_tritree *tt, const double p[3], double cap2, double q[3], int *tri);

/* The smooth skin of the plantar soft tissue (skin.c): a distance-like field phi at the voxel
 * centres, < 0 inside the envelope, whose zero level is the skin. */
typedef struct ffm_skin {
  double *phi;       /* nvox values (mm); NULL if there is no pad */
  int n[3];
  double o[3], h, zg;
} ffm_skin;
/* Build phi for the fat-pad parts of in and label every empty voxel at or above the ground whose
 * centre lies inside it as fat pad (label nbone + nart). */
int ffm_skin_build(ffm_grid *g, const ff_mesh_input *in, const ff_mesh_opts *o, int kground, const uint32_t *zone,
                   ffm_skin *sk, ff_ctx *ctx);
void ffm_skin_free(ffm_skin *sk);
/* phi at p by trilinear interpolation of the centre values (linear extrapolation beyond the
 * outermost centres, so the flat sole stays exact down to the ground); grad (may be NULL) gets
 * the gradient of the interpolant. */
double ffm_skin_eval(const ffm_skin *sk, const double p[3], double grad[3]);

/* Taubin smoothing of the surface and interface nodes (smooth.c). lab is the voxel label grid
 * of dims d; node_of_corner maps grid corner index to node or -1. */
int ffm_smooth(ff_hexmesh *m, const int *lab, const int *node_of_corner, const ff_mesh_opts *o, int kground,
               ff_ctx *ctx);

/* Move the boundary nodes of each bone onto its surface (closest point), with the same
 * Jacobian guard (smooth.c). */
int ffm_project(ff_hexmesh *m, const ff_mesh_input *in, const ff_mesh_opts *o, ff_ctx *ctx);
/* Move the free skin nodes of the pad (on the outer boundary, fat pad only, not on the flat
 * sole) onto the zero level of sk, with the same guard (smooth.c). */
int ffm_skin_project(ff_hexmesh *m, const ffm_skin *sk, const ff_mesh_opts *o, ff_ctx *ctx);
/* Set FF_NODE_MOVED on nodes whose x differs from x0. */
void ffm_mark_moved(ff_hexmesh *m);

#endif
