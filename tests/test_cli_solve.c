/* The footfe program end to end: exit codes (0 converged, 1 bad input, 2 not converged),
 * messages naming file and line for each malformed deck of tests/decks/bad, the files written by
 * a successful and by a failed solve, and equilibrium of the shipped example (the reactions of
 * the supports balance the 600 N applied, to the Newton tolerance 1e-4).
 * ctest-label: regression
 * ctest-timeout: 600 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../bench/box_deck.h"
#include "ff_test_model.h"

static char tmp[256];
static const char *footfe;

/* Run footfe with args; capture stderr into err (size n); return the exit status. */
static int run(const char *args, char *err, size_t n) {
  char cmd[4096], errfile[512];
  snprintf(errfile, sizeof(errfile), "%s/stderr.txt", tmp);
  snprintf(cmd, sizeof(cmd), "%s %s > /dev/null 2> %s", footfe, args, errfile);
  int st = system(cmd);
  FILE *f = fopen(errfile, "r");
  size_t k = f ? fread(err, 1, n - 1, f) : 0;
  err[k] = 0;
  if (f) fclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int exists(const char *dir, const char *name) {
  char p[1024];
  struct stat sb;
  snprintf(p, sizeof(p), "%s/%s", dir, name);
  return stat(p, &sb) == 0 && sb.st_size > 0;
}

int main(void) {
  footfe = getenv("FF_FOOTFE");
  const char *src = getenv("FF_SOURCE_DIR");
  if (!footfe || !src) TM_FAIL("FF_FOOTFE and FF_SOURCE_DIR must be set (ctest sets them)");
  snprintf(tmp, sizeof(tmp), "/tmp/footfe_cli_XXXXXX");
  if (!mkdtemp(tmp)) TM_FAIL("mkdtemp");
  char err[8192], args[2048], out[512];

  if (run("--help", err, sizeof(err)) != 0) TM_FAIL("--help should exit 0");
  if (run("--version", err, sizeof(err)) != 0) TM_FAIL("--version should exit 0");
  if (run("frobnicate", err, sizeof(err)) != 1 || !strstr(err, "unknown command")) TM_FAIL("unknown command: %s", err);
  if (run("solve", err, sizeof(err)) != 1 || !strstr(err, "usage")) TM_FAIL("solve without arguments: %s", err);
  snprintf(args, sizeof(args), "solve %s/cases/tissue_column.inp -o %s/x --bogus", src, tmp);
  if (run(args, err, sizeof(err)) != 1 || !strstr(err, "--bogus")) TM_FAIL("unknown option: %s", err);
  snprintf(args, sizeof(args), "solve %s/no/such/deck.inp -o %s/x", src, tmp);
  if (run(args, err, sizeof(err)) != 1 || !strstr(err, "deck.inp")) TM_FAIL("missing deck: %s", err);

  /* Every malformed deck: exit 1 and the expected "<file>:<line>:" and text. */
  char bad[1024];
  snprintf(bad, sizeof(bad), "%s/tests/decks/bad", src);
  DIR *d = opendir(bad);
  if (!d) TM_FAIL("cannot open %s", bad);
  struct dirent *de;
  int nbad = 0;
  while ((de = readdir(d))) {
    size_t L = strlen(de->d_name);
    if (L < 5 || strcmp(de->d_name + L - 4, ".inp")) continue;
    char path[1536], line[512];
    snprintf(path, sizeof(path), "%s/%s", bad, de->d_name);
    FILE *f = fopen(path, "r");
    if (!f || !fgets(line, sizeof(line), f)) TM_FAIL("cannot read %s", path);
    fclose(f);
    int lno;
    char want[400];
    if (sscanf(line, "** expect: %d: %399[^\n]", &lno, want) != 2) TM_FAIL("%s: no '** expect:' line", path);
    snprintf(args, sizeof(args), "solve %s -o %s/bad_out --quiet", path, tmp);
    int code = run(args, err, sizeof(err));
    char tag[64];
    snprintf(tag, sizeof(tag), ".inp:%d:", lno);
    if (code != 1 || !strstr(err, tag) || !strstr(err, want))
      TM_FAIL("%s: exit %d (want 1), stderr '%s' (want '%s' and '%s')", de->d_name, code, err, tag, want);
    nbad++;
  }
  closedir(d);
  if (nbad < 20) TM_FAIL("only %d malformed decks found", nbad);
  if (exists(tmp, "bad_out/result.vtu")) TM_FAIL("a bad deck left a result.vtu");

  /* The shipped example converges; reactions balance the applied 600 N. */
  snprintf(out, sizeof(out), "%s/ok", tmp);
  snprintf(args, sizeof(args), "solve %s/cases/tissue_column.inp -o %s --quiet", src, out);
  int code = run(args, err, sizeof(err));
  if (code != 0) TM_FAIL("tissue_column: exit %d: %s", code, err);
  const char *files[] = {"result.vtu", "result.pvd", "nodes.csv", "elements.csv", "summary.json",
                         "node_print_BOTTOM.csv", "el_print_LIGAMENT.csv"};
  for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++)
    if (!exists(out, files[i])) TM_FAIL("tissue_column: %s missing", files[i]);
  int n;
  char p[1024];
  snprintf(p, sizeof(p), "%s/nodes.csv", out);
  FILE *f = fopen(p, "r");
  char line[1024];
  double rz = 0;
  n = 0;
  if (!f || !fgets(line, sizeof(line), f)) TM_FAIL("cannot read %s", p);
  while (fgets(line, sizeof(line), f)) {
    double v[10];
    int id;
    if (sscanf(line, "%d,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &id, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
               &v[7], &v[8]) == 10) {
      rz += v[8];
      n++;
    }
  }
  fclose(f);
  /* Equilibrium holds to the Newton tolerance (relative residual 1e-4 of the applied load). */
  if (fabs(rz - 600.0) > 600.0 * 1e-4) TM_FAIL("tissue_column: sum of vertical reactions %.9g N, applied 600 N", rz);

  /* A solve that cannot converge: exit 2, the last converged state written, the reason given. */
  box_deck b = {0, 10, 2, 2, 100, 10, 10, 1, 1000, 0.3, 1, 1, 1e5, 0};
  char deck[600];
  snprintf(deck, sizeof(deck), "%s/hopeless.inp", tmp);
  if (box_deck_write(&b, deck) != 0) TM_FAIL("cannot write %s", deck);
  snprintf(out, sizeof(out), "%s/fail", tmp);
  snprintf(args, sizeof(args), "solve %s -o %s --quiet", deck, out);
  code = run(args, err, sizeof(err));
  if (code != 2 || !strstr(err, "did not converge")) TM_FAIL("hopeless deck: exit %d, stderr %s", code, err);
  if (!exists(out, "result.vtu") || !exists(out, "summary.json")) TM_FAIL("hopeless deck: last state not written");
  snprintf(p, sizeof(p), "%s/summary.json", out);
  f = fopen(p, "r");
  size_t k = f ? fread(err, 1, sizeof(err) - 1, f) : 0;
  err[k] = 0;
  if (f) fclose(f);
  if (!strstr(err, "\"converged\":\tfalse")) TM_FAIL("hopeless deck: summary does not say converged false");

  /* A part without supports: exit 1 naming the rigid-body mode. */
  snprintf(deck, sizeof(deck), "%s/floating.inp", tmp);
  f = fopen(deck, "w");
  fprintf(f, "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n5,0,0,1\n6,1,0,1\n7,1,1,1\n8,0,1,1\n"
             "*ELEMENT, TYPE=C3D8, ELSET=E\n1,1,2,3,4,5,6,7,8\n*MATERIAL, NAME=M\n*ELASTIC\n100, 0.3\n"
             "*SOLID SECTION, ELSET=E, MATERIAL=M\n\n*BOUNDARY\n1, 3, 3, 0\n*STEP\n*STATIC\n*CLOAD\n7, 3, -1\n*END STEP\n");
  fclose(f);
  snprintf(args, sizeof(args), "solve %s -o %s/float --quiet", deck, tmp);
  code = run(args, err, sizeof(err));
  if (code != 1 || !strstr(err, "rigid-body")) TM_FAIL("floating part: exit %d, stderr %s", code, err);

  snprintf(args, sizeof(args), "rm -rf %s", tmp);
  if (system(args) != 0) return 1;
  return 0;
}
