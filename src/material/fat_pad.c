/* fat_pad: the plantar fat pad of seed 001, an isotropic, hyperelastic, split law fitted at
 * creation to the seed's uniaxial compression curve (Nakamura's heel-pad data)
 *   sigma = a (exp(b eps) - 1)          (seed 001 eq. 2 with the -1 of SPEC.md: sigma(0) = 0)
 * read as NOMINAL compressive stress (force over undeformed area) against ENGINEERING
 * compressive strain eps = 1 - lambda (change of height over initial height): the measures a
 * compression test reports, and the only reading that needs no assumption about the specimen's
 * unknown lateral expansion. Parameters a (MPa, default 0.006), b (-, default 10.1), nu (-,
 * default 0.49).
 *
 * Law: W = W_iso(I1bar) + U(J), an invariant-based exponential in s = sqrt(I1bar - 3)
 * (I1bar = J^{-2/3} tr C; s is sqrt(3) times the engineering strain in small uniaxial strain and
 * the shear strain in small simple shear):
 *   dW_iso/dI1bar = h(s)/2,  h(s) = sum_k c_k exp(beta_k s) + sum_n d_n s^n,  c, d, beta >= 0,
 *   W_iso = int_0^s u h(u) du   (closed form per term),
 *   U = kappa/2 (ln J)^2,  kappa = E0 / (3 (1 - 2 nu)),  E0 = a b  (the curve's initial slope).
 * Small-strain shear modulus mu = h(0) = sum c_k = E0/(2(1+nu)). W1 = h/2 > 0 and
 * W11 = h'(s)/(4 s) >= 0 (W convex and increasing in I1bar: stable). Why s and not I1bar - 3:
 * the target's initial curvature (sigma''/sigma' = b = 10.1) is out of reach of any smooth
 * function of I1bar, I2bar with W1, W2 >= 0 (their uniaxial curvature ratio is 1 to 2, from geometry
 * alone, against the target's b/2 = 5 per unit strain); exp(beta s) has a term linear in |strain|,
 * and the required h(s)/mu is close to exp(2.5 s) over the whole range. The price is a tangent that is
 * continuous but not differentiable at F = I (W ~ s^3 there), which Newton does not mind.
 * U = kappa/2 (ln J)^2 because its Kirchhoff pressure kappa ln J is unbounded in compression;
 * with kappa/2 (J - 1)^2 the seed's curve could not be carried past eps = 0.55 at nu = 0.49.
 *
 * P and A: with D1 = dI1bar/dF, D2 = d2I1bar/dF2 (the m = 1 even-power Ogden kernel),
 *   P = W1 D1,  A = W1 D2 + W11 D1 (x) D1;  at s = 0, D1 = 0 and the second term vanishes.
 *
 * Fit (deterministic, in create): for a split law, uniaxial stress with free lateral faces gives
 * exactly P(lambda) = P_inc(lb) J^{-1/3}, lb = lambda J^{-1/3}, where J solves
 * J U'(J) = P lambda / 3, i.e. J = exp(P lambda / (3 kappa)), and P_inc is the incompressible
 * uniaxial nominal stress of W_iso, P_inc(l) = h(s(l)) (l - l^-2), s(l)^2 = l^2 + 2/l - 3. So each
 * target point maps in closed form to a target for P_inc, including the compressibility of
 * nu < 0.5, and c, d solve a non-negative linear least-squares problem in the relative error
 * (strains 0.005..0.52), subject to h(0) = mu (so A at F = I is Hooke's tensor of E0, nu).
 * Creation fails (FF_ERR_INPUT) if the fit's deviation exceeds 4 %, e.g. when b or 1 - 2 nu
 * makes the curve demand more volume loss than kappa allows.
 * The measured deviation is in docs/materials.md and checked by a test. In tension the law is
 * the fit's extension (it stiffens as in compression, s being even in the strain), not the
 * exponential's eps < 0 branch, which saturates at -a and would be unstable. */
#include <math.h>
#include <string.h>

#include "material_private.h"

/* The fit's basis for h(s): exp(beta s) with beta in units of b / (2 sqrt 3) (the initial rate
 * the target needs), and powers s^n (n in units of 1); all with c >= 0, so h > 0 and h' >= 0. */
enum { BASIS_EXP = 0, BASIS_POW = 1 };
static const struct {
  int kind;
  double beta;
} basis[] = {{BASIS_EXP, 0.0}, {BASIS_EXP, 0.25}, {BASIS_EXP, 0.5}, {BASIS_EXP, 0.6}, {BASIS_EXP, 0.7},
             {BASIS_EXP, 0.8},  {BASIS_EXP, 0.9},  {BASIS_EXP, 1.0}, {BASIS_EXP, 1.1}, {BASIS_EXP, 1.25},
             {BASIS_EXP, 1.5},  {BASIS_EXP, 2.0},  {BASIS_POW, 1.0}, {BASIS_POW, 2.0}, {BASIS_POW, 3.0},
             {BASIS_POW, 4.0}};
