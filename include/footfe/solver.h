/* The nonlinear static solver: load stepping with automatic cut-back and growth, Newton–Raphson
 * with line search on the consistent tangent, factorised by a sparse direct solver (CHOLMOD's
 * Cholesky by default, UMFPACK's LU on request).
 *
 * Outcomes are not errors: ff_solve returns FF_OK whenever the model could be set up, and the
 * reason in ff_solve_stats says how the solve ended. On failure the result holds the last
 * converged state. ff_solve returns an error code only for bad input (e.g. an unconstrained
 * rigid-body mode, an element without material) or an internal failure. */
#ifndef FOOTFE_SOLVER_H
#define FOOTFE_SOLVER_H

#include "footfe/model.h"
#include "footfe/result.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  FF_REASON_CONVERGED = 0,      /* every step reached its end */
  FF_REASON_DIVERGED,           /* the residual grew without bound; cut back until below dtmin */
  FF_REASON_ITERATION_LIMIT,    /* max_iter Newton iterations without convergence; likewise */
  FF_REASON_STEP_TOO_SMALL,     /* the increment fell below the step's minimum */
  FF_REASON_INVERTED_ELEMENT,   /* det F <= 0 could not be avoided by cutting back */
  FF_REASON_SINGULAR_TANGENT,   /* the tangent was singular and cutting back did not help */
  FF_REASON_NAN,                /* a NaN or infinity appeared and cutting back did not help */
  FF_REASON_INCREMENT_LIMIT     /* a step needed more increments than allowed (*STEP, INC=) */
} ff_reason;

const char *ff_reason_name(ff_reason r);

/* Per-iteration progress report. */
typedef struct ff_progress {
  int step, increment, iteration;
  double load_factor;   /* fraction of the step's load being sought */
  double residual;      /* ||R_free|| / reference force */
  double energy;        /* |du . R| / first iteration's */
  double line_search;   /* step length of the line search */
  double elapsed;       /* s since the solve started */
  int tangent;          /* 1: the step used a freshly factorised tangent; 0: a BFGS-updated one */
} ff_progress;

/* Iteration method within an increment. NEWTON factorises the consistent tangent at every
 * iterate. BFGS (Matthies & Strang 1979) factorises the tangent at the first iterate of an
 * increment and then corrects its inverse by rank-two updates built from the steps and the
 * residual changes, refactorising only when convergence slows (see newton.c); an update costs a
 * residual assembly and a triangular solve instead of a factorisation. */
typedef enum { FF_METHOD_BFGS = 0, FF_METHOD_NEWTON = 1 } ff_method;

