/* Reading back the VTK XML UnstructuredGrid files that ff_vtu_write writes (footfe/io.h), for the
 * post-processing commands (footfe sites, footfe compare). Not a general VTK reader: it takes
 * footfe's own layout, which VTK and ParaView read elsewhere (tests/vtk_check.py): version 1.0,
 * header_type UInt64, little-endian, every DataArray format="binary" compressed with
 * vtkZLibDataCompressor (a base64 header [nblocks][block size][last block size][compressed
 * sizes...] and, encoded apart, the base64 of the concatenated zlib blocks). Anything else -- an
 * appended or ascii array, another compressor or header type, a truncated or corrupt block --
 * is FF_ERR_INPUT naming the file and the array, so a garbled file is a message, not a crash. */
#include "footfe/io.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

void ff_vtu_data_init(ff_vtu_data *v) { memset(v, 0, sizeof(*v)); }

void ff_vtu_data_free(ff_vtu_data *v) {
  if (!v) return;
  for (int k = 0; k < v->narray; k++) {
    free(v->array[k].name);
    free(v->array[k].d);
    free(v->array[k].i);
  }
  free(v->array);
  free(v->path);
  memset(v, 0, sizeof(*v));
}

const ff_vtu_array *ff_vtu_find(const ff_vtu_data *v, ff_vtu_section s, const char *name) {
  for (int k = 0; k < v->narray; k++)
    if (v->array[k].section == s && !strcmp(v->array[k].name, name)) return &v->array[k];
  return NULL;
}

/* ---- small text helpers ------------------------------------------------------------------- */

/* The value of attribute key in the tag text [tag, end): copied into buf (n bytes); 0 if absent
 * or too long. */
static int attr(const char *tag, const char *end, const char *key, char *buf, size_t n) {
  size_t kl = strlen(key);
  for (const char *p = tag + 1; p + kl + 2 < end; p++) {
    if ((p[-1] != ' ' && p[-1] != '\n' && p[-1] != '\t') || strncmp(p, key, kl) || p[kl] != '=' || p[kl + 1] != '"')
      continue;
    const char *q = p + kl + 2, *e = memchr(q, '"', (size_t)(end - q));
    if (!e || (size_t)(e - q) >= n) return 0;
    memcpy(buf, q, (size_t)(e - q));
    buf[e - q] = '\0';
    return 1;
  }
  return 0;
}

/* 1-based line of position p in text (for messages). */
static int line_of(const char *text, const char *p) {
  int l = 1;
  for (const char *s = text; s < p; s++) l += *s == '\n';
  return l;
}

static int b64_value(int c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

/* Decode n base64 characters (n a multiple of 4, '=' padding allowed at the end) into out;
 * the byte count, or -1 on a character that is not base64. */
static long b64_decode(const char *in, size_t n, unsigned char *out) {
  size_t o = 0;
  for (size_t i = 0; i + 3 < n; i += 4) {
    int v[4], pad = 0;
    for (int k = 0; k < 4; k++) {
      if (in[i + k] == '=' && k >= 2) {
        v[k] = 0, pad++;
        continue;
      }
      if (pad) return -1; /* data after padding */
      v[k] = b64_value((unsigned char)in[i + k]);
      if (v[k] < 0) return -1;
    }
    uint32_t w = (uint32_t)v[0] << 18 | (uint32_t)v[1] << 12 | (uint32_t)v[2] << 6 | (uint32_t)v[3];
    out[o++] = (unsigned char)(w >> 16);
    if (pad < 2) out[o++] = (unsigned char)(w >> 8);
    if (pad < 1) out[o++] = (unsigned char)w;
  }
  return (long)o;
}

static uint64_t get_u64(const unsigned char *p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; i--) v = v << 8 | p[i];
  return v;
}

/* ---- one DataArray ------------------------------------------------------------------------ */

typedef struct vtu_type {
  const char *name;
  int bytes;
  int is_int;
  int is_signed;
} vtu_type;

