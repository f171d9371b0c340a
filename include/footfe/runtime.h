/* Process-wide tuning, by the host's explicit choice.
 *
 * footfe is a guest in its host's process: creating a solver, factorising or solving changes
 * nothing process-wide (no allocator hooks, no BLAS thread count, no OpenMP setting). What makes
 * footfe fast on a small machine is of that kind, though (measurements in src/core/runtime.c),
 * so a program that owns its process (the footfe command, ffbench, the tools) asks for it once at
 * start with ff_runtime_tune; a host that links the library (a Python binding, a GUI) may do the
 * same, or not.
 *
 * ff_runtime_tune and ff_runtime_restore change process-wide state: call them from one thread,
 * while no other thread is inside footfe, SuiteSparse or the BLAS (at program start and end,
 * as one calls setlocale). While tuned, factorisations and solves set OpenBLAS's thread count and
 * stop its worker pool, which must not happen while another thread of the host is inside a BLAS
 * call: a host that calls BLAS from threads of its own while footfe factorises should leave
 * blas_park off and blas_serial_flops at 0, or set OPENBLAS_NUM_THREADS=1. */
#ifndef FOOTFE_RUNTIME_H
#define FOOTFE_RUNTIME_H

#include "footfe/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What ff_runtime_tune changes; each switch independent, 0 leaves that part of the process alone. */
typedef struct ff_runtime_opts {
  int heap_huge_pages;      /* glibc's heap grows 64 MiB at a time and keeps what it has (mallopt
                               M_TOP_PAD, M_TRIM_THRESHOLD), its first 64 MiB advised as transparent
                               huge pages. Not undone by ff_runtime_restore (glibc cannot report
                               the values it had) */
  int suitesparse_alloc;    /* SuiteSparse's allocators (SuiteSparse_config.malloc_func, calloc_func,
                               realloc_func) become ff_malloc, ff_calloc, ff_realloc (large blocks on
                               huge pages, footfe/core.h); only if they are still the C library's.
                               Restored */
  int blas_park;            /* OpenBLAS's worker pool is stopped now and after every footfe
                               factorisation and solve (OpenBLAS restarts it when it next wants
                               threads); nothing to restore. A no-op with another BLAS */
  double blas_serial_flops; /* > 0: each factorisation (and its solves) of fewer flops than this runs
                               on one OpenBLAS thread, a larger one on the thread count OpenBLAS had
                               when ff_runtime_tune was called; the count is put back by
                               ff_runtime_restore. Ignored when OPENBLAS_NUM_THREADS is set (the
                               user's choice) or the BLAS is not OpenBLAS */
  int serial_solver_regions;/* the sparse solver's own OpenMP parallel regions (CHOLMOD's) run on the
                               calling thread: OpenMP's max-active-levels is 0 during each footfe
                               factorisation and solve and set back after it */
} ff_runtime_opts;

/* The settings of the footfe program: everything on, blas_serial_flops = 3e9. */
void ff_runtime_opts_default(ff_runtime_opts *o);

/* Apply o (a second call first undoes the first, as ff_runtime_restore). Logs what it changed at
 * debug level through ctx (may be NULL). Returns FF_OK; FF_ERR_INPUT for a negative
 * blas_serial_flops. */
int ff_runtime_tune(const ff_runtime_opts *o, ff_ctx *ctx);

/* Put back what ff_runtime_tune changed and can be put back (everything but heap_huge_pages), and
 * stop the per-call changes. Blocks SuiteSparse allocated with footfe's allocators stay valid
 * (they are freed with free()). Safe to call when not tuned. */
void ff_runtime_restore(void);

/* At most n OpenBLAS threads in the factorisations from now on (n >= 1), where ff_runtime_tune
 * manages the count: a host that runs several solves side by side (footfe stance --jobs, one
 * process each) or was asked for fewer threads gives each its share, instead of two processes of
 * two BLAS threads each sharing two cores. No effect when not tuned or when OPENBLAS_NUM_THREADS
 * is set. */
void ff_runtime_blas_threads(int n);

#ifdef __cplusplus
}
#endif
#endif
