/* ffbench: footfe against CalculiX on identical structured hex8 decks, side by side.
 *
 * For each case it writes one deck, runs `footfe solve` and `ccx` on it (each as a child
 * process, wall time and peak memory measured by the parent), and prints wall time, peak
 * memory, Newton iterations, the footfe/ccx time ratio and the relative difference of the
 * answers (mean tip deflection, or total reaction for the block). It then times CHOLMOD alone
 * on footfe's own assembled tangent of each case (analysis once, then factorisations) and
 * compares footfe's factorisation rate with it. This prints figures; it asserts nothing.
 *
 * usage: ffbench [--quick] [--all] [--only TEXT] [--repeat N] [--method M] [--linear-solver S] [--tol R E]
 *                [--threads N] [--footfe PATH] [--keep DIR]
 *   --quick   small cases only (seconds), to check the benchmark itself runs
 *   --repeat N run footfe and ccx N times each, alternating, and report the fastest run of each.
 *             Default: three times for a case whose first runs both took under 10 s, once
 *             otherwise (on a shared or virtual machine a single sub-second run varies by tens
 *             of percent; a minutes-long one by a few)
 *   --only    only the cases whose name contains TEXT
 *   --all     include the NLGEOM 64k-element block (ccx needs about 20 minutes for it here)
 *   --tol R E footfe's Newton tolerances (--tol-force R --tol-energy E; default footfe's own)
 *   --method M footfe's iteration method (newton or bfgs; default footfe's own, bfgs)
 *   --linear-solver S footfe's linear solver (cholmod or umfpack; default footfe's own, cholmod) */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cholmod.h>
#include <cjson/cJSON.h>

#include "../bench/box_deck.h"
#include "footfe/diag.h"
#include "footfe/footfe.h"
#include "footfe/runtime.h"

typedef struct run_stat {
  double wall;     /* s */
  double rss_mb;   /* peak resident memory of the child, MiB */
  int status;      /* exit status */
} run_stat;

/* Run argv in dir with stdout/stderr to logfile; measure wall time and peak memory. */
static run_stat run_child(const char *dir, char *const argv[], const char *logfile, const char *threads) {
  run_stat rs = {0, 0, -1};
  double t0 = ff_wtime();
  pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir) != 0) _exit(127);
    FILE *f = freopen(logfile, "w", stdout);
    if (!f) _exit(127);
    dup2(fileno(stdout), fileno(stderr));
    setenv("OMP_NUM_THREADS", threads, 1);
    setenv("CCX_NPROC_STIFFNESS", threads, 1);
    setenv("CCX_NPROC_EQUATION_SOLVER", threads, 1);
    execvp(argv[0], argv);
    _exit(127);
  }
  int st;
  struct rusage ru;
  if (pid < 0 || wait4(pid, &st, 0, &ru) < 0) return rs;
  rs.wall = ff_wtime() - t0;
  rs.rss_mb = ru.ru_maxrss / 1024.0;
  rs.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return rs;
}

/* Newton iterations reported in ccx's .sta file (sum of the "ATT/ITRS" column). */
static int ccx_iterations(const char *sta) {
  FILE *f = fopen(sta, "r");
  if (!f) return -1;
  char line[512];
  int total = 0;
  while (fgets(line, sizeof(line), f)) {
    int step, inc, att, iters;
    if (sscanf(line, "%d %d %d %d", &step, &inc, &att, &iters) == 4) total += iters;
  }
  fclose(f);
  return total;
}

static int json_int(const char *path, const char *key, double *out) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  static char buf[1 << 22];
  size_t n = fread(buf, 1, sizeof(buf) - 1, f);
  fclose(f);
  buf[n] = 0;
  cJSON *j = cJSON_Parse(buf);
  if (!j) return -1;
  const char *dot = strchr(key, '.');
  cJSON *it;
  if (dot) {
    char head[64];
    snprintf(head, sizeof(head), "%.*s", (int)(dot - key), key);
    it = cJSON_GetObjectItem(cJSON_GetObjectItem(j, head), dot + 1);
  } else {
    it = cJSON_GetObjectItem(j, key);
  }
  int ok = cJSON_IsNumber(it);
  if (ok) *out = it->valuedouble;
  cJSON_Delete(j);
  return ok ? 0 : -1;
}

/* Bare CHOLMOD on footfe's tangent of the deck at the reference state: default CHOLMOD
 * settings (supernodal, its default ordering), one analysis, three factorisations; returns the
 * first factorisation's time (which pays for the factor's memory, as a single solve does), the
 * best of the three, and the flop count. */
