/* The fuzz harness shared by every target tests/fuzz/fuzz_<name>.c (docs/fuzzing.md).
 *
 * A target is one small file that includes this header and defines
 *
 *     int ff_fuzz_read(const char *path, ff_ctx *ctx)
 *
 * reading the file at path with one reader, releasing what it read and returning the reader's
 * error code; `//` comment lines in it name the seeds ("fuzz-seeds: <globs relative to the source
 * tree>") and optionally a libFuzzer dictionary ("fuzz-dict: <file in tests/fuzz>"), and
 * tests/fuzz/CMakeLists.txt finds it by its name. The harness (fuzz_harness.c) writes each
 * input to a temporary file and calls ff_fuzz_read; every input must give FF_OK or a clean
 * FF_ERR_INPUT (a message that begins with the path), anything else aborts, which libFuzzer
 * reports as a crash and keeps as an artifact. The same target, linked with fuzz_replay.c
 * instead of libFuzzer, replays the inputs kept in tests/fuzz/found/<name>/ in the default
 * suite (test_fuzz_<name>_found), expecting FF_ERR_INPUT for each. */
#ifndef FF_FUZZ_HARNESS_H
#define FF_FUZZ_HARNESS_H

#include <stddef.h>
#include <stdint.h>

#include "footfe/footfe.h"

/* Defined by the target. */
int ff_fuzz_read(const char *path, ff_ctx *ctx);

/* The check every input must pass: err is FF_OK, or FF_ERR_INPUT with a message naming path
 * first. Returns 1 if it passes, 0 (with the reason in why, size n) if not. */
int ff_fuzz_outcome_ok(const char *path, int err, const ff_ctx *ctx, char *why, size_t n);

#endif
