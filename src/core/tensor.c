/* Stress invariants of a symmetric 3x3 tensor (see footfe/tensor.h): von Mises stress and the
 * principal values. In core, below the element kernels that use it.
 *
 * Principal values come from the cyclic Jacobi method rather than the closed-form trigonometric
 * solution of the characteristic cubic: the closed form loses about half the digits when two
 * eigenvalues (nearly) coincide (the acos argument sits at +-1, where its derivative is
 * unbounded), which is common here (uniaxial and equibiaxial states), whereas Jacobi is accurate
 * to a few ulps of the tensor norm for any spectrum (Golub & Van Loan, Matrix Computations,
 * 4th ed., sec. 8.5, Algorithms 8.5.1-8.5.3) and converges quadratically, in 3-5 sweeps for 3x3. */
#include "footfe/tensor.h"

#include <float.h>
#include <math.h>

/* Von Mises stress: sqrt(3 J2), J2 = 1/6 [(s11-s22)^2 + (s22-s33)^2 + (s33-s11)^2]
 * + s12^2 + s23^2 + s13^2 (written with differences, so a large hydrostatic part does not
 * cancel digits). */
static double von_mises(const double s[6]) {
  double d12 = s[0] - s[1], d23 = s[1] - s[2], d31 = s[2] - s[0];
  double j2 = (d12 * d12 + d23 * d23 + d31 * d31) / 6.0 + s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
  return sqrt(3.0 * j2);
}

/* One Jacobi rotation in the (p, q) plane of the symmetric matrix a (3x3, both triangles kept):
 * the 2x2 symmetric Schur decomposition of Golub & Van Loan Alg. 8.5.1, with t the smaller root
 * of t^2 + 2 tau t - 1 = 0 so that |rotation angle| <= pi/4 (needed for convergence). */
static void jacobi_rotate(double a[3][3], int p, int q) {
  double apq = a[p][q];
  if (apq == 0.0) return;
  double tau = (a[q][q] - a[p][p]) / (2.0 * apq);
  double t;
  if (fabs(tau) > 1e150) t = 0.5 / tau; /* avoid overflow of tau^2; t ~ 1/(2 tau) */
  else t = (tau >= 0.0 ? 1.0 : -1.0) / (fabs(tau) + sqrt(1.0 + tau * tau));
  double c = 1.0 / sqrt(1.0 + t * t), sn = t * c;
  /* A <- J^T A J with J the rotation; the (p, q) entry becomes zero exactly. */
  for (int k = 0; k < 3; k++) {
    double akp = a[k][p], akq = a[k][q];
    a[k][p] = c * akp - sn * akq;
    a[k][q] = sn * akp + c * akq;
  }
  for (int k = 0; k < 3; k++) {
    double apk = a[p][k], aqk = a[q][k];
    a[p][k] = c * apk - sn * aqk;
    a[q][k] = sn * apk + c * aqk;
  }
  a[p][q] = a[q][p] = 0.0;
}

void ff_stress_invariants(const double s[6], double *vm, double principal[3]) {
  if (vm) *vm = von_mises(s);
  if (!principal) return;
  /* Voigt order s11 s22 s33 s12 s23 s13. */
  double a[3][3] = {{s[0], s[3], s[5]}, {s[3], s[1], s[4]}, {s[5], s[4], s[2]}};
  double norm2 = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) norm2 += a[i][j] * a[i][j];
  /* Stop when the off-diagonal part is below eps^2 of the Frobenius norm (squared): the
   * remaining perturbation of the eigenvalues is then O(eps^2 |A|), below rounding. */
  double tol = DBL_EPSILON * DBL_EPSILON * norm2 * 1e-2;
  for (int sweep = 0; sweep < 30; sweep++) {
    double off = a[0][1] * a[0][1] + a[1][2] * a[1][2] + a[0][2] * a[0][2];
    if (!(off > tol)) break; /* also leaves on NaN input */
    jacobi_rotate(a, 0, 1);
    jacobi_rotate(a, 1, 2);
    jacobi_rotate(a, 0, 2);
  }
  double l[3] = {a[0][0], a[1][1], a[2][2]};
  /* Sort descending (three compare-and-swaps). */
  double tmp;
  if (l[0] < l[1]) { tmp = l[0]; l[0] = l[1]; l[1] = tmp; }
  if (l[1] < l[2]) { tmp = l[1]; l[1] = l[2]; l[2] = tmp; }
  if (l[0] < l[1]) { tmp = l[0]; l[0] = l[1]; l[1] = tmp; }
  principal[0] = l[0];
  principal[1] = l[1];
  principal[2] = l[2];
}

void ff_sym3_eigen(const double A[9], double w[3], double V[9]) {
  double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) a[i][j] = A[3 * i + j];
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
    if (off <= 1e-14 * (fabs(a[0][0]) + fabs(a[1][1]) + fabs(a[2][2]) + DBL_MIN)) break;
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        if (a[p][q] == 0) continue;
        double th = 0.5 * atan2(2 * a[p][q], a[q][q] - a[p][p]), c = cos(th), s = sin(th);
        for (int k = 0; k < 3; k++) { /* a <- a J (columns p, q) */
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq, a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) { /* a <- J^T a (rows p, q) */
          double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk, a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) {
          double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq, v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  for (int k = 0; k < 3; k++) {
    w[k] = a[k][k];
    for (int i = 0; i < 3; i++) V[3 * i + k] = v[i][k];
  }
}
