/* A case as a solvable model (see footfe/case.h and docs/cases.md): the foot meshed in its
 * neutral pose with the toes realigned, turned by the subphase's inclination and set on the
 * ground at its lowest skin point, the skin in contact with a rigid ground, the trochlea coupled
 * to the ankle centre (rotation and horizontal translation held by the shank), and every load of
 * the case on its region along its line of action. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/case.h"
#include "footfe/solver.h"

void ff_case_model_init(ff_case_model *cm) {
  memset(cm, 0, sizeof(*cm));
  ff_foot_mesh_init(&cm->fm);
  cm->ankle_set = -1;
}

void ff_case_model_free(ff_case_model *cm) {
  if (!cm) return;
  ff_foot_mesh_free(&cm->fm);
  free(cm->x_neutral);
  free(cm->applied);
  memset(cm, 0, sizeof(*cm));
}


static double norm3(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

static int unit_or_zero(double *v) {
  double l = norm3(v);
  if (!(l > 0)) return 0;
  for (int i = 0; i < 3; i++) v[i] /= l;
  return 1;
}

static int add_set(ff_model *m, const char *name, int n, const int *items, ff_ctx *ctx) {
  int err = FF_OK;
  ff_set *s = realloc(m->nset, sizeof(ff_set) * (size_t)(m->nnset + 1));
  FF_CHECK(ctx, s != NULL, FF_ERR_MEMORY, "out of memory (sets)");
  m->nset = s;
  ff_set *t = &s[m->nnset];
  memset(t, 0, sizeof(*t));
  FF_TRY(ff_strdup(name, &t->name, ctx));
  FF_CALLOC(ctx, t->item, n);
  memcpy(t->item, items, sizeof(int) * (size_t)n);
  t->n = n;
  m->nnset++;
cleanup:
  return err;
}

/* ---- lines of action ------------------------------------------------------------------------ */

/* A tendon path point where the subphase puts it (neutral frame): shank points turned about the
 * ankle axis by the ankle angle, foot points moved with their bone (the toes' realignment). */
static void pose_point(const ff_case_model *cm, const double *Rank, const ff_tendon_point *p, double *q) {
  if (p->body == FF_BODY_SHANK) ff_foot_xform_point(Rank, p->p, q);
  else ff_foot_xform_point(cm->fm.bone_xform + 12 * p->body, p->p, q);
}

static void segment(const ff_case_model *cm, const double *Rank, const ff_tendon *t, int from, int to, double *u) {
  double a[3], b[3];
  pose_point(cm, Rank, &t->point[from], a);
  pose_point(cm, Rank, &t->point[to], b);
  for (int i = 0; i < 3; i++) u[i] = b[i] - a[i];
  unit_or_zero(u);
}

/* The force of the case load along tendon name, 0 if the case has none. */
static double tendon_force(const ff_case *c, const char *name) {
  for (int i = 0; i < c->nload; i++)
    if (c->load[i].direction == FF_DIRECTION_TENDON && !strcmp(c->load[i].tendon, name)) return c->load[i].force;
  return 0;
}

/* The first of the path points of tendon t that lie on the bone of its insertion (the last
 * point): where the tendon leaves that bone, towards point [return - 1]. */
static int leave_index(const ff_tendon *t) {
  int j = t->npoint - 1;
  while (j > 1 && t->point[j - 1].body == t->point[t->npoint - 1].body) j--;
  return j;
}

/* The part of region g on bone `body`, if every part of g is on a bone of its own; else -1. */
static int part_on_bone(const ff_foot_region *g, int body) {
  int k0 = -1;
  for (int k = 0; k < g->npart; k++) {
    for (int q = 0; q < k; q++)
      if (g->part[q].bone == g->part[k].bone) return -1;
    if (g->part[k].bone == body) k0 = k;
  }
  return k0;
}

/* A tendon that runs along its insertion bone before it leaves it (FHL, EHL along the hallux)
 * presses on the bone at every path point there: at P_k, T (u_k,k-1 + u_k,k+1), and at the
 * insertion T u_n,n-1. On the one body these forces sum to T u_j,j-1 acting at P_j, the point
 * where the tendon leaves the bone (the pairs along the bone's own segments cancel). That is
 * the tendon's whole action on the bone, and it is applied there (*via set, the bone in
 * *via_bone) rather than as the last segment's pull at the insertion: the same force at the
 * tip of a long bone is a different moment about its proximal joint, and, as a dead load, one
 * that grows with the bone's turn (the hallux, 55 mm from its MTP joint, swung 15 degrees at 10 %
 * of midstance's 923 N and its tangent lost definiteness). Only for an insertion on one bone,
 * the bone of the tendon's last point; *via_bone -1 otherwise. A tendon that splits into slips on
 * several bones (EDL and FDL on the four lesser toes; their path follows one, the third) acts
 * so on each: the path's points are carried over to the other slips by the shift between the
 * region's parts (via_load). From the next bone on, the tendon runs on along its path points on
 * the foot up to the one before its pulley (whose reaction is a load of its own) or the shank
 * (ap->chain): cables of the whole tension between their nodes, the net force at the last one
 * (via_part; docs/cases.md, "Along the tendon's path"). */
