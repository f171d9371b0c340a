/* ff_model_check_elements: distorted but valid elements pass (aspect ratio 1e5, a 10 degree
 * corner, a tapered element, a cube perturbed by a tenth of its edge at every node, a 1 um
 * cube 1 m from the origin, a sheared element just above the tolerance); inverted (mirrored,
 * one corner), flat, folded, repeated-node, coincident-node, out-of-range and non-finite
 * elements and zero-length rods are FF_ERR_INPUT naming the element and what is wrong, with
 * the line when lines are given; so are elements too large or too small for det J in double
 * precision. ff_solve checks a model built in code the same way.
 * ctest-label: unit */
#include "ff_test_model.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* One unit cube, element 1, with node index k (id k + 1) at corner k of the C3D8 order;
 * material 0 bone-like. */
static void cube(ff_model *m) {
  static const double X[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  tm_box(m, 1, 1, 1, 1.0, 1.0, 1.0);
  memcpy(m->x, X, sizeof(X));
  for (int k = 0; k < 8; k++) m->hex[k] = k;
  tm_material(m, "bone", "svk", "E=7300, nu=0.3", "linear", "E=7300");
}

static void set_node(ff_model *m, int n, double x, double y, double z) {
  m->x[3 * n] = x;
  m->x[3 * n + 1] = y;
  m->x[3 * n + 2] = z;
}

static void expect_ok(ff_model *m, const char *what) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int err = ff_model_check_elements(m, NULL, NULL, &ctx);
  CHECK(err == FF_OK, "%s: expected to pass, got %d: %s", what, err, ctx.err_msg);
  ff_model_free(m);
}

/* FF_ERR_INPUT with a message that begins with want_start and contains want. */
static void expect_bad(ff_model *m, const int *lines, const char *want_start, const char *want, const char *what) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int err = ff_model_check_elements(m, lines, lines, &ctx);
  CHECK(err == FF_ERR_INPUT && strncmp(ctx.err_msg, want_start, strlen(want_start)) == 0 && strstr(ctx.err_msg, want),
        "%s: expected FF_ERR_INPUT '%s...%s', got %d: %s", what, want_start, want, err, ctx.err_msg);
  ff_model_free(m);
}

static void valid_elements(void) {
  ff_model m;
  /* A rectangular box of aspect ratio 1e5: scaled Jacobian 1 everywhere. */
  tm_box(&m, 1, 1, 1, 1e-3, 10.0, 100.0);
  expect_ok(&m, "box 0.001 x 10 x 100");
  /* A parallelepiped with a 10 degree angle between two edges: s = sin(10 deg) = 0.17. */
  cube(&m);
  double c = cos(10 * M_PI / 180), s = sin(10 * M_PI / 180);
  for (int n = 0; n < 8; n++) {
    double y = m.x[3 * n + 1];
    m.x[3 * n] += c * y;
    m.x[3 * n + 1] = s * y;
  }
  expect_ok(&m, "10 degree parallelepiped");
  /* Tapered: the top face shrunk to a tenth, centred. */
  cube(&m);
  for (int n = 4; n < 8; n++)
    for (int i = 0; i < 2; i++) m.x[3 * n + i] = 0.45 + 0.1 * m.x[3 * n + i];
  expect_ok(&m, "tapered to a tenth");
  /* Every coordinate of every node moved by +-0.1 of the edge (200 pseudo-random sign patterns
   * of the 2^24). Every column of J at any point is an average of four parallel edges, so
   * J = I + P with |P_ij| <= 0.2, ||P||_2 <= ||P||_F <= 0.6 < 1: det J > 0 for certain, and
   * the smallest scaled Jacobian is far above the tolerance. */
  unsigned long long seed = 88172645463325252ull;
  for (int t = 0; t < 200; t++) {
    cube(&m);
    for (int k = 0; k < 24; k++) {
      seed ^= seed << 13;
      seed ^= seed >> 7;
      seed ^= seed << 17;
      m.x[k] += (seed & 1) ? 0.1 : -0.1;
    }
    expect_ok(&m, "cube perturbed by a tenth of its edge");
  }
  /* A 1 um cube 1 m from the origin: rounding of its coordinates is 1e-10 of its size. */
  tm_box(&m, 1, 1, 1, 1e-3, 1e-3, 1e-3);
  for (int n = 0; n < 8; n++) m.x[3 * n] += 1000.0;
  expect_ok(&m, "1 um cube at x = 1 m");
  /* The top face lowered to height h and shifted by 0.5 along x: the third edge (0.5, 0, h)
   * gives s = h / sqrt(0.25 + h^2) = 2h; h = 1e-5 (s = 2e-5) passes FF_MODEL_SHAPE_TOL = 1e-6,
   * h = 1e-7 (s = 2e-7) fails it. */
  for (int pass = 0; pass < 2; pass++) {
    double h = pass ? 1e-7 : 1e-5;
    cube(&m);
    for (int n = 4; n < 8; n++) set_node(&m, n, m.x[3 * n] + 0.5, m.x[3 * n + 1], h);
    if (pass)
      expect_bad(&m, NULL, "test model: element 1 has zero or near-zero volume", "expected above 1e-06", "sheared to 1e-7");
    else
      expect_ok(&m, "sheared to 1e-5");
  }
}

/* A perfect cube whose det J (size^3 / 8 mm^3) double precision cannot hold or invert: size
 * 1e200 (det J overflows) and 1e-200 (underflows) fail, 1e90 and 1e-90 pass; likewise a rod of
 * length 1e-200 mm (its square underflows) in a model of that size. */
