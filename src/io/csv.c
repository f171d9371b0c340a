/* CSV result tables (see footfe/io.h and docs/output.md): nodes.csv, elements.csv and one file
 * per *NODE PRINT / *EL PRINT request. Numbers are written in the shortest of %.15g / %.17g that
 * reads back to the same double (so the tables are exact yet mostly readable); fields that do
 * not apply (stress of a rod, axial force of a hex, any result without a result) are empty.
 * Text fields are quoted as RFC 4180 says when they hold a comma, quote or line break.
 * Numbers use the C locale's decimal point, which the library never changes. */
#include "footfe/io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void put_num(FILE *fp, double v) {
  char buf[40];
  snprintf(buf, sizeof(buf), "%.15g", v);
  if (strtod(buf, NULL) != v) snprintf(buf, sizeof(buf), "%.17g", v);
  fputs(buf, fp);
}

void ff_csv_put_text(FILE *fp, const char *s) {
  if (!s) return;
  if (!strpbrk(s, ",\"\r\n")) {
    fputs(s, fp);
    return;
  }
  fputc('"', fp);
  for (; *s; s++) {
    if (*s == '"') fputc('"', fp);
    fputc(*s, fp);
  }
  fputc('"', fp);
}

/* ",v1,v2,..." or ",,,..." when v is NULL. */
static void put_nums(FILE *fp, const double *v, int n) {
  for (int i = 0; i < n; i++) {
    fputc(',', fp);
    if (v) put_num(fp, v[i]);
  }
}

static const char *material_name(const ff_model *m, const int *mat, int e) {
  int k = mat ? mat[e] : -1;
  return (k >= 0 && k < m->nmat) ? m->mat[k].name : "";
}

static int check_result(const char *path, const ff_model *m, const ff_result *r, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, m != NULL, FF_ERR_INTERNAL, "%s: no model", path);
  if (r)
    FF_CHECK(ctx, r->nnode == m->nnode && r->nhex == m->nhex && r->nrod == m->nrod, FF_ERR_INTERNAL,
             "%s: result (%d nodes, %d hexes, %d rods) does not match the model (%d, %d, %d)", path,
             r->nnode, r->nhex, r->nrod, m->nnode, m->nhex, m->nrod);
cleanup:
  return err;
}

/* A table written atomically: the header line, then rows 0..nrows-1 as row() writes them.
 * Rows are formatted in parallel, a block of rows at a time into memory, and written in order,
 * so the file is the same whatever the number of threads (formatting the numbers is most of
 * the cost of the table: 9 ms of the 11 ms the two tables of the 1k cantilever of ffbench took
 * on one thread). */
enum { CSV_BLOCK = 2048 };

static int write_table(const char *path, const ff_model *m, const ff_result *r, const char *header, int nrows,
                       void (*row)(FILE *fp, const ff_model *m, const ff_result *r, int i), ff_ctx *ctx) {
  int err = FF_OK, nblk = (nrows + CSV_BLOCK - 1) / CSV_BLOCK, failed = 0;
  char **text = NULL;
  size_t *len = NULL;
  ff_outfile of;
  memset(&of, 0, sizeof(of));
  FF_TRY(check_result(path, m, r, ctx));
  FF_CALLOC(ctx, text, nblk);
  FF_CALLOC(ctx, len, nblk);
#pragma omp parallel for schedule(dynamic, 1) if (nblk > 1)
  for (int b = 0; b < nblk; b++) {
    FILE *mf = open_memstream(&text[b], &len[b]);
    if (!mf) {
#pragma omp atomic write
      failed = 1;
      continue;
    }
    const int hi = (b + 1) * CSV_BLOCK < nrows ? (b + 1) * CSV_BLOCK : nrows;
    for (int i = b * CSV_BLOCK; i < hi; i++) row(mf, m, r, i);
    if (fclose(mf) != 0) {
#pragma omp atomic write
      failed = 1;
    }
  }
  FF_CHECK(ctx, !failed, FF_ERR_MEMORY, "%s: out of memory formatting the table", path);
  FF_TRY(ff_outfile_open(&of, path, ctx));
  fputs(header, of.fp);
  for (int b = 0; b < nblk; b++) fwrite(text[b], 1, len[b], of.fp);
  FF_TRY(ff_outfile_commit(&of, ctx));
cleanup:
  if (err) ff_outfile_abort(&of);
  for (int b = 0; text && b < nblk; b++) free(text[b]);
  free(text);
  free(len);
  return err;
}