static void tendon_leaves(const ff_case_model *cm, const double *Rank, const ff_foot *f, const ff_case_load *l,
                          const ff_tendon *t, double *d, double *via, int *via_bone, ff_case_applied *ap) {
  const int n = t->npoint, j = leave_index(t), body = t->point[n - 1].body;
  const ff_foot_region *g = &f->region[ff_foot_find_region(f, l->region)];
  *via_bone = -1;
  ap->prev_bone = -1;
  if (j == n - 1 || body < 0 || part_on_bone(g, body) < 0) {
    segment(cm, Rank, t, n - 1, n - 2, d);
    snprintf(ap->note, sizeof(ap->note), "tendon %s (%s): last segment, towards path point %d of %d", t->name,
             t->muscle ? t->muscle : "?", n - 1, n);
    return;
  }
  segment(cm, Rank, t, j, j - 1, d);
  pose_point(cm, Rank, &t->point[j], via);
  *via_bone = body;
  pose_point(cm, Rank, &t->point[j - 1], ap->prev);
  ap->prev_bone = t->point[j - 1].body >= 0 ? t->point[j - 1].body : -1;
  ap->nchain = 0;
  if (ap->prev_bone >= 0 && j - 1 != t->pulley_index)
    for (int k = j - 2; k >= 0 && k > t->pulley_index && t->point[k].body >= 0 && ap->nchain < FF_CHAIN_MAX; k--) {
      pose_point(cm, Rank, &t->point[k], ap->chain[ap->nchain]);
      ap->chain_bone[ap->nchain++] = t->point[k].body;
    }
  snprintf(ap->note, sizeof(ap->note), "tendon %s (%s): its net force on %s%s, where it leaves it at path point %d "
           "towards %d of %d%s%s", t->name, t->muscle ? t->muscle : "?", f->bone[body].name,
           g->npart > 1 ? " (and its slips on the region's other bones, shifted)" : "", j + 1, j, n,
           ap->nchain ? ", delivered along its path at " : "",
           ap->nchain ? f->bone[ap->chain_bone[ap->nchain - 1]].name : "");
}

/* Direction of load l in the neutral frame (unit), its note and (pulleys) the wrap resultant;
 * for a tendon that leaves its insertion bone at a path point before the insertion, that point
 * (via) and the bone (via_bone, else -1): see tendon_leaves. */
static int load_direction(const ff_case *c, const ff_foot *f, const ff_case_load *l, const ff_tendons *td,
                          const ff_case_model *cm, const double *Rank, double *d, double *via, int *via_bone,
                          ff_case_applied *ap, ff_ctx *ctx) {
  int err = FF_OK;
  *via_bone = -1;
  switch (l->direction) {
    case FF_DIRECTION_VECTOR: {
      /* Given in the foot frame: it moves with the region's (first) bone, e.g. a realigned toe. */
      const ff_foot_region *g = &f->region[ff_foot_find_region(f, l->region)];
      ff_foot_xform_vector(cm->fm.bone_xform + 12 * g->part[0].bone, l->vector, d);
      snprintf(ap->note, sizeof(ap->note), "given vector (%.3f, %.3f, %.3f) in the foot frame", l->vector[0],
               l->vector[1], l->vector[2]);
      break;
    }
    case FF_DIRECTION_TENDON:
      tendon_leaves(cm, Rank, f, l, &td->tendon[ff_tendons_find(td, l->tendon)], d, via, via_bone, ap);
      break;
    case FF_DIRECTION_TIBIAL_AXIS:
      ff_foot_xform_vector(Rank, td->tibial_axis, d);
      for (int i = 0; i < 3; i++) d[i] = -d[i];
      snprintf(ap->note, sizeof(ap->note), "down the tibial axis, ankle at %+.2f deg", c->ankle_deg);
      break;
    case FF_DIRECTION_PULLEY: {
      double sum[3] = {0, 0, 0}, geo[3] = {0, 0, 0};
      int nt = 0;
      char names[128] = "";
      for (int k = 0; k < td->ntendon; k++) {
        const ff_tendon *t = &td->tendon[k];
        if (!t->pulley || strcmp(t->pulley, l->region)) continue;
        double ui[3], uo[3];
        segment(cm, Rank, t, t->pulley_index, t->pulley_index - 1, ui);
        segment(cm, Rank, t, t->pulley_index, t->pulley_index + 1, uo);
        double T = tendon_force(c, t->name);
        for (int i = 0; i < 3; i++) sum[i] += T * (ui[i] + uo[i]), geo[i] += ui[i] + uo[i];
        if (T > 0) {
          size_t len = strlen(names);
          snprintf(names + len, sizeof(names) - len, "%s%s", nt ? ", " : "", t->name);
          nt++;
        }
      }
      ap->wrap = norm3(sum);
      if (nt > 0) {
        memcpy(d, sum, sizeof(sum));
        snprintf(ap->note, sizeof(ap->note), "wrap resultant of %s around the pulley (%.0f N at Table 2 tension)", names,
                 ap->wrap);
      } else {
        memcpy(d, geo, sizeof(geo));
        snprintf(ap->note, sizeof(ap->note), "no tendon around the pulley is loaded in this case: the unit wrap "
                                              "resultant of its tendons gives the direction");
      }
      FF_CHECK(ctx, unit_or_zero(d), FF_ERR_INPUT, "%s:%d:%d: load '%s': the pulley's wrap resultant is zero", c->path,
               l->line, l->col, l->name);
      return FF_OK;
    }
    case FF_DIRECTION_PAIR: break; /* set from the two regions by the caller */
  }
  FF_CHECK(ctx, l->direction == FF_DIRECTION_PAIR || unit_or_zero(d), FF_ERR_INPUT,
           "%s:%d:%d: load '%s': its direction is zero", c->path, l->line, l->col, l->name);
cleanup:
  return err;
}

