/* The element kinds as assembly terms (see term.h): hex8 on its 8 corners, rod2 on its 2 ends.
 * Their data is the model itself; block b is element b of its kind. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "assembly/term.h"
#include "footfe/element.h"

static void gather(const ff_model *m, const double *u, const int *c, int k, double *X, double *ue) {
  for (int a = 0; a < k; a++)
    for (int i = 0; i < 3; i++) {
      X[3 * a + i] = m->x[3 * c[a] + i];
      ue[3 * a + i] = u[3 * c[a] + i];
    }
}

static int hex8_nodes(const void *data, int b, int *nodes) {
  const ff_model *m = data;
  memcpy(nodes, m->hex + 8 * (size_t)b, 8 * sizeof(int));
  return 8;
}

static int hex8_eval(void *data, int e, const ff_term_state *s, double *fe, double *Ke, double *energy,
                     ff_result *r) {
  const ff_model *m = data;
  double X[24], ue[24];
  gather(m, s->u, m->hex + 8 * (size_t)e, 8, X, ue);
  ff_hex8_out ho;
  const ff_material *mat = &m->mat[m->hex_mat[e]];
  int rc = ff_hex8_eval(X, ue, mat, m->hex_form ? m->hex_form[e] : FF_HEX_DEFAULT, s->nlgeom, s->want_K,
                        s->want_post, &ho);
  if (rc != FF_OK) return rc;
  memcpy(fe, ho.f, sizeof(ho.f));
  if (s->want_K) memcpy(Ke, ho.K, sizeof(ho.K));
  *energy = ho.energy;
  if (s->want_post && r) {
    memcpy(r->hex_stress + 6 * (size_t)e, ho.stress, sizeof(ho.stress));
    r->hex_strain[e] = ho.strain_max;
  }
  return FF_OK;
}

static const ff_term_ops hex8_ops = {.name = "hex8", .parallel = 1, .element = 1, .nodes = hex8_nodes,
                                     .eval = hex8_eval};

int ff_term_hex8(const ff_model *m, ff_term *t, ff_ctx *ctx) {
  (void)ctx;
  *t = (ff_term){.ops = &hex8_ops, .data = (void *)m, .nblock = m->nhex, .max_nodes = 8};
  return FF_OK;
}

/* rod2: block q is rod q. Its data keeps each rod's hold (footfe/element.h), the active set of
 * the tension-only rods: at an increment's start every rod is held in the state it had at the
 * last accepted state (taut at or above its rest length, slack below), so that the Newton
 * iterations see a smooth problem; at a converged state (augment) a held-taut rod that is
 * shorter than its rest length is let go slack and a held-slack rod that is longer is held taut,
 * and another round of iterations follows, until no rod changes. A rod that has changed
 * ROD_FLIPS_FREEZE times in an increment keeps the hold of its last change for the rest of the
 * increment, so that a rod at the edge cannot make the rounds cycle (left to its law at every
 * iteration instead, it would make Newton cycle between two states). The accepted state is
 * thus that of the tension-only laws, but for such rods, which sit at their rest length to
 * within the increment's convergence. */
enum { ROD_FLIPS_FREEZE = 3 };
#define ROD_STRAIN_TOL 1e-6 /* stretch - 1 beyond which a held rod is in the wrong state */

typedef struct {
  const ff_model *m;
  unsigned char *hold;      /* ff_rod_hold per rod, this increment */
  unsigned char *committed; /* at the last accepted state */
  unsigned char *flips;     /* changes in this increment */
  int changes;              /* changes since the start (for the statistics) */
} rod_term;

/* End e (0, 1) of rod q: its patch of nodes and weights (one node, weight 1, without patches). */
static int rod_end(const ff_model *m, int q, int e, const int **nodes, const double **w) {
  static const double one = 1.0;
  const size_t k = 2 * (size_t)q + (size_t)e;
  if (!m->rod_patch_start) {
    *nodes = m->rod + k;
    *w = &one;
    return 1;
  }
  *nodes = m->rod_patch_node + m->rod_patch_start[k];
  *w = m->rod_patch_w + m->rod_patch_start[k];
  return m->rod_patch_start[k + 1] - m->rod_patch_start[k];
}

/* Reference position X and displacement ue (3 each) of end e of rod q: its patch's weighted means. */
static void rod_end_state(const ff_model *m, const double *u, int q, int e, double *X, double *ue) {
  const int *nd;
  const double *w;
  const int n = rod_end(m, q, e, &nd, &w);
  for (int i = 0; i < 3; i++) X[i] = ue[i] = 0;
  for (int a = 0; a < n; a++)
    for (int i = 0; i < 3; i++) {
      X[i] += w[a] * m->x[3 * (size_t)nd[a] + i];
      ue[i] += w[a] * u[3 * (size_t)nd[a] + i];
    }
}

static int rod2_nodes(const void *data, int b, int *nodes) {
  const rod_term *t = data;
  const int *n0, *n1;
  const double *w;
  const int a = rod_end(t->m, b, 0, &n0, &w), c = rod_end(t->m, b, 1, &n1, &w);
  memcpy(nodes, n0, sizeof(int) * (size_t)a);
  memcpy(nodes + a, n1, sizeof(int) * (size_t)c);
  return a + c;
}

/* The rod between its two end points; with patches, each end's force shared among its nodes by
 * their weights and the tangent K_ab w_a w_b (the end's position is linear in theirs). */
