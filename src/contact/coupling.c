/* A node set coupled to a reference point, its mean rotation and chosen translations held (see
 * ff_coupling in footfe/model.h and docs/contact.md).
 *
 * With weights w_i (sum 1), reference positions X_i, their weighted centroid Xc and R_i = X_i - Xc,
 * the rotation measure c(u) = sum_i w_i R_i x u_i (mm^2) is exactly linear in the displacements
 * (sum_i w_i R_i = 0), vanishes for any translation and any deformation without mean rotation,
 * and equals J theta for a small rigid rotation theta, J = sum_i w_i (|R_i|^2 I - R_i R_i^T) the
 * weighted second moment of the set. The hold is the penalty energy (k/2)|c|^2 with
 * k = K_rot / j^2, j = tr(J)/3, so that a rigid rotation about a principal axis of a round set costs
 * K_rot (N mm/rad) per radian. Forces (internal, i.e. minus the hold's force on the body)
 * f_i = k w_i (c x R_i), tangent K_ij = -k w_i w_j [R_i]x [R_j]x; the hold's forces sum to zero,
 * so it reacts with a pure moment M = sum_i (x_i - xc) x (-f_i), which is reported. The
 * reference point's displacement is the weighted mean of the set's, ub = sum_i w_i u_i; a held
 * translation component a is the penalty (k_t/2) ub_a^2: forces k_t w_i ub_a, tangent k_t w_i w_j,
 * and its reaction force -k_t ub_a acts at the set's weighted centre (its moment about the
 * reference point is added to the reported one). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "assembly/term.h"

typedef struct coupling {
  const ff_model *m;
  int n;
  const int *node;
  double *w;    /* n weights */
  double *R;    /* 3n: X_i - Xc */
  double J[9];  /* weighted second moment (mm^2) */
  double k;     /* rotational penalty (N/mm^3), 0 if rotation is free */
  double kt;    /* translational penalty (N/mm) */
  unsigned hold;/* FF_HOLD_* */
  double ref[3];
  int index;    /* of the coupling in the model (its slot in the result) */
} coupling;

