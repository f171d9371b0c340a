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
#include "stand_figures.h"

/* Golden figures (stand_figures.h) of the standing solve: for the coarse run (h = 4,
 * test_foot_stand_coarse.c, which says where they come from and how the bands were chosen) and,
 * measured the same way on 2026-12-17 (footfe mesh meshes/foot.yaml --stand 600, footfe solve;
 * 2 threads; 193 iterations, 55 factorisations, 41 min on a machine shared with two other jobs),
 * for this test's default h = 2 run, with the same bands. FF_GOLDEN_PRINT=1 prints a run's figures
 * in the tables' form. */
#define GOLD_TOL 2e-3

#ifdef STAND_COARSE
static const struct {
  const char *bone;
  double max, p90; /* MPa */
} gold_bone[SF_MAX_BONES] = {
    {"calcaneus", 4.91214, 1.32698},
    {"talus", 2.64033, 1.44906},
    {"navicular", 1.76575, 0.525966},
    {"cuboid", 2.80236, 0.704838},
    {"cuneiform_medial", 0.394317, 0.252754},
    {"cuneiform_intermediate", 0.732089, 0.455049},
    {"cuneiform_lateral", 0.852896, 0.402593},
    {"metatarsal_1", 1.26762, 0.843179},
    {"metatarsal_2", 1.28964, 0.721304},
    {"metatarsal_3", 2.77026, 1.2644},
    {"metatarsal_4", 5.40398, 2.45281},
    {"metatarsal_5", 1.96896, 0.7397},
    {"toe_1", 1.31858, 0.291256},
    {"toe_2", 0.412696, 0.182443},
    {"toe_3", 0.462762, 0.149358},
    {"toe_4", 0.56289, 0.129988},
    {"toe_5", 0.622945, 0.231992},
};
static const stand_figures gold = {.peak_rz = 17.8209,
                                   .umax_bone = 11.3392,
                                   .taut = 58,
                                   .bundle_max = 83.482,
                                   .bundle_name = "long_plantar_superficial",
                                   .iterations = 171,
                                   .factorisations = 53};


#else
static const struct {
  const char *bone;
  double max, p90; /* MPa */
} gold_bone[SF_MAX_BONES] = {
    {"calcaneus", 9.57332, 1.23209},
    {"talus", 14.212, 1.44508},
    {"navicular", 2.78732, 0.663492},
    {"cuboid", 8.90435, 0.723831},
    {"cuneiform_medial", 0.753445, 0.284353},
    {"cuneiform_intermediate", 2.04973, 0.556222},
    {"cuneiform_lateral", 2.69198, 0.511642},
    {"metatarsal_1", 1.70378, 0.749374},
    {"metatarsal_2", 1.56779, 0.764171},
    {"metatarsal_3", 2.50785, 1.05659},
    {"metatarsal_4", 5.03472, 2.3781},
    {"metatarsal_5", 1.83764, 1.04135},
    {"toe_1", 2.99487, 0.382474},
    {"toe_2", 1.22583, 0.515565},
    {"toe_3", 2.04587, 0.361323},
    {"toe_4", 1.90948, 0.231084},
    {"toe_5", 1.30324, 0.392426},
};
static const stand_figures gold = {.peak_rz = 5.17498,
                                   .umax_bone = 10.1419,
                                   .taut = 60,
                                   .bundle_max = 92.8135,
                                   .bundle_name = "long_plantar_superficial",
                                   .iterations = 193,
                                   .factorisations = 55};
#endif

static int near(const char *what, double got, double want, double rel) {
  if (fabs(got - want) <= rel * fabs(want)) return 1;
  fprintf(stderr, "test_foot_stand: %s = %.6g, golden %.6g (%+.3f %%, tolerance %.3g %%)\n", what, got, want,
          100.0 * (got - want) / want, 100.0 * rel);
  return 0;
}

static int check_golden(const char *dir) {
  stand_figures F;
  if (stand_figures_read(dir, &F)) return 1;
  if (getenv("FF_GOLDEN_PRINT")) stand_figures_print(&F);
  int ok = 1;
  ok &= near("peak plantar node reaction (N)", F.peak_rz, gold.peak_rz, GOLD_TOL);
  ok &= near("largest bone displacement (mm)", F.umax_bone, gold.umax_bone, GOLD_TOL);
  ok &= near("largest bundle force (N)", F.bundle_max, gold.bundle_max, GOLD_TOL);
  if (strcmp(F.bundle_name, gold.bundle_name)) {
    fprintf(stderr, "test_foot_stand: the largest bundle force is in %s, golden %s\n", F.bundle_name,
            gold.bundle_name);
    ok = 0;
  }
  if (abs(F.taut - gold.taut) > 2) {
    fprintf(stderr, "test_foot_stand: %d rods taut, golden %d (+- 2)\n", F.taut, gold.taut);
    ok = 0;
  }
  ok &= near("Newton iterations", F.iterations, gold.iterations, 0.3);
  ok &= near("factorisations", F.factorisations, gold.factorisations, 0.3);
  for (int b = 0; b < SF_MAX_BONES; b++) {
    char what[96];
    if (strcmp(F.bone[b], gold_bone[b].bone)) {
      fprintf(stderr, "test_foot_stand: bone %d is %s, golden %s\n", b, F.bone[b], gold_bone[b].bone);
      ok = 0;
      continue;
    }
    snprintf(what, sizeof(what), "%s: max von Mises (MPa)", F.bone[b]);
    ok &= near(what, F.bone_max[b], gold_bone[b].max, GOLD_TOL);
    snprintf(what, sizeof(what), "%s: 90th percentile von Mises (MPa)", F.bone[b]);
    ok &= near(what, F.bone_p90[b], gold_bone[b].p90, GOLD_TOL);
  }
  return ok ? 0 : 1;
}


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
  fail |= check_golden(dir);
  if (fail) {
    fprintf(stderr, "test_foot_stand: files kept in %s\n", dir);
    return 1;
  }
  snprintf(cmd, sizeof(cmd), "rm -rf %s", dir);
  if (system(cmd) != 0) fprintf(stderr, "test_foot_stand: could not remove %s\n", dir);
  return 0;
}
