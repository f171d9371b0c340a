/* Round trip of the deck writer: tests/decks/rich.inp -> ff_inp_read -> ff_inp_write ->
 * ff_inp_read gives an identical model (bitwise: coordinates, parameter blocks, step data, sets;
 * only the source path differs). A second round trip with per-rod areas that no element set
 * describes checks the generated section sets. Also the number formatting: at most 20 characters
 * (CalculiX's field width), exact whenever an exact text fits, else within 1e-14 relative.
 * ctest-label: unit */
#include "footfe/io.h"
#include "io/inp_private.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

#define SAME(what, a, b, n) CHECK((n) == 0 || memcmp((a), (b), (size_t)(n) * sizeof(*(a))) == 0, "%s differ", what)

/* a and b are equal except for the source and, in b, extra_elsets generated element sets at the end. */
static void compare(const ff_model *a, const ff_model *b, int extra_elsets) {
  CHECK((a->heading == NULL) == (b->heading == NULL) && (!a->heading || strcmp(a->heading, b->heading) == 0), "heading");
  CHECK(a->nnode == b->nnode && a->nhex == b->nhex && a->nrod == b->nrod && a->nmat == b->nmat && a->nnset == b->nnset &&
            a->nelset + extra_elsets == b->nelset && a->nstep == b->nstep,
        "counts: nodes %d/%d hex %d/%d rod %d/%d mat %d/%d nset %d/%d elset %d+%d/%d step %d/%d", a->nnode, b->nnode,
        a->nhex, b->nhex, a->nrod, b->nrod, a->nmat, b->nmat, a->nnset, b->nnset, a->nelset, extra_elsets, b->nelset,
        a->nstep, b->nstep);
  if (fails) return;
  SAME("x", a->x, b->x, 3 * a->nnode);
  SAME("node_id", a->node_id, b->node_id, a->nnode);
  SAME("hex", a->hex, b->hex, 8 * a->nhex);
  SAME("hex_id", a->hex_id, b->hex_id, a->nhex);
  SAME("hex_mat", a->hex_mat, b->hex_mat, a->nhex);
  SAME("hex_form", a->hex_form, b->hex_form, a->nhex);
  SAME("rod", a->rod, b->rod, 2 * a->nrod);
  SAME("rod_id", a->rod_id, b->rod_id, a->nrod);
  SAME("rod_mat", a->rod_mat, b->rod_mat, a->nrod);
  SAME("rod_area", a->rod_area, b->rod_area, a->nrod);
  SAME("rod_share", a->rod_share, b->rod_share, a->nrod);
  for (int k = 0; k < a->nmat; k++) {
    const ff_material *p = &a->mat[k], *q = &b->mat[k];
    CHECK(strcmp(p->name, q->name) == 0, "material %d name %s/%s", k, p->name, q->name);
    CHECK(p->solid == q->solid && p->rod == q->rod && p->rod_scale == q->rod_scale, "material %s laws or scale", p->name);
    if (p->solid && p->solid == q->solid)
      CHECK(memcmp(p->solid_params, q->solid_params, p->solid->param_size) == 0, "material %s solid parameters", p->name);
    if (p->rod && p->rod == q->rod)
      CHECK(memcmp(p->rod_params, q->rod_params, p->rod->param_size) == 0, "material %s rod parameters", p->name);
  }
  for (int pass = 0; pass < 2; pass++) {
    const ff_set *sa = pass ? a->elset : a->nset, *sb = pass ? b->elset : b->nset;
    int n = pass ? a->nelset : a->nnset;
    for (int s = 0; s < n; s++) {
      CHECK(strcmp(sa[s].name, sb[s].name) == 0 && sa[s].n == sb[s].n, "set %s/%s", sa[s].name, sb[s].name);
      if (sa[s].n == sb[s].n) SAME(sa[s].name, sa[s].item, sb[s].item, sa[s].n);
    }
  }
  for (int s = 0; s < a->nstep; s++) {
    const ff_step *p = &a->step[s], *q = &b->step[s];
    CHECK(strcmp(p->name, q->name) == 0 && p->nlgeom == q->nlgeom && p->direct == q->direct && p->dt0 == q->dt0 &&
              p->period == q->period && p->dtmin == q->dtmin && p->dtmax == q->dtmax && p->max_inc == q->max_inc &&
              p->max_iter == q->max_iter,
          "step %d header", s + 1);
    CHECK(p->nbc == q->nbc && p->nload == q->nload && p->nreq == q->nreq, "step %d counts", s + 1);
    if (p->nbc == q->nbc) SAME("bc", p->bc, q->bc, p->nbc);
    if (p->nload == q->nload) SAME("load", p->load, q->load, p->nload);
    if (p->nreq == q->nreq) SAME("req", p->req, q->req, p->nreq);
  }
}

static int read_write_read(const char *in, ff_model *a, ff_model *b, int modify) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  const char *out = modify ? "test_io_inp_roundtrip_2.inp" : "test_io_inp_roundtrip.inp";
  if (!a->nnode && ff_inp_read(in, a, &ctx)) {
    fprintf(stderr, "read %s: %s\n", in, ctx.err_msg);
    return 1;
  }
  if (ff_inp_write(out, a, &ctx)) {
    fprintf(stderr, "write %s: %s\n", out, ctx.err_msg);
    return 1;
  }
  if (ff_inp_read(out, b, &ctx)) {
    fprintf(stderr, "read back %s: %s\n", out, ctx.err_msg);
    return 1;
  }
  remove(out);
  return 0;
}

