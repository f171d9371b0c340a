/* ctest-label: unit */
/* Solid material laws, pointwise checks for every registered law (ctest-label: unit):
 * zero stress at F = I; P against central differences of W and A against central differences
 * of P (relative error < 1e-6) near I and at large strain (stretches 0.6-1.6 with rotations);
 * frame invariance P(QF) = Q P(F) for the objective laws; major symmetry of A; the small-strain
 * limit (A + U''(1) I(x)I at F = I equals Hooke's tensor, 1e-10); U', U'' against differences of U;
 * moduli; FF_ERR_NUMERIC for det F <= 0; batch evaluation equals pointwise evaluation. */
#include "test_material_util.h"

static int failures = 0;
#define FAIL(...)                     \
  do {                                \
    fprintf(stderr, __VA_ARGS__);     \
    fputc('\n', stderr);              \
    failures++;                       \
  } while (0)

typedef struct {
  const char *label;
  const char *law;
  int n;
  const char *names[4];
  double values[4];
  double E, nu;  /* small-strain moduli the law must reproduce */
  int objective; /* 1 if P(QF) = Q P(F) must hold */
} law_case;

static const law_case cases[] = {
    {"linear_elastic", "linear_elastic", 2, {"E", "nu"}, {7300.0, 0.3}, 7300.0, 0.3, 0},
    {"svk", "SVK", 2, {"E", "nu"}, {10.0, 0.25}, 10.0, 0.25, 1},
    {"neo_hookean(E,nu) bone", "neo_hookean", 2, {"E", "nu"}, {7300.0, 0.3}, 7300.0, 0.3, 1},
    {"neo_hookean(E,nu) cartilage", "Neo_Hookean", 2, {"e", "NU"}, {1.0, 0.1}, 1.0, 0.1, 1},
    /* C10 = mu/2, D1 = 2/kappa for E = 3, nu = 0.4: mu = 15/14, kappa = 5 */
    {"neo_hookean(C10,D1)", "neo_hookean", 2, {"C10", "D1"}, {15.0 / 28.0, 0.4}, 3.0, 0.4, 1},
    {"fat_pad", "fat_pad", 0, {NULL}, {0}, 0.006 * 10.1, 0.49, 1},
};

