/* ctest-label: verification */
/* Stress Intensity Parameters (seed 001 eqs. 3-7) on synthetic footprints whose SIP are known by
 * construction. A footprint is a map of 5 mm pixels on the sensor lines, each pixel a face with
 * its own nodes and a constant pressure, so every sensor reads its pixel's pressure exactly.
 * Footprint "midstance" (x heel -> toes, y medial; MPa):
 *   heel      [0,50] x [-25,25]   0.10, with the 2x2 block [20,30] x [0,10] at 0.40
 *   midfoot   [50,130] x [-25,-5] 0.05, with the strip [90,95] at 0.02
 *   heads     [150,190] x [-45,35] 0.10, the MTH1 band y in [15,35] 0.20, columns [170,180] 0.30
 *   toe_1     [195,215] x [15,35] 0.05
 * contact area 7700 mm^2, load 917 N, so sigma_avg = 917/7700 and
 *   h = 0.40/sigma_avg, m = 0.02/sigma_avg (0.02/0.40 over the peak), f = 0.30/sigma_avg,
 *   e_h = y_cop/50 with y_cop = 0.3*100*5/280, e_mh = (y_cop + 5)/80 with y_cop = -900/540.
 * "toe-off": heads and toes only: h, m, e_h absent (with a reason), f and e_mh defined.
 * "broken arch": midfoot contact only in [50,80] and [100,130]: m = 0.
 * "narrow arch": midstance with the column [70,75] reduced to one sensor at 0.04: the strip of
 *   lowest mean pressure is still [90,95] (m = 0.02/sigma_avg), the strip carrying the least
 *   force (strip_by_load) is [70,75] (m = 0.04/sigma_avg); f is the same either way.
 * "heel ramp": p = 0.1 (1 + 0.5 y/25) on a fine mesh of the heel: e_h = k/6 = 1/12 exactly
 *   (the linear field and its moments are integrated exactly). Tolerance 1e-12 throughout (the
 *   values are sums of a few hundred exact terms). */
#include "ff_test_plantar.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)
#define NEAR(a, b) (fabs((a) - (double)(b)) <= 1e-12 * fmax(1.0, fabs((double)(b))))

/* Sensor map: i = x/5 in [0, 44), j = y/5 + 10 in [0, 18). */
enum { MI = 44, MJ = 18 };
typedef struct fmap {
  double p[MI][MJ];
  int lab[MI][MJ];
} fmap;

static void fill(fmap *m, double x0, double x1, double y0, double y1, double p, int lab) {
  for (int i = (int)(x0 / 5); i < (int)(x1 / 5); i++)
    for (int j = (int)(y0 / 5) + 10; j < (int)(y1 / 5) + 10; j++) m->p[i][j] = p, m->lab[i][j] = lab;
}

/* Metatarsal head by transverse band (medial MTH1 to lateral MTH5). */
static int head_of(double y) { return y >= 15 ? TP_MTH1 : y >= 0 ? TP_MTH1 + 1 : y >= -15 ? TP_MTH1 + 2 : y >= -30 ? TP_MTH1 + 3 : TP_MTH1 + 4; }

static void heads(fmap *m, double x0, double x1, double p) {
  for (double y = -45; y < 35; y += 5) fill(m, x0, x1, y, y + 5, p, head_of(y));
}

static void midstance_map(fmap *m, int broken) {
  memset(m, 0, sizeof(*m));
  fill(m, 0, 50, -25, 25, 0.10, TP_HEEL);
  fill(m, 20, 30, 0, 10, 0.40, TP_HEEL);
  if (broken) {
    fill(m, 50, 80, -25, -5, 0.05, TP_MIDFOOT);
    fill(m, 100, 130, -25, -5, 0.05, TP_MIDFOOT);
  } else {
    fill(m, 50, 130, -25, -5, 0.05, TP_MIDFOOT);
    fill(m, 90, 95, -25, -5, 0.02, TP_MIDFOOT);
  }
  heads(m, 150, 190, 0.10);
  for (int i = 150 / 5; i < 190 / 5; i++)
    for (int j = 15 / 5 + 10; j < 35 / 5 + 10; j++) m->p[i][j] = 0.20;
  heads(m, 170, 180, 0.30);
  fill(m, 195, 215, 15, 35, 0.05, TP_TOE1);
}

static void toe_off_map(fmap *m) {
  memset(m, 0, sizeof(*m));
  heads(m, 150, 190, 0.10);
  heads(m, 170, 180, 0.30);
  fill(m, 195, 215, 15, 35, 0.05, TP_TOE1);
}

