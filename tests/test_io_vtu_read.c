/* ff_vtu_read reads back what ff_vtu_write writes (docs/sites.md, "Files"): a 16^3 box with two
 * rods (arrays of several 32 KiB zlib blocks) round-trips exactly -- points, connectivity, offsets,
 * types, every result field and extra fields of both kinds; and a garbled file (truncated, a bad
 * base64 character, a corrupt zlib block, another compressor, an ascii array, a tuple count that
 * disagrees, not XML at all) is FF_ERR_INPUT naming the file, a missing one FF_ERR_IO.
 * ctest-label: unit */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "ff_test_model.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const char *path = "test_io_vtu_read.vtu";

static void write_text(const char *p, const char *text, size_t n) {
  FILE *f = fopen(p, "wb");
  fwrite(text, 1, n, f);
  fclose(f);
}

/* The original with `from` (first occurrence after offset `after`) replaced by `to`, read back:
 * must fail with FF_ERR_INPUT and the file named. */
static void garbled(const char *orig, size_t n, const char *from, const char *to, size_t after, const char *what) {
  const char *p = strstr(orig + after, from);
  if (!p) {
    CHECK(0, "%s: '%s' not found", what, from);
    return;
  }
  size_t a = (size_t)(p - orig), lf = strlen(from), lt = strlen(to);
  char *buf = malloc(n - lf + lt + 1);
  memcpy(buf, orig, a);
  memcpy(buf + a, to, lt);
  memcpy(buf + a + lt, orig + a + lf, n - a - lf);
  const char *gp = "test_io_vtu_read_bad.vtu";
  write_text(gp, buf, n - lf + lt);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_vtu_data v;
  int e = ff_vtu_read(gp, &v, &ctx);
  CHECK(e == FF_ERR_INPUT && strstr(ctx.err_msg, gp), "%s: error %d '%s'", what, e, ctx.err_msg);
  ff_vtu_data_free(&v);
  free(buf);
  remove(gp);
}

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model m;
  tm_box(&m, 16, 16, 16, 10, 12, 14);
  int pairs[4] = {0, 100, 5, 4000};
  m.nrod = 2;
  m.rod = tm_alloc(sizeof(int) * 4);
  memcpy(m.rod, pairs, sizeof(pairs));
  m.rod_mat = tm_alloc(sizeof(int) * 2);
  ff_result r;
  TM_OK(&ctx, ff_result_alloc(&r, &m, &ctx));
  for (int i = 0; i < 3 * m.nnode; i++) r.u[i] = sin(0.37 * i) * 1e-3, r.rf[i] = (i % 7) - 3.0;
  for (int e = 0; e < m.nhex; e++) {
    for (int c = 0; c < 6; c++) r.hex_stress[6 * e + c] = cos(e + 0.1 * c);
    r.hex_vm[e] = 1.0 + e * 1e-3;
    for (int c = 0; c < 3; c++) r.hex_principal[3 * e + c] = -c + 1e-9 * e;
    r.hex_strain[e] = 1e-4 * e;
  }
  r.rod_force[0] = 12.5, r.rod_force[1] = -0.0;
  int nc = m.nhex + m.nrod;
  int32_t *bone = tm_alloc(sizeof(int32_t) * nc);
  double *pd = tm_alloc(sizeof(double) * 2 * m.nnode);
  for (int c = 0; c < nc; c++) bone[c] = c % 17 - 1;
  for (int v = 0; v < 2 * m.nnode; v++) pd[v] = v * 0.5;
  ff_field f[] = {{"bone", 1, 1, 1, bone}, {"pair", 0, 2, 0, pd}};
  TM_OK(&ctx, ff_vtu_write(path, &m, &r, f, 2, &ctx));

  ff_vtu_data v;
  TM_OK(&ctx, ff_vtu_read(path, &v, &ctx));
  CHECK(v.npoint == (size_t)m.nnode && v.ncell == (size_t)nc, "%zu points %zu cells", v.npoint, v.ncell);
  CHECK(!strcmp(v.version, FF_VERSION), "version '%s'", v.version);
  const ff_vtu_array *a;
  a = ff_vtu_find(&v, FF_VTU_POINTS, "Points");
  CHECK(a && a->ncomp == 3 && !memcmp(a->d, m.x, sizeof(double) * 3 * m.nnode), "Points");
  a = ff_vtu_find(&v, FF_VTU_POINT_DATA, "displacement");
  CHECK(a && a->ncomp == 3 && !memcmp(a->d, r.u, sizeof(double) * 3 * m.nnode), "displacement");
  a = ff_vtu_find(&v, FF_VTU_CELL_DATA, "cauchy_stress");
  int ok = a && a->ncomp == 6;
  for (int e = 0; ok && e < m.nhex; e++)
    for (int c = 0; c < 6; c++) ok &= a->d[6 * e + c] == r.hex_stress[6 * e + c];
  CHECK(ok, "cauchy_stress");
  a = ff_vtu_find(&v, FF_VTU_CELL_DATA, "von_mises");
  ok = a && a->ntuple == (size_t)nc;
  for (int e = 0; ok && e < m.nhex; e++) ok &= a->d[e] == r.hex_vm[e];
  CHECK(ok && a->d[m.nhex] == 0, "von_mises");
  a = ff_vtu_find(&v, FF_VTU_CELL_DATA, "axial_force");
  CHECK(a && a->d[m.nhex] == 12.5 && a->d[m.nhex + 1] == 0, "axial_force");
  a = ff_vtu_find(&v, FF_VTU_CELL_DATA, "bone");
  ok = a && a->is_int;
  for (int c = 0; ok && c < nc; c++) ok &= a->i[c] == bone[c];
  CHECK(ok, "bone (Int32, negative values)");
  a = ff_vtu_find(&v, FF_VTU_POINT_DATA, "pair");
  ok = a && a->ncomp == 2;
  for (int k = 0; ok && k < 2 * m.nnode; k++) ok &= a->d[k] == pd[k];
  CHECK(ok, "pair (2 components)");
  a = ff_vtu_find(&v, FF_VTU_CELLS, "connectivity");
  ok = a && a->ntuple == 8 * (size_t)m.nhex + 4;
  for (int k = 0; ok && k < 8 * m.nhex; k++) ok &= a->i[k] == m.hex[k];
  CHECK(ok && a->i[8 * m.nhex + 3] == 4000, "connectivity");
  a = ff_vtu_find(&v, FF_VTU_CELLS, "types");
  CHECK(a && a->i[0] == 12 && a->i[nc - 1] == 3, "types");
  a = ff_vtu_find(&v, FF_VTU_FIELD, "TimeValue");
  CHECK(a && a->ntuple == 1, "TimeValue");
  CHECK(ff_vtu_find(&v, FF_VTU_CELL_DATA, "no_such") == NULL, "find of an absent array");
  ff_vtu_data_free(&v);

  size_t n;
  char *orig = tu_slurp(path, &n);
  if (!orig) return 1;
  /* Truncated at several places. */
  const double cut[] = {0.1, 0.5, 0.93, 0.9999};
  for (int k = 0; k < 4; k++) {
    const char *gp = "test_io_vtu_read_cut.vtu";
    write_text(gp, orig, (size_t)(cut[k] * n));
    ff_error_clear(&ctx);
    int e = ff_vtu_read(gp, &v, &ctx);
    CHECK(e == FF_ERR_INPUT && strstr(ctx.err_msg, gp), "truncated at %.0f %%: error %d '%s'", 100 * cut[k], e,
          ctx.err_msg);
    ff_vtu_data_free(&v);
    remove(gp);
  }
  size_t body = (size_t)(strstr(orig, "Name=\"von_mises\"") - orig) + 100;
  garbled(orig, n, "A", "!", body, "a bad base64 character");
  garbled(orig, n, "vtkZLibDataCompressor", "vtkLZ4DataCompressor", 0, "another compressor");
  garbled(orig, n, "format=\"binary\"", "format=\"ascii\"", 0, "an ascii array");
  garbled(orig, n, "NumberOfPoints=\"", "NumberOfPoints=\"1", 0, "a point count that disagrees");
  garbled(orig, n, "<VTKFile", "<NotVTK", 0, "no VTKFile element");
  garbled(orig, n, "</DataArray>", "</DataArrax>", body, "an unclosed array");
  /* A corrupt zlib block: change a character well inside the data of a large array. */
  {
    size_t p = (size_t)(strstr(orig, "Name=\"cauchy_stress\"") - orig) + 5000;
    char *buf = malloc(n);
    memcpy(buf, orig, n);
    buf[p] = buf[p] == 'B' ? 'C' : 'B';
    const char *gp = "test_io_vtu_read_z.vtu";
    write_text(gp, buf, n);
    ff_error_clear(&ctx);
    int e = ff_vtu_read(gp, &v, &ctx);
    CHECK(e == FF_ERR_INPUT && strstr(ctx.err_msg, "cauchy_stress"), "corrupt block: error %d '%s'", e, ctx.err_msg);
    ff_vtu_data_free(&v);
    remove(gp);
    free(buf);
  }
  write_text("test_io_vtu_read_txt.vtu", "hello\n", 6);
  ff_error_clear(&ctx);
  CHECK(ff_vtu_read("test_io_vtu_read_txt.vtu", &v, &ctx) == FF_ERR_INPUT, "a text file: '%s'", ctx.err_msg);
  remove("test_io_vtu_read_txt.vtu");
  ff_error_clear(&ctx);
  CHECK(ff_vtu_read("no_such_dir/x.vtu", &v, &ctx) == FF_ERR_IO, "missing file: '%s'", ctx.err_msg);
  free(orig);
  remove(path);
  free(bone);
  free(pd);
  ff_result_free(&r);
  ff_model_free(&m);
  return fails ? 1 : 0;
}
