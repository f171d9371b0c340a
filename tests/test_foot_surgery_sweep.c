/* The four procedures of cases/surgery/ and the intact standing foot, solved at h = 4 by one
 * footfe sweep (docs/surgery.md): every variant converges, stands in equilibrium (the ground
 * carries the 600 N to 0.1 %; the unbalanced force of the reported forces below 0.6 N, the 1e-3
 * of the normal force within which the last increment's friction rounds settle the tangential
 * tractions, docs/contact.md; measured 2e-8 to 0.08 N), records its operations in
 * summary.json, and is compared and ranked (ranking.csv lists the four with a rank each). Run
 * with --jobs 2: each case in a process of its own, the comparisons after them. Then --resume
 * (with --jobs 2 and without): every case taken from the first run, the same ranking.
 * ctest-label: slow
 * ctest-timeout: 5400 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static cJSON *read_json(const char *path) {
  static char text[1 << 22];
  if (!tu_read_text(path, text, sizeof(text))) return NULL;
  return cJSON_Parse(text);
}

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  if (!exe) return 1;
  char tmp[256], cmd[4096], path[1024];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_surgery_sweep")) return 1;
  snprintf(cmd, sizeof(cmd),
           "cd '%s' && '%s' sweep cases/standing.yaml cases/surgery/standing_fasciotomy_total.yaml "
           "cases/surgery/standing_fasciotomy_medial.yaml cases/surgery/standing_tma.yaml "
           "cases/surgery/standing_mtp1_arthrodesis.yaml -o '%s/out' --h 4 --jobs 2 --quiet",
           FF_SOURCE_DIR, exe, tmp);
  int rc = tu_run(cmd);
  CHECK(rc == 0, "footfe sweep: exit %d", rc);
  static const char *const names[] = {"standing", "standing_fasciotomy_total", "standing_fasciotomy_medial",
                                      "standing_tma", "standing_mtp1_arthrodesis"};
  static const char *const ops[] = {NULL, "remove_ligament", "remove_ligament", "cut", "fuse"};
  for (int k = 0; k < 5; k++) {
    snprintf(path, sizeof(path), "%s/out/%s/summary.json", tmp, names[k]);
    cJSON *j = read_json(path);
    CHECK(j != NULL, "%s: missing or not JSON", path);
    if (!j) continue;
    const cJSON *re = cJSON_GetObjectItem(j, "reactions"), *g = cJSON_GetObjectItem(re, "ground_N");
    const cJSON *imb = cJSON_GetObjectItem(re, "imbalance_N"), *sg = cJSON_GetObjectItem(j, "surgery");
    CHECK(cJSON_IsTrue(cJSON_GetObjectItem(j, "converged")), "%s: did not converge", names[k]);
    double gz = cJSON_IsArray(g) ? cJSON_GetArrayItem(g, 2)->valuedouble : NAN;
    CHECK(fabs(gz - 600) < 0.6, "%s: the ground carries %.3f N, expected 600 N (0.1 %%)", names[k], gz);
    CHECK(cJSON_IsNumber(imb) && imb->valuedouble < 1e-3 * 600, "%s: unbalanced force %g N", names[k],
          cJSON_IsNumber(imb) ? imb->valuedouble : NAN);
    int nop = cJSON_IsArray(sg) ? cJSON_GetArraySize(sg) : -1;
    CHECK(ops[k] ? nop >= 1 : nop == 0, "%s: %d surgery records", names[k], nop);
    if (ops[k] && nop >= 1) {
      const cJSON *op = cJSON_GetArrayItem(sg, 0), *kind = cJSON_GetObjectItem(op, "operation"),
                  *done = cJSON_GetObjectItem(op, "done");
      CHECK(cJSON_IsString(kind) && !strcmp(kind->valuestring, ops[k]) && cJSON_IsString(done) && done->valuestring[0],
            "%s: first record %s", names[k], cJSON_PrintUnformatted(op));
    }
    cJSON_Delete(j);
    if (k > 0) {
      snprintf(path, sizeof(path), "%s/out/%s/compare/compare.md", tmp, names[k]);
      CHECK(tu_exists(path), "%s missing", path);
    }
  }
  char text[65536];
  snprintf(path, sizeof(path), "%s/out/ranking.csv", tmp);
  tu_read_text(path, text, sizeof(text));
  int ranked = 0;
  for (int k = 1; k < 5; k++) {
    char want[256];
    for (int r = 1; r <= 4; r++) {
      snprintf(want, sizeof(want), "\n%d,%s,", r, names[k]);
      ranked += strstr(text, want) != NULL;
    }
  }
  CHECK(ranked == 4, "ranking.csv ranks %d of the 4 variants:\n%s", ranked, text);
  printf("%s", text);
  /* --resume, with --jobs 2 and one after the other: all five taken from the first run as they
   * were (nothing solved again), compared again, the same ranking. */
  for (int j = 0; j < 2; j++) {
    char log[65536], again[65536];
    snprintf(cmd, sizeof(cmd),
             "cd '%s' && '%s' sweep cases/standing.yaml cases/surgery/standing_fasciotomy_total.yaml "
             "cases/surgery/standing_fasciotomy_medial.yaml cases/surgery/standing_tma.yaml "
             "cases/surgery/standing_mtp1_arthrodesis.yaml -o '%s/out' --h 4 --resume%s > '%s/resume.log' 2>&1",
             FF_SOURCE_DIR, exe, tmp, j ? "" : " --jobs 2", tmp);
    const double t0 = tu_wtime();
    rc = tu_run(cmd);
    const double dt = tu_wtime() - t0;
    snprintf(path, sizeof(path), "%s/resume.log", tmp);
    tu_read_text(path, log, sizeof(log));
    CHECK(rc == 0, "footfe sweep --resume%s: exit %d\n%s", j ? "" : " --jobs 2", rc, log);
    int taken = 0;
    for (const char *c = log; (c = strstr(c, "converged in an earlier run")) != NULL; c++) taken++;
    CHECK(taken == 5, "footfe sweep --resume%s: %d of the 5 taken from the first run\n%s", j ? "" : " --jobs 2", taken,
          log);
    CHECK(dt < 120, "footfe sweep --resume with nothing to solve took %.1f s", dt);
    snprintf(path, sizeof(path), "%s/out/ranking.csv", tmp);
    tu_read_text(path, again, sizeof(again));
    CHECK(!strcmp(again, text), "footfe sweep --resume%s: another ranking:\n%s", j ? "" : " --jobs 2", again);
  }
  if (!fails) tu_rmrf(tmp);
  else fprintf(stderr, "results kept in %s\n", tmp);
  return fails ? 1 : 0;
}
