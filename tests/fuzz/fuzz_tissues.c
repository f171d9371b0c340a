/* Fuzz target: the tissue set reader ff_tissues_read (libyaml, then each law's create). */
// fuzz-seeds: materials/tissues.yaml tests/data/model/tissues_*.yaml
// fuzz-dict: yaml.dict
#include "fuzz_harness.h"

int ff_fuzz_read(const char *path, ff_ctx *ctx) {
  ff_tissues t;
  int err = ff_tissues_read(path, &t, ctx);
  ff_tissues_free(&t);
  return err;
}