/* Faces of the map's loaded pixels, plus one unloaded pixel so the grid starts at (0, -50). */
static ff_plantar_contact contact_of(const fmap *m, tp_contact *t) {
  memset(t, 0, sizeof(*t));
  tp_patch(t, 0, 5, -50, -45, 1, 1, NULL, NULL, 0.0, -1, 0, NULL);
  for (int i = 0; i < MI; i++)
    for (int j = 0; j < MJ; j++)
      if (m->p[i][j] > 0) tp_patch(t, 5 * i, 5 * i + 5, 5 * (j - 10), 5 * (j - 10) + 5, 1, 1, NULL, NULL, m->p[i][j], m->lab[i][j], 0, NULL);
  return tp_finish(t);
}

static int grid_of(const fmap *m, tp_contact *t, ff_plantar_grid *g) {
  ff_plantar_contact c = contact_of(m, t);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int err = ff_plantar_grid_compute(&c, NULL, g, &ctx);
  CHECK(err == FF_OK, "grid: %s", ctx.err_msg);
  return err;
}

static void check_sip(const char *what, const ff_sip *s, ff_sip_kind k, double want) {
  CHECK(s->defined[k] && NEAR(s->value[k], want), "%s: %s = %.17g (%s), expected %.17g", what, ff_sip_name(k), s->value[k],
        s->defined[k] ? "defined" : s->why[k], want);
}

static void midstance(void) {
  fmap m;
  tp_contact t;
  ff_plantar_grid g;
  midstance_map(&m, 0);
  if (grid_of(&m, &t, &g)) return;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_sip s;
  CHECK(ff_sip_compute(&g, NULL, &s, &ctx) == FF_OK, "midstance: %s", ctx.err_msg);
  CHECK(NEAR(g.contact_area, 7700.0) && NEAR(g.force, 917.0), "midstance: area %.17g, force %.17g", g.contact_area, g.force);
  double avg = 917.0 / 7700.0;
  CHECK(NEAR(s.sigma_avg, avg), "midstance: sigma_avg %.17g, expected %.17g", s.sigma_avg, avg);
  check_sip("midstance", &s, FF_SIP_H, 0.40 / avg);
  CHECK(s.sharp_i == 4 && s.sharp_j == 10, "midstance: sharp block at (%d, %d), expected (4, 10)", s.sharp_i, s.sharp_j);
  check_sip("midstance", &s, FF_SIP_M, 0.02 / avg);
  CHECK(s.min_strip_i == 18, "midstance: arch strip %d, expected 18", s.min_strip_i);
  check_sip("midstance", &s, FF_SIP_F, 0.30 / avg);
  CHECK(s.mh_strip_i == 34, "midstance: head strips from %d, expected 34", s.mh_strip_i);
  check_sip("midstance", &s, FF_SIP_E_H, (150.0 / 280.0) / 50.0);
  check_sip("midstance", &s, FF_SIP_E_MH, (-900.0 / 540.0 + 5.0) / 80.0);
  CHECK(NEAR(s.w_h, 50) && NEAR(s.w_mh, 80), "midstance: widths %g %g", s.w_h, s.w_mh);
  /* Region loads: exact nodal sums. */
  CHECK(NEAR(g.regions[TP_HEEL].force, 280) && NEAR(g.regions[TP_MIDFOOT].force, 77) && NEAR(g.regions[TP_MTH1].force, 180) &&
            NEAR(g.regions[TP_TOE1].force, 20),
        "midstance: region forces %g %g %g %g", g.regions[TP_HEEL].force, g.regions[TP_MIDFOOT].force, g.regions[TP_MTH1].force,
        g.regions[TP_TOE1].force);
  CHECK(NEAR(g.regions[TP_HEEL].share, 280.0 / 917.0) && NEAR(g.regions[TP_HEEL].peak, 0.4) && NEAR(g.regions[TP_MTH1].peak, 0.3),
        "midstance: heel share %g peak %g, MTH1 peak %g", g.regions[TP_HEEL].share, g.regions[TP_HEEL].peak, g.regions[TP_MTH1].peak);
  /* m over the peak pressure (eq. 4's literal sigma_max) and sigma_avg from a given load. */
  ff_sip_opts o;
  ff_sip_opts_default(&o);
  o.m_denominator = FF_SIP_M_OVER_PEAK;
  o.load = 600;
  CHECK(ff_sip_compute(&g, &o, &s, &ctx) == FF_OK, "midstance (options): %s", ctx.err_msg);
  check_sip("m over peak", &s, FF_SIP_M, 0.02 / 0.40);
  check_sip("load 600 N", &s, FF_SIP_H, 0.40 / (600.0 / 7700.0));
  ff_plantar_grid_free(&g);
  tp_free(&t);
}