static int bare_cholmod(const char *deck, double *t_best, double *flops, double *t_first) {
  int rc = -1;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model m;
  ff_model_init(&m);
  ff_diag_assembler as = NULL;
  ff_csc K = {0};
  unsigned char *fixed = NULL;
  if (ff_inp_read(deck, &m, &ctx) != FF_OK || ff_diag_assembler_create(&m, &as, &ctx) != FF_OK) goto done;
  fixed = calloc(3 * (size_t)m.nnode, 1);
  if (!fixed) goto done;
  for (int q = 0; q < m.step[0].nbc; q++) fixed[3 * m.step[0].bc[q].node + m.step[0].bc[q].dof] = 1;
  ff_diag_state st = {.u = NULL, .nlgeom = 1, .fixed = fixed, .diag_fixed = 1.0};
  if (ff_diag_assemble(as, &st, &K, NULL, NULL, &ctx) != FF_OK) goto done;
  cholmod_common cm;
  cholmod_start(&cm);
  cholmod_sparse A = {0};
  A.nrow = A.ncol = (size_t)K.n;
  A.nzmax = (size_t)K.colptr[K.n];
  A.p = K.colptr;
  A.i = K.rowind;
  A.x = K.val;
  A.stype = 1;
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  cholmod_factor *L = cholmod_analyze(&A, &cm);
  *flops = cm.fl;
  *t_best = 1e30;
  for (int k = 0; L && k < 3; k++) {
    double t0 = ff_wtime();
    cholmod_factorize(&A, L, &cm);
    double t = ff_wtime() - t0;
    if (k == 0) *t_first = t;
    if (t < *t_best) *t_best = t;
  }
  rc = L ? 0 : -1;
  cholmod_free_factor(&L, &cm);
  cholmod_finish(&cm);
done:
  ff_csc_free(&K);
  ff_diag_assembler_destroy(&as);
  ff_model_free(&m);
  free(fixed);
  return rc;
}

typedef struct bcase {
  const char *name;
  box_deck b;
} bcase;

