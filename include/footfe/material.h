/* Material laws: solid (hex8) laws and rod (ligament, fascia) laws, each a const ops table
 * registered by name (see src/material/registry.c). Adding a law touches one new file and one
 * registry line.
 *
 * Conventions. Tensors are 3x3 row-major: F[3*i+A] = dx_i/dX_A. A first elasticity tensor is
 * A[9*(3*i+A) + (3*k+B)] = dP_iA/dF_kB (81 values per point). Stress in MPa, force in N. */
#ifndef FOOTFE_MATERIAL_H
#define FOOTFE_MATERIAL_H

#include "footfe/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A solid law W(F). A split law writes W = W_iso(F) + U(J) with W_iso depending on the isochoric
 * part J^{-1/3} F only; the hex8 element then integrates U with the element's mean dilatation
 * (Q1/P0), which keeps nearly incompressible bodies from locking. A law that is not split is
 * integrated fully (2x2x2) as it stands. */
typedef struct ff_solid_ops {
  const char *name;   /* registry name, e.g. "neo_hookean" */
  size_t param_size;  /* bytes of the parameter block that create fills */
  int split;          /* 1 if W = W_iso + U(J) as above, 0 otherwise */
  /* Read named parameters (p) into params (param_size zeroed bytes); FF_ERR_INPUT naming
   * p->where on a missing, unknown or out-of-range parameter. */
  int (*create)(const ff_params *p, void *params, ff_ctx *ctx);
  /* For Q points: first Piola-Kirchhoff stress P (9 per point) of W_iso (split) or W (not split),
   * and, if A != NULL, its derivative A (81 per point), at deformation gradients F (9 per point).
   * W may be NULL; otherwise it receives the strain energy density (W_iso or W, MPa).
   * Returns FF_ERR_NUMERIC (no message) if some det F <= 0. */
  int (*stress)(const void *params, int Q, const double *F, double *W, double *P, double *A);
  /* Split laws: U'(J) (a pressure, MPa) and U''(J) for Q values of J; U (may be NULL) gets U(J).
   * NULL for laws that are not split. */
  void (*volumetric)(const void *params, int Q, const double *J, double *U, double *dU, double *d2U);
  /* Small-strain shear and bulk moduli at F = I (MPa). */
  void (*moduli)(const void *params, double *mu, double *kappa);
  /* The inverse of create: the law's parameters by name appended to out, such that create(out)
   * rebuilds the same block (used to write decks); FF_ERR_INTERNAL if out cannot hold them. */
  int (*params)(const void *params, ff_params *out, ff_ctx *ctx);
} ff_solid_ops;

/* Rod flags reported by a rod law. */
enum { FF_ROD_SLACK = 1u, FF_ROD_OVERSTRETCHED = 2u };

/* A rod law: axial force as a function of the stretch lambda = l/L. */
typedef struct ff_rod_ops {
  const char *name;
  size_t param_size;
  int (*create)(const ff_params *p, void *params, ff_ctx *ctx);
  /* For n rods: axial force N (N, tension positive) and dN/dlambda at stretches lambda, for rods
   * of cross-section area (mm^2) and reference length (mm); a law uses what it needs (E*A laws
   * the area, k laws the length, force-elongation laws neither). flags (may be NULL) receives
   * FF_ROD_* bits per rod. Laws are continuous in lambda. */
  void (*force)(const void *params, int n, const double *lambda, const double *area,
                const double *length, double *N, double *dN, unsigned *flags);
  /* The inverse of create (see ff_solid_ops.params). */
  int (*params)(const void *params, ff_params *out, ff_ctx *ctx);
} ff_rod_ops;

/* Registry lookups by name (case-insensitive); NULL if unknown. */
const ff_solid_ops *ff_solid_find(const char *name);
const ff_rod_ops *ff_rod_find(const char *name);
/* NULL-terminated lists of all registered laws, for --help and error messages. */
const ff_solid_ops *const *ff_solid_list(void);
const ff_rod_ops *const *ff_rod_list(void);

#ifdef __cplusplus
}
#endif
#endif
