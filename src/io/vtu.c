/* VTK XML UnstructuredGrid writer (see footfe/io.h and docs/output.md).
 *
 * Layout follows the VTK XML file-format documentation (docs.vtk.org, "XML File Formats"):
 * version 1.0, header_type UInt64, every DataArray format="binary" (inline base64) compressed
 * with vtkZLibDataCompressor. A compressed array is the base64 text of the header
 *   [nblocks][block size][size of the last, partial block (0 if full)][compressed size of each block]
 * (UInt64 each), followed by the base64 text of the concatenated zlib blocks; header and data are
 * encoded separately, each padded on its own, as VTK's own writer does. All binary values are
 * written little-endian whatever the host, so the output is the same bytes on any machine for
 * the same input (no time stamps, fixed zlib level and block size). */
#include "footfe/io.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

enum { VTK_LINE = 3, VTK_HEXAHEDRON = 12 };
/* 32 KiB blocks as VTK's writer uses. zlib level 1: binary doubles barely compress at any level
 * (level 6 saved 0.4 % on a 216k-hex result and took ~1.5x the time); zeros and integer arrays,
 * which do compress, compress nearly as well at level 1. */
enum { VTU_BLOCK = 32768, VTU_ZLEVEL = 1 };

/* Scratch buffers for one writer call, reused across arrays. */
typedef struct vtu_writer {
  FILE *fp;
  unsigned char *raw; /* little-endian bytes of the array being written */
  size_t raw_cap;
  unsigned char *z;   /* compressed blocks, concatenated */
  size_t z_cap;
  uint64_t *zsize;    /* compressed size of each block */
  size_t zsize_cap;
  char *b64;          /* base64 text */
  size_t b64_cap;
  size_t field_tuples; /* > 0 while writing field data */
  ff_ctx *ctx;
  const char *path;
} vtu_writer;

