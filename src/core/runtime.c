/* Process-wide tuning on the host's request (footfe/runtime.h) and the hooks the linear solvers
 * call around each factorisation and solve (core/runtime_private.h). The state below is written
 * by ff_runtime_tune and ff_runtime_restore, which the host calls while no other thread is inside
 * footfe (and its blas_changed by the hooks); the hooks read it after an acquire load of `tuned`. */
#include "footfe/runtime.h"

#include "core/runtime_private.h"

#include <dlfcn.h>
#include <malloc.h>
#include <omp.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

#include <SuiteSparse_config.h>

/* OpenBLAS's thread controls, looked up once at run time (NULL when the BLAS is another). */
static struct {
  pthread_once_t once;
  int (*get_threads)(void);
  void (*set_threads)(int);
  void (*shutdown)(void);
} openblas = {.once = PTHREAD_ONCE_INIT};

static void openblas_lookup(void) {
  *(void **)&openblas.get_threads = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
  *(void **)&openblas.set_threads = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  /* OpenBLAS's own fork handler stops the pool this way; OpenBLAS restarts it by itself at the
   * next call that wants threads (exec_blas: "lazy re-init of the thread-pool"). */
  *(void **)&openblas.shutdown = dlsym(RTLD_DEFAULT, "blas_thread_shutdown_");
}

static struct {
  atomic_int tuned;          /* 1 between ff_runtime_tune and ff_runtime_restore */
  int park;                  /* stop OpenBLAS's pool after each solver call */
  double serial_flops;       /* one BLAS thread below this many flops; 0: count left alone */
  int blas_threads;          /* OpenBLAS's thread count in the factorisations (its count when tuned, or
                                fewer: ff_runtime_blas_threads) */
  int blas_limit;            /* its count when tuned, once ff_runtime_blas_threads has lowered it (0: not) */
  int blas_changed;          /* the count was set by a hook since */
  int serial_regions;        /* OpenMP max-active-levels 0 during solver calls */
  int alloc_swapped;         /* SuiteSparse's allocators are footfe's */
} rt;

void ff_runtime_opts_default(ff_runtime_opts *o) {
  o->heap_huge_pages = 1;
  o->suitesparse_alloc = 1;
  o->blas_park = 1;
  /* Below a few 1e9 flops a second OpenBLAS thread does not make a factorisation faster
   * (measured, repeated factorisations with one and two threads: a 14^3 block, 1.7e9 flops, 148
   * and 146 ms; the 1k cantilever of ffbench, 1.4e8 flops, slower with two), from there on it
   * does (the 8k cantilever, 6.0e9 flops: 380 and 310 ms; the 27k one, 5.1e10 flops: 2.2 and
   * 1.7 s). */
  o->blas_serial_flops = 3e9;
  o->serial_solver_regions = 1;
}

/* The heap on transparent huge pages: glibc is asked to grow its heap 64 MiB at a time and keep
 * what it has (instead of giving pages back and faulting them in again), and the first 64 MiB are
 * advised as huge. Blocks of 1 MiB and up are placed on huge pages anyway (ff_malloc in
 * footfe/core.h); this covers the many small ones of CHOLMOD's analysis and METIS (measured on the
 * 1k cantilever of ffbench: 2460 -> about 1300 page faults, best of 10 runs 0.099 -> 0.080 s). */
static void heap_on_huge_pages(void) {
  const uintptr_t huge = (uintptr_t)2 << 20;
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  char *probe = malloc(120 << 10); /* more than the initial heap has left: the heap grows by 64 MiB */
  char *end = sbrk(0);
  if (probe && end != (char *)-1 && end > probe) {
    uintptr_t a = ((uintptr_t)probe + huge - 1) & ~(huge - 1), b = (uintptr_t)end & ~(huge - 1);
    if (b > a) (void)madvise((void *)a, b - a, MADV_HUGEPAGE);
  }
  free(probe);
}

/* SuiteSparse's large blocks (CHOLMOD's and UMFPACK's factors above all) on transparent huge
 * pages, as footfe's own; only if nobody else has installed allocators. */
static int suitesparse_swap(void) {
  if (SuiteSparse_config.malloc_func != malloc || SuiteSparse_config.calloc_func != calloc ||
      SuiteSparse_config.realloc_func != realloc)
    return 0;
  SuiteSparse_config.malloc_func = ff_malloc;
  SuiteSparse_config.calloc_func = ff_calloc;
  SuiteSparse_config.realloc_func = ff_realloc;
  return 1;
}

/* The C library's allocators back, if the ones installed are still footfe's. */
static void suitesparse_unswap(void) {
  if (SuiteSparse_config.malloc_func == ff_malloc) SuiteSparse_config.malloc_func = malloc;
  if (SuiteSparse_config.calloc_func == ff_calloc) SuiteSparse_config.calloc_func = calloc;
  if (SuiteSparse_config.realloc_func == ff_realloc) SuiteSparse_config.realloc_func = realloc;
}

