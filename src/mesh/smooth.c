/* Boundary smoothing of the voxel mesh: Taubin's lambda|mu filter (Taubin 1995, "A signal
 * processing approach to fair surface design") on the nodes of the outer surface and of the
 * interfaces between tissues, with every move checked against the scaled Jacobians of the
 * elements around the node and undone if it would take one below the threshold.
 *
 * Each node is classified by the labels of the 8 voxels around it: one label = interior (fixed);
 * two = a surface node, smoothed with its neighbours along grid edges that lie on that surface;
 * three or more = a junction (where surfaces meet): smoothed along the junction curve if exactly
 * two of its edges lie on junctions, fixed otherwise (corners). Ground nodes keep z = z_ground.
 * Displacements of one half-step are computed from the same positions (Jacobi) and then applied
 * node by node in index order, so the result does not depend on threads. */
#include "footfe/mesh.h"
#include "mesh/mesh_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int grid_label(const ff_hexmesh *m, const int *lab, int x, int y, int z) {
  if (x < 0 || y < 0 || z < 0 || x >= m->dims[0] || y >= m->dims[1] || z >= m->dims[2]) return FFM_EMPTY;
  return lab[((size_t)z * m->dims[1] + y) * m->dims[0] + x];
}

static int count_distinct(const int *l, int n) {
  int d = 0;
  for (int i = 0; i < n; i++) {
    int seen = 0;
    for (int j = 0; j < i; j++) seen |= l[j] == l[i];
    d += !seen;
  }
  return d;
}

