/* The hooks through which footfe's linear solvers apply the process-wide tuning the host asked
 * for with ff_runtime_tune (footfe/runtime.h). Without that call they do nothing. */
#ifndef FF_RUNTIME_PRIVATE_H
#define FF_RUNTIME_PRIVATE_H

/* What ff_runtime_solver_enter changed, for ff_runtime_solver_leave to put back. */
typedef struct ff_runtime_section {
  int omp_levels; /* OpenMP max-active-levels before the call; -1: not changed */
} ff_runtime_section;

/* Before a factorisation or a solve with a factor that costs `flops` to compute: OpenBLAS's
 * thread count for that size, the solver's OpenMP regions serial (as tuned). */
void ff_runtime_solver_enter(double flops, ff_runtime_section *s);
/* After it: OpenMP's setting back, OpenBLAS's worker pool stopped (as tuned). */
void ff_runtime_solver_leave(const ff_runtime_section *s);

#endif
