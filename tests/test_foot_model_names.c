/* footfe model finds a folder's bones by the names segmentations and models use (issue 10): the
 * template's own names in any case and spacing, with side suffixes (_R, _left, OpenSim's _rv), and
 * common aliases (medial_cuneiform, first_cuneiform, calcaneous, MT1, metatarsal2, ...). Made of
 * the default bones under such names, the folder gives the model the default bones give (every
 * bone found, 0 errors); two files naming one bone are an error naming both, and so is a toe
 * given by a file of its own and by a phalanx file as well (nothing written either time).
 * ctest-label: unit
 * ctest-timeout: 300 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  if (!exe) {
    fprintf(stderr, "FF_FOOTFE not set\n");
    return 1;
  }
  char tmp[256], cmd[8192], log[32768], path[512];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_model_names")) return 1;
  /* the default bones under other names (links to meshes/<bone>.obj) */
  static const char *const names[][2] = {
      {"calcaneus", "Calcaneus_R.obj"},          {"talus", "TALUS.obj"},
      {"navicular", "navicular_left.obj"},       {"cuboid", "cuboid-r.obj"},
      {"cuneiform_medial", "medial_cuneiform.obj"}, {"cuneiform_intermediate", "second cuneiform.obj"},
      {"cuneiform_lateral", "third_cuneiform_rv.obj"}, {"metatarsal_1", "MT1.obj"},
      {"metatarsal_2", "metatarsal2_rv.obj"},     {"metatarsal_3", "Metatarsal_3_R.obj"},
      {"metatarsal_4", "mt4.obj"},               {"metatarsal_5", "fifth_metatarsal.obj"},
      {"toe_1", "hallux.obj"},                   {"toe_2", "toe2.obj"},
      {"toe_3", "toe_3.obj"},                    {"toe_4", "Toe_4_right.obj"},
      {"toe_5", "toe5_r.obj"}};
  snprintf(cmd, sizeof(cmd), "mkdir -p '%s/bones'", tmp);
  tu_run(cmd);
  for (size_t k = 0; k < sizeof(names) / sizeof(names[0]); k++) {
    snprintf(cmd, sizeof(cmd), "ln -s '%s/meshes/%s.obj' '%s/bones/%s'", FF_SOURCE_DIR, names[k][0], tmp, names[k][1]);
    CHECK(tu_run(cmd) == 0, "%s", cmd);
  }
  snprintf(path, sizeof(path), "%s/model.log", tmp);
  snprintf(cmd, sizeof(cmd), "'%s' model '%s/bones' -o '%s/out/foot.yaml' > '%s' 2>&1", exe, tmp, tmp, path);
  int rc = tu_run(cmd);
  tu_read_text(path, log, sizeof(log));
  CHECK(rc == 0 && strstr(log, ": 17 bones, 117 attachment points moved onto them (mean 0.00 mm, at most 0.01 mm") &&
            strstr(log, "0 errors"),
        "the default bones under other names: exit %d (the output directory made, every bone found)\n%s", rc, log);
  /* a toe's file and a phalanx of the same toe */
  snprintf(cmd, sizeof(cmd), "ln -s '%s/meshes/toe_1.obj' '%s/bones/prox_phalanx1_rvs.obj'", FF_SOURCE_DIR, tmp);
  tu_run(cmd);
  snprintf(cmd, sizeof(cmd), "'%s' model '%s/bones' -o '%s/out1/foot.yaml'", exe, tmp, tmp);
  rc = tu_run_log(cmd, path, log, sizeof(log), NULL);
  CHECK(rc == 1 && strstr(log, "bone 'toe_1' has a file of its own") && strstr(log, "hallux.obj") &&
            strstr(log, "1 phalanx file"),
        "the hallux and a phalanx of it: exit %d, expected 1 naming both\n%s", rc, log);
  snprintf(path, sizeof(path), "%s/out1/foot.yaml", tmp);
  FILE *f = fopen(path, "r");
  CHECK(f == NULL, "%s written although the hallux was given twice", path);
  if (f) fclose(f);
  /* two files for one phalanx */
  snprintf(cmd, sizeof(cmd), "ln -s '%s/meshes/toe_1.obj' '%s/bones/Distal_Phalanx_1.obj' && ln -s '%s/meshes/toe_1.obj' "
           "'%s/bones/hallux_distal.stl'", FF_SOURCE_DIR, tmp, FF_SOURCE_DIR, tmp);
  tu_run(cmd);
  snprintf(path, sizeof(path), "%s/model.log", tmp);
  snprintf(cmd, sizeof(cmd), "'%s' model '%s/bones' -o '%s/out1/foot.yaml'", exe, tmp, tmp);
  rc = tu_run_log(cmd, path, log, sizeof(log), NULL);
  CHECK(rc == 1 && strstr(log, "two files name one phalanx of bone 'toe_1'") && strstr(log, "Distal_Phalanx_1.obj") &&
            strstr(log, "hallux_distal.stl"),
        "two files for the hallux's distal phalanx: exit %d, expected 1 naming both\n%s", rc, log);
  snprintf(cmd, sizeof(cmd), "rm '%s/bones/prox_phalanx1_rvs.obj' '%s/bones/Distal_Phalanx_1.obj' '%s/bones/hallux_distal.stl'",
           tmp, tmp, tmp);
  tu_run(cmd);
  snprintf(path, sizeof(path), "%s/model.log", tmp);
  /* two files for one bone */
  snprintf(cmd, sizeof(cmd), "ln -s '%s/meshes/talus.obj' '%s/bones/astragalus.obj'", FF_SOURCE_DIR, tmp);
  tu_run(cmd);
  snprintf(cmd, sizeof(cmd), "'%s' model '%s/bones' -o '%s/out2/foot.yaml' > '%s' 2>&1", exe, tmp, tmp, path);
  rc = tu_run(cmd);
  tu_read_text(path, log, sizeof(log));
  CHECK(rc == 1 && strstr(log, "two files name bone 'talus'") && strstr(log, "TALUS.obj") && strstr(log, "astragalus.obj"),
        "two files for the talus: exit %d, expected 1 naming both\n%s", rc, log);
  snprintf(path, sizeof(path), "%s/out2/foot.yaml", tmp);
  f = fopen(path, "r");
  CHECK(f == NULL, "%s written although the bones were ambiguous", path);
  if (f) fclose(f);
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmp);
  tu_run(cmd);
  return fails ? 1 : 0;
}
