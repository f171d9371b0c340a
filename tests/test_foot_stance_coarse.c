/* ctest-label: regression */
/* ctest-timeout: 2400 (the sanitizer build takes many times the release build's 40 s) */
/* The stance regression of the default suite (issue 11): midstance, the subphase the stance's
 * calibration starts from, end to end at h = 4 (footfe run cases/midstance.yaml --h 4): the foot
 * positioned, Table 2's loads on their insertions, the ground found by contact with friction, the
 * post-processing. The whole stance at h = 4 stays in the slow label (test_cli_stance_jobs).
 *
 * What must hold whatever the figures (issue 11, "Done when"): the solve converges; the ground's
 * and the ankle hold's reactions balance the applied loads to 1e-6 of them; no skin node pulls
 * on the ground; no loaded node is further inside the ground than the gap tolerance; the sensor
 * grid's vertical force is the ground's vertical reaction (the grid is a resampling: within 1 %),
 * and so are regions.csv's forces of the regions and of the unlabelled nodes together (exact sums
 * of the nodal forces: 1e-6); the vertical reaction is what the loads leave to the ground (their
 * printed sum); SIP and the Table 4 comparison are written.
 *
 * And against golden figures, so that a changed answer fails: this test's own run (footfe of
 * 2026-12-24, Debian 12, 2 threads); FF_GOLDEN_PRINT=1 prints a run's figures in the table's form,
 * to refresh it after a deliberate change of the model or the solver (say so in the commit). The
 * solve converges to 1e-6 of the load in its last increment, but the increments before it stop
 * at 1e-4 (the load path, docs/contact.md) and friction is path dependent, so the figures repeat
 * across thread counts to about 1e-4; the bands are GOLD_TOL (0.5 %) on reactions, region forces,
 * SIP (with an absolute floor of 5e-4: e_h is near zero here) and stresses, 2 % on the contact
 * area and the peak pressure (node-sized quantities), and 30 % on iterations and factorisations
 * (a regression that doubles them should not pass silently). Last refreshed for the tendons
 * that run on along their path on the foot (docs/cases.md, "Along the tendon's path"). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

#define GOLD_TOL 5e-3
#define SIP_FLOOR 5e-4 /* absolute, on top of GOLD_TOL: e_h is near zero here (its measured sd is 0.02) */

typedef struct figures {
  double ground[3];      /* N */
  double moment_share;   /* the ankle hold's moment over body weight x foot length */
  double regions[5];     /* N: heel, midfoot, metatarsal_head_1, metatarsal_head_2, toe_1 */
  double area, peak;     /* mm^2, MPa */
  double sip[5];         /* h, m, f, e_h, e_mh */
  double vm_p99[4];      /* MPa: calcaneus, talus, metatarsal_1, toe_1 */
  double iterations, factorisations;
} figures;

static const char *const region_names[5] = {"heel", "midfoot", "metatarsal_head_1", "metatarsal_head_2", "toe_1"};
static const char *const sip_names[5] = {"h", "m", "f", "e_h", "e_mh"};
static const char *const bone_names[4] = {"calcaneus", "talus", "metatarsal_1", "toe_1"};

static const figures gold = {
    .ground = {76.2195, 142.877, 759.234},
    .moment_share = 0.152507,
    .regions = {174.459, 193.677, 127.431, 73.4024, 84.0042},
    .area = 8850,
    .peak = 0.576434,
    .sip = {2.22194, 0.489683, 2.92446, 0.000257252, 0.165831},
    .vm_p99 = {11.5568, 20.8, 41.9629, 16.1365},
    .iterations = 217,
    .factorisations = 89,
};

static const cJSON *path(const cJSON *o, const char *a, const char *b) {
  const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, a);
  return b ? cJSON_GetObjectItemCaseSensitive(x, b) : x;
}