int ffm_smooth(ff_hexmesh *m, const int *lab, const int *node_of, const ff_mesh_opts *o, int kground,
               ff_ctx *ctx) {
  int err = FF_OK;
  int *nbr = NULL, *nnbr = NULL, *estart = NULL, *elist = NULL;
  double *disp = NULL, *sj = NULL;
  int nn = m->nnode, ne = m->nhex;
  int cx = m->dims[0] + 1, cy = m->dims[1] + 1;
  if (o->smooth_iters <= 0) return FF_OK;
  FF_CALLOC(ctx, nbr, 6 * (size_t)nn);
  FF_CALLOC(ctx, nnbr, nn);
  FF_CALLOC(ctx, disp, 3 * (size_t)nn);
  FF_CALLOC(ctx, sj, ne);
  FF_CALLOC(ctx, estart, (size_t)nn + 1);
  FF_CALLOC(ctx, elist, 8 * (size_t)ne);
  /* node -> elements */
  for (int e = 0; e < ne; e++)
    for (int c = 0; c < 8; c++) estart[m->hex[8 * e + c] + 1]++;
  for (int n = 0; n < nn; n++) estart[n + 1] += estart[n];
  {
    int *fill = nnbr; /* borrowed as a counter, reset below */
    for (int e = 0; e < ne; e++)
      for (int c = 0; c < 8; c++) {
        int n = m->hex[8 * e + c];
        elist[estart[n] + fill[n]++] = e;
      }
    memset(nnbr, 0, (size_t)nn * sizeof(int));
  }
  /* classification and smoothing neighbours */
  for (int n = 0; n < nn; n++) {
    int i = (int)lround((m->x0[3 * n] - m->origin[0]) / m->h);
    int j = (int)lround((m->x0[3 * n + 1] - m->origin[1]) / m->h);
    int k = (int)lround((m->x0[3 * n + 2] - m->origin[2]) / m->h);
    int l8[8];
    for (int c = 0; c < 8; c++) l8[c] = grid_label(m, lab, i - 1 + (c & 1), j - 1 + ((c >> 1) & 1), k - 1 + (c >> 2));
    int nl = count_distinct(l8, 8);
    if (nl <= 1) continue;
    int cand[6], ncand = 0;
    for (int axis = 0; axis < 3; axis++)
      for (int dir = -1; dir <= 1; dir += 2) {
        int p[3] = {i, j, k};
        p[axis] += dir;
        if (p[0] < 0 || p[1] < 0 || p[2] < 0 || p[0] >= cx || p[1] >= cy || p[2] > m->dims[2]) continue;
        int nb = node_of[((size_t)p[2] * cy + p[1]) * cx + p[0]];
        if (nb < 0) continue;
        /* the 4 voxels around the edge: along axis at index min(c, c+dir), the other two axes
         * at offsets -1 and 0 */
        int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3, l4[4];
        for (int q = 0; q < 4; q++) {
          int v[3];
          v[axis] = dir > 0 ? (axis == 0 ? i : axis == 1 ? j : k) : (axis == 0 ? i : axis == 1 ? j : k) - 1;
          v[a1] = (a1 == 0 ? i : a1 == 1 ? j : k) - 1 + (q & 1);
          v[a2] = (a2 == 0 ? i : a2 == 1 ? j : k) - 1 + (q >> 1);
          l4[q] = grid_label(m, lab, v[0], v[1], v[2]);
        }
        int el = count_distinct(l4, 4);
        if ((nl == 2 && el == 2) || (nl >= 3 && el >= 3)) cand[ncand++] = nb;
      }
    if (nl >= 3 && ncand != 2) continue; /* a corner where junction curves meet */
    if (ncand == 0) continue;
    memcpy(nbr + 6 * n, cand, (size_t)ncand * sizeof(int));
    nnbr[n] = ncand;
  }
  for (int e = 0; e < ne; e++) sj[e] = ff_hex_min_scaled_jacobian(m->x, m->hex + 8 * e);
  double thr = o->min_scaled_jacobian, zg = m->origin[2] + kground * m->h;
  for (int it = 0; it < o->smooth_iters; it++)
    for (int half = 0; half < 2; half++) {
      double step = half == 0 ? o->smooth_lambda : o->smooth_mu;
      for (int n = 0; n < nn; n++) {
        disp[3 * n] = disp[3 * n + 1] = disp[3 * n + 2] = 0.0;
        if (!nnbr[n]) continue;
        for (int d = 0; d < 3; d++) {
          double s = 0.0;
          for (int q = 0; q < nnbr[n]; q++) s += m->x[3 * nbr[6 * n + q] + d];
          disp[3 * n + d] = step * (s / nnbr[n] - m->x[3 * n + d]);
        }
        if (m->node_flags[n] & FF_NODE_GROUND) disp[3 * n + 2] = 0.0;
      }
      for (int n = 0; n < nn; n++) {
        if (!nnbr[n]) continue;
        double old[3] = {m->x[3 * n], m->x[3 * n + 1], m->x[3 * n + 2]};
        for (int d = 0; d < 3; d++) m->x[3 * n + d] += disp[3 * n + d];
        if (m->node_flags[n] & FF_NODE_GROUND) m->x[3 * n + 2] = zg;
        int ok = 1;
        double nsj[8];
        for (int q = estart[n]; q < estart[n + 1] && ok; q++) {
          int e = elist[q];
          double s = ff_hex_min_scaled_jacobian(m->x, m->hex + 8 * e);
          nsj[q - estart[n]] = s;
          if (s <= 0.0 || (s < thr && s < sj[e])) ok = 0;
        }
        if (ok) {
          for (int q = estart[n]; q < estart[n + 1]; q++) sj[elist[q]] = nsj[q - estart[n]];
          m->stats.smooth_moved++;
        } else {
          memcpy(m->x + 3 * n, old, sizeof(old));
          m->stats.smooth_rejected++;
        }
      }
    }
  for (int n = 0; n < nn; n++)
    if (m->x[3 * n] != m->x0[3 * n] || m->x[3 * n + 1] != m->x0[3 * n + 1] || m->x[3 * n + 2] != m->x0[3 * n + 2])
      m->node_flags[n] |= FF_NODE_MOVED;
cleanup:
  free(nbr);
  free(nnbr);
  free(disp);
  free(sj);
  free(estart);
  free(elist);
  return err;
}