static void toe_off(void) {
  fmap m;
  tp_contact t;
  ff_plantar_grid g;
  toe_off_map(&m);
  if (grid_of(&m, &t, &g)) return;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_sip s;
  CHECK(ff_sip_compute(&g, NULL, &s, &ctx) == FF_OK, "toe-off: %s", ctx.err_msg);
  const ff_sip_kind absent[3] = {FF_SIP_H, FF_SIP_M, FF_SIP_E_H};
  for (int a = 0; a < 3; a++)
    CHECK(!s.defined[absent[a]] && isnan(s.value[absent[a]]) && s.why[absent[a]] && s.why[absent[a]][0],
          "toe-off: %s should be absent (defined %d, value %g)", ff_sip_name(absent[a]), s.defined[absent[a]], s.value[absent[a]]);
  double area = 3200 + 400, force = 10 * 80 * 0.3 + 30 * 80 * 0.1 + 20;
  check_sip("toe-off", &s, FF_SIP_F, 0.30 / (force / area));
  check_sip("toe-off", &s, FF_SIP_E_MH, 0.0); /* the heads' pressure is symmetric about y = -5 */
  ff_plantar_grid_free(&g);
  tp_free(&t);
}

static void broken_arch(void) {
  fmap m;
  tp_contact t;
  ff_plantar_grid g;
  midstance_map(&m, 1);
  if (grid_of(&m, &t, &g)) return;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_sip s;
  CHECK(ff_sip_compute(&g, NULL, &s, &ctx) == FF_OK, "broken arch: %s", ctx.err_msg);
  CHECK(s.defined[FF_SIP_M] && s.value[FF_SIP_M] == 0.0 && s.min_strip_i == 16,
        "broken arch: m = %g at strip %d (expected 0 at 16)", s.value[FF_SIP_M], s.min_strip_i);
  ff_plantar_grid_free(&g);
  tp_free(&t);
}

static void narrow_arch(void) {
  fmap m;
  tp_contact t;
  ff_plantar_grid g;
  midstance_map(&m, 0);
  for (int j = 5; j < 9; j++) m.p[14][j] = j == 6 ? 0.04 : 0.0;
  if (grid_of(&m, &t, &g)) return;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_sip s, sl;
  ff_sip_opts o;
  ff_sip_opts_default(&o);
  o.strip_by_load = 1;
  CHECK(ff_sip_compute(&g, NULL, &s, &ctx) == FF_OK && ff_sip_compute(&g, &o, &sl, &ctx) == FF_OK, "narrow arch: %s", ctx.err_msg);
  double avg = 913.0 / 7625.0;
  check_sip("narrow arch", &s, FF_SIP_M, 0.02 / avg);
  check_sip("narrow arch, by load", &sl, FF_SIP_M, 0.04 / avg);
  CHECK(s.min_strip_i == 18 && sl.min_strip_i == 14, "narrow arch: strips %d and %d, expected 18 and 14", s.min_strip_i,
        sl.min_strip_i);
  check_sip("narrow arch, by load", &sl, FF_SIP_F, 0.30 / avg);
  ff_plantar_grid_free(&g);
  tp_free(&t);
}

static double heel_ramp(double x, double y, const void *d) { return 0.1 * (1.0 + 0.5 * y / 25.0); }

static void ramp(void) {
  tp_contact t = {0};
  tp_patch(&t, 0, 50, -25, 25, 40, 40, heel_ramp, NULL, 0.0, TP_HEEL, 0, NULL);
  ff_plantar_contact c = tp_finish(&t);
  ff_plantar_grid g;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_sip s;
  if (ff_plantar_grid_compute(&c, NULL, &g, &ctx) || ff_sip_compute(&g, NULL, &s, &ctx)) {
    CHECK(0, "heel ramp: %s", ctx.err_msg);
  } else {
    check_sip("heel ramp", &s, FF_SIP_E_H, 0.5 / 6.0);
    CHECK(!s.defined[FF_SIP_M] && !s.defined[FF_SIP_F] && !s.defined[FF_SIP_E_MH], "heel ramp: m, f, e_mh should be absent");
    ff_plantar_grid_free(&g);
  }
  tp_free(&t);
}

/* A region the grid lacks is an input error naming it. */
static void missing_region(void) {
  fmap m;
  tp_contact t;
  ff_plantar_grid g;
  toe_off_map(&m);
  if (grid_of(&m, &t, &g)) return;
  ff_sip_opts o;
  ff_sip_opts_default(&o);
  o.heel = "calcaneal_pad";
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_sip s;
  int err = ff_sip_compute(&g, &o, &s, &ctx);
  CHECK(err == FF_ERR_INPUT && strstr(ctx.err_msg, "calcaneal_pad"), "missing region: %d '%s'", err, ctx.err_msg);
  ff_plantar_grid_free(&g);
  tp_free(&t);
}

int main(void) {
  midstance();
  toe_off();
  broken_arch();
  narrow_arch();
  ramp();
  missing_region();
  return fails ? 1 : 0;
}