static void node_row(FILE *fp, const ff_model *m, const ff_result *r, int n) {
  fprintf(fp, "%d", m->node_id ? m->node_id[n] : n + 1);
  put_nums(fp, m->x + 3 * n, 3);
  put_nums(fp, r ? r->u + 3 * n : NULL, 3);
  put_nums(fp, r ? r->rf + 3 * n : NULL, 3);
  fputc('\n', fp);
}

/* Row e: hexes first, then rods. */
static void element_row(FILE *fp, const ff_model *m, const ff_result *r, int e) {
  if (e < m->nhex) {
    fprintf(fp, "%d,C3D8,", m->hex_id ? m->hex_id[e] : e + 1);
    ff_csv_put_text(fp, material_name(m, m->hex_mat, e));
    put_nums(fp, r ? r->hex_vm + e : NULL, 1);
    put_nums(fp, r ? r->hex_stress + 6 * e : NULL, 6);
    fputs(",\n", fp);
  } else {
    e -= m->nhex;
    fprintf(fp, "%d,T3D2,", m->rod_id ? m->rod_id[e] : m->nhex + e + 1);
    ff_csv_put_text(fp, material_name(m, m->rod_mat, e));
    fputs(",,,,,,,", fp);
    put_nums(fp, r ? r->rod_force + e : NULL, 1);
    fputc('\n', fp);
  }
}

int ff_csv_write_nodes(const char *path, const ff_model *m, const ff_result *r, ff_ctx *ctx) {
  return write_table(path, m, r, "id,x,y,z,ux,uy,uz,rfx,rfy,rfz\n", m ? m->nnode : 0, node_row, ctx);
}

int ff_csv_write_elements(const char *path, const ff_model *m, const ff_result *r, ff_ctx *ctx) {
  return write_table(path, m, r, "id,type,material,von_mises,s11,s22,s33,s12,s23,s13,axial_force\n",
                     m ? m->nhex + m->nrod : 0, element_row, ctx);
}

/* The file name of request q of step s: node_print_<SET>.csv or el_print_<SET>.csv, SET being the
 * set's name ("ALL" for all nodes or elements) with characters other than letters, digits, '-',
 * '_' and '.' replaced by '_'. A second request on the same set in the step gets "_<q+1>"
 * appended (q the 0-based request index) so that no request overwrites another. In a model of
 * several steps the name starts with "step<k>_" (k = 1, 2, ...), one file per step. */
static void request_name(const ff_model *m, const ff_step *st, int q, char *out, size_t size) {
  const ff_output_request *rq = &st->req[q];
  const char *set = rq->set < 0 ? "ALL" : (rq->elements ? m->elset[rq->set].name : m->nset[rq->set].name);
  int dup = 0;
  for (int k = 0; k < q; k++)
    if (st->req[k].elements == rq->elements && st->req[k].set == rq->set) dup = 1;
  int len = 0;
  if (m->nstep > 1) len = snprintf(out, size, "step%d_", (int)(st - m->step) + 1);
  len += snprintf(out + len, size - (size_t)len, "%s_", rq->elements ? "el_print" : "node_print");
  for (const char *c = set; *c && (size_t)len + 1 < size; c++) {
    int ok = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
             *c == '-' || *c == '_' || *c == '.';
    out[len++] = ok ? *c : '_';
  }
  out[len] = '\0';
  if (dup) snprintf(out + len, size - (size_t)len, "_%d.csv", q + 1);
  else snprintf(out + len, size - (size_t)len, ".csv");
}

