/* The footfe program end to end: exit codes (0 converged, 1 bad input, 2 not converged),
 * messages naming file and line for each malformed deck of tests/decks/bad, the files written by
 * a successful and by a failed solve, and equilibrium of the shipped example (the reactions of
 * the supports balance the 600 N applied, to the Newton tolerance 1e-4), --method (its
 * errors, summary.json's method and counters, the same answer by either method) and
 * --linear-solver (its errors; umfpack gives the shipped example's answer and finds the
 * rigid-body mode of a part without supports as cholmod does).
 * ctest-label: regression
 * ctest-timeout: 600 */
#include <dirent.h>

#include "../bench/box_deck.h"
#include "ff_test_model.h"
#include "ff_test_util.h"

static char tmp[256];
static const char *footfe;

/* Run footfe with args; capture stderr into err (size n); return the exit status. */
static int run(const char *args, char *err, size_t n) {
  char cmd[4096], errfile[512];
  snprintf(errfile, sizeof(errfile), "%s/stderr.txt", tmp);
  snprintf(cmd, sizeof(cmd), "%s %s", footfe, args);
  return tu_run_capture(cmd, errfile, err, n);
}

static int exists(const char *dir, const char *name) {
  char p[1024];
  snprintf(p, sizeof(p), "%s/%s", dir, name);
  return tu_file_size(p) > 0;
}

/* The number after "key": in a summary.json text (NAN if the key is missing). */
static double json_number(const char *text, const char *key) {
  char pat[128];
  snprintf(pat, sizeof(pat), "\"%s\":", key);
  const char *p = strstr(text, pat);
  return p ? strtod(p + strlen(pat), NULL) : NAN;
}

/* --method: a bad or missing value is an error naming the option; each method reaches the
 * solver (summary.json says which ran), converges on a one-hex NLGEOM deck and gives the same
 * top displacement to 1e-4 of it (the relative residual both stop at; here they agree to 1e-8). */
static void check_method(char *err, size_t n) {
  char deck[512], args[2048], out[600], path[700], text[8192];
  snprintf(deck, sizeof(deck), "%s/cube.inp", tmp);
  if (tu_write_text(deck, TU_CUBE_MESH "*MATERIAL, NAME=M\n*HYPERELASTIC, NEO HOOKE\n0.5, 0.1\n"
                          "*SOLID SECTION, ELSET=E, MATERIAL=M\n\n*BOUNDARY\nBOTTOM, 1, 3, 0\n"
                          "*STEP, NLGEOM\n*STATIC\n0.5, 1.0\n*CLOAD\nTOP, 3, -2\n*NODE PRINT, NSET=TOP, FREQUENCY=0\nU\n*END STEP\n"))
    TM_FAIL("cannot write %s", deck);
  snprintf(args, sizeof(args), "solve %s -o %s/m --method lbfgs", deck, tmp);
  if (run(args, err, n) != 1 || !strstr(err, "--method") || !strstr(err, "'lbfgs'"))
    TM_FAIL("--method lbfgs: want exit 1 naming the option and the value, got: %s", err);
  snprintf(args, sizeof(args), "solve %s -o %s/m --method", deck, tmp);
  if (run(args, err, n) != 1 || !strstr(err, "--method expects a value")) TM_FAIL("--method without a value: %s", err);
  const char *methods[] = {"newton", "bfgs", NULL};
  double uz[3];
  for (int k = 0; k < 3; k++) {
    const char *name = methods[k] ? methods[k] : "bfgs"; /* no option: the default, BFGS */
    snprintf(out, sizeof(out), "%s/method_%d", tmp, k);
    snprintf(args, sizeof(args), "solve %s -o %s --quiet --no-series%s%s", deck, out, methods[k] ? " --method " : "",
             methods[k] ? methods[k] : "");
    int code = run(args, err, n);
    if (code != 0) TM_FAIL("%s: exit %d: %s", args, code, err);
    snprintf(path, sizeof(path), "%s/summary.json", out);
    tu_read_text(path, text, sizeof(text));
    char want[64];
    snprintf(want, sizeof(want), "\"method\":\t\"%s\"", name);
    if (!strstr(text, want)) TM_FAIL("%s: summary.json does not say %s", args, want);
    double its = json_number(text, "newton_iterations"), nf = json_number(text, "factorisations"),
           nq = json_number(text, "quasi_newton_iterations");
    if (!(its >= 1) || !(nf >= 1) || !(nq >= 0) || nf > its)
      TM_FAIL("%s: iterations %g, factorisations %g, quasi-Newton iterations %g", args, its, nf, nq);
    if (!strcmp(name, "newton") && nq != 0) TM_FAIL("%s: %g quasi-Newton iterations with newton", args, nq);
    int cnt;
    snprintf(path, sizeof(path), "%s/node_print_TOP.csv", out);
    uz[k] = box_footfe_tip_uz(path, &cnt);
    if (cnt != 4 || !(uz[k] < -0.1)) TM_FAIL("%s: %d rows, mean top uz %g", path, cnt, uz[k]);
  }
  double tol = 1e-4 * fabs(uz[0]);
  if (fabs(uz[0] - uz[1]) > tol || fabs(uz[1] - uz[2]) > tol)
    TM_FAIL("top uz: newton %.9g, bfgs %.9g, default %.9g: not the same to %.2g mm", uz[0], uz[1], uz[2], tol);
}