/* ---- spreading a load over a region --------------------------------------------------------- */

/* Shares w[] (summing to 1) of the region's nodes for a load of direction d. */
static int load_shares(const ff_case *c, const ff_case_load *l, int parts, const ff_model *m, const ff_set *set,
                       const double *d, double *w, ff_ctx *ctx) {
  int err = FF_OK;
  int *order = NULL, *pick = NULL;
  double *scratch = NULL, sum = 0;
  const int n = set->n;
  if (l->split == FF_SPLIT_AREA) {
    FF_TRY(ff_model_projected_weights(m, set, d, w, &sum, ctx));
    if (!(sum > 0)) /* no face of the region looks against the load: equal shares */
      for (int k = 0; k < n; k++) w[k] = 1, sum = n;
  } else if (l->split == FF_SPLIT_NODES) {
    for (int k = 0; k < n; k++) w[k] = 1;
    sum = n;
  } else {
    if (parts > n) parts = n; /* a coarse mesh has fewer nodes on a small insertion: one part each */
    /* The node nearest the region's centroid first, then farthest-point sampling. */
    double cen[3] = {0, 0, 0};
    for (int k = 0; k < n; k++)
      for (int i = 0; i < 3; i++) cen[i] += m->x[3 * set->item[k] + i] / n;
    FF_CALLOC(ctx, order, n);
    FF_CALLOC(ctx, pick, parts);
    FF_CALLOC(ctx, scratch, n);
    int best = 0;
    double bd = DBL_MAX;
    for (int k = 0; k < n; k++) {
      const double *x = m->x + 3 * set->item[k];
      double dd = (x[0] - cen[0]) * (x[0] - cen[0]) + (x[1] - cen[1]) * (x[1] - cen[1]) + (x[2] - cen[2]) * (x[2] - cen[2]);
      if (dd < bd) bd = dd, best = k;
    }
    for (int k = 0; k < n; k++) order[k] = set->item[k];
    order[0] = set->item[best], order[best] = set->item[0];
    ff_foot_spread_nodes(m->x, order, n, parts, pick, scratch);
    for (int k = 0; k < n; k++) w[k] = 0;
    for (int q = 0; q < parts; q++)
      for (int k = 0; k < n; k++)
        if (set->item[k] == pick[q]) w[k] += 1;
    sum = parts;
  }
  for (int k = 0; k < n; k++) w[k] /= sum;
cleanup:
  free(order);
  free(pick);
  free(scratch);
  return err;
}

/* Add force F (neutral frame) on region set, spread by shares; records what was applied. */
static int add_region_load(const ff_model *m, ff_step *st, const ff_set *set, const double *w, const double *F,
                           int *nnodes, double *at, ff_ctx *ctx) {
  int err = FF_OK;
  *nnodes = 0;
  at[0] = at[1] = at[2] = 0;
  ff_dof_value *p = realloc(st->load, sizeof(ff_dof_value) * (size_t)(st->nload + 3 * set->n));
  FF_CHECK(ctx, p != NULL, FF_ERR_MEMORY, "out of memory (loads)");
  st->load = p;
  for (int k = 0; k < set->n; k++) {
    if (!(w[k] > 0)) continue;
    for (int i = 0; i < 3; i++) {
      st->load[st->nload++] = (ff_dof_value){set->item[k], i, F[i] * w[k]};
      at[i] += w[k] * m->x[3 * set->item[k] + i];
    }
    (*nnodes)++;
  }
cleanup:
  return err;
}

static const ff_set *region_set(const ff_model *m, const char *region, int part) {
  char name[256];
  if (part > 0) snprintf(name, sizeof(name), "REG_%s_%d", region, part);
  else snprintf(name, sizeof(name), "REG_%s", region);
  int k = ff_model_find_nset(m, name);
  return k >= 0 ? &m->nset[k] : NULL;
}

/* Reference centroid of a node set. */
static void set_centroid(const ff_model *m, const ff_set *set, double *c) {
  c[0] = c[1] = c[2] = 0;
  for (int k = 0; k < set->n; k++)
    for (int q = 0; q < 3; q++) c[q] += m->x[3 * set->item[k] + q] / set->n;
}

/* The split of a part carrying `share` of load l: its share of the split's parts, at least one
 * (0: the split is not into parts). */
static int part_split(const ff_case_load *l, double share) {
  return l->split == FF_SPLIT_PARTS ? (int)fmax(1.0, floor(l->parts * share + 0.5)) : 0;
}

