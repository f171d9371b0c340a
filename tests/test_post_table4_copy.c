/* footfe carries its own copy of Table 4 of seed 001 (cases/reference/elevated_stress_sites.csv,
 * used by footfe sites; users have no ../shared). Where ../shared is there (beside the repository,
 * or two levels up for a git worktree) the copy must equal spec/elevated_stress_sites.csv byte
 * for byte; without it the test skips (77).
 * ctest-label: unit */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char dir[4200], shared[4300], copy[4200];
  if (!tu_find_shared(src, "spec/elevated_stress_sites.csv", dir, sizeof(dir))) {
    printf("skipped: no ../shared/spec/elevated_stress_sites.csv beside %s\n", src);
    return 77;
  }
  snprintf(shared, sizeof(shared), "%s/spec/elevated_stress_sites.csv", dir);
  snprintf(copy, sizeof(copy), "%.4000s/cases/reference/elevated_stress_sites.csv", src);
  size_t na = 0, nb = 0;
  char *a = tu_slurp(shared, &na), *b = tu_slurp(copy, &nb);
  int ok = a && b && na == nb && !memcmp(a, b, na);
  if (!ok)
    fprintf(stderr, "%s (%zu bytes) differs from %s (%zu bytes): copy it again (cp %s %s)\n", copy, nb, shared, na,
            shared, copy);
  free(a);
  free(b);
  return ok ? 0 : 1;
}
