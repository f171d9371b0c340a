/* neo_hookean: the compressible neo-Hookean law in the Abaqus/CalculiX form, split:
 *   W = C10 (I1bar - 3) + (J - 1)^2 / D1,  I1bar = J^{-2/3} tr(C),
 *   P_iso = 2 C10 J^{-2/3} (F - I1/3 F^{-T}),  U' = 2 (J - 1)/D1,  U'' = 2/D1.
 * Parameters: C10 and D1 (MPa, 1/MPa), or E and nu, with mu = E/(2(1+nu)) = 2 C10 and
 * kappa = E/(3(1-2nu)) = 2/D1, so the law reduces to Hooke's law (E, nu) at small strain.
 * Bone (E 7300, nu 0.3) and cartilage (E 1, nu 0.1) use it (seed 001: "linear elastic" under
 * large deformations). P and A come from the even-power Ogden kernel with the single term m = 1. */
#include "material_private.h"

typedef struct {
  ff_ogden_even iso; /* one term, m = 1, c = C10 */
  double D1;         /* 1/MPa */
} neo_hookean_params;

static const char *const known[] = {"C10", "D1", "E", "nu", NULL};

static int nh_create(const ff_params *p, void *params, ff_ctx *ctx) {
  int err = FF_OK;
  neo_hookean_params *q = params;
  const char *where = p->where ? p->where : "(parameters)";
  double C10, D1, E, nu;
  FF_TRY(ff_params_check_known(p, known, "neo_hookean", ctx));
  int has_c = ff_params_find(p, "C10", &C10) + ff_params_find(p, "D1", &D1);
  int has_e = ff_params_find(p, "E", &E) + ff_params_find(p, "nu", &nu);
  FF_CHECK(ctx, (has_c == 2 && has_e == 0) || (has_c == 0 && has_e == 2), FF_ERR_INPUT,
           "%s: neo_hookean needs either C10 and D1, or E and nu (not a mix)", where);
  if (has_e) {
    double mu, kappa;
    FF_TRY(ff_material_read_E_nu(p, "neo_hookean", &E, &nu, ctx));
    ff_material_lame(E, nu, NULL, &mu, &kappa);
    C10 = 0.5 * mu;
    D1 = 2.0 / kappa;
  }
  FF_CHECK(ctx, C10 > 0.0, FF_ERR_INPUT, "%s: neo_hookean: C10 = %g must be > 0 (MPa)", where, C10);
  FF_CHECK(ctx, D1 > 0.0, FF_ERR_INPUT, "%s: neo_hookean: D1 = %g must be > 0 (1/MPa)", where, D1);
  q->iso.nterm = 1;
  q->iso.m[0] = 1;
  q->iso.c[0] = C10;
  q->D1 = D1;
cleanup:
  return err;
}

static int nh_stress(const void *params, int Q, const double *F, double *W, double *P, double *A) {
  const neo_hookean_params *q = params;
  for (int g = 0; g < Q; g++) {
    int err = ff_ogden_even_eval(&q->iso, F + 9 * g, W ? W + g : NULL, P + 9 * g, A ? A + 81 * g : NULL);
    if (err) return err;
  }
  return FF_OK;
}

static void nh_volumetric(const void *params, int Q, const double *J, double *U, double *dU, double *d2U) {
  const neo_hookean_params *q = params;
  for (int g = 0; g < Q; g++) {
    if (U) U[g] = (J[g] - 1.0) * (J[g] - 1.0) / q->D1;
    dU[g] = 2.0 * (J[g] - 1.0) / q->D1;
    d2U[g] = 2.0 / q->D1;
  }
}

static void nh_moduli(const void *params, double *mu, double *kappa) {
  const neo_hookean_params *q = params;
  *mu = 2.0 * q->iso.c[0];
  *kappa = 2.0 / q->D1;
}

static int nh_params_out(const void *params, ff_params *out, ff_ctx *ctx) {
  const neo_hookean_params *q = params;
  int err = FF_OK;
  FF_TRY(ff_params_put(out, "C10", q->iso.c[0], ctx));
  FF_TRY(ff_params_put(out, "D1", q->D1, ctx));
cleanup:
  return err;
}

const ff_solid_ops ff_solid_neo_hookean = {"neo_hookean", sizeof(neo_hookean_params), 1, nh_create,
                                           nh_stress, nh_volumetric, nh_moduli, nh_params_out};
