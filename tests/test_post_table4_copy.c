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
  char shared[4200], copy[4200];
  const char *const rel[2] = {"../shared", "../../shared"};
  int found = 0;
  for (int i = 0; i < 2 && !found; i++) {
    snprintf(shared, sizeof(shared), "%.4000s/%s/spec/elevated_stress_sites.csv", src, rel[i]);
    found = tu_exists(shared);
  }
  if (!found) {
    printf("skipped: no ../shared/spec/elevated_stress_sites.csv beside %s\n", src);
    return 77;
  }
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