static void write_header(FILE *fp, const ff_output_request *rq) {
  unsigned fl = rq->fields;
  if (rq->elements) {
    fputs("step,increment,time,id,type", fp);
    if (fl & FF_OUT_S) fputs(",von_mises,s11,s22,s33,s12,s23,s13", fp);
    if (fl & FF_OUT_E) fputs(",max_principal_strain", fp);
    if (fl & FF_OUT_AXIAL) fputs(",axial_force", fp);
  } else {
    fputs("step,increment,time,id", fp);
    if (fl & FF_OUT_U) fputs(",ux,uy,uz", fp);
    if (fl & FF_OUT_RF) fputs(",rfx,rfy,rfz", fp);
  }
  fputc('\n', fp);
}

/* One block: a row per member of the request's set with the state r (set indices checked by
 * ff_csv_requests_open). step is 1-based, as steps are counted in a deck. */
static void write_block(FILE *fp, const ff_model *m, const ff_output_request *rq, const ff_result *r) {
  const ff_set *set = rq->set < 0 ? NULL : (rq->elements ? &m->elset[rq->set] : &m->nset[rq->set]);
  int count = set ? set->n : (rq->elements ? m->nhex + m->nrod : m->nnode);
  unsigned fl = rq->fields;
  for (int i = 0; i < count; i++) {
    int k = set ? set->item[i] : i;
    fprintf(fp, "%d,%d,", r->step + 1, r->increment);
    put_num(fp, r->time);
    if (rq->elements) {
      int hex = k < m->nhex, e = hex ? k : k - m->nhex;
      int id = hex ? (m->hex_id ? m->hex_id[e] : k + 1) : (m->rod_id ? m->rod_id[e] : k + 1);
      fprintf(fp, ",%d,%s", id, hex ? "C3D8" : "T3D2");
      if (fl & FF_OUT_S) {
        put_nums(fp, hex ? r->hex_vm + e : NULL, 1);
        put_nums(fp, hex ? r->hex_stress + 6 * e : NULL, 6);
      }
      if (fl & FF_OUT_E) put_nums(fp, hex ? r->hex_strain + e : NULL, 1);
      if (fl & FF_OUT_AXIAL) put_nums(fp, hex ? NULL : r->rod_force + e, 1);
    } else {
      fprintf(fp, ",%d", m->node_id ? m->node_id[k] : k + 1);
      if (fl & FF_OUT_U) put_nums(fp, r->u + 3 * k, 3);
      if (fl & FF_OUT_RF) put_nums(fp, r->rf + 3 * k, 3);
    }
    fputc('\n', fp);
  }
}

/* The files of one step's requests, open (under their temporary names) from ff_csv_requests_open
 * to ff_csv_requests_commit: a step's blocks accumulate in them and the files appear complete
 * under their names at the end of the step, as every other output does. */
struct ff_csv_requests_private {
  const ff_model *m;
  int step;             /* 0-based step whose requests these are */
  int n;                /* m->step[step].nreq */
  ff_outfile *file;     /* n files */
  int *written;         /* increment of the last block written to each file, -1 before the first */
};

