/* Parameter reading shared by the isotropic elastic laws (linear_elastic, svk, neo_hookean). */
#include "material_private.h"

int ff_material_read_E_nu(const ff_params *p, const char *law, double *E, double *nu, ff_ctx *ctx) {
  int err = FF_OK;
  const char *where = p->where ? p->where : "(parameters)";
  FF_TRY(ff_params_get(p, "E", E, ctx));
  FF_TRY(ff_params_get(p, "nu", nu, ctx));
  FF_CHECK(ctx, *E > 0.0, FF_ERR_INPUT, "%s: %s: E = %g must be > 0 (MPa)", where, law, *E);
  /* nu = 0.5 (incompressible) would make kappa infinite; nu <= -1 makes it negative. */
  FF_CHECK(ctx, *nu > -1.0 && *nu < 0.5, FF_ERR_INPUT, "%s: %s: nu = %g must be in (-1, 0.5)", where, law,
           *nu);
cleanup:
  return err;
}

void ff_material_lame(double E, double nu, double *lambda, double *mu, double *kappa) {
  if (lambda) *lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  if (mu) *mu = E / (2.0 * (1.0 + nu));
  if (kappa) *kappa = E / (3.0 * (1.0 - 2.0 * nu));
}
