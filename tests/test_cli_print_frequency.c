/* FREQUENCY= of *NODE PRINT / *EL PRINT through footfe solve: a one-hex NLGEOM deck of fixed
 * increments (0.2 of the step each) with requests of FREQUENCY 1 (the default), 2, 0 and 5 in
 * a first step of 5 increments, and 2 and 0 in a second step that stops at its increment limit
 * (INC=3) after 3 increments. Each request file must hold exactly the blocks of the increments
 * that are due (every n-th and the last; for 0 the last only; the last converged one for the
 * failed step), each block one row per set member with the increment's time, the step's files
 * written completely and no temporary file left behind.
 * ctest-label: regression
 * ctest-timeout: 120 */
#include <dirent.h>

#include "ff_test_model.h"
#include "ff_test_util.h"

static char tmp[256];

enum { MAXBLOCK = 16 };

/* The blocks of a request file: increment, time, row count and the first row's value in
 * column col (-1: none) of each block, in file order. */
typedef struct blocks {
  int n;
  int inc[MAXBLOCK], rows[MAXBLOCK], step[MAXBLOCK];
  double time[MAXBLOCK], first[MAXBLOCK];
} blocks;

static void read_blocks(const char *name, const char *header, int col, blocks *b) {
  char path[512], line[1024];
  snprintf(path, sizeof(path), "%s/out/%s", tmp, name);
  FILE *f = fopen(path, "r");
  if (!f) TM_FAIL("%s missing", name);
  if (!fgets(line, sizeof(line), f) || strcmp(line, header) != 0) TM_FAIL("%s: header '%s', expected '%s'", name, line, header);
  memset(b, 0, sizeof(*b));
  while (fgets(line, sizeof(line), f)) {
    int step, inc;
    double t;
    if (sscanf(line, "%d,%d,%lf", &step, &inc, &t) != 3) TM_FAIL("%s: bad row '%s'", name, line);
    if (b->n == 0 || b->inc[b->n - 1] != inc || b->step[b->n - 1] != step) {
      if (b->n == MAXBLOCK) TM_FAIL("%s: more than %d blocks", name, MAXBLOCK);
      b->step[b->n] = step;
      b->inc[b->n] = inc;
      b->time[b->n] = t;
      b->first[b->n] = 0;
      if (col >= 0) {
        const char *p = line;
        for (int k = 0; k < col && p; k++) {
          p = strchr(p, ',');
          if (p) p++;
        }
        if (!p) TM_FAIL("%s: row '%s' has no column %d", name, line, col + 1);
        b->first[b->n] = atof(p);
      }
      b->n++;
    } else if (b->time[b->n - 1] != t) {
      TM_FAIL("%s: increment %d has rows at times %.17g and %.17g", name, inc, b->time[b->n - 1], t);
    }
    b->rows[b->n - 1]++;
  }
  fclose(f);
}

/* The file holds blocks of step `step` for exactly the increments want[0..nwant-1], each of
 * `rows` rows at time 0.2 * increment (the fixed increment of the deck, to 1e-12). */
static void expect(const char *name, const char *header, int step, const int *want, int nwant, int rows, blocks *b) {
  read_blocks(name, header, 6, b);
  if (b->n != nwant) TM_FAIL("%s: %d blocks, expected %d", name, b->n, nwant);
  for (int i = 0; i < nwant; i++) {
    if (b->step[i] != step || b->inc[i] != want[i])
      TM_FAIL("%s: block %d is step %d increment %d, expected step %d increment %d", name, i + 1, b->step[i], b->inc[i],
              step, want[i]);
    if (b->rows[i] != rows) TM_FAIL("%s: increment %d has %d rows, expected %d", name, want[i], b->rows[i], rows);
    if (fabs(b->time[i] - 0.2 * want[i]) > 1e-12)
      TM_FAIL("%s: increment %d at time %.17g, expected %.17g", name, want[i], b->time[i], 0.2 * want[i]);
  }
}

