/* ctest-label: unit */
/* Rod laws: dN/dlambda against central differences; linear in tension and compression with E
 * (and area) or k (and length); tension_only_linear slack; ligament_cubic values at a few
 * elongations (seed 001: P[kN] = a d^3 + b d^2 + c d, d in %), slack, the plateau past the
 * cubic's peak (computed here independently by bisection on P'), flags, continuity at d = 0 and
 * at the peak, overridden coefficients, rejected parameters. */
#include "test_material_util.h"

static int failures = 0;
#define FAIL(...)                 \
  do {                            \
    fprintf(stderr, __VA_ARGS__); \
    fputc('\n', stderr);          \
    failures++;                   \
  } while (0)

typedef struct {
  const ff_rod_ops *ops;
  double params[64];
} tm_rod;

static int rod_create(tm_rod *r, const char *law, int n, const char *const *names, const double *values,
                      ff_ctx *ctx) {
  ff_params p;
  memset(&p, 0, sizeof(p));
  p.where = "rods.inp:12";
  r->ops = ff_rod_find(law);
  if (!r->ops || r->ops->param_size > sizeof(r->params)) return -1;
  memset(r->params, 0, sizeof(r->params));
  for (int i = 0; i < n; i++) ff_params_set(&p, names[i], values[i], ctx);
  return r->ops->create(&p, r->params, ctx);
}

static void eval(const tm_rod *r, double lam, double area, double len, double *N, double *dN, unsigned *fl) {
  r->ops->force(r->params, 1, &lam, &area, &len, N, dN, fl);
}