static const vtu_type types[] = {{"Float64", 8, 0, 1}, {"Float32", 4, 0, 1}, {"Int64", 8, 1, 1}, {"Int32", 4, 1, 1},
                                 {"UInt64", 8, 1, 0}, {"UInt32", 4, 1, 0}, {"UInt8", 1, 1, 0}, {"Int8", 1, 1, 1}};

/* Decompress the base64 body [b, e) of array name into *raw (*nraw bytes). */
static int decode_body(const char *path, const char *name, const char *b, const char *e, unsigned char **raw,
                       size_t *nraw, ff_ctx *ctx) {
  int err = FF_OK;
  char *txt = NULL;
  unsigned char *hdr = NULL, *z = NULL;
  size_t n = 0;
  FF_CALLOC(ctx, txt, (size_t)(e - b) + 1);
  for (const char *p = b; p < e; p++)
    if (*p != ' ' && *p != '\n' && *p != '\r' && *p != '\t') txt[n++] = *p;
  unsigned char first[9];
  FF_CHECK(ctx, n >= 12 && b64_decode(txt, 12, first) == 9, FF_ERR_INPUT,
           "%s: array '%s': the compressed header is missing or not base64", path, name);
  uint64_t nblocks = get_u64(first);
  FF_CHECK(ctx, nblocks < ((uint64_t)1 << 32), FF_ERR_INPUT, "%s: array '%s': %llu blocks in the header (garbled)",
           path, name, (unsigned long long)nblocks);
  size_t hlen = 8 * (3 + (size_t)nblocks), hchars = 4 * ((hlen + 2) / 3);
  FF_CHECK(ctx, hchars <= n, FF_ERR_INPUT, "%s: array '%s': header of %llu blocks longer than the array text", path,
           name, (unsigned long long)nblocks);
  FF_CALLOC(ctx, hdr, hchars);
  FF_CHECK(ctx, b64_decode(txt, hchars, hdr) >= (long)hlen, FF_ERR_INPUT, "%s: array '%s': header is not base64",
           path, name);
  uint64_t bsize = get_u64(hdr + 8), last = get_u64(hdr + 16), ztotal = 0;
  FF_CHECK(ctx, bsize > 0 && bsize <= ((uint64_t)1 << 30) && last < bsize, FF_ERR_INPUT,
           "%s: array '%s': block size %llu, last block %llu (garbled header)", path, name, (unsigned long long)bsize,
           (unsigned long long)last);
  for (size_t k = 0; k < nblocks; k++) {
    uint64_t zs = get_u64(hdr + 24 + 8 * k);
    FF_CHECK(ctx, zs <= 2 * bsize + 64, FF_ERR_INPUT, "%s: array '%s': block %zu of %llu compressed bytes (garbled)",
             path, name, k, (unsigned long long)zs);
    ztotal += zs;
  }
  size_t dchars = n - hchars;
  FF_CHECK(ctx, dchars % 4 == 0, FF_ERR_INPUT, "%s: array '%s': truncated base64 data", path, name);
  FF_CALLOC(ctx, z, dchars / 4 * 3 + 1);
  long zn = b64_decode(txt + hchars, dchars, z);
  FF_CHECK(ctx, zn >= 0, FF_ERR_INPUT, "%s: array '%s': data is not base64", path, name);
  FF_CHECK(ctx, (uint64_t)zn == ztotal, FF_ERR_INPUT,
           "%s: array '%s': %ld compressed bytes, the header says %llu (truncated or garbled)", path, name, zn,
           (unsigned long long)ztotal);
  size_t total = nblocks ? (size_t)((nblocks - (last ? 1 : 0)) * bsize + last) : 0;
  /* zlib inflates at most about 1032:1; a header claiming more is garbled (and must not make us
   * allocate what it claims). */
  FF_CHECK(ctx, total <= 1100 * (size_t)ztotal + 64 * nblocks + 64, FF_ERR_INPUT,
           "%s: array '%s': %zu bytes claimed from %llu compressed (garbled header)", path, name, total,
           (unsigned long long)ztotal);
  FF_CALLOC(ctx, *raw, total + 1);
  size_t zo = 0, ro = 0;
  for (size_t k = 0; k < nblocks; k++) {
    uLongf want = (uLongf)((k + 1 == nblocks && last) ? last : bsize), got = want;
    uLong zs = (uLong)get_u64(hdr + 24 + 8 * k);
    int zerr = uncompress(*raw + ro, &got, z + zo, zs);
    FF_CHECK(ctx, zerr == Z_OK && got == want, FF_ERR_INPUT,
             "%s: array '%s': block %zu does not decompress to %lu bytes (zlib %d)", path, name, k,
             (unsigned long)want, zerr);
    zo += zs, ro += want;
  }
  *nraw = total;
cleanup:
  free(txt);
  free(hdr);
  free(z);
  return err;
}

