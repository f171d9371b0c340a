/* The deck reader on text details: a deck with a UTF-8 byte-order mark and CRLF line ends reads
 * to the same model as the plain deck; sets built of copies of copies of a set (twelve levels of
 * eight copies, 8^12 members before deduplication) keep each member once and read at once; a
 * law's own error names the deck by its whole path, however long (here 1.3 kB).
 * (The rejected bytes, NUL and control characters, are in tests/decks/bad/text_*.inp.)
 * ctest-label: unit */
#include "footfe/io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

#define CUBE                                                                                          \
  "*NODE, NSET=ALL\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n4, 0, 1, 0\n5, 0, 0, 1\n6, 1, 0, 1\n7, 1, 1, 1\n" \
  "8, 0, 1, 1\n*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n*MATERIAL, NAME=M\n*ELASTIC\n"   \
  "7300, 0.3\n*SOLID SECTION, ELSET=E, MATERIAL=M\n"

static int read_deck(const char *path, const char *text, ff_model *m) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model_init(m);
  if (tu_write_text(path, text) != 0) {
    CHECK(0, "cannot write %s", path);
    return 1;
  }
  int err = ff_inp_read(path, m, &ctx);
  CHECK(err == FF_OK, "%s: %s", path, ctx.err_msg);
  remove(path);
  return err;
}

/* The plain deck and the same with a BOM and CRLF line ends give the same nodes and element. */
static void bom_crlf(void) {
  const char *plain = CUBE "*STEP\n*STATIC\n*CLOAD\n7, 3, -1\n*END STEP\n";
  size_t n = strlen(plain);
  char *dos = malloc(2 * n + 4);
  if (!dos) return;
  size_t k = 0;
  memcpy(dos, "\xEF\xBB\xBF", 3);
  k = 3;
  for (size_t i = 0; i < n; i++) {
    if (plain[i] == '\n') dos[k++] = '\r';
    dos[k++] = plain[i];
  }
  dos[k] = '\0';
  ff_model a, b;
  int ea = read_deck("test_io_inp_text_plain.inp", plain, &a), eb = read_deck("test_io_inp_text_dos.inp", dos, &b);
  if (!ea && !eb) {
    CHECK(a.nnode == b.nnode && a.nhex == b.nhex && a.nstep == b.nstep, "counts differ");
    CHECK(a.nnode == b.nnode && memcmp(a.x, b.x, sizeof(double) * 3 * (size_t)a.nnode) == 0, "coordinates differ");
    CHECK(a.nhex == b.nhex && memcmp(a.hex, b.hex, sizeof(int) * 8 * (size_t)a.nhex) == 0, "connectivity differs");
    CHECK(a.nstep == 1 && b.nstep == 1 && b.step[0].nload == 1 && b.step[0].load[0].value == -1.0, "the load");
  }
  ff_model_free(&a);
  ff_model_free(&b);
  free(dos);
}

/* S0 = nodes 1-8; S(k+1) = eight copies of Sk: every set holds the 8 nodes once, in order. */
static void nested_sets(void) {
  char text[8192];
  int len = snprintf(text, sizeof(text), "%s*NSET, NSET=S0\n1, 2, 3, 4, 5, 6, 7, 8\n", CUBE);
  for (int k = 1; k <= 12; k++)
    len += snprintf(text + len, sizeof(text) - (size_t)len, "*NSET, NSET=S%d\nS%d, S%d, S%d, S%d, S%d, S%d, S%d, S%d\n", k,
                    k - 1, k - 1, k - 1, k - 1, k - 1, k - 1, k - 1, k - 1);
  snprintf(text + len, sizeof(text) - (size_t)len, "*NSET, NSET=S12\n8, 1, S3\n");
  ff_model m;
  if (read_deck("test_io_inp_text_sets.inp", text, &m) == FF_OK) {
    int s = ff_model_find_nset(&m, "S12");
    CHECK(s >= 0 && m.nset[s].n == 8, "S12 has %d members, expected 8", s >= 0 ? m.nset[s].n : -1);
    for (int i = 0; s >= 0 && i < m.nset[s].n; i++) CHECK(m.nset[s].item[i] == i, "S12 member %d is node index %d", i, m.nset[s].item[i]);
  }
  ff_model_free(&m);
}

/* A deck 1.3 kB deep in directories: the law's range error names all of the path and the line. */
static void long_path(void) {
  char dir[2048] = ".", path[2200], seg[251];
  memset(seg, 'd', 250);
  seg[250] = '\0';
  for (int k = 0; k < 5; k++) {
    size_t n = strlen(dir);
    snprintf(dir + n, sizeof(dir) - n, "/%s", seg);
    mkdir(dir, 0777);
  }
  snprintf(path, sizeof(path), "%s/law.inp", dir);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model m;
  ff_model_init(&m);
  if (tu_write_text(path, "*MATERIAL, NAME=M\n*FOOTFE LAW, NAME=linear_elastic\nE=-1, nu=0.3\n") != 0) {
    CHECK(0, "cannot write %s", path);
    return;
  }
  int err = ff_inp_read(path, &m, &ctx);
  size_t n = strlen(path);
  CHECK(err == FF_ERR_INPUT && strncmp(ctx.err_msg, path, n) == 0 && strncmp(ctx.err_msg + n, ":3: ", 4) == 0,
        "law error on a %zu-character path: %d '%.80s...'", n, err, ctx.err_msg);
  remove(path);
  for (int k = 0; k < 5; k++) {
    rmdir(dir);
    *strrchr(dir, '/') = '\0';
  }
}

int main(void) {
  bom_crlf();
  nested_sets();
  long_path();
  if (fails) fprintf(stderr, "%d check(s) failed\n", fails);
  return fails ? 1 : 0;
}