int ff_runtime_tune(const ff_runtime_opts *o, ff_ctx *ctx) {
  if (!(o->blas_serial_flops >= 0))
    return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "ff_runtime_tune: blas_serial_flops must be >= 0, got %g",
                    o->blas_serial_flops);
  ff_runtime_restore();
  pthread_once(&openblas.once, openblas_lookup);
  if (o->heap_huge_pages) heap_on_huge_pages();
  rt.alloc_swapped = o->suitesparse_alloc && suitesparse_swap();
  rt.park = o->blas_park && openblas.shutdown;
  const int counts = openblas.get_threads && openblas.set_threads && !getenv("OPENBLAS_NUM_THREADS");
  rt.serial_flops = counts ? o->blas_serial_flops : 0;
  rt.blas_threads = counts ? openblas.get_threads() : 0;
  rt.blas_changed = 0;
  rt.serial_regions = o->serial_solver_regions;
  /* OpenBLAS started its worker pool when it loaded. */
  if (rt.park) openblas.shutdown();
  atomic_store_explicit(&rt.tuned, 1, memory_order_release);
  ff_log(ctx, FF_LOG_DEBUG,
         "runtime tuned: heap on huge pages %s, SuiteSparse allocators %s, OpenBLAS pool parked %s, "
         "OpenBLAS threads %s (1 below %.3g flops, else %d), solver OpenMP regions serial %s",
         o->heap_huge_pages ? "yes" : "no", rt.alloc_swapped ? "footfe's" : "untouched", rt.park ? "yes" : "no",
         rt.serial_flops > 0 ? "managed" : "untouched", rt.serial_flops, rt.blas_threads,
         rt.serial_regions ? "yes" : "no");
  return FF_OK;
}

void ff_runtime_restore(void) {
  if (!atomic_exchange_explicit(&rt.tuned, 0, memory_order_acq_rel)) return;
  if (rt.alloc_swapped) suitesparse_unswap();
  if (rt.blas_limit) rt.blas_threads = rt.blas_limit;
  if (rt.blas_changed && openblas.get_threads() != rt.blas_threads) openblas.set_threads(rt.blas_threads);
  rt.alloc_swapped = rt.park = rt.blas_changed = rt.serial_regions = rt.blas_limit = 0;
  rt.serial_flops = 0;
}

void ff_runtime_blas_threads(int n) {
  if (n < 1 || !atomic_load_explicit(&rt.tuned, memory_order_acquire) || !(rt.serial_flops > 0)) return;
  if (rt.blas_limit == 0) rt.blas_limit = rt.blas_threads;
  rt.blas_threads = n < rt.blas_limit ? n : rt.blas_limit;
}

void ff_runtime_solver_enter(double flops, ff_runtime_section *s) {
  s->omp_levels = -1;
  if (!atomic_load_explicit(&rt.tuned, memory_order_acquire)) return;
  if (rt.serial_flops > 0) {
    int want = flops < rt.serial_flops ? 1 : rt.blas_threads;
    if (want > 0 && openblas.get_threads() != want) {
      openblas.set_threads(want); /* which restarts the pool: park it again at once */
      rt.blas_changed = 1;
      if (rt.park) openblas.shutdown();
    }
  }
  /* CHOLMOD of SuiteSparse 5 opens OpenMP parallel regions of a fixed four threads inside its
   * factorisation: to clear a work array and to zero each supernode of more than 1024 entries
   * before the numbers are copied in, hundreds of regions a factorisation. On two cores four
   * threads a region, each woken and joined for a few microseconds of memory clearing, cost more
   * than the clearing; run serially they cost nothing. OpenBLAS's own threads are not affected. */
  if (rt.serial_regions) {
    s->omp_levels = omp_get_max_active_levels();
    omp_set_max_active_levels(0);
  }
}

void ff_runtime_solver_leave(const ff_runtime_section *s) {
  if (s->omp_levels >= 0) omp_set_max_active_levels(s->omp_levels);
  /* OpenBLAS's workers wait for work by spinning on sched_yield for about 0.1 s (2^28 cycles)
   * after they start and after each threaded call, and on a 2-core machine that spinning takes a
   * core from the OpenMP assembly that follows: measured on the 1k cantilever of ffbench, the
   * spinning worker got 100 of the 150 ms the solve took, while the assembly ran at half speed
   * on the other core. OpenBLAS starts the workers again at the next call that wants them (a
   * pthread_create, tens of microseconds). */
  if (atomic_load_explicit(&rt.tuned, memory_order_acquire) && rt.park) openblas.shutdown();
}