/* Largest |u| of nodes.csv in dir, and into u (3 per row, at most cap values) the displacements. */
static double read_u(const char *dir, double *u, int cap, int *count) {
  char p[1024], line[1024];
  snprintf(p, sizeof(p), "%s/nodes.csv", dir);
  FILE *f = fopen(p, "r");
  double umax = 0;
  *count = 0;
  if (!f || !fgets(line, sizeof(line), f)) TM_FAIL("cannot read %s", p);
  double v[6];
  int id;
  while (fgets(line, sizeof(line), f) && *count + 3 <= cap)
    if (sscanf(line, "%d,%lf,%lf,%lf,%lf,%lf,%lf", &id, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) == 7)
      for (int k = 0; k < 3; k++) u[(*count)++] = v[3 + k], umax = fmax(umax, fabs(v[3 + k]));
  fclose(f);
  return umax;
}

/* --linear-solver: a bad or missing value is an error naming the option; umfpack reaches the
 * solver (summary.json), gives the displacements of the cholmod run in `ok` to 1e-4 of the
 * largest (the relative residual both stop at; they agree to about 1e-8 here), and reports the
 * floating part's rigid-body mode as an input error. */
static void check_linear_solver(const char *ok, const char *src, char *err, size_t n) {
  char args[2048], out[600], path[700], text[16384];
  snprintf(args, sizeof(args), "solve %s/cases/tissue_column.inp -o %s/ls --linear-solver superlu", src, tmp);
  if (run(args, err, n) != 1 || !strstr(err, "--linear-solver expects cholmod or umfpack, got 'superlu'"))
    TM_FAIL("--linear-solver superlu: want exit 1 naming the option, the choices and the value, got: %s", err);
  snprintf(out, sizeof(out), "%s/umfpack", tmp);
  snprintf(args, sizeof(args), "solve %s/cases/tissue_column.inp -o %s --quiet --no-series --linear-solver umfpack",
           src, out);
  int code = run(args, err, n);
  if (code != 0) TM_FAIL("%s: exit %d: %s", args, code, err);
  snprintf(path, sizeof(path), "%s/summary.json", out);
  tu_read_text(path, text, sizeof(text));
  if (!strstr(text, "\"linear_solver\":\t\"umfpack\"")) TM_FAIL("%s: summary.json does not name umfpack", args);
  static double u0[60000], u1[60000];
  int n0, n1;
  double umax = read_u(ok, u0, 60000, &n0), du = 0;
  read_u(out, u1, 60000, &n1);
  if (n0 != n1 || n0 == 0) TM_FAIL("nodes.csv: %d values with cholmod, %d with umfpack", n0, n1);
  for (int i = 0; i < n0; i++) du = fmax(du, fabs(u0[i] - u1[i]));
  if (du > 1e-4 * umax) TM_FAIL("umfpack against cholmod: max |du| %.3g mm of max |u| %.3g mm", du, umax);
  snprintf(args, sizeof(args), "solve %s/floating.inp -o %s/float_umfpack --quiet --linear-solver umfpack", tmp, tmp);
  code = run(args, err, n);
  if (code != 1 || !strstr(err, "rigid-body")) TM_FAIL("floating part, umfpack: exit %d, stderr %s", code, err);
}

