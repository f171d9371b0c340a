/* ff_vtu_write: a small model (2 hexes + 1 rod, result and extra fields) is written, read back
 * by VTK's own XML reader (tests/vtk_check.py under /usr/bin/python3) and compared value by value
 * against a JSON file of what was passed (binary round trip: values must be equal); also a
 * model without result and one whose Points array is exactly 3 zlib blocks, and a 2-block
 * (partial last block) extra field; the output must be byte-identical when written twice,
 * and a failed write must return FF_ERR_IO and leave no file.
 * ctest-label: unit */
#define _POSIX_C_SOURCE 200809L
#include "test_io_vtu_common.h"

#include <stdint.h>
#include <unistd.h>

#include "ff_test_util.h"

static void json_doubles(FILE *f, size_t n, double (*get)(const void *, size_t), const void *d) {
  fputc('[', f);
  for (size_t i = 0; i < n; i++) fprintf(f, "%s%.17g", i ? "," : "", get(d, i));
  fputc(']', f);
}

typedef struct arr {
  const char *name;
  int ncomp;
  int is_int;
  size_t n;          /* values */
  double v[128];
} arr;

static void json_arr(FILE *f, const arr *a, int last) {
  fprintf(f, "    {\"name\": \"%s\", \"ncomp\": %d, \"int\": %d, \"values\": [", a->name, a->ncomp, a->is_int);
  for (size_t i = 0; i < a->n; i++) fprintf(f, "%s%.17g", i ? "," : "", a->v[i]);
  fprintf(f, "]}%s\n", last ? "" : ",");
}

