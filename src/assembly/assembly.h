/* Global assembly of the terms of a model (src/assembly/term.h): the sparsity pattern of the
 * tangent over all 3*nnode dofs (upper triangle, compressed sparse columns, for the linear
 * solver) and each block's scatter map into it, built once. Blocks of parallel terms are
 * evaluated concurrently, a chunk at a time, into per-block buffers and scattered serially in
 * term and block order, so every matrix and vector entry is summed in the same order whatever
 * the thread count (results are bitwise independent of it). */
#ifndef FF_ASSEMBLY_H
#define FF_ASSEMBLY_H

#include "assembly/term.h"
#include "footfe/element.h"
#include "footfe/model.h"
#include "footfe/result.h"

/* Largest buffer of element tangents per parallel chunk (doubles): 512 hex8 tangents, 2.4 MB,
 * which stay in cache between evaluation and scatter; 4096 (19 MB, allocated and touched by every
 * solve however small) made the 8k cantilever's assembly no faster. */
enum { FF_ASSEMBLY_CHUNK = 512, FF_ASSEMBLY_BUFFER = 512 * 576 };

/* A term with its blocks' node lists and scatter maps. */
typedef struct ff_system_term {
  ff_term t;
  int *node_ptr;     /* nblock + 1 */
  int *node;         /* node lists of the blocks */
  long *off_ptr;     /* nblock + 1: start of each block's k*k offsets */
  int *off;          /* for nodes a, b of a block: 3 * rank of min(na,nb) in the column list of max(na,nb) */
  int chunk;         /* blocks per parallel chunk */
  int first_elem;    /* unified element index of block 0 (hex8: 0, rod2: nhex), -1 for boundary terms */
} ff_system_term;

typedef struct ff_system {
  int n;          /* number of dofs, 3*nnode */
  long nnz;       /* stored entries of the upper triangle */
  int *colptr;    /* n+1 */
  int *rowind;    /* nnz, sorted within each column */
  double *val;    /* nnz */
  int nterm;
  ff_system_term *term;
  double *diag_elem;   /* n: the diagonal of the element terms' tangent at the last assembly with K */
  int have_diag;       /* diag_elem holds an assembly's values */
  double *energy;      /* scratch: energy per block of the chunk in progress */
  double *Kbuf;        /* chunk block tangents */
  double *fbuf;        /* chunk block forces */
  int *status;         /* chunk block return codes */
  size_t kbuf_size, fbuf_size;
  int chunk_max;
} ff_system;

/* The terms of m: hex8, rod2, then its contact planes and couplings. */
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
  double *fint;             /* out: 3*nnode internal force (N), boundary terms included */
  ff_result *post;          /* optional: element stresses, strains, rod forces, contact and coupling results */
  int nthreads;             /* <= 0: runtime default */
  double load;              /* the step's load factor of the state (cables scale with it) */
} ff_assembly_args;

/* Returns FF_ERR_NUMERIC (with *bad_elem the first failing unified element index, lowest index
 * among failures) if an element is inverted; energy receives the total stored energy. */
int ff_system_assemble(ff_system *S, const ff_model *m, const ff_assembly_args *args, double *energy,
                       int *bad_elem);

/* History of the boundary terms (see term.h): an increment starts; a converged state u asks
 * the terms whether they are satisfied (returns how many are not; *measure the largest
 * violation); the converged state is accepted. */
void ff_system_begin_increment(ff_system *S, double load_ratio, double release);
int ff_system_augment(ff_system *S, const ff_model *m, const double *u, int nlgeom, double *measure);
void ff_system_commit(ff_system *S, const ff_model *m, const double *u, int nlgeom);
/* Sum of the terms' counters (contact active-set changes). */
int ff_system_counter(const ff_system *S);
/* The largest of the terms' violations at u (term.h). */
double ff_system_violation(ff_system *S, const ff_model *m, const double *u, int nlgeom);
/* The terms' notes on the last evaluated state (see term.h diagnose), joined by "; " into buf. */
void ff_system_diagnose(const ff_system *S, char *buf, size_t n);

#endif
