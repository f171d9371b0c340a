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

#ifdef __cplusplus
}
#endif
#endif
