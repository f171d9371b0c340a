/* A solution state: nodal displacements and reactions, element-average stresses, rod forces.
 * Produced by the solver (footfe/solver.h), consumed by the writers (footfe/io.h). */
#ifndef FOOTFE_RESULT_H
#define FOOTFE_RESULT_H

#include "footfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ff_result {
  int nnode, nhex, nrod;
  double *u;            /* 3*nnode displacement (mm) */
  double *rf;           /* 3*nnode reaction force (N) at constrained dofs, 0 elsewhere */
  double *hex_stress;   /* 6*nhex element-average Cauchy stress (MPa): s11 s22 s33 s12 s23 s13 */
  double *hex_vm;       /* nhex von Mises stress of hex_stress (MPa) */
  double *hex_principal;/* 3*nhex principal Cauchy stresses, largest first (MPa) */
  double *hex_strain;   /* nhex maximum principal strain (Green-Lagrange for NLGEOM, small strain otherwise) */
  double *rod_force;    /* nrod axial force (N), tension positive */
  unsigned *rod_flags;  /* nrod FF_ROD_* bits */
  int step;             /* 0-based step index */
  int increment;        /* increment count within the step */
  double time;          /* time within the step (s); load factor = time / step period */
} ff_result;

int ff_result_alloc(ff_result *r, const ff_model *m, ff_ctx *ctx);
void ff_result_free(ff_result *r);

/* Von Mises stress and principal values (descending) of a symmetric stress s11 s22 s33 s12 s23 s13. */
void ff_stress_invariants(const double s[6], double *von_mises, double principal[3]);

#ifdef __cplusplus
}
#endif
#endif
