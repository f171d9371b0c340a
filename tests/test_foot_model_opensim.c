/* footfe model on a real foot's bones (issue 10): the OpenSim gait2392 right foot in
 * ../shared/anatomy (26 coarse surfaces under their own names, in OpenSim's frame: y up, z
 * lateral; the toes as separate phalanges). footfe model, pointed at the folder as it is:
 *  - finds the 12 tarsals and metatarsals by their names (calcaneous_rv, first_cuneiform_rv,
 *    metatarsal1_rv, ...) and the 14 phalanges (prox_phalanx1_rvs, mid_phalanx2_rvs, ...), makes
 *    each toe one bone of its phalanges' files, and leaves out the one phalanx whose surface
 *    cannot be meshed (distal_phalanx2: not manifold, in 3 pieces), saying so;
 *  - aligns the foot (a calcaneal pitch and first metatarsal declination between 0 and 30 deg,
 *    the foot within 20 % of the template's size) and moves every attachment point onto the bones
 *    (the largest move under 15 mm);
 *  - stops with exit code 1 on the real defects of the set, the cuboid and the fourth toe's
 *    proximal phalanx crossing themselves, at their lines; with --tolerate-self-crossing the model
 *    is written and footfe check passes.
 * The slow variant (test_foot_model_opensim_stand.c) adds: meshed at h = 3 with a standing step
 * and solved, the supports carrying the 600 N to 1e-6 of it. Skips (77) without ../shared.
 * ctest-label: unit
 * ctest-timeout: 900 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

#ifndef FF_OSIM_STAND
#define FF_OSIM_STAND 0
#endif

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  if (!exe) {
    fprintf(stderr, "FF_FOOTFE not set\n");
    return 1;
  }
  char shared[4200], bones[4400];
  if (!tu_find_shared(src, "anatomy/opensim_gait2392_right/calcaneous_rv.obj", shared, sizeof(shared))) {
    printf("skipped: no ../shared/anatomy beside %s (the OpenSim gait2392 bones)\n", src);
    return 77;
  }
  snprintf(bones, sizeof(bones), "%s/anatomy/opensim_gait2392_right", shared);
  const int stand = FF_OSIM_STAND;
  char tmp[256], cmd[12000], log[65536], path[512];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_model_osim")) return 1;
  snprintf(path, sizeof(path), "%s/model.log", tmp);

  /* as the folder is: the cuboid's self-crossing is an error at its line */
  snprintf(cmd, sizeof(cmd), "'%s' model '%s' -o '%s/a/foot.yaml' > '%s' 2>&1", exe, bones, tmp, path);
  int rc = tu_run(cmd);
  tu_read_text(path, log, sizeof(log));
  CHECK(rc == 1 && strstr(log, "foot.yaml:14: error: bone 'cuboid': crosses itself") &&
            strstr(log, "foot.yaml:26: error: bone 'toe_4': crosses itself") && strstr(log, "2 errors"),
        "the OpenSim bones as they are: exit %d, expected 1 with the cuboid's and toe_4's self-crossings at their lines\n%s",
        rc, log);

  /* with the self-crossing tolerated */
  snprintf(cmd, sizeof(cmd), "'%s' model '%s' -o '%s/b/foot.yaml' --tolerate-self-crossing > '%s' 2>&1", exe, bones, tmp,
           path);
  rc = tu_run(cmd);
  tu_read_text(path, log, sizeof(log));
  printf("%s", log);
  CHECK(rc == 0 && strstr(log, "0 errors"), "the OpenSim bones, self-crossing tolerated: exit %d\n%s", rc, log);
  CHECK(strstr(log, ": 17 bones, ") != NULL && strstr(log, "model: 5 toes made of their phalanges") != NULL,
        "not the 17 bones, the toes of their phalanges:\n%s", log);
  CHECK(strstr(log, "1 phalanx file left out: distal_phalanx2_rvs.obj (toe_2)") != NULL && !strstr(log, "not used") &&
            !strstr(log, "moved from the missing toes"),
        "the defective phalanx not named, or files not used, or toes missing:\n%s", log);
  const double pitch = tu_number_after(log, "calcaneus "), decl = tu_number_after(log, "first metatarsal declination "),
               size = tu_number_after(log, "foot "), most = tu_number_after(log, "at most ");
  CHECK(pitch > 0 && pitch < 30 && decl > 0 && decl < 30, "calcaneal pitch %.1f, MT1 declination %.1f deg", pitch, decl);
  CHECK(size > 0.8 && size < 1.2, "the foot %.3f times the template", size);
  CHECK(most < 15, "an attachment point moved %.2f mm onto its bone", most);
  snprintf(cmd, sizeof(cmd), "'%s' check '%s/b/foot.yaml' --h 3 --tolerate-self-crossing > '%s' 2>&1", exe, tmp, path);
  rc = tu_run(cmd);
  tu_read_text(path, log, sizeof(log));
  CHECK(rc == 0 && strstr(log, "0 errors"), "footfe check at h = 3: exit %d\n%s", rc, log);

  if (stand) {
    /* meshed at h = 3 with a standing step, solved: the ground carries the 600 N */
    snprintf(cmd, sizeof(cmd),
             "cd '%s' && '%s' mesh b/foot.yaml -o b/mesh --h 3 --stand 600 --tolerate-self-crossing > mesh.log 2>&1 && "
             "'%s' solve b/mesh/mesh.inp -o b/solve > solve.log 2>&1",
             tmp, exe, exe);
    rc = tu_run(cmd);
    snprintf(path, sizeof(path), "%s/solve.log", tmp);
    tu_read_text(path, log, sizeof(log));
    CHECK(rc == 0 && strstr(log, "converged:"), "the OpenSim model meshed at h = 3 and stood on 600 N: exit %d\n%s", rc, log);
    snprintf(path, sizeof(path), "%s/b/solve/nodes.csv", tmp);
    double r[3];
    const int n = tu_support_reaction(path, r);
    const double rx = r[0], ry = r[1], rz = r[2];
    CHECK(n > 0 && fabs(rz - 600) < 6e-4 && fabs(rx) < 6e-4 && fabs(ry) < 6e-4,
          "the supports carry (%.6g, %.6g, %.6g) N over %d nodes, expected (0, 0, 600)", rx, ry, rz, n);
    printf("stood on 600 N: supports (%.3g, %.3g, %.9g) N\n", rx, ry, rz);
  }
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmp);
  tu_run(cmd);
  return fails ? 1 : 0;
}
