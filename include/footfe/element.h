/* Element kernels: the total-Lagrangian hex8 and the two-node rod.
 *
 * hex8: trilinear brick, 2x2x2 Gauss points, large deflections and large strains. For split
 * laws (W = W_iso + U(J), see footfe/material.h) the volumetric energy is integrated with the
 * element's mean dilatation theta = v/V (the Q1/P0 mixed element of Simo, Taylor & Pister 1985;
 * Bonet & Wood, Nonlinear Continuum Mechanics for FEA, sec. 8.6), which does not lock for nearly
 * incompressible tissue; the element is the exact derivative of a potential, so its tangent is
 * symmetric. With nlgeom = 0 the element is the linearisation at the reference state.
 *
 * rod2: force N(lambda) along the current axis, lambda = l/L; tangent
 * K = dN/dl n(x)n + N/l (I - n(x)n) (material and geometric parts). */
#ifndef FOOTFE_ELEMENT_H
#define FOOTFE_ELEMENT_H

#include "footfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Trilinear shape functions N[8] and derivatives dN[8][3] with respect to the reference-cube
 * coordinates xi in [-1,1]^3, node order of Abaqus C3D8 / VTK_HEXAHEDRON. */
void ff_hex8_shape(const double xi[3], double N[8], double dN[24]);

/* What ff_hex8_eval computes. */
typedef struct ff_hex8_out {
  double f[24];        /* internal force (N), node-major: f[3*a+i] */
  double K[576];       /* tangent stiffness K[24*(3a+i) + 3b+k] (N/mm), if want_K */
  double energy;       /* stored strain energy (N mm) */
  double stress[6];    /* volume-averaged Cauchy stress s11 s22 s33 s12 s23 s13 (MPa), if want_stress */
  double strain_max;   /* maximum principal strain averaged over the element (Green-Lagrange, or small strain) */
} ff_hex8_out;

/* Evaluate one hex8 at reference coordinates X[24] and displacements u[24]. form is FF_HEX_*.
 * Returns FF_ERR_NUMERIC (no message) if det F <= 0 at a Gauss point or the reference element
 * is inverted, otherwise FF_OK. */
int ff_hex8_eval(const double X[24], const double u[24], const ff_material *mat, int form, int nlgeom,
                 int want_K, int want_stress, ff_hex8_out *out);

typedef struct ff_rod2_out {
  double f[6];
  double K[36];
  double force;        /* axial force (N) */
  unsigned flags;      /* FF_ROD_* */
} ff_rod2_out;

/* How a tension-only rod is evaluated (NLGEOM only; a linear step ignores it).
 * FF_ROD_FREE: its law as it is (slack below its rest length).
 * FF_ROD_HOLD_TAUT: taut whatever its length: below its rest length the law continues linearly
 *   with its slope at the rest length (a compressive force).
 * FF_ROD_HOLD_SLACK: no force and no stiffness whatever its length.
 * The two holds let the solver fix each rod's slack/taut state over a round of Newton iterations
 * and correct it between rounds (an active set), so that the iterations see a smooth problem. */
typedef enum { FF_ROD_FREE = 0, FF_ROD_HOLD_TAUT = 1, FF_ROD_HOLD_SLACK = 2 } ff_rod_hold;

/* Evaluate one rod; share multiplies the law (bundle fraction), times mat->rod_scale. */
int ff_rod2_eval(const double X[6], const double u[6], const ff_material *mat, double area, double share,
                 int nlgeom, int want_K, ff_rod_hold hold, ff_rod2_out *out);

#ifdef __cplusplus
}
#endif
#endif