enum { NBASIS = sizeof(basis) / sizeof(basis[0]), NSAMPLE = 100, NROW = NSAMPLE + 1 };

typedef struct {
  int nterm;
  int kind[NBASIS];     /* BASIS_EXP or BASIS_POW */
  double beta[NBASIS]; /* exponent rate (exp) or power (pow), - */
  double c[NBASIS];    /* MPa */
  double a, b, nu, kappa, mu;
  double fit_dev; /* max relative deviation of the fit at its sample points */
} fat_pad_params;

static const char *const known[] = {"a", "b", "nu", NULL};

/* One basis term of h at s: value, derivative, and psi(s) = int_0^s u h(u) du (the series where
 * beta s is small avoids the closed form's cancellation). */
static void basis_h(int kind, double beta, double s, double *h, double *dh, double *psi) {
  if (kind == BASIS_POW) {
    *h = pow(s, beta);
    *dh = beta * pow(s, beta - 1.0);
    *psi = pow(s, beta + 2.0) / (beta + 2.0);
    return;
  }
  const double x = beta * s;
  *h = exp(x);
  *dh = beta * *h;
  if (fabs(x) < 1e-3)
    *psi = s * s * (0.5 + x / 3.0 + x * x / 8.0 + x * x * x / 30.0);
  else
    *psi = (x * exp(x) - expm1(x)) / (beta * beta);
}

static int fp_eval(const fat_pad_params *q, const double *F, double *W, double *P, double *A) {
  static const ff_ogden_even i1bar = {1, {1}, {1.0}}; /* W = I1bar - 3 */
  double I, D1[9], D2[81];
  int err = ff_ogden_even_eval(&i1bar, F, &I, D1, A ? D2 : NULL);
  if (err) return err;
  const double s = sqrt(fmax(I, 0.0));
  double h = 0.0, dh = 0.0, w = 0.0;
  for (int t = 0; t < q->nterm; t++) {
    double b0, b1, b2;
    basis_h(q->kind[t], q->beta[t], s, &b0, &b1, &b2);
    h += q->c[t] * b0;
    dh += q->c[t] * b1;
    w += q->c[t] * b2;
  }
  if (W) *W = w;
  const double W1 = 0.5 * h, W11 = s > 0.0 ? dh / (4.0 * s) : 0.0;
  for (int i = 0; i < 9; i++) P[i] = W1 * D1[i];
  if (A)
    for (int r = 0; r < 9; r++)
      for (int c = 0; c < 9; c++) A[9 * r + c] = W1 * D2[9 * r + c] + W11 * D1[r] * D1[c];
  return FF_OK;
}

/* Least squares min |A x - y| over the columns listed in cols (Householder QR; A is column-major
 * with leading dimension NROW and nrow rows), x[cols[j]] receives the solution. */
static int ls_solve(int nrow, const double *A, const double *y, int ncol, const int *cols, double *x) {
  double R[NBASIS][NROW], v[NROW];
  for (int j = 0; j < ncol; j++) memcpy(R[j], A + (size_t)NROW * cols[j], sizeof(double) * nrow);
  memcpy(v, y, sizeof(double) * nrow);
  for (int j = 0; j < ncol; j++) {
    double nrm = 0.0;
    for (int i = j; i < nrow; i++) nrm += R[j][i] * R[j][i];
    nrm = sqrt(nrm);
    if (nrm == 0.0) return 1;
    double alpha = R[j][j] > 0.0 ? -nrm : nrm;
    double u0 = R[j][j] - alpha;
    /* Reflector u = (u0, R[j][j+1..]); H = I - 2 u u^T / (u^T u). */
    double uu = u0 * u0;
    for (int i = j + 1; i < nrow; i++) uu += R[j][i] * R[j][i];
    for (int k = j + 1; k < ncol; k++) {
      double s = u0 * R[k][j];
      for (int i = j + 1; i < nrow; i++) s += R[j][i] * R[k][i];
      s *= 2.0 / uu;
      R[k][j] -= s * u0;
      for (int i = j + 1; i < nrow; i++) R[k][i] -= s * R[j][i];
    }
    double s = u0 * v[j];
    for (int i = j + 1; i < nrow; i++) s += R[j][i] * v[i];
    s *= 2.0 / uu;
    v[j] -= s * u0;
    for (int i = j + 1; i < nrow; i++) v[i] -= s * R[j][i];
    R[j][j] = alpha;
  }
  for (int j = ncol - 1; j >= 0; j--) {
    double s = v[j];
    for (int k = j + 1; k < ncol; k++) s -= R[k][j] * x[cols[k]];
    x[cols[j]] = s / R[j][j];
  }
  return 0;
}

