/* meshes/tendons.yaml and the tables of docs/loads.md are what tools/derive_tendons.py derives
 * from ../shared now: the tool re-run into a scratch directory (on a copy of docs/loads.md)
 * reproduces both byte for byte. ../shared is not part of footfe: without it (beside the
 * repository, or two levels up for a git worktree under wt/) the test skips (77).
 * ctest-label: unit
 * ctest-timeout: 120 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int same_file(const char *a, const char *b) {
  size_t na = 0, nb = 0;
  char *x = tu_slurp(a, &na), *y = tu_slurp(b, &nb);
  int ok = x && y && na == nb && memcmp(x, y, na) == 0;
  if (!ok) {
    size_t at = 0;
    while (x && y && at < na && at < nb && x[at] == y[at]) at++;
    printf("%s differs from a fresh run of tools/derive_tendons.py (first difference at byte %zu, %s); re-run "
           "/usr/bin/python3 tools/derive_tendons.py --doc docs/loads.md\n", a, at, b);
  }
  free(x);
  free(y);
  return ok;
}

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char shared[4200];
  if (!tu_find_shared(src, "anatomy/opensim_gait2392_right/muscle_paths.csv", shared, sizeof(shared))) {
    printf("skipped: no ../shared beside %s (the OpenSim data the tool derives from)\n", src);
    return 77;
  }
  char dir[64];
  if (tu_mkdtemp(dir, sizeof(dir), "ff_tendons")) {
    printf("cannot create a temporary directory\n");
    return 1;
  }
  char doc[4200], cmd[16384];
  snprintf(doc, sizeof(doc), "%s/loads.md", dir);
  snprintf(cmd, sizeof(cmd),
           "cp '%s/docs/loads.md' '%s' && /usr/bin/python3 '%s/tools/derive_tendons.py' --shared '%s' --meshes "
           "'%s/meshes' -o '%s/tendons.yaml' --doc '%s' > '%s/log' 2>&1",
           src, doc, src, shared, src, dir, doc, dir);
  int rc = tu_run(cmd);
  if (rc != 0) {
    printf("derive_tendons.py failed (status %d): %s (log in %s/log)\n", rc, cmd, dir);
    return 1;
  }
  char a[4200], b[4200];
  snprintf(a, sizeof(a), "%.4000s/meshes/tendons.yaml", src);
  snprintf(b, sizeof(b), "%s/tendons.yaml", dir);
  int ok = same_file(a, b);
  snprintf(a, sizeof(a), "%.4000s/docs/loads.md", src);
  ok &= same_file(a, doc);
  if (ok) tu_rmrf(dir);
  return ok ? 0 : 1;
}
