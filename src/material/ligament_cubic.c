/* ligament_cubic: seed 001's ligament load-elongation law (Race and Amis data), tension only:
 *   P [kN] = a d^3 + b d^2 + c d,   d = 100 (lambda - 1)  (elongation in percent),
 *   N [N] = 1000 P,  dN/dlambda = 1000 * 100 * (3 a d^2 + 2 b d + c).
 * Defaults a = -4.09, b = 5.388, c = 0.287 (kN per %^k), overridable by name.
 * - The fit's constant e = 0.0017 kN (1.7 N) is dropped: kept, the law would jump from 0 to 1.7 N
 *   at d = 0, and 1.7 N is below the fit's own error (R^2 = 0.995 over a ~1.6 kN range leaves a
 *   residual of tens of newtons). The parameter e is accepted so decks can carry all four of the
 *   seed's constants, and ignored.
 * - Slack (d <= 0): N = 0, dN = 0, FF_ROD_SLACK.
 * - Past the cubic's first maximum d* (smallest positive root of 3 a d^2 + 2 b d + c, about
 *   0.904 % for the defaults) the fit turns down, which would be a softening, unstable rod; the
 *   force is held at P(d*) with zero slope and FF_ROD_OVERSTRETCHED is set. Continuous in d.
 * - Optional toe region t (parameter 'toe', % elongation, default 0 = the seed's law as fitted): the
 *   cubic is evaluated at the effective elongation e(d) = d^2 / (2 t) for 0 <= d < t and
 *   e(d) = d - t/2 beyond, so the force and its slope are continuous at d = 0 (the slope rises
 *   linearly from 0 to the cubic's over the toe) and the law is the seed's shifted by t/2. A rod
 *   whose slope jumps from 0 to c at its rest length makes Newton's method chatter between slack and
 *   taut when many short, stiff rods sit near their rest length (the toes' ligaments under the
 *   flexor tendons); real ligaments have a toe region of this kind (a few % elongation), the
 *   seed's fit over 0-1 % leaves it out.
 * The force is that of a whole ligament (bundle); the rod element scales it by the rod's share
 * of the bundle and the material's rod_scale (plantar fascia 0.70). */
#include <math.h>

#include "material_private.h"

typedef struct {
  double a, b, c; /* kN per %^3, %^2, % */
  double dpeak;   /* % elongation of the plateau, INFINITY if P' > 0 for all d > 0 */
  double Npeak;   /* N, force on the plateau */
  double toe;     /* % elongation of the quadratic toe region, 0 for none */
} ligament_cubic_params;

static const char *const known[] = {"a", "b", "c", "e", "toe", NULL};

static double cubic_kN(const ligament_cubic_params *q, double d) { return ((q->a * d + q->b) * d + q->c) * d; }

static int lc_create(const ff_params *p, void *params, ff_ctx *ctx) {
  int err = FF_OK;
  ligament_cubic_params *q = params;
  const char *where = p->where ? p->where : "(parameters)";
  double e = 0.0017;
  q->a = -4.09;
  q->b = 5.388;
  q->c = 0.287;
  FF_TRY(ff_params_check_known(p, known, "ligament_cubic", ctx));
  ff_params_find(p, "a", &q->a);
  ff_params_find(p, "b", &q->b);
  ff_params_find(p, "c", &q->c);
  ff_params_find(p, "e", &e); /* accepted, not used (see above) */
  q->toe = 0.0;
  ff_params_find(p, "toe", &q->toe);
  FF_CHECK(ctx, isfinite(q->toe) && q->toe >= 0.0 && q->toe < 100.0, FF_ERR_INPUT,
           "%s: ligament_cubic: toe = %g must be in [0, 100) (%% elongation)", where, q->toe);
  FF_CHECK(ctx, isfinite(q->a) && isfinite(q->b) && isfinite(q->c) && isfinite(e), FF_ERR_INPUT,
           "%s: ligament_cubic: coefficients must be finite", where);
  FF_CHECK(ctx, q->c > 0.0, FF_ERR_INPUT,
           "%s: ligament_cubic: c = %g must be > 0 (the initial stiffness, kN per %%)", where, q->c);
  /* Smallest positive root of P'(d) = 3a d^2 + 2b d + c, with P'(0) = c > 0. */
  q->dpeak = INFINITY;
  if (q->a == 0.0) {
    if (q->b < 0.0) q->dpeak = -q->c / (2.0 * q->b);
  } else {
    double disc = q->b * q->b - 3.0 * q->a * q->c;
    if (disc >= 0.0) {
      double sq = sqrt(disc);
      /* Roots (-b +- sq)/(3a), written to avoid cancellation: r1 = -(b + sign(b) sq)/(3a), r2 = c/(3a r1). */
      double qq = -(q->b + (q->b >= 0.0 ? sq : -sq));
      double r1 = qq / (3.0 * q->a), r2 = q->c / qq;
      if (r1 > 0.0) q->dpeak = r1;
      if (r2 > 0.0 && r2 < q->dpeak) q->dpeak = r2;
    }
  }
  q->Npeak = isfinite(q->dpeak) ? 1000.0 * cubic_kN(q, q->dpeak) : INFINITY;
cleanup:
  return err;
}

static void lc_force(const void *params, int n, const double *lambda, const double *area, const double *length,
                     double *N, double *dN, unsigned *flags) {
  const ligament_cubic_params *q = params;
  for (int r = 0; r < n; r++) {
    const double d = 100.0 * (lambda[r] - 1.0);
    unsigned fl = 0;
    /* Effective elongation e and de/dd (the toe region; e = d without one). */
    double e = d, de = 1.0;
    if (q->toe > 0.0 && d < q->toe) {
      e = d > 0.0 ? 0.5 * d * d / q->toe : 0.0;
      de = d > 0.0 ? d / q->toe : 0.0;
    }
    if (d < 0.0) {
      N[r] = 0.0;
      dN[r] = 0.0;
      fl = FF_ROD_SLACK;
    } else if (d == 0.0) {
      /* Exactly at rest length: no force, and the taut (right-hand) slope, so that a model whose
       * rods start at their rest length sees their stiffness in its first Newton iteration
       * (zero with a toe region, whose slope starts at zero). */
      N[r] = 0.0;
      dN[r] = q->toe > 0.0 ? 0.0 : 1000.0 * 100.0 * q->c;
    } else if (e >= q->dpeak) {
      N[r] = q->Npeak;
      dN[r] = 0.0;
      fl = FF_ROD_OVERSTRETCHED;
    } else {
      N[r] = 1000.0 * cubic_kN(q, e);
      dN[r] = 1000.0 * 100.0 * ((3.0 * q->a * e + 2.0 * q->b) * e + q->c) * de;
    }
    if (flags) flags[r] = fl;
  }
}

static int lc_params_out(const void *params, ff_params *out, ff_ctx *ctx) {
  const ligament_cubic_params *q = params;
  int err = FF_OK;
  FF_TRY(ff_params_put(out, "a", q->a, ctx));
  FF_TRY(ff_params_put(out, "b", q->b, ctx));
  FF_TRY(ff_params_put(out, "c", q->c, ctx));
  if (q->toe > 0.0) FF_TRY(ff_params_put(out, "toe", q->toe, ctx));
cleanup:
  return err;
}

const ff_rod_ops ff_rod_ligament_cubic = {"ligament_cubic", sizeof(ligament_cubic_params), lc_create, lc_force,
                                        lc_params_out};