/* Force F (neutral frame, direction d) on the region: a region of several parts takes each
 * part's weight of it (and of the split's parts, at least one each). *nnodes and at: the nodes
 * loaded and their force-weighted centroid. */
static int region_load(const ff_case *c, const ff_case_load *l, const ff_foot *f, ff_model *m, const char *region,
                       const double *F, const double *d, double *w, int *nnodes, double *at, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_foot_region *g = &f->region[ff_foot_find_region(f, region)];
  *nnodes = 0;
  at[0] = at[1] = at[2] = 0;
  for (int k = 0; k < g->npart; k++) {
    const double share = g->npart > 1 ? g->part[k].weight : 1.0;
    if (!(share > 0)) continue;
    const ff_set *set = region_set(m, region, g->npart > 1 ? k + 1 : 0);
    FF_CHECK(ctx, set && set->n > 0, FF_ERR_INPUT, "%s:%d:%d: load '%s': the region '%s' has no nodes in the mesh",
             c->path, l->region_line, l->region_col, l->name, region);
    const int parts = part_split(l, share);
    double Fk[3] = {F[0] * share, F[1] * share, F[2] * share}, atk[3];
    int nk = 0;
    FF_TRY(load_shares(c, l, parts, m, set, d, w, ctx));
    FF_TRY(add_region_load(m, &m->step[0], set, w, Fk, &nk, atk, ctx));
    if (ctx->verbosity >= FF_LOG_DEBUG)
      for (int q = 0; q < set->n; q++)
        if (w[q] > 0)
          ff_log(ctx, FF_LOG_DEBUG, "load %s: node %d, %.1f N", l->name,
                 m->node_id ? m->node_id[set->item[q]] : set->item[q] + 1, w[q] * norm3(Fk));
    *nnodes += nk;
    for (int i = 0; i < 3; i++) at[i] += share * atk[i];
  }
cleanup:
  return err;
}

/* The bone-surface node nearest to p on a bone other than `not`, and its bone (-1 if none). */
static int nearest_other_bone(const ff_hexmesh *hm, int nbone, int not, const double *p, int *bone, double *dist) {
  int best = -1;
  *bone = -1;
  *dist = HUGE_VAL;
  for (int b = 0; b < nbone; b++) {
    double db;
    const int v = b == not ? -1 : ff_hexmesh_nearest_node(hm, b, FF_NODE_BONE_SURFACE, p, &db);
    if (v >= 0 && db < *dist) best = v, *bone = b, *dist = db;
  }
  return best;
}

/* One slip of via_load: force F (direction d) on the surface nodes of bone within radius r of
 * point p (the nearest one if none lies that close), split as the load asks into `parts`; with
 * prev_bone >= 0, as cables towards the node of prev_bone nearest to prev, on from there by one
 * cable of the slip's whole tension to the node nearest each of ap's chain points in turn (a bone
 * without surface nodes, removed by surgery, is passed over), and the dead pull at the last. */
