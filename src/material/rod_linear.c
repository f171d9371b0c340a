/* Linear rod laws: linear (tension and compression) and tension_only_linear (slack below the
 * reference length). Parameters: E (MPa), used with the rod's cross-section area,
 *   N = E A (lambda - 1),
 * or k (N/mm, an axial spring stiffness such as the DEA ligament springs of seed 002), used with
 * the rod's reference length,
 *   N = k L (lambda - 1)   (k L (lambda - 1) = k (l - L)).
 * tension_only_linear gives N = 0, dN/dlambda = 0 and FF_ROD_SLACK for lambda < 1 (at lambda = 1
 * exactly: N = 0 with the taut slope); the force is
 * continuous at lambda = 1, its slope jumps. */
#include "material_private.h"

typedef struct {
  double E; /* MPa, 0 if k is used */
  double k; /* N/mm, 0 if E is used */
} rod_linear_params;

static const char *const known[] = {"E", "k", NULL};

static int create_common(const ff_params *p, void *params, const char *law, ff_ctx *ctx) {
  int err = FF_OK;
  rod_linear_params *q = params;
  const char *where = p->where ? p->where : "(parameters)";
  FF_TRY(ff_params_check_known(p, known, law, ctx));
  int hasE = ff_params_find(p, "E", &q->E), hask = ff_params_find(p, "k", &q->k);
  FF_CHECK(ctx, hasE + hask == 1, FF_ERR_INPUT, "%s: %s needs exactly one of E (MPa) or k (N/mm)", where, law);
  if (hasE) FF_CHECK(ctx, q->E > 0.0, FF_ERR_INPUT, "%s: %s: E = %g must be > 0 (MPa)", where, law, q->E);
  if (hask) FF_CHECK(ctx, q->k > 0.0, FF_ERR_INPUT, "%s: %s: k = %g must be > 0 (N/mm)", where, law, q->k);
cleanup:
  return err;
}

static int linear_create(const ff_params *p, void *params, ff_ctx *ctx) {
  return create_common(p, params, "linear", ctx);
}
static int tension_create(const ff_params *p, void *params, ff_ctx *ctx) {
  return create_common(p, params, "tension_only_linear", ctx);
}

static void force_common(const rod_linear_params *q, int tension_only, int n, const double *lambda,
                         const double *area, const double *length, double *N, double *dN, unsigned *flags) {
  for (int r = 0; r < n; r++) {
    const double stiff = q->k > 0.0 ? q->k * length[r] : q->E * area[r]; /* N per unit stretch */
    /* Slack below the rest length; exactly at it the taut slope (see ligament_cubic.c). */
    if (tension_only && lambda[r] < 1.0) {
      N[r] = 0.0;
      dN[r] = 0.0;
      if (flags) flags[r] = FF_ROD_SLACK;
      continue;
    }
    N[r] = stiff * (lambda[r] - 1.0);
    dN[r] = stiff;
    if (flags) flags[r] = 0;
  }
}

static void linear_force(const void *params, int n, const double *lambda, const double *area,
                         const double *length, double *N, double *dN, unsigned *flags) {
  force_common(params, 0, n, lambda, area, length, N, dN, flags);
}
static void tension_force(const void *params, int n, const double *lambda, const double *area,
                          const double *length, double *N, double *dN, unsigned *flags) {
  force_common(params, 1, n, lambda, area, length, N, dN, flags);
}

static int rl_params_out(const void *params, ff_params *out, ff_ctx *ctx) {
  const rod_linear_params *q = params;
  int err = FF_OK;
  if (q->k != 0.0) FF_TRY(ff_params_put(out, "k", q->k, ctx));
  else FF_TRY(ff_params_put(out, "E", q->E, ctx));
cleanup:
  return err;
}

const ff_rod_ops ff_rod_linear = {"linear", sizeof(rod_linear_params), linear_create, linear_force, rl_params_out};
const ff_rod_ops ff_rod_tension_only_linear = {"tension_only_linear", sizeof(rod_linear_params), tension_create,
                                               tension_force, rl_params_out};
