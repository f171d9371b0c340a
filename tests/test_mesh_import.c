/* Surface import through assimp: one cube written as ascii STL, binary STL, OBJ (with quads),
 * PLY and OFF gives the same welded surface (8 vertices, 12 triangles, volume and box exact to
 * 1e-9 relative); scale, transform and mirror are applied; the weld merges within and only
 * within its tolerance; a glTF scene with two node-transformed instances of a mesh merges them
 * with their transforms; unreadable files are FF_ERR_INPUT naming the file.
 * ctest-label: unit */
#include "footfe/mesh.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define FAIL(...) do { fprintf(stderr, "test_mesh_import: " __VA_ARGS__); fprintf(stderr, "\n"); return 1; } while (0)

static const double V[8][3] = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0},
                               {0, 0, 10}, {10, 0, 10}, {10, 10, 10}, {0, 10, 10}};
/* outward quads */
static const int Q[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};

static void tri_of(int t, int *v) {
  const int *q = Q[t / 2];
  if (t % 2 == 0) v[0] = q[0], v[1] = q[1], v[2] = q[2];
  else v[0] = q[0], v[1] = q[2], v[2] = q[3];
}

static int write_files(void) {
  FILE *f = fopen("cube_ascii.stl", "w");
  if (!f) return 1;
  fprintf(f, "solid cube\n");
  for (int t = 0; t < 12; t++) {
    int v[3];
    tri_of(t, v);
    fprintf(f, " facet normal 0 0 0\n  outer loop\n");
    for (int k = 0; k < 3; k++) fprintf(f, "   vertex %g %g %g\n", V[v[k]][0], V[v[k]][1], V[v[k]][2]);
    fprintf(f, "  endloop\n endfacet\n");
  }
  fprintf(f, "endsolid cube\n");
  fclose(f);
  f = fopen("cube_binary.stl", "wb");
  if (!f) return 1;
  char hdr[80] = "solid cube (a binary STL whose header starts like an ascii one)";
  fwrite(hdr, 1, 80, f);
  uint32_t n = 12;
  fwrite(&n, 4, 1, f);
  for (int t = 0; t < 12; t++) {
    int v[3];
    tri_of(t, v);
    float rec[12] = {0};
    for (int k = 0; k < 3; k++)
      for (int d = 0; d < 3; d++) rec[3 + 3 * k + d] = (float)V[v[k]][d];
    fwrite(rec, 4, 12, f);
    uint16_t attr = 0;
    fwrite(&attr, 2, 1, f);
  }
  fclose(f);
  f = fopen("cube.obj", "w");
  if (!f) return 1;
  for (int v = 0; v < 8; v++) fprintf(f, "v %g %g %g\n", V[v][0], V[v][1], V[v][2]);
  for (int q = 0; q < 6; q++) fprintf(f, "f %d %d %d %d\n", Q[q][0] + 1, Q[q][1] + 1, Q[q][2] + 1, Q[q][3] + 1);
  fclose(f);
  f = fopen("cube.ply", "w");
  if (!f) return 1;
  fprintf(f, "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 12\nproperty list uchar int vertex_indices\nend_header\n");
  for (int v = 0; v < 8; v++) fprintf(f, "%g %g %g\n", V[v][0], V[v][1], V[v][2]);
  for (int t = 0; t < 12; t++) {
    int v[3];
    tri_of(t, v);
    fprintf(f, "3 %d %d %d\n", v[0], v[1], v[2]);
  }
  fclose(f);
  f = fopen("cube.off", "w");
  if (!f) return 1;
  fprintf(f, "OFF\n8 6 0\n");
  for (int v = 0; v < 8; v++) fprintf(f, "%g %g %g\n", V[v][0], V[v][1], V[v][2]);
  for (int q = 0; q < 6; q++) fprintf(f, "4 %d %d %d %d\n", Q[q][0], Q[q][1], Q[q][2], Q[q][3]);
  fclose(f);
  /* glTF 2.0, the cube mesh used by two nodes: one translated by (100, 0, 0), one scaled by 2
   * under a parent translated by (0, 50, 0) — the importer must apply the node transforms */
  {
    unsigned char buf[96 + 72];
    for (int v = 0; v < 8; v++)
      for (int d = 0; d < 3; d++) {
        float c = (float)V[v][d];
        memcpy(buf + 12 * v + 4 * d, &c, 4);
      }
    for (int t = 0; t < 12; t++) {
      int v[3];
      tri_of(t, v);
      for (int k = 0; k < 3; k++) {
        uint16_t i = (uint16_t)v[k];
        memcpy(buf + 96 + 2 * (3 * t + k), &i, 2);
      }
    }
    static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char enc[4 * (sizeof(buf) + 2) / 3 + 1];
    size_t n = 0;
    for (size_t i = 0; i < sizeof(buf); i += 3) {
      unsigned w = (unsigned)buf[i] << 16 | (i + 1 < sizeof(buf) ? (unsigned)buf[i + 1] << 8 : 0) |
                   (i + 2 < sizeof(buf) ? buf[i + 2] : 0);
      enc[n++] = b64[(w >> 18) & 63];
      enc[n++] = b64[(w >> 12) & 63];
      enc[n++] = i + 1 < sizeof(buf) ? b64[(w >> 6) & 63] : '=';
      enc[n++] = i + 2 < sizeof(buf) ? b64[w & 63] : '=';
    }
    enc[n] = 0;
    f = fopen("two_cubes.gltf", "w");
    if (!f) return 1;
    fprintf(f,
            "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],"
            "\"nodes\":[{\"mesh\":0,\"translation\":[100,0,0]},{\"translation\":[0,50,0],\"children\":[2]},"
            "{\"mesh\":0,\"scale\":[2,2,2]}],"
            "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
            "\"buffers\":[{\"byteLength\":168,\"uri\":\"data:application/octet-stream;base64,%s\"}],"
            "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":96,\"target\":34962},"
            "{\"buffer\":0,\"byteOffset\":96,\"byteLength\":72,\"target\":34963}],"
            "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":8,\"type\":\"VEC3\","
            "\"min\":[0,0,0],\"max\":[10,10,10]},"
            "{\"bufferView\":1,\"componentType\":5123,\"count\":36,\"type\":\"SCALAR\"}]}\n",
            enc);
    fclose(f);
  }
  f = fopen("garbage.stl", "w");
  if (!f) return 1;
  fprintf(f, "this is not a surface mesh at all\n\x01\x02\x03\n");
  fclose(f);
  f = fopen("empty.ply", "w");
  if (!f) return 1;
  fclose(f);
  return 0;
}

