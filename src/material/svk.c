/* svk: St Venant-Kirchhoff (parameters E, nu), not split.
 *   E = (C - I)/2,  S = lambda tr(E) I + 2 mu E,  P = F S,  W = lambda/2 tr(E)^2 + mu E:E,
 *   dP_iA/dF_kB = delta_ik S_AB + F_iC D_CADB F_kD,
 *   D_CADB = lambda delta_CA delta_DB + mu (delta_CD delta_AB + delta_CB delta_AD).
 * Objective and equal to Hooke's law at small strain; softens without bound in compression (a
 * known defect of the law), so it suits moderately strained stiff tissue only. */
#include "material_private.h"

typedef struct {
  double E, nu, lambda, mu, kappa;
} svk_params;

static const char *const known[] = {"E", "nu", NULL};

static int svk_create(const ff_params *p, void *params, ff_ctx *ctx) {
  int err = FF_OK;
  svk_params *q = params;
  FF_TRY(ff_params_check_known(p, known, "svk", ctx));
  FF_TRY(ff_material_read_E_nu(p, "svk", &q->E, &q->nu, ctx));
  ff_material_lame(q->E, q->nu, &q->lambda, &q->mu, &q->kappa);
cleanup:
  return err;
}

static int svk_stress(const void *params, int Q, const double *F, double *W, double *P, double *A) {
  const svk_params *q = params;
  const double lam = q->lambda, mu = q->mu;
  for (int g = 0; g < Q; g++) {
    const double *f = F + 9 * g;
    if (!(ff_m3_det(f) > 0.0)) return FF_ERR_NUMERIC;
    double C[9], E[9], S[9];
    ff_m3_mul_tn(f, f, C);
    for (int i = 0; i < 9; i++) E[i] = 0.5 * (C[i] - (i % 4 == 0));
    const double trE = E[0] + E[4] + E[8];
    double ee = 0.0;
    for (int i = 0; i < 9; i++) {
      S[i] = 2.0 * mu * E[i] + (i % 4 == 0 ? lam * trE : 0.0);
      ee += E[i] * E[i];
    }
    if (W) W[g] = 0.5 * lam * trE * trE + mu * ee;
    ff_m3_mul(f, S, P + 9 * g);
    if (A) {
      double FFt[9];
      ff_m3_mul_nt(f, f, FFt);
      double *a = A + 81 * g;
      /* F_iC D_CADB F_kD = lambda F_iA F_kB + mu (FF^T_ik delta_AB + F_iB F_kA) */
      for (int i = 0; i < 3; i++)
        for (int I = 0; I < 3; I++)
          for (int k = 0; k < 3; k++)
            for (int K = 0; K < 3; K++)
              a[9 * (3 * i + I) + 3 * k + K] =
                  (i == k) * S[3 * I + K] + lam * f[3 * i + I] * f[3 * k + K] +
                  mu * (FFt[3 * i + k] * (I == K) + f[3 * i + K] * f[3 * k + I]);
    }
  }
  return FF_OK;
}

static void svk_moduli(const void *params, double *mu, double *kappa) {
  const svk_params *q = params;
  *mu = q->mu;
  *kappa = q->kappa;
}

static int svk_params_out(const void *params, ff_params *out, ff_ctx *ctx) {
  const svk_params *q = params;
  int err = FF_OK;
  FF_TRY(ff_params_put(out, "E", q->E, ctx));
  FF_TRY(ff_params_put(out, "nu", q->nu, ctx));
cleanup:
  return err;
}

const ff_solid_ops ff_solid_svk = {"svk", sizeof(svk_params), 0, svk_create, svk_stress, NULL, svk_moduli,
                                   svk_params_out};
