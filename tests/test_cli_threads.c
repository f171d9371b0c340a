/* The files footfe writes do not depend on the number of threads: a linear block of 2 880 hex8
 * (3 549 nodes, so nodes.csv and elements.csv are formatted in two blocks of rows each, and the
 * VTU arrays span several 32 KiB compression blocks) solved with --threads 1 and --threads 2
 * gives byte-identical nodes.csv, elements.csv, node_print_TIP.csv and result.vtu. The
 * solution is identical too, since assembly and factorisation are (test_assembly_threads), so
 * any difference would come from the parallel formatting and compression of the output.
 * ctest-label: regression */
#include "../bench/box_deck.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

int main(void) {
  const char *footfe = getenv("FF_FOOTFE");
  if (!footfe) {
    fprintf(stderr, "FF_FOOTFE is not set (ctest sets it)\n");
    return 1;
  }
  char tmp[256];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_threads")) return 1;
  box_deck b = {1, 20, 12, 12, 40, 24, 24, 0, 1000, 0.3, 0, 1, 0.5, 0};
  char deck[512], cmd[2048];
  snprintf(deck, sizeof(deck), "%s/block.inp", tmp);
  if (box_deck_write(&b, deck) != 0) return 1;
  for (int t = 1; t <= 2; t++) {
    snprintf(cmd, sizeof(cmd), "%s solve %s -o %s/t%d --threads %d --quiet", footfe, deck, tmp, t, t);
    CHECK(tu_run(cmd) == 0, "%s failed", cmd);
  }
  const char *files[] = {"nodes.csv", "elements.csv", "node_print_TIP.csv", "result.vtu"};
  for (int f = 0; f < 4; f++) {
    char p1[600], p2[600];
    snprintf(p1, sizeof(p1), "%s/t1/%s", tmp, files[f]);
    snprintf(p2, sizeof(p2), "%s/t2/%s", tmp, files[f]);
    size_t n1 = 0, n2 = 0;
    char *a = tu_slurp(p1, &n1), *c = tu_slurp(p2, &n2);
    CHECK(a && c, "%s: missing", files[f]);
    if (a && c) {
      CHECK(n1 > 0 && n1 == n2 && memcmp(a, c, n1) == 0, "%s differs between 1 and 2 threads (%zu and %zu bytes)",
            files[f], n1, n2);
      if (f == 0) {
        int rows = 0;
        for (size_t k = 0; k < n1; k++) rows += a[k] == '\n';
        CHECK(rows == 1 + 21 * 13 * 13, "nodes.csv has %d lines, expected %d", rows, 1 + 21 * 13 * 13);
      }
    }
    free(a);
    free(c);
  }
  tu_rmrf(tmp);
  if (fails) fprintf(stderr, "%d check(s) failed\n", fails);
  return fails ? 1 : 0;
}