int main(void) {
  const char *footfe = getenv("FF_FOOTFE");
  if (!footfe) TM_FAIL("FF_FOOTFE must be set (ctest sets it)");
  if (tu_mkdtemp(tmp, sizeof(tmp), "footfe_freq")) TM_FAIL("mkdtemp");
  char deck[512], cmd[2048], errpath[512], err[8192];
  snprintf(deck, sizeof(deck), "%s/freq.inp", tmp);
  /* The 10 mm cube, E = 100 MPa, bottom face held, 40 N then 80 N down on the top face
   * (strain below 1 %: every fixed increment converges in a few iterations). */
  if (tu_write_text(deck, TU_CUBE_MESH "*MATERIAL, NAME=M\n*ELASTIC\n100, 0.3\n"
                          "*SOLID SECTION, ELSET=E, MATERIAL=M\n\n*BOUNDARY\nBOTTOM, 1, 3, 0\n"
                          "*STEP, NLGEOM\n*STATIC, DIRECT\n0.2, 1.0\n*CLOAD\nTOP, 3, -10\n"
                          "*NODE PRINT, NSET=TOP\nU\n"
                          "*NODE PRINT, NSET=TOP, FREQUENCY=2\nU, RF\n"
                          "*EL PRINT, ELSET=E, FREQUENCY=0\nS\n"
                          "*NODE PRINT, NSET=TOP, FREQUENCY=5\nU\n"
                          "*END STEP\n"
                          "*STEP, NLGEOM, INC=3\n*STATIC, DIRECT\n0.2, 1.0\n*CLOAD\nTOP, 3, -20\n"
                          "*NODE PRINT, NSET=TOP, FREQUENCY=2\nU\n"
                          "*EL PRINT, ELSET=E, FREQUENCY=0\nS\n"
                          "*END STEP\n"))
    TM_FAIL("cannot write %s", deck);

  snprintf(cmd, sizeof(cmd), "%s solve %s -o %s/out --quiet --no-series", footfe, deck, tmp);
  snprintf(errpath, sizeof(errpath), "%s/stderr.txt", tmp);
  int code = tu_run_capture(cmd, errpath, err, sizeof(err));
  if (code != 2 || !strstr(err, "did not converge")) TM_FAIL("exit %d (expected 2, the increment limit of step 2): %s", code, err);

  const char *uh = "step,increment,time,id,ux,uy,uz\n", *urh = "step,increment,time,id,ux,uy,uz,rfx,rfy,rfz\n",
             *sh = "step,increment,time,id,type,von_mises,s11,s22,s33,s12,s23,s13\n";
  blocks b;
  const int all[] = {1, 2, 3, 4, 5}, even[] = {2, 4, 5}, last[] = {5}, even2[] = {2, 3}, last2[] = {3};
  expect("step1_node_print_TOP.csv", uh, 1, all, 5, 4, &b);
  /* The blocks are distinct states: the top face (uz, column 7) sinks with the load. */
  for (int i = 1; i < b.n; i++)
    if (!(b.first[i] < b.first[i - 1] && b.first[i - 1] < 0))
      TM_FAIL("step1_node_print_TOP.csv: uz %.6g at increment %d does not fall below %.6g at %d", b.first[i], b.inc[i],
              b.first[i - 1], b.inc[i - 1]);
  expect("step1_node_print_TOP_2.csv", urh, 1, even, 3, 4, &b);
  expect("step1_el_print_E.csv", sh, 1, last, 1, 1, &b);
  expect("step1_node_print_TOP_4.csv", uh, 1, last, 1, 4, &b);
  /* The failed step: the increments due, then the last converged one. */
  expect("step2_node_print_TOP.csv", uh, 2, even2, 2, 4, &b);
  expect("step2_el_print_E.csv", sh, 2, last2, 1, 1, &b);

  char out[512];
  snprintf(out, sizeof(out), "%s/out", tmp);
  DIR *d = opendir(out);
  if (!d) TM_FAIL("cannot open %s", out);
  struct dirent *de;
  while ((de = readdir(d)))
    if (strstr(de->d_name, ".tmp-")) TM_FAIL("temporary file %s left in %s", de->d_name, out);
  closedir(d);
  if (tu_rmrf(tmp) != 0) TM_FAIL("cannot remove %s", tmp);
  return 0;
}