int ff_csv_requests_open(const char *dir, const ff_model *m, int s, ff_csv_requests *out, ff_ctx *ctx) {
  int err = FF_OK;
  char *path = NULL;
  struct ff_csv_requests_private *w = NULL;
  const char *d = (dir && dir[0]) ? dir : ".";
  FF_CHECK(ctx, out != NULL, FF_ERR_INTERNAL, "%s: ff_csv_requests_open without a handle", d);
  *out = NULL;
  FF_TRY(check_result(d, m, NULL, ctx));
  FF_CHECK(ctx, s >= 0 && s < m->nstep, FF_ERR_INTERNAL, "%s: step %d of %d", d, s, m->nstep);
  const ff_step *st = &m->step[s];
  FF_CALLOC(ctx, w, 1);
  w->m = m;
  w->step = s;
  if (st->nreq > 0) {
    FF_CALLOC(ctx, w->file, st->nreq);
    FF_CALLOC(ctx, w->written, st->nreq);
  }
  size_t dlen = strlen(d);
  for (int q = 0; q < st->nreq; q++) {
    const ff_output_request *rq = &st->req[q];
    int nsets = rq->elements ? m->nelset : m->nnset;
    FF_CHECK(ctx, rq->set >= -1 && rq->set < nsets, FF_ERR_INTERNAL,
             "step %s: output request %d refers to set %d of %d", st->name ? st->name : "?", q + 1, rq->set, nsets);
    const ff_set *set = rq->set < 0 ? NULL : (rq->elements ? &m->elset[rq->set] : &m->nset[rq->set]);
    int limit = rq->elements ? m->nhex + m->nrod : m->nnode;
    char name[160];
    request_name(m, st, q, name, sizeof(name));
    free(path);
    path = NULL;
    FF_CALLOC(ctx, path, dlen + strlen(name) + 2);
    snprintf(path, dlen + strlen(name) + 2, "%s/%s", d, name);
    for (int i = 0; set && i < set->n; i++)
      FF_CHECK(ctx, set->item[i] >= 0 && set->item[i] < limit, FF_ERR_INTERNAL,
               "%s: set %s holds index %d (expected 0..%d)", path, set->name, set->item[i], limit - 1);
    FF_TRY(ff_outfile_open(&w->file[q], path, ctx));
    w->n = q + 1;
    w->written[q] = -1;
    write_header(w->file[q].fp, rq);
  }
  *out = w;
  w = NULL;
cleanup:
  free(path);
  ff_csv_requests_destroy(&w);
  return err;
}

int ff_csv_requests_add(ff_csv_requests w, const ff_result *r, int last, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, w != NULL && r != NULL, FF_ERR_INTERNAL, "ff_csv_requests_add: no writer or no result");
  FF_TRY(check_result("print requests", w->m, r, ctx));
  FF_CHECK(ctx, r->step == w->step, FF_ERR_INTERNAL, "print requests of step %d given a state of step %d",
           w->step + 1, r->step + 1);
  const ff_step *st = &w->m->step[w->step];
  for (int q = 0; q < w->n; q++) {
    FF_CHECK(ctx, w->file[q].fp != NULL, FF_ERR_INTERNAL, "print requests of step %d: already committed", w->step + 1);
    int f = st->req[q].frequency;
    int due = last || (f > 0 && r->increment % f == 0);
    if (!due || w->written[q] == r->increment) continue;
    write_block(w->file[q].fp, w->m, &st->req[q], r);
    w->written[q] = r->increment;
  }
cleanup:
  return err;
}

int ff_csv_requests_commit(ff_csv_requests w, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, w != NULL, FF_ERR_INTERNAL, "ff_csv_requests_commit: no writer");
  /* Every file is committed even after one failed, so that none stays behind under its
   * temporary name; the first error is returned. */
  for (int q = 0; q < w->n; q++) {
    if (!w->file[q].fp) continue;
    int e = ff_outfile_commit(&w->file[q], ctx);
    if (e && !err) err = e;
  }
cleanup:
  return err;
}

void ff_csv_requests_destroy(ff_csv_requests *w) {
  if (!w || !*w) return;
  for (int q = 0; q < (*w)->n; q++) ff_outfile_abort(&(*w)->file[q]);
  free((*w)->file);
  free((*w)->written);
  free(*w);
  *w = NULL;
}

int ff_csv_write_requests(const char *dir, const ff_model *m, int s, const ff_result *r, ff_ctx *ctx) {
  int err = FF_OK;
  ff_csv_requests w = NULL;
  const char *d = (dir && dir[0]) ? dir : ".";
  FF_TRY(check_result(d, m, r, ctx));
  FF_CHECK(ctx, r != NULL, FF_ERR_INTERNAL, "%s: output requests need a result", d);
  FF_TRY(ff_csv_requests_open(d, m, s, &w, ctx)); /* which checks s */
  /* The state is written as given (its own step and increment in the rows), whatever the
   * requests' frequency. */
  for (int q = 0; q < w->n; q++) write_block(w->file[q].fp, m, &m->step[s].req[q], r);
  FF_TRY(ff_csv_requests_commit(w, ctx));
cleanup:
  ff_csv_requests_destroy(&w);
  return err;
}