static void cross3(const double *a, const double *b, double *c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static void rotation_measure(const coupling *C, const double *u, double c[3]) {
  c[0] = c[1] = c[2] = 0;
  for (int i = 0; i < C->n; i++) {
    double r[3];
    cross3(C->R + 3 * i, u + 3 * C->node[i], r);
    for (int a = 0; a < 3; a++) c[a] += C->w[i] * r[a];
  }
}

static void mean_displacement(const coupling *C, const double *u, double ub[3]) {
  ub[0] = ub[1] = ub[2] = 0;
  for (int i = 0; i < C->n; i++)
    for (int a = 0; a < 3; a++) ub[a] += C->w[i] * u[3 * C->node[i] + a];
}

static int coupling_nodes(const void *data, int b, int *nodes) {
  (void)b;
  const coupling *C = data;
  memcpy(nodes, C->node, sizeof(int) * (size_t)C->n);
  return C->n;
}

/* [a]x: the matrix of v -> a x v. */
static void skew(const double *a, double S[9]) {
  S[0] = 0, S[1] = -a[2], S[2] = a[1];
  S[3] = a[2], S[4] = 0, S[5] = -a[0];
  S[6] = -a[1], S[7] = a[0], S[8] = 0;
}

static int coupling_eval(void *data, int b, const ff_term_state *s, double *fe, double *Ke, double *energy,
                         ff_result *r) {
  (void)b;
  (void)r;
  const coupling *C = data;
  const int n = C->n, nd = 3 * n;
  double c[3];
  rotation_measure(C, s->u, c);
  for (int i = 0; i < n; i++) {
    double f[3];
    cross3(c, C->R + 3 * i, f);
    for (int a = 0; a < 3; a++) fe[3 * i + a] = C->k * C->w[i] * f[a];
  }
  *energy = 0.5 * C->k * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  double ub[3];
  mean_displacement(C, s->u, ub);
  for (int a = 0; a < 3; a++) {
    if (!(C->hold & (FF_HOLD_X << a))) continue;
    for (int i = 0; i < n; i++) fe[3 * i + a] += C->kt * C->w[i] * ub[a];
    *energy += 0.5 * C->kt * ub[a] * ub[a];
  }
  if (!s->want_K) return FF_OK;
  for (int i = 0; i < n; i++) {
    double Si[9];
    skew(C->R + 3 * i, Si);
    for (int j = 0; j < n; j++) {
      double Sj[9], kij = -C->k * C->w[i] * C->w[j];
      skew(C->R + 3 * j, Sj);
      for (int a = 0; a < 3; a++)
        for (int d = 0; d < 3; d++) {
          double v = Si[3 * a] * Sj[d] + Si[3 * a + 1] * Sj[3 + d] + Si[3 * a + 2] * Sj[6 + d];
          Ke[(size_t)nd * (3 * i + a) + 3 * j + d] = kij * v + ((a == d && (C->hold & (FF_HOLD_X << a)))
                                                                    ? C->kt * C->w[i] * C->w[j] : 0.0);
        }
    }
  }
  return FF_OK;
}

/* Reaction moment, reference point displacement and the small-angle rotation J^-1 c. */
static void coupling_post(void *data, const ff_term_state *s, ff_result *r) {
  const coupling *C = data;
  if (!r->coupling_moment) return;
  double c[3], ub[3] = {0, 0, 0}, xb[3] = {0, 0, 0}, M[3] = {0, 0, 0};
  rotation_measure(C, s->u, c);
  for (int i = 0; i < C->n; i++)
    for (int a = 0; a < 3; a++) {
      ub[a] += C->w[i] * s->u[3 * C->node[i] + a];
      xb[a] += C->w[i] * (C->m->x[3 * C->node[i] + a] + s->u[3 * C->node[i] + a]);
    }
  for (int i = 0; i < C->n; i++) {
    double f[3], d[3], mi[3];
    cross3(c, C->R + 3 * i, f);
    for (int a = 0; a < 3; a++) {
      f[a] *= -C->k * C->w[i]; /* the hold's force on the body */
      d[a] = C->m->x[3 * C->node[i] + a] + s->u[3 * C->node[i] + a] - xb[a];
    }
    cross3(d, f, mi);
    for (int a = 0; a < 3; a++) M[a] += mi[a];
  }
  /* theta = J^-1 c (Cramer's rule on the symmetric 3x3). */
  const double *J = C->J;
  double det = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) + J[2] * (J[3] * J[7] - J[4] * J[6]);
  double inv[9] = {J[4] * J[8] - J[5] * J[7], J[2] * J[7] - J[1] * J[8], J[1] * J[5] - J[2] * J[4],
                   J[5] * J[6] - J[3] * J[8], J[0] * J[8] - J[2] * J[6], J[2] * J[3] - J[0] * J[5],
                   J[3] * J[7] - J[4] * J[6], J[1] * J[6] - J[0] * J[7], J[0] * J[4] - J[1] * J[3]};
  /* The translational hold's force, at the set's centre: its moment about the reference point. */
  double F[3] = {0, 0, 0}, arm[3], mf[3];
  for (int a = 0; a < 3; a++) {
    if (C->hold & (FF_HOLD_X << a)) F[a] = -C->kt * ub[a];
    arm[a] = xb[a] - C->ref[a];
  }
  cross3(arm, F, mf);
  for (int a = 0; a < 3; a++) {
    r->coupling_force[3 * C->index + a] = F[a];
    r->coupling_moment[3 * C->index + a] = M[a] + mf[a];
    r->coupling_u[3 * C->index + a] = ub[a];
    r->coupling_rot[3 * C->index + a] = (inv[3 * a] * c[0] + inv[3 * a + 1] * c[1] + inv[3 * a + 2] * c[2]) / det;
  }
}

