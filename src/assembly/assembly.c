/* Sparsity pattern, scatter maps and the assembly loop over the terms (see assembly.h). */
#include "assembly/assembly.h"

#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

static int cmp_int(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

/* Position of value v in sorted list[0..n), or -1. */
static int find_sorted(const int *list, int n, int v) {
  int lo = 0, hi = n - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (list[mid] == v) return mid;
    if (list[mid] < v) lo = mid + 1;
    else hi = mid - 1;
  }
  return -1;
}

static const int *block_nodes(const ff_system_term *T, int b, int *k) {
  *k = T->node_ptr[b + 1] - T->node_ptr[b];
  return T->node + T->node_ptr[b];
}

/* The terms of m and their blocks' node lists. */
static int make_terms(const ff_model *m, ff_system *S, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CALLOC(ctx, S->term, 3 + m->ncontact + m->ncoupling);
  FF_TRY(ff_term_hex8(m, &S->term[S->nterm].t, ctx));
  S->term[S->nterm++].first_elem = 0;
  FF_TRY(ff_term_rod2(m, &S->term[S->nterm].t, ctx));
  S->term[S->nterm++].first_elem = m->nhex;
  for (int k = 0; k < m->ncontact; k++) {
    FF_TRY(ff_term_contact_plane(m, k, &S->term[S->nterm].t, ctx));
    S->term[S->nterm++].first_elem = -1;
  }
  for (int k = 0; k < m->ncoupling; k++) {
    FF_TRY(ff_term_coupling(m, k, &S->term[S->nterm].t, ctx));
    S->term[S->nterm++].first_elem = -1;
  }
  if (m->ncable > 0) {
    FF_TRY(ff_term_cables(m, &S->term[S->nterm].t, ctx));
    S->term[S->nterm++].first_elem = -1;
  }
  for (int q = 0; q < S->nterm; q++) {
    ff_system_term *T = &S->term[q];
    const int nb = T->t.nblock;
    FF_CALLOC(ctx, T->node_ptr, nb + 1);
    long total = 0;
    int *tmp = NULL;
    FF_CALLOC(ctx, tmp, T->t.max_nodes);
    for (int b = 0; b < nb; b++) total += T->t.ops->nodes(T->t.data, b, tmp);
    FF_CHECK(ctx, total < INT_MAX, FF_ERR_INPUT, "model too large: a term with more than %d block nodes", INT_MAX);
    T->node = ff_calloc(total ? (size_t)total : 1, sizeof(int));
    if (!T->node) {
      free(tmp);
      FF_RAISE(ctx, FF_ERR_MEMORY, "out of memory (block node lists)");
    }
    int p = 0;
    for (int b = 0; b < nb; b++) {
      T->node_ptr[b] = p;
      p += T->t.ops->nodes(T->t.data, b, T->node + p);
    }
    T->node_ptr[nb] = p;
    free(tmp);
  }
cleanup:
  return err;
}