typedef struct ff_solver_options {
  double tol_force;     /* relative residual: ||R_free||_2 <= tol_force * F_ref (default 1e-4: 50 times stricter than the 5e-3 of Abaqus and CalculiX) */
  double atol_force;    /* absolute residual in N (default 1e-9) */
  double tol_energy;    /* relative energy: |du . R| <= tol_energy * |du_0 . R_0| (default 1e-6; FEBio uses 1e-2) */
  int line_search;      /* 1: line search on (default); 0: full Newton steps */
  double ls_tol;        /* line search when |du . R(u + du)| > ls_tol |du . R(u)| (default 0.9) */
  double grow;          /* increment growth after an easy increment (default 1.5) */
  int easy_iter;        /* an increment needing at most this many iterations is easy (default 5) */
  double cutback;       /* increment factor on failure (default 0.25) */
  int extrapolate;      /* 1 (default): start each increment after a step's first (with contact, after
                           its second: the first brings the body onto the plane) from the linear
                           extrapolation of the last one; 0: from the tangent predictor. solve.c */
  int damped_fallback;  /* 1 (default): an indefinite tangent after the first iteration of an increment is
                           factorised as K + beta diag(K) by Cholesky; 0: always LDL' */
  double max_distortion; /* a Newton correction that moves some hex8's nodes by more than this
                           share of the element's size away from their mean move (a turn counts
                           its angle in radians) is scaled down to it, direction kept (default 0:
                           off; the case runs take FF_CASE_MAX_DISTORTION, 0.25). newton.c */
  ff_method method;     /* FF_METHOD_BFGS (default) or FF_METHOD_NEWTON, see above */
  int max_updates;      /* BFGS: quasi-Newton updates before a fresh tangent (default 12) */
  /* Increments before a step's last (the load path, not the answer): the force tolerance there
   * (<= 0: tol_force; a looser one only where it is looser) and the rounds of iterations at most
   * (<= 0: as many as the boundary terms ask for). An increment that reaches its last round with
   * its active sets misplacing at most 2 % of the contact force is accepted as that round left
   * it, and the next increment starts with the update of multipliers and sets another round
   * would have begun with (docs/contact.md, "Rounds on the load path"). */
  double tol_force_path;
  int path_rounds;
  int nthreads;         /* assembly threads (<= 0: runtime default) */
  const char *linear_solver; /* sparse direct solver by name: "cholmod" (NULL, the default: supernodal
                           Cholesky, the damped and LDL' fallbacks above) or "umfpack" (LU: any
                           nonsingular tangent, damped_fallback ignored); README, Linear algebra */
  /* Called after every Newton iteration (may be NULL). */
  void (*progress)(void *data, const ff_progress *p);
  void *progress_data;
  /* Called after every converged increment with the converged state (may be NULL); a non-zero
   * return stops the solve with that error code. */
  int (*increment_done)(void *data, const ff_model *m, const ff_result *r, int last_of_step);
  void *increment_data;
} ff_solver_options;

void ff_solver_options_default(ff_solver_options *o);

typedef struct ff_increment_log {
  int step;
  double time;          /* end time of the increment within the step */
  int iterations;
  int cutbacks;         /* attempts rejected before this increment converged */
} ff_increment_log;

typedef struct ff_solve_stats {
  ff_reason reason;
  char message[1024];      /* human-readable detail of the reason */
  int converged;           /* 1 if reason == FF_REASON_CONVERGED */
  int nsteps_done;         /* steps completed */
  int nincrements;         /* converged increments */
  int niterations;         /* Newton iterations in all (converged and rejected attempts) */
  int ncutbacks;
  ff_increment_log *inc;   /* nincrements entries (owned) */
  double *residuals;       /* niterations relative residuals, in order (owned) */
  int ndof, nfree;
  double nnz_factor, flops_factor;
  const char *ordering;
  double t_setup, t_assembly, t_factor, t_solve, t_total;
  int nthreads;
  int used_ldl;            /* an LDL' fallback was used at least once */
  int nldl;                /* iterations that used the LDL' factorisation */
  int ndamped;             /* iterations that used the damped Cholesky factorisation */
  int nextrapolated;       /* increments started from the extrapolated state */
  int ncapped;             /* Newton corrections shortened to the largest element distortion allowed */
  int nfactorisations;     /* tangent factorisations (Newton iterations plus BFGS restarts) */
  int nquasi;              /* iterations taken with a BFGS-updated inverse (no factorisation) */
  int nretries;            /* increments retried with full Newton after BFGS failed */
  int nrejected;           /* quasi-Newton steps not taken because they raised the residual */
  int overstretched_rods;  /* rods past the law's validity at the last converged state */
  int naugment;            /* augmentation rounds of the contact multipliers (all increments) */
  int contact_changes;     /* contact candidates whose state (open, stick, slip) changed between
                              accepted increments, summed over the solve */
  double max_penetration;  /* largest penetration of a loaded contact node at the last converged
                              increment (mm) */
} ff_solve_stats;

void ff_solve_stats_free(ff_solve_stats *s);

/* Solve every step of m. r must be allocated with ff_result_alloc; it ends holding the last
 * converged state (with stresses). */
int ff_solve(const ff_model *m, const ff_solver_options *opt, ff_result *r, ff_solve_stats *stats, ff_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