static void check_format(void) {
  static const struct {
    double x;
    const char *text;
  } fixed[] = {{0.3, "0.3"}, {7300, "7300"}, {1e-4, "1e-4"}, {-2.5, "-2.5"}, {0.0, "0"}, {200, "200"},
               {1.0 / 3.0, "0.3333333333333333"}, {5e-324, "5e-324"}, {-1e-300, "-1e-300"}};
  char buf[32];
  for (size_t i = 0; i < sizeof(fixed) / sizeof(fixed[0]); i++) {
    int exact = ff_inp_format_double(fixed[i].x, buf);
    CHECK(exact && strcmp(buf, fixed[i].text) == 0, "format %.17g: '%s', expected '%s'", fixed[i].x, buf, fixed[i].text);
  }
  CHECK(ff_inp_format_double(-0.0, buf) && strtod(buf, NULL) == 0.0 && signbit(strtod(buf, NULL)), "-0 keeps its sign: '%s'", buf);
  /* Random doubles over many magnitudes (xorshift, fixed seed). */
  uint64_t s = 88172645463325252ull;
  int exact = 0, n = 20000;
  double worst = 0.0;
  for (int i = 0; i < n; i++) {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    double mant = (double)(s >> 11) / 9007199254740992.0; /* [0, 1) */
    int e = (int)(s % 41) - 20;
    double x = (s & 1 ? -1.0 : 1.0) * (0.5 + mant) * pow(10.0, e);
    int ok = ff_inp_format_double(x, buf);
    double y = strtod(buf, NULL);
    CHECK(strlen(buf) <= FF_INP_FIELD_WIDTH, "format %.17g: '%s' longer than %d", x, buf, FF_INP_FIELD_WIDTH);
    CHECK(ok == (y == x), "format %.17g: exact flag %d for '%s'", x, ok, buf);
    if (ok) exact++;
    worst = fmax(worst, fabs(y - x) / fabs(x));
    if (fails > 10) return;
  }
  CHECK(worst < 1e-14, "worst relative rounding %g", worst);
  /* The largest double needs 24 characters; it is rounded, stays finite and fits. */
  int ok = ff_inp_format_double(-1.7976931348623157e308, buf);
  CHECK(!ok && strlen(buf) <= FF_INP_FIELD_WIDTH && isfinite(strtod(buf, NULL)), "DBL_MAX: '%s'", buf);
  /* Most random 17-digit values fit: those that need 17 digits and an exponent do not. */
  CHECK(exact > n / 2, "only %d of %d exact", exact, n);
}

/* A law that cannot write its parameters (no params entry): ff_inp_write must refuse it and
 * leave no file. */
static int mystery_create(const ff_params *p, void *params, ff_ctx *ctx) {
  double v = 1.0;
  ff_params_find(p, "q", &v);
  *(double *)params = v * v;
  return FF_OK;
}

static void check_unknown_law(ff_model *a) {
  static const ff_solid_ops mystery = {"mystery", sizeof(double), 0, mystery_create, NULL, NULL, NULL, NULL};
  const ff_solid_ops *saved = a->mat[1].solid;
  void *saved_params = a->mat[1].solid_params;
  double block = 4.0;
  a->mat[1].solid = &mystery;
  a->mat[1].solid_params = &block;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  const char *out = "test_io_inp_roundtrip_unknown.inp";
  remove(out);
  int err = ff_inp_write(out, a, &ctx);
  CHECK(err == FF_ERR_INPUT && strstr(ctx.err_msg, "mystery") && strstr(ctx.err_msg, a->mat[1].name),
        "unknown law: error %d '%s'", err, ctx.err_msg);
  FILE *fp = fopen(out, "r");
  CHECK(fp == NULL, "a failed write left %s behind", out);
  if (fp) fclose(fp);
  a->mat[1].solid = saved;
  a->mat[1].solid_params = saved_params;
}

int main(void) {
  char path[4096];
  snprintf(path, sizeof(path), "%s/tests/decks/rich.inp", FF_SOURCE_DIR);
  check_format();
  ff_model a, b;
  ff_model_init(&a);
  ff_model_init(&b);
  if (read_write_read(path, &a, &b, 0)) return 1;
  compare(&a, &b, 0);
  check_unknown_law(&a);
  /* Coordinates with 17 significant digits that still fit 20 characters stay exact (node 101
   * moves by a fraction of its element's 1 mm edges: the element stays valid). */
  ff_model_free(&b);
  a.x[0] = 0.12345678901234567;
  a.x[1] = -0.1 / 3.0;
  /* Rod 0 gets its own area: no element set holds exactly the rods of (ligament, 3 mm^2) or of
   * (ligament, 2.5 mm^2), so the writer adds two section sets. */
  a.rod_area[0] = 3.0;
  if (read_write_read(path, &a, &b, 1)) return 1;
  compare(&a, &b, 2);
  ff_model_free(&a);
  ff_model_free(&b);
  if (fails) fprintf(stderr, "%d check(s) failed\n", fails);
  return fails ? 1 : 0;
}
