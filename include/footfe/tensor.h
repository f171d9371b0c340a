/* Small tensor helpers that the element kernels and the post-processing share. No dependencies:
 * it sits below footfe/element.h. */
#ifndef FOOTFE_TENSOR_H
#define FOOTFE_TENSOR_H

#ifdef __cplusplus
extern "C" {
#endif

/* Von Mises stress and principal values (descending) of a symmetric stress s11 s22 s33 s12 s23 s13
 * (either output may be NULL). */
void ff_stress_invariants(const double s[6], double *von_mises, double principal[3]);

/* Eigenvalues w and eigenvectors (the columns of V, row-major 3x3: V[3 i + k] is component i of
 * vector k) of a symmetric 3x3 matrix A (row-major), by cyclic Jacobi rotations; in no order. */
void ff_sym3_eigen(const double A[9], double w[3], double V[9]);

#ifdef __cplusplus
}
#endif
#endif
