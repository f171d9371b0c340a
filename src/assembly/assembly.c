/* Sparsity pattern, scatter maps, colouring and the parallel assembly loop (see assembly.h). */
#include "assembly/assembly.h"

#include <limits.h>
#include <stdint.h>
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

static const int *elem_nodes(const ff_model *m, int e, int *nn) {
  if (e < m->nhex) {
    *nn = 8;
    return m->hex + 8 * (size_t)e;
  }
  *nn = 2;
  return m->rod + 2 * (size_t)(e - m->nhex);
}

int ff_system_create(const ff_model *m, ff_system *S, ff_ctx *ctx) {
  int err = FF_OK;
  int *cnt = NULL, *adj_ptr = NULL, *adj = NULL, *fill = NULL;
  memset(S, 0, sizeof(*S));
  const int nn = m->nnode, ne = m->nhex + m->nrod;
  S->n = 3 * nn;

  /* Node adjacency: for each node j the sorted unique nodes m <= j sharing an element with it. */
  FF_CALLOC(ctx, cnt, nn + 1);
  for (int e = 0; e < ne; e++) {
    int k;
    const int *c = elem_nodes(m, e, &k);
    for (int a = 0; a < k; a++)
      for (int b = 0; b < k; b++)
        if (c[a] <= c[b]) cnt[c[b]]++;
  }
  FF_CALLOC(ctx, adj_ptr, nn + 1);
  for (int j = 0; j < nn; j++) adj_ptr[j + 1] = adj_ptr[j] + cnt[j] + 1; /* +1: the node itself */
  FF_CALLOC(ctx, adj, adj_ptr[nn]);
  FF_CALLOC(ctx, fill, nn);
  for (int j = 0; j < nn; j++) adj[adj_ptr[j] + fill[j]++] = j;
  for (int e = 0; e < ne; e++) {
    int k;
    const int *c = elem_nodes(m, e, &k);
    for (int a = 0; a < k; a++)
      for (int b = 0; b < k; b++)
        if (c[a] <= c[b]) adj[adj_ptr[c[b]] + fill[c[b]]++] = c[a];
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

  /* Columns: dof 3j+k holds 3 rows per neighbour m < j, then rows 3j .. 3j+k. */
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

  /* Scatter maps. */
  FF_CALLOC(ctx, S->hex_off, 64 * (size_t)m->nhex);
  FF_CALLOC(ctx, S->rod_off, 4 * (size_t)m->nrod);
  for (int e = 0; e < ne; e++) {
    int k;
    const int *c = elem_nodes(m, e, &k);
    int *off = e < m->nhex ? S->hex_off + 64 * (size_t)e : S->rod_off + 4 * (size_t)(e - m->nhex);
    for (int a = 0; a < k; a++)
      for (int b = 0; b < k; b++) {
        int lo = c[a] < c[b] ? c[a] : c[b], hi = c[a] < c[b] ? c[b] : c[a];
        int r = find_sorted(adj + adj_ptr[hi], fill[hi], lo);
        FF_CHECK(ctx, r >= 0, FF_ERR_INTERNAL, "scatter map: node pair not in pattern");
        off[k * a + b] = 3 * r;
      }
  }

  FF_CALLOC(ctx, S->elem_energy, ne);
  S->chunk = ne < FF_ASSEMBLY_CHUNK ? (ne > 0 ? ne : 1) : FF_ASSEMBLY_CHUNK;
  FF_CALLOC(ctx, S->Kbuf, (size_t)S->chunk * 576);
  FF_CALLOC(ctx, S->fbuf, (size_t)S->chunk * 24);
  FF_CALLOC(ctx, S->status, S->chunk);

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
  free(S->hex_off);
  free(S->rod_off);
  free(S->elem_energy);
  free(S->Kbuf);
  free(S->fbuf);
  free(S->status);
  memset(S, 0, sizeof(*S));
}

/* Scatter an element's force and (upper part of its) tangent. k nodes c[], local matrix Ke of
 * size (3k)x(3k) row-major. Entries with a fixed row or column are dropped. */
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
          v[i] += Ke[nd * (3 * a + i) + 3 * b + kk];
        }
      }
    }
}

