/* ctest-label: unit */
/* The private even-power Ogden kernel (src/material/ogden_even.c) for exponents other than the
 * m = 1 that neo_hookean and fat_pad use: W = sum c (J^{-2m/3} tr C^m - 3) for m in {-3, -1, 2, 3}
 * and a mix; zero at F = I, A at F = I = 2 mu (I4sym - I(x)I/3) with mu = 2 sum m^2 c, P against
 * differences of W and A against differences of P (1e-6) at random and large strains,
 * objectivity, major symmetry, and J^{-2m/3} tr C^m = sum of principal stretches^(2m) for a
 * diagonal F (the Ogden identity). */
#include "material/material_private.h"
#include "test_material_util.h"

int main(void) {
  ff_ogden_even sets[] = {{1, {-3}, {0.2}}, {1, {-1}, {1.0}}, {1, {2}, {0.5}}, {1, {3}, {0.1}},
                          {3, {1, -2, 3}, {0.3, 0.05, 0.02}}};
  unsigned long seed = 99;
  int fail = 0;
  for (size_t si = 0; si < sizeof(sets) / sizeof(sets[0]); si++) {
    const ff_ogden_even *o = &sets[si];
    const double mu = ff_ogden_even_mu(o);
    double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, W, P[9], A[81];
    ff_ogden_even_eval(o, I, &W, P, A);
    if (fabs(W) > 1e-14 || tm_maxabs(P, 9) > 1e-14) fprintf(stderr, "set %zu: nonzero at I\n", si), fail = 1;
    for (int i = 0; i < 3; i++)
      for (int a = 0; a < 3; a++)
        for (int k = 0; k < 3; k++)
          for (int b = 0; b < 3; b++) {
            double ex = mu * ((i == k) * (a == b) + (i == b) * (a == k)) - 2.0 * mu / 3.0 * (i == a) * (k == b);
            if (fabs(A[9 * (3 * i + a) + 3 * k + b] - ex) > 1e-12 * mu) fprintf(stderr, "set %zu: A(I) not 2 mu Idev\n", si), fail = 1;
          }
    /* Ogden identity on a diagonal F. */
    double F[9] = {1.3, 0, 0, 0, 0.8, 0, 0, 0, 1.1}, J = 1.3 * 0.8 * 1.1, Wex = 0.0;
    for (int t = 0; t < o->nterm; t++) {
      double sum = 0.0;
      for (int d = 0; d < 3; d++) sum += pow(F[4 * d] / cbrt(J), 2.0 * o->m[t]);
      Wex += o->c[t] * (sum - 3.0);
    }
    ff_ogden_even_eval(o, F, &W, P, NULL);
    if (fabs(W - Wex) > 1e-12 * fabs(Wex)) fprintf(stderr, "set %zu: W %g, Ogden sum %g\n", si, W, Wex), fail = 1;
    for (int trial = 0; trial < 8; trial++) {
      double R1[9], R2[9], D[9] = {0}, T[9];
      tm_rotation(&seed, R1);
      tm_rotation(&seed, R2);
      for (int i = 0; i < 3; i++) D[4 * i] = trial < 4 ? 1.0 + 0.02 * tm_rand(&seed) : 1.1 + 0.5 * tm_rand(&seed);
      tm_mul(R1, D, T);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) F[3 * i + j] = T[3 * i] * R2[3 * j] + T[3 * i + 1] * R2[3 * j + 1] + T[3 * i + 2] * R2[3 * j + 2];
      ff_ogden_even_eval(o, F, &W, P, A);
      const double h = 1e-6, Ps = tm_maxabs(P, 9), As = tm_maxabs(A, 81);
      double eP = 0, eA = 0, eS = 0;
      for (int kb = 0; kb < 9; kb++) {
        double Fp[9], Fm[9], Wp, Wm, Pp[9], Pm[9];
        memcpy(Fp, F, sizeof(F)), memcpy(Fm, F, sizeof(F));
        Fp[kb] += h, Fm[kb] -= h;
        ff_ogden_even_eval(o, Fp, &Wp, Pp, NULL);
        ff_ogden_even_eval(o, Fm, &Wm, Pm, NULL);
        eP = fmax(eP, fabs((Wp - Wm) / (2 * h) - P[kb]) / Ps);
        for (int ia = 0; ia < 9; ia++) {
          eA = fmax(eA, fabs((Pp[ia] - Pm[ia]) / (2 * h) - A[9 * ia + kb]) / As);
          eS = fmax(eS, fabs(A[9 * ia + kb] - A[9 * kb + ia]) / As);
        }
      }
      double Q[9], QF[9], QP[9], PQ[9];
      tm_rotation(&seed, Q);
      tm_mul(Q, F, QF);
      tm_mul(Q, P, QP);
      ff_ogden_even_eval(o, QF, NULL, PQ, NULL);
      double eO = 0;
      for (int i = 0; i < 9; i++) eO = fmax(eO, fabs(PQ[i] - QP[i]) / Ps);
      if (eP > 1e-6 || eA > 1e-6 || eS > 1e-12 || eO > 1e-11) {
        fprintf(stderr, "set %zu trial %d: P %g A %g symmetry %g objectivity %g\n", si, trial, eP, eA, eS, eO);
        fail = 1;
      }
    }
  }
  return fail;
}