static int read_array(const char *path, const char *text, const char *tag, const char *tag_end, ff_vtu_section sec,
                      ff_vtu_data *v, const char **next, ff_ctx *ctx) {
  int err = FF_OK;
  unsigned char *raw = NULL;
  char name[256], type[32], fmt[32], ncs[32];
  if (!attr(tag, tag_end, "Name", name, sizeof(name))) snprintf(name, sizeof(name), "(no name)");
  FF_CHECK(ctx, attr(tag, tag_end, "type", type, sizeof(type)), FF_ERR_INPUT,
           "%s:%d: DataArray '%s' without a type", path, line_of(text, tag), name);
  FF_CHECK(ctx, attr(tag, tag_end, "format", fmt, sizeof(fmt)) && !strcmp(fmt, "binary"), FF_ERR_INPUT,
           "%s:%d: DataArray '%s': format '%s' (footfe writes and reads format=\"binary\" only)", path,
           line_of(text, tag), name, fmt);
  int ncomp = 1;
  if (attr(tag, tag_end, "NumberOfComponents", ncs, sizeof(ncs))) ncomp = atoi(ncs);
  FF_CHECK(ctx, ncomp >= 1 && ncomp <= 64, FF_ERR_INPUT, "%s:%d: DataArray '%s': %d components", path,
           line_of(text, tag), name, ncomp);
  const char *body = tag_end + 1, *close = strstr(body, "</DataArray>");
  FF_CHECK(ctx, close != NULL, FF_ERR_INPUT, "%s:%d: DataArray '%s' is not closed (truncated file?)", path,
           line_of(text, tag), name);
  *next = close + 12;
  if (!strcmp(type, "String")) goto cleanup; /* units, material names: not needed back */
  const vtu_type *t = NULL;
  for (size_t k = 0; k < sizeof(types) / sizeof(types[0]); k++)
    if (!strcmp(type, types[k].name)) t = &types[k];
  FF_CHECK(ctx, t != NULL, FF_ERR_INPUT, "%s:%d: DataArray '%s': unsupported type '%s'", path, line_of(text, tag), name,
           type);
  size_t nraw = 0;
  FF_TRY(decode_body(path, name, body, close, &raw, &nraw, ctx));
  FF_CHECK(ctx, nraw % ((size_t)t->bytes * ncomp) == 0, FF_ERR_INPUT,
           "%s:%d: DataArray '%s': %zu bytes is not a whole number of %d-component %s tuples", path, line_of(text, tag),
           name, nraw, ncomp, type);
  ff_vtu_array *a = realloc(v->array, sizeof(*a) * (size_t)(v->narray + 1));
  FF_CHECK(ctx, a != NULL, FF_ERR_MEMORY, "out of memory (VTU arrays)");
  v->array = a;
  a = &v->array[v->narray++];
  memset(a, 0, sizeof(*a));
  FF_TRY(ff_strdup(name, &a->name, ctx));
  a->section = sec;
  a->ncomp = ncomp;
  a->is_int = t->is_int;
  size_t count = nraw / (size_t)t->bytes;
  a->ntuple = count / (size_t)ncomp;
  if (t->is_int) FF_CALLOC(ctx, a->i, count);
  else FF_CALLOC(ctx, a->d, count);
  for (size_t k = 0; k < count; k++) {
    const unsigned char *p = raw + k * (size_t)t->bytes;
    uint64_t u = 0;
    for (int b = t->bytes - 1; b >= 0; b--) u = u << 8 | p[b];
    if (!t->is_int) {
      if (t->bytes == 8) memcpy(&a->d[k], &u, 8);
      else {
        uint32_t u32 = (uint32_t)u;
        float f;
        memcpy(&f, &u32, 4);
        a->d[k] = f;
      }
    } else if (t->is_signed && t->bytes < 8) {
      uint64_t sign = (uint64_t)1 << (8 * t->bytes - 1);
      a->i[k] = (int64_t)((u ^ sign) - sign);
    } else {
      a->i[k] = (int64_t)u;
    }
  }
cleanup:
  free(raw);
  return err;
}

