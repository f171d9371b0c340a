/* ctest-label: verification */
/* Uniaxial stress (lateral faces free, lateral stretch by Newton on the law's total stress and
 * tangent) against closed forms derived for each solid law:
 * - svk: E22 = -nu E11 makes S22 = 0 exactly, so t = sqrt(1 - nu (lam^2 - 1)) and
 *   P11 = E lam (lam^2 - 1)/2  (1e-10);
 * - neo_hookean: sigma = mu J^{-5/3} dev(b) + 2 (J - 1)/D1 I, J = lam t^2; sigma22 = 0 is one
 *   scalar equation in t solved here by bisection, then P11 = mu J^{-2/3} (lam^2 - t^2)/lam (1e-10);
 * - linear_elastic: Hooke, P11 = E eps and t = 1 - nu eps, up to its O(eps^2) split error;
 * - fat_pad: the seed's curve, see test_material_fat_pad.c. */
#include "test_material_util.h"

static int failures = 0;
#define FAIL(...)                 \
  do {                            \
    fprintf(stderr, __VA_ARGS__); \
    fputc('\n', stderr);          \
    failures++;                   \
  } while (0)

static double nh_lateral(double lam, double t, double mu, double D1) {
  double J = lam * t * t, I1 = lam * lam + 2 * t * t;
  return mu * pow(J, -5.0 / 3.0) * (t * t - I1 / 3.0) + 2.0 * (J - 1.0) / D1;
}

int main(void) {
  /* svk */
  {
    const double E = 10.0, nu = 0.3;
    tm_solid s;
    tm_solid_create(&s, "svk", 2, (const char *const[]){"E", "nu"}, (const double[]){E, nu});
    for (double lam = 0.8; lam <= 1.31; lam += 0.05) {
      double t, P = tm_uniaxial(&s, lam, &t);
      double Pex = E * lam * (lam * lam - 1) / 2, tex = sqrt(1 - nu * (lam * lam - 1));
      if (fabs(P - Pex) > 1e-10 * E || fabs(t - tex) > 1e-10)
        FAIL("svk uniaxial lam %g: P %.12g t %.12g, closed form %.12g %.12g", lam, P, t, Pex, tex);
    }
  }
  /* neo_hookean, in both parameterisations */
  for (int variant = 0; variant < 2; variant++) {
    const double E = 1.0, nu = 0.1, mu = E / (2 * (1 + nu)), D1 = 2.0 / (E / (3 * (1 - 2 * nu)));
    tm_solid s;
    if (variant == 0)
      tm_solid_create(&s, "neo_hookean", 2, (const char *const[]){"E", "nu"}, (const double[]){E, nu});
    else
      tm_solid_create(&s, "neo_hookean", 2, (const char *const[]){"C10", "D1"}, (const double[]){mu / 2, D1});
    for (double lam = 0.5; lam <= 2.01; lam += 0.1) {
      double t, P = tm_uniaxial(&s, lam, &t);
      double lo = 0.2, hi = 3.0; /* nh_lateral increases with t */
      for (int it = 0; it < 200; it++) {
        double m = 0.5 * (lo + hi);
        if (nh_lateral(lam, m, mu, D1) > 0) hi = m;
        else lo = m;
      }
      double tex = 0.5 * (lo + hi), J = lam * tex * tex;
      double Pex = mu * pow(J, -2.0 / 3.0) * (lam * lam - tex * tex) / lam;
      if (fabs(P - Pex) > 1e-10 * E || fabs(t - tex) > 1e-10)
        FAIL("neo_hookean uniaxial lam %g: P %.12g t %.12g, closed form %.12g %.12g", lam, P, t, Pex, tex);
    }
  }
  /* linear_elastic: the total law is Hooke's to first order; the split (J F^-T != I) errs by O(eps^2). */
  {
    const double E = 7300.0, nu = 0.3;
    tm_solid s;
    tm_solid_create(&s, "linear_elastic", 2, (const char *const[]){"E", "nu"}, (const double[]){E, nu});
    for (double eps = -1e-3; eps <= 1.01e-3; eps += 2.5e-4) {
      if (fabs(eps) < 1e-9) continue;
      double t, P = tm_uniaxial(&s, 1 + eps, &t);
      if (fabs(P - E * eps) > 10 * E * eps * eps || fabs(t - (1 - nu * eps)) > 10 * eps * eps)
        FAIL("linear_elastic uniaxial eps %g: P %.10g t %.10g, Hooke %.10g %.10g", eps, P, t, E * eps, 1 - nu * eps);
    }
  }
  if (failures) fprintf(stderr, "%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