/* Lawson-Hanson non-negative least squares, min |A x - y| with x >= 0. */
static int nnls(int nrow, const double *A, const double *y, int n, double *x) {
  int passive[NBASIS] = {0}, cols[NBASIS];
  double z[NBASIS], w[NBASIS], r[NROW];
  for (int j = 0; j < n; j++) x[j] = 0.0;
  for (int outer = 0; outer < 3 * n + 10; outer++) {
    for (int i = 0; i < nrow; i++) {
      r[i] = y[i];
      for (int j = 0; j < n; j++) r[i] -= A[(size_t)NROW * j + i] * x[j];
    }
    int jmax = -1;
    double wmax = 0.0, wscale = 0.0;
    for (int j = 0; j < n; j++) {
      w[j] = 0.0;
      for (int i = 0; i < nrow; i++) w[j] += A[(size_t)NROW * j + i] * r[i];
      wscale = fmax(wscale, fabs(w[j]));
    }
    for (int j = 0; j < n; j++)
      if (!passive[j] && w[j] > wmax) wmax = w[j], jmax = j;
    if (jmax < 0 || wmax <= 1e-12 * (wscale + 1.0)) return 0;
    passive[jmax] = 1;
    for (int inner = 0; inner < 3 * n + 10; inner++) {
      int np = 0;
      for (int j = 0; j < n; j++)
        if (passive[j]) cols[np++] = j;
      for (int j = 0; j < n; j++) z[j] = 0.0;
      if (ls_solve(nrow, A, y, np, cols, z)) return 1;
      int allpos = 1;
      for (int k = 0; k < np; k++)
        if (z[cols[k]] <= 0.0) allpos = 0;
      if (allpos) {
        memcpy(x, z, sizeof(double) * n);
        break;
      }
      double alpha = 1.0;
      for (int k = 0; k < np; k++) {
        int j = cols[k];
        if (z[j] <= 0.0) alpha = fmin(alpha, x[j] / (x[j] - z[j]));
      }
      for (int j = 0; j < n; j++) {
        x[j] += alpha * (z[j] - x[j]);
        if (passive[j] && x[j] <= 1e-300) passive[j] = 0, x[j] = 0.0;
      }
    }
  }
  return 0;
}

/* Incompressible uniaxial nominal stress of one basis term (c = 1) at stretch l. */
static double basis_uniaxial(int kind, double beta, double l) {
  const double s = sqrt(fmax(l * l + 2.0 / l - 3.0, 0.0));
  double h, dh, ps;
  basis_h(kind, beta, s, &h, &dh, &ps);
  return h * (l - 1.0 / (l * l));
}

static int fat_pad_fit(fat_pad_params *q, const char *where, ff_ctx *ctx) {
  int err = FF_OK;
  const double E0 = q->a * q->b, beta0 = q->b / (2.0 * sqrt(3.0));
  double M[NBASIS * NROW], y[NROW], x[NBASIS], beta[NBASIS], lbar[NSAMPLE], Pinc[NSAMPLE];
  int kind[NBASIS];
  q->mu = E0 / (2.0 * (1.0 + q->nu));
  q->kappa = E0 / (3.0 * (1.0 - 2.0 * q->nu));
  for (int t = 0; t < NBASIS; t++) {
    kind[t] = basis[t].kind;
    beta[t] = basis[t].kind == BASIS_EXP ? basis[t].beta * beta0 : basis[t].beta;
  }
  for (int s = 0; s < NSAMPLE; s++) {
    const double eps = 0.005 + (0.52 - 0.005) * s / (NSAMPLE - 1), lam = 1.0 - eps;
    const double P = -q->a * (exp(q->b * eps) - 1.0);
    const double J = exp(P * lam / (3.0 * q->kappa)), J3 = cbrt(J);
    lbar[s] = lam / J3;
    Pinc[s] = P * J3;
    for (int t = 0; t < NBASIS; t++) M[NROW * t + s] = basis_uniaxial(kind[t], beta[t], lbar[s]) / fabs(Pinc[s]);
    y[s] = -1.0;
  }
  /* h(0) = sum of the exponential terms' c = mu as a heavily weighted row, made exact by the
   * rescaling below. */
  const double wc = 1e3;
  for (int t = 0; t < NBASIS; t++) M[NROW * t + NSAMPLE] = kind[t] == BASIS_EXP ? wc / q->mu : 0.0;
  y[NSAMPLE] = wc;
  FF_CHECK(ctx, nnls(NROW, M, y, NBASIS, x) == 0, FF_ERR_INPUT, "%s: fat_pad: fit failed (a = %g, b = %g)",
           where, q->a, q->b);
  double sum = 0.0;
  q->nterm = 0;
  for (int t = 0; t < NBASIS; t++)
    if (x[t] > 0.0) {
      q->kind[q->nterm] = kind[t];
      q->beta[q->nterm] = beta[t];
      q->c[q->nterm] = x[t];
      q->nterm++;
      if (kind[t] == BASIS_EXP) sum += x[t];
    }
  FF_CHECK(ctx, sum > 0.0, FF_ERR_INPUT, "%s: fat_pad: fit failed (a = %g, b = %g)", where, q->a, q->b);
  /* Scaling all terms keeps the fit's shape and makes h(0) = mu exact. */
  for (int t = 0; t < q->nterm; t++) q->c[t] *= q->mu / sum;
  q->fit_dev = 0.0;
  for (int s = 0; s < NSAMPLE; s++) {
    double P = 0.0;
    for (int t = 0; t < q->nterm; t++) P += q->c[t] * basis_uniaxial(q->kind[t], q->beta[t], lbar[s]);
    q->fit_dev = fmax(q->fit_dev, fabs(P / Pinc[s] - 1.0));
  }
  /* A curve this law cannot follow to a few percent is an input error, not a silent misfit. */
  FF_CHECK(ctx, q->fit_dev < 0.04, FF_ERR_INPUT,
           "%s: fat_pad: cannot fit sigma = a (exp(b eps) - 1) with a = %g, b = %g, nu = %g to within 4 %% "
           "(deviation %.1f %%)", where, q->a, q->b, q->nu, 100.0 * q->fit_dev);
cleanup:
  return err;
}

