/* Boundary smoothing of the voxel mesh: Taubin's lambda|mu filter (Taubin 1995, "A signal
 * processing approach to fair surface design") on the nodes of the outer surface and of the
 * interfaces between tissues, with every move checked against the scaled Jacobians of the
 * elements around the node and undone if it would take one below the threshold.
 *
 * Each node is classified by the labels of the 8 voxels around it: one label = interior (fixed);
 * two = a surface node, smoothed with its neighbours along grid edges that lie on that surface;
 * three or more = a junction (where surfaces meet): smoothed along the junction curve if exactly
 * two of its edges lie on junctions, fixed otherwise (corners). Ground nodes (the flat sole) keep
 * z = z_ground; no node of the ground plane goes below it.
 * Displacements of one half-step are computed from the same positions (Jacobi) and then applied
 * node by node in index order, so the result does not depend on threads.
 *
 * Then (ffm_project) every node on a bone's boundary (but a bridge's between the pieces of a bone
 * of several surfaces) is moved onto that bone's triangle
 * surface, at its closest point, so that bone volume and the articular gaps come from the
 * geometry rather than from the voxel staircase; again a move that would degrade an element
 * below the threshold is halved, twice, and then undone. ffm_skin_project does the same for the
 * free skin nodes of the fat pad and the smooth skin of skin.c. */
#include "footfe/mesh.h"
#include "mesh/mesh_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* node -> elements in CSR form (estart[nnode+1], elist[8 nhex]) */
static int node_elements(const ff_hexmesh *m, int **estart_out, int **elist_out, ff_ctx *ctx) {
  int err = FF_OK;
  int *estart = NULL, *elist = NULL, *fill = NULL;
  FF_CALLOC(ctx, estart, (size_t)m->nnode + 1);
  FF_CALLOC(ctx, elist, 8 * (size_t)m->nhex);
  FF_CALLOC(ctx, fill, m->nnode);
  for (int e = 0; e < m->nhex; e++)
    for (int c = 0; c < 8; c++) estart[m->hex[8 * e + c] + 1]++;
  for (int n = 0; n < m->nnode; n++) estart[n + 1] += estart[n];
  for (int e = 0; e < m->nhex; e++)
    for (int c = 0; c < 8; c++) {
      int n = m->hex[8 * e + c];
      elist[estart[n] + fill[n]++] = e;
    }
  *estart_out = estart;
  *elist_out = elist;
  estart = elist = NULL;
cleanup:
  free(estart);
  free(elist);
  free(fill);
  return err;
}

/* Move node n by d (scaled by f), keep it if no element around it drops below the threshold
 * (or below where it was); sj holds the current element qualities. Returns 1 if kept. */
static int try_move(ff_hexmesh *m, int n, const double *d, double f, const int *estart, const int *elist, double *sj,
                    double thr) {
  double old[3] = {m->x[3 * n], m->x[3 * n + 1], m->x[3 * n + 2]}, nsj[8];
  for (int k = 0; k < 3; k++) m->x[3 * n + k] = old[k] + f * d[k];
  for (int q = estart[n]; q < estart[n + 1]; q++) {
    int e = elist[q];
    double s = ff_hex8_min_scaled_jacobian(m->x, m->hex + 8 * e);
    nsj[q - estart[n]] = s;
    if (s <= 0.0 || (s < thr && s < sj[e])) {
      memcpy(m->x + 3 * n, old, sizeof(old));
      return 0;
    }
  }
  for (int q = estart[n]; q < estart[n + 1]; q++) sj[elist[q]] = nsj[q - estart[n]];
  return 1;
}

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
  FF_TRY(node_elements(m, &estart, &elist, ctx));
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
  for (int e = 0; e < ne; e++) sj[e] = ff_hex8_min_scaled_jacobian(m->x, m->hex + 8 * e);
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
        /* nodes on the ground plane off the flat sole may rise onto the rounded edge, not sink */
        else if (m->x0[3 * n + 2] == zg && m->x[3 * n + 2] + disp[3 * n + 2] < zg) disp[3 * n + 2] = zg - m->x[3 * n + 2];
      }
      for (int n = 0; n < nn; n++) {
        if (!nnbr[n]) continue;
        if (m->node_flags[n] & FF_NODE_GROUND) m->x[3 * n + 2] = zg; /* exactly, whatever round-off did */
        if (try_move(m, n, disp + 3 * n, 1.0, estart, elist, sj, thr)) m->stats.smooth_moved++;
        else m->stats.smooth_rejected++;
      }
    }