static int via_part(const ff_case *c, const ff_case_load *l, const ff_foot *f, ff_case_model *cm, int bone, double r,
                    int parts, const double *p, const double *prev, int prev_bone, const ff_case_applied *ap,
                    const double *F, const double *d, double *w, int *nnodes, double *at, ff_ctx *ctx) {
  int err = FF_OK;
  ff_model *m = &cm->fm.model;
  const ff_hexmesh *hm = &cm->fm.hm;
  ff_set set = {0};
  FF_CALLOC(ctx, set.item, m->nnode);
  for (int v = 0; v < m->nnode; v++) {
    if (hm->node_bone[v] != bone || !(hm->node_flags[v] & FF_NODE_BONE_SURFACE)) continue;
    const double *x = m->x + 3 * v;
    if ((x[0] - p[0]) * (x[0] - p[0]) + (x[1] - p[1]) * (x[1] - p[1]) + (x[2] - p[2]) * (x[2] - p[2]) <= r * r)
      set.item[set.n++] = v;
  }
  if (set.n == 0) {
    double dist;
    int v = ff_hexmesh_nearest_node(hm, bone, FF_NODE_BONE_SURFACE, p, &dist);
    FF_CHECK(ctx, v >= 0, FF_ERR_INPUT, "%s:%d:%d: load '%s': bone '%s' has no surface node", c->path, l->line, l->col,
             l->name, f->bone[bone].name);
    set.item[set.n++] = v;
  }
  FF_TRY(load_shares(c, l, parts, m, &set, d, w, ctx));
  if (prev_bone >= 0) {
    /* The tendon from where it leaves the bone to the next path point, on the next bone: a
     * constant-tension cable from each loaded node to that point's nearest node, and the
     * tendon's pull, a dead load, at that node. At the reference state the same force on the
     * same line as the pull at the loaded nodes (the line runs through both points); as the
     * bone turns, its pull turns with it towards the pulley, which a dead load on the toe does
     * not: the hallux under FHL's 923 N, a column on a cartilage hinge, buckles under the dead
     * load and is held under the follower (docs/cases.md, "A tendon along its insertion bone"). */
    double dist;
    int P = ff_hexmesh_nearest_node(hm, prev_bone, FF_NODE_BONE_SURFACE, prev, &dist);
    FF_CHECK(ctx, P >= 0, FF_ERR_INPUT, "load '%s': no node near its pulley", l->name);
    const double T = norm3(F);
    ff_cable *nc = realloc(m->cable, sizeof(*nc) * (size_t)(m->ncable + set.n));
    FF_CHECK(ctx, nc != NULL, FF_ERR_MEMORY, "out of memory");
    m->cable = nc;
    for (int q = 0; q < set.n; q++)
      if (w[q] > 0) m->cable[m->ncable++] = (ff_cable){.a = set.item[q], .p = P, .tension = T * w[q]};
    ff_log(ctx, FF_LOG_DEBUG, "load %s: %d cables of %.1f N in all to node %d (%.1f mm from its path point on %s)",
           l->name, set.n, T, m->node_id ? m->node_id[P] : P + 1, dist, f->bone[prev_bone].name);
    for (int k = 0; k < ap->nchain; k++) {
      double dk;
      const int Q = ff_hexmesh_nearest_node(hm, ap->chain_bone[k], FF_NODE_BONE_SURFACE, ap->chain[k], &dk);
      if (Q < 0 || Q == P) continue;
      nc = realloc(m->cable, sizeof(*nc) * (size_t)(m->ncable + 1));
      FF_CHECK(ctx, nc != NULL, FF_ERR_MEMORY, "out of memory");
      m->cable = nc;
      m->cable[m->ncable++] = (ff_cable){.a = P, .p = Q, .tension = T};
      ff_log(ctx, FF_LOG_DEBUG, "load %s: cable of %.1f N on to node %d (%.1f mm from its path point on %s)", l->name,
             T, m->node_id ? m->node_id[Q] : Q + 1, dk, f->bone[ap->chain_bone[k]].name);
      P = Q;
    }
    ff_set one = {.n = 1, .item = &P};
    double w1 = 1.0;
    FF_TRY(add_region_load(m, &m->step[0], &one, &w1, F, nnodes, at, ctx));
  } else {
    FF_TRY(add_region_load(m, &m->step[0], &set, w, F, nnodes, at, ctx));
  }
  if (ctx->verbosity >= FF_LOG_DEBUG)
    for (int q = 0; q < set.n; q++)
      if (w[q] > 0)
        ff_log(ctx, FF_LOG_DEBUG, "load %s: node %d, %.1f N (where the tendon leaves %s)", l->name,
               m->node_id ? m->node_id[set.item[q]] : set.item[q] + 1, w[q] * norm3(F), f->bone[bone].name);
cleanup:
  free(set.item);
  return err;
}

/* A tendon's net force where it leaves its insertion bone (tendon_leaves), on the surface nodes
 * of that bone within the region's radius of point p. A region of several parts, each on its own
 * bone (a tendon's slips, EDL on the lesser toes), takes each part's weight of the force on its
 * bone: p and the next path point shifted by the offset from the centroid of the path's part
 * (the one on `bone`) to that of the part, the next point's bone the nearest other bone there
 * (metatarsal 2 for the slip to toe 2). */
static int via_load(const ff_case *c, const ff_case_load *l, const ff_foot *f, ff_case_model *cm, int bone,
                    const double *p, const double *F, const double *d, double *w, int *nnodes, double *at,
                    ff_case_applied *ap, ff_ctx *ctx) {
  int err = FF_OK;
  ff_model *m = &cm->fm.model;
  const ff_foot_region *g = &f->region[ff_foot_find_region(f, l->region)];
  const int k0 = part_on_bone(g, bone);
  ap->cable0 = m->ncable;
  *nnodes = 0;
  at[0] = at[1] = at[2] = 0;
  if (g->npart == 1) {
    FF_TRY(via_part(c, l, f, cm, bone, g->part[0].radius, l->split == FF_SPLIT_PARTS ? l->parts : 0, p, ap->prev,
                    ap->prev_bone, ap, F, d, w, nnodes, at, ctx));
  } else {
    double c0[3];
    set_centroid(m, region_set(m, l->region, k0 + 1), c0);
    for (int k = 0; k < g->npart; k++) {
      const double share = g->part[k].weight;
      if (!(share > 0)) continue;
      const ff_set *set = region_set(m, l->region, k + 1);
      FF_CHECK(ctx, set && set->n > 0, FF_ERR_INPUT, "%s:%d:%d: load '%s': the region '%s' has no nodes in the mesh",
               c->path, l->region_line, l->region_col, l->name, l->region);
      double ck[3], pk[3], qk[3], Fk[3], atk[3], dist;
      set_centroid(m, set, ck);
      for (int i = 0; i < 3; i++) {
        pk[i] = p[i] + ck[i] - c0[i];
        qk[i] = ap->prev[i] + ck[i] - c0[i];
        Fk[i] = F[i] * share;
      }
      int qbone = ap->prev_bone;
      if (k != k0 && qbone >= 0) nearest_other_bone(&cm->fm.hm, f->nbone, g->part[k].bone, qk, &qbone, &dist);
      const int parts = part_split(l, share);
      int nk = 0;
      FF_TRY(via_part(c, l, f, cm, g->part[k].bone, g->part[k].radius, parts, pk, qk, qbone, ap, Fk, d, w, &nk, atk,
                      ctx));
      *nnodes += nk;
      for (int i = 0; i < 3; i++) at[i] += share * atk[i];
    }
  }
  ap->ncable = m->ncable - ap->cable0;
cleanup:
  return err;
}

