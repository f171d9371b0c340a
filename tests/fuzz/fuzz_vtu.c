/* Fuzz target: the reader of footfe's own VTU files ff_vtu_read (base64, zlib blocks, the XML
 * tags footfe writes), which footfe sites and footfe compare use on result.vtu. */
// fuzz-seeds: tests/data/sites/*.vtu
#include "fuzz_harness.h"

int ff_fuzz_read(const char *path, ff_ctx *ctx) {
  ff_vtu_data v;
  int err = ff_vtu_read(path, &v, ctx);
  ff_vtu_data_free(&v);
  return err;
}
