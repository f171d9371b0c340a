/* footfe leaves its host's process alone unless asked (footfe/runtime.h).
 *
 * The test plays a host with settings of its own: OpenMP max-active-levels 3, its own allocators
 * installed in SuiteSparse (which record, at every allocation SuiteSparse makes, the OpenMP level
 * and OpenBLAS thread count in force: that is inside the factorisations). Then:
 *   untuned  whole solver lives with every backend (create, factor, solve, destroy) see the host's
 *            level and thread count inside the factorisations, and leave allocators, level, thread
 *            count and OpenBLAS's worker threads (the process's thread count) as they were;
 *   tuned    ff_runtime_tune keeps a host's own allocators, runs the factorisations with level 0
 *            and (for this small matrix, if OpenBLAS has more than one thread and
 *            OPENBLAS_NUM_THREADS is unset) one OpenBLAS thread, stops OpenBLAS's pool, and sets
 *            the level back after each call; with the C library's allocators it installs footfe's;
 *   restored ff_runtime_restore puts back the allocators and the thread count.
 * ctest-label: unit */
#include <dirent.h>
#include <dlfcn.h>
#include <omp.h>

#include <SuiteSparse_config.h>

#include "ff_test_util.h"
#include "footfe/runtime.h"
#include "solver/linsol.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static int (*blas_get)(void);

/* What the host's allocators saw inside factorisations and solves: the range of OpenMP levels
 * and BLAS thread counts. */
static struct {
  int on, calls, level_min, level_max, blas_min, blas_max;
} seen;

static void record(void) {
  if (!seen.on) return;
  int l = omp_get_max_active_levels(), b = blas_get ? blas_get() : 0;
  if (seen.calls++ == 0) seen.level_min = seen.level_max = l, seen.blas_min = seen.blas_max = b;
  if (l < seen.level_min) seen.level_min = l;
  if (l > seen.level_max) seen.level_max = l;
  if (b < seen.blas_min) seen.blas_min = b;
  if (b > seen.blas_max) seen.blas_max = b;
}

static void *host_malloc(size_t n) { return record(), malloc(n); }
static void *host_calloc(size_t n, size_t s) { return record(), calloc(n, s); }
static void *host_realloc(void *p, size_t n) { return record(), realloc(p, n); }

static void host_allocators(void) {
  SuiteSparse_config.malloc_func = host_malloc;
  SuiteSparse_config.calloc_func = host_calloc;
  SuiteSparse_config.realloc_func = host_realloc;
}

static int threads_of_process(void) {
  DIR *d = opendir("/proc/self/task");
  int n = 0;
  if (!d) return -1;
  for (struct dirent *e; (e = readdir(d));) n += e->d_name[0] != '.';
  closedir(d);
  return n;
}

/* A vector Laplacian on a 6x6x6 grid of nodes, upper triangle, full 3x3 node blocks. */
enum { G = 6, NN = G * G * G, N = 3 * NN };
static int cp[N + 1], ri[N * 12];
static double val[N * 12];

static void laplacian(void) {
  int nz = 0;
  for (int p = 0; p < NN; p++)
    for (int c = 0; c < 3; c++) {
      cp[3 * p + c] = nz;
      const int lower[3] = {p - G * G, p - G, p - 1}, ok[3] = {p >= G * G, p % (G * G) >= G, p % G > 0};
      for (int k = 0; k < 3; k++)
        if (ok[k])
          for (int d = 0; d < 3; d++) ri[nz] = 3 * lower[k] + d, val[nz++] = d == c ? -1 : 0;
      for (int d = 0; d <= c; d++) ri[nz] = 3 * p + d, val[nz++] = d == c ? 6 : 0;
    }
  cp[N] = nz;
}

/* One solver life per backend. */
static void lives(void) {
  static double b[N];
  for (int k = 0; k < ff_linsol_backend_count(); k++) {
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    ff_linsol ls = NULL;
    ff_linsol_status st;
    int bad;
    double beta;
    for (int i = 0; i < N; i++) b[i] = 1;
    int rc = ff_linsol_create_by_name(ff_linsol_backend_name(k), FF_LINSOL_UPPER, N, cp, ri, &ls, &ctx);
    seen.on = 1;
    if (rc == FF_OK) rc = ff_linsol_factor(ls, val, 0, &st, &bad, &beta, &ctx);
    if (rc == FF_OK) rc = ff_linsol_solve(ls, b, b, &ctx);
    seen.on = 0;
    CHECK(rc == FF_OK && st == FF_LINSOL_OK, "%s: %s", ff_linsol_backend_name(k), ctx.err_msg);
    ff_linsol_destroy(&ls);
  }
}

