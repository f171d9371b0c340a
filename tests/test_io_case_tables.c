/* The shipped case files and reference tables (cases/<subphase>.yaml, cases/reference/) hold what
 * tools/make_cases.py writes from seed 001's Tables 1-3 and the typical ground reaction in
 * ../shared: the tool's --check compares them byte for byte. ../shared is not part of footfe:
 * without it (beside the repository, or two levels up for a git worktree) the test skips (77).
 * ctest-label: unit */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char shared[4200];
  if (!tu_find_shared(src, "spec/stance_loads.csv", shared, sizeof(shared))) {
    printf("skipped: no ../shared beside %s (seed 001's tables the case files are written from)\n", src);
    return 77;
  }
  char cmd[9000];
  snprintf(cmd, sizeof(cmd), "/usr/bin/python3 '%s/tools/make_cases.py' --check --shared '%s'", src, shared);
  int rc = tu_run(cmd);
  if (rc != 0) {
    printf("the committed case files differ from seed 001's tables (status %d); run python3 tools/make_cases.py\n", rc);
    return 1;
  }
  return 0;
}