static void coupling_destroy(void *data) {
  coupling *C = data;
  if (!C) return;
  free(C->w);
  free(C->R);
  free(C);
}

static const ff_term_ops coupling_ops = {.name = "coupling", .parallel = 0, .element = 0, .nodes = coupling_nodes,
                                         .eval = coupling_eval, .post = coupling_post, .destroy = coupling_destroy};

int ff_term_coupling(const ff_model *m, int kc, ff_term *t, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_coupling *cp = &m->coupling[kc];
  coupling *C = NULL;
  const char *src = m->source ? m->source : "model";
  FF_CHECK(ctx, cp->nset >= 0 && cp->nset < m->nnset, FF_ERR_INPUT, "%s: coupling '%s': no node set", src,
           cp->name ? cp->name : "?");
  const ff_set *set = &m->nset[cp->nset];
  FF_CHECK(ctx, set->n >= 3, FF_ERR_INPUT, "%s: coupling '%s': its node set '%s' has %d nodes, at least 3 needed", src,
           cp->name, set->name, set->n);
  FF_CALLOC(ctx, C, 1);
  C->m = m;
  C->index = kc;
  C->n = set->n;
  C->node = set->item;
  memcpy(C->ref, cp->ref, sizeof(C->ref));
  FF_CALLOC(ctx, C->w, C->n);
  FF_CALLOC(ctx, C->R, 3 * (size_t)C->n);
  double W = 0, xc[3] = {0, 0, 0};
  for (int i = 0; i < C->n; i++) {
    C->w[i] = cp->weight ? cp->weight[i] : 1.0;
    FF_CHECK(ctx, C->w[i] >= 0 && isfinite(C->w[i]), FF_ERR_INPUT, "%s: coupling '%s': negative weight", src, cp->name);
    W += C->w[i];
  }
  FF_CHECK(ctx, W > 0, FF_ERR_INPUT, "%s: coupling '%s': the weights sum to zero", src, cp->name);
  for (int i = 0; i < C->n; i++) {
    C->w[i] /= W;
    for (int a = 0; a < 3; a++) xc[a] += C->w[i] * m->x[3 * C->node[i] + a];
  }
  memset(C->J, 0, sizeof(C->J));
  for (int i = 0; i < C->n; i++) {
    double *Ri = C->R + 3 * i, r2 = 0;
    for (int a = 0; a < 3; a++) Ri[a] = m->x[3 * C->node[i] + a] - xc[a], r2 += Ri[a] * Ri[a];
    for (int a = 0; a < 3; a++)
      for (int d = 0; d < 3; d++) C->J[3 * a + d] += C->w[i] * ((a == d) * r2 - Ri[a] * Ri[d]);
  }
  double j = (C->J[0] + C->J[4] + C->J[8]) / 3.0;
  /* The set must not lie on a line: J must be positive definite (its smallest principal moment
   * against the largest). */
  double det = C->J[0] * (C->J[4] * C->J[8] - C->J[5] * C->J[7]) - C->J[1] * (C->J[3] * C->J[8] - C->J[5] * C->J[6]) +
               C->J[2] * (C->J[3] * C->J[7] - C->J[4] * C->J[6]);
  FF_CHECK(ctx, j > 0 && det > 1e-9 * j * j * j, FF_ERR_INPUT,
           "%s: coupling '%s': the nodes of set '%s' lie on a line; a rotation about it cannot be held", src, cp->name,
           set->name);
  C->hold = cp->hold ? cp->hold : FF_HOLD_ROT;
  double Krot = cp->stiffness > 0 ? cp->stiffness : 1e9;
  C->k = (C->hold & FF_HOLD_ROT) ? Krot / (j * j) : 0.0;
  C->kt = cp->stiffness_t > 0 ? cp->stiffness_t : 1e6;
  *t = (ff_term){.ops = &coupling_ops, .data = C, .nblock = 1, .max_nodes = C->n};
  C = NULL;
cleanup:
  coupling_destroy(C);
  return err;
}
