/* A solution state: nodal displacements and reactions, element-average stresses, rod forces.
 * Produced by the solver (footfe/solver.h), consumed by the writers (footfe/io.h). */
#ifndef FOOTFE_RESULT_H
#define FOOTFE_RESULT_H

#include "footfe/model.h"
#include "footfe/tensor.h" /* ff_stress_invariants, declared there since the element kernels use it too */

#ifdef __cplusplus
extern "C" {
#endif

/* State of a contact candidate node. */
enum { FF_CONTACT_OPEN = 0, FF_CONTACT_STICK = 1, FF_CONTACT_SLIP = 2 };

typedef struct ff_result {
  int nnode, nhex, nrod;
  int ncontact, ncoupling; /* the model's rigid planes and couplings */
  double *u;            /* 3*nnode displacement (mm) */
  double *rf;           /* 3*nnode reaction force (N) at constrained dofs, 0 elsewhere */
  double *hex_stress;   /* 6*nhex element-average Cauchy stress (MPa): s11 s22 s33 s12 s23 s13 */
  double *hex_vm;       /* nhex von Mises stress of hex_stress (MPa) */
  double *hex_principal;/* 3*nhex principal Cauchy stresses, largest first (MPa) */
  double *hex_strain;   /* nhex maximum principal strain (Green-Lagrange for NLGEOM, small strain otherwise) */
  double *rod_force;    /* nrod axial force (N), tension positive */
  unsigned *rod_flags;  /* nrod FF_ROD_* bits */
  /* Contact with the model's rigid planes (NULL when it has none). */
  double *fc;           /* 3*nnode force of the planes on the body (N), 0 off contact */
  double *contact_area; /* nnode: tributary area of each contact candidate in the current configuration,
                           projected on its plane (mm^2); 0 for other nodes */
  unsigned char *contact_state; /* nnode FF_CONTACT_*: open, stick or slip */
  /* Couplings (NULL when the model has none), 3 per coupling. */
  double *coupling_moment; /* reaction moment of the hold on the body about the reference point (N mm) */
  double *coupling_force;  /* reaction force of the hold on the body (N; 0 unless a translation is held) */
  double *coupling_u;      /* displacement of the reference point: weighted mean of the set's (mm) */
  double *coupling_rot;    /* mean rotation of the set that the hold allowed (rad, small-angle measure) */
  int step;             /* 0-based step index */
  int increment;        /* increment count within the step */
  double time;          /* time within the step (s); load factor = time / step period */
} ff_result;

int ff_result_alloc(ff_result *r, const ff_model *m, ff_ctx *ctx);
void ff_result_free(ff_result *r);

#ifdef __cplusplus
}
#endif
#endif
