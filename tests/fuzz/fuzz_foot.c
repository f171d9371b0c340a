/* Fuzz target: the foot model file reader ff_foot_read (libyaml). */
// fuzz-seeds: meshes/foot.yaml tests/data/model/*.yaml
// fuzz-dict: yaml.dict
#include "fuzz_harness.h"

int ff_fuzz_read(const char *path, ff_ctx *ctx) {
  ff_foot f;
  int err = ff_foot_read(path, &f, ctx);
  ff_foot_free(&f);
  return err;
}
