/* Material registry and parameter parsing: lookups are case-insensitive, lists are complete and
 * NULL-terminated, ops tables are consistent (split laws have volumetric), and missing, unknown
 * or out-of-range parameters are FF_ERR_INPUT with a message naming p->where. A parameter list
 * that is full refuses one more name, never drops it: ff_params_set with FF_ERR_INPUT (a file
 * with too many parameters), ff_params_put (a law writing its own) with FF_ERR_INTERNAL.
 * ctest-label: unit */
#include <stdlib.h>

#include "material/material_private.h"
#include "test_material_util.h"

static int failures = 0;
#define FAIL(...)                 \
  do {                            \
    fprintf(stderr, __VA_ARGS__); \
    fputc('\n', stderr);          \
    failures++;                   \
  } while (0)

static int try_create(const char *law, int n, const char *const *names, const double *values, ff_ctx *ctx) {
  ff_params p;
  memset(&p, 0, sizeof(p));
  p.where = "deck.inp:42";
  ff_ctx_init(ctx);
  const ff_solid_ops *o = ff_solid_find(law);
  if (!o) return -1;
  double params[512];
  memset(params, 0, sizeof(params));
  for (int i = 0; i < n; i++) ff_params_set(&p, names[i], values[i], ctx);
  return o->create(&p, params, ctx);
}

static void full_lists(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_params p = {0}, q = {0};
  const int cap = (int)(sizeof(p.item) / sizeof(p.item[0]));
  p.where = "deck.inp:7";
  char name[32];
  for (int i = 0; i < cap; i++) {
    snprintf(name, sizeof(name), "p%d", i);
    if (ff_params_set(&p, name, i, &ctx) || ff_params_put(&q, name, i, &ctx)) FAIL("parameter %d of %d refused: %s", i + 1, cap, ctx.err_msg);
  }
  int e1 = ff_params_set(&p, "one_more", 1.0, &ctx);
  if (e1 != FF_ERR_INPUT || !strstr(ctx.err_msg, "deck.inp:7") || !strstr(ctx.err_msg, "too many parameters") || p.n != cap)
    FAIL("ff_params_set on a full list: %d, n = %d, '%s'", e1, p.n, ctx.err_msg);
  ff_ctx_init(&ctx);
  int e2 = ff_params_put(&q, "one_more", 1.0, &ctx);
  if (e2 != FF_ERR_INTERNAL || !strstr(ctx.err_msg, "one_more") || q.n != cap)
    FAIL("ff_params_put on a full list: %d, n = %d, '%s'", e2, q.n, ctx.err_msg);
  ff_params r = {0};
  ff_ctx_init(&ctx);
  int e3 = ff_params_put(&r, "a_name_of_thirty_two_characters_", 1.0, &ctx);
  if (e3 != FF_ERR_INTERNAL || r.n != 0) FAIL("ff_params_put with a 32-character name: %d, n = %d", e3, r.n);
}

