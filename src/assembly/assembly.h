/* Global assembly: the sparsity pattern of the tangent over all 3*nnode dofs (upper triangle,
 * compressed sparse columns, for CHOLMOD) and each element's scatter map into it, built once.
 * Elements are evaluated in parallel, a chunk at a time, into per-element buffers and
 * scattered serially in element order, so every matrix and vector entry is summed in the same
 * order whatever the thread count (results are bitwise independent of it). */
#ifndef FF_ASSEMBLY_H
#define FF_ASSEMBLY_H

#include "footfe/element.h"
#include "footfe/model.h"
#include "footfe/result.h"

/* Elements evaluated per parallel chunk before the serial scatter. 512 element tangents are
 * 2.4 MB, which stay in cache between the two; 4096 (19 MB, allocated and touched by every
 * solve however small) made the 8k cantilever's assembly no faster. */
enum { FF_ASSEMBLY_CHUNK = 512 };

typedef struct ff_system {
  int n;          /* number of dofs, 3*nnode */
  long nnz;       /* stored entries of the upper triangle */
  int *colptr;    /* n+1 */
  int *rowind;    /* nnz, sorted within each column */
  double *val;    /* nnz */
  int *hex_off;   /* 64 per hex: 3 * rank of node min(na,nb) in the column list of max(na,nb) */
  int *rod_off;   /* 4 per rod, likewise */
  double *elem_energy; /* scratch: energy per element, summed in a fixed order */
  int chunk;      /* elements per parallel chunk */
  double *Kbuf;   /* chunk x 576 element tangents */
  double *fbuf;   /* chunk x 24 element forces */
  int *status;    /* chunk element return codes */
} ff_system;

int ff_system_create(const ff_model *m, ff_system *S, ff_ctx *ctx);
void ff_system_destroy(ff_system *S);

/* What one assembly pass computes. */
typedef struct ff_assembly_args {
  const double *u;          /* 3*nnode displacement */
  int nlgeom;
  int want_K;               /* assemble the tangent into S->val (fixed dofs get identity rows) */
  const unsigned char *fixed; /* 3*nnode: 1 where the dof is prescribed */
  double diag_fixed;        /* diagonal value for fixed dofs; <= 0: the mean diagonal of the free dofs */
  const double *du_presc;   /* optional 3*nnode: prescribed-dof increment; adds K * du_presc to fint */
  double *fint;             /* out: 3*nnode internal force (N) */
  ff_result *post;          /* optional: element stresses, strains, rod forces written here */
  int nthreads;             /* <= 0: runtime default */
} ff_assembly_args;

/* Returns FF_ERR_NUMERIC (with *bad_elem the first failing unified element index, lowest index
 * among failures) if an element is inverted; energy receives the total strain energy. */
int ff_system_assemble(ff_system *S, const ff_model *m, const ff_assembly_args *args, double *energy,
                       int *bad_elem);

#endif