/* ---- the file ---------------------------------------------------------------------------- */

static int read_text(const char *path, char **text, ff_ctx *ctx) {
  int err = FF_OK;
  FILE *fp = fopen(path, "rb");
  FF_CHECK(ctx, fp != NULL, FF_ERR_IO, "%s: cannot open", path);
  FF_CHECK(ctx, fseek(fp, 0, SEEK_END) == 0, FF_ERR_IO, "%s: cannot seek", path);
  long n = ftell(fp);
  FF_CHECK(ctx, n >= 0 && fseek(fp, 0, SEEK_SET) == 0, FF_ERR_IO, "%s: cannot read its size", path);
  FF_CALLOC(ctx, *text, (size_t)n + 1);
  FF_CHECK(ctx, fread(*text, 1, (size_t)n, fp) == (size_t)n, FF_ERR_IO, "%s: read failed", path);
  FF_CHECK(ctx, strlen(*text) == (size_t)n, FF_ERR_INPUT, "%s: holds a NUL byte (not a VTU text file)", path);
cleanup:
  if (fp) fclose(fp);
  return err;
}

/* The VTKFile tag: the attributes ff_vtu_write sets. */
static int check_header(const char *path, const char *tag, const char *end, ff_ctx *ctx) {
  int err = FF_OK;
  char b[64];
  FF_CHECK(ctx, attr(tag, end, "type", b, sizeof(b)) && !strcmp(b, "UnstructuredGrid"), FF_ERR_INPUT,
           "%s: not a VTK UnstructuredGrid file", path);
  FF_CHECK(ctx, attr(tag, end, "byte_order", b, sizeof(b)) && !strcmp(b, "LittleEndian"), FF_ERR_INPUT,
           "%s: byte order is not LittleEndian (not written by footfe)", path);
  FF_CHECK(ctx, attr(tag, end, "header_type", b, sizeof(b)) && !strcmp(b, "UInt64"), FF_ERR_INPUT,
           "%s: header_type is not UInt64 (not written by footfe)", path);
  FF_CHECK(ctx, attr(tag, end, "compressor", b, sizeof(b)) && !strcmp(b, "vtkZLibDataCompressor"), FF_ERR_INPUT,
           "%s: compressor is not vtkZLibDataCompressor (not written by footfe)", path);
cleanup:
  return err;
}

