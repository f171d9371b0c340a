/* Helpers that tests share for running programs and reading what they wrote: run a shell command
 * and get its exit status (optionally with its stderr), read a whole file, test for a file, make
 * and remove a scratch directory. Header-only, test use only (tests/ff_test_model.h builds models;
 * this one does not need the library). */
#ifndef FF_TEST_UTIL_H
#define FF_TEST_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* A check that reports file and line and counts the failure in `counter` instead of stopping,
 * for tests that report every failed check before they exit non-zero (wrap it as
 * #define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)). */
#define TU_CHECK(counter, cond, ...)                  \
  do {                                                \
    if (!(cond)) {                                    \
      fprintf(stderr, "%s:%d: ", __FILE__, __LINE__); \
      fprintf(stderr, __VA_ARGS__);                   \
      fputc('\n', stderr);                            \
      (counter)++;                                    \
    }                                                 \
  } while (0)

/* Run cmd through the shell: its exit status, or -1 when it did not exit normally (killed by a
 * signal, no shell), so that a crash never passes for a particular exit code. */
static inline int tu_run(const char *cmd) {
  int st = system(cmd);
  return (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
}

/* 1 if prog is on PATH (for tests that skip without an optional program such as ccx). */
static inline int tu_have(const char *prog) {
  char cmd[512];
  snprintf(cmd, sizeof(cmd), "command -v '%s' > /dev/null 2>&1", prog);
  return tu_run(cmd) == 0;
}

/* Up to n - 1 bytes of the file into buf, NUL-terminated (empty if it cannot be read); the count. */
static inline size_t tu_read_text(const char *path, char *buf, size_t n) {
  FILE *f = fopen(path, "rb");
  size_t k = f ? fread(buf, 1, n - 1, f) : 0;
  buf[k] = '\0';
  if (f) fclose(f);
  return k;
}

/* Run cmd with stdout discarded and stderr into errpath, then read stderr into err (size n, see
 * tu_read_text); the exit status as tu_run gives it. */
static inline int tu_run_capture(const char *cmd, const char *errpath, char *err, size_t n) {
  size_t len = strlen(cmd) + strlen(errpath) + 32;
  char *full = malloc(len);
  if (!full) return -1;
  snprintf(full, len, "%s > /dev/null 2> '%s'", cmd, errpath);
  int code = tu_run(full);
  free(full);
  tu_read_text(errpath, err, n);
  return code;
}

/* The whole file, NUL-terminated, in a buffer the caller frees; *len (if not NULL) gets its size
 * without the NUL. NULL if the file cannot be read completely. */
static inline char *tu_slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *buf = NULL;
  long n = -1;
  if (fseek(f, 0, SEEK_END) == 0) n = ftell(f);
  if (n >= 0 && fseek(f, 0, SEEK_SET) == 0 && (buf = malloc((size_t)n + 1)) != NULL) {
    if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
      free(buf);
      buf = NULL;
    } else {
      buf[n] = '\0';
      if (len) *len = (size_t)n;
    }
  }
  fclose(f);
  return buf;
}

/* Write text to path (a deck, an expected-values file); 0 on success. */
static inline int tu_write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (!f) return -1;
  int bad = fputs(text, f) < 0;
  return (fclose(f) != 0 || bad) ? -1 : 0;
}

/* The mesh part of a one-hex deck: a 10 mm cube (nodes 1-4 at z = 0, 5-8 at z = 10), node sets
 * BOTTOM and TOP, the C3D8 element 1 in element set E; a test appends material, section, steps. */
#define TU_CUBE_MESH                                                                         \
  "*NODE\n1,0,0,0\n2,10,0,0\n3,10,10,0\n4,0,10,0\n5,0,0,10\n6,10,0,10\n7,10,10,10\n8,0,10,10\n" \
  "*NSET, NSET=TOP\n5, 6, 7, 8\n*NSET, NSET=BOTTOM\n1, 2, 3, 4\n"                            \
  "*ELEMENT, TYPE=C3D8, ELSET=E\n1,1,2,3,4,5,6,7,8\n"

