/* ctest-label: unit */
/* Student's t distribution and the one-sample comparison of seed 001's Table 3.
 * - Quantiles against closed forms: nu = 1 tan(pi (p - 1/2)), nu = 2 (2p - 1) sqrt(2 / (4p(1-p)))
 *   (to 1e-11), and nu = 35 against the tabulated t(0.975, 35) = 2.0301 the seed used (as
 *   2.030; to 5e-5, the table's rounding), nu = 10^6 against the normal 1.959963985 (to 1e-5:
 *   the 1/nu term is 2.4e-6).
 * - The CDF against an independent Simpson integration of the density
 *   Gamma((nu+1)/2) / (sqrt(nu pi) Gamma(nu/2)) (1 + t^2/nu)^(-(nu+1)/2) (to 1e-10) for odd and
 *   even nu; symmetry F(-t) = 1 - F(t) and F(0) = 1/2 exactly.
 * - ff_sip_compare: diff in sd, t, the verdict at the boundary |d| = t_crit sd / 6 either side,
 *   and the two-sided p value (t = t_crit gives p = 0.05 to 1e-9). */
#include <math.h>
#include <stdio.h>

#include "ff_test_util.h"
#include "footfe/plantar.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static double density(double t, int nu) {
  return exp(lgamma(0.5 * (nu + 1)) - lgamma(0.5 * nu)) / sqrt(nu * M_PI) * pow(1 + t * t / nu, -0.5 * (nu + 1));
}

/* P(T <= t) = 1/2 + int_0^t f by composite Simpson (t >= 0). */
static double cdf_simpson(double t, int nu) {
  const int n = 20000;
  double h = t / n, s = density(0, nu) + density(t, nu);
  for (int k = 1; k < n; k++) s += (k % 2 ? 4 : 2) * density(k * h, nu);
  return 0.5 + s * h / 3;
}

int main(void) {
  double p = 0.975, q1 = tan(M_PI * (p - 0.5)), q2 = (2 * p - 1) * sqrt(2 / (4 * p * (1 - p)));
  double t1 = ff_student_t_quantile(p, 1), t2 = ff_student_t_quantile(p, 2);
  CHECK(fabs(t1 - q1) <= 1e-11 * q1, "t(0.975, 1) = %.15g, expected %.15g", t1, q1);
  CHECK(fabs(t2 - q2) <= 1e-11 * q2, "t(0.975, 2) = %.15g, expected %.15g", t2, q2);
  double t35 = ff_student_t_quantile(p, 35);
  CHECK(fabs(t35 - 2.0301) <= 5e-5, "t(0.975, 35) = %.10g, expected 2.0301", t35);
  double tbig = ff_student_t_quantile(p, 1000000);
  CHECK(fabs(tbig - 1.959963985) <= 1e-5, "t(0.975, 1e6) = %.10g, expected 1.95996", tbig);
  CHECK(isnan(ff_student_t_quantile(1.0, 5)) && isnan(ff_student_t_quantile(0.5, 0)), "quantile outside its domain is not NaN");
  const int nus[5] = {1, 2, 5, 8, 35};
  const double ts[4] = {0.3, 1.0, 2.03, 4.0};
  for (int a = 0; a < 5; a++)
    for (int b = 0; b < 4; b++) {
      double F = ff_student_t_cdf(ts[b], nus[a]), S = cdf_simpson(ts[b], nus[a]);
      CHECK(fabs(F - S) <= 1e-10, "F(%g | %d) = %.15g, Simpson %.15g", ts[b], nus[a], F, S);
      CHECK(fabs(ff_student_t_cdf(-ts[b], nus[a]) - (1 - F)) <= 1e-15, "F(-%g | %d) not symmetric", ts[b], nus[a]);
    }
  CHECK(ff_student_t_cdf(0.0, 35) == 0.5, "F(0) = %.17g", ff_student_t_cdf(0.0, 35));

  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_sip_comparison c;
  double sd = 0.3, se = sd / 6, crit = t35 * se;
  CHECK(ff_sip_compare(1.0 + 0.99 * crit, 1.0, sd, 36, &c, &ctx) == FF_OK && !c.significant, "just inside: significant");
  CHECK(ff_sip_compare(1.0 - 1.01 * crit, 1.0, sd, 36, &c, &ctx) == FF_OK && c.significant, "just outside: not significant");
  CHECK(fabs(c.diff_sd + 1.01 * crit / sd) <= 1e-12 && fabs(c.t + 1.01 * t35) <= 1e-10 && fabs(c.t_crit - t35) == 0,
        "diff_sd %.15g, t %.15g, t_crit %.15g", c.diff_sd, c.t, c.t_crit);
  CHECK(ff_sip_compare(1.0 + crit, 1.0, sd, 36, &c, &ctx) == FF_OK && fabs(c.p - 0.05) <= 1e-9, "p at t_crit = %.12g", c.p);
  return fails ? 1 : 0;
}