int ff_vtu_read(const char *path, ff_vtu_data *v, ff_ctx *ctx) {
  int err = FF_OK;
  char *text = NULL;
  ff_vtu_data_init(v);
  FF_TRY(ff_strdup(path, &v->path, ctx));
  FF_TRY(read_text(path, &text, ctx));
  const char *w = strstr(text, "<!-- Written by footfe ");
  if (w) snprintf(v->version, sizeof(v->version), "%.*s", (int)strcspn(w + 23, " \n"), w + 23);
  if (v->version[0] && v->version[strlen(v->version) - 1] == '.') v->version[strlen(v->version) - 1] = '\0';
  int have_file = 0, have_piece = 0, depth_sec = -1;
  const char *p = text;
  while ((p = strchr(p, '<')) != NULL) {
    if (!strncmp(p, "<!--", 4)) {
      const char *e = strstr(p, "-->");
      FF_CHECK(ctx, e != NULL, FF_ERR_INPUT, "%s:%d: unclosed comment", path, line_of(text, p));
      p = e + 3;
      continue;
    }
    const char *end = strchr(p, '>');
    FF_CHECK(ctx, end != NULL, FF_ERR_INPUT, "%s:%d: unclosed tag (truncated file?)", path, line_of(text, p));
    if (p[1] == '?' || p[1] == '/') {
      if (!strncmp(p, "</PointData", 11) || !strncmp(p, "</CellData", 10) || !strncmp(p, "</Points", 8) ||
          !strncmp(p, "</Cells", 7) || !strncmp(p, "</FieldData", 11))
        depth_sec = -1;
      if (!strncmp(p, "</VTKFile", 9)) have_file = 2;
      p = end + 1;
      continue;
    }
    if (!strncmp(p, "<VTKFile", 8)) {
      FF_TRY(check_header(path, p, end, ctx));
      have_file = 1;
    } else if (!strncmp(p, "<Piece", 6)) {
      char a[32], b[32];
      FF_CHECK(ctx, !have_piece, FF_ERR_INPUT, "%s:%d: more than one Piece (footfe writes one)", path,
               line_of(text, p));
      FF_CHECK(ctx, attr(p, end, "NumberOfPoints", a, sizeof(a)) && attr(p, end, "NumberOfCells", b, sizeof(b)),
               FF_ERR_INPUT, "%s:%d: Piece without NumberOfPoints and NumberOfCells", path, line_of(text, p));
      char *ea, *eb;
      long long np = strtoll(a, &ea, 10), nc = strtoll(b, &eb, 10);
      FF_CHECK(ctx, *ea == '\0' && *eb == '\0' && np >= 0 && nc >= 0 && np < (1LL << 31) && nc < (1LL << 31),
               FF_ERR_INPUT, "%s:%d: Piece with %s points and %s cells", path, line_of(text, p), a, b);
      v->npoint = (size_t)np, v->ncell = (size_t)nc;
      have_piece = 1;
    } else if (!strncmp(p, "<FieldData", 10)) depth_sec = FF_VTU_FIELD;
    else if (!strncmp(p, "<PointData", 10)) depth_sec = FF_VTU_POINT_DATA;
    else if (!strncmp(p, "<CellData", 9)) depth_sec = FF_VTU_CELL_DATA;
    else if (!strncmp(p, "<Points", 7)) depth_sec = FF_VTU_POINTS;
    else if (!strncmp(p, "<Cells", 6)) depth_sec = FF_VTU_CELLS;
    else if (!strncmp(p, "<DataArray", 10)) {
      FF_CHECK(ctx, have_file && depth_sec >= 0, FF_ERR_INPUT, "%s:%d: DataArray outside a data section", path,
               line_of(text, p));
      FF_TRY(read_array(path, text, p, end, (ff_vtu_section)depth_sec, v, &p, ctx));
      continue;
    }
    p = end + 1;
  }
  FF_CHECK(ctx, have_file == 2 && have_piece, FF_ERR_INPUT,
           "%s: not a complete VTK UnstructuredGrid file (no %s; truncated?)", path,
           !have_file ? "VTKFile element" : !have_piece ? "Piece" : "closing </VTKFile>");
  /* Every point or cell array has one tuple per point or cell. */
  for (int k = 0; k < v->narray; k++) {
    const ff_vtu_array *a = &v->array[k];
    size_t want = a->section == FF_VTU_POINT_DATA || a->section == FF_VTU_POINTS ? v->npoint
                  : a->section == FF_VTU_CELL_DATA                               ? v->ncell
                                                                                 : a->ntuple;
    if (a->section == FF_VTU_CELLS) want = strcmp(a->name, "connectivity") ? v->ncell : a->ntuple;
    FF_CHECK(ctx, a->ntuple == want, FF_ERR_INPUT, "%s: array '%s' has %zu tuples, expected %zu", path, a->name,
             a->ntuple, want);
  }
cleanup:
  free(text);
  if (err) {
    char keep[32];
    memcpy(keep, v->version, sizeof(keep));
    ff_vtu_data_free(v);
    memcpy(v->version, keep, sizeof(keep));
  }
  return err;
}
