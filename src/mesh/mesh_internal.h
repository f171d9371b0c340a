/* Helpers shared by the files of src/mesh (not public API). */
#ifndef FOOTFE_MESH_INTERNAL_H
#define FOOTFE_MESH_INTERNAL_H

#include "footfe/mesh.h"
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

/* Taubin smoothing of the surface and interface nodes (smooth.c). lab is the voxel label grid
 * of dims d; node_of_corner maps grid corner index to node or -1. */
int ffm_smooth(ff_hexmesh *m, const int *lab, const int *node_of_corner, const ff_mesh_opts *o, int kground,
               ff_ctx *ctx);

/* Move the boundary nodes of each bone onto its surface (closest point), with the same
 * Jacobian guard (smooth.c). */
int ffm_project(ff_hexmesh *m, const ff_mesh_input *in, const ff_mesh_opts *o, ff_ctx *ctx);
/* Set FF_NODE_MOVED on nodes whose x differs from x0. */
void ffm_mark_moved(ff_hexmesh *m);

#endif
