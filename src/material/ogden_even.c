/* The even-power Ogden kernel: W_iso = sum_t c_t (J^{-2m/3} tr(C^m) - 3). neo_hookean uses it
 * with m = 1, fat_pad for I1bar and its derivatives; other m are an Ogden law with even integer
 * exponents (tested in test_material_kernel.c). Written with powers of C instead of principal stretches
 * so that P and A are exact polynomials/rationals in F with no eigen-decomposition: the tangent
 * is smooth where stretches coincide (F = I in particular).
 *
 * With g = J^s t, t = tr(C^m), s = -2m/3, G = F^{-T}, H = F C^{m-1}:
 *   dt/dF = 2m H,  dJ^s/dF = s J^s G,  dG_iA/dF_kB = -G_iB G_kA,
 *   dg/dF = 2m J^s (H - t/3 G),
 *   d2g/dF_iA dF_kB = J^s [ 2m s (H_iA G_kB + G_iA H_kB) + s^2 t G_iA G_kB - s t G_iB G_kA
 *                           + 2m dH_iA/dF_kB ],
 *   dH_iA/dF_kB = delta_ik (C^p)_BA + sum_(a,b) sgn [ (F C^a)_iB (F C^b)_kA + (F C^a F^T)_ik (C^b)_BA ],
 * p = m - 1, from d(C^p) = sum_{j=0}^{p-1} C^j dC C^{p-1-j} (p >= 1) and
 * d(C^-q) = -sum_{j=1}^{q} C^-j dC C^-(q+1-j) (q >= 1), with dC = dF^T F + F^T dF. */
#include <math.h>
#include <string.h>

#include "material_private.h"

enum { KMIN = FF_OGDEN_MMIN - 1, KMAX = FF_OGDEN_MMAX, NPOW = KMAX - KMIN + 1 };

double ff_ogden_even_mu(const ff_ogden_even *o) {
  double mu = 0.0;
  for (int t = 0; t < o->nterm; t++) mu += 2.0 * o->m[t] * o->m[t] * o->c[t];
  return mu;
}

int ff_ogden_even_eval(const ff_ogden_even *o, const double *F, double *W, double *P, double *A) {
  double Finv[9], G[9], C[9], Cinv[9];
  double J = ff_m3_inv(F, Finv);
  if (!(J > 0.0)) return FF_ERR_NUMERIC;
  for (int i = 0; i < 3; i++)
    for (int a = 0; a < 3; a++) G[3 * i + a] = Finv[3 * a + i];
  ff_m3_mul_tn(F, F, C);
  ff_m3_mul_nt(Finv, Finv, Cinv);

  int mlo = 1, mhi = 1;
  for (int t = 0; t < o->nterm; t++) {
    if (o->m[t] < mlo) mlo = o->m[t];
    if (o->m[t] > mhi) mhi = o->m[t];
  }
  /* C^k for k in [mlo - 1, mhi] (every exponent a term or a pair needs), F C^k and F C^k F^T. */
  double pw[NPOW][9], FC[NPOW][9], FCF[NPOW][9];
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(pw[-KMIN], I, sizeof(I));
  for (int k = 1; k <= mhi; k++) ff_m3_mul(pw[k - 1 - KMIN], C, pw[k - KMIN]);
  for (int k = -1; k >= mlo - 1; k--) ff_m3_mul(pw[k + 1 - KMIN], Cinv, pw[k - KMIN]);
  for (int k = mlo - 1; k <= mhi; k++) {
    ff_m3_mul(F, pw[k - KMIN], FC[k - KMIN]);
    if (A) ff_m3_mul_nt(FC[k - KMIN], F, FCF[k - KMIN]);
  }

  if (W) *W = 0.0;
  memset(P, 0, 9 * sizeof(double));
  if (A) memset(A, 0, 81 * sizeof(double));
  for (int t = 0; t < o->nterm; t++) {
    const int m = o->m[t], p = m - 1;
    const double *Cm = pw[m - KMIN], *H = FC[p - KMIN], *Cp = pw[p - KMIN];
    const double tr = Cm[0] + Cm[4] + Cm[8];
    const double s = -2.0 * m / 3.0, Js = pow(J, s), c = o->c[t];
    if (W) *W += c * (Js * tr - 3.0);
    for (int i = 0; i < 9; i++) P[i] += c * 2.0 * m * Js * (H[i] - tr / 3.0 * G[i]);
    if (!A) continue;
    const double f = c * Js;
    for (int i = 0; i < 3; i++)
      for (int a = 0; a < 3; a++)
        for (int k = 0; k < 3; k++)
          for (int b = 0; b < 3; b++) {
            const int ia = 3 * i + a, kb = 3 * k + b;
            double v = 2.0 * m * s * (H[ia] * G[kb] + G[ia] * H[kb]) + s * s * tr * G[ia] * G[kb] -
                       s * tr * G[3 * i + b] * G[3 * k + a];
            double dH = (i == k) ? Cp[3 * b + a] : 0.0;
            if (p >= 1) {
              for (int j = 0; j <= p - 1; j++) {
                const int e1 = j - KMIN, e2 = p - 1 - j - KMIN;
                dH += FC[e1][3 * i + b] * FC[e2][3 * k + a] + FCF[e1][3 * i + k] * pw[e2][3 * b + a];
              }
            } else if (p <= -1) {
              const int q = -p;
              for (int j = 1; j <= q; j++) {
                const int e1 = -j - KMIN, e2 = -(q + 1 - j) - KMIN;
                dH -= FC[e1][3 * i + b] * FC[e2][3 * k + a] + FCF[e1][3 * i + k] * pw[e2][3 * b + a];
              }
            }
            A[9 * ia + kb] += f * (v + 2.0 * m * dH);
          }
  }
  return FF_OK;
}