static void magnitudes(void) {
  ff_model m;
  const double sizes[4] = {1e200, 1e-200, 1e90, 1e-90};
  for (int k = 0; k < 4; k++) {
    cube(&m);
    for (int i = 0; i < 24; i++) m.x[i] *= sizes[k];
    if (k < 2)
      expect_bad(&m, NULL, "test model: element 1 has det J = ", "cannot invert in double precision", "cube of 1e+-200 mm");
    else
      expect_ok(&m, "cube of 1e+-90 mm");
  }
  cube(&m);
  int pair[2] = {0, 1};
  tm_rods(&m, 1, pair, 0, 1.0);
  m.nhex = 0;
  for (int i = 0; i < 24; i++) m.x[i] *= 1e-200;
  expect_bad(&m, NULL, "test model: element 100001 (T3D2) is 1e-200 mm long", "cannot hold", "rod of 1e-200 mm");
}

static void bad_hexes(void) {
  ff_model m;
  int lines[1] = {42};
  cube(&m);
  static const int swapped[8] = {4, 5, 6, 7, 0, 1, 2, 3}; /* the two faces swapped */
  memcpy(m.hex, swapped, sizeof(swapped));
  expect_bad(&m, lines, "test model:42: element 1 is inverted", "at all 8 corners and 8 Gauss points", "faces swapped");
  cube(&m);
  for (int n = 0; n < 8; n++) m.x[3 * n] = -m.x[3 * n];
  expect_bad(&m, NULL, "test model: element 1 is inverted", "node order is mirrored", "mirrored in x");
  /* Node 7 (1,1,1) pushed through to (0.2,0.2,0.2): its corner folds. */
  cube(&m);
  set_node(&m, 6, 0.2, 0.2, 0.2);
  expect_bad(&m, NULL, "test model: element 1 is inverted: det J < 0 at the corner at node 7", "expected det J > 0", "one corner");
  /* Flat: the top face in the bottom plane, shrunk so that no two nodes meet. */
  cube(&m);
  for (int n = 4; n < 8; n++) set_node(&m, n, 0.25 + 0.5 * m.x[3 * n], 0.25 + 0.5 * m.x[3 * n + 1], 0.0);
  expect_bad(&m, NULL, "test model: element 1 has zero or near-zero volume", "(0 mm^3", "flat");
  /* The top face collapsed onto the line y = 0.5 with distinct nodes: det J = 0 at its corners. */
  cube(&m);
  set_node(&m, 4, 0.0, 0.5, 1.0);
  set_node(&m, 5, 1.0, 0.5, 1.0);
  set_node(&m, 6, 0.9, 0.5, 1.0);
  set_node(&m, 7, 0.1, 0.5, 1.0);
  expect_bad(&m, NULL, "test model: element 1 is degenerate: det J = 0 at the corner at node 5", "a collapsed edge or face",
             "face collapsed to a line");
  cube(&m);
  m.hex[7] = m.hex[6];
  expect_bad(&m, NULL, "test model: element 1 is degenerate: node 7 appears twice", "(positions 7 and 8)", "repeated node");
  cube(&m);
  set_node(&m, 7, 1.0, 1.0, 1.0);
  expect_bad(&m, NULL, "test model: element 1 is degenerate: nodes 7 and 8 (positions 7 and 8) are at the same point", "", "coincident");
  cube(&m);
  m.hex[3] = 8;
  expect_bad(&m, NULL, "test model: element 1 refers to node index 8", "expected 0 to 7", "index out of range");
  cube(&m);
  m.x[5] = NAN;
  expect_bad(&m, NULL, "test model: element 1 has node 2 at a non-finite point", "", "NaN coordinate");
}

static void rods(void) {
  ff_model m;
  int lines[1] = {7};
  /* Model size sqrt(3) mm: a rod of 1e-6 of it is too short, one of 2e-6 passes. */
  for (int pass = 0; pass < 2; pass++) {
    cube(&m);
    int pair[2] = {0, 6};
    tm_rods(&m, 1, pair, 0, 1.0);
    double len = (pass ? 2e-6 : 1e-6) * sqrt(3.0);
    set_node(&m, 6, len, 0.0, 0.0); /* spoils the hex, which is checked first: drop it */
    m.nhex = 0;
    if (pass)
      expect_ok(&m, "rod of 2e-6 of the model size");
    else
      expect_bad(&m, lines, "test model:7: element 100001 (T3D2) has zero length", "of the model's size", "zero-length rod");
  }
  cube(&m);
  int same[2] = {3, 3};
  tm_rods(&m, 1, same, 0, 1.0);
  expect_bad(&m, NULL, "test model: element 100001 (T3D2) has the same node 4 at both ends", "", "rod on one node");
}

/* ff_solve refuses a model built in code with an inverted element, as an input error. */
static void solve_checks(void) {
  ff_model m;
  cube(&m);
  for (int n = 0; n < 8; n++) m.x[3 * n + 2] = -m.x[3 * n + 2];
  int st = tm_step(&m, 1, 1.0, 1e-5);
  for (int n = 0; n < 4; n++)
    for (int d = 0; d < 3; d++) tm_fix(&m, st, n, d, 0.0);
  tm_load(&m, st, 4, 2, -1.0);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_result r;
  TM_OK(&ctx, ff_result_alloc(&r, &m, &ctx));
  ff_solve_stats stats;
  int err = ff_solve(&m, NULL, &r, &stats, &ctx);
  CHECK(err == FF_ERR_INPUT && strstr(ctx.err_msg, "test model: element 1 is inverted"), "ff_solve: %d %s", err, ctx.err_msg);
  ff_solve_stats_free(&stats);
  ff_result_free(&r);
  ff_model_free(&m);
}

int main(void) {
  valid_elements();
  bad_hexes();
  magnitudes();
  rods();
  solve_checks();
  if (fails) fprintf(stderr, "%d check(s) failed\n", fails);
  return fails ? 1 : 0;
}