int ff_system_create(const ff_model *m, ff_system *S, ff_ctx *ctx) {
  int err = FF_OK;
  int *cnt = NULL, *adj_ptr = NULL, *adj = NULL, *fill = NULL;
  memset(S, 0, sizeof(*S));
  const int nn = m->nnode;
  S->n = 3 * nn;
  FF_TRY(make_terms(m, S, ctx));

  /* Node adjacency: for each node j the sorted unique nodes i <= j sharing a block with it. */
  FF_CALLOC(ctx, cnt, nn + 1);
  for (int q = 0; q < S->nterm; q++)
    for (int b = 0; b < S->term[q].t.nblock; b++) {
      int k;
      const int *c = block_nodes(&S->term[q], b, &k);
      for (int a = 0; a < k; a++)
        for (int d = 0; d < k; d++)
          if (c[a] <= c[d]) cnt[c[d]]++;
    }
  FF_CALLOC(ctx, adj_ptr, nn + 1);
  for (int j = 0; j < nn; j++) {
    FF_CHECK(ctx, (long)adj_ptr[j] + cnt[j] + 1 < INT_MAX, FF_ERR_INPUT, "model too large for the sparsity pattern");
    adj_ptr[j + 1] = adj_ptr[j] + cnt[j] + 1; /* +1: the node itself */
  }
  FF_CALLOC(ctx, adj, adj_ptr[nn]);
  FF_CALLOC(ctx, fill, nn);
  for (int j = 0; j < nn; j++) adj[adj_ptr[j] + fill[j]++] = j;
  for (int q = 0; q < S->nterm; q++)
    for (int b = 0; b < S->term[q].t.nblock; b++) {
      int k;
      const int *c = block_nodes(&S->term[q], b, &k);
      for (int a = 0; a < k; a++)
        for (int d = 0; d < k; d++)
          if (c[a] <= c[d]) adj[adj_ptr[c[d]] + fill[c[d]]++] = c[a];
    }
  /* Sort and compact in place. */
  {
    int w = 0;
    for (int j = 0; j < nn; j++) {
      int *l = adj + adj_ptr[j];
      int k = fill[j];
      qsort(l, (size_t)k, sizeof(int), cmp_int);
      int start = w;
      for (int q = 0; q < k; q++)
        if (q == 0 || l[q] != l[q - 1]) adj[w++] = l[q];
      adj_ptr[j] = start;
      fill[j] = w - start; /* count of unique neighbours, the last being j itself */
    }
    adj_ptr[nn] = w;
  }

  /* Columns: dof 3j+k holds 3 rows per neighbour i < j, then rows 3j .. 3j+k. */
  FF_CALLOC(ctx, S->colptr, S->n + 1);
  long nnz = 0;
  for (int j = 0; j < nn; j++)
    for (int k = 0; k < 3; k++) {
      S->colptr[3 * j + k] = (int)nnz;
      nnz += 3L * (fill[j] - 1) + k + 1;
      FF_CHECK(ctx, nnz < INT_MAX, FF_ERR_INPUT, "model too large: more than %d matrix entries", INT_MAX);
    }
  S->colptr[S->n] = (int)nnz;
  S->nnz = nnz;
  FF_CALLOC(ctx, S->rowind, nnz);
  FF_CALLOC(ctx, S->val, nnz);
  for (int j = 0; j < nn; j++)
    for (int k = 0; k < 3; k++) {
      int p = S->colptr[3 * j + k];
      for (int q = 0; q < fill[j] - 1; q++)
        for (int i = 0; i < 3; i++) S->rowind[p++] = 3 * adj[adj_ptr[j] + q] + i;
      for (int i = 0; i <= k; i++) S->rowind[p++] = 3 * j + i;
    }

  /* Scatter maps and buffer sizes. */
  size_t kmax = 0, fmax = 0;
  for (int q = 0; q < S->nterm; q++) {
    ff_system_term *T = &S->term[q];
    const int nb = T->t.nblock;
    FF_CALLOC(ctx, T->off_ptr, nb + 1);
    long total = 0;
    for (int b = 0; b < nb; b++) {
      int k = T->node_ptr[b + 1] - T->node_ptr[b];
      T->off_ptr[b] = total;
      total += (long)k * k;
    }
    T->off_ptr[nb] = total;
    FF_CALLOC(ctx, T->off, total);
    for (int b = 0; b < nb; b++) {
      int k;
      const int *c = block_nodes(T, b, &k);
      int *off = T->off + T->off_ptr[b];
      for (int a = 0; a < k; a++)
        for (int d = 0; d < k; d++) {
          int lo = c[a] < c[d] ? c[a] : c[d], hi = c[a] < c[d] ? c[d] : c[a];
          int r = find_sorted(adj + adj_ptr[hi], fill[hi], lo);
          FF_CHECK(ctx, r >= 0, FF_ERR_INTERNAL, "scatter map: node pair not in pattern");
          off[k * a + d] = 3 * r;
        }
    }
    /* Parallel terms: as many blocks per chunk as fit the buffer; serial terms: one. */
    size_t nd = 3 * (size_t)T->t.max_nodes;
    T->chunk = 1;
    if (T->t.ops->parallel && nb > 0) {
      size_t c = FF_ASSEMBLY_BUFFER / (nd * nd > 0 ? nd * nd : 1);
      if (c > FF_ASSEMBLY_CHUNK) c = FF_ASSEMBLY_CHUNK;
      if (c < 1) c = 1;
      if (c > (size_t)nb) c = (size_t)nb;
      T->chunk = (int)c;
    }
    if ((size_t)T->chunk * nd * nd > kmax) kmax = (size_t)T->chunk * nd * nd;
    if ((size_t)T->chunk * nd > fmax) fmax = (size_t)T->chunk * nd;
    if (T->chunk > S->chunk_max) S->chunk_max = T->chunk;
  }
  S->kbuf_size = kmax ? kmax : 1;
  S->fbuf_size = fmax ? fmax : 1;
  FF_CALLOC(ctx, S->Kbuf, S->kbuf_size);
  FF_CALLOC(ctx, S->fbuf, S->fbuf_size);
  FF_CALLOC(ctx, S->status, S->chunk_max > 0 ? S->chunk_max : 1);
  FF_CALLOC(ctx, S->energy, S->chunk_max > 0 ? S->chunk_max : 1);
  FF_CALLOC(ctx, S->diag_elem, S->n);

cleanup:
  free(cnt);
  free(adj_ptr);
  free(adj);
  free(fill);
  if (err) ff_system_destroy(S);
  return err;
}

