/* Fuzz target: the deck reader ff_inp_read. The model must be left empty on an error. */
// fuzz-seeds: tests/decks/*.inp tests/decks/bad/*.inp cases/*.inp
// fuzz-dict: inp.dict
#include "fuzz_harness.h"

#include <stdlib.h>

int ff_fuzz_read(const char *path, ff_ctx *ctx) {
  ff_model m;
  ff_model_init(&m);
  int err = ff_inp_read(path, &m, ctx);
  if (err && (m.nnode || m.nhex || m.nrod || m.nmat || m.nstep || m.nnset || m.nelset)) abort();
  ff_model_free(&m);
  return err;
}
