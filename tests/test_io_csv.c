/* CSV writers: nodes.csv, elements.csv and the *NODE PRINT / *EL PRINT request files of the
 * fixture model are parsed back (RFC 4180 quoting included) and compared with what was written:
 * headers exactly, ids and names exactly, numbers to 1e-15 relative (they are written to round
 * trip exactly, so this tolerance only absorbs nothing but printf/strtod rounding).
 * ctest-label: unit */
#define _POSIX_C_SOURCE 200809L
#include "test_io_vtu_common.h"

#include <sys/stat.h>
#include <unistd.h>

#include "ff_test_util.h"

enum { MAXF = 32, MAXROW = 64 };

typedef struct table {
  int nrow, ncol;
  char header[1024];
  char cell[MAXROW][MAXF][128];
  int nf[MAXROW];
} table;

/* Parse one CSV line (with RFC 4180 quotes) into fields. */
static int split(const char *line, char out[MAXF][128]) {
  int n = 0, k = 0, q = 0;
  out[0][0] = 0;
  for (const char *c = line; *c && *c != '\n'; c++) {
    if (q) {
      if (*c == '"' && c[1] == '"') out[n][k++] = '"', c++;
      else if (*c == '"') q = 0;
      else out[n][k++] = *c;
    } else if (*c == '"') q = 1;
    else if (*c == ',') {
      out[n][k] = 0;
      n++, k = 0;
      if (n >= MAXF) return -1;
    } else out[n][k++] = *c;
  }
  out[n][k] = 0;
  return n + 1;
}

static int load(const char *path, table *t) {
  FILE *f = fopen(path, "r");
  if (!f) return 1;
  char line[4096];
  t->nrow = 0;
  if (!fgets(line, sizeof(line), f)) return fclose(f), 1;
  line[strcspn(line, "\n")] = 0;
  strcpy(t->header, line);
  char tmp[MAXF][128];
  t->ncol = split(line, tmp);
  while (fgets(line, sizeof(line), f) && t->nrow < MAXROW) {
    t->nf[t->nrow] = split(line, t->cell[t->nrow]);
    t->nrow++;
  }
  fclose(f);
  return 0;
}

static int num_eq(const char *s, double want) {
  char *end;
  double v = strtod(s, &end);
  if (end == s || *end) return 0;
  return fabs(v - want) <= 1e-15 * fmax(1.0, fabs(want));
}

#define CHECK_NUM(t, i, j, want)                                                                   \
  do {                                                                                             \
    if (!num_eq((t).cell[i][j], (want)))                                                           \
      TFAIL("row %d col %d: '%s', expected %.17g", (i) + 1, (j) + 1, (t).cell[i][j], (double)(want)); \
  } while (0)
#define CHECK_STR(t, i, j, want)                                                                     \
  do {                                                                                               \
    if (strcmp((t).cell[i][j], (want)) != 0) TFAIL("row %d col %d: '%s', expected '%s'", (i) + 1, (j) + 1, (t).cell[i][j], (want)); \
  } while (0)