static int check_cube(const ff_surface *s, const char *what, double scale, const double *shift) {
  double bb[6], vol = ff_surface_volume(s);
  ff_surface_bbox(s, bb);
  if (s->nvert != 8 || s->ntri != 12) FAIL("%s: %d vertices and %d triangles, expected 8 and 12", what, s->nvert, s->ntri);
  double ev = 1000.0 * scale * scale * scale;
  if (fabs(vol - ev) > 1e-9 * ev) FAIL("%s: volume %.12g, expected %.12g", what, vol, ev);
  for (int d = 0; d < 3; d++)
    if (fabs(bb[d] - shift[d]) > 1e-9 || fabs(bb[3 + d] - shift[d] - 10.0 * scale) > 1e-9)
      FAIL("%s: bbox axis %d [%g, %g]", what, d, bb[d], bb[3 + d]);
  return 0;
}

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (write_files()) FAIL("cannot write the test files");
  const char *files[] = {"cube_ascii.stl", "cube_binary.stl", "cube.obj", "cube.ply", "cube.off"};
  const double zero[3] = {0, 0, 0};
  for (int i = 0; i < 5; i++) {
    ff_surface s;
    if (ff_surface_import(files[i], 1.0, NULL, &s, &ctx) != FF_OK) FAIL("%s: %s", files[i], ctx.err_msg);
    if (check_cube(&s, files[i], 1.0, zero)) return 1;
    ff_surface_report r;
    if (ff_surface_validate(&s, &r, &ctx) != FF_OK) FAIL("%s: validate: %s", files[i], ctx.err_msg);
    if (r.reversed) FAIL("%s: reported reversed", files[i]);
    ff_surface_free(&s);
  }
  /* scale 2, rotation of 90 degrees about z, shift: x' = -2y + 5, y' = 2x - 3, z' = 2z + 1 */
  {
    const double T[12] = {0, -1, 0, 25, 1, 0, 0, -3, 0, 0, 1, 1};
    ff_surface s;
    if (ff_surface_import("cube_binary.stl", 2.0, T, &s, &ctx) != FF_OK) FAIL("transform: %s", ctx.err_msg);
    const double shift[3] = {5, -3, 1};
    if (check_cube(&s, "scaled and rotated", 2.0, shift)) return 1;
    ff_surface_free(&s);
    /* a mirror keeps the surface outward */
    const double M[12] = {-1, 0, 0, 10, 0, 1, 0, 0, 0, 0, 1, 0};
    if (ff_surface_import("cube.obj", 1.0, M, &s, &ctx) != FF_OK) FAIL("mirror: %s", ctx.err_msg);
    if (check_cube(&s, "mirrored", 1.0, zero)) return 1;
    ff_surface_free(&s);
  }
  /* glTF with node transforms: two cubes, 1000 + 8000 mm^3, box [0, 110] x [0, 70] x [0, 20] */
  {
    ff_surface s;
    if (ff_surface_import("two_cubes.gltf", 1.0, NULL, &s, &ctx) != FF_OK) FAIL("gltf: %s", ctx.err_msg);
    double bb[6], vol = ff_surface_volume(&s);
    ff_surface_bbox(&s, bb);
    const double ebb[6] = {0, 0, 0, 110, 70, 20};
    if (s.nvert != 16 || s.ntri != 24 || fabs(vol - 9000.0) > 1e-6)
      FAIL("gltf: %d vertices, %d triangles, volume %g (expected 16, 24, 9000)", s.nvert, s.ntri, vol);
    for (int d = 0; d < 6; d++)
      if (fabs(bb[d] - ebb[d]) > 1e-9) FAIL("gltf: bbox[%d] = %g, expected %g", d, bb[d], ebb[d]);
    ff_surface_free(&s);
  }
  /* unreadable files */
  {
    const char *bad[] = {"garbage.stl", "empty.ply", "no_such_file.stl"};
    for (int i = 0; i < 3; i++) {
      ff_surface s;
      ff_error_clear(&ctx);
      int rc = ff_surface_import(bad[i], 1.0, NULL, &s, &ctx);
      if (rc != FF_ERR_INPUT) FAIL("%s: expected FF_ERR_INPUT, got %d", bad[i], rc);
      if (!strstr(ctx.err_msg, bad[i])) FAIL("%s: message does not name the file: %s", bad[i], ctx.err_msg);
      if (s.nvert != 0 || s.x != NULL) FAIL("%s: output not empty after failure", bad[i]);
    }
    ff_error_clear(&ctx);
  }
  /* weld: copies 1e-8 of the diagonal apart merge, 1e-4 apart stay */
  {
    double x[3 * 6] = {0, 0, 0, 10, 0, 0, 0, 10, 0, 1e-7, 0, 0, 10, 1e-7, 0, 0, 10 + 2e-3, 0};
    int t[6] = {0, 1, 2, 3, 4, 5};
    ff_surface s;
    if (ff_surface_set(&s, "weld", 6, x, 2, t, &ctx)) FAIL("set: %s", ctx.err_msg);
    int merged = 0;
    if (ff_surface_weld(&s, FF_WELD_REL_TOL, &merged, &ctx)) FAIL("weld: %s", ctx.err_msg);
    if (merged != 2 || s.nvert != 4) FAIL("weld merged %d (expected 2), %d vertices left (expected 4)", merged, s.nvert);
    if (s.tri[3] != 0 || s.tri[4] != 1 || s.tri[5] != 3) FAIL("weld: triangle 2 is (%d %d %d), expected (0 1 3)", s.tri[3], s.tri[4], s.tri[5]);
    ff_surface_free(&s);
  }
  return 0;
}