/* Size of the file in bytes, -1 if it does not exist. */
static inline long tu_file_size(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

static inline int tu_exists(const char *path) { return tu_file_size(path) >= 0; }

/* The project's ../shared folder (beside the source tree, or beside its parent for a worktree
 * one level down) holding the file probe (a path relative to it), into shared (size n): 1 if
 * found, 0 if not (the tests that read it then skip). */
static inline int tu_find_shared(const char *src, const char *probe, char *shared, size_t n) {
  static const char *const rel[2] = {"../shared", "../../shared"};
  for (int i = 0; i < 2; i++) {
    char path[8192];
    if ((size_t)snprintf(shared, n, "%s/%s", src, rel[i]) >= n) return 0;
    snprintf(path, sizeof(path), "%s/%s", shared, probe);
    if (tu_exists(path)) return 1;
  }
  return 0;
}

/* A fresh directory /tmp/<prefix>_XXXXXX; its name in dir (size n). 0 on success. */
static inline int tu_mkdtemp(char *dir, size_t n, const char *prefix) {
  if ((size_t)snprintf(dir, n, "/tmp/%s_XXXXXX", prefix) >= n) return -1;
  return mkdtemp(dir) ? 0 : -1;
}

/* Copy cases/<name>.yaml of the source tree src to <dir>/cases/<name>_<tag>.yaml (its name in
 * dst, size n), with its ../meshes/ and ../materials/ paths pointing into src and the sed
 * expression edit (may be NULL) applied: a shipped case changed for one test. 0 on success. */
static inline int tu_case_copy(const char *src, const char *name, const char *dir, const char *tag, const char *edit,
                               char *dst, size_t n) {
  if ((size_t)snprintf(dst, n, "%s/cases/%s_%s.yaml", dir, name, tag) >= n) return -1;
  size_t len = 3 * strlen(src) + strlen(name) + strlen(dir) + strlen(dst) + (edit ? strlen(edit) : 0) + 256;
  char *cmd = malloc(len);
  if (!cmd) return -1;
  snprintf(cmd, len,
           "mkdir -p '%s/cases' && sed -e 's#\\.\\./meshes/#%s/meshes/#g' -e 's#\\.\\./materials/#%s/materials/#g' "
           "%s%s%s '%s/cases/%s.yaml' > '%s'",
           dir, src, src, edit ? "-e '" : "", edit ? edit : "", edit ? "'" : "", src, name, dst);
  int rc = tu_run(cmd);
  free(cmd);
  return rc;
}

/* The number printed right after key in text (NAN if key is not there). */
static inline double tu_number_after(const char *text, const char *key) {
  const char *p = text ? strstr(text, key) : NULL;
  return p ? atof(p + strlen(key)) : 0.0 / 0.0;
}

/* Wall-clock seconds (monotonic). */
static inline double tu_wtime(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Run "cmd > logpath 2>&1", read the log into log (n bytes); the exit status as tu_run gives it;
 * *secs (may be NULL) the wall time it took. */
static inline int tu_run_log(const char *cmd, const char *logpath, char *log, size_t n, double *secs) {
  size_t len = strlen(cmd) + strlen(logpath) + 16;
  char *full = malloc(len);
  if (!full) return -1;
  snprintf(full, len, "%s > '%s' 2>&1", cmd, logpath);
  const double t0 = tu_wtime();
  int rc = tu_run(full);
  if (secs) *secs = tu_wtime() - t0;
  free(full);
  tu_read_text(logpath, log, n);
  return rc;
}

/* The supports' reaction of a standing solve: the sum of the RF columns (8-10) of footfe solve's
 * nodes.csv over its fixed nodes; their number (0 if the file cannot be read). */
static inline int tu_support_reaction(const char *nodes_csv, double r[3]) {
  FILE *f = fopen(nodes_csv, "r");
  char line[1024];
  int n = 0;
  r[0] = r[1] = r[2] = 0;
  while (f && fgets(line, sizeof(line), f)) {
    if (line[0] == '#' || !strncmp(line, "id,", 3)) continue;
    double v[10];
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7],
               &v[8], &v[9]) == 10)
      r[0] += v[7], r[1] += v[8], r[2] += v[9], n++;
  }
  if (f) fclose(f);
  return n;
}

/* rm -rf dir; 0 on success. */
static inline int tu_rmrf(const char *dir) {
  size_t len = strlen(dir) + 16;
  char *cmd = malloc(len);
  if (!cmd) return -1;
  snprintf(cmd, len, "rm -rf '%s'", dir);
  int code = tu_run(cmd);
  free(cmd);
  return code;
}

#endif