int main(int argc, char **argv) {
  /* This process only times bare CHOLMOD beside footfe's runs, which are child processes tuned by
   * footfe itself: of footfe's process tuning it takes only the parking of OpenBLAS's pool (which
   * would otherwise spin on a core the child wants), so that the bare baseline keeps CHOLMOD's
   * defaults, its allocators and its OpenMP regions included. */
  ff_runtime_opts rt = {.blas_park = 1};
  ff_runtime_tune(&rt, NULL);
  const char *footfe = NULL, *keep = NULL, *threads = "2", *only = NULL, *tolf = NULL, *tole = NULL, *method = NULL,
             *linsol = NULL;
  int quick = 0, all = 0, repeat = 0; /* 0: by case, see --repeat */
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--quick")) quick = 1;
    else if (!strcmp(argv[i], "--all")) all = 1;
    else if (!strcmp(argv[i], "--threads") && i + 1 < argc) threads = argv[++i];
    else if (!strcmp(argv[i], "--footfe") && i + 1 < argc) footfe = argv[++i];
    else if (!strcmp(argv[i], "--keep") && i + 1 < argc) keep = argv[++i];
    else if (!strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
    else if (!strcmp(argv[i], "--repeat") && i + 1 < argc && atoi(argv[i + 1]) > 0) repeat = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--method") && i + 1 < argc) method = argv[++i];
    else if (!strcmp(argv[i], "--linear-solver") && i + 1 < argc) linsol = argv[++i];
    else if (!strcmp(argv[i], "--tol") && i + 2 < argc) {
      tolf = argv[++i];
      tole = argv[++i];
    }
    else {
      fprintf(stderr, "usage: ffbench [--quick] [--all] [--only TEXT] [--repeat N] [--method newton|bfgs] "
              "[--linear-solver cholmod|umfpack] [--tol R E] [--threads N] [--footfe PATH] [--keep DIR]\n");
      return 1;
    }
  }
  static char self_dir[4096], footfe_path[4200];
  if (!footfe) {
    ssize_t k = readlink("/proc/self/exe", self_dir, sizeof(self_dir) - 1);
    if (k <= 0) return 1;
    self_dir[k] = 0;
    char *slash = strrchr(self_dir, '/');
    if (slash) *slash = 0;
    snprintf(footfe_path, sizeof(footfe_path), "%s/footfe", self_dir);
    footfe = footfe_path;
  }
  int have_ccx = system("command -v ccx > /dev/null 2>&1") == 0;
  char dir[512];
  if (keep) {
    snprintf(dir, sizeof(dir), "%s", keep);
    mkdir(dir, 0777);
  } else {
    snprintf(dir, sizeof(dir), "/tmp/ffbench_XXXXXX");
    if (!mkdtemp(dir)) return 1;
  }
  const double E = 1000, nu = 0.3;
  /* Cantilever L x 10 x 10 mm ... sizes as nx x ny x nz; the 140x14x14 cantilever is 27 440
   * hex8 with 94 500 free dofs, the 40^3 block 64 000 hex8. */
  bcase full[] = {
      {"cantilever lin 1k", {0, 40, 5, 5, 200, 25, 25, 0, E, nu, 0, 1, 10.0, 0}},
      {"cantilever lin 8k", {0, 80, 10, 10, 200, 25, 25, 0, E, nu, 0, 1, 10.0, 0}},
      {"cantilever lin 27k", {0, 140, 14, 14, 200, 20, 20, 0, E, nu, 0, 1, 10.0, 0}},
      {"block lin 64k", {1, 40, 40, 40, 40, 40, 40, 0, E, nu, 0, 1, 1.0, 0}},
      {"cantilever neo NL 1k", {0, 40, 5, 5, 200, 25, 25, 1, E, nu, 1, 4, 2000.0, 1}},
      {"cantilever neo NL 8k", {0, 80, 10, 10, 200, 25, 25, 1, E, nu, 1, 4, 2000.0, 1}},
      {"cantilever neo NL 27k", {0, 140, 14, 14, 200, 20, 20, 1, E, nu, 1, 4, 1000.0, 1}},
      {"block neo NL 27k", {1, 30, 30, 30, 40, 40, 40, 1, 10, 0.45, 1, 4, 8.0, 1}},
      {"block neo NL 64k", {1, 40, 40, 40, 40, 40, 40, 1, 10, 0.45, 1, 4, 8.0, 1}},
  };
  bcase small[] = {
      {"cantilever lin 1k", {0, 40, 5, 5, 200, 25, 25, 0, E, nu, 0, 1, 10.0, 0}},
      {"cantilever neo NL 1k", {0, 40, 5, 5, 200, 25, 25, 1, E, nu, 1, 4, 2000.0, 1}},
      {"block neo NL 4k", {1, 16, 16, 16, 40, 40, 40, 1, 10, 0.45, 1, 4, 8.0, 1}},
  };
  bcase *cases = quick ? small : full;
  int ncase = quick ? (int)(sizeof(small) / sizeof(small[0])) : (int)(sizeof(full) / sizeof(full[0]));

  fflush(stdout);
  printf("footfe vs CalculiX (%s), %s threads, footfe method %s, linear solver %s, tolerances %s %s, decks in %s\n",
         have_ccx ? "ccx found" : "ccx NOT found", threads, method ? method : "default", linsol ? linsol : "default",
         tolf ? tolf : "default", tole ? tole : "", dir);
  printf("%-22s %7s %7s | %8s %7s %5s %4s | %8s %7s %5s | %7s %9s | %9s %9s %6s | %4s\n", "case", "hex8", "dofs",
         "footfe s", "MiB", "iters", "fact", "ccx s", "MiB", "iters", "ccx/ff", "rel.diff", "ff GF/s", "bare GF/s",
         "ratio", "runs");
  for (int c = 0; c < ncase; c++) {
    const box_deck *b = &cases[c].b;
    if (only && !strstr(cases[c].name, only)) continue;
    if (!quick && !all && !only && strstr(cases[c].name, "NL 64k")) continue;
    char deck[1024], job[64], out[1024], log[1024], path[2048];
    snprintf(job, sizeof(job), "case%d", c);
    snprintf(deck, sizeof(deck), "%s/%s.inp", dir, job);
    if (box_deck_write(b, deck) != 0) {
      fprintf(stderr, "cannot write %s\n", deck);
      return 1;
    }
    snprintf(out, sizeof(out), "%s/%s.footfe", dir, job);
    snprintf(log, sizeof(log), "%s/%s.footfe.log", dir, job);
    char *fargv[20] = {(char *)footfe, "solve", deck, "-o", out, "--quiet", "--no-series", "--threads", (char *)threads};
    int na = 9;
    if (method) fargv[na++] = "--method", fargv[na++] = (char *)method;
    if (linsol) fargv[na++] = "--linear-solver", fargv[na++] = (char *)linsol;
    if (tolf) fargv[na++] = "--tol-force", fargv[na++] = (char *)tolf, fargv[na++] = "--tol-energy", fargv[na++] = (char *)tole;
    fargv[na] = NULL;
    fflush(stdout);
    char ccx_log[1024];
    snprintf(ccx_log, sizeof(ccx_log), "%s/%s.ccx.log", dir, job);
    char *cargv[] = {"ccx", "-i", job, NULL};
    run_stat rf = {0, 0, -1}, rc = {0, 0, -1};
    double tfac = 0; /* the factorisation time of the run kept, not of the last one */
    int runs = repeat > 0 ? repeat : 1;
    snprintf(path, sizeof(path), "%s/summary.json", out);
    for (int r = 0; r < runs; r++) {
      run_stat f1 = run_child(dir, fargv, log, threads);
      if (r == 0 || (f1.status == 0 && f1.wall < rf.wall)) {
        rf = f1;
        json_int(path, "wall_time_s.factorisation", &tfac);
      }
      if (have_ccx) {
        run_stat c1 = run_child(dir, cargv, ccx_log, threads);
        if (r == 0 || (c1.status == 0 && c1.wall < rc.wall)) rc = c1;
      }
      if (r == 0 && repeat == 0 && rf.wall < 10 && (!have_ccx || rc.wall < 10)) runs = 3;
    }
    double iters = -1, dofs = -1, flops = 0, nfac = 0; /* the same in every run */
    json_int(path, "newton_iterations", &iters);
    json_int(path, "free_dofs", &dofs);
    json_int(path, "factor_flops", &flops);
    if (json_int(path, "factorisations", &nfac) != 0 || nfac <= 0) nfac = iters > 0 ? iters : 1;
    int n1;
    snprintf(path, sizeof(path), "%s/node_print_TIP.csv", out);
    double af = b->cube ? box_footfe_sum(path, "rfz", &n1) : box_footfe_tip_uz(path, &n1);

    int ci = -1;
    double ac = 0.0 / 0.0;
    if (have_ccx) {
      snprintf(path, sizeof(path), "%s/%s.sta", dir, job);
      ci = ccx_iterations(path);
      if (ci <= 0 && !b->nlgeom) ci = 1;
      snprintf(path, sizeof(path), "%s/%s.dat", dir, job);
      ac = b->cube ? box_ccx_sum_z(path, "forces (fx,fy,fz)", &n1) : box_ccx_tip_uz(path, &n1);
    }
    double tb = 0, fb = 0, tl = 0;
    bare_cholmod(deck, &tb, &fb, &tl);
    double rate_ff = tfac > 0 ? flops * nfac / tfac / 1e9 : 0;
    /* The same work done bare: a first factorisation (which pays for the factor's memory) and
     * nfac - 1 repeated ones at the best repeated time. */
    double t_same = tl + (nfac - 1) * tb;
    double rate_bare = t_same > 0 ? fb * nfac / t_same / 1e9 : 0;
    printf("%-22s %7d %7.0f | %8.2f %7.0f %5.0f %4.0f | %8.2f %7.0f %5d | %7.2f %9.2e | %9.1f %9.1f %6.2f | %4d%s%s\n",
           cases[c].name, b->nx * b->ny * b->nz, dofs, rf.wall, rf.rss_mb, iters, nfac, rc.wall, rc.rss_mb, ci,
           rc.wall > 0 ? rc.wall / rf.wall : 0.0, fabs(af - ac) / fabs(ac), rate_ff, rate_bare,
           rate_bare > 0 ? rate_ff / rate_bare : 0.0, runs, rf.status ? "  [footfe failed]" : "",
           (have_ccx && rc.status) ? "  [ccx failed]" : "");
    fflush(stdout);
  }
  printf("iters: iterations of every kind (footfe) and Newton iterations (ccx); fact: footfe's tangent factorisations\n"
         "(fewer than its iterations with BFGS). "
         "footfe s, ccx s: wall time of the whole program run, the fastest of `runs` runs of each (alternating).\n"
         "ccx/ff: ccx wall time over footfe wall time (higher is faster footfe). rel.diff: |footfe - ccx| / |ccx| of\n"
         "the mean tip deflection (cantilevers) or total reaction (blocks). ff GF/s: footfe's factorisation rate over the\n"
         "whole solve (CHOLMOD flop count x factorisations / factorisation time); bare GF/s: plain\n"
         "cholmod_factorize calls with CHOLMOD's default settings (its ordering, amalgamation and OpenMP regions) on\n"
         "the same matrix doing the same work: a first call, which pays for the factor's\n"
         "memory as footfe's first does, and fact - 1 calls at the best time of three calls.\n");
  if (!keep) {
    char cmd[600];
    snprintf(cmd, sizeof(cmd), "rm -rf %s", dir);
    if (system(cmd) != 0) return 1;
  }
  return 0;
}