int main(void) {
  footfe = getenv("FF_FOOTFE");
  const char *src = getenv("FF_SOURCE_DIR");
  if (!footfe || !src) TM_FAIL("FF_FOOTFE and FF_SOURCE_DIR must be set (ctest sets them)");
  if (tu_mkdtemp(tmp, sizeof(tmp), "footfe_cli")) TM_FAIL("mkdtemp");
  char err[8192], args[2048], out[512];

  if (run("--help", err, sizeof(err)) != 0) TM_FAIL("--help should exit 0");
  if (run("--version", err, sizeof(err)) != 0) TM_FAIL("--version should exit 0");
  if (run("frobnicate", err, sizeof(err)) != 1 || !strstr(err, "unknown command")) TM_FAIL("unknown command: %s", err);
  if (run("solve", err, sizeof(err)) != 1 || !strstr(err, "usage")) TM_FAIL("solve without arguments: %s", err);
  snprintf(args, sizeof(args), "solve %s/cases/tissue_column.inp -o %s/x --bogus", src, tmp);
  if (run(args, err, sizeof(err)) != 1 || !strstr(err, "--bogus")) TM_FAIL("unknown option: %s", err);
  /* The option parsing solve and mesh share: each bad value is named, before any file is read. */
  const char *bad_opts[][2] = {{"solve d.inp -o", "-o expects a value"},
                               {"solve d.inp -o x --threads 0", "--threads expects a whole number in [1, 1024], got '0'"},
                               {"solve d.inp -o x --threads 2x", "got '2x'"},
                               {"solve d.inp -o x --tol-force 0", "--tol-force expects a number in (0, 1), got '0'"},
                               {"solve d.inp -o x --tol-energy", "--tol-energy expects a value"},
                               {"solve d.inp e.inp -o x", "solve takes one deck, got a second 'e.inp'"},
                               {"mesh m.yaml -o x --threads -1", "--threads expects a whole number"},
                               {"mesh m.yaml -o x --incline 91", "--incline expects a number in [-90, 90], got '91'"},
                               {"mesh m.yaml -o x --h 0", "--h expects a number >= 0.05, got '0'"},
                               {"mesh m.yaml -o x --bogus", "unknown option '--bogus' for mesh"}};
  for (size_t i = 0; i < sizeof(bad_opts) / sizeof(bad_opts[0]); i++)
    if (run(bad_opts[i][0], err, sizeof(err)) != 1 || !strstr(err, bad_opts[i][1]))
      TM_FAIL("footfe %s: want exit 1 and '%s', got: %s", bad_opts[i][0], bad_opts[i][1], err);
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
    const char *head = strncmp(line, "\xEF\xBB\xBF", 3) == 0 ? line + 3 : line; /* a byte-order mark */
    if (sscanf(head, "** expect: %d: %399[^\n]", &lno, want) != 2) TM_FAIL("%s: no '** expect:' line", path);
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
  tu_read_text(p, err, sizeof(err));
  if (!strstr(err, "\"converged\":\tfalse")) TM_FAIL("hopeless deck: summary does not say converged false");

  /* A part without supports: exit 1 naming the rigid-body mode. */
  snprintf(deck, sizeof(deck), "%s/floating.inp", tmp);
  if (tu_write_text(deck, TU_CUBE_MESH "*MATERIAL, NAME=M\n*ELASTIC\n100, 0.3\n"
                          "*SOLID SECTION, ELSET=E, MATERIAL=M\n\n*BOUNDARY\n1, 3, 3, 0\n*STEP\n*STATIC\n*CLOAD\n7, 3, -1\n*END STEP\n"))
    TM_FAIL("cannot write %s", deck);
  snprintf(args, sizeof(args), "solve %s -o %s/float --quiet", deck, tmp);
  code = run(args, err, sizeof(err));
  if (code != 1 || !strstr(err, "rigid-body")) TM_FAIL("floating part: exit %d, stderr %s", code, err);

  check_method(err, sizeof(err));
  snprintf(out, sizeof(out), "%s/ok", tmp);
  check_linear_solver(out, src, err, sizeof(err));

  if (tu_rmrf(tmp) != 0) TM_FAIL("cannot remove %s", tmp);
  return 0;
}
