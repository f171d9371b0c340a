/* A lab's scan set made from the project's own bones (issue 10, items 1, 5 and 6): the default
 * tarsals and metatarsals without their toes, grown outwards by 0.6 mm and each surface split
 * 1 -> 16 (the calcaneus 1 -> 64: about 290 000 triangles in all) so that every joint space narrows to 0.7-1.2 mm
 * (the default's are 1.9-2.4 mm), turned, moved and written in metres as binary STL under scanner
 * names (Calcaneus.stl, MT1.stl, ...), with a tibia and a fibula beside them. From that folder,
 * with no hand-written coordinate:
 *  - footfe model --scale 1000 writes the model: 12 bones, the tibia and fibula listed as not
 *    used, 0 errors, every attachment point moved onto its bone within 1 mm on the last step;
 *  - footfe check passes (its wall time printed, not asserted): in particular it counts no
 *    self-crossing in the rounding of the split, nearly coplanar triangles, which single precision
 *    a metre from the origin puts 1e-4 mm off their planes;
 *  - footfe mesh at the default h = 2 gives every articulation its cartilage layer and every bone
 *    one piece (time printed).
 * The slow variant (test_foot_model_scan_stand.c) adds the standing step at h = 3 (600 N) and
 * footfe solve: converged, the supports carrying the 600 N to 1e-6 of it.
 * ctest-label: unit
 * ctest-timeout: 900 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"
#include "footfe/foot.h"
#include "footfe/mesh.h"

#ifndef FF_SCAN_STAND
#define FF_SCAN_STAND 0
#endif

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static int cmp_u64(const void *a, const void *b) {
  const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return (x > y) - (x < y);
}

/* Each triangle into four by its edges' midpoints (shared along an edge: the surface stays closed). */
static int split4(ff_surface *s) {
  const size_t ne = 3 * (size_t)s->ntri;
  uint64_t *key = malloc(ne * sizeof(uint64_t));
  if (!key) return -1;
  for (int t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++) {
      uint64_t a = (uint64_t)s->tri[3 * t + e], b = (uint64_t)s->tri[3 * t + (e + 1) % 3];
      key[3 * t + e] = a < b ? a << 32 | b : b << 32 | a;
    }
  qsort(key, ne, sizeof(uint64_t), cmp_u64);
  size_t nu = 0;
  for (size_t k = 0; k < ne; k++)
    if (nu == 0 || key[k] != key[nu - 1]) key[nu++] = key[k];
  const int nv = s->nvert + (int)nu;
  double *x = realloc(s->x, 3 * (size_t)nv * sizeof(double));
  int *tri = malloc(12 * (size_t)s->ntri * sizeof(int));
  if (!x || !tri) return -1;
  s->x = x;
  for (size_t k = 0; k < nu; k++) {
    const int a = (int)(key[k] >> 32), b = (int)(key[k] & 0xffffffffu);
    for (int d = 0; d < 3; d++) x[3 * (s->nvert + k) + d] = 0.5 * (x[3 * a + d] + x[3 * b + d]);
  }
  for (int t = 0; t < s->ntri; t++) {
    int v[3], m[3];
    for (int e = 0; e < 3; e++) {
      v[e] = s->tri[3 * t + e];
      uint64_t a = (uint64_t)v[e], b = (uint64_t)s->tri[3 * t + (e + 1) % 3], k = a < b ? a << 32 | b : b << 32 | a;
      const uint64_t *f = bsearch(&k, key, nu, sizeof(uint64_t), cmp_u64);
      m[e] = s->nvert + (int)(f - key);
    }
    const int q[12] = {v[0], m[0], m[2], m[0], v[1], m[1], m[2], m[1], v[2], m[0], m[1], m[2]};
    memcpy(tri + 12 * t, q, sizeof(q));
  }
  free(s->tri);
  s->tri = tri;
  s->nvert = nv;
  s->ntri *= 4;
  free(key);
  return 0;
}

/* Every vertex moved by d along its normal (the area-weighted mean of its triangles'). */
static int grow(ff_surface *s, double d) {
  double *n = calloc(3 * (size_t)s->nvert, sizeof(double));
  if (!n) return -1;
  for (int t = 0; t < s->ntri; t++) {
    const double *a = s->x + 3 * s->tri[3 * t], *b = s->x + 3 * s->tri[3 * t + 1], *c = s->x + 3 * s->tri[3 * t + 2];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double f[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < 3; i++) n[3 * s->tri[3 * t + k] + i] += f[i];
  }
  for (int v = 0; v < s->nvert; v++) {
    const double *q = n + 3 * v, l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    if (l > 0)
      for (int i = 0; i < 3; i++) s->x[3 * v + i] += d * q[i] / l;
  }
  free(n);
  return 0;
}

