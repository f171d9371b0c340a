/* ctest-label: verification */
/* The fat pad law against seed 001's uniaxial compression curve: nominal compressive stress
 * a (exp(b eps) - 1) against engineering compressive strain eps = 1 - lambda, a = 0.006 MPa,
 * b = 10.1, nu = 0.49. Uniaxial stress with free lateral faces: the lateral stretch is solved by
 * Newton on the law's total stress (iso part plus U'(J) cof F, so the slight compressibility at
 * nu = 0.49 is included). Passes if the relative deviation stays below 1e-4 for eps in 0..0.5
 * (201 points; measured 7.0e-6 at eps = 0.495, the fit being deterministic: the bound leaves room
 * for round-off across machines, not for a worse fit); run with -v to print the measured maximum. Also checks that the law is stiffer
 * than its initial modulus in tension (no softening branch) and that an unreachable curve is
 * rejected at creation. */
#include "test_material_util.h"

int main(int argc, char **argv) {
  const int verbose = argc > 1 && strcmp(argv[1], "-v") == 0;
  const double a = 0.006, b = 10.1;
  tm_solid s;
  tm_solid_create(&s, "fat_pad", 3, (const char *const[]){"a", "b", "nu"}, (const double[]){a, b, 0.49});
  double maxdev = 0.0, at = 0.0, Jmin = 1.0;
  for (int k = 1; k <= 200; k++) {
    const double eps = 0.5 * k / 200.0, target = a * (exp(b * eps) - 1.0);
    double t, P = -tm_uniaxial(&s, 1.0 - eps, &t);
    double dev = fabs(P / target - 1.0);
    if (dev > maxdev) maxdev = dev, at = eps;
    Jmin = fmin(Jmin, (1.0 - eps) * t * t);
    if (verbose && k % 20 == 0)
      printf("eps %.3f  nominal stress %.6f MPa  target %.6f  deviation %+.2e  J %.4f\n", eps, P, target,
             P / target - 1.0, (1.0 - eps) * t * t);
  }
  if (verbose) printf("max deviation %.3e at eps %.3f; min J %.4f\n", maxdev, at, Jmin);
  int fail = 0;
  if (maxdev > 1e-4) {
    fprintf(stderr, "fat_pad: uniaxial curve deviates by %.2e from the target at eps = %.3f (limit 1e-4)\n",
            maxdev, at);
    fail = 1;
  }
  /* Tension: nominal stress above the initial-modulus line (stiffening, stable). */
  for (double lam = 1.05; lam < 1.51; lam += 0.05) {
    double t, P = tm_uniaxial(&s, lam, &t);
    if (!(P > a * b * (lam - 1.0))) {
      fprintf(stderr, "fat_pad: tension at lambda %g gives %g MPa, below the initial modulus line\n", lam, P);
      fail = 1;
    }
  }
  /* With nu = 0.3 the bulk modulus cannot carry the curve: create must say so. */
  {
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    ff_params p;
    memset(&p, 0, sizeof(p));
    p.where = "tissues.yaml:7";
    ff_params_set(&p, "nu", 0.3, &ctx);
    double params[512];
    memset(params, 0, sizeof(params));
    if (s.ops->create(&p, params, &ctx) != FF_ERR_INPUT || !strstr(ctx.err_msg, "tissues.yaml:7")) {
      fprintf(stderr, "fat_pad: nu = 0.3 accepted or message without location: '%s'\n", ctx.err_msg);
      fail = 1;
    }
  }
  return fail;
}