static void untuned(int blas_host) {
  lives(); /* starts the OpenMP pool CHOLMOD's regions use, which stays */
  int threads = threads_of_process();
  seen.calls = 0;
  lives();
  CHECK(seen.calls > 0, "SuiteSparse made no allocation through the host's allocators");
  CHECK(seen.level_min == 3 && seen.level_max == 3, "untuned: OpenMP levels %d..%d inside, the host has 3",
        seen.level_min, seen.level_max);
  CHECK(seen.blas_min == blas_host && seen.blas_max == blas_host, "untuned: OpenBLAS threads %d..%d inside, host %d",
        seen.blas_min, seen.blas_max, blas_host);
  CHECK(SuiteSparse_config.malloc_func == host_malloc && SuiteSparse_config.calloc_func == host_calloc &&
            SuiteSparse_config.realloc_func == host_realloc,
        "untuned: SuiteSparse's allocators replaced");
  CHECK(omp_get_max_active_levels() == 3, "untuned: OpenMP level %d after, the host has 3", omp_get_max_active_levels());
  CHECK(!blas_get || blas_get() == blas_host, "untuned: OpenBLAS threads %d after, host %d", blas_get(), blas_host);
  CHECK(threads_of_process() == threads, "untuned: the process has %d threads after, %d before (OpenBLAS's pool "
        "stopped?)", threads_of_process(), threads);
}

static void tuned(int blas_host) {
  ff_runtime_opts o;
  ff_runtime_opts_default(&o);
  o.heap_huge_pages = 0; /* not undone by ff_runtime_restore: no business of a test */
  int threads = threads_of_process();
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  CHECK(ff_runtime_tune(&o, &ctx) == FF_OK, "ff_runtime_tune: %s", ctx.err_msg);
  CHECK(SuiteSparse_config.malloc_func == host_malloc, "tuned: the host's own allocators replaced");
  const int counts = blas_get && blas_host > 1 && !getenv("OPENBLAS_NUM_THREADS");
  CHECK(!counts || threads_of_process() < threads, "tuned: OpenBLAS's pool not stopped (%d threads, %d before)",
        threads_of_process(), threads);
  seen.calls = 0;
  lives();
  CHECK(seen.calls > 0 && seen.level_max == 0, "tuned: OpenMP levels %d..%d inside, expected 0", seen.level_min,
        seen.level_max);
  CHECK(!counts || seen.blas_max == 1, "tuned: OpenBLAS threads %d..%d inside, expected 1", seen.blas_min,
        seen.blas_max);
  CHECK(omp_get_max_active_levels() == 3, "tuned: OpenMP level %d after a call, the host has 3",
        omp_get_max_active_levels());
  ff_runtime_restore();
  CHECK(!blas_get || blas_get() == blas_host, "restored: OpenBLAS threads %d, host %d", blas_get(), blas_host);
  /* With the C library's allocators footfe installs its own, and restore takes them out. */
  SuiteSparse_config.malloc_func = malloc;
  SuiteSparse_config.calloc_func = calloc;
  SuiteSparse_config.realloc_func = realloc;
  CHECK(ff_runtime_tune(&o, &ctx) == FF_OK, "ff_runtime_tune: %s", ctx.err_msg);
  CHECK(SuiteSparse_config.malloc_func == ff_malloc && SuiteSparse_config.calloc_func == ff_calloc &&
            SuiteSparse_config.realloc_func == ff_realloc,
        "tuned: footfe's allocators not installed");
  lives();
  ff_runtime_restore();
  CHECK(SuiteSparse_config.malloc_func == malloc && SuiteSparse_config.calloc_func == calloc &&
            SuiteSparse_config.realloc_func == realloc,
        "restored: the C library's allocators not back");
  ff_runtime_restore(); /* a second restore is harmless */
  o.blas_serial_flops = -1;
  ff_ctx_init(&ctx);
  CHECK(ff_runtime_tune(&o, &ctx) == FF_ERR_INPUT, "a negative blas_serial_flops accepted");
}

int main(void) {
  *(void **)&blas_get = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
  omp_set_max_active_levels(3);
  host_allocators();
  laplacian();
  const int blas_host = blas_get ? blas_get() : 0;
  untuned(blas_host);
  tuned(blas_host);
  if (fails) fprintf(stderr, "test_core_runtime: %d checks failed\n", fails);
  return fails ? 1 : 0;
}
