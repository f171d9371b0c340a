/* The nonlinear solver's shared state (see footfe/solver.h). The solve is read as PETSc's SNES
 * reads: load stepping with increment control (solve.c), and within an increment a predictor,
 * a direction (Newton or BFGS), a line search and a convergence test (newton.c), each a small
 * function on this state. */
#ifndef FF_SOLVER_PRIVATE_H
#define FF_SOLVER_PRIVATE_H

#include "assembly/assembly.h"
#include "footfe/solver.h"
#include "solver/linsol.h"

/* Outcome of one increment attempt. */
typedef enum { ATT_OK, ATT_DIVERGED, ATT_ITERLIMIT, ATT_INVERTED, ATT_SINGULAR, ATT_NAN } attempt_result;

typedef struct solver_state {
  const ff_model *m;
  const ff_solver_options *opt;
  ff_solve_stats *st;
  ff_ctx *ctx;
  ff_system S;
  ff_linsol ls;
  int n;
  double *u, *u_n, *fint, *fext, *R, *du, *du_presc, *utrial;
  double *u_prev, *extrap; /* state before the last converged increment; extrapolated change */
  unsigned char *fixed;
  double *ubar0, *ubar1; /* prescribed values at start and end of the step (fixed dofs) */
  double *f0, *f1;       /* loads at start and end of the step */
  double diag_fixed;
  /* BFGS: the pairs (s_i, y_i) of steps and residual changes since the last factorisation, with
   * rho_i = 1 / (y_i . s_i), and the residual before the current step. */
  double *bs, *by, *brho, *Rold; /* brho also holds the recursion's alphas after max_upd */
  int nupd, max_upd;
  int factor_reusable; /* the factorisation is of a tangent within the last converged increment */
  /* The hardest round of the last increment (newton.c): its iterations and fresh tangents. The
   * increment control reads these, not the increment's total, which also counts the rounds that
   * only follow a changed active set or moved multiplier (docs/contact.md). */
  int round_iter_max, round_fresh_max;
  int newton_hold;        /* increments left that go straight to full Newton (after BFGS failed and Newton did it) */
  double lam_eval;        /* the load factor of the states assembled (cables scale with it) */
  double release;         /* friction release of the increment being tried (0 while the loads ramp; solve.c) */
  double release_committed; /* ... of the last accepted state */
  int last_increment;     /* the increment being tried ends its step (the full tolerance and rounds) */
  int path_hold;          /* increments left that take every round (after a cut-back; solve.c) */
  int carry_next;         /* the increment being tried stopped after its rounds on the load path */
  int carry_augment;      /* ... and was accepted: the next increment starts with the update (newton.c) */
  double fnorm_trial;     /* ||f_ext|| of the increment being tried */
  double fnorm_committed; /* ||f_ext|| of the last accepted state (0 before the first) */
  double *hex_size;       /* each hex8's reference size: its largest centroid-to-node distance (mm) */
  double t0;
  int cap_res;
  int bad_elem;
  char detail[768];
} solver_state;

/* One increment from the converged state s->u to load factor lam1 (newton.c). extrap (may be
 * NULL): the predicted change of the free dofs over the increment. */
attempt_result ff_newton_increment(solver_state *s, int step, int incr, double lam1, int nlgeom, int max_iter,
                                   const double *extrap, int method, int *iters, int *err);

/* "N (x, y, z) mm in SET": a node's number, place and the smallest element set holding it (its
 * bone or tissue in a foot model), for messages. */
const char *ff_solver_node_where(const ff_model *m, int node, char *buf, size_t len);

/* Assemble at u (newton.c); the time goes to the statistics. */
int ff_solver_assemble(solver_state *s, const double *u, int nlgeom, int want_K, const double *du_presc,
                       ff_result *post, double *energy);

#endif
