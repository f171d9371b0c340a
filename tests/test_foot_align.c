/* The automatic alignment of a scan (issue 10, item 2; model file `scan: {transform: auto}`):
 * it depends on the bones' shapes only. The default bones given in another frame (turned by
 * 63 deg about an oblique axis, moved, in metres with `scan: scale: 1000`) and as a left foot
 * (the same, mirrored) come out where the default bones themselves come out, every vertex of every
 * bone within 1e-6 mm; the left foot is reported mirrored; the heel pad under the lowest bone is
 * the model's thickness_heel; the calcaneus' and first metatarsal's angles to the ground are the
 * same in the three, the first metatarsal's within the radiographic norm of its declination
 * (15-25 deg; the calcaneus' long axis is not the radiographic inclination, which takes the plantar
 * tangent, so it is only reported).
 * ctest-label: unit */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"
#include "footfe/foot.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* The default model with absolute file names, each bone given per-bone `extra` (or none), and
 * the scan line. */
static int write_model(const char *path, const char *extra, const char *scan) {
  static char text[1 << 16], out[1 << 17];
  char src[1024];
  snprintf(src, sizeof(src), "%s/meshes/foot.yaml", FF_SOURCE_DIR);
  if (!tu_read_text(src, text, sizeof(text))) return -1;
  size_t o = 0;
  for (const char *p = text; *p;) {
    const char *f = strstr(p, "file: "), *sc = strstr(p, "scale: 1.0}");
    if (!f || !sc) {
      o += (size_t)snprintf(out + o, sizeof(out) - o, "%s", p);
      break;
    }
    o += (size_t)snprintf(out + o, sizeof(out) - o, "%.*sfile: %s/meshes/%.*s%s}", (int)(f - p), p, FF_SOURCE_DIR,
                          (int)(sc - f - 6), f + 6, extra);
    p = sc + strlen("scale: 1.0}");
  }
  snprintf(out + o, sizeof(out) - o, "%s\n", scan);
  return tu_write_text(path, out);
}

static int import(const char *path, ff_foot *f, ff_surface *s, ff_foot_alignment *al) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  double T[12];
  if (ff_foot_read(path, f, &ctx) || ff_foot_import(f, s, T, al, &ctx)) {
    fprintf(stderr, "%s: %s\n", path, ctx.err_msg);
    return -1;
  }
  return 0;
}

int main(void) {
  char tmp[256], p0[512], p1[512], p2[512];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_align")) return 1;
  snprintf(p0, sizeof(p0), "%s/base.yaml", tmp);
  snprintf(p1, sizeof(p1), "%s/moved.yaml", tmp);
  snprintf(p2, sizeof(p2), "%s/left.yaml", tmp);
  /* a rotation by 1.1 rad about (0.3, -0.5, 0.8), in metres (x 0.001), moved by (0.12, -0.34, 0.055) m */
  double ax[3] = {0.3, -0.5, 0.8}, n = sqrt(0.98), c = cos(1.1), s = sin(1.1), C = 1 - c, R[9];
  for (int i = 0; i < 3; i++) ax[i] /= n;
  const double x = ax[0], y = ax[1], z = ax[2];
  const double Rv[9] = {c + x * x * C, x * y * C - z * s, x * z * C + y * s, y * x * C + z * s, c + y * y * C,
                        y * z * C - x * s, z * x * C - y * s, z * y * C + x * s, c + z * z * C};
  memcpy(R, Rv, sizeof(R));
  char moved[1024], left[1024];
  snprintf(moved, sizeof(moved),
           "scale: 0.001, transform: [[%.17g, %.17g, %.17g, 0.12], [%.17g, %.17g, %.17g, -0.34], [%.17g, %.17g, %.17g, 0.055]]",
           R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]);
  snprintf(left, sizeof(left),
           "scale: 0.001, transform: [[%.17g, %.17g, %.17g, 0.12], [%.17g, %.17g, %.17g, -0.34], [%.17g, %.17g, %.17g, 0.055]]",
           R[0], -R[1], R[2], R[3], -R[4], R[5], R[6], -R[7], R[8]);
  CHECK(!write_model(p0, "scale: 1.0", "scan: {transform: auto}") &&
            !write_model(p1, moved, "scan: {scale: 1000, transform: auto}") &&
            !write_model(p2, left, "scan: {scale: 1000, transform: auto}"),
        "could not write the models");
  ff_foot f[3];
  ff_surface *sf[3];
  ff_foot_alignment al[3];
  const char *paths[3] = {p0, p1, p2};
  int ok = 1;
  for (int k = 0; k < 3; k++) {
    ff_foot_init(&f[k]);
    sf[k] = calloc(32, sizeof(ff_surface));
    ok &= import(paths[k], &f[k], sf[k], &al[k]) == 0;
  }
  CHECK(ok, "import failed");
  if (ok) {
    for (int k = 1; k < 3; k++) {
      double worst = 0;
      for (int b = 0; b < f[0].nbone; b++) {
        CHECK(sf[k][b].nvert == sf[0][b].nvert, "bone %d: %d vertices, %d", b, sf[k][b].nvert, sf[0][b].nvert);
        for (int v = 0; v < 3 * sf[0][b].nvert && sf[k][b].nvert == sf[0][b].nvert; v++)
          worst = fmax(worst, fabs(sf[k][b].x[v] - sf[0][b].x[v]));
      }
      CHECK(worst < 1e-6, "%s: aligned bones %.3g mm from the default's aligned bones", paths[k], worst);
      CHECK(fabs(al[k].calcaneal_pitch_deg - al[0].calcaneal_pitch_deg) < 1e-6 &&
                fabs(al[k].mt1_declination_deg - al[0].mt1_declination_deg) < 1e-6,
            "%s: angles %.6f, %.6f against %.6f, %.6f", paths[k], al[k].calcaneal_pitch_deg, al[k].mt1_declination_deg,
            al[0].calcaneal_pitch_deg, al[0].mt1_declination_deg);
      printf("%s: aligned within %.2g mm of the default's\n", k == 1 ? "turned, moved, in metres" : "as a left foot", worst);
    }
    CHECK(!al[0].mirrored && !al[1].mirrored && al[2].mirrored, "mirrored: %d %d %d (expected 0 0 1)", al[0].mirrored,
          al[1].mirrored, al[2].mirrored);
    double zmin = HUGE_VAL;
    for (int b = 0; b < f[0].nbone; b++)
      for (int v = 0; v < sf[0][b].nvert; v++) zmin = fmin(zmin, sf[0][b].x[3 * v + 2]);
    CHECK(fabs(zmin - f[0].fat.thickness_heel) < 1e-9, "the lowest bone point stands %.6f mm above the ground, expected %g",
          zmin, f[0].fat.thickness_heel);
    CHECK(al[0].mt1_declination_deg > 15 && al[0].mt1_declination_deg < 25, "first metatarsal declination %.1f deg",
          al[0].mt1_declination_deg);
    printf("calcaneus' long axis %.1f deg to the ground, first metatarsal declination %.1f deg\n", al[0].calcaneal_pitch_deg,
           al[0].mt1_declination_deg);
  }
  for (int k = 0; k < 3; k++) {
    for (int b = 0; b < f[k].nbone; b++) ff_surface_free(&sf[k][b]);
    free(sf[k]);
    ff_foot_free(&f[k]);
  }
  tu_rmrf(tmp);
  return fails ? 1 : 0;
}