/* ---- the model ------------------------------------------------------------------------------- */

static int build_loads(const ff_case *c, const ff_foot *f, const ff_tendons *td, ff_case_model *cm, const double *Rank,
                       ff_ctx *ctx) {
  int err = FF_OK;
  ff_model *m = &cm->fm.model;
  double *w = NULL;
  FF_CALLOC(ctx, cm->applied, c->nload);
  FF_CALLOC(ctx, w, m->nnode);
  for (int i = 0; i < c->nload; i++) {
    const ff_case_load *l = &c->load[i];
    ff_case_applied *ap = &cm->applied[cm->napplied++];
    ap->load = l;
    const ff_set *set = region_set(m, l->region, 0);
    FF_CHECK(ctx, set && set->n > 0, FF_ERR_INPUT, "%s:%d:%d: load '%s': the region '%s' has no nodes in the mesh",
             c->path, l->region_line, l->region_col, l->name, l->region);
    double d[3] = {0, 0, 0}, via[3];
    int via_bone;
    FF_TRY(load_direction(c, f, l, td, cm, Rank, d, via, &via_bone, ap, ctx));
    if (l->direction == FF_DIRECTION_PAIR) {
      const ff_set *to = region_set(m, l->region_to, 0);
      FF_CHECK(ctx, to && to->n > 0, FF_ERR_INPUT, "%s:%d:%d: load '%s': the region '%s' has no nodes in the mesh",
               c->path, l->line, l->col, l->name, l->region_to);
      double ca[3], cb[3];
      set_centroid(m, set, ca);
      set_centroid(m, to, cb);
      for (int q = 0; q < 3; q++) d[q] = cb[q] - ca[q];
      FF_CHECK(ctx, unit_or_zero(d), FF_ERR_INPUT, "%s:%d:%d: load '%s': its two regions have the same centre", c->path,
               l->line, l->col, l->name);
      snprintf(ap->note, sizeof(ap->note), "equal and opposite between the centres of %s and %s", l->region,
               l->region_to);
      double F2[3] = {-l->force * d[0], -l->force * d[1], -l->force * d[2]}, d2[3] = {-d[0], -d[1], -d[2]};
      FF_TRY(region_load(c, l, f, m, l->region_to, F2, d2, w, &ap->nnodes2, ap->at2, ctx));
      memcpy(ap->F2, F2, sizeof(F2));
    }
    double F[3] = {l->force * d[0], l->force * d[1], l->force * d[2]};
    if (via_bone >= 0) FF_TRY(via_load(c, l, f, cm, via_bone, via, F, d, w, &ap->nnodes, ap->at, ap, ctx));
    else FF_TRY(region_load(c, l, f, m, l->region, F, d, w, &ap->nnodes, ap->at, ctx));
    memcpy(ap->dir, d, sizeof(d));
    memcpy(ap->F, F, sizeof(F));
  }
cleanup:
  free(w);
  return err;
}

/* The contact candidates: every node on the outer skin of the mesh. */
static int contact_candidates(ff_case_model *cm, ff_ctx *ctx) {
  int err = FF_OK, n = 0, *items = NULL;
  ff_model *m = &cm->fm.model;
  FF_CALLOC(ctx, items, m->nnode);
  for (int v = 0; v < m->nnode; v++)
    if (cm->fm.hm.node_flags[v] & FF_NODE_SKIN) items[n++] = v;
  FF_CHECK(ctx, n > 0, FF_ERR_INPUT, "%s: the mesh has no skin nodes", m->source);
  FF_TRY(add_set(m, "CONTACT_SKIN", n, items, ctx));
  cm->contact_set = m->nnset - 1;
cleanup:
  free(items);
  return err;
}

static int ankle_coupling(const ff_case *c, const ff_foot *f, const ff_tendons *td, ff_case_model *cm,
                          const double *load_dir, ff_ctx *ctx) {
  int err = FF_OK;
  ff_model *m = &cm->fm.model;
  double sum = 0;
  const ff_set *set = region_set(m, "AJL", 0);
  FF_CHECK(ctx, set && set->n >= 3, FF_ERR_INPUT,
           "%s: holding the ankle needs the region 'AJL' (the talar trochlea) in %s with at least 3 nodes", c->path,
           f->path);
  cm->ankle_set = (int)(set - m->nset);
  FF_CALLOC(ctx, m->coupling, 1);
  m->ncoupling = 1;
  ff_coupling *cp = &m->coupling[0];
  FF_TRY(ff_strdup("ankle", &cp->name, ctx));
  cp->nset = cm->ankle_set;
  cp->hold = ((c->hold_ankle & FF_HOLD_ROTATION) ? FF_HOLD_ROT : 0u) |
             ((c->hold_ankle & FF_HOLD_HORIZONTAL) ? (FF_HOLD_X | FF_HOLD_Y) : 0u) |
             ((c->hold_ankle & FF_HOLD_VERTICAL) ? FF_HOLD_Z : 0u);
  cp->stiffness = c->ankle_stiffness;
  /* The reference point: the ankle centre of the tendon file (the shank's), else the model file's. */
  const double *p = td ? td->ankle_point : f->pos.ankle.point;
  memcpy(cp->ref, p, sizeof(cp->ref));
  FF_CALLOC(ctx, cp->weight, set->n);
  FF_TRY(ff_model_projected_weights(m, set, load_dir, cp->weight, &sum, ctx));
  if (!(sum > 0))
    for (int k = 0; k < set->n; k++) cp->weight[k] = 1;
cleanup:
  return err;
}

