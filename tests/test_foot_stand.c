/* ctest-label: slow */
/* ctest-timeout: 7200 */
/* The standing example end to end through the command line (docs/pipeline.md):
 *   footfe mesh meshes/foot.yaml -o DIR --stand 600
 *   footfe solve DIR/mesh.inp -o DIR/solve
 * must converge (exit 0, summary.json "converged": true); the vertical reactions of the plantar
 * skin (rfz of the z = 0 nodes in nodes.csv) must sum to 600 N within 1e-6 relative, those of all
 * other nodes (the trochlea is held in x and y only) to 0, and the horizontal reactions of the
 * ground and the mortise must cancel (1e-6 of 600 N); every tissue must carry stress: the
 * largest element von Mises stress of bone, cartilage and fat pad above 1e-6 MPa and some
 * ligament rod in tension. On failure the reason and load factor from summary.json are
 * printed and the directory is kept. Optional argument: extra options for `footfe mesh`
 * (e.g. "--h 3"). Skipped (77) without the footfe program. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "ff_test_util.h"
#ifdef STAND_GOLDEN
#include "stand_figures.h"
#endif


int main(int argc, char **argv) {
  const char *src = getenv("FF_SOURCE_DIR"), *exe = getenv("FF_FOOTFE");
  if (!src) src = FF_SOURCE_DIR;
  if (!exe || access(exe, X_OK) != 0) {
    printf("test_foot_stand: skipped: FF_FOOTFE does not name the footfe program\n");
    return 77;
  }
  char dir[] = "/tmp/footfe_stand_XXXXXX", cmd[4096], path[512];
  if (!mkdtemp(dir)) {
    fprintf(stderr, "test_foot_stand: cannot create a temporary directory\n");
    return 1;
  }
  int fail = 0;
  snprintf(cmd, sizeof(cmd), "%s mesh %s/meshes/foot.yaml -o %s --stand 600 --quiet %s > %s/mesh.log 2>&1", exe, src,
           dir, argc > 1 ? argv[1] : "", dir);
  int rc = system(cmd);
  if (rc != 0) {
    fprintf(stderr, "test_foot_stand: footfe mesh failed (status %d), see %s/mesh.log\n", rc, dir);
    return 1;
  }
  snprintf(cmd, sizeof(cmd), "%s solve %s/mesh.inp -o %s/solve --no-series > %s/solve.log 2>&1", exe, dir, dir, dir);
  rc = system(cmd);
  snprintf(path, sizeof(path), "%s/solve/summary.json", dir);
  char *js = tu_slurp(path, NULL);
  cJSON *sum = js ? cJSON_Parse(js) : NULL;
  free(js);
  const cJSON *conv = sum ? cJSON_GetObjectItem(sum, "converged") : NULL;
  if (rc != 0 || !cJSON_IsTrue(conv)) {
    const cJSON *reason = sum ? cJSON_GetObjectItem(sum, "reason") : NULL;
    const cJSON *msg = sum ? cJSON_GetObjectItem(sum, "message") : NULL;
    const cJSON *inc = sum ? cJSON_GetObjectItem(sum, "increments") : NULL;
    double reached = 0;
    int ninc = inc ? cJSON_GetArraySize(inc) : 0;
    if (ninc > 0) reached = cJSON_GetObjectItem(cJSON_GetArrayItem(inc, ninc - 1), "time")->valuedouble;
    fprintf(stderr, "test_foot_stand: the standing solve did not converge (status %d): %s: %s; last converged load "
            "factor %.4g (%d increments); see %s/solve.log\n",
            rc, reason && cJSON_IsString(reason) ? reason->valuestring : "?",
            msg && cJSON_IsString(msg) ? msg->valuestring : "?", reached, ninc, dir);
    cJSON_Delete(sum);
    return 1;
  }
  cJSON_Delete(sum);

  /* Reactions. The plantar skin is the mesh's z = 0 plane (PLANTAR_SKIN, test_foot_build);
   * the trochlea is held only in x and y, so the ground alone must carry the whole 600 N in z,
   * and the horizontal reactions (ground and mortise) must cancel. */
  snprintf(path, sizeof(path), "%s/solve/nodes.csv", dir);
  FILE *f = fopen(path, "r");
  char line[1024];
  double rz = 0, rz_other = 0, rx = 0, ry = 0, rh_abs = 0;
  if (!f || !fgets(line, sizeof(line), f)) fail = 1, fprintf(stderr, "test_foot_stand: cannot read %s\n", path);
  while (f && fgets(line, sizeof(line), f)) {
    double v[10];
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6, v + 7, v + 8,
               v + 9) == 10) {
      if (v[3] == 0.0) rz += v[9];
      else rz_other += v[9];
      rx += v[7], ry += v[8], rh_abs += fabs(v[7]) + fabs(v[8]);
    }
  }
  if (f) fclose(f);
  if (!(fabs(rz - 600.0) <= 600.0 * 1e-6)) {
    fprintf(stderr, "test_foot_stand: plantar vertical reactions sum to %.9g N (expected 600 within 1e-6 relative)\n",
            rz);
    fail = 1;
  }
  if (!(fabs(rz_other) <= 600.0 * 1e-6)) {
    fprintf(stderr, "test_foot_stand: %.6g N of vertical reaction off the ground (expected 0)\n", rz_other);
    fail = 1;
  }
  if (!(fabs(rx) <= 600.0 * 1e-6 && fabs(ry) <= 600.0 * 1e-6)) {
    fprintf(stderr, "test_foot_stand: horizontal reactions sum to (%.6g, %.6g) N (expected 0)\n", rx, ry);
    fail = 1;
  }
  /* Stress in every tissue. */
  snprintf(path, sizeof(path), "%s/solve/elements.csv", dir);
  f = fopen(path, "r");
  const char *tissue[4] = {"bone", "cartilage", "fat_pad", "ligament"};
  double vmax[4] = {0, 0, 0, 0}, rodmax = 0;
  if (!f || !fgets(line, sizeof(line), f)) fail = 1, fprintf(stderr, "test_foot_stand: cannot read %s\n", path);
  while (f && fgets(line, sizeof(line), f)) {
    char type[16], mat[64];
    int id;
    double vm;
    if (sscanf(line, "%d,%15[^,],%63[^,],%lf", &id, type, mat, &vm) == 4 && !strcmp(type, "C3D8")) {
      for (int k = 0; k < 3; k++)
        if (!strcmp(mat, tissue[k]) && vm > vmax[k]) vmax[k] = vm;
    } else if (!strncmp(type, "T3D2", 4) || strstr(line, ",T3D2,")) {
      const char *last = strrchr(line, ',');
      double fz = last ? atof(last + 1) : 0;
      if (fz > rodmax) rodmax = fz;
    }
  }
  if (f) fclose(f);
  for (int k = 0; k < 3; k++)
    if (!(vmax[k] > 1e-6)) {
      fprintf(stderr, "test_foot_stand: %s carries no stress (max von Mises %g MPa)\n", tissue[k], vmax[k]);
      fail = 1;
    }
  if (!(rodmax > 0)) {
    fprintf(stderr, "test_foot_stand: no ligament rod in tension\n");
    fail = 1;
  }
  if (getenv("FF_VERBOSE"))
    printf("plantar reactions %.9g N, horizontal sum (%.3g, %.3g) N, sum of |horizontal| %.4g N; max von Mises "
           "bone %.4g, cartilage %.4g, fat pad %.4g MPa; max rod force %.4g N\n",
           rz, rx, ry, rh_abs, vmax[0], vmax[1], vmax[2], rodmax);
#ifdef STAND_GOLDEN
  fail |= check_golden(dir);
#endif
  if (fail) {
    fprintf(stderr, "test_foot_stand: files kept in %s\n", dir);
    return 1;
  }
  snprintf(cmd, sizeof(cmd), "rm -rf %s", dir);
  if (system(cmd) != 0) fprintf(stderr, "test_foot_stand: could not remove %s\n", dir);
  return 0;
}