static int grow(vtu_writer *w, void **buf, size_t *cap, size_t need, size_t elsize) {
  if (need <= *cap) return FF_OK;
  size_t n = *cap ? *cap : 1024;
  while (n < need) n *= 2;
  void *p = realloc(*buf, n * elsize);
  if (!p) return ff_error(w->ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (%zu bytes)", n * elsize);
  *buf = p;
  *cap = n;
  return FF_OK;
}

static void put_u64(unsigned char *p, uint64_t v) {
  for (int i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static void put_u32(unsigned char *p, uint32_t v) {
  for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static void put_f64(unsigned char *p, double d) {
  uint64_t v;
  memcpy(&v, &d, 8); /* IEEE 754 binary64 assumed, as VTK does */
  put_u64(p, v);
}

static size_t b64_encode(const unsigned char *in, size_t n, char *out) {
  static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  size_t o = 0, i = 0;
  for (; i + 2 < n; i += 3) {
    uint32_t v = (uint32_t)in[i] << 16 | (uint32_t)in[i + 1] << 8 | in[i + 2];
    out[o++] = tab[v >> 18 & 63];
    out[o++] = tab[v >> 12 & 63];
    out[o++] = tab[v >> 6 & 63];
    out[o++] = tab[v & 63];
  }
  if (i < n) {
    uint32_t v = (uint32_t)in[i] << 16 | (i + 1 < n ? (uint32_t)in[i + 1] << 8 : 0);
    out[o++] = tab[v >> 18 & 63];
    out[o++] = tab[v >> 12 & 63];
    out[o++] = i + 1 < n ? tab[v >> 6 & 63] : '=';
    out[o++] = '=';
  }
  return o;
}

static int write_b64(vtu_writer *w, const unsigned char *data, size_t n) {
  int err = FF_OK;
  FF_TRY(grow(w, (void **)&w->b64, &w->b64_cap, 4 * (n / 3 + 1), 1));
  size_t len = b64_encode(data, n, w->b64);
  if (fwrite(w->b64, 1, len, w->fp) != len)
    FF_RAISE(w->ctx, FF_ERR_IO, "%s: write failed", w->path);
cleanup:
  return err;
}

/* Write XML text with the five XML special characters escaped (names come from the user). */
static void put_escaped(FILE *fp, const char *s) {
  for (; *s; s++) {
    switch (*s) {
    case '&': fputs("&amp;", fp); break;
    case '<': fputs("&lt;", fp); break;
    case '>': fputs("&gt;", fp); break;
    case '"': fputs("&quot;", fp); break;
    case '\'': fputs("&apos;", fp); break;
    default: fputc(*s, fp);
    }
  }
}

/* Write the body of a binary DataArray: the compressed, base64-encoded bytes w->raw[0..n). */
static int write_body(vtu_writer *w, const char *name, size_t n) {
  int err = FF_OK;
  unsigned char *hdr = NULL;
  size_t nblocks = (n + VTU_BLOCK - 1) / VTU_BLOCK;
  size_t last = n % VTU_BLOCK;
  FF_TRY(grow(w, (void **)&w->zsize, &w->zsize_cap, nblocks + 1, sizeof(uint64_t)));
  /* Blocks are compressed in parallel, each into its own slot, then packed in order: the bytes
   * are the same whatever the number of threads. */
  const size_t slot = compressBound(VTU_BLOCK);
  FF_TRY(grow(w, (void **)&w->z, &w->z_cap, nblocks * slot, 1));
  int zfail = Z_OK;
#pragma omp parallel for schedule(dynamic, 1) if (nblocks > 1)
  for (size_t b = 0; b < nblocks; b++) {
    size_t len = (b + 1 < nblocks || last == 0) ? VTU_BLOCK : last;
    uLongf zlen = (uLongf)slot;
    int zerr = compress2(w->z + b * slot, &zlen, w->raw + b * (size_t)VTU_BLOCK, (uLong)len, VTU_ZLEVEL);
    w->zsize[b] = zlen;
    if (zerr != Z_OK) {
#pragma omp atomic write
      zfail = zerr;
    }
  }
  FF_CHECK(w->ctx, zfail == Z_OK, FF_ERR_INTERNAL, "%s: zlib compress2 failed (%d) on array %s", w->path, zfail,
           name);
  size_t ztotal = 0;
  for (size_t b = 0; b < nblocks; b++) {
    memmove(w->z + ztotal, w->z + b * slot, w->zsize[b]);
    ztotal += w->zsize[b];
  }
  size_t hlen = 8 * (3 + nblocks);
  FF_CALLOC(w->ctx, hdr, hlen);
  put_u64(hdr, nblocks);
  put_u64(hdr + 8, VTU_BLOCK);
  put_u64(hdr + 16, last);
  for (size_t b = 0; b < nblocks; b++) put_u64(hdr + 24 + 8 * b, w->zsize[b]);
  FF_TRY(write_b64(w, hdr, hlen));
  FF_TRY(write_b64(w, w->z, ztotal));
  fputs("\n        </DataArray>\n", w->fp);
cleanup:
  free(hdr);
  return err;
}

/* One DataArray of ncomp components holding w->raw[0..n). comp_names (may be NULL) label the
 * components (ComponentName0.., shown by ParaView). Field data (not tied to points or cells)
 * must state its tuple count: w->field_tuples > 0 adds NumberOfTuples. */
static int write_array(vtu_writer *w, const char *type, const char *name, int ncomp,
                       const char *const *comp_names, size_t n) {
  FILE *fp = w->fp;
  fprintf(fp, "        <DataArray type=\"%s\" Name=\"", type);
  put_escaped(fp, name);
  fprintf(fp, "\" NumberOfComponents=\"%d\"", ncomp);
  if (w->field_tuples > 0) fprintf(fp, " NumberOfTuples=\"%zu\"", w->field_tuples);
  for (int c = 0; comp_names && c < ncomp; c++) fprintf(fp, " ComponentName%d=\"%s\"", c, comp_names[c]);
  fputs(" format=\"binary\">\n          ", fp);
  return write_body(w, name, n);
}

/* Pack ntuple*ncomp values into w->raw as little-endian Float64 or integers; f gives the value of
 * (tuple, comp). The callbacks keep one packing loop for every array kind. */
typedef double (*get_d)(const void *data, size_t t, int c);
typedef int64_t (*get_i)(const void *data, size_t t, int c);

static int pack_f64(vtu_writer *w, size_t ntuple, int ncomp, get_d f, const void *data, size_t *n) {
  int err = FF_OK;
  *n = ntuple * (size_t)ncomp * 8;
  FF_TRY(grow(w, (void **)&w->raw, &w->raw_cap, *n + 1, 1));
  for (size_t t = 0; t < ntuple; t++)
    for (int c = 0; c < ncomp; c++) put_f64(w->raw + 8 * (t * ncomp + c), f(data, t, c));
cleanup:
  return err;
}
static int pack_int(vtu_writer *w, size_t ntuple, int ncomp, get_i f, const void *data, int bytes,
                    size_t *n) {
  int err = FF_OK;
  *n = ntuple * (size_t)ncomp * bytes;
  FF_TRY(grow(w, (void **)&w->raw, &w->raw_cap, *n + 1, 1));
  for (size_t t = 0; t < ntuple; t++)
    for (int c = 0; c < ncomp; c++) {
      unsigned char *p = w->raw + bytes * (t * ncomp + c);
      int64_t v = f(data, t, c);
      if (bytes == 8) put_u64(p, (uint64_t)v);
      else if (bytes == 4) put_u32(p, (uint32_t)(int32_t)v);
      else p[0] = (unsigned char)v;
    }
cleanup:
  return err;
}

/* Value sources. */
typedef struct vtu_src {
  const ff_model *m;
  const ff_result *r;
  const ff_field *field;
} vtu_src;

static double src_points(const void *d, size_t t, int c) { return ((const vtu_src *)d)->m->x[3 * t + c]; }
static int64_t src_conn(const void *d, size_t t, int c) {
  const ff_model *m = ((const vtu_src *)d)->m;
  /* Connectivity is one flat list: 8 per hex, then 2 per rod. */
  size_t nh = 8 * (size_t)m->nhex;
  return t < nh ? m->hex[t] : m->rod[t - nh];
}
static int64_t src_offset(const void *d, size_t t, int c) {
  const ff_model *m = ((const vtu_src *)d)->m;
  return t < (size_t)m->nhex ? 8 * (int64_t)(t + 1) : 8 * (int64_t)m->nhex + 2 * (int64_t)(t + 1 - m->nhex);
}
static int64_t src_type(const void *d, size_t t, int c) {
  return t < (size_t)((const vtu_src *)d)->m->nhex ? VTK_HEXAHEDRON : VTK_LINE;
}
static int64_t src_material(const void *d, size_t t, int c) {
  const ff_model *m = ((const vtu_src *)d)->m;
  if (t < (size_t)m->nhex) return m->hex_mat ? m->hex_mat[t] : -1;
  return m->rod_mat ? m->rod_mat[t - m->nhex] : -1;
}
static double src_u(const void *d, size_t t, int c) { return ((const vtu_src *)d)->r->u[3 * t + c]; }
static double src_rf(const void *d, size_t t, int c) { return ((const vtu_src *)d)->r->rf[3 * t + c]; }
/* Hex-only quantities are 0 on rods and rod-only ones 0 on hexes (documented in docs/output.md). */
static double src_stress(const void *d, size_t t, int c) {
  const vtu_src *s = d;
  return t < (size_t)s->m->nhex ? s->r->hex_stress[6 * t + c] : 0.0;
}
static double src_vm(const void *d, size_t t, int c) {
  const vtu_src *s = d;
  return t < (size_t)s->m->nhex ? s->r->hex_vm[t] : 0.0;
}
static double src_principal(const void *d, size_t t, int c) {
  const vtu_src *s = d;
  return t < (size_t)s->m->nhex ? s->r->hex_principal[3 * t + c] : 0.0;
}
static double src_strain(const void *d, size_t t, int c) {
  const vtu_src *s = d;
  return t < (size_t)s->m->nhex ? s->r->hex_strain[t] : 0.0;
}
static double src_axial(const void *d, size_t t, int c) {
  const vtu_src *s = d;
  return t < (size_t)s->m->nhex ? 0.0 : s->r->rod_force[t - s->m->nhex];
}
static int64_t src_rod_flags(const void *d, size_t t, int c) {
  const vtu_src *s = d;
  return t < (size_t)s->m->nhex || !s->r->rod_flags ? 0 : (int64_t)s->r->rod_flags[t - s->m->nhex];
}
static double src_field_d(const void *d, size_t t, int c) {
  const ff_field *f = ((const vtu_src *)d)->field;
  return ((const double *)f->data)[t * f->ncomp + c];
}
static int64_t src_field_i(const void *d, size_t t, int c) {
  const ff_field *f = ((const vtu_src *)d)->field;
  return ((const int32_t *)f->data)[t * f->ncomp + c];
}
static double src_time(const void *d, size_t t, int c) { return ((const vtu_src *)d)->r->time; }

static int write_f64(vtu_writer *w, const char *name, size_t ntuple, int ncomp, const char *const *cn,
                     get_d f, const vtu_src *src) {
  int err = FF_OK;
  size_t n;
  FF_TRY(pack_f64(w, ntuple, ncomp, f, src, &n));
  FF_TRY(write_array(w, "Float64", name, ncomp, cn, n));
cleanup:
  return err;
}
static int write_int(vtu_writer *w, const char *type, int bytes, const char *name, size_t ntuple,
                     int ncomp, get_i f, const vtu_src *src) {
  int err = FF_OK;
  size_t n;
  FF_TRY(pack_int(w, ntuple, ncomp, f, src, bytes, &n));
  FF_TRY(write_array(w, type, name, ncomp, NULL, n));
cleanup:
  return err;
}

/* A String array, one tuple per string: VTK stores each string followed by a NUL byte. */
static int write_strings(vtu_writer *w, const char *name, int nstr, const char *const *str) {
  int err = FF_OK;
  size_t n = 0;
  for (int i = 0; i < nstr; i++) n += strlen(str[i] ? str[i] : "") + 1;
  FF_TRY(grow(w, (void **)&w->raw, &w->raw_cap, n + 1, 1));
  size_t o = 0;
  for (int i = 0; i < nstr; i++) {
    const char *si = str[i] ? str[i] : "";
    size_t l = strlen(si);
    memcpy(w->raw + o, si, l + 1);
    o += l + 1;
  }
  fprintf(w->fp, "        <DataArray type=\"String\" Name=\"%s\" NumberOfTuples=\"%d\" format=\"binary\">\n          ",
          name, nstr);
  FF_TRY(write_body(w, name, n));
cleanup:
  return err;
}

static const char *const stress_names[6] = {"s11", "s22", "s33", "s12", "s23", "s13"};
static const char *const xyz_names[3] = {"x", "y", "z"};
static const char *const principal_names[3] = {"s1", "s2", "s3"};

static int check_inputs(const char *path, const ff_model *m, const ff_result *r, const ff_field *extra,
                        int nextra, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, m != NULL && m->nnode >= 0 && m->nhex >= 0 && m->nrod >= 0, FF_ERR_INTERNAL,
           "%s: ff_vtu_write: no model", path);
  FF_CHECK(ctx, m->nnode == 0 || m->x, FF_ERR_INTERNAL, "%s: model has no coordinates", path);
  FF_CHECK(ctx, m->nhex == 0 || m->hex, FF_ERR_INTERNAL, "%s: model has no hex connectivity", path);
  FF_CHECK(ctx, m->nrod == 0 || m->rod, FF_ERR_INTERNAL, "%s: model has no rod connectivity", path);
  for (size_t i = 0; i < 8 * (size_t)m->nhex; i++)
    FF_CHECK(ctx, m->hex[i] >= 0 && m->hex[i] < m->nnode, FF_ERR_INTERNAL,
             "%s: hex %zu refers to node index %d of %d", path, i / 8, m->hex[i], m->nnode);
  for (size_t i = 0; i < 2 * (size_t)m->nrod; i++)
    FF_CHECK(ctx, m->rod[i] >= 0 && m->rod[i] < m->nnode, FF_ERR_INTERNAL,
             "%s: rod %zu refers to node index %d of %d", path, i / 2, m->rod[i], m->nnode);
  if (r) {
    FF_CHECK(ctx, r->nnode == m->nnode && r->nhex == m->nhex && r->nrod == m->nrod, FF_ERR_INTERNAL,
             "%s: result (%d nodes, %d hexes, %d rods) does not match the model (%d, %d, %d)", path,
             r->nnode, r->nhex, r->nrod, m->nnode, m->nhex, m->nrod);
    FF_CHECK(ctx, (m->nnode == 0 || (r->u && r->rf)) &&
                      (m->nhex == 0 || (r->hex_stress && r->hex_vm && r->hex_principal && r->hex_strain)) &&
                      (m->nrod == 0 || r->rod_force),
             FF_ERR_INTERNAL, "%s: result arrays not allocated", path);
  }
  FF_CHECK(ctx, nextra == 0 || extra, FF_ERR_INTERNAL, "%s: %d extra fields but no array", path, nextra);
  for (int i = 0; i < nextra; i++) {
    const ff_field *f = &extra[i];
    FF_CHECK(ctx, f->name && f->name[0], FF_ERR_INPUT, "%s: extra field %d has no name", path, i);
    FF_CHECK(ctx, f->ncomp >= 1, FF_ERR_INPUT, "%s: extra field %s: %d components (expected >= 1)",
             path, f->name, f->ncomp);
    size_t nt = f->on_cells ? (size_t)m->nhex + m->nrod : (size_t)m->nnode;
    FF_CHECK(ctx, f->data || nt == 0, FF_ERR_INPUT, "%s: extra field %s has no data", path, f->name);
  }
cleanup:
  return err;
}

int ff_vtu_write(const char *path, const ff_model *m, const ff_result *r, const ff_field *extra,
                 int nextra, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile of;
  memset(&of, 0, sizeof(of));
  vtu_writer w;
  memset(&w, 0, sizeof(w));
  w.ctx = ctx;
  w.path = path;
  char **matnames = NULL;
  FF_TRY(check_inputs(path, m, r, extra, nextra, ctx));
  FF_TRY(ff_outfile_open(&of, path, ctx));
  w.fp = of.fp;
  FILE *fp = w.fp;
  size_t nn = (size_t)m->nnode, nc = (size_t)m->nhex + m->nrod;
  vtu_src src = {m, r, NULL};

  fputs("<?xml version=\"1.0\"?>\n", fp);
  fputs("<!-- Written by footfe " FF_VERSION ". Units: mm, N, MPa, s (x heel->toes, y medial, z up).\n"
        "     Cells: hexes first (VTK_HEXAHEDRON = 12, Abaqus C3D8 node order, which is VTK's), then\n"
        "     rods (VTK_LINE = 3); element and node order as in the model. Points: reference\n"
        "     coordinates. cauchy_stress: element-average Cauchy stress, components s11 s22 s33 s12 s23\n"
        "     s13 (= VTK symmetric tensor order XX YY ZZ XY YZ XZ). Hex-only fields are 0 on rods,\n"
        "     axial_force and rod_flags are 0 on hexes. material: index into material_names, -1 if none.\n"
        "     See docs/output.md. -->\n", fp);
  fputs("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n", fp);
  fputs("  <UnstructuredGrid>\n    <FieldData>\n", fp);
  {
    const char *units = "units: mm, N, MPa, s";
    FF_TRY(write_strings(&w, "units", 1, &units));
  }
  if (m->nmat > 0) {
    FF_CALLOC(ctx, matnames, m->nmat);
    for (int i = 0; i < m->nmat; i++) matnames[i] = m->mat[i].name;
    FF_TRY(write_strings(&w, "material_names", m->nmat, (const char *const *)matnames));
  }
  if (r) {
    /* TimeValue is the field-data name ParaView uses for a data set's time. */
    w.field_tuples = 1;
    FF_TRY(write_f64(&w, "TimeValue", 1, 1, NULL, src_time, &src));
    w.field_tuples = 0;
  }
  fputs("    </FieldData>\n", fp);
  fprintf(fp, "    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", nn, nc);

  fputs("      <PointData", fp);
  if (r) fputs(" Vectors=\"displacement\"", fp);
  fputs(">\n", fp);
  if (r) {
    FF_TRY(write_f64(&w, "displacement", nn, 3, xyz_names, src_u, &src));
    FF_TRY(write_f64(&w, "reaction_force", nn, 3, xyz_names, src_rf, &src));
  }
  for (int i = 0; i < nextra; i++) {
    if (extra[i].on_cells) continue;
    src.field = &extra[i];
    if (extra[i].is_int) FF_TRY(write_int(&w, "Int32", 4, extra[i].name, nn, extra[i].ncomp, src_field_i, &src));
    else FF_TRY(write_f64(&w, extra[i].name, nn, extra[i].ncomp, NULL, src_field_d, &src));
  }
  fputs("      </PointData>\n", fp);

  fputs("      <CellData", fp);
  if (r) fputs(" Scalars=\"von_mises\"", fp);
  fputs(">\n", fp);
  if (r) {
    FF_TRY(write_f64(&w, "cauchy_stress", nc, 6, stress_names, src_stress, &src));
    FF_TRY(write_f64(&w, "von_mises", nc, 1, NULL, src_vm, &src));
    FF_TRY(write_f64(&w, "principal_stress", nc, 3, principal_names, src_principal, &src));
    FF_TRY(write_f64(&w, "max_principal_strain", nc, 1, NULL, src_strain, &src));
  }
  FF_TRY(write_int(&w, "Int32", 4, "material", nc, 1, src_material, &src));
  if (r) {
    FF_TRY(write_f64(&w, "axial_force", nc, 1, NULL, src_axial, &src));
    FF_TRY(write_int(&w, "Int32", 4, "rod_flags", nc, 1, src_rod_flags, &src));
  }
  for (int i = 0; i < nextra; i++) {
    if (!extra[i].on_cells) continue;
    src.field = &extra[i];
    if (extra[i].is_int) FF_TRY(write_int(&w, "Int32", 4, extra[i].name, nc, extra[i].ncomp, src_field_i, &src));
    else FF_TRY(write_f64(&w, extra[i].name, nc, extra[i].ncomp, NULL, src_field_d, &src));
  }
  fputs("      </CellData>\n", fp);

  fputs("      <Points>\n", fp);
  FF_TRY(write_f64(&w, "Points", nn, 3, NULL, src_points, &src));
  fputs("      </Points>\n      <Cells>\n", fp);
  FF_TRY(write_int(&w, "Int64", 8, "connectivity", 8 * (size_t)m->nhex + 2 * (size_t)m->nrod, 1, src_conn, &src));
  FF_TRY(write_int(&w, "Int64", 8, "offsets", nc, 1, src_offset, &src));
  FF_TRY(write_int(&w, "UInt8", 1, "types", nc, 1, src_type, &src));
  fputs("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n", fp);
  w.fp = NULL;
  FF_TRY(ff_outfile_commit(&of, ctx));
cleanup:
  if (err) ff_outfile_abort(&of);
  free(matnames);
  free(w.raw);
  free(w.z);
  free(w.zsize);
  free(w.b64);
  return err;
}