/* Evaluate element e into the buffers fe (24) and Ke (576); returns FF_OK or FF_ERR_NUMERIC. */
static int eval_element(ff_system *S, const ff_model *m, const ff_assembly_args *args, int e, double *fe,
                        double *Ke) {
  const int nhex = m->nhex;
  int k;
  const int *c = elem_nodes(m, e, &k);
  double Xe[24], ue[24];
  for (int a = 0; a < k; a++)
    for (int i = 0; i < 3; i++) {
      Xe[3 * a + i] = m->x[3 * c[a] + i];
      ue[3 * a + i] = args->u[3 * c[a] + i];
    }
  const int want_K = args->want_K || args->du_presc != NULL;
  int rc;
  if (e < nhex) {
    ff_hex8_out ho;
    const ff_material *mat = &m->mat[m->hex_mat[e]];
    rc = ff_hex8_eval(Xe, ue, mat, m->hex_form ? m->hex_form[e] : FF_HEX_DEFAULT, args->nlgeom, want_K,
                      args->post != NULL, &ho);
    if (rc != FF_OK) return rc;
    memcpy(fe, ho.f, sizeof(ho.f));
    if (want_K) memcpy(Ke, ho.K, sizeof(ho.K));
    S->elem_energy[e] = ho.energy;
    if (args->post) {
      memcpy(args->post->hex_stress + 6 * (size_t)e, ho.stress, sizeof(ho.stress));
      args->post->hex_strain[e] = ho.strain_max;
    }
  } else {
    ff_rod2_out ro;
    int r = e - nhex;
    const ff_material *mat = &m->mat[m->rod_mat[r]];
    rc = ff_rod2_eval(Xe, ue, mat, m->rod_area[r], m->rod_share ? m->rod_share[r] : 1.0, args->nlgeom, want_K, &ro);
    if (rc != FF_OK) return rc;
    memcpy(fe, ro.f, sizeof(ro.f));
    if (want_K) memcpy(Ke, ro.K, sizeof(ro.K));
    S->elem_energy[e] = 0;
    if (args->post) {
      args->post->rod_force[r] = ro.force;
      args->post->rod_flags[r] = ro.flags;
    }
  }
  if (args->du_presc) {
    /* Linearised effect of the prescribed increment: fe += Ke * du_e. */
    const int nd = 3 * k;
    double due[24];
    int any = 0;
    for (int a = 0; a < k; a++)
      for (int i = 0; i < 3; i++) {
        due[3 * a + i] = args->du_presc[3 * c[a] + i];
        any |= due[3 * a + i] != 0.0;
      }
    if (any)
      for (int r = 0; r < nd; r++) {
        double s = 0;
        for (int q = 0; q < nd; q++) s += Ke[nd * r + q] * due[q];
        fe[r] += s;
      }
  }
  return FF_OK;
}

int ff_system_assemble(ff_system *S, const ff_model *m, const ff_assembly_args *args, double *energy,
                       int *bad_elem) {
  const int nhex = m->nhex, ne = m->nhex + m->nrod;
  int failed = INT_MAX;
  memset(args->fint, 0, sizeof(double) * (size_t)S->n);
  if (args->want_K) memset(S->val, 0, sizeof(double) * (size_t)S->nnz);
  int nthreads = args->nthreads > 0 ? args->nthreads : omp_get_max_threads();

  /* Elements are evaluated in parallel a chunk at a time into per-element buffers, then
   * scattered serially in element order: every sum is formed in the same order whatever the
   * number of threads, and the parallel part has one barrier per chunk. */
  for (int lo = 0; lo < ne; lo += S->chunk) {
    const int hi = lo + S->chunk < ne ? lo + S->chunk : ne;
#pragma omp parallel for num_threads(nthreads) schedule(dynamic, 32)
    for (int e = lo; e < hi; e++)
      S->status[e - lo] = eval_element(S, m, args, e, S->fbuf + 24 * (size_t)(e - lo), S->Kbuf + 576 * (size_t)(e - lo));
    for (int e = lo; e < hi; e++) {
      if (S->status[e - lo] != FF_OK) {
        if (e < failed) failed = e;
        continue;
      }
      int k;
      const int *c = elem_nodes(m, e, &k);
      const int *off = e < nhex ? S->hex_off + 64 * (size_t)e : S->rod_off + 4 * (size_t)(e - nhex);
      scatter(S, k, c, off, S->fbuf + 24 * (size_t)(e - lo), S->Kbuf + 576 * (size_t)(e - lo), args->fixed,
              args->fint, args->want_K);
    }
  }
  if (failed != INT_MAX) {
    *bad_elem = failed;
    return FF_ERR_NUMERIC;
  }
  *bad_elem = -1;
  if (args->want_K) {
    double dfix = args->diag_fixed;
    if (!(dfix > 0)) { /* the mean positive diagonal of the free dofs */
      double sum = 0;
      long cnt = 0;
      for (int d = 0; d < S->n; d++) {
        double v = S->val[S->colptr[d + 1] - 1];
        if (!args->fixed[d] && v > 0) {
          sum += v;
          cnt++;
        }
      }
      dfix = cnt ? sum / (double)cnt : 1.0;
    }
    for (int d = 0; d < S->n; d++)
      if (args->fixed[d]) S->val[S->colptr[d + 1] - 1] = dfix;
  }
  double sum = 0;
  for (int e = 0; e < ne; e++) sum += S->elem_energy[e];
  *energy = sum;
  return FF_OK;
}
