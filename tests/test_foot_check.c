/* footfe check (issue 10, item 1): the default model passes with no error; a copy of it with six
 * faults of different kinds (a missing file, a bone in metres, a bone below the ground, two bones
 * overlapping, an articulation too wide for cartilage, a ligament point 20 mm off its bone) is
 * reported fault by fault in one run, each at its line of the model file, with exit code 1; and
 * footfe mesh at h = 4 warns that the voxels shrink the bones by more than 3 %, naming them; a
 * joint's own cartilage options (slack, max_gap) act on that joint only, and a max_gap below its
 * space is an error at its line from both check and mesh.
 * ctest-label: unit */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* Replace the first occurrence of from by to in text (size n). */
static int replace(char *text, size_t n, const char *from, const char *to) {
  char *p = strstr(text, from);
  if (!p) return 0;
  size_t lf = strlen(from), lt = strlen(to), rest = strlen(p + lf);
  if (strlen(text) - lf + lt + 1 > n) return 0;
  memmove(p + lt, p + lf, rest + 1);
  memcpy(p, to, lt);
  return 1;
}

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  if (!exe) return 1;
  char tmp[256], cmd[4096], out[65536], path[1024];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_check")) return 1;
  snprintf(cmd, sizeof(cmd), "'%s' check '%s/meshes/foot.yaml' > '%s/good.txt' 2>&1", exe, FF_SOURCE_DIR, tmp);
  int rc = tu_run(cmd);
  snprintf(path, sizeof(path), "%s/good.txt", tmp);
  tu_read_text(path, out, sizeof(out));
  CHECK(rc == 0 && strstr(out, " 0 errors"), "the default model: exit %d\n%s", rc, out);
  CHECK(strstr(out, "22 joint spaces measured"), "the default model: its 22 joint spaces should be measured\n%s", out);

  /* the faulty copy: the surfaces by absolute path, six faults */
  static char text[1 << 16];
  snprintf(path, sizeof(path), "%s/meshes/foot.yaml", FF_SOURCE_DIR);
  tu_read_text(path, text, sizeof(text));
  char dir[1100];
  snprintf(dir, sizeof(dir), "file: %s/meshes/", FF_SOURCE_DIR);
  for (char *p = text; (p = strstr(p, "file: ")) != NULL;) {
    char keep[64];
    snprintf(keep, sizeof(keep), "%.40s", p + 6);
    replace(p, sizeof(text) - (size_t)(p - text), "file: ", dir);
    p += strlen(dir);
  }
  int ok = 1;
  ok &= replace(text, sizeof(text), "meshes/talus.obj", "meshes/no_such_talus.obj");
  ok &= replace(text, sizeof(text), "cuboid.obj, scale: 1.0", "cuboid.obj, scale: 0.001");
  ok &= replace(text, sizeof(text), "calcaneus.obj, scale: 1.0}",
                "calcaneus.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -30]]}");
  ok &= replace(text, sizeof(text), "toe_2.obj, scale: 1.0}", "toe_2.obj, scale: 1.0, transform: [[1, 0, 0, -6], [0, 1, 0, 15], [0, 0, 1, 0]]}");
  ok &= replace(text, sizeof(text), "  - [metatarsal_5, toe_5]", "  - [metatarsal_5, toe_5]\n  - [calcaneus, toe_5]");
  ok &= replace(text, sizeof(text), "from: {bone: talus, at: [79.81, 11.80, 66.14]", "from: {bone: navicular, at: [79.81, 31.80, 66.14]");
  CHECK(ok, "could not make the faulty model");
  snprintf(path, sizeof(path), "%s/bad.yaml", tmp);
  tu_write_text(path, text);
  snprintf(cmd, sizeof(cmd), "'%s' check '%s' > '%s/bad.txt' 2>&1", exe, path, tmp);
  rc = tu_run(cmd);
  char bpath[1100];
  snprintf(bpath, sizeof(bpath), "%s/bad.txt", tmp);
  tu_read_text(bpath, out, sizeof(out));
  CHECK(rc == 1, "the faulty model: exit %d, expected 1\n%s", rc, out);
  static const char *const want[] = {
      "bad.yaml:12: error: bone 'talus': no file",
      "bad.yaml:14: error: bone 'cuboid' is",
      "not in mm?",
      "bad.yaml:11: error: bone 'calcaneus' reaches z =",
      "error: bones 'toe_1' and 'toe_2' overlap",
      "error: articulation [calcaneus, toe_5]: the bones are more than 8 mm apart",
      "error: ligament 'dorsal_talonavicular' (from): its point (79.81, 31.80, 66.14) is",
  };
  for (size_t k = 0; k < sizeof(want) / sizeof(want[0]); k++)
    CHECK(strstr(out, want[k]) != NULL, "the faulty model's report lacks '%s':\n%s", want[k], out);
  CHECK(strstr(out, "errors,") != NULL, "no summary line:\n%s", out);
  /* meshing warns of the bones the voxels shrink, with the h that keeps them (issue 10, item 5) */
  snprintf(cmd, sizeof(cmd), "'%s' mesh '%s/meshes/foot.yaml' -o '%s/m4' --h 4 > /dev/null 2> '%s/m4.txt'", exe,
           FF_SOURCE_DIR, tmp, tmp);
  rc = tu_run(cmd);
  snprintf(path, sizeof(path), "%s/m4.txt", tmp);
  tu_read_text(path, out, sizeof(out));
  CHECK(rc == 0 && strstr(out, "at h = 4 mm 17 bones lose more than 3 % of their volume") && strstr(out, "toe_5 ") &&
            strstr(out, "keeps every bone within 3 %"),
        "footfe mesh --h 4: exit %d, no volume warning:\n%s", rc, out);
  /* a joint's own cartilage options (issue 10, item 5): a wider slack grows that joint's layer
   * and no other; a max_gap below its space is an error at its line, from check and from the mesher */
  {
    static char t2[1 << 16];
    snprintf(path, sizeof(path), "%s/meshes/foot.yaml", FF_SOURCE_DIR);
    tu_read_text(path, t2, sizeof(t2));
    for (char *p = t2; (p = strstr(p, "file: ")) != NULL;) {
      replace(p, sizeof(t2) - (size_t)(p - t2), "file: ", dir);
      p += strlen(dir);
    }
    static char t3[1 << 16];
    memcpy(t3, t2, sizeof(t3));
    CHECK(replace(t2, sizeof(t2), "  - [talus, calcaneus]", "  - [talus, calcaneus, {slack: 6}]") &&
              replace(t3, sizeof(t3), "  - [talus, calcaneus]", "  - [talus, calcaneus, {max_gap: 1.0}]"),
          "could not write the joint-option models");
    char p2[600], p3[600];
    snprintf(p2, sizeof(p2), "%s/slack.yaml", tmp);
    snprintf(p3, sizeof(p3), "%s/gap.yaml", tmp);
    tu_write_text(p2, t2);
    tu_write_text(p3, t3);
    snprintf(cmd, sizeof(cmd), "'%s' mesh '%s' -o '%s/ms' --h 4 --tissues '%s/materials/tissues.yaml' > /dev/null 2>&1", exe,
             p2, tmp, FF_SOURCE_DIR);
    rc = tu_run(cmd);
    CHECK(rc == 0, "mesh with a joint's slack: exit %d", rc);
    char r0[600], r1[600];
    static char j0[1 << 18], j1[1 << 18];
    snprintf(r0, sizeof(r0), "%s/m4/mesh_report.json", tmp);
    snprintf(r1, sizeof(r1), "%s/ms/mesh_report.json", tmp);
    tu_read_text(r0, j0, sizeof(j0));
    tu_read_text(r1, j1, sizeof(j1));
    /* the articulations' cartilage counts, in order */
    int n0[32], n1[32], k0 = 0, k1 = 0;
    for (const char *q = j0; (q = strstr(q, "\"cartilage_hex8\":")) && k0 < 32; q++) n0[k0++] = atoi(q + 17);
    for (const char *q = j1; (q = strstr(q, "\"cartilage_hex8\":")) && k1 < 32; q++) n1[k1++] = atoi(q + 17);
    CHECK(k0 == 22 && k1 == 22, "mesh reports list %d and %d articulations", k0, k1);
    if (k0 == 22 && k1 == 22) {
      int others = 0;
      for (int a = 1; a < 22; a++) others += n0[a] != n1[a];
      CHECK(n1[0] > n0[0] && others == 0, "slack 6 mm on [talus, calcaneus]: its layer %d -> %d hex8, %d other joints changed",
            n0[0], n1[0], others);
    }
    snprintf(cmd, sizeof(cmd), "'%s' check '%s' > '%s/gap.txt' 2>&1", exe, p3, tmp);
    rc = tu_run(cmd);
    snprintf(path, sizeof(path), "%s/gap.txt", tmp);
    tu_read_text(path, out, sizeof(out));
    CHECK(rc == 1 && strstr(out, "gap.yaml:31: error: articulation [talus, calcaneus]: the bones are more than 1 mm apart"),
          "check with a joint's max_gap of 1 mm: exit %d\n%s", rc, out);
    snprintf(cmd, sizeof(cmd), "'%s' mesh '%s' -o '%s/mg' --h 4 --tissues '%s/materials/tissues.yaml' > /dev/null 2> '%s/mg.txt'",
             exe, p3, tmp, FF_SOURCE_DIR, tmp);
    rc = tu_run(cmd);
    snprintf(path, sizeof(path), "%s/mg.txt", tmp);
    tu_read_text(path, out, sizeof(out));
    CHECK(rc == 1 && strstr(out, "gap.yaml:31: articulation 1 [talus, calcaneus]: no free voxel lies within max_gap = 1 mm") &&
              strstr(out, "mm apart at their closest"),
          "mesh with a joint's max_gap of 1 mm: exit %d\n%s", rc, out);
  }
  /* real segmented bones: the OpenSim gait2392 right foot (../shared, skipped without it): the
   * two self-crossing surfaces at their lines, the 27 joint spaces with the narrowest 0.22 mm */
  char shared[1024];
  if (tu_find_shared(FF_SOURCE_DIR, "anatomy/opensim_gait2392_right/talus_rv.obj", shared, sizeof(shared))) {
    /* the model file names its bones as ../../../shared/...: a copy points at the ../shared found
     * (beside the repository, or two levels up for a clone elsewhere) */
    snprintf(cmd, sizeof(cmd),
             "sed 's#\\.\\./\\.\\./\\.\\./shared/#%s/#g' '%s/tests/opensim/foot_opensim.yaml' > '%s/foot_opensim.yaml' && "
             "'%s' check '%s/foot_opensim.yaml' > '%s/os.txt' 2>&1",
             shared, FF_SOURCE_DIR, tmp, exe, tmp, tmp);
    rc = tu_run(cmd);
    snprintf(path, sizeof(path), "%s/os.txt", tmp);
    tu_read_text(path, out, sizeof(out));
    CHECK(rc == 1 && strstr(out, "foot_opensim.yaml:15: error: bone 'cuboid': crosses itself") &&
              strstr(out, "foot_opensim.yaml:35: error: bone 'distal_phalanx_4': crosses itself") &&
              strstr(out, "27 joint spaces measured (narrowest 0.22 mm)"),
          "footfe check on the OpenSim bones: exit %d\n%s", rc, out);
  } else {
    printf("the OpenSim bones are not here (../shared/anatomy): that part skipped\n");
  }
  if (!fails && !getenv("FF_TEST_KEEP")) tu_rmrf(tmp);
  return fails ? 1 : 0;
}