void ff_system_destroy(ff_system *S) {
  if (!S) return;
  free(S->colptr);
  free(S->rowind);
  free(S->val);
  for (int q = 0; q < S->nterm; q++) {
    ff_system_term *T = &S->term[q];
    if (T->t.ops && T->t.ops->destroy) T->t.ops->destroy(T->t.data);
    free(T->node_ptr);
    free(T->node);
    free(T->off_ptr);
    free(T->off);
  }
  free(S->term);
  free(S->diag_elem);
  free(S->energy);
  free(S->Kbuf);
  free(S->fbuf);
  free(S->status);
  memset(S, 0, sizeof(*S));
}

/* Scatter a block's force and (upper part of its) tangent. k nodes c[], local matrix Ke of size
 * (3k)x(3k) row-major. Entries with a fixed row or column are dropped. */
static void scatter(ff_system *S, int k, const int *c, const int *off, const double *fe, const double *Ke,
                    const unsigned char *fixed, double *fint, int want_K) {
  const int nd = 3 * k;
  for (int a = 0; a < k; a++)
    for (int i = 0; i < 3; i++) fint[3 * c[a] + i] += fe[3 * a + i];
  if (!want_K) return;
  for (int a = 0; a < k; a++)
    for (int b = 0; b < k; b++) {
      int na = c[a], nb = c[b];
      if (na > nb) continue;
      int o = off[k * a + b];
      for (int kk = 0; kk < 3; kk++) {
        int col = 3 * nb + kk;
        if (fixed[col]) continue;
        double *v = S->val + S->colptr[col] + o;
        int imax = (na == nb) ? kk : 2;
        for (int i = 0; i <= imax; i++) {
          if (fixed[3 * na + i]) continue;
          v[i] += Ke[(size_t)nd * (3 * a + i) + 3 * b + kk];
        }
      }
    }
}

/* fe += Ke du_presc on the block's dofs: the linearised effect of the prescribed increment. */
static void add_presc(int k, const int *c, const double *du_presc, const double *Ke, double *fe) {
  const int nd = 3 * k;
  int any = 0;
  for (int a = 0; a < k && !any; a++)
    for (int i = 0; i < 3; i++) any |= du_presc[3 * c[a] + i] != 0.0;
  if (!any) return;
  for (int r = 0; r < nd; r++) {
    double s = 0;
    for (int q = 0; q < nd; q++) s += Ke[(size_t)nd * r + q] * du_presc[3 * c[q / 3] + q % 3];
    fe[r] += s;
  }
}

/* The diagonal of the matrix assembled so far (before fixed dofs are set) into diag_elem. */
static void record_diag(ff_system *S) {
  for (int d = 0; d < S->n; d++) S->diag_elem[d] = S->val[S->colptr[d + 1] - 1];
  S->have_diag = 1;
}

/* Evaluate and scatter the blocks of one term; returns the lowest failing block or -1. */
static int assemble_term(ff_system *S, ff_system_term *T, const ff_term_state *ts, const ff_assembly_args *args,
                         ff_result *post, int nthreads, double *energy) {
  const int nb = T->t.nblock, nd = 3 * T->t.max_nodes;
  int failed = -1;
  for (int lo = 0; lo < nb; lo += T->chunk) {
    const int hi = lo + T->chunk < nb ? lo + T->chunk : nb;
    if (T->t.ops->parallel && hi - lo > 1) {
#pragma omp parallel for num_threads(nthreads) schedule(dynamic, 32)
      for (int b = lo; b < hi; b++)
        S->status[b - lo] = T->t.ops->eval(T->t.data, b, ts, S->fbuf + (size_t)nd * (b - lo),
                                           S->Kbuf + (size_t)nd * nd * (b - lo), &S->energy[b - lo], post);
    } else {
      for (int b = lo; b < hi; b++)
        S->status[b - lo] = T->t.ops->eval(T->t.data, b, ts, S->fbuf + (size_t)nd * (b - lo),
                                           S->Kbuf + (size_t)nd * nd * (b - lo), &S->energy[b - lo], post);
    }
    for (int b = lo; b < hi; b++) {
      if (S->status[b - lo] != FF_OK) {
        if (failed < 0) failed = b;
        continue;
      }
      int k;
      const int *c = block_nodes(T, b, &k);
      double *fe = S->fbuf + (size_t)nd * (b - lo);
      const double *Ke = S->Kbuf + (size_t)nd * nd * (b - lo);
      if (args->du_presc) add_presc(k, c, args->du_presc, Ke, fe);
      scatter(S, k, c, T->off + T->off_ptr[b], fe, Ke, args->fixed, args->fint, args->want_K);
      *energy += S->energy[b - lo];
    }
  }
  return failed;
}

