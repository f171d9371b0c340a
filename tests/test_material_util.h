/* Helpers shared by the material tests (tests/test_material_*.c): creating a law from a
 * parameter list, the total stress of a split law (what hex8 does for a homogeneous state),
 * uniaxial stress with free lateral faces, random rotations. Header-only, static functions. */
#ifndef FOOTFE_TEST_MATERIAL_UTIL_H
#define FOOTFE_TEST_MATERIAL_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/core.h"
#include "footfe/material.h"

/* A created solid law: ops and a parameter block large enough for every law. */
typedef struct {
  const ff_solid_ops *ops;
  double params[512];
} tm_solid;

/* Create law `name` from "name=value" pairs (n of them); prints and exits on failure. */
static inline void tm_solid_create(tm_solid *s, const char *law, int n, const char *const *names, const double *values) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_params p;
  memset(&p, 0, sizeof(p));
  p.where = "test";
  s->ops = ff_solid_find(law);
  if (!s->ops) {
    fprintf(stderr, "law %s not registered\n", law);
    exit(1);
  }
  if (s->ops->param_size > sizeof(s->params)) {
    fprintf(stderr, "law %s: param_size %zu too large for the test\n", law, s->ops->param_size);
    exit(1);
  }
  memset(s->params, 0, sizeof(s->params));
  for (int i = 0; i < n; i++) ff_params_set(&p, names[i], values[i], &ctx);
  if (s->ops->create(&p, s->params, &ctx) != FF_OK) {
    fprintf(stderr, "law %s: create failed: %s\n", law, ctx.err_msg);
    exit(1);
  }
}

/* Total W, P (and A if non-NULL) at one F: W_iso + U(J) for split laws. Returns the error code. */
static inline int tm_total(const tm_solid *s, const double *F, double *W, double *P, double *A) {
  double Wi = 0.0;
  int err = s->ops->stress(s->params, 1, F, &Wi, P, A);
  if (err) return err;
  if (W) *W = Wi;
  if (!s->ops->split) return FF_OK;
  double J = F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
             F[2] * (F[3] * F[7] - F[4] * F[6]);
  double cof[9] = {F[4] * F[8] - F[5] * F[7], F[5] * F[6] - F[3] * F[8], F[3] * F[7] - F[4] * F[6],
                   F[2] * F[7] - F[1] * F[8], F[0] * F[8] - F[2] * F[6], F[1] * F[6] - F[0] * F[7],
                   F[1] * F[5] - F[2] * F[4], F[2] * F[3] - F[0] * F[5], F[0] * F[4] - F[1] * F[3]};
  double U, dU, d2U;
  s->ops->volumetric(s->params, 1, &J, &U, &dU, &d2U);
  if (W) *W += U;
  for (int i = 0; i < 9; i++) P[i] += dU * cof[i]; /* d J / dF = cof F = J F^{-T} */
  if (A)
    for (int i = 0; i < 3; i++)
      for (int a = 0; a < 3; a++)
        for (int k = 0; k < 3; k++)
          for (int b = 0; b < 3; b++) {
            /* d cof_iA / dF_kB = (cof_iA cof_kB - cof_iB cof_kA) / J */
            double G = (cof[3 * i + a] * cof[3 * k + b] - cof[3 * i + b] * cof[3 * k + a]) / J;
            A[9 * (3 * i + a) + 3 * k + b] += d2U * cof[3 * i + a] * cof[3 * k + b] + dU * G;
          }
  return FF_OK;
}

/* Uniaxial stress along x at axial stretch lam: F = diag(lam, t, t) with P22 = 0, Newton on t.
 * Returns P11 (nominal), t in *t; exits on failure to converge. */
static inline double tm_uniaxial(const tm_solid *s, double lam, double *t_out) {
  double t = 1.0, F[9], P[9], A[81];
  for (int it = 0; it < 100; it++) {
    memset(F, 0, sizeof(F));
    F[0] = lam, F[4] = F[8] = t;
    if (tm_total(s, F, NULL, P, A) != FF_OK) break;
    double r = P[4], dr = A[9 * 4 + 4] + A[9 * 4 + 8], step = -r / dr;
    /* Damped so that t stays positive. */
    if (t + step < 0.5 * t) step = -0.5 * t;
    t += step;
    if (fabs(step) < 1e-14 * t) {
      memset(F, 0, sizeof(F));
      F[0] = lam, F[4] = F[8] = t;
      tm_total(s, F, NULL, P, NULL);
      if (t_out) *t_out = t;
      return P[0];
    }
  }
  fprintf(stderr, "%s: uniaxial Newton did not converge at lambda = %g\n", s->ops->name, lam);
  exit(1);
}

/* Deterministic pseudo-random numbers in [-1, 1] (no global state: the caller owns the seed). */
static inline double tm_rand(unsigned long *seed) {
  *seed = *seed * 6364136223846793005ul + 1442695040888963407ul;
  return ((double)(*seed >> 11) / 9007199254740992.0) * 2.0 - 1.0;
}

/* A random rotation from a random unit quaternion. */
static inline void tm_rotation(unsigned long *seed, double *R) {
  double q[4], n = 0.0;
  for (int i = 0; i < 4; i++) q[i] = tm_rand(seed), n += q[i] * q[i];
  n = sqrt(n);
  double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  double M[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                 2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                 2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
  memcpy(R, M, sizeof(M));
}

static inline void tm_mul(const double *A, const double *B, double *C) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

static inline double tm_maxabs(const double *x, int n) {
  double m = 0.0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(x[i]));
  return m;
}

#endif