cleanup:
  free(nbr);
  free(nnbr);
  free(disp);
  free(sj);
  free(estart);
  free(elist);
  return err;
}

/* Apply the displacements disp of nodes[0..nnod) in order, each with the guard, retried at 1/2
 * and 1/4 of the way; pst[n] becomes 2 (all the way) or 1 (part way), unchanged if refused. */
static void apply_guarded(ff_hexmesh *m, const int *nodes, int nnod, const double *disp, const int *estart,
                          const int *elist, double *sj, double thr, int *pst) {
  for (int q = 0; q < nnod; q++) {
    int n = nodes[q], ok = 0, tries = 0;
    for (; tries < 3 && !ok; tries++) ok = try_move(m, n, disp + 3 * n, ldexp(1.0, -tries), estart, elist, sj, thr);
    if (ok && pst[n] < 2) pst[n] = tries == 1 ? 2 : 1;
  }
}

int ffm_project(ff_hexmesh *m, const ff_mesh_input *in, const ff_mesh_opts *o, ff_ctx *ctx) {
  int err = FF_OK;
  int *estart = NULL, *elist = NULL, *nodes = NULL, *pst = NULL;
  double *sj = NULL, *disp = NULL;
  ffm_trigrid tg = {0};
  FF_TRY(node_elements(m, &estart, &elist, ctx));
  FF_CALLOC(ctx, sj, m->nhex);
  FF_CALLOC(ctx, disp, 3 * (size_t)m->nnode);
  FF_CALLOC(ctx, nodes, m->nnode);
  FF_CALLOC(ctx, pst, m->nnode);
  for (int e = 0; e < m->nhex; e++) sj[e] = ff_hex8_min_scaled_jacobian(m->x, m->hex + 8 * e);
  /* Nodes are searched within r of the surface: a boundary node of the voxel bone is within
   * sqrt(3) h of it, smoothing moves it by less than h. */
  double r = 3.0 * m->h;
  for (int b = 0; b < in->nbone; b++) {
    int nnod = 0;
    for (int n = 0; n < m->nnode; n++)
      if (m->node_bone[n] == b && (m->node_flags[n] & (FF_NODE_BONE_SURFACE | FF_NODE_BRIDGE)) == FF_NODE_BONE_SURFACE)
        nodes[nnod++] = n;
    if (nnod == 0) continue;
    ffm_trigrid_free(&tg);
    FF_TRY(ffm_trigrid_build(&tg, &in->bone[b], r, ctx));
    /* Rounds: a node that could not go all the way may, once its neighbours have moved. */
    for (int q = 0; q < nnod; q++) pst[nodes[q]] = 0;
    for (int round = 0; round < o->project_rounds; round++) {
#pragma omp parallel for schedule(static) num_threads(ffm_threads(ctx)) if ((size_t)nnod > o->parallel_min / 64)
      for (int q = 0; q < nnod; q++) {
        int n = nodes[q];
        const double *p = m->x + 3 * n;
        double bq[3];
        ffm_trigrid_closest(&tg, p, bq);
        for (int d = 0; d < 3; d++) disp[3 * n + d] = bq[d] - p[d];
        if (m->node_flags[n] & FF_NODE_GROUND) disp[3 * n + 2] = 0.0;
      }
      apply_guarded(m, nodes, nnod, disp, estart, elist, sj, o->min_scaled_jacobian, pst);
    }
    for (int q = 0; q < nnod; q++) {
      int n = nodes[q];
      if (pst[n] > 0) m->stats.project_moved++;
      if (pst[n] == 1) m->stats.project_partial++;
      if (pst[n] == 0) m->stats.project_rejected++;
    }
  }
cleanup:
  ffm_trigrid_free(&tg);
  free(estart);
  free(elist);
  free(nodes);
  free(pst);
  free(sj);
  free(disp);
  return err;
}

/* The target of a free skin node of the pad: the zero level of phi, by Newton steps along the
 * gradient of the interpolant from x (phi is close to a distance, |grad| ~ 1); d = target - x,
 * 0 if the level set is farther than 2h (then it is not this node's). */