int main(void) {
  full_lists();
  const char *const solids[] = {"linear_elastic", "svk", "neo_hookean", "fat_pad"};
  int n = 0;
  for (const ff_solid_ops *const *l = ff_solid_list(); *l; l++, n++) {
    const ff_solid_ops *o = *l;
    if (!o->name || !o->create || !o->stress || !o->moduli || o->param_size == 0 || o->param_size > 512 * sizeof(double))
      FAIL("solid law %d: incomplete ops table", n);
    if ((o->split != 0) != (o->volumetric != NULL)) FAIL("%s: split = %d but volumetric %s", o->name, o->split, o->volumetric ? "set" : "NULL");
    if (ff_solid_find(o->name) != o) FAIL("%s: not found by its own name", o->name);
  }
  if (n != 4) FAIL("ff_solid_list has %d laws, expected 4", n);
  for (int i = 0; i < 4; i++)
    if (!ff_solid_find(solids[i])) FAIL("%s not registered", solids[i]);
  if (ff_solid_find("NEO_HOOKEAN") != ff_solid_find("neo_hookean") || ff_solid_find("mooney") || ff_solid_find(NULL))
    FAIL("ff_solid_find: case-insensitivity or unknown names");
  if (!ff_solid_find("linear_elastic")->split || ff_solid_find("svk")->split || !ff_solid_find("neo_hookean")->split ||
      !ff_solid_find("fat_pad")->split)
    FAIL("split flags: linear_elastic, neo_hookean, fat_pad split; svk not");

  ff_ctx ctx;
  /* Valid sets. */
  if (try_create("linear_elastic", 2, (const char *const[]){"E", "nu"}, (const double[]){7300, 0.3}, &ctx))
    FAIL("linear_elastic valid: %s", ctx.err_msg);
  if (try_create("neo_hookean", 2, (const char *const[]){"c10", "d1"}, (const double[]){0.5, 0.1}, &ctx))
    FAIL("neo_hookean C10/D1 valid: %s", ctx.err_msg);
  if (try_create("fat_pad", 0, NULL, NULL, &ctx)) FAIL("fat_pad defaults: %s", ctx.err_msg);
  if (try_create("fat_pad", 2, (const char *const[]){"A", "B"}, (const double[]){0.01, 8.0}, &ctx))
    FAIL("fat_pad a = 0.01, b = 8: %s", ctx.err_msg);

  /* Invalid sets. */
  struct {
    const char *law;
    int n;
    const char *names[3];
    double values[3];
  } bad[] = {
      {"linear_elastic", 1, {"E"}, {7300}},                      /* nu missing */
      {"linear_elastic", 2, {"E", "nu"}, {0.0, 0.3}},            /* E <= 0 */
      {"linear_elastic", 2, {"E", "nu"}, {1.0, 0.5}},            /* nu = 0.5 */
      {"svk", 2, {"E", "nu"}, {1.0, -1.0}},                      /* nu = -1 */
      {"svk", 3, {"E", "nu", "G"}, {1.0, 0.3, 1.0}},             /* unknown */
      {"neo_hookean", 3, {"E", "nu", "C10"}, {1.0, 0.3, 1.0}},   /* mixed */
      {"neo_hookean", 1, {"C10"}, {1.0}},                        /* D1 missing */
      {"neo_hookean", 2, {"C10", "D1"}, {1.0, 0.0}},             /* D1 <= 0 */
      {"neo_hookean", 2, {"C10", "D1"}, {-1.0, 0.1}},            /* C10 <= 0 */
      {"neo_hookean", 2, {"E", "nu"}, {1.0, 0.6}},               /* nu out of range */
      {"fat_pad", 1, {"b"}, {0.0}},                              /* b <= 0 */
      {"fat_pad", 1, {"a"}, {-0.006}},                           /* a <= 0 */
      {"fat_pad", 1, {"nu"}, {0.5}},                             /* nu = 0.5 */
      {"fat_pad", 1, {"E"}, {1.0}},                              /* unknown */
  };
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
    int err = try_create(bad[i].law, bad[i].n, bad[i].names, bad[i].values, &ctx);
    if (err != FF_ERR_INPUT || !strstr(ctx.err_msg, "deck.inp:42"))
      FAIL("%s: bad set %zu gave %d, message '%s'", bad[i].law, i, err, ctx.err_msg);
  }
  /* params is the inverse of create for every registered law: create(params(block)) rebuilds
   * the block byte for byte (the deck writer relies on it). */
  struct {
    const char *law;
    int rod;
    const char *spec[3];
    double values[3];
    int n;
  } inv[] = {
      {"linear_elastic", 0, {"E", "nu"}, {7300, 0.3}, 2},
      {"svk", 0, {"E", "nu"}, {1.5, 0.1}, 2},
      {"neo_hookean", 0, {"E", "nu"}, {7300, 0.3}, 2},
      {"neo_hookean", 0, {"C10", "D1"}, {0.17, 0.03}, 2},
      {"fat_pad", 0, {"a", "b", "nu"}, {0.007, 9.0, 0.49}, 3},
      {"linear", 1, {"E"}, {250}, 1},
      {"linear", 1, {"k"}, {12.5}, 1},
      {"tension_only_linear", 1, {"k"}, {3.0}, 1},
      {"ligament_cubic", 1, {"a", "b", "c"}, {-4.0, 5.0, 0.3}, 3},
  };
  int covered_solid = 0, covered_rod = 0;
  for (size_t i = 0; i < sizeof(inv) / sizeof(inv[0]); i++) {
    ff_params p = {0}, q = {0};
    p.where = "inverse";
    for (int k = 0; k < inv[i].n; k++) ff_params_set(&p, inv[i].spec[k], inv[i].values[k], &ctx);
    const ff_solid_ops *so = inv[i].rod ? NULL : ff_solid_find(inv[i].law);
    const ff_rod_ops *ro = inv[i].rod ? ff_rod_find(inv[i].law) : NULL;
    size_t size = so ? so->param_size : ro ? ro->param_size : 0;
    if (!size || !(so ? so->params != NULL : ro->params != NULL)) {
      FAIL("%s: not registered or no params entry", inv[i].law);
      continue;
    }
    unsigned char *b1 = calloc(1, size), *b2 = calloc(1, size);
    int e1 = so ? so->create(&p, b1, &ctx) : ro->create(&p, b1, &ctx);
    int e0 = so ? so->params(b1, &q, &ctx) : ro->params(b1, &q, &ctx);
    if (e0) FAIL("%s: params failed: %s", inv[i].law, ctx.err_msg);
    q.where = "inverse";
    int e2 = so ? so->create(&q, b2, &ctx) : ro->create(&q, b2, &ctx);
    if (e1 || e2 || memcmp(b1, b2, size) != 0) FAIL("%s: create(params(block)) differs from the block", inv[i].law);
    free(b1);
    free(b2);
    covered_solid += so != NULL;
    covered_rod += ro != NULL;
  }
  int nsolid = 0, nrod = 0;
  for (const ff_solid_ops *const *l = ff_solid_list(); *l; l++) nsolid++;
  for (const ff_rod_ops *const *l = ff_rod_list(); *l; l++) nrod++;
  if (nsolid != 4 || nrod != 3) FAIL("registry has %d solid and %d rod laws: update the inverse table", nsolid, nrod);
  if (failures) fprintf(stderr, "%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