/* dN against central differences away from kinks. */
static void check_slope(const tm_rod *r, const char *label, double lam, double area, double len) {
  const double h = 1e-7;
  double N, dN, Np, Nm, d;
  unsigned f;
  eval(r, lam, area, len, &N, &dN, &f);
  eval(r, lam + h, area, len, &Np, &d, &f);
  eval(r, lam - h, area, len, &Nm, &d, &f);
  double fd = (Np - Nm) / (2 * h);
  if (fabs(fd - dN) > 1e-6 * fmax(fabs(dN), 1.0)) FAIL("%s: lambda %g: dN %.10g, differences %.10g", label, lam, dN, fd);
}

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  tm_rod r;
  double N, dN;
  unsigned fl;

  /* linear with E: N = E A (lambda - 1), both signs. */
  if (rod_create(&r, "linear", 1, (const char *const[]){"E"}, (const double[]){200.0}, &ctx)) FAIL("linear E: %s", ctx.err_msg);
  eval(&r, 1.01, 3.0, 50.0, &N, &dN, &fl);
  if (fabs(N - 6.0) > 1e-12 || fabs(dN - 600.0) > 1e-12 || fl) FAIL("linear E: N %g dN %g flags %u", N, dN, fl);
  eval(&r, 0.99, 3.0, 50.0, &N, &dN, &fl);
  if (fabs(N + 6.0) > 1e-12 || fl) FAIL("linear E in compression: N %g flags %u", N, fl);
  check_slope(&r, "linear E", 1.02, 3.0, 50.0);
  /* linear with k: N = k L (lambda - 1) = k (l - L). */
  if (rod_create(&r, "LINEAR", 1, (const char *const[]){"k"}, (const double[]){70.0}, &ctx)) FAIL("linear k: %s", ctx.err_msg);
  eval(&r, 1.02, 3.0, 50.0, &N, &dN, &fl);
  if (fabs(N - 70.0) > 1e-12 || fabs(dN - 3500.0) > 1e-12) FAIL("linear k: N %g dN %g", N, dN);
  /* tension_only_linear: slack below lambda = 1; at exactly 1 no force but the taut slope. */
  if (rod_create(&r, "tension_only_linear", 1, (const char *const[]){"k"}, (const double[]){70.0}, &ctx))
    FAIL("tension_only_linear: %s", ctx.err_msg);
  eval(&r, 0.98, 3.0, 50.0, &N, &dN, &fl);
  if (N != 0.0 || dN != 0.0 || fl != FF_ROD_SLACK) FAIL("tension_only_linear slack: N %g dN %g flags %u", N, dN, fl);
  eval(&r, 1.0, 3.0, 50.0, &N, &dN, &fl);
  if (N != 0.0 || fl != 0 || fabs(dN - 3500.0) > 1e-12)
    FAIL("tension_only_linear at lambda 1: N %g dN %g flags %u (expected 0, the taut 3500, 0)", N, dN, fl);
  eval(&r, 1.0 + 1e-12, 3.0, 50.0, &N, &dN, &fl);
  if (fabs(N) > 1e-8 || fl) FAIL("tension_only_linear not continuous at lambda 1: N %g flags %u", N, fl);
  check_slope(&r, "tension_only_linear", 1.03, 3.0, 50.0);

  /* ligament_cubic with the seed's coefficients. */
  const double a = -4.09, b = 5.388, c = 0.287;
  if (rod_create(&r, "ligament_cubic", 0, NULL, NULL, &ctx)) FAIL("ligament_cubic: %s", ctx.err_msg);
  const double ds[] = {0.1, 0.25, 0.5, 0.75, 0.9};
  for (int i = 0; i < 5; i++) {
    double d = ds[i], Pex = 1000.0 * (a * d * d * d + b * d * d + c * d);
    eval(&r, 1.0 + d / 100.0, 1.0, 1.0, &N, &dN, &fl);
    if (fabs(N - Pex) > 1e-9 * fabs(Pex) || fl) FAIL("ligament_cubic d %g %%: N %.10g, expected %.10g (flags %u)", d, N, Pex, fl);
    check_slope(&r, "ligament_cubic", 1.0 + d / 100.0, 1.0, 1.0);
  }
  /* The peak by bisection on P'(d) = 3a d^2 + 2b d + c over (0, 2). */
  double lo = 0.0, hi = 2.0;
  for (int it = 0; it < 200; it++) {
    double m = 0.5 * (lo + hi);
    if (3 * a * m * m + 2 * b * m + c > 0) lo = m;
    else hi = m;
  }
  const double dpk = 0.5 * (lo + hi), Npk = 1000.0 * (a * dpk * dpk * dpk + b * dpk * dpk + c * dpk);
  if (fabs(dpk - 0.904) > 5e-4) FAIL("ligament_cubic: peak at d = %g %%, SPEC.md says about 0.904", dpk);
  for (double d = dpk * 1.0000001; d < 5.0; d += 0.5) {
    eval(&r, 1.0 + d / 100.0, 1.0, 1.0, &N, &dN, &fl);
    if (fabs(N - Npk) > 1e-9 * Npk || dN != 0.0 || fl != FF_ROD_OVERSTRETCHED)
      FAIL("ligament_cubic plateau d %g: N %.10g (peak %.10g) dN %g flags %u", d, N, Npk, dN, fl);
  }
  /* Continuity and slope just below the peak (P' -> 0) and at d = 0. */
  eval(&r, 1.0 + dpk * (1 - 1e-9) / 100.0, 1.0, 1.0, &N, &dN, &fl);
  if (fabs(N - Npk) > 1e-6 * Npk || fabs(dN) > 1e-2 || fl) FAIL("ligament_cubic below the peak: N %.10g dN %g flags %u", N, dN, fl);
  eval(&r, 1.0 + 1e-12, 1.0, 1.0, &N, &dN, &fl);
  if (fabs(N) > 1e-6 || fl) FAIL("ligament_cubic not continuous at d = 0: N %g flags %u", N, fl);
  if (fabs(dN - 1000.0 * 100.0 * c) > 1e-3) FAIL("ligament_cubic initial slope %g, expected %g N", dN, 1e5 * c);
  for (double lam = 0.9; lam < 1.0 - 1e-9; lam += 0.05) {
    eval(&r, lam, 1.0, 1.0, &N, &dN, &fl);
    if (N != 0.0 || dN != 0.0 || fl != FF_ROD_SLACK) FAIL("ligament_cubic slack at lambda %g: N %g flags %u", lam, N, fl);
  }
  /* At exactly the rest length: no force, the taut slope (so rods at rest stiffen a first step). */
  eval(&r, 1.0, 1.0, 1.0, &N, &dN, &fl);
  if (N != 0.0 || fl != 0 || fabs(dN - 1000.0 * 100.0 * c) > 1e-3)
    FAIL("ligament_cubic at lambda 1: N %g dN %g flags %u (expected 0, %g, 0)", N, dN, fl, 1e5 * c);
  /* The constant e is accepted and ignored; coefficients override by name (case-insensitive). */
  if (rod_create(&r, "ligament_cubic", 4, (const char *const[]){"A", "b", "c", "e"}, (const double[]){0.0, -1.0, 2.0, 0.5}, &ctx))
    FAIL("ligament_cubic overridden: %s", ctx.err_msg);
  eval(&r, 1.005, 1.0, 1.0, &N, &dN, &fl); /* d = 0.5: P = -0.25 + 1 = 0.75 kN */
  if (fabs(N - 750.0) > 1e-9 || fl) FAIL("ligament_cubic overridden: N %g, expected 750 (flags %u)", N, fl);
  eval(&r, 1.02, 1.0, 1.0, &N, &dN, &fl); /* peak of -d^2 + 2d at d = 1: 1 kN */
  if (fabs(N - 1000.0) > 1e-9 || fl != FF_ROD_OVERSTRETCHED) FAIL("ligament_cubic overridden plateau: N %g flags %u", N, fl);
  /* No peak (P' > 0 for all d): no plateau. */
  if (rod_create(&r, "ligament_cubic", 3, (const char *const[]){"a", "b", "c"}, (const double[]){1.0, 0.0, 1.0}, &ctx))
    FAIL("ligament_cubic monotone: %s", ctx.err_msg);
  eval(&r, 1.5, 1.0, 1.0, &N, &dN, &fl);
  if (fabs(N - 1000.0 * (125000.0 + 50.0)) > 1e-6 || fl) FAIL("ligament_cubic monotone: N %g flags %u", N, fl);

  /* Rejected parameters name the location. */
  struct {
    const char *law;
    int n;
    const char *names[2];
    double values[2];
  } bad[] = {{"linear", 0, {NULL}, {0}},
             {"linear", 2, {"E", "k"}, {1.0, 1.0}},
             {"linear", 1, {"E"}, {-1.0}},
             {"tension_only_linear", 1, {"k"}, {0.0}},
             {"tension_only_linear", 1, {"stiffness"}, {1.0}},
             {"ligament_cubic", 1, {"c"}, {-0.1}},
             {"ligament_cubic", 1, {"d"}, {0.0017}}};
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
    ff_ctx_init(&ctx);
    if (rod_create(&r, bad[i].law, bad[i].n, bad[i].names, bad[i].values, &ctx) != FF_ERR_INPUT ||
        !strstr(ctx.err_msg, "rods.inp:12"))
      FAIL("%s: bad parameter set %zu accepted or message without location: '%s'", bad[i].law, i, ctx.err_msg);
  }
  if (ff_rod_find("nonexistent") || !ff_rod_find("Ligament_Cubic")) FAIL("ff_rod_find");
  int nrod = 0;
  for (const ff_rod_ops *const *l = ff_rod_list(); *l; l++) nrod++;
  if (nrod != 3) FAIL("ff_rod_list has %d laws, expected 3", nrod);

  /* Batch evaluation with flags NULL. */
  {
    if (rod_create(&r, "ligament_cubic", 0, NULL, NULL, &ctx)) FAIL("ligament_cubic: %s", ctx.err_msg);
    double lam[3] = {0.99, 1.005, 1.02}, area[3] = {1, 1, 1}, len[3] = {1, 1, 1}, Nb[3], dNb[3];
    r.ops->force(r.params, 3, lam, area, len, Nb, dNb, NULL);
    if (Nb[0] != 0.0 || !(Nb[1] > 0.0) || fabs(Nb[2] - Npk) > 1e-9 * Npk) FAIL("ligament_cubic batch: %g %g %g", Nb[0], Nb[1], Nb[2]);
  }
  if (failures) fprintf(stderr, "%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
