/* footfe run's balance check before solving (docs/cases.md, "What holds the foot" and "Toe-off"):
 * Table 2's toe-off loads pull the foot up by 397.9 N (their sum along the lines of action, the
 * same figure the dry run prints), so with the shank holding the talus in every direction the
 * case builds and says that the ankle holds the foot down, and without the vertical hold it stops
 * with exit code 1, the pull in newtons and body weights, and no output directory.
 * ctest-label: unit
 * ctest-timeout: 600 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* Run cmd with stdout and stderr into path and read them into text. */
static int run_all(const char *cmd, const char *path, char *text, size_t n) {
  char full[8192];
  snprintf(full, sizeof(full), "%s > '%s' 2>&1", cmd, path);
  int rc = tu_run(full);
  tu_read_text(path, text, n);
  return rc;
}

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  if (!exe) {
    fprintf(stderr, "FF_FOOTFE not set\n");
    return 1;
  }
  char tmp[256], cmd[4096], text[65536], path[512], out[512];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_cli_balance")) return 1;
  snprintf(path, sizeof(path), "%s/dry.txt", tmp);
  snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' run cases/toe_off.yaml --h 4 --dry-run -o '%s/dry'", FF_SOURCE_DIR, exe,
           tmp);
  int rc = run_all(cmd, path, text, sizeof(text));
  CHECK(rc == 0, "toe-off held at the ankle: exit %d (%s)", rc, text);
  CHECK(strstr(text, "they pull the foot up by 397.9 N, which the ankle (held vertically) must hold down") != NULL,
        "toe-off dry run does not say the ankle holds the foot down:\n%s", text);

  /* The same case without the vertical hold: the ground alone cannot balance it. */
  char dst[512];
  CHECK(tu_case_copy(FF_SOURCE_DIR, "toe_off", tmp, "free",
                     "s#hold: \\[rotation, horizontal, vertical\\]#hold: [rotation, horizontal]#", dst, sizeof(dst)) == 0,
        "could not write %s", dst);
  snprintf(cmd, sizeof(cmd), "grep -q 'hold: \\[rotation, horizontal\\]}' '%s'", dst);
  CHECK(tu_run(cmd) == 0, "%s: the vertical hold was not taken out", dst);
  snprintf(out, sizeof(out), "%s/free", tmp);
  snprintf(cmd, sizeof(cmd), "'%s' run '%s' --h 4 -o '%s'", exe, dst, out);
  rc = run_all(cmd, path, text, sizeof(text));
  CHECK(rc == 1, "toe-off without the vertical hold: exit %d, expected 1 (%s)", rc, text);
  CHECK(strstr(text, "the loads cannot be balanced by the ground") && strstr(text, "pulls the foot up by 397.9 N") &&
            strstr(text, "(0.66 body weights)") && strstr(text, "toe_off_free.yaml"),
        "toe-off without the vertical hold: message lacks the file, the pull or its size:\n%s", text);
  struct stat sb;
  CHECK(stat(out, &sb) != 0, "%s was made", out);
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmp);
  tu_run(cmd);
  return fails ? 1 : 0;
}