static void skin_target(const ffm_skin *sk, const double *x, double h, double *d) {
  double p[3] = {x[0], x[1], x[2]}, g[3];
  d[0] = d[1] = d[2] = 0.0;
  for (int it = 0; it < 12; it++) {
    double f = ffm_skin_eval(sk, p, g), gg = ffm_dot(g, g);
    if (fabs(f) < 1e-6 * h) break;
    if (!(gg > 1e-12)) return;
    for (int k = 0; k < 3; k++) p[k] -= f * g[k] / gg;
  }
  double dd[3] = {p[0] - x[0], p[1] - x[1], p[2] - x[2]};
  if (ffm_dot(dd, dd) > 4.0 * h * h) return;
  memcpy(d, dd, sizeof(dd));
}

int ffm_skin_project(ff_hexmesh *m, const ffm_skin *sk, const ff_mesh_opts *o, ff_ctx *ctx) {
  int err = FF_OK;
  int *estart = NULL, *elist = NULL, *nodes = NULL, *pst = NULL;
  unsigned char *pad = NULL;
  double *sj = NULL, *disp = NULL;
  if (!sk->phi) return FF_OK;
  FF_TRY(node_elements(m, &estart, &elist, ctx));
  FF_CALLOC(ctx, sj, m->nhex);
  FF_CALLOC(ctx, disp, 3 * (size_t)m->nnode);
  FF_CALLOC(ctx, nodes, m->nnode);
  FF_CALLOC(ctx, pst, m->nnode);
  FF_CALLOC(ctx, pad, m->nnode);
  for (int e = 0; e < m->nhex; e++) {
    sj[e] = ff_hex8_min_scaled_jacobian(m->x, m->hex + 8 * e);
    if (m->tissue[e] == FF_TISSUE_FAT_PAD)
      for (int c = 0; c < 8; c++) pad[m->hex[8 * e + c]] = 1;
  }
  /* the free skin nodes: on the outer boundary, used by fat-pad elements only (not on a bone or
   * cartilage), not on the flat sole */
  int nnod = 0;
  for (int n = 0; n < m->nnode; n++) {
    unsigned f = m->node_flags[n];
    if (pad[n] && (f & FF_NODE_SKIN) && !(f & (FF_NODE_INTERFACE | FF_NODE_BONE_SURFACE | FF_NODE_GROUND)))
      nodes[nnod++] = n;
  }
  /* Three rounds: a node held back by an element may go once its neighbours have moved. How far
   * a node gets is set by the guard: where the skin crosses the voxels obliquely, an element with
   * two faces on the skin cannot lie flat across it (docs/mesher.md 3.4). */
  for (int round = 0; round < 3; round++) {
#pragma omp parallel for schedule(static) num_threads(ffm_threads(ctx)) if ((size_t)nnod > o->parallel_min / 64)
    for (int q = 0; q < nnod; q++) skin_target(sk, m->x + 3 * nodes[q], m->h, disp + 3 * nodes[q]);
    apply_guarded(m, nodes, nnod, disp, estart, elist, sj, o->min_scaled_jacobian, pst);
  }
  m->stats.skin_max_off = 0.0;
  for (int q = 0; q < nnod; q++) {
    int n = nodes[q];
    if (pst[n] > 0) m->stats.skin_moved++;
    if (pst[n] == 1) m->stats.skin_partial++;
    if (pst[n] == 0) m->stats.skin_rejected++;
    double off = fabs(ffm_skin_eval(sk, m->x + 3 * n, NULL));
    if (off > m->stats.skin_max_off) m->stats.skin_max_off = off;
  }
cleanup:
  free(estart);
  free(elist);
  free(nodes);
  free(pst);
  free(pad);
  free(sj);
  free(disp);
  return err;
}

void ffm_mark_moved(ff_hexmesh *m) {
  for (int n = 0; n < m->nnode; n++)
    if (m->x[3 * n] != m->x0[3 * n] || m->x[3 * n + 1] != m->x0[3 * n + 1] || m->x[3 * n + 2] != m->x0[3 * n + 2])
      m->node_flags[n] |= FF_NODE_MOVED;
}