/* Binary STL of x' = R x / 1000 + t (metres). */
static int write_stl(const char *path, const ff_surface *s, const double R[9], const double t[3]) {
  FILE *f = fopen(path, "wb");
  if (!f) return -1;
  char head[80] = "footfe test: a scan in metres";
  fwrite(head, 1, 80, f);
  uint32_t n = (uint32_t)s->ntri;
  fwrite(&n, 4, 1, f);
  for (int k = 0; k < s->ntri; k++) {
    float rec[12] = {0};
    for (int c = 0; c < 3; c++) {
      const double *p = s->x + 3 * s->tri[3 * k + c];
      for (int i = 0; i < 3; i++)
        rec[3 + 3 * c + i] = (float)((R[3 * i] * p[0] + R[3 * i + 1] * p[1] + R[3 * i + 2] * p[2]) / 1000.0 + t[i]);
    }
    uint16_t attr = 0;
    fwrite(rec, 4, 12, f);
    fwrite(&attr, 2, 1, f);
  }
  return fclose(f);
}

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  if (!exe) return 1;
  char tmp[256], path[1024], dir[600], cmd[4096], log[65536];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_scan")) return 1;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_foot t;
  snprintf(path, sizeof(path), "%s/meshes/foot.yaml", FF_SOURCE_DIR);
  if (ff_foot_read(path, &t, &ctx)) return 1;
  ff_surface *s = calloc((size_t)t.nbone, sizeof(*s));
  double T[12];
  if (ff_foot_import(&t, s, T, NULL, &ctx)) {
    fprintf(stderr, "%s\n", ctx.err_msg);
    return 1;
  }
  /* scanner names; the toes left out (a set without phalanges) */
  static const char *const scan_name[][2] = {
      {"calcaneus", "Calcaneus"}, {"talus", "Talus"}, {"navicular", "Navicular"}, {"cuboid", "Cuboid"},
      {"cuneiform_medial", "Medial_Cuneiform"}, {"cuneiform_intermediate", "Intermediate_Cuneiform"},
      {"cuneiform_lateral", "Lateral_Cuneiform"}, {"metatarsal_1", "MT1"}, {"metatarsal_2", "MT2"},
      {"metatarsal_3", "MT3"}, {"metatarsal_4", "MT4"}, {"metatarsal_5", "MT5"}};
  snprintf(dir, sizeof(dir), "%s/scan", tmp);
  snprintf(cmd, sizeof(cmd), "mkdir -p '%s'", dir);
  tu_run(cmd);
  /* the scanner's frame: turned 0.4 rad about an oblique axis, moved, in metres */
  const double a = 0.4, k[3] = {0.48, 0.6, 0.64}; /* unit */
  const double K[9] = {0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0}; /* [k]x */
  double R[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) R[3 * i + j] = cos(a) * (i == j) + (1 - cos(a)) * k[i] * k[j] + sin(a) * K[3 * i + j];
  const double tr[3] = {0.12, -0.35, 1.04};
  long ntri = 0;
  for (size_t q = 0; q < sizeof(scan_name) / sizeof(scan_name[0]); q++) {
    const int b = ff_foot_find_bone(&t, scan_name[q][0]);
    /* grown first (on the coarse surface, whose normals vary slowly), then split: twice, the
     * calcaneus three times (the largest bone of a scan is the most finely triangulated) */
    if (b < 0 || grow(&s[b], 0.6) || split4(&s[b]) || split4(&s[b]) || (q == 0 && split4(&s[b]))) return 1;
    snprintf(path, sizeof(path), "%s/%s.stl", dir, scan_name[q][1]);
    CHECK(write_stl(path, &s[b], R, tr) == 0, "%s not written", path);
    ntri += s[b].ntri;
  }
  /* a tibia and a fibula above the talus (boxes; not used) */
  const char *extra[2] = {"Tibia", "Fibula"};
  for (int e = 0; e < 2; e++) {
    ff_surface box;
    const double lo[3] = {40.0 + 20 * e, -20.0 - 25 * e, 120}, hi[3] = {70.0 + 20 * e, 10.0 - 25 * e, 200};
    if (ff_surface_make_box(&box, lo, hi, &ctx)) return 1;
    snprintf(path, sizeof(path), "%s/%s.stl", dir, extra[e]);
    write_stl(path, &box, R, tr);
    ff_surface_free(&box);
  }
  printf("the scan set: 12 bones, %ld triangles, joint spaces narrowed by 1.2 mm, in metres\n", ntri);
  CHECK(ntri > 250000, "only %ld triangles", ntri);

  /* footfe model */
  double t_model, t_check, t_mesh;
  snprintf(path, sizeof(path), "%s/model.log", tmp);
  snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' model scan -o scan.yaml --scale 1000", tmp, exe);
  int rc = tu_run_log(cmd, path, log, sizeof(log), &t_model);
  printf("%s", log);
  CHECK(rc == 0 && strstr(log, "0 errors") && strstr(log, ": 12 bones (no file for toe_1, toe_2, toe_3, toe_4, toe_5)") &&
            strstr(log, "not used (no bone of the template has their names): Fibula.stl, Tibia.stl"),
        "footfe model on the scan set: exit %d\n%s", rc, log);
  const double most = tu_number_after(log, "at most ");
  CHECK(most < 1.0, "an attachment point stepped %.2f mm onto its bone", most);

  /* footfe check */
  snprintf(path, sizeof(path), "%s/check.log", tmp);
  snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' check scan.yaml", tmp, exe);
  rc = tu_run_log(cmd, path, log, sizeof(log), &t_check);
  const double narrowest = tu_number_after(log, "(narrowest ");
  CHECK(rc == 0 && strstr(log, " 0 errors") && narrowest > 0.5 && narrowest < 1.0,
        "footfe check on the scan model: exit %d, narrowest joint space %.2f mm\n%s", rc, narrowest, log);

  /* footfe mesh at the default h */
  snprintf(path, sizeof(path), "%s/mesh.log", tmp);
  snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' mesh scan.yaml -o mesh2 --h 2", tmp, exe);
  rc = tu_run_log(cmd, path, log, sizeof(log), &t_mesh);
  ff_foot m;
  ff_foot_init(&m);
  snprintf(path, sizeof(path), "%s/scan.yaml", tmp);
  int nart = ff_foot_read(path, &m, &ctx) == FF_OK ? m.nart : -1;
  char want[64];
  snprintf(want, sizeof(want), "hex8 in %d layers", nart);
  CHECK(rc == 0 && nart > 0 && strstr(log, want) && !strstr(log, "pieces in the mesh"),
        "footfe mesh --h 2 on the scan model (%d articulations): exit %d\n%s", nart, rc, log);
  printf("%ld triangles: footfe model %.2f s, footfe check %.2f s (narrowest joint space %.2f mm), footfe mesh --h 2 %.2f s "
         "(wall, this machine)\n",
         ntri, t_model, t_check, narrowest, t_mesh);
  ff_foot_free(&m);

  if (FF_SCAN_STAND) {
    snprintf(cmd, sizeof(cmd),
             "cd '%s' && '%s' mesh scan.yaml -o stand --h 3 --stand 600 > stand_mesh.log 2>&1 && '%s' solve stand/mesh.inp "
             "-o stand/solve > solve.log 2>&1",
             tmp, exe, exe);
    rc = tu_run(cmd);
    snprintf(path, sizeof(path), "%s/solve.log", tmp);
    tu_read_text(path, log, sizeof(log));
    printf("%s", log);
    CHECK(rc == 0 && strstr(log, "converged:"), "the scan model stood on 600 N at h = 3: exit %d\n%s", rc, log);
    snprintf(path, sizeof(path), "%s/stand/solve/nodes.csv", tmp);
    double r[3];
    const int n = tu_support_reaction(path, r);
    CHECK(n > 0 && fabs(r[2] - 600) < 6e-4 && fabs(r[0]) < 6e-4 && fabs(r[1]) < 6e-4,
          "the supports carry (%.6g, %.6g, %.6g) N over %d nodes, expected (0, 0, 600)", r[0], r[1], r[2], n);
    printf("stood on 600 N: supports (%.3g, %.3g, %.9g) N\n", r[0], r[1], r[2]);
  }
  for (int b = 0; b < t.nbone; b++) ff_surface_free(&s[b]);
  free(s);
  ff_foot_free(&t);
  if (!fails && !getenv("FF_TEST_KEEP")) tu_rmrf(tmp);
  else printf("kept %s\n", tmp);
  return fails ? 1 : 0;
}
