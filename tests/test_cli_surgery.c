/* footfe run's surgery options and footfe sweep on bad input (docs/surgery.md): each exit code 1,
 * a message naming the option or file and what is wrong, and no output directory made; a dry run
 * with operations builds and says what the surgery did.
 * ctest-label: unit
 * ctest-timeout: 600 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const char *exe;
static char tmp[256];

static void expect_fail(const char *what, const char *args, const char *want) {
  char cmd[4096], err[8192], out[512], errpath[512];
  snprintf(out, sizeof(out), "%s/out", tmp);
  snprintf(errpath, sizeof(errpath), "%s/err.txt", tmp);
  snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' %s", FF_SOURCE_DIR, exe, args);
  int rc = tu_run_capture(cmd, errpath, err, sizeof(err));
  CHECK(rc == 1, "%s: exit %d, expected 1 (%s)", what, rc, err);
  CHECK(strstr(err, want) != NULL, "%s: message '%s' lacks '%s'", what, err, want);
  struct stat sb;
  CHECK(stat(out, &sb) != 0, "%s: %s was made", what, out);
  remove(errpath);
}

int main(void) {
  exe = getenv("FF_FOOTFE");
  if (!exe) {
    fprintf(stderr, "FF_FOOTFE not set\n");
    return 1;
  }
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_cli_surgery")) return 1;
  char a[2048];
  const char *run = "run cases/standing.yaml --h 4 -o";
  snprintf(a, sizeof(a), "%s %s/out --remove tibia", run, tmp);
  expect_fail("unknown bone", a, "option --remove tibia: remove_bone: no bone or ligament bundle 'tibia'");
  snprintf(a, sizeof(a), "%s %s/out --remove long_plantar_deep:99", run, tmp);
  expect_fail("rod beyond the bundle", a, "bundle 'long_plantar_deep' has rods 1 to");
  snprintf(a, sizeof(a), "%s %s/out --cut 1,2,3", run, tmp);
  expect_fail("short plane", a, "option --cut '1,2,3': expected PX,PY,PZ,NX,NY,NZ");
  snprintf(a, sizeof(a), "%s %s/out --cut 400,0,0,1,0,0", run, tmp);
  expect_fail("cut removing nothing", a, "removes nothing");
  snprintf(a, sizeof(a), "%s %s/out --fuse talus,metatarsal_1", run, tmp);
  expect_fail("fusing bones apart", a, "bones 'talus' and 'metatarsal_1' do not articulate");
  snprintf(a, sizeof(a), "%s %s/out --scale muscle=2", run, tmp);
  expect_fail("unknown tissue", a, "no tissue 'muscle'");
  snprintf(a, sizeof(a), "%s %s/out --drop-load AJL", run, tmp);
  expect_fail("no load left", a, "the surgery drops every load of the case");
  snprintf(a, sizeof(a), "%s %s/out --remove", run, tmp);
  expect_fail("option without value", a, "--remove");
  snprintf(a, sizeof(a), "sweep cases/standing.yaml -o %s/out", tmp);
  expect_fail("sweep without variants", a, "usage: footfe sweep");
  snprintf(a, sizeof(a), "sweep cases/standing.yaml cases/surgery/standing_tma.yaml cases/nosuch.yaml -o %s/out", tmp);
  expect_fail("sweep with a missing case", a, "cases/nosuch.yaml");
  snprintf(a, sizeof(a), "sweep cases/standing.yaml cases/standing.yaml -o %s/out", tmp);
  expect_fail("sweep with one case twice", a, "are both named 'standing'");
  snprintf(a, sizeof(a), "sweep cases/standing.yaml cases/standing.yaml --bogus -o %s/out", tmp);
  expect_fail("sweep with an unknown option", a, "unknown option '--bogus'");
  snprintf(a, sizeof(a), "sweep cases/standing.yaml cases/standing.yaml --jobs 0 -o %s/out", tmp);
  expect_fail("sweep with --jobs 0", a, "--jobs");

  /* a dry run with three operations: built, each reported */
  char cmd[4096], text[65536];
  snprintf(cmd, sizeof(cmd),
           "cd '%s' && '%s' run cases/standing.yaml --h 4 --dry-run --fuse metatarsal_1,toe_1 --remove "
           "long_plantar_deep:1,2 --scale fat_pad=1.5 > '%s/dry.txt' 2>&1",
           FF_SOURCE_DIR, exe, tmp);
  int rc = tu_run(cmd);
  snprintf(cmd, sizeof(cmd), "%s/dry.txt", tmp);
  tu_read_text(cmd, text, sizeof(text));
  CHECK(rc == 0, "dry run with surgery: exit %d\n%s", rc, text);
  CHECK(strstr(text, "surgery: joint metatarsal_1 - toe_1 fused:") && strstr(text, "surgery: fat_pad stiffness x 1.5 on"),
        "dry run: the surgery's lines are missing:\n%s", text);
  /* on a subphase case: the hallux removed from midstance, its flexor re-attached, the rest as it was */
  snprintf(cmd, sizeof(cmd),
           "cd '%s' && '%s' run cases/midstance.yaml --h 4 --dry-run --remove toe_1 --reattach FHL=medial_pulley > "
           "'%s/ms.txt' 2>&1",
           FF_SOURCE_DIR, exe, tmp);
  rc = tu_run(cmd);
  snprintf(cmd, sizeof(cmd), "%s/ms.txt", tmp);
  tu_read_text(cmd, text, sizeof(text));
  CHECK(rc == 0 && strstr(text, "FHL         medial_pulley      923.0") && strstr(text, "PL          PL                1164.0"),
        "midstance without its hallux: exit %d\n%s", rc, text);
  /* and without re-attaching, the flexor is named as left without its region */
  snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' run cases/midstance.yaml --h 4 --dry-run --remove toe_1 > '%s/ms2.txt' 2>&1",
           FF_SOURCE_DIR, exe, tmp);
  rc = tu_run(cmd);
  snprintf(cmd, sizeof(cmd), "%s/ms2.txt", tmp);
  tu_read_text(cmd, text, sizeof(text));
  CHECK(rc == 1 && strstr(text, "load 'FHL' acts on region 'FHL', which option --remove toe_1 removes"),
        "midstance without its hallux, FHL not re-attached: exit %d\n%s", rc, text);
  tu_rmrf(tmp);
  return fails ? 1 : 0;
}
