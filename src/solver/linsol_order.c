/* The node-graph fill-reducing ordering the backends share (see linsol_impl.h). METIS nested
 * dissection of the node graph, expanded to the three dofs of each node, orders as well as METIS
 * on the dof graph (which has nine times the edges) at a fraction of the time, and needs no AMD
 * run beside it (CHOLMOD's default tries both; on meshes AMD orders far worse, e.g. a 10x10x10
 * block: 4.8e8 flops against 2.7e8). METIS is reached through CHOLMOD's interface to it. */
#include "solver/linsol_impl.h"

#include <stdlib.h>
#include <string.h>

#include <cholmod.h>

/* The graph of the nodes, upper triangle: nodes I <= J are adjacent when any dof of I couples
 * with any dof of J. Returns 0 and G (its p and i malloc'd), or -1 (out of memory). */
static int node_graph(int n, const int *colptr, const int *rowind, cholmod_sparse *G) {
  const int nn = n / 3;
  size_t nz = 0, cap = (size_t)colptr[n] / 3 + (size_t)nn;
  int *mark = malloc(sizeof(int) * (size_t)nn), *np = malloc(sizeof(int) * ((size_t)nn + 1)),
      *ni = malloc(sizeof(int) * cap);
  if (!mark || !np || !ni) goto fail;
  for (int j = 0; j < nn; j++) mark[j] = -1;
  /* Column J collects the nodes of the rows of its dofs' columns (every row index <= the
   * column's dof, so the node <= J). */
  for (int J = 0; J < nn; J++) {
    np[J] = (int)nz;
    for (int c = 3 * J; c < 3 * J + 3; c++)
      for (int k = colptr[c]; k < colptr[c + 1]; k++) {
        int I = rowind[k] / 3;
        if (mark[I] == J) continue;
        mark[I] = J;
        if (nz == cap) goto fail;
        ni[nz++] = I;
      }
  }
  np[nn] = (int)nz;
  free(mark);
  memset(G, 0, sizeof(*G));
  G->nrow = G->ncol = (size_t)nn;
  G->nzmax = nz;
  G->p = np;
  G->i = ni;
  G->stype = 1;
  G->itype = CHOLMOD_INT;
  G->xtype = CHOLMOD_PATTERN;
  G->dtype = CHOLMOD_DOUBLE;
  G->sorted = 0;
  G->packed = 1;
  return 0;
fail:
  free(mark);
  free(np);
  free(ni);
  return -1;
}

int *ff_linsol_node_ordering(int n, const int *colptr, const int *rowind) {
  if (n <= 0 || n % 3 != 0) return NULL;
  cholmod_sparse G;
  if (node_graph(n, colptr, rowind, &G) != 0) return NULL;
  const int nn = n / 3;
  int *nperm = malloc(sizeof(int) * (size_t)nn), *perm = malloc(sizeof(int) * 3 * (size_t)nn);
  cholmod_common cm;
  cholmod_start(&cm);
  cm.print = 0;
  int ok = nperm && perm && cholmod_metis(&G, NULL, 0, 0, nperm, &cm);
  cholmod_finish(&cm);
  if (ok)
    for (int p = 0; p < nn; p++)
      for (int k = 0; k < 3; k++) perm[3 * p + k] = 3 * nperm[p] + k;
  free(nperm);
  free(G.p);
  free(G.i);
  if (!ok) {
    free(perm);
    return NULL;
  }
  return perm;
}