static double num(const cJSON *o, const char *a, const char *b) {
  const cJSON *v = path(o, a, b);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static double vec(const cJSON *o, const char *a, const char *b, int i) {
  const cJSON *v = cJSON_GetArrayItem(path(o, a, b), i);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static int near_floor(const char *what, double got, double want, double rel, double floor_abs) {
  if (fabs(got - want) <= rel * fabs(want) + floor_abs) return 1;
  fprintf(stderr, "test_foot_stance_coarse: %s = %.6g, golden %.6g (%+.3f %%, tolerance %.3g %%)\n", what, got,
          want, want != 0 ? 100.0 * (got - want) / want : INFINITY, 100.0 * rel);
  return 0;
}

static int near(const char *what, double got, double want, double rel) { return near_floor(what, got, want, rel, 0.0); }

static void print_figures(const figures *F) {
  printf("static const figures gold = {\n    .ground = {%.6g, %.6g, %.6g},\n    .moment_share = %.6g,\n", F->ground[0],
         F->ground[1], F->ground[2], F->moment_share);
  printf("    .regions = {%.6g, %.6g, %.6g, %.6g, %.6g},\n", F->regions[0], F->regions[1], F->regions[2], F->regions[3],
         F->regions[4]);
  printf("    .area = %.6g,\n    .peak = %.6g,\n", F->area, F->peak);
  printf("    .sip = {%.6g, %.6g, %.6g, %.6g, %.6g},\n", F->sip[0], F->sip[1], F->sip[2], F->sip[3], F->sip[4]);
  printf("    .vm_p99 = {%.6g, %.6g, %.6g, %.6g},\n", F->vm_p99[0], F->vm_p99[1], F->vm_p99[2], F->vm_p99[3]);
  printf("    .iterations = %.0f,\n    .factorisations = %.0f,\n};\n", F->iterations, F->factorisations);
}

static void golden(const cJSON *S) {
  figures F;
  for (int i = 0; i < 3; i++) F.ground[i] = vec(S, "reactions", "ground_N", i);
  F.moment_share = num(S, "reactions", "ankle_hold_moment_share");
  const cJSON *reg = path(S, "plantar", "regions_N");
  for (int i = 0; i < 5; i++) F.regions[i] = num(reg, region_names[i], NULL);
  F.area = num(S, "plantar", "contact_area_mm2");
  F.peak = num(S, "plantar", "peak_pressure_MPa");
  const cJSON *sip = path(S, "plantar", "sip");
  for (int i = 0; i < 5; i++) F.sip[i] = num(sip, sip_names[i], NULL);
  for (int i = 0; i < 4; i++) F.vm_p99[i] = num(path(S, "bones", bone_names[i]), "p99_von_mises_MPa", NULL);
  F.iterations = num(S, "solve", "iterations");
  F.factorisations = num(S, "solve", "factorisations");
  if (getenv("FF_GOLDEN_PRINT")) print_figures(&F);
  const char *axis[3] = {"antero-posterior", "medio-lateral", "vertical"};
  char what[128];
  for (int i = 0; i < 3; i++) {
    snprintf(what, sizeof(what), "%s ground reaction (N)", axis[i]);
    CHECK(near(what, F.ground[i], gold.ground[i], GOLD_TOL), "golden: %s", what);
  }
  CHECK(near("the ankle hold's moment share", F.moment_share, gold.moment_share, GOLD_TOL), "golden: ankle moment");
  for (int i = 0; i < 5; i++) {
    snprintf(what, sizeof(what), "plantar region %s (N)", region_names[i]);
    CHECK(near(what, F.regions[i], gold.regions[i], GOLD_TOL), "golden: %s", what);
  }
  CHECK(near("contact area (mm^2)", F.area, gold.area, 0.02), "golden: contact area");
  CHECK(near("peak pressure (MPa)", F.peak, gold.peak, 0.02), "golden: peak pressure");
  for (int i = 0; i < 5; i++) {
    snprintf(what, sizeof(what), "SIP %s", sip_names[i]);
    CHECK(near_floor(what, F.sip[i], gold.sip[i], GOLD_TOL, SIP_FLOOR), "golden: %s", what);
  }
  for (int i = 0; i < 4; i++) {
    snprintf(what, sizeof(what), "%s 99th percentile von Mises (MPa)", bone_names[i]);
    CHECK(near(what, F.vm_p99[i], gold.vm_p99[i], GOLD_TOL), "golden: %s", what);
  }
  CHECK(near("Newton iterations", F.iterations, gold.iterations, 0.3), "golden: iterations");
  CHECK(near("factorisations", F.factorisations, gold.factorisations, 0.3), "golden: factorisations");
}

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  if (!exe) {
    fprintf(stderr, "FF_FOOTFE not set\n");
    return 1;
  }
  char tmp[256], cmd[4096], out[512], logp[512], file[600];
  static char log[1 << 20];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_stance_coarse")) return 1;
  snprintf(out, sizeof(out), "%s/midstance", tmp);
  snprintf(logp, sizeof(logp), "%s/run.log", tmp);
  snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' run cases/midstance.yaml --h 4 --threads 2 --quiet -o '%s'", FF_SOURCE_DIR,
           exe, out);
  double secs = 0;
  int rc = tu_run_log(cmd, logp, log, sizeof(log), &secs);
  fprintf(stderr, "test_foot_stance_coarse: footfe run midstance --h 4: exit %d, %.1f s\n", rc, secs);
  CHECK(rc == 0, "footfe run exit %d:\n%s", rc, log);

  snprintf(file, sizeof(file), "%s/summary.json", out);
  size_t len = 0;
  char *js = tu_slurp(file, &len);
  cJSON *S = js ? cJSON_Parse(js) : NULL;
  CHECK(S != NULL, "no readable %s", file);
  if (S) {
    const cJSON *conv = path(S, "converged", NULL);
    CHECK(cJSON_IsTrue(conv), "not converged: %s", cJSON_GetStringValue(path(S, "message", NULL)));
    double applied = 0, ground = 0;
    for (int i = 0; i < 3; i++) {
      const double a = vec(S, "reactions", "applied_loads_N", i);
      applied += a * a;
    }
    applied = sqrt(applied);
    const double imb = num(S, "reactions", "imbalance_N");
    CHECK(imb <= 1e-6 * applied, "ground + ankle hold balance the loads to %.3g N, %.3g of their %.1f N (1e-6 asked)", imb,
          imb / applied, applied);
    CHECK(num(S, "reactions", "ground_pulling_nodes") == 0, "%g skin nodes pull on the ground (at most %g N)",
          num(S, "reactions", "ground_pulling_nodes"), num(S, "reactions", "ground_largest_pull_N"));
    CHECK(num(S, "solve", "max_penetration_mm") <= 1e-3, "a loaded node %.3g mm inside the ground (gap_tol 1e-3 mm)",
          num(S, "solve", "max_penetration_mm"));
    ground = vec(S, "reactions", "ground_N", 2);
    const double left = -vec(S, "reactions", "applied_loads_N", 2); /* the ankle holds no vertical force here */
    CHECK(fabs(ground - left) <= 1e-6 * applied, "the ground carries %.6f N up, the loads leave it %.6f N", ground, left);
    const double grid = num(S, "plantar", "vertical_force_N");
    CHECK(fabs(grid - ground) <= 0.01 * ground, "the sensor grid's vertical force %.2f N, the ground's %.2f N", grid,
          ground);
    /* regions.csv: the regions' forces and the unlabelled nodes' are the ground's vertical force
     * (exact sums of the nodal forces) */
    snprintf(file, sizeof(file), "%s/regions.csv", out);
    char *csv = tu_slurp(file, &len);
    double rsum = 0, total = NAN;
    int nrow = 0;
    for (char *line = csv ? strtok(csv, "\n") : NULL; line; line = strtok(NULL, "\n")) {
      if (line[0] == '#' || !strncmp(line, "region,", 7)) continue;
      char *comma = strchr(line, ',');
      if (!comma) continue;
      *comma = '\0';
      const double f = strtod(comma + 1, NULL);
      if (!strcmp(line, "(total)")) total = f;
      else rsum += f, nrow++;
    }
    free(csv);
    CHECK(nrow == 13, "regions.csv: %d rows of regions and unlabelled nodes, 13 expected", nrow);
    CHECK(fabs(rsum - ground) <= 1e-6 * applied && fabs(total - ground) <= 1e-6 * applied,
          "regions.csv: the regions and the unlabelled nodes carry %.6f N, its total %.6f N, the ground %.6f N", rsum,
          total, ground);
    golden(S);
    cJSON_Delete(S);
  }
  free(js);
  const char *want[] = {"result.vtu", "plantar_pressure.csv", "plantar_pressure.png", "regions.csv", "sip.csv",
                        "sites.csv", "sites_table4.csv", "report.md"};
  for (size_t k = 0; k < sizeof(want) / sizeof(want[0]); k++) {
    snprintf(file, sizeof(file), "%s/%s", out, want[k]);
    CHECK(tu_file_size(file) > 0, "%s not written", want[k]);
  }
  if (!fails) tu_rmrf(tmp);
  return fails ? 1 : 0;
}
