/* Private helpers of the material laws: 3x3 tensor kernels, shared parameter reading, the
 * even-power Ogden kernel (neo_hookean and fat_pad), and the ops tables for the registry.
 * Tensors are row-major as in footfe/material.h: F[3*i+A], A[9*(3*i+A)+(3*k+B)]. */
#ifndef FOOTFE_MATERIAL_PRIVATE_H
#define FOOTFE_MATERIAL_PRIVATE_H

#include "footfe/material.h"

#include <stdio.h>
#include <string.h>

/* C = A B */
static inline void ff_m3_mul(const double *A, const double *B, double *C) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}
/* C = A^T B */
static inline void ff_m3_mul_tn(const double *A, const double *B, double *C) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) C[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j] + A[6 + i] * B[6 + j];
}
/* C = A B^T */
static inline void ff_m3_mul_nt(const double *A, const double *B, double *C) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      C[3 * i + j] = A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
}
static inline double ff_m3_det(const double *F) {
  return F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
         F[2] * (F[3] * F[7] - F[4] * F[6]);
}
/* Finv = F^{-1} by cofactors; returns det F (Finv untouched if det == 0). */
static inline double ff_m3_inv(const double *F, double *Finv) {
  double c[9] = {F[4] * F[8] - F[5] * F[7], F[2] * F[7] - F[1] * F[8], F[1] * F[5] - F[2] * F[4],
                 F[5] * F[6] - F[3] * F[8], F[0] * F[8] - F[2] * F[6], F[2] * F[3] - F[0] * F[5],
                 F[3] * F[7] - F[4] * F[6], F[1] * F[6] - F[0] * F[7], F[0] * F[4] - F[1] * F[3]};
  double det = F[0] * c[0] + F[1] * c[3] + F[2] * c[6];
  if (det != 0.0)
    for (int i = 0; i < 9; i++) Finv[i] = c[i] / det;
  return det;
}

/* Read the required isotropic pair E (MPa, > 0) and nu (in (-1, 0.5)); FF_ERR_INPUT naming
 * p->where and law otherwise. */
int ff_material_read_E_nu(const ff_params *p, const char *law, double *E, double *nu, ff_ctx *ctx);
/* Lame's lambda, shear and bulk moduli from E, nu. */
void ff_material_lame(double E, double nu, double *lambda, double *mu, double *kappa);

/* Even-power Ogden isochoric energy W_iso = sum_t c[t] (tr(Cbar^m[t]) - 3), Cbar = J^{-2/3} C.
 * tr(Cbar^m) = sum_a lambda_a^{2m} is the Ogden term with alpha = 2m, so the law is an Ogden
 * law with integer exponents written in invariants of C: no eigenvalues, hence an exact,
 * smooth tangent at F = I. m = 1 alone is neo-Hookean (c = C10). Each c > 0 satisfies Ogden's
 * stability condition mu_p alpha_p = 4 m^2 c > 0; the small-strain shear modulus is
 * 2 sum m^2 c. Supported exponents: FF_OGDEN_MMIN <= m <= FF_OGDEN_MMAX, m != 0. */
enum { FF_OGDEN_MMIN = -10, FF_OGDEN_MMAX = 3, FF_OGDEN_MAXTERMS = 14 };
typedef struct ff_ogden_even {
  int nterm;
  int m[FF_OGDEN_MAXTERMS];
  double c[FF_OGDEN_MAXTERMS]; /* MPa */
} ff_ogden_even;
/* One point: W (may be NULL), P, A (may be NULL); FF_ERR_NUMERIC if det F <= 0. */
int ff_ogden_even_eval(const ff_ogden_even *o, const double *F, double *W, double *P, double *A);
double ff_ogden_even_mu(const ff_ogden_even *o);

/* The laws (one file each), listed by registry.c. */
extern const ff_solid_ops ff_solid_linear_elastic;
extern const ff_solid_ops ff_solid_svk;
extern const ff_solid_ops ff_solid_neo_hookean;
extern const ff_solid_ops ff_solid_fat_pad;
extern const ff_rod_ops ff_rod_linear;
extern const ff_rod_ops ff_rod_tension_only_linear;
extern const ff_rod_ops ff_rod_ligament_cubic;

/* Append name = value to the parameter list a law's params function writes. A full list (more
 * names than ff_params holds) or a name too long for it is FF_ERR_INTERNAL, a bug in the law:
 * never a name silently dropped. */
static inline int ff_params_put(ff_params *out, const char *name, double v, ff_ctx *ctx) {
  const int cap = (int)(sizeof(out->item) / sizeof(out->item[0]));
  if (out->n >= cap || strlen(name) >= sizeof(out->item[0].name))
    return ff_error(ctx, FF_ERR_INTERNAL, __FILE__, __LINE__, "a law writes parameter '%s' beyond what ff_params holds (%d names of up to %zu characters)",
                    name, cap, sizeof(out->item[0].name) - 1);
  snprintf(out->item[out->n].name, sizeof(out->item[0].name), "%s", name);
  out->item[out->n++].value = v;
  return FF_OK;
}

#endif
