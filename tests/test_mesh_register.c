/* Deformable registration (ff_surface_register, issue 10 item 3), against closed forms:
 * *  - a surface onto itself: the warp is the identity to 1e-12 mm (on and off the surface);
 *  - a sphere of radius 10 mm (icosphere, 1280 triangles) onto the ellipsoid with semi-axes
 *    12, 10, 8 mm (the same icosphere stretched): the symmetric surface distance falls from about
 *    1 mm to under 0.05 mm, and the six poles, which the problem's symmetry pins (no slide along
 *    the surface there), land on the ellipsoid's within 0.1 mm; the warp of the centre stays at
 *    the centre within 0.1 mm;
 *  - the same with the target 20 times finer (20480 triangles: its samples thinned to the cap)
 *    gives the same poles within 0.1 mm.
 * ctest-label: verification */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "ff_test_util.h"
#include "footfe/mesh.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const double AX[3] = {12, 10, 8};

static void stretch(ff_surface *s) {
  for (int v = 0; v < s->nvert; v++)
    for (int k = 0; k < 3; k++) s->x[3 * v + k] *= AX[k] / 10.0;
}

/* The six poles of the sphere of radius 10 against the ellipsoid's: the largest miss (mm). */
static double poles(const ff_warp *w) {
  double worst = 0;
  for (int k = 0; k < 3; k++)
    for (int sg = -1; sg <= 1; sg += 2) {
      double p[3] = {0, 0, 0}, q[3], e[3] = {0, 0, 0};
      p[k] = 10.0 * sg, e[k] = AX[k] * sg;
      ff_warp_apply(w, p, q);
      worst = fmax(worst, sqrt((q[0] - e[0]) * (q[0] - e[0]) + (q[1] - e[1]) * (q[1] - e[1]) + (q[2] - e[2]) * (q[2] - e[2])));
    }
  return worst;
}

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  const double c0[3] = {0, 0, 0};
  ff_surface sph, ell, fine;
  if (ff_surface_make_sphere(&sph, c0, 10.0, 3, &ctx) || ff_surface_make_sphere(&ell, c0, 10.0, 3, &ctx) ||
      ff_surface_make_sphere(&fine, c0, 10.0, 5, &ctx)) {
    fprintf(stderr, "%s\n", ctx.err_msg);
    return 1;
  }
  stretch(&ell);
  stretch(&fine);
  /* 1. onto itself */
  ff_warp w;
  ff_register_report rr;
  if (ff_surface_register(&sph, &sph, &w, &rr, &ctx)) {
    fprintf(stderr, "%s\n", ctx.err_msg);
    return 1;
  }
  double id = 0;
  const double off[3][3] = {{0, 0, 0}, {3, -4, 11}, {25, 1, -2}};
  for (int v = 0; v < sph.nvert + 3; v++) {
    const double *p = v < sph.nvert ? sph.x + 3 * v : off[v - sph.nvert];
    double q[3];
    ff_warp_apply(&w, p, q);
    for (int k = 0; k < 3; k++) id = fmax(id, fabs(q[k] - p[k]));
  }
  CHECK(id < 1e-12 && rr.after_max < 1e-9, "a sphere onto itself: the warp moves a point by %.3g mm", id);
  printf("onto itself: identity to %.2g mm\n", id);
  ff_warp_free(&w);
  /* 2. onto the ellipsoid */
  if (ff_surface_register(&sph, &ell, &w, &rr, &ctx)) {
    fprintf(stderr, "%s\n", ctx.err_msg);
    return 1;
  }
  double pw = poles(&w), cen[3];
  ff_warp_apply(&w, c0, cen);
  const double cd = sqrt(cen[0] * cen[0] + cen[1] * cen[1] + cen[2] * cen[2]);
  CHECK(rr.before_mean > 0.5 && rr.after_mean < 0.05 && pw < 0.1 && cd < 0.1,
        "sphere onto ellipsoid: distance %.3f -> %.3f mm, poles off by %.3f mm, centre by %.3f mm", rr.before_mean,
        rr.after_mean, pw, cd);
  printf("sphere onto the ellipsoid 12 x 10 x 8: surface distance %.3f -> %.4f mm (at most %.3f), poles within %.4f mm, "
         "centre %.4f mm, %d iterations\n",
         rr.before_mean, rr.after_mean, rr.after_max, pw, cd, rr.iterations);
  ff_warp_free(&w);
  /* 3. onto a finer ellipsoid */
  if (ff_surface_register(&sph, &fine, &w, &rr, &ctx)) {
    fprintf(stderr, "%s\n", ctx.err_msg);
    return 1;
  }
  double pf = poles(&w);
  CHECK(rr.after_mean < 0.05 && pf < 0.1, "sphere onto the fine ellipsoid: distance %.3f mm, poles off by %.3f mm",
        rr.after_mean, pf);
  printf("onto the ellipsoid of %d triangles: surface distance %.4f mm, poles within %.4f mm\n", fine.ntri, rr.after_mean, pf);
  ff_warp_free(&w);
  ff_surface_free(&sph);
  ff_surface_free(&ell);
  ff_surface_free(&fine);
  return fails ? 1 : 0;
}