static int rod2_eval(void *data, int q, const ff_term_state *s, double *fe, double *Ke, double *energy,
                     ff_result *r) {
  const rod_term *t = data;
  const ff_model *m = t->m;
  double X[6], ue[6];
  rod_end_state(m, s->u, q, 0, X, ue);
  rod_end_state(m, s->u, q, 1, X + 3, ue + 3);
  ff_rod2_out ro;
  const ff_material *mat = &m->mat[m->rod_mat[q]];
  int rc = ff_rod2_eval(X, ue, mat, m->rod_area[q], m->rod_share ? m->rod_share[q] : 1.0, s->nlgeom, s->want_K,
                        (ff_rod_hold)t->hold[q], &ro);
  if (rc != FF_OK) return rc;
  const int *nd[2];
  const double *w[2];
  const int ne[2] = {rod_end(m, q, 0, &nd[0], &w[0]), rod_end(m, q, 1, &nd[1], &w[1])}, k = ne[0] + ne[1];
  for (int a = 0; a < k; a++) {
    const int ea = a < ne[0] ? 0 : 1;
    const double wa = w[ea][a - ea * ne[0]];
    for (int i = 0; i < 3; i++) fe[3 * a + i] = wa * ro.f[3 * ea + i];
    if (!s->want_K) continue;
    for (int b = 0; b < k; b++) {
      const int eb = b < ne[0] ? 0 : 1;
      const double wab = wa * w[eb][b - eb * ne[0]];
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) Ke[(size_t)(3 * a + i) * (size_t)(3 * k) + 3 * b + j] = wab * ro.K[6 * (3 * ea + i) + 3 * eb + j];
    }
  }
  *energy = 0; /* the rod laws give forces, not energies */
  if (s->want_post && r) {
    r->rod_force[q] = ro.force;
    r->rod_flags[q] = ro.flags;
  }
  return FF_OK;
}

/* Stretch - 1 of rod q at displacement u. */
static double rod_strain(const ff_model *m, const double *u, int q) {
  double Xa[3], ua[3], Xb[3], ub[3], L2 = 0, l2 = 0;
  rod_end_state(m, u, q, 0, Xa, ua);
  rod_end_state(m, u, q, 1, Xb, ub);
  for (int i = 0; i < 3; i++) {
    double D0 = Xb[i] - Xa[i], D = D0 + ub[i] - ua[i];
    L2 += D0 * D0;
    l2 += D * D;
  }
  return sqrt(l2 / L2) - 1.0;
}

static void rod2_begin_increment(void *data, double load_ratio, double release) {
  (void)load_ratio;
  (void)release;
  rod_term *t = data;
  memcpy(t->hold, t->committed, (size_t)t->m->nrod);
  memset(t->flips, 0, (size_t)t->m->nrod);
}

static int rod2_augment(void *data, const ff_term_state *s, double *measure) {
  rod_term *t = data;
  const ff_model *m = t->m;
  int changed = 0;
  if (!s->nlgeom) return 0;
  for (int q = 0; q < m->nrod; q++) {
    if (t->flips[q] >= ROD_FLIPS_FREEZE) continue;
    const double e = rod_strain(m, s->u, q);
    int flip = (t->hold[q] == FF_ROD_HOLD_TAUT && e < -ROD_STRAIN_TOL) ||
               (t->hold[q] == FF_ROD_HOLD_SLACK && e > ROD_STRAIN_TOL);
    if (!flip) continue;
    t->flips[q]++;
    t->changes++;
    changed = 1;
    t->hold[q] = t->hold[q] == FF_ROD_HOLD_TAUT ? FF_ROD_HOLD_SLACK : FF_ROD_HOLD_TAUT;
  }
  *measure = 0; /* the measure reported is the contact's penetration (mm); a strain would not mix */
  return changed ? FF_AUGMENT_TANGENT : 0;
}

static void rod2_commit(void *data, const ff_term_state *s) {
  rod_term *t = data;
  const ff_model *m = t->m;
  for (int q = 0; q < m->nrod; q++)
    t->committed[q] = s->nlgeom && rod_strain(m, s->u, q) < 0.0 ? FF_ROD_HOLD_SLACK : FF_ROD_HOLD_TAUT;
}

static int rod2_counter(const void *data) { return ((const rod_term *)data)->changes; }

static void rod2_destroy(void *data) {
  rod_term *t = data;
  if (!t) return;
  free(t->hold);
  free(t->committed);
  free(t->flips);
  free(t);
}

static const ff_term_ops rod2_ops = {.name = "rod2",
                                     .parallel = 1,
                                     .element = 1,
                                     .nodes = rod2_nodes,
                                     .eval = rod2_eval,
                                     .begin_increment = rod2_begin_increment,
                                     .augment = rod2_augment,
                                     .commit = rod2_commit,
                                     .counter = rod2_counter,
                                     .destroy = rod2_destroy};

int ff_term_rod2(const ff_model *m, ff_term *t, ff_ctx *ctx) {
  int err = FF_OK;
  rod_term *d = NULL;
  const size_t n = m->nrod > 0 ? (size_t)m->nrod : 1;
  FF_CALLOC(ctx, d, 1);
  d->m = m;
  FF_CALLOC(ctx, d->hold, n);
  FF_CALLOC(ctx, d->committed, n);
  FF_CALLOC(ctx, d->flips, n);
  for (int q = 0; q < m->nrod; q++) d->committed[q] = d->hold[q] = FF_ROD_HOLD_TAUT; /* at rest length */
  int maxn = 2;
  for (int q = 0; q < m->nrod && m->rod_patch_start; q++) {
    const int k = m->rod_patch_start[2 * q + 2] - m->rod_patch_start[2 * q];
    if (k > maxn) maxn = k;
  }
  *t = (ff_term){.ops = &rod2_ops, .data = d, .nblock = m->nrod, .max_nodes = maxn};
  d = NULL;
cleanup:
  rod2_destroy(d);
  return err;
}