/* The rigid motion after meshing: the inclination about the pivot, then up or down so that the
 * lowest contact candidate touches z = 0. */
static int position(const ff_case *c, const ff_foot *f, ff_case_model *cm, ff_ctx *ctx) {
  int err = FF_OK;
  ff_model *m = &cm->fm.model;
  double r[12];
  const ff_foot_axis *pv = ff_foot_pivot(f, c->pivot);
  static const char *const pname[] = {"heel_pivot", "ankle", "forefoot_pivot"};
  FF_CHECK(ctx, c->inclination_deg == 0.0 || pv->set, FF_ERR_INPUT,
           "%s: the inclination needs 'positioning: %s:' in the model file %s", c->path, pname[c->pivot], f->path);
  /* Table 1's + (heel down, toes up) is footfe's - about the medial pivot axes. */
  if (pv->set) ff_foot_rotation(pv->point, pv->axis, -c->inclination_deg, r);
  else ff_foot_rotation((double[3]){0, 0, 0}, (double[3]){0, 1, 0}, 0.0, r);
  FF_CALLOC(ctx, cm->x_neutral, 3 * (size_t)m->nnode);
  memcpy(cm->x_neutral, m->x, 3 * sizeof(double) * (size_t)m->nnode);
  const ff_set *skin = &m->nset[cm->contact_set];
  double zmin = DBL_MAX;
  for (int k = 0; k < skin->n; k++) {
    double q[3];
    ff_foot_xform_point(r, m->x + 3 * skin->item[k], q);
    if (q[2] < zmin) zmin = q[2];
  }
  r[11] -= zmin;
  for (int v = 0; v < m->nnode; v++) ff_foot_xform_point(r, cm->x_neutral + 3 * v, m->x + 3 * v);
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) cm->R[3 * i + j] = r[4 * i + j];
    cm->t[i] = r[4 * i + 3];
  }
  if (m->ncoupling) ff_foot_xform_point(r, m->coupling[0].ref, m->coupling[0].ref);
  memcpy(cm->ankle_ref, m->ncoupling ? m->coupling[0].ref : cm->t, sizeof(cm->ankle_ref));
  ff_step *st = &m->step[0];
  for (int q = 0; q + 2 < st->nload; q += 3) { /* loads were added as (x, y, z) triples per node */
    double v[3] = {st->load[q].value, st->load[q + 1].value, st->load[q + 2].value};
    ff_foot_xform_vector(r, v, v);
    for (int i = 0; i < 3; i++) st->load[q + i].value = v[i];
  }
  for (int i = 0; i < cm->napplied; i++) {
    ff_case_applied *ap = &cm->applied[i];
    ff_foot_xform_vector(r, ap->dir, ap->dir);
    ff_foot_xform_vector(r, ap->F, ap->F);
    ff_foot_xform_vector(r, ap->F2, ap->F2);
    ff_foot_xform_point(r, ap->at, ap->at);
    if (ap->nnodes2) ff_foot_xform_point(r, ap->at2, ap->at2);
  }
  ff_foot_xform_vector(r, cm->tibial_axis, cm->tibial_axis);
cleanup:
  return err;
}

static void moment_add(const double *ref, const double *at, const double *F, double *M) {
  const double r[3] = {at[0] - ref[0], at[1] - ref[1], at[2] - ref[2]};
  M[0] += r[1] * F[2] - r[2] * F[1];
  M[1] += r[2] * F[0] - r[0] * F[2];
  M[2] += r[0] * F[1] - r[1] * F[0];
}

/* The loads' sum and moment about the ankle from the step's nodal loads, and each load's moment
 * from its resultant and the centroid of its loaded nodes (exact for a load whose nodal forces
 * are parallel, which every load's are: the nodal shares of one force). */
static void sum_loads(ff_case_model *cm) {
  memset(cm->F, 0, sizeof(cm->F));
  memset(cm->M, 0, sizeof(cm->M));
  for (int i = 0; i < cm->napplied; i++) {
    ff_case_applied *a = &cm->applied[i];
    memset(a->M, 0, sizeof(a->M));
    moment_add(cm->ankle_ref, a->at, a->F, a->M);
    if (a->nnodes2) moment_add(cm->ankle_ref, a->at2, a->F2, a->M);
  }
  const ff_model *m = &cm->fm.model;
  const ff_step *st = &m->step[0];
  for (int q = 0; q < st->nload; q++) {
    const ff_dof_value *l = &st->load[q];
    cm->F[l->dof] += l->value;
    double f[3] = {0, 0, 0};
    f[l->dof] = l->value;
    moment_add(cm->ankle_ref, m->x + 3 * l->node, f, cm->M);
  }
}