static void check_law(const law_case *lc, unsigned long *seed) {
  tm_solid s;
  tm_solid_create(&s, lc->law, lc->n, lc->names, lc->values);
  const ff_solid_ops *o = s.ops;
  const double lam = lc->E * lc->nu / ((1 + lc->nu) * (1 - 2 * lc->nu)), mu = lc->E / (2 * (1 + lc->nu));
  const double kappa = lc->E / (3 * (1 - 2 * lc->nu));
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double W, P[9], A[81];

  /* Zero stress and the small-strain limit at F = I. */
  if (o->stress(s.params, 1, I, &W, P, A) != FF_OK) FAIL("%s: stress failed at F = I", lc->label);
  if (tm_maxabs(P, 9) > 1e-13 * lc->E || fabs(W) > 1e-13 * lc->E)
    FAIL("%s: stress at F = I is %g (W %g), expected 0", lc->label, tm_maxabs(P, 9), W);
  if (o->split) {
    double J = 1.0, U, dU, d2U;
    o->volumetric(s.params, 1, &J, &U, &dU, &d2U);
    if (fabs(U) > 0 || fabs(dU) > 0) FAIL("%s: U(1) = %g, U'(1) = %g, expected 0", lc->label, U, dU);
    for (int r = 0; r < 9; r++)
      for (int c = 0; c < 9; c++)
        if (r % 4 == 0 && c % 4 == 0) A[9 * r + c] += d2U;
  }
  for (int i = 0; i < 3; i++)
    for (int a = 0; a < 3; a++)
      for (int k = 0; k < 3; k++)
        for (int b = 0; b < 3; b++) {
          double hooke = lam * (i == a) * (k == b) + mu * ((i == k) * (a == b) + (i == b) * (a == k));
          double got = A[9 * (3 * i + a) + 3 * k + b];
          if (fabs(got - hooke) > 1e-10 * lc->E)
            FAIL("%s: A at F = I [%d%d%d%d] = %.15g, Hooke %.15g", lc->label, i, a, k, b, got, hooke);
        }
  double m, kp;
  o->moduli(s.params, &m, &kp);
  if (fabs(m - mu) > 1e-12 * mu || fabs(kp - kappa) > 1e-12 * kappa)
    FAIL("%s: moduli mu %g kappa %g, expected %g %g", lc->label, m, kp, mu, kappa);

  /* Finite-difference checks at 12 states: 6 near I, 6 at large strain with rotations. */
  for (int trial = 0; trial < 12; trial++) {
    double F[9];
    if (trial < 6) {
      for (int i = 0; i < 9; i++) F[i] = I[i] + 0.05 * tm_rand(seed);
    } else {
      double R1[9], R2[9], D[9] = {0}, T[9];
      tm_rotation(seed, R1);
      tm_rotation(seed, R2);
      for (int i = 0; i < 3; i++) D[4 * i] = 1.1 + 0.5 * tm_rand(seed); /* 0.6 .. 1.6 */
      tm_mul(R1, D, T);
      for (int i = 0; i < 3; i++) /* F = R1 D R2^T */
        for (int j = 0; j < 3; j++) F[3 * i + j] = T[3 * i] * R2[3 * j] + T[3 * i + 1] * R2[3 * j + 1] + T[3 * i + 2] * R2[3 * j + 2];
    }
    if (o->stress(s.params, 1, F, &W, P, A) != FF_OK) {
      FAIL("%s: stress failed at trial %d", lc->label, trial);
      continue;
    }
    const double h = 1e-6, Ps = tm_maxabs(P, 9), As = tm_maxabs(A, 81);
    double errP = 0.0, errA = 0.0, errS = 0.0;
    for (int kb = 0; kb < 9; kb++) {
      double Fp[9], Fm[9], Wp, Wm, Pp[9], Pm[9];
      memcpy(Fp, F, sizeof(F));
      memcpy(Fm, F, sizeof(F));
      Fp[kb] += h, Fm[kb] -= h;
      o->stress(s.params, 1, Fp, &Wp, Pp, NULL);
      o->stress(s.params, 1, Fm, &Wm, Pm, NULL);
      errP = fmax(errP, fabs((Wp - Wm) / (2 * h) - P[kb]) / Ps);
      for (int ia = 0; ia < 9; ia++) errA = fmax(errA, fabs((Pp[ia] - Pm[ia]) / (2 * h) - A[9 * ia + kb]) / As);
      for (int ia = 0; ia < 9; ia++) errS = fmax(errS, fabs(A[9 * ia + kb] - A[9 * kb + ia]) / As);
    }
    if (errP > 1e-6) FAIL("%s: trial %d: P vs differences of W: relative error %g", lc->label, trial, errP);
    if (errA > 1e-6) FAIL("%s: trial %d: A vs differences of P: relative error %g", lc->label, trial, errA);
    if (errS > 1e-12) FAIL("%s: trial %d: A not major-symmetric: %g", lc->label, trial, errS);

    if (lc->objective) {
      double Q[9], QF[9], QP[9], PQ[9];
      tm_rotation(seed, Q);
      tm_mul(Q, F, QF);
      tm_mul(Q, P, QP);
      o->stress(s.params, 1, QF, NULL, PQ, NULL);
      for (int i = 0; i < 9; i++)
        if (fabs(PQ[i] - QP[i]) > 1e-11 * Ps) {
          FAIL("%s: trial %d: P(QF) != Q P(F) (%g vs %g)", lc->label, trial, PQ[i], QP[i]);
          break;
        }
    }
  }

  /* U' and U'' against differences of U. */
  if (o->split)
    for (double J = 0.6; J < 1.5; J += 0.2) {
      const double h = 1e-6;
      double Jv[3] = {J - h, J, J + h}, U[3], dU[3], d2U[3];
      o->volumetric(s.params, 3, Jv, U, dU, d2U);
      if (fabs((U[2] - U[0]) / (2 * h) - dU[1]) > 1e-7 * kappa || fabs((dU[2] - dU[0]) / (2 * h) - d2U[1]) > 1e-7 * kappa)
        FAIL("%s: U', U'' at J = %g disagree with differences of U", lc->label, J);
    }

  /* Batch equals pointwise; det F <= 0 is FF_ERR_NUMERIC. */
  double Fb[27], Pb[27], Ab[243], P1[9], A1[81];
  for (int i = 0; i < 27; i++) Fb[i] = I[i % 9] + 0.1 * tm_rand(seed);
  if (o->stress(s.params, 3, Fb, NULL, Pb, Ab) != FF_OK) FAIL("%s: batch stress failed", lc->label);
  for (int g = 0; g < 3; g++) {
    o->stress(s.params, 1, Fb + 9 * g, NULL, P1, A1);
    if (memcmp(P1, Pb + 9 * g, sizeof(P1)) || memcmp(A1, Ab + 81 * g, sizeof(A1)))
      FAIL("%s: batch point %d differs from a single evaluation", lc->label, g);
  }
  double Finv[9] = {1, 0, 0, 0, 1, 0, 0, 0, -1}, Fz[9] = {1, 0, 0, 0, 1, 0, 0, 0, 0};
  if (o->stress(s.params, 1, Finv, NULL, P, A) != FF_ERR_NUMERIC) FAIL("%s: det F < 0 not rejected", lc->label);
  if (o->stress(s.params, 1, Fz, NULL, P, NULL) != FF_ERR_NUMERIC) FAIL("%s: det F = 0 not rejected", lc->label);
}

int main(void) {
  unsigned long seed = 12345;
  for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) check_law(&cases[c], &seed);
  /* Every registered solid law is covered above. */
  for (const ff_solid_ops *const *l = ff_solid_list(); *l; l++) {
    int found = 0;
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++)
      if (ff_strcasecmp(cases[c].law, (*l)->name) == 0) found = 1;
    if (!found) FAIL("solid law %s is not covered by this test", (*l)->name);
  }
  if (failures) fprintf(stderr, "%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
