/* Two-node rod (see footfe/element.h). With current axis n = (x2 - x1)/l and axial force
 * N = share * scale * N_law(l/L):  f2 = -f1 = N n,
 * K11 = K22 = -K12 = dN/dl n(x)n + N/l (I - n(x)n). In a linear step the rod is the
 * linearisation at the reference state (N = 0 there, so only the axial stiffness remains). */
#include "footfe/element.h"

#include <math.h>
#include <string.h>

int ff_rod2_eval(const double X[6], const double u[6], const ff_material *mat, double area, double share,
                 int nlgeom, int want_K, ff_rod_hold hold, ff_rod2_out *out) {
  double D0[3] = {X[3] - X[0], X[4] - X[1], X[5] - X[2]};
  double L = sqrt(D0[0] * D0[0] + D0[1] * D0[1] + D0[2] * D0[2]);
  if (!(L > 0)) return FF_ERR_NUMERIC;
  double fac = share * mat->rod_scale;
  double n[3], l, lambda, N, dN;
  unsigned flags = 0;
  if (nlgeom) {
    double D[3] = {D0[0] + u[3] - u[0], D0[1] + u[4] - u[1], D0[2] + u[5] - u[2]};
    l = sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2]);
    if (!(l > 1e-12 * L) || !isfinite(l)) return FF_ERR_NUMERIC;
    for (int i = 0; i < 3; i++) n[i] = D[i] / l;
    lambda = l / L;
    if (hold == FF_ROD_HOLD_SLACK) {
      N = dN = 0.0;
      flags = FF_ROD_SLACK;
    } else if (hold == FF_ROD_HOLD_TAUT && lambda < 1.0) {
      /* The law's slope at the rest length (the laws give the taut slope there), continued. */
      const double one = 1.0;
      double N1;
      mat->rod->force(mat->rod_params, 1, &one, &area, &L, &N1, &dN, &flags);
      N = dN * (lambda - 1.0);
      flags = 0;
    } else {
      mat->rod->force(mat->rod_params, 1, &lambda, &area, &L, &N, &dN, &flags);
    }
    N *= fac;
    dN *= fac;
  } else {
    /* Linear: N = (dN/dlambda at lambda = 1) * (n0 . (u2 - u1)) / L. */
    for (int i = 0; i < 3; i++) n[i] = D0[i] / L;
    l = L;
    lambda = 1.0;
    double N1;
    mat->rod->force(mat->rod_params, 1, &lambda, &area, &L, &N1, &dN, &flags);
    dN *= fac;
    double du = n[0] * (u[3] - u[0]) + n[1] * (u[4] - u[1]) + n[2] * (u[5] - u[2]);
    N = dN * du / L;
  }
  out->force = N;
  out->flags = flags;
  for (int i = 0; i < 3; i++) {
    out->f[i] = -N * n[i];
    out->f[3 + i] = N * n[i];
  }
  if (want_K) {
    double kl = dN / L;                 /* dN/dl */
    double kg = nlgeom ? N / l : 0.0;   /* geometric part */
    for (int i = 0; i < 3; i++)
      for (int k = 0; k < 3; k++) {
        double v = kl * n[i] * n[k] + kg * ((i == k ? 1.0 : 0.0) - n[i] * n[k]);
        out->K[6 * i + k] = v;
        out->K[6 * (i + 3) + k + 3] = v;
        out->K[6 * i + k + 3] = -v;
        out->K[6 * (i + 3) + k] = -v;
      }
  }
  return FF_OK;
}