static int make_step(const ff_case *c, ff_model *m, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CALLOC(ctx, m->step, 1);
  m->nstep = 1;
  ff_step *s = &m->step[0];
  FF_TRY(ff_strdup(c->name, &s->name, ctx));
  s->nlgeom = 1;
  /* Small first increments, as for standing (docs/pipeline.md): the fat pad's tangent at rest is
   * many times softer than under load. */
  s->period = 1.0;
  s->dt0 = c->dt0 > 0 ? c->dt0 : 0.01;
  s->dtmin = c->dtmin > 0 ? c->dtmin : 1e-5;
  s->dtmax = c->dtmax > 0 ? c->dtmax : 0.1;
  s->max_inc = c->max_increments > 0 ? c->max_increments : 300;
  s->max_iter = c->max_iterations > 0 ? c->max_iterations : 25;
  s->friction_ramp = !c->friction_release;
cleanup:
  return err;
}

int ff_case_build(const ff_case *c, const ff_foot *f, const ff_tissues *tis, const ff_tendons *td,
                  const ff_case_build_opts *o, ff_case_model *cm, ff_ctx *ctx) {
  int err = FF_OK;
  ff_case_model_init(cm);
  ff_foot_build_opts bo;
  ff_foot_build_opts_default(&bo);
  bo.mesh.h = o && o->h > 0 ? o->h : c->h;
  bo.surgery = c->surgery.nop ? &c->surgery : NULL;
  bo.rod_patch_radius = c->rod_patch;
  if (o) {
    bo.progress = o->progress;
    bo.progress_data = o->progress_data;
  }
  /* The toes keep their orientation to the ground: turned against the inclination (footfe's
   * inclination is -Table 1's, the toes turn by -(footfe's)). */
  bo.toe_turn_deg = c->toes_flat ? c->inclination_deg : 0.0;
  FF_TRY(ff_foot_build(f, tis, &bo, &cm->fm, ctx));
  ff_model *m = &cm->fm.model;
  free(m->heading);
  m->heading = NULL;
  FF_TRY(ff_strdup(c->name, &m->heading, ctx));
  cm->foot_length = cm->fm.dims.length;
  FF_TRY(make_step(c, m, ctx));
  FF_TRY(contact_candidates(cm, ctx));

  /* The shank's posture: the ankle angle about the ankle axis. */
  double Rank[12];
  if (td) ff_foot_rotation(td->ankle_point, td->ankle_axis, c->ankle_deg, Rank);
  else ff_foot_rotation((double[3]){0, 0, 0}, (double[3]){0, 1, 0}, 0.0, Rank);
  double down[3] = {0, 0, -1};
  if (td) {
    ff_foot_xform_vector(Rank, td->tibial_axis, cm->tibial_axis);
    for (int i = 0; i < 3; i++) down[i] = -cm->tibial_axis[i];
  }
  FF_TRY(build_loads(c, f, td, cm, Rank, ctx));
  if (c->hold_ankle) FF_TRY(ankle_coupling(c, f, td, cm, down, ctx));

  FF_CALLOC(ctx, m->contact, 1);
  m->ncontact = 1;
  ff_contact_plane *g = &m->contact[0];
  FF_TRY(ff_strdup("ground", &g->name, ctx));
  g->nset = cm->contact_set;
  g->normal[2] = 1.0;
  g->mu = c->mu;
  g->kappa = c->kappa;
  g->gap_tol = c->gap_tol;
  g->friction_tol = c->friction_tol;
  g->stick_first = c->friction_start_stick;
  g->elastic_slip = c->elastic_slip;
  g->close_within = c->touch_within;
  FF_TRY(position(c, f, cm, ctx));
  sum_loads(cm);
cleanup:
  if (err) ff_case_model_free(cm);
  return err;
}

int ff_case_check_balance(const ff_case *c, const ff_case_model *cm, ff_ctx *ctx) {
  const double *F = cm->F, W = c->body_weight;
  /* An ankle held in every direction (the shank carries the foot, as at toe-off) balances
   * whatever the ground does not. */
  if ((c->hold_ankle & FF_HOLD_HORIZONTAL) && (c->hold_ankle & FF_HOLD_VERTICAL)) return FF_OK;
  if (!(F[2] < 0) && !(c->hold_ankle & FF_HOLD_VERTICAL))
    return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__,
                    "%s: the loads cannot be balanced by the ground: their sum (%.1f, %.1f, %.1f) N pulls the foot up by "
                    "%.1f N (%.2f body weights), and the ground can only push. Check the loads' sizes and lines of "
                    "action (docs/cases.md)",
                    c->path, F[0], F[1], F[2], F[2], F[2] / W);
  double h = hypot(F[0], F[1]);
  if (!(c->hold_ankle & FF_HOLD_HORIZONTAL) && h > c->mu * -F[2])
    return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__,
                    "%s: the loads cannot be balanced by the ground: they push the foot sideways with %.1f N, more than "
                    "friction can hold (mu %.2f times %.1f N down = %.1f N), and the ankle does not hold it horizontally",
                    c->path, h, c->mu, -F[2], c->mu * -F[2]);
  return FF_OK;
}
