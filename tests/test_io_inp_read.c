/* ff_inp_read on tests/decks/rich.inp (every keyword of the subset, mixed case, comments,
 * continuation lines, GENERATE), checked field by field, including the material laws through
 * their moduli and rod forces (relative tolerance 1e-12).
 * ctest-label: unit */
#include "footfe/io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static int close_to(double a, double b) { return fabs(a - b) <= 1e-12 * fmax(1.0, fmax(fabs(a), fabs(b))); }

static void check_ints(const char *what, const int *got, int n, const int *want, int nwant) {
  CHECK(n == nwant, "%s: %d items, expected %d", what, n, nwant);
  for (int i = 0; i < n && i < nwant; i++) CHECK(got[i] == want[i], "%s[%d] = %d, expected %d", what, i, got[i], want[i]);
}

static void check_set(const ff_set *sets, int nsets, const char *name, const int *want, int nwant) {
  for (int s = 0; s < nsets; s++)
    if (ff_strcasecmp(sets[s].name, name) == 0) {
      check_ints(name, sets[s].item, sets[s].n, want, nwant);
      return;
    }
  CHECK(0, "set %s missing", name);
}

typedef struct {
  int node, dof;
  double value;
} dv;

static void check_dofs(const char *what, const ff_dof_value *got, int n, const dv *want, int nwant) {
  CHECK(n == nwant, "%s: %d entries, expected %d", what, n, nwant);
  for (int i = 0; i < n && i < nwant; i++)
    CHECK(got[i].node == want[i].node && got[i].dof == want[i].dof && got[i].value == want[i].value,
          "%s[%d] = (%d, %d, %g), expected (%d, %d, %g)", what, i, got[i].node, got[i].dof, got[i].value, want[i].node,
          want[i].dof, want[i].value);
}

/* Counts the info notes about skipped .frd requests. */
static void count_skips(void *data, ff_log_level level, const char *msg) {
  if (level == FF_LOG_INFO && strstr(msg, "skipped") && strstr(msg, "rich.inp:")) (*(int *)data)++;
}

static double rod_force(const ff_material *mat, double lambda, double area, double length) {
  double N = 0, dN = 0;
  unsigned flags = 0;
  mat->rod->force(mat->rod_params, 1, &lambda, &area, &length, &N, &dN, &flags);
  return N;
}