static table t;

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model m;
  ff_result r;
  fixture_model(&m);
  fixture_result(&m, &r, &ctx);

  if (ff_csv_write_nodes("test_io_csv_nodes.csv", &m, &r, &ctx)) TFAIL("%s", ctx.err_msg);
  if (load("test_io_csv_nodes.csv", &t)) TFAIL("cannot read nodes.csv back");
  if (strcmp(t.header, "id,x,y,z,ux,uy,uz,rfx,rfy,rfz") != 0) TFAIL("nodes header '%s'", t.header);
  if (t.nrow != m.nnode) TFAIL("nodes: %d rows, expected %d", t.nrow, m.nnode);
  for (int n = 0; n < m.nnode; n++) {
    if (t.nf[n] != 10) TFAIL("nodes row %d: %d fields", n + 1, t.nf[n]);
    CHECK_NUM(t, n, 0, m.node_id[n]);
    for (int k = 0; k < 3; k++) {
      CHECK_NUM(t, n, 1 + k, m.x[3 * n + k]);
      CHECK_NUM(t, n, 4 + k, r.u[3 * n + k]);
      CHECK_NUM(t, n, 7 + k, r.rf[3 * n + k]);
    }
  }

  if (ff_csv_write_elements("test_io_csv_elements.csv", &m, &r, &ctx)) TFAIL("%s", ctx.err_msg);
  if (load("test_io_csv_elements.csv", &t)) TFAIL("cannot read elements.csv back");
  if (strcmp(t.header, "id,type,material,von_mises,s11,s22,s33,s12,s23,s13,axial_force") != 0)
    TFAIL("elements header '%s'", t.header);
  if (t.nrow != 3) TFAIL("elements: %d rows, expected 3", t.nrow);
  for (int e = 0; e < 3; e++)
    if (t.nf[e] != 11) TFAIL("elements row %d: %d fields", e + 1, t.nf[e]);
  for (int e = 0; e < 2; e++) {
    CHECK_NUM(t, e, 0, m.hex_id[e]);
    CHECK_STR(t, e, 1, "C3D8");
    CHECK_STR(t, e, 2, "bone");
    CHECK_NUM(t, e, 3, r.hex_vm[e]);
    for (int k = 0; k < 6; k++) CHECK_NUM(t, e, 4 + k, r.hex_stress[6 * e + k]);
    CHECK_STR(t, e, 10, "");
  }
  CHECK_NUM(t, 2, 0, m.rod_id[0]);
  CHECK_STR(t, 2, 1, "T3D2");
  CHECK_STR(t, 2, 2, "ligament, plantar");
  for (int k = 3; k < 10; k++) CHECK_STR(t, 2, k, "");
  CHECK_NUM(t, 2, 10, r.rod_force[0]);

  /* Without a result: ids, types and materials only. */
  if (ff_csv_write_elements("test_io_csv_elements0.csv", &m, NULL, &ctx)) TFAIL("%s", ctx.err_msg);
  if (load("test_io_csv_elements0.csv", &t) || t.nrow != 3 || t.nf[0] != 11 || t.nf[2] != 11)
    TFAIL("elements.csv without result malformed");
  CHECK_STR(t, 0, 3, "");
  CHECK_STR(t, 2, 10, "");

  /* Requests: node set TOP (U, RF), element set MIX (S, E, AXIAL), all nodes (RF). */
  const char *dir = "test_io_csv_requests";
  mkdir(dir, 0777);
  if (ff_csv_write_requests(dir, &m, 0, &r, &ctx)) TFAIL("%s", ctx.err_msg);
  if (load("test_io_csv_requests/node_print_TOP.csv", &t)) TFAIL("no node_print_TOP.csv");
  if (strcmp(t.header, "step,increment,time,id,ux,uy,uz,rfx,rfy,rfz") != 0) TFAIL("node print header '%s'", t.header);
  if (t.nrow != 3) TFAIL("node_print_TOP: %d rows", t.nrow);
  for (int i = 0; i < 3; i++) {
    int n = m.nset[0].item[i];
    CHECK_STR(t, i, 0, "1");
    CHECK_STR(t, i, 1, "4");
    CHECK_NUM(t, i, 2, 0.75);
    CHECK_NUM(t, i, 3, m.node_id[n]);
    for (int k = 0; k < 3; k++) {
      CHECK_NUM(t, i, 4 + k, r.u[3 * n + k]);
      CHECK_NUM(t, i, 7 + k, r.rf[3 * n + k]);
    }
  }
  if (load("test_io_csv_requests/el_print_MIX.csv", &t)) TFAIL("no el_print_MIX.csv");
  if (strcmp(t.header, "step,increment,time,id,type,von_mises,s11,s22,s33,s12,s23,s13,max_principal_strain,axial_force") != 0)
    TFAIL("el print header '%s'", t.header);
  if (t.nrow != 2 || t.nf[0] != 14 || t.nf[1] != 14) TFAIL("el_print_MIX: %d rows", t.nrow);
  CHECK_NUM(t, 0, 3, m.hex_id[1]);
  CHECK_STR(t, 0, 4, "C3D8");
  CHECK_NUM(t, 0, 5, r.hex_vm[1]);
  for (int k = 0; k < 6; k++) CHECK_NUM(t, 0, 6 + k, r.hex_stress[6 + k]);
  CHECK_NUM(t, 0, 12, r.hex_strain[1]);
  CHECK_STR(t, 0, 13, "");
  CHECK_NUM(t, 1, 3, m.rod_id[0]);
  CHECK_STR(t, 1, 4, "T3D2");
  CHECK_STR(t, 1, 5, "");
  CHECK_STR(t, 1, 12, "");
  CHECK_NUM(t, 1, 13, r.rod_force[0]);
  if (load("test_io_csv_requests/node_print_ALL.csv", &t)) TFAIL("no node_print_ALL.csv");
  if (strcmp(t.header, "step,increment,time,id,rfx,rfy,rfz") != 0 || t.nrow != m.nnode)
    TFAIL("node_print_ALL: header '%s', %d rows", t.header, t.nrow);
  CHECK_NUM(t, 12, 3, m.node_id[12]);
  CHECK_NUM(t, 12, 4, r.rf[36]);

  /* A second request on the same set gets its index appended instead of overwriting. */
  m.step[0].req[2].set = 0;
  if (ff_csv_write_requests(dir, &m, 0, &r, &ctx)) TFAIL("%s", ctx.err_msg);
  if (load("test_io_csv_requests/node_print_TOP_3.csv", &t) || strcmp(t.header, "step,increment,time,id,rfx,rfy,rfz") != 0)
    TFAIL("no node_print_TOP_3.csv for the second request on TOP");
  if (load("test_io_csv_requests/node_print_TOP.csv", &t) || t.ncol != 10) TFAIL("node_print_TOP.csv overwritten");

  /* Errors: a bad step index, a missing directory. */
  if (ff_csv_write_requests(dir, &m, 1, &r, &ctx) == FF_OK) TFAIL("step 1 of 1 accepted");
  ff_error_clear(&ctx);
  if (ff_csv_write_requests("no_such_dir_ffcsv", &m, 0, &r, &ctx) != FF_ERR_IO) TFAIL("missing directory not FF_ERR_IO");
  ff_error_clear(&ctx);

  /* Written as a step goes: requests of frequency 1, 3 and 0 over increments 1-4 give blocks
   * 1-4, 3 and 4, and 4; the files appear only at commit, and destroy without commit leaves
   * nothing (neither file nor temporary file). */
  const char *sdir = "test_io_csv_stream";
  mkdir(sdir, 0777);
  remove("test_io_csv_stream/node_print_TOP.csv");
  m.step[0].req[2].set = -1;
  m.step[0].req[1].frequency = 3;
  ff_csv_requests w = NULL;
  if (ff_csv_requests_open(sdir, &m, 0, &w, &ctx)) TFAIL("%s", ctx.err_msg);
  char tmpname[256];
  snprintf(tmpname, sizeof(tmpname), "test_io_csv_stream/node_print_TOP.csv.tmp-%ld", (long)getpid());
  for (int k = 1; k <= 4; k++) {
    r.increment = k;
    r.time = 0.25 * k;
    if (ff_csv_requests_add(w, &r, k == 4, &ctx)) TFAIL("add %d: %s", k, ctx.err_msg);
  }
  if (ff_csv_requests_add(w, &r, 1, &ctx)) TFAIL("add 4 again: %s", ctx.err_msg);
  if (tu_exists("test_io_csv_stream/node_print_TOP.csv")) TFAIL("node_print_TOP.csv visible before commit");
  if (!tu_exists(tmpname)) TFAIL("no temporary file %s while the step goes", tmpname);
  r.step = 1;
  if (ff_csv_requests_add(w, &r, 0, &ctx) != FF_ERR_INTERNAL) TFAIL("a state of another step accepted");
  ff_error_clear(&ctx);
  r.step = 0;
  if (ff_csv_requests_commit(w, &ctx)) TFAIL("commit: %s", ctx.err_msg);
  ff_csv_requests_destroy(&w);
  if (w) TFAIL("destroy did not NULL the handle");
  const struct {
    const char *file;
    int nblock, rows, first;
  } want[] = {{"test_io_csv_stream/node_print_TOP.csv", 4, 3, 1},
              {"test_io_csv_stream/el_print_MIX.csv", 2, 2, 3},
              {"test_io_csv_stream/node_print_ALL.csv", 1, 13, 4}};
  for (int q = 0; q < 3; q++) {
    if (load(want[q].file, &t)) TFAIL("no %s", want[q].file);
    if (t.nrow != want[q].nblock * want[q].rows) TFAIL("%s: %d rows, expected %d", want[q].file, t.nrow, want[q].nblock * want[q].rows);
    for (int i = 0; i < t.nrow; i++) {
      int inc = want[q].first + i / want[q].rows;
      char s_inc[16];
      snprintf(s_inc, sizeof(s_inc), "%d", inc);
      CHECK_STR(t, i, 0, "1");
      CHECK_STR(t, i, 1, s_inc);
      CHECK_NUM(t, i, 2, 0.25 * inc);
    }
  }
  remove("test_io_csv_stream/node_print_TOP.csv");
  if (ff_csv_requests_open(sdir, &m, 0, &w, &ctx)) TFAIL("%s", ctx.err_msg);
  ff_csv_requests_destroy(&w);
  if (tu_exists("test_io_csv_stream/node_print_TOP.csv") || tu_exists(tmpname)) TFAIL("destroy without commit left a file");
  if (ff_csv_requests_open(sdir, &m, 1, &w, &ctx) == FF_OK || w) TFAIL("step 1 of 1 opened");
  ff_error_clear(&ctx);

  ff_result_free(&r);
  ff_model_free(&m);
  return 0;
}
