/* linear_elastic: the small-strain Hooke law (parameters E, nu).
 *   eps = sym(F - I),  sigma = lambda tr(eps) I + 2 mu eps,  P := sigma.
 * It is not objective (a rigid rotation produces stress) and is meant for small-strain (linear)
 * analyses. It is split as W = W_iso + U(J) for the hex8 element's mean dilatation:
 *   W_iso = mu dev(eps):dev(eps),  P_iso = 2 mu dev(eps),  U(J) = kappa/2 (J - 1)^2,
 * so that iso + volumetric parts reproduce Hooke's law to first order in F - I. */
#include "material_private.h"

typedef struct {
  double E, nu, lambda, mu, kappa;
} linear_elastic_params;

static const char *const known[] = {"E", "nu", NULL};

static int le_create(const ff_params *p, void *params, ff_ctx *ctx) {
  int err = FF_OK;
  linear_elastic_params *q = params;
  FF_TRY(ff_params_check_known(p, known, "linear_elastic", ctx));
  FF_TRY(ff_material_read_E_nu(p, "linear_elastic", &q->E, &q->nu, ctx));
  ff_material_lame(q->E, q->nu, &q->lambda, &q->mu, &q->kappa);
cleanup:
  return err;
}

static int le_stress(const void *params, int Q, const double *F, double *W, double *P, double *A) {
  const linear_elastic_params *q = params;
  const double mu = q->mu;
  for (int g = 0; g < Q; g++) {
    const double *f = F + 9 * g;
    if (!(ff_m3_det(f) > 0.0)) return FF_ERR_NUMERIC;
    double eps[9];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) eps[3 * i + j] = 0.5 * (f[3 * i + j] + f[3 * j + i]) - (i == j);
    const double tr3 = (eps[0] + eps[4] + eps[8]) / 3.0;
    double *p = P + 9 * g, w = 0.0;
    for (int i = 0; i < 9; i++) {
      double d = eps[i] - (i % 4 == 0 ? tr3 : 0.0);
      p[i] = 2.0 * mu * d;
      w += mu * d * d;
    }
    if (W) W[g] = w;
    if (A) {
      double *a = A + 81 * g;
      for (int i = 0; i < 3; i++)
        for (int I = 0; I < 3; I++)
          for (int k = 0; k < 3; k++)
            for (int K = 0; K < 3; K++)
              a[9 * (3 * i + I) + 3 * k + K] = mu * ((i == k) * (I == K) + (i == K) * (I == k)) -
                                               2.0 * mu / 3.0 * (i == I) * (k == K);
    }
  }
  return FF_OK;
}

static void le_volumetric(const void *params, int Q, const double *J, double *U, double *dU, double *d2U) {
  const linear_elastic_params *q = params;
  for (int g = 0; g < Q; g++) {
    if (U) U[g] = 0.5 * q->kappa * (J[g] - 1.0) * (J[g] - 1.0);
    dU[g] = q->kappa * (J[g] - 1.0);
    d2U[g] = q->kappa;
  }
}

static void le_moduli(const void *params, double *mu, double *kappa) {
  const linear_elastic_params *q = params;
  *mu = q->mu;
  *kappa = q->kappa;
}

static int le_params_out(const void *params, ff_params *out, ff_ctx *ctx) {
  const linear_elastic_params *q = params;
  int err = FF_OK;
  FF_TRY(ff_params_put(out, "E", q->E, ctx));
  FF_TRY(ff_params_put(out, "nu", q->nu, ctx));
cleanup:
  return err;
}

const ff_solid_ops ff_solid_linear_elastic = {"linear_elastic", sizeof(linear_elastic_params), 1, le_create,
                                              le_stress, le_volumetric, le_moduli, le_params_out};