int main(void) {
  char path[4096];
  snprintf(path, sizeof(path), "%s/tests/decks/rich.inp", FF_SOURCE_DIR);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int skips = 0;
  ctx.log = count_skips;
  ctx.log_data = &skips;
  ff_model m;
  ff_model_init(&m);
  int err = ff_inp_read(path, &m, &ctx);
  if (err) {
    fprintf(stderr, "ff_inp_read failed (%d): %s\n", err, ctx.err_msg);
    return 1;
  }
  /* *NODE FILE, *EL FILE, *OUTPUT, *NODE OUTPUT, *ELEMENT OUTPUT: each skipped with a note. */
  CHECK(skips == 5, "%d notes about skipped output requests, expected 5", skips);
  CHECK(m.source && strcmp(m.source, path) == 0, "source '%s'", m.source ? m.source : "(null)");
  CHECK(m.heading && strcmp(m.heading, "Rich deck, line one\nsecond line, with commas") == 0, "heading '%s'",
        m.heading ? m.heading : "(null)");

  /* Nodes: ids in order of appearance, coordinates as written. */
  static const int node_id[] = {101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 201, 202};
  check_ints("node_id", m.node_id, m.nnode, node_id, 14);
  static const double x13[3] = {1.5, 0.5, 3.25}, x10[3] = {2, 0, 1};
  for (int k = 0; k < 3 && m.nnode == 14; k++) {
    CHECK(m.x[3 * 13 + k] == x13[k], "x[202][%d] = %g", k, m.x[3 * 13 + k]);
    CHECK(m.x[3 * 10 + k] == x10[k], "x[111][%d] = %g", k, m.x[3 * 10 + k]);
  }

  /* Hexes, with the continuation line in the first. */
  static const int hex_id[] = {1, 7}, hex[] = {0, 1, 2, 3, 4, 5, 6, 7, 1, 8, 9, 2, 5, 10, 11, 6};
  check_ints("hex_id", m.hex_id, m.nhex, hex_id, 2);
  if (m.nhex == 2) {
    check_ints("hex", m.hex, 16, hex, 16);
    static const int hex_mat[] = {0, 1}, hex_form[] = {FF_HEX_DEFAULT, FF_HEX_FULL};
    check_ints("hex_mat", m.hex_mat, 2, hex_mat, 2);
    check_ints("hex_form", m.hex_form, 2, hex_form, 2);
  }
  static const int rod_id[] = {50, 51, 52}, rod[] = {4, 12, 12, 13, 6, 13}, rod_mat[] = {4, 4, 5};
  check_ints("rod_id", m.rod_id, m.nrod, rod_id, 3);
  if (m.nrod == 3) {
    check_ints("rod", m.rod, 6, rod, 6);
    check_ints("rod_mat", m.rod_mat, 3, rod_mat, 3);
    static const double area[] = {2.5, 2.5, 4.0}, share[] = {0.5, 0.5, 1.0};
    for (int r = 0; r < 3; r++) {
      CHECK(m.rod_area[r] == area[r], "rod_area[%d] = %g", r, m.rod_area[r]);
      CHECK(m.rod_share[r] == share[r], "rod_share[%d] = %g", r, m.rod_share[r]);
    }
  }

  /* Materials. */
  static const char *const mname[] = {"Bone", "FAT", "cartilage", "soft", "ligament", "fascia", "spring"};
  static const char *const solid[] = {"svk", "fat_pad", "neo_hookean", "linear_elastic", NULL, NULL, "svk"};
  static const char *const rodlaw[] = {"linear", NULL, NULL, NULL, "ligament_cubic", "ligament_cubic", "tension_only_linear"};
  CHECK(m.nmat == 7, "nmat = %d", m.nmat);
  for (int k = 0; k < m.nmat && k < 7; k++) {
    const ff_material *mat = &m.mat[k];
    CHECK(strcmp(mat->name, mname[k]) == 0, "material %d name '%s'", k, mat->name);
    CHECK(solid[k] ? mat->solid == ff_solid_find(solid[k]) : mat->solid == NULL, "material %s solid law %s", mname[k],
          mat->solid ? mat->solid->name : "none");
    CHECK(rodlaw[k] ? mat->rod == ff_rod_find(rodlaw[k]) : mat->rod == NULL, "material %s rod law %s", mname[k],
          mat->rod ? mat->rod->name : "none");
    CHECK(mat->rod_scale == (k == 5 ? 0.7 : 1.0), "material %s rod_scale %g", mname[k], mat->rod_scale);
  }
  if (m.nmat == 7 && !fails) {
    double mu, kappa;
    /* Bone: *ELASTIC 7300, 0.3 -> svk with Hooke's moduli; rod linear N = E A (lambda - 1). */
    m.mat[0].solid->moduli(m.mat[0].solid_params, &mu, &kappa);
    CHECK(close_to(mu, 7300 / 2.6) && close_to(kappa, 7300 / (3 * 0.4)), "Bone moduli %g %g", mu, kappa);
    CHECK(close_to(rod_force(&m.mat[0], 1.01, 2.0, 10.0), 7300 * 2.0 * 0.01), "Bone rod force");
    /* fat_pad: kappa = a b / (3 (1 - 2 nu)). */
    m.mat[1].solid->moduli(m.mat[1].solid_params, &mu, &kappa);
    CHECK(close_to(kappa, 0.006 * 10.1 / (3 * (1 - 0.98))), "fat_pad kappa %g", kappa);
    /* neo-Hookean: mu = 2 C10, kappa = 2 / D1. */
    m.mat[2].solid->moduli(m.mat[2].solid_params, &mu, &kappa);
    CHECK(close_to(mu, 1.0) && close_to(kappa, 100.0), "neo_hookean moduli %g %g", mu, kappa);
    m.mat[3].solid->moduli(m.mat[3].solid_params, &mu, &kappa);
    CHECK(close_to(mu, 10 / 2.4) && close_to(kappa, 10 / (3 * 0.6)), "linear_elastic moduli %g %g", mu, kappa);
    /* ligament_cubic at 0.5 % elongation: 1000 (a d^3 + b d^2 + c d) N, before the plateau. */
    double P = 1000 * (-4.09 * 0.125 + 5.388 * 0.25 + 0.287 * 0.5);
    CHECK(close_to(rod_force(&m.mat[4], 1.005, 2.5, 10.0), P), "ligament force %g, expected %g",
          rod_force(&m.mat[4], 1.005, 2.5, 10.0), P);
    CHECK(close_to(rod_force(&m.mat[5], 1.005, 4.0, 10.0), P), "fascia law force (scale applied by the element)");
    /* spring: the explicit rod law replaces *ELASTIC's: N = k L (lambda - 1). */
    CHECK(close_to(rod_force(&m.mat[6], 1.1, 1.0, 8.0), 12.5 * 8.0 * 0.1), "spring force %g",
          rod_force(&m.mat[6], 1.1, 1.0, 8.0));
    m.mat[6].solid->moduli(m.mat[6].solid_params, &mu, &kappa);
    CHECK(close_to(mu, 200 / 2.6), "spring solid mu %g", mu);
  }

  /* Sets: GENERATE, members by name, case-insensitive appends, unified element indices
   * (hexes 0-1, rods 2-4), duplicates dropped. */
  CHECK(m.nnset == 6, "nnset = %d", m.nnset);
  CHECK(m.nelset == 6, "nelset = %d", m.nelset);
  static const int nall[] = {0, 1, 2, 3, 4, 5, 6, 7}, bottom[] = {0, 1, 2, 3}, top[] = {4, 5, 6, 7, 10, 11},
                   right[] = {8, 9, 10, 11}, fixed[] = {0, 1, 2, 3, 8, 9}, rod_end[] = {13};
  check_set(m.nset, m.nnset, "nall", nall, 8);
  check_set(m.nset, m.nnset, "bottom", bottom, 4);
  check_set(m.nset, m.nnset, "top", top, 6);
  check_set(m.nset, m.nnset, "right", right, 4);
  check_set(m.nset, m.nnset, "fixed", fixed, 6);
  check_set(m.nset, m.nnset, "rod_end", rod_end, 1);
  static const int solids[] = {0, 1}, lig2[] = {2, 3}, fascia[] = {4}, hex1[] = {0}, hex7[] = {1}, mixed[] = {3, 1, 0};
  check_set(m.elset, m.nelset, "solids", solids, 2);
  check_set(m.elset, m.nelset, "lig2", lig2, 2);
  check_set(m.elset, m.nelset, "fascia_set", fascia, 1);
  check_set(m.elset, m.nelset, "hex1", hex1, 1);
  check_set(m.elset, m.nelset, "hex7", hex7, 1);
  check_set(m.elset, m.nelset, "mixed", mixed, 3);
  CHECK(m.nelset > 0 && strcmp(m.elset[0].name, "Solids") == 0, "first elset keeps its first spelling");

  /* Steps. */
  CHECK(m.nstep == 3, "nstep = %d", m.nstep);
  if (m.nstep == 3) {
    int top_i = ff_model_find_nset(&m, "top"), lig_i = ff_model_find_elset(&m, "lig2"),
        hex1_i = ff_model_find_elset(&m, "hex1");
    const ff_step *s = &m.step[0];
    CHECK(strcmp(s->name, "Step-1") == 0 && s->nlgeom == 1 && s->direct == 0 && s->max_inc == 50 && s->max_iter == 25,
          "step 1 header: %s %d %d %d %d", s->name, s->nlgeom, s->direct, s->max_inc, s->max_iter);
    CHECK(s->dt0 == 0.1 && s->period == 1.0 && s->dtmin == 1e-4 && s->dtmax == 0.5, "step 1 *STATIC %g %g %g %g", s->dt0,
          s->period, s->dtmin, s->dtmax);
    dv bc1[20];
    static const int fixn[] = {0, 1, 2, 3, 8, 9};
    for (int i = 0; i < 6; i++)
      for (int d = 0; d < 3; d++) bc1[3 * i + d] = (dv){fixn[i], d, 0.0};
    bc1[18] = (dv){12, 0, 0.0};
    bc1[19] = (dv){12, 1, 0.0};
    check_dofs("step 1 bc", s->bc, s->nbc, bc1, 20);
    dv ld1[8] = {{4, 2, -2.5}, {5, 2, -2.5}, {6, 2, -2.5}, {7, 2, -2.5}, {10, 2, -2.5}, {11, 2, -2.5}, {13, 0, 1.0}};
    check_dofs("step 1 load", s->load, s->nload, ld1, 7);
    CHECK(s->nreq == 2, "step 1 nreq = %d", s->nreq);
    if (s->nreq == 2) {
      CHECK(s->req[0].elements == 0 && s->req[0].set == top_i && s->req[0].fields == (FF_OUT_U | FF_OUT_RF) &&
                s->req[0].frequency == 2,
            "step 1 node print");
      CHECK(s->req[1].elements == 1 && s->req[1].set == lig_i && s->req[1].fields == (FF_OUT_S | FF_OUT_AXIAL) &&
                s->req[1].frequency == 1,
            "step 1 el print");
    }
    s = &m.step[1];
    CHECK(strcmp(s->name, "Step-2") == 0 && s->nlgeom == 0 && s->direct == 1 && s->max_inc == 100 && s->max_iter == 40,
          "step 2 header: %s %d %d %d %d", s->name, s->nlgeom, s->direct, s->max_inc, s->max_iter);
    CHECK(s->dt0 == 1.0 && s->period == 1.0 && s->dtmin == 1e-5 && s->dtmax == 1.0, "step 2 defaults %g %g %g %g", s->dt0,
          s->period, s->dtmin, s->dtmax);
    dv bc2[21];
    memcpy(bc2, bc1, sizeof(bc1));
    bc2[20] = (dv){13, 2, 0.75};
    check_dofs("step 2 bc", s->bc, s->nbc, bc2, 21);
    ld1[6].value = 3.0;
    ld1[7] = (dv){5, 1, 1.5};
    check_dofs("step 2 load", s->load, s->nload, ld1, 8);
    CHECK(s->nreq == 1 && s->req[0].elements == 1 && s->req[0].set == hex1_i && s->req[0].fields == FF_OUT_E &&
              s->req[0].frequency == 0,
          "step 2 el print");
    s = &m.step[2];
    CHECK(strcmp(s->name, "release") == 0 && s->nlgeom == 0 && s->max_inc == 10 && s->max_iter == 25, "step 3 header");
    CHECK(s->dt0 == 0.25 && s->period == 2.0 && s->dtmin == 2e-5 && s->dtmax == 2.0, "step 3 *STATIC %g %g %g %g", s->dt0,
          s->period, s->dtmin, s->dtmax);
    /* OP=NEW removes everything, the model-level conditions included (as ccx does); then fixed
     * again, and Right, 1 = 0.1 (two values replaced, two new entries); node 201 is free. */
    dv bc3[20];
    memcpy(bc3, bc1, 18 * sizeof(dv));
    bc3[12].value = 0.1; /* node index 8, dof 0 */
    bc3[15].value = 0.1; /* node index 9, dof 0 */
    bc3[18] = (dv){10, 0, 0.1};
    bc3[19] = (dv){11, 0, 0.1};
    check_dofs("step 3 bc", s->bc, s->nbc, bc3, 20);
    dv ld3[1] = {{13, 2, -1.0}};
    check_dofs("step 3 load", s->load, s->nload, ld3, 1);
    CHECK(s->nreq == 1 && s->req[0].elements == 1 && s->req[0].set == ff_model_find_elset(&m, "fascia_set") &&
              s->req[0].fields == FF_OUT_AXIAL && s->req[0].frequency == 3,
          "step 3 *FOOTFE EL PRINT");
  }

  /* The same deck with DOS line ends and tabs after the commas reads to the same model. */
  FILE *in = fopen(path, "rb"), *out = fopen("test_io_inp_read_crlf.inp", "wb");
  if (!in || !out) {
    fprintf(stderr, "cannot copy %s\n", path);
    return 1;
  }
  int c, prev = 0;
  while ((c = fgetc(in)) != EOF) {
    if (c == '\n') fputc('\r', out);
    if (c == ' ' && prev == ',') c = '\t';
    fputc(c, out);
    prev = c;
  }
  fclose(in);
  fclose(out);
  ff_model m2;
  ff_model_init(&m2);
  ctx.log = NULL;
  err = ff_inp_read("test_io_inp_read_crlf.inp", &m2, &ctx);
  CHECK(err == FF_OK, "CRLF/tab deck: %s", ctx.err_msg);
  if (err == FF_OK) {
    CHECK(m2.nnode == m.nnode && m2.nhex == m.nhex && m2.nrod == m.nrod && m2.nmat == m.nmat && m2.nnset == m.nnset &&
              m2.nelset == m.nelset && m2.nstep == m.nstep,
          "CRLF/tab deck: counts differ");
    CHECK(m2.nnode == m.nnode && memcmp(m2.x, m.x, 3 * sizeof(double) * (size_t)m.nnode) == 0, "CRLF/tab deck: coordinates");
    /* The heading is free text kept verbatim: the tabs stay, the carriage returns go. */
    for (char *q = m2.heading; q && *q; q++)
      if (*q == '\t') *q = ' ';
    CHECK(m2.heading && m.heading && strcmp(m2.heading, m.heading) == 0, "CRLF/tab deck: heading '%s'", m2.heading);
    for (int k = 0; k < m.nstep && k < m2.nstep; k++)
      CHECK(m2.step[k].nbc == m.step[k].nbc && m2.step[k].nload == m.step[k].nload, "CRLF/tab deck: step %d", k + 1);
  }
  ff_model_free(&m2);
  remove("test_io_inp_read_crlf.inp");
  ff_model_free(&m);
  if (fails) fprintf(stderr, "%d check(s) failed\n", fails);
  return fails ? 1 : 0;
}