static int fp_create(const ff_params *p, void *params, ff_ctx *ctx) {
  int err = FF_OK;
  fat_pad_params *q = params;
  const char *where = p->where ? p->where : "(parameters)";
  q->a = 0.006;
  q->b = 10.1;
  q->nu = 0.49;
  FF_TRY(ff_params_check_known(p, known, "fat_pad", ctx));
  ff_params_find(p, "a", &q->a);
  ff_params_find(p, "b", &q->b);
  ff_params_find(p, "nu", &q->nu);
  FF_CHECK(ctx, q->a > 0.0 && isfinite(q->a), FF_ERR_INPUT, "%s: fat_pad: a = %g must be > 0 (MPa)", where, q->a);
  FF_CHECK(ctx, q->b > 0.0 && q->b <= 30.0, FF_ERR_INPUT, "%s: fat_pad: b = %g must be in (0, 30]", where, q->b);
  FF_CHECK(ctx, q->nu > -1.0 && q->nu < 0.5, FF_ERR_INPUT, "%s: fat_pad: nu = %g must be in (-1, 0.5)", where,
           q->nu);
  FF_TRY(fat_pad_fit(q, where, ctx));
cleanup:
  return err;
}

static int fp_stress(const void *params, int Q, const double *F, double *W, double *P, double *A) {
  const fat_pad_params *q = params;
  for (int g = 0; g < Q; g++) {
    int err = fp_eval(q, F + 9 * g, W ? W + g : NULL, P + 9 * g, A ? A + 81 * g : NULL);
    if (err) return err;
  }
  return FF_OK;
}

static void fp_volumetric(const void *params, int Q, const double *J, double *U, double *dU, double *d2U) {
  const fat_pad_params *q = params;
  for (int g = 0; g < Q; g++) {
    /* U = kappa/2 (ln J)^2; J > 0 is guaranteed by stress(), which rejects det F <= 0. */
    const double lj = log(J[g]);
    if (U) U[g] = 0.5 * q->kappa * lj * lj;
    dU[g] = q->kappa * lj / J[g];
    d2U[g] = q->kappa * (1.0 - lj) / (J[g] * J[g]);
  }
}

static void fp_moduli(const void *params, double *mu, double *kappa) {
  const fat_pad_params *q = params;
  *mu = q->mu;
  *kappa = q->kappa;
}

static int fp_params_out(const void *params, ff_params *out, ff_ctx *ctx) {
  const fat_pad_params *q = params;
  int err = FF_OK;
  FF_TRY(ff_params_put(out, "a", q->a, ctx));
  FF_TRY(ff_params_put(out, "b", q->b, ctx));
  FF_TRY(ff_params_put(out, "nu", q->nu, ctx));
cleanup:
  return err;
}

const ff_solid_ops ff_solid_fat_pad = {"fat_pad", sizeof(fat_pad_params), 1, fp_create, fp_stress,
                                       fp_volumetric, fp_moduli, fp_params_out};