int ff_system_assemble(ff_system *S, const ff_model *m, const ff_assembly_args *args, double *energy,
                       int *bad_elem) {
  int failed = INT_MAX;
  memset(args->fint, 0, sizeof(double) * (size_t)S->n);
  if (args->want_K) memset(S->val, 0, sizeof(double) * (size_t)S->nnz);
  int nthreads = args->nthreads > 0 ? args->nthreads : omp_get_max_threads();
  const int want_K = args->want_K || args->du_presc != NULL;
  ff_term_state ts = {.m = m, .u = args->u, .nlgeom = args->nlgeom, .want_K = want_K, .load = args->load,
                      .want_post = args->post != NULL, .diag_elem = NULL};
  double sum = 0;
  int diag_done = 0;
  /* Element terms first, then boundary terms, which see the elements' diagonal. */
  for (int q = 0; q < S->nterm; q++) {
    ff_system_term *T = &S->term[q];
    if (!T->t.ops->element && !diag_done) {
      if (args->want_K) {
        record_diag(S);
        ts.diag_elem = S->diag_elem;
      }
      diag_done = 1;
    }
    int f = assemble_term(S, T, &ts, args, args->post, nthreads, &sum);
    if (f >= 0 && T->first_elem >= 0 && T->first_elem + f < failed) failed = T->first_elem + f;
    if (f >= 0 && T->first_elem < 0 && failed == INT_MAX) failed = -2; /* a boundary term failed */
  }
  if (!diag_done && args->want_K) record_diag(S);
  if (failed != INT_MAX) {
    *bad_elem = failed >= 0 ? failed : -1;
    return FF_ERR_NUMERIC;
  }
  *bad_elem = -1;
  if (args->post)
    for (int q = 0; q < S->nterm; q++)
      if (S->term[q].t.ops->post) S->term[q].t.ops->post(S->term[q].t.data, &ts, args->post);
  if (args->want_K) {
    double dfix = args->diag_fixed;
    if (!(dfix > 0)) { /* the mean positive diagonal of the free dofs */
      double s = 0;
      long cnt = 0;
      for (int d = 0; d < S->n; d++) {
        double v = S->val[S->colptr[d + 1] - 1];
        if (!args->fixed[d] && v > 0) {
          s += v;
          cnt++;
        }
      }
      dfix = cnt ? s / (double)cnt : 1.0;
    }
    for (int d = 0; d < S->n; d++)
      if (args->fixed[d]) S->val[S->colptr[d + 1] - 1] = dfix;
  }
  *energy = sum;
  return FF_OK;
}

void ff_system_begin_increment(ff_system *S, double load_ratio, double release) {
  for (int q = 0; q < S->nterm; q++)
    if (S->term[q].t.ops->begin_increment) S->term[q].t.ops->begin_increment(S->term[q].t.data, load_ratio, release);
}

int ff_system_augment(ff_system *S, const ff_model *m, const double *u, int nlgeom, double *measure) {
  ff_term_state ts = {.m = m, .u = u, .nlgeom = nlgeom};
  int more = 0;
  *measure = 0;
  for (int q = 0; q < S->nterm; q++)
    if (S->term[q].t.ops->augment) {
      double v = 0;
      int a = S->term[q].t.ops->augment(S->term[q].t.data, &ts, &v);
      if (a > more) more = a;
      if (v > *measure) *measure = v;
    }
  return more;
}

void ff_system_commit(ff_system *S, const ff_model *m, const double *u, int nlgeom) {
  ff_term_state ts = {.m = m, .u = u, .nlgeom = nlgeom};
  for (int q = 0; q < S->nterm; q++)
    if (S->term[q].t.ops->commit) S->term[q].t.ops->commit(S->term[q].t.data, &ts);
}

double ff_system_violation(ff_system *S, const ff_model *m, const double *u, int nlgeom) {
  ff_term_state ts = {.m = m, .u = u, .nlgeom = nlgeom};
  double v = 0;
  for (int q = 0; q < S->nterm; q++)
    if (S->term[q].t.ops->violation) v = fmax(v, S->term[q].t.ops->violation(S->term[q].t.data, &ts));
  return v;
}

int ff_system_counter(const ff_system *S) {
  int c = 0;
  for (int q = 0; q < S->nterm; q++)
    if (S->term[q].t.ops->counter) c += S->term[q].t.ops->counter(S->term[q].t.data);
  return c;
}

void ff_system_diagnose(const ff_system *S, char *buf, size_t n) {
  size_t len = 0;
  if (n) buf[0] = '\0';
  for (int q = 0; q < S->nterm && len + 3 < n; q++) {
    if (!S->term[q].t.ops->diagnose) continue;
    char note[256];
    if (S->term[q].t.ops->diagnose(S->term[q].t.data, note, sizeof(note)) <= 0) continue;
    len += (size_t)snprintf(buf + len, n - len, "%s%s", len ? "; " : "", note);
    if (len >= n) len = n - 1;
  }
}