static double get_x(const void *d, size_t i) { return ((const double *)d)[i]; }

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model m;
  ff_result r;
  fixture_model(&m);
  fixture_result(&m, &r, &ctx);
  int nc = m.nhex + m.nrod;

  /* Extra fields: a 2-component point field (double) and an int cell field. */
  double pf[2 * 13];
  for (int i = 0; i < 26; i++) pf[i] = 1.0 / (i + 3.0);
  int32_t cf[3] = {-5, 7, 123456};
  /* A wide one, 13*400*8 = 41600 bytes: two zlib blocks, the last one partial. */
  enum { WIDE = 400 };
  static double wide[13 * WIDE];
  for (int i = 0; i < 13 * WIDE; i++) wide[i] = sin(0.37 * i) * exp(0.001 * i);
  ff_field extra[3] = {{"point_extra", 0, 2, 0, pf}, {"cell_extra", 1, 1, 1, cf}, {"wide & <odd> name", 0, WIDE, 0, wide}};

  const char *vtu = "test_io_vtu_out.vtu", *vtu2 = "test_io_vtu_out2.vtu", *json = "test_io_vtu_out.json";
  if (ff_vtu_write(vtu, &m, &r, extra, 3, &ctx) != FF_OK) TFAIL("ff_vtu_write: %s", ctx.err_msg);
  if (ff_vtu_write(vtu2, &m, &r, extra, 3, &ctx) != FF_OK) TFAIL("ff_vtu_write (2): %s", ctx.err_msg);
  char tmp[256];
  snprintf(tmp, sizeof(tmp), "%s.tmp-%ld", vtu, (long)getpid());
  if (tu_exists(tmp)) TFAIL("temporary file %s left behind", tmp);

  /* Deterministic: same bytes. */
  size_t n1 = 0, n2 = 0;
  char *b1 = tu_slurp(vtu, &n1), *b2 = tu_slurp(vtu2, &n2);
  if (!b1 || !b2) TFAIL("cannot read back %s", vtu);
  if (n1 != n2 || memcmp(b1, b2, n1) != 0) TFAIL("two writes of the same data differ");
  if (n1 < 100 || memcmp(b1, "<?xml", 5) != 0) TFAIL("%s does not start with an XML declaration", vtu);
  if (!strstr(b1, "compressor=\"vtkZLibDataCompressor\"") || !strstr(b1, "header_type=\"UInt64\""))
    TFAIL("%s: not a zlib-compressed UInt64-header file", vtu);
  free(b1);
  free(b2);

  /* A model without result: material only (plus field data). */
  const char *vtu0 = "test_io_vtu_nores.vtu";
  if (ff_vtu_write(vtu0, &m, NULL, NULL, 0, &ctx) != FF_OK) TFAIL("ff_vtu_write (no result): %s", ctx.err_msg);

  /* A failed write: FF_ERR_IO and no file. */
  const char *bad = "no_such_directory_ffvtu/out.vtu";
  if (ff_vtu_write(bad, &m, &r, NULL, 0, &ctx) != FF_ERR_IO) TFAIL("write into a missing directory did not fail with FF_ERR_IO");
  if (ctx.err_msg[0] == 0) TFAIL("no error message for a failed write");
  ff_error_clear(&ctx);
  if (tu_exists(bad)) TFAIL("%s exists after a failed write", bad);

  /* Expected content for the VTK reader. */
  FILE *f = fopen(json, "w");
  if (!f) TFAIL("cannot write %s", json);
  fprintf(f, "{\n  \"npoints\": %d, \"ncells\": %d,\n  \"types\": [12, 12, 3],\n  \"connectivity\": [", m.nnode, nc);
  for (int i = 0; i < 16; i++) fprintf(f, "%d,", m.hex[i]);
  /* Both bricks are 10 x 8 x 6 mm, sheared: VTK must find +480 mm^3 each in the C3D8 order. */
  fprintf(f, "%d,%d],\n  \"hex_volumes\": [480, 480],\n  \"points\": ", m.rod[0], m.rod[1]);
  json_doubles(f, 3 * (size_t)m.nnode, get_x, m.x);
  fprintf(f, ",\n  \"time\": %.17g,\n  \"field_strings\": {\"units\": [\"units: mm, N, MPa, s\"], "
             "\"material_names\": [\"bone\", \"ligament, plantar\"]},\n", r.time);
  arr pa[3] = {{"displacement", 3, 0, 39, {0}}, {"reaction_force", 3, 0, 39, {0}}, {"point_extra", 2, 0, 26, {0}}};
  for (int i = 0; i < 39; i++) pa[0].v[i] = r.u[i], pa[1].v[i] = r.rf[i];
  for (int i = 0; i < 26; i++) pa[2].v[i] = pf[i];
  fprintf(f, "  \"point_arrays\": [\n");
  for (int i = 0; i < 3; i++) json_arr(f, &pa[i], 0);
  fprintf(f, "    {\"name\": \"wide & <odd> name\", \"ncomp\": %d, \"int\": 0, \"values\": ", WIDE);
  json_doubles(f, 13 * WIDE, get_x, wide);
  fprintf(f, "}\n");
  arr ca[8] = {{"cauchy_stress", 6, 0, 18, {0}}, {"von_mises", 1, 0, 3, {0}}, {"principal_stress", 3, 0, 9, {0}},
               {"max_principal_strain", 1, 0, 3, {0}}, {"material", 1, 1, 3, {0}}, {"axial_force", 1, 0, 3, {0}},
               {"rod_flags", 1, 1, 3, {0}}, {"cell_extra", 1, 1, 3, {0}}};
  for (int e = 0; e < m.nhex; e++) {
    for (int k = 0; k < 6; k++) ca[0].v[6 * e + k] = r.hex_stress[6 * e + k];
    ca[1].v[e] = r.hex_vm[e];
    for (int k = 0; k < 3; k++) ca[2].v[3 * e + k] = r.hex_principal[3 * e + k];
    ca[3].v[e] = r.hex_strain[e];
    ca[4].v[e] = m.hex_mat[e];
  }
  ca[4].v[2] = m.rod_mat[0];
  ca[5].v[2] = r.rod_force[0];
  ca[6].v[2] = r.rod_flags[0];
  for (int i = 0; i < 3; i++) ca[7].v[i] = cf[i];
  fprintf(f, "  ],\n  \"cell_arrays\": [\n");
  for (int i = 0; i < 8; i++) json_arr(f, &ca[i], i == 7);
  fprintf(f, "  ],\n  \"exact_point_arrays\": true, \"exact_cell_arrays\": true\n}\n");
  if (fclose(f) != 0) TFAIL("cannot write %s", json);

  /* The no-result file: only material on cells, no point data. */
  const char *json0 = "test_io_vtu_nores.json";
  f = fopen(json0, "w");
  if (!f) TFAIL("cannot write %s", json0);
  fprintf(f, "{\"npoints\": %d, \"ncells\": %d, \"types\": [12, 12, 3],\n \"points\": ", m.nnode, nc);
  json_doubles(f, 3 * (size_t)m.nnode, get_x, m.x);
  fprintf(f, ",\n \"point_arrays\": [], \"cell_arrays\": [{\"name\": \"material\", \"ncomp\": 1, \"int\": 1, "
             "\"values\": [0, 0, 1]}],\n \"exact_point_arrays\": true, \"exact_cell_arrays\": true}\n");
  if (fclose(f) != 0) TFAIL("cannot write %s", json0);

  /* A model whose Points array is exactly 3 zlib blocks (4096 * 3 * 8 = 3 * 32768 bytes): the
   * header's last-block size is then 0, meaning "full". One rod, no hexes. */
  ff_model mb;
  ff_model_init(&mb);
  mb.nnode = 4096;
  mb.x = calloc(3 * 4096, sizeof(double));
  mb.node_id = calloc(4096, sizeof(int));
  for (int i = 0; i < 3 * 4096; i++) mb.x[i] = 0.5 * i + 1.0 / (i + 1);
  mb.nrod = 1;
  mb.rod = calloc(2, sizeof(int));
  mb.rod_mat = calloc(1, sizeof(int));
  mb.rod[1] = 4095;
  const char *vtub = "test_io_vtu_blocks.vtu", *jsonb = "test_io_vtu_blocks.json";
  if (ff_vtu_write(vtub, &mb, NULL, NULL, 0, &ctx) != FF_OK) TFAIL("ff_vtu_write (blocks): %s", ctx.err_msg);
  f = fopen(jsonb, "w");
  if (!f) TFAIL("cannot write %s", jsonb);
  fprintf(f, "{\"npoints\": 4096, \"ncells\": 1, \"types\": [3], \"connectivity\": [0, 4095],\n \"points\": ");
  json_doubles(f, 3 * 4096, get_x, mb.x);
  fprintf(f, ",\n \"point_arrays\": [], \"cell_arrays\": [{\"name\": \"material\", \"ncomp\": 1, \"int\": 1, \"values\": [0]}]}\n");
  if (fclose(f) != 0) TFAIL("cannot write %s", jsonb);
  ff_model_free(&mb);

  int rc = 0;
  const char *py = "/usr/bin/python3";
  if (access(py, X_OK) != 0) {
    fprintf(stderr, "skipped: %s not found, cannot read the VTU back with VTK\n", py);
    rc = 77;
  } else {
    const char *pairs[3][2] = {{vtu, json}, {vtu0, json0}, {vtub, jsonb}};
    for (int i = 0; i < 3 && rc == 0; i++) {
      char cmd[1024];
      snprintf(cmd, sizeof(cmd), "%s %s/tests/vtk_check.py vtu %s %s", py, FF_SOURCE_DIR, pairs[i][0], pairs[i][1]);
      int code = tu_run(cmd);
      if (code == 77) {
        fprintf(stderr, "skipped: VTK python module not available (see message above)\n");
        rc = 77;
      } else if (code != 0) {
        fprintf(stderr, "%s:%d: vtk_check.py rejected %s (exit %d)\n", __FILE__, __LINE__, pairs[i][0], code);
        rc = 1;
      }
    }
  }
  ff_result_free(&r);
  ff_model_free(&m);
  return rc;
}
