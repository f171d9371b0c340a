/* Fuzz target: a deck read and, if it is small, solved (ff_inp_read, then ff_solve): no deck may
 * end in an internal error (the CLI's exit 3); a solve that does not converge is an outcome, not
 * an error. To keep an input fast, only models of at most 64 nodes and 32 elements are solved,
 * on one thread, with at most 20 increments and 25 iterations per step. */
// fuzz-seeds: tests/decks/*.inp tests/decks/bad/*.inp
// fuzz-dict: inp.dict
#include "fuzz_harness.h"

int ff_fuzz_read(const char *path, ff_ctx *ctx) {
  ff_model m;
  ff_result r = {0};
  ff_solve_stats st = {0};
  ff_model_init(&m);
  int err = ff_inp_read(path, &m, ctx);
  if (err || m.nnode > 64 || m.nhex + m.nrod > 32) goto done;
  for (int s = 0; s < m.nstep; s++) {
    if (m.step[s].max_inc > 20) m.step[s].max_inc = 20;
    if (m.step[s].max_iter > 25) m.step[s].max_iter = 25;
  }
  ff_solver_options o;
  ff_solver_options_default(&o);
  o.nthreads = 1;
  err = ff_result_alloc(&r, &m, ctx);
  if (!err) err = ff_solve(&m, &o, &r, &st, ctx);
  ff_solve_stats_free(&st);
  ff_result_free(&r);
done:
  ff_model_free(&m);
  return err;
}
