/* Fuzz target: the reader of model_labels.json ff_result_labels_read (cJSON, then the checks of
 * counts, names, the rotation and the landmarks' nodes). */
// fuzz-seeds: tests/data/sites/*.json
#include "fuzz_harness.h"
#include "footfe/sites.h"

int ff_fuzz_read(const char *path, ff_ctx *ctx) {
  ff_result_labels L;
  int err = ff_result_labels_read(path, &L, ctx);
  ff_result_labels_free(&L);
  return err;
}
