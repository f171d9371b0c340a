/* One load increment by Newton–Raphson or BFGS with line search (see footfe/solver.h), in the
 * parts PETSc's SNES names: predictor, direction, line search, convergence test; and, for the
 * boundary terms with multipliers (contact), the augmentation rounds after convergence.
 *
 * Prescribed displacements and loads are ramped linearly over each step. The first iteration of
 * an increment is a consistent predictor: the tangent at the last converged state times the
 * prescribed-displacement increment enters the right-hand side (R + K du_presc), so a large
 * prescribed motion does not invert the elements next to the support in one jump; or, after the
 * step's first increment, the start is the linear extrapolation of the last one. Fixed dofs are
 * kept in the matrix as identity rows, so the sparsity pattern and the symbolic factorisation
 * serve every step. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/solver_private.h"

/* A quasi-Newton iteration whose residual falls by less than this factor asks for a fresh
 * tangent (measured on the benchmark cantilevers: 0.5 and 0.8 need the same work within 10 %,
 * 0.8 slightly fewer factorisations). */
#define BFGS_SLOW 0.8
/* A round of iterations stays quasi-Newton however many fresh tangents it needs. (It used to go
 * on by full Newton after 3, which paid on the standing foot on fixed supports before the contact
 * rounds: 54 factorisations against 67. On the ground found by contact, h = 4, one thread, the
 * switch cost: heel strike 438 against 360 factorisations, 243 s against 212 s, standing 88
 * against 80, midstance 81 against 80, the same reactions; ffbench --quick the same or one
 * factorisation fewer.) An attempt that BFGS cannot converge is still retried by full Newton
 * (solve.c). */
/* The previous increment's factorisation serves the next (extrapolated) increment when that
 * increment needed at most one fresh tangent, and its first step reduces the residual at least
 * by this factor; otherwise the step is not taken and the increment factorises its own tangent.
 * (The 27k block of ffbench: one factorisation for the whole solve against four.) */
#define BFGS_REUSE_GAIN 0.25
/* Augmentation rounds (contact multipliers, the rods' slack/taut set) within one increment before it counts as not
 * converged (each round divides the penetration by about the penalty factor, 100 by default; friction's rounds
 * contract much more slowly where the skin's shear and normal loads are coupled: docs/contact.md "Augmentation"). */
#define MAX_AUGMENT 40
/* The load path's rounds stop (path_rounds) only where the active sets misplace at most this share
 * of the contact's force (ff_system_violation): a node left open deep inside the ground would
 * otherwise be committed there, and the next increment's update close it with a force no
 * cut-back of that increment could make smaller. */
#define PATH_VIOLATION 0.02

static double dot_free(const solver_state *s, const double *a, const double *b) {
  double sum = 0;
  for (int d = 0; d < s->n; d++)
    if (!s->fixed[d]) sum += a[d] * b[d];
  return sum;
}

static int finite_vec(const double *v, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}

/* The name of the smallest element set holding an element at node a (its bone or tissue in a
 * foot model), or NULL: for messages that point at a place in the model. */
static const char *node_part(const ff_model *m, int a) {
  int e = -1;
  for (int h = 0; h < m->nhex && e < 0; h++)
    for (int k = 0; k < 8; k++)
      if (m->hex[8 * (size_t)h + k] == a) {
        e = h;
        break;
      }
  for (int q = 0; q < m->nrod && e < 0; q++)
    if (m->rod[2 * (size_t)q] == a || m->rod[2 * (size_t)q + 1] == a) e = m->nhex + q;
  if (e < 0) return NULL;
  const char *best = NULL;
  int bn = 0;
  for (int k = 0; k < m->nelset; k++) {
    const ff_set *S = &m->elset[k];
    if (best && S->n >= bn) continue;
    for (int i = 0; i < S->n; i++)
      if (S->item[i] == e) {
        best = S->name, bn = S->n;
        break;
      }
  }
  return best;
}


const char *ff_solver_node_where(const ff_model *m, int node, char *buf, size_t len) {
  const char *part = node_part(m, node);
  snprintf(buf, len, "%d (%.1f, %.1f, %.1f) mm%s%s", m->node_id ? m->node_id[node] : node + 1, m->x[3 * node],
           m->x[3 * node + 1], m->x[3 * node + 2], part ? " in " : "", part ? part : "");
  return buf;
}

static int push_residual(solver_state *s, double r) {
  ff_solve_stats *st = s->st;
  if (st->niterations >= s->cap_res) {
    int cap = s->cap_res ? 2 * s->cap_res : 256;
    double *p = realloc(st->residuals, sizeof(double) * (size_t)cap);
    if (!p) return ff_error(s->ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (residual history)");
    st->residuals = p;
    s->cap_res = cap;
  }
  st->residuals[st->niterations++] = r;
  return FF_OK;
}

int ff_solver_assemble(solver_state *s, const double *u, int nlgeom, int want_K, const double *du_presc,
                       ff_result *post, double *energy) {
  ff_assembly_args a = {.u = u,
                        .load = s->lam_eval,
                        .nlgeom = nlgeom,
                        .want_K = want_K,
                        .fixed = s->fixed,
                        .diag_fixed = s->diag_fixed,
                        .du_presc = du_presc,
                        .fint = s->fint,
                        .post = post,
                        .nthreads = s->opt->nthreads};
  double t = ff_wtime();
  int rc = ff_system_assemble(&s->S, s->m, &a, energy, &s->bad_elem);
  s->st->t_assembly += ff_wtime() - t;
  return rc;
}

/* R = fint - fext on free dofs, 0 on fixed; returns ||R||_2, and *fref the reference force. */
static double residual(solver_state *s, double *fref) {
  double rr = 0, fe = 0, rx = 0;
  for (int d = 0; d < s->n; d++) {
    double r = s->fint[d] - s->fext[d];
    if (s->fixed[d]) {
      rx += r * r;
      s->R[d] = 0;
    } else {
      s->R[d] = r;
      rr += r * r;
      fe += s->fext[d] * s->fext[d];
    }
  }
  *fref = fmax(sqrt(fe), sqrt(rx));
  return sqrt(rr);
}

/* The increment being tried is on the load path (docs/contact.md, "Rounds on the load path"):
 * not its step's last, and not one of those after a cut-back that take every round. */
static int on_path(const solver_state *s) { return !s->last_increment && !s->path_hold; }

/* The force criterion: ||R|| <= tol F_ref + atol_force, tol the step's last increment's
 * tol_force, or on the load path before it tol_force_path where that is looser. */
static int force_converged(const solver_state *s, double rnorm, double fref) {
  const ff_solver_options *o = s->opt;
  const double tol = on_path(s) && o->tol_force_path > o->tol_force ? o->tol_force_path : o->tol_force;
  return rnorm <= tol * fref + o->atol_force;
}

/* The iteration within an increment: what the parts below read and update. */
typedef struct iterate {
  int nlgeom, bfgs, nfresh;
  int k_varies;      /* the tangent depends on the state (NLGEOM, or contact in a linear step) */
  int extrapolated;  /* the increment started from the extrapolated state */
  int refactor;      /* the next direction needs a fresh tangent */
  int K_current;     /* S.val holds the tangent at the current iterate */
  int pair_ok;       /* R is a true residual of the current iterate (the predictor's R + K du_presc is not) */
  double rnorm, fref, energy;
  int short_run;     /* consecutive iterations whose line search shortened the step */
} iterate;

/* ---- predictor ---------------------------------------------------------------------------- */

/* Loads and prescribed values at lam1; start from u + extrap (Abaqus' default) if given and it
 * can be evaluated, else by the tangent predictor R(u) + K du_presc. reuse: the extrapolated
 * start keeps the previous increment's factorisation (no tangent assembled). */
static attempt_result predictor(solver_state *s, double lam1, const double *extrap, int reuse, iterate *I) {
  const int n = s->n;
  for (int d = 0; d < n; d++) {
    s->fext[d] = s->f0[d] + lam1 * (s->f1[d] - s->f0[d]);
    s->du_presc[d] = s->fixed[d] ? (s->ubar0[d] + lam1 * (s->ubar1[d] - s->ubar0[d])) - s->u[d] : 0.0;
  }
  int rc = FF_ERR_NUMERIC;
  I->extrapolated = 0;
  if (extrap) {
    for (int d = 0; d < n; d++) s->utrial[d] = s->u[d] + (s->fixed[d] ? s->du_presc[d] : extrap[d]);
    rc = ff_solver_assemble(s, s->utrial, I->nlgeom, !reuse, NULL, NULL, &I->energy);
    if (rc == FF_OK) {
      memcpy(s->u, s->utrial, sizeof(double) * (size_t)n);
      I->rnorm = residual(s, &I->fref);
      s->st->nextrapolated++;
      I->extrapolated = 1;
    }
  }
  if (rc != FF_OK) {
    rc = ff_solver_assemble(s, s->u, I->nlgeom, 1, s->du_presc, NULL, &I->energy);
    if (rc != FF_OK) return ATT_INVERTED;
    I->rnorm = residual(s, &I->fref);
    for (int d = 0; d < n; d++)
      if (s->fixed[d]) s->u[d] += s->du_presc[d];
  }
  I->refactor = !(reuse && I->extrapolated);
  I->K_current = I->refactor;
  I->pair_ok = I->extrapolated;
  return ATT_OK;
}

/* ---- directions --------------------------------------------------------------------------- */

/* x = -H R, H the factorised tangent's inverse corrected by the stored pairs: the two-loop
 * recursion of L-BFGS with H0 = K^-1 (Nocedal & Wright, Numerical Optimization, 2nd ed.,
 * algorithm 7.4), which applies exactly the BFGS inverse update of Matthies & Strang (1979),
 * H+ = (I - rho s y') H (I - rho y s') + rho s s', once per stored pair. */
static int bfgs_direction(solver_state *s, double *x) {
  const int n = s->n, k = s->nupd;
  double *alpha = s->brho + s->max_upd;
  for (int d = 0; d < n; d++) x[d] = -s->R[d];
  for (int i = k - 1; i >= 0; i--) {
    const double *si = s->bs + (size_t)i * n, *yi = s->by + (size_t)i * n;
    alpha[i] = s->brho[i] * dot_free(s, si, x);
    for (int d = 0; d < n; d++) x[d] -= alpha[i] * yi[d];
  }
  int err = ff_linsol_solve(s->ls, x, x, s->ctx);
  if (err) return err;
  for (int d = 0; d < n; d++)
    if (s->fixed[d]) x[d] = 0;
  for (int i = 0; i < k; i++) {
    const double *si = s->bs + (size_t)i * n, *yi = s->by + (size_t)i * n;
    double b = s->brho[i] * dot_free(s, yi, x);
    for (int d = 0; d < n; d++) x[d] += si[d] * (alpha[i] - b);
  }
  return FF_OK;
}

/* Report the factorisation's status (warnings, counters); ATT_SINGULAR with the detail set if
 * the tangent is singular, ATT_OK otherwise. */
static attempt_result factor_status(solver_state *s, int step, int incr, int it, ff_linsol_status lst, int bad,
                                    double beta) {
  if (lst == FF_LINSOL_SINGULAR) {
    char b[256];
    if (bad >= 0)
      snprintf(s->detail, sizeof(s->detail), "singular tangent at node %s, dof %d",
               ff_solver_node_where(s->m, bad / 3, b, sizeof(b)), bad % 3 + 1);
    else
      snprintf(s->detail, sizeof(s->detail), "tangent numerically singular (reciprocal condition below 1e-15)");
    return ATT_SINGULAR;
  }
  if (lst == FF_LINSOL_INDEFINITE) s->st->nldl++;
  if (lst == FF_LINSOL_DAMPED) {
    s->st->ndamped++;
    ff_log(s->ctx, FF_LOG_DEBUG, "step %d increment %d iteration %d: damped Cholesky (beta %.0e)", step + 1, incr, it,
           beta);
  }
  if (lst == FF_LINSOL_INDEFINITE && !s->st->used_ldl) {
    const ff_linsol_stats *ls = ff_linsol_get_stats(s->ls);
    char b[256] = "?";
    if (ls->minor >= 0) ff_solver_node_where(s->m, ls->minor / 3, b, sizeof(b));
    char inertia[64] = "";
    if (ls->neg_pivots >= 0) snprintf(inertia, sizeof(inertia), "; %d negative pivots", ls->neg_pivots);
    ff_log(s->ctx, FF_LOG_WARN,
           "tangent not positive definite (step %d, increment %d, iteration %d; Cholesky stopped at node %s dof "
           "%d%s): using %s",
           step + 1, incr, it, b, ls->minor >= 0 ? ls->minor % 3 + 1 : 0, inertia,
           ls->neg_pivots >= 0 ? "LDL' factorisation" : "an LU factorisation (UMFPACK)");
    s->st->used_ldl = 1;
  }
  return ATT_OK;
}

/* Newton direction du = -K^-1 R with a fresh factorisation of the tangent at the current
 * iterate (assembled first unless S.val holds it). A tangent that is not positive definite at a
 * converged state (the first iteration of an increment started by the tangent predictor) is
 * physical (an instability, slack rods) and gets the exact LDL' factorisation; at any other
 * iterate (an extrapolated start included) a damped Cholesky step is enough and far cheaper. */
static attempt_result newton_direction(solver_state *s, int step, int incr, int it, iterate *I, int *err) {
  const int n = s->n;
  if (!I->K_current) {
    if (ff_solver_assemble(s, s->u, I->nlgeom, 1, NULL, NULL, &I->energy) != FF_OK)
      return ATT_INVERTED; /* cannot happen: the same state was evaluated */
    I->rnorm = residual(s, &I->fref);
    I->K_current = 1;
  }
  s->nupd = 0;
  s->st->nfactorisations++;
  I->nfresh++;
  ff_linsol_status lst;
  int bad;
  double beta;
  *err = ff_linsol_factor(s->ls, s->S.val, (it > 1 || I->extrapolated) && s->opt->damped_fallback, &lst, &bad, &beta,
                          s->ctx);
  if (*err) return ATT_SINGULAR;
  attempt_result ar = factor_status(s, step, incr, it, lst, bad, beta);
  if (ar != ATT_OK) return ar;
  for (int d = 0; d < n; d++) s->du[d] = -s->R[d];
  *err = ff_linsol_solve(s->ls, s->du, s->du, s->ctx);
  if (*err) return ATT_SINGULAR;
  for (int d = 0; d < n; d++)
    if (s->fixed[d]) s->du[d] = 0;
  if (!finite_vec(s->du, n)) return ATT_NAN;
  return ATT_OK;
}

/* ---- line search -------------------------------------------------------------------------- */

#define LS_BRACKET_TOL 0.25 /* once bracketed: accept |s(eta)| <= this |s(0)| */
#define LS_BRACKET_TRIES 8  /* residual evaluations at most */
#define LS_ETA_MIN 1e-3
#define LS_CRAWL 2          /* shortened steps in a row before the root is searched for */

/* Line search on s(eta) = du . R(u + eta du), the derivative of the potential along du, as a
 * safeguard: from the second iteration on, a full step that increases the residual norm with
 * |s(1)| > ls_tol |s(0)| moves eta to the zero of the linear interpolant of s (at most three
 * times, eta in [0.1, 1]), the first that lowers the residual taken. Where that has shortened
 * the last LS_CRAWL steps in a row (a stiffening direction, such as a skin node of the pad pressed
 * into the ground, where the chord's root falls well short of the minimum along du and the
 * iterate crawls: 10 % of the way per full Newton iteration for fifteen iterations), a full
 * step that overshoots the minimum (s(1) > 0) is followed instead by the root of s in [0, 1], by
 * Illinois regula falsi until |s| <= LS_BRACKET_TOL |s(0)| (at most LS_BRACKET_TRIES residuals,
 * eta >= LS_ETA_MIN), taken if it lowers the residual norm, else the trial of the search that
 * lowered it most (with friction's slip the residual is not the gradient of a potential, so its
 * minimum along du need not be the root), else the last one. Searching for the root at every
 * shortened step stalled heel strike at h = 4 at 49 % of its load, where the first rule
 * converges. The first iteration keeps the full step: it carries the load
 * increment, and shortening it (a bending-dominated body has its energy minimum along the first
 * direction at a small eta) only costs iterations. A trial state that inverts an element halves
 * eta. Under full Newton only the full step is assembled with the tangent (a shortened one gets
 * its tangent afterwards); under BFGS trial states get residuals only, and the tangent is
 * assembled when a refactorisation is due. On return s->utrial is the trial state, s->R its
 * residual; *ok 0 if no trial state could be evaluated (*rc the last assembly's code). */
static double line_search(solver_state *s, int it, double s0, double rprev, iterate *I, int *ok, int *have_K,
                          int *rc) {
  const ff_solver_options *o = s->opt;
  const int n = s->n;
  double eta = 1.0;
  int tries = 0;
  /* the bracket of the root of s(eta) once the full step has overshot it: [a, b], s(a) < 0 < s(b) */
  double a = 0, sa = s0, b = 1, sb = 0;
  int bracket = 0, kept = 0;
  double best_eta = -1, best_r = rprev; /* the trial of the bracket with the lowest residual below rprev */
  *ok = 0;
  *have_K = 0;
  for (;;) {
    for (int d = 0; d < n; d++) s->utrial[d] = s->u[d] + eta * s->du[d];
    *have_K = tries == 0 && I->k_varies && !I->bfgs; /* a linear step's tangent does not change */
    *rc = ff_solver_assemble(s, s->utrial, I->nlgeom, *have_K, NULL, NULL, &I->energy);
    if (*rc != FF_OK) {
      if (++tries > 8) break;
      if (bracket) b = eta, sb = INFINITY;
      eta = bracket ? 0.5 * (a + eta) : 0.5 * eta;
      continue;
    }
    I->rnorm = residual(s, &I->fref);
    if (!isfinite(I->rnorm)) break;
    double s1 = dot_free(s, s->du, s->R);
    /* Contact and the rods keep their active sets through a round of iterations, so the residual
     * of a round is smooth and, but for friction's slip, the gradient of a potential. */
    int accept;
    if (!bracket)
      accept = !o->line_search || it == 1 || I->rnorm <= rprev || s0 >= 0 || fabs(s1) <= o->ls_tol * fabs(s0) ||
               tries >= 3 || (s1 * s0 > 0 && fabs(s1) > fabs(s0)); /* still descending faster: no extrapolation past 1 */
    else {
      /* the root, where it also lowers the residual (with friction's slip the residual is not a
       * gradient, and the minimum along du need not lower it) */
      const int root = fabs(s1) <= LS_BRACKET_TOL * fabs(s0);
      accept = root && I->rnorm <= rprev;
      if (!accept && I->rnorm < best_r) best_r = I->rnorm, best_eta = eta;
      if (!accept && (root || tries >= LS_BRACKET_TRIES)) {
        /* no root that lowers the residual: the trial that lowered it most, if any, else this */
        if (best_eta >= 0 && best_eta != eta) {
          eta = best_eta;
          for (int d = 0; d < n; d++) s->utrial[d] = s->u[d] + eta * s->du[d];
          *have_K = 0;
          *rc = ff_solver_assemble(s, s->utrial, I->nlgeom, 0, NULL, NULL, &I->energy);
          if (*rc != FF_OK) break;
          I->rnorm = residual(s, &I->fref);
        }
        accept = 1;
      }
    }
    if (accept) {
      *ok = 1;
      break;
    }
    /* The full step overshot the minimum along du (s changed sign) or left s negative with the
     * residual grown: the root of s in the bracket by regula falsi, the Illinois way (the end
     * kept twice has its value halved), down to eta = LS_ETA_MIN. */
    if (!bracket && (I->short_run < LS_CRAWL || tries > 0)) {
      /* the chord's root, at least 0.1, taken if it lowers the residual */
      double next = eta * s0 / (s0 - s1);
      if (!(next >= 0.1)) next = 0.1;
      if (next > 1.0) next = 1.0;
      eta = next;
      tries++;
      continue;
    }
    if (!bracket) {
      if (!(s1 > 0)) { /* no sign change: the full step it is */
        *ok = 1;
        break;
      }
      bracket = 1;
      b = 1, sb = s1;
    } else if (s1 > 0) {
      b = eta, sb = s1;
      if (kept == -1) sa *= 0.5;
      kept = -1;
    } else {
      a = eta, sa = s1;
      if (kept == 1) sb *= 0.5;
      kept = 1;
    }
    double next = isfinite(sb) ? (a * sb - b * sa) / (sb - sa) : 0.5 * (a + b);
    if (!(next > a + 0.01 * (b - a))) next = a + 0.01 * (b - a);
    if (next > b - 0.01 * (b - a)) next = b - 0.01 * (b - a);
    if (next < LS_ETA_MIN) next = LS_ETA_MIN;
    eta = next;
    tries++;
  }
  if (*ok && !*have_K && I->k_varies && !I->bfgs) {
    *rc = ff_solver_assemble(s, s->utrial, I->nlgeom, 1, NULL, NULL, &I->energy);
    if (*rc != FF_OK) *ok = 0;
    *have_K = 1;
  }
  return eta;
}

/* The largest distortion a correction du makes of a hex8: over the elements, the largest
 * departure of a node's du from the element's mean du, over the element's size. A translation
 * counts nothing; a turn of the element counts its angle in radians (0.25: 14 degrees). */
static double correction_distortion(const solver_state *s, const double *du) {
  const ff_model *m = s->m;
  double worst = 0;
  if (!s->hex_size) return 0;
#pragma omp parallel for reduction(max : worst) schedule(static)
  for (int e = 0; e < m->nhex; e++) {
    const int *c = m->hex + 8 * e;
    double mean[3] = {0, 0, 0}, d2 = 0;
    for (int a = 0; a < 8; a++)
      for (int i = 0; i < 3; i++) mean[i] += 0.125 * du[3 * c[a] + i];
    for (int a = 0; a < 8; a++) {
      double q = 0;
      for (int i = 0; i < 3; i++) q += (du[3 * c[a] + i] - mean[i]) * (du[3 * c[a] + i] - mean[i]);
      if (q > d2) d2 = q;
    }
    const double r = sqrt(d2) / s->hex_size[e];
    if (r > worst) worst = r;
  }
  return worst;
}

/* ---- BFGS bookkeeping --------------------------------------------------------------------- */

/* After a step of length eta from a fresh or updated direction: store the pair (s, y) =
 * (eta du, R_new - R_old) if it has positive curvature; a pair without (an indefinite or
 * strongly nonlinear stretch) or a slow reduction of the residual calls for a fresh tangent. */
static void bfgs_update(solver_state *s, double eta, int fresh, double rprev, iterate *I) {
  const int n = s->n;
  I->refactor = 0;
  if (I->pair_ok) {
    double *si = s->bs + (size_t)s->nupd * n, *yi = s->by + (size_t)s->nupd * n;
    double sy = 0, ss = 0, yy = 0;
    for (int d = 0; d < n; d++) {
      if (s->fixed[d]) {
        si[d] = yi[d] = 0;
        continue;
      }
      si[d] = eta * s->du[d];
      yi[d] = s->R[d] - s->Rold[d];
      sy += si[d] * yi[d];
      ss += si[d] * si[d];
      yy += yi[d] * yi[d];
    }
    if (sy > 1e-10 * sqrt(ss * yy))
      s->brho[s->nupd++] = 1.0 / sy;
    else
      I->refactor = 1;
  }
  I->pair_ok = 1;
  if (s->nupd >= s->max_upd || (!fresh && I->rnorm > BFGS_SLOW * rprev) || eta < 0.5) I->refactor = 1;
}

/* ---- the increment ------------------------------------------------------------------------ */

static attempt_result inverted_or_nan(solver_state *s, int rc) {
  if (rc == FF_OK) return ATT_NAN;
  int e = s->bad_elem;
  if (e >= 0 && e < s->m->nhex)
    snprintf(s->detail, sizeof(s->detail), "element %d inverted (det F <= 0)", s->m->hex_id[e]);
  else if (e >= 0)
    snprintf(s->detail, sizeof(s->detail), "rod %d collapsed to zero length", s->m->rod_id[e - s->m->nhex]);
  return ATT_INVERTED;
}

/* At a state that meets the convergence test: ask the terms with history (contact multipliers,
 * the rods' slack/taut set) whether they are satisfied; if not, their multipliers or sets have
 * moved and the residual of the current state is assembled again. Returns 1 if the increment is
 * done. */
static int augmented(solver_state *s, int step, int incr, int *naug, iterate *I) {
  double measure;
  if (on_path(s) && s->opt->path_rounds > 0 && *naug + 1 >= s->opt->path_rounds &&
      ff_system_violation(&s->S, s->m, s->u, I->nlgeom) <= PATH_VIOLATION) {
    /* On the load path the rounds stop here: the state is accepted as this round converged it,
     * and the update of the multipliers and sets that another round would start from is carried
     * to the next increment's start (ff_newton_increment), so that what is committed (and
     * reported, should the solve stop there) is a state in balance with its own forces. */
    s->carry_next = 1;
    ff_log(s->ctx, FF_LOG_DEBUG, "step %d increment %d: %d round(s) on the load path; the multipliers and sets are "
           "updated at the next increment's start", step + 1, incr, *naug + 1);
    return 1;
  }
  const int a = ff_system_augment(&s->S, s->m, s->u, I->nlgeom, &measure);
  if (a == 0) {
    if (s->m->ncontact) s->st->max_penetration = measure;
    return 1;
  }
  (*naug)++;
  s->st->naugment++;
  ff_log(s->ctx, FF_LOG_DEBUG, "step %d increment %d: augmented (%s; largest penetration %.3g mm)", step + 1, incr,
         a == FF_AUGMENT_TANGENT ? "an active set changed: rods slack or taut, contact nodes open or closed" : "contact multipliers moved", measure);
  if (a == FF_AUGMENT_TANGENT) {
    /* The tangent has changed: the next iteration assembles and factorises it afresh. */
    ff_solver_assemble(s, s->u, I->nlgeom, 0, NULL, NULL, &I->energy);
    I->rnorm = residual(s, &I->fref);
    I->K_current = 0;
    I->refactor = 1;
    return 0;
  }
  /* Only the forces move (by constants on the loaded nodes): the tangent and the BFGS pairs still
   * hold, and S.val keeps its tangent. */
  ff_solver_assemble(s, s->u, I->nlgeom, 0, NULL, NULL, &I->energy);
  I->rnorm = residual(s, &I->fref);
  return 0;
}

/* Appends to s->detail where the last iterate is furthest from equilibrium: the node with the
 * largest out-of-balance force (free dofs), so that a user can see which part of the model
 * does not settle. */
static void note_residual_peak(solver_state *s) {
  const ff_model *m = s->m;
  int best = -1;
  double bmax = 0;
  for (int a = 0; a < m->nnode; a++) {
    double r2 = 0;
    for (int i = 0; i < 3; i++)
      if (!s->fixed[3 * a + i]) r2 += s->R[3 * a + i] * s->R[3 * a + i];
    if (r2 > bmax) bmax = r2, best = a;
  }
  if (best < 0) return;
  size_t len = strlen(s->detail);
  char b[256];
  snprintf(s->detail + len, sizeof(s->detail) - len, "%slargest out-of-balance force %.3g N at node %s", len ? "; " : "",
           sqrt(bmax), ff_solver_node_where(m, best, b, sizeof(b)));
}

attempt_result ff_newton_increment(solver_state *s, int step, int incr, double lam1, int nlgeom, int max_iter,
                                   const double *extrap, int method, int *iters, int *err) {
  const ff_solver_options *o = s->opt;
  const int n = s->n;
  *err = FF_OK;
  *iters = 0;
  s->detail[0] = '\0';
  s->lam_eval = lam1;
  {
    double fn = 0;
    for (int d = 0; d < n; d++) {
      double f = s->f0[d] + lam1 * (s->f1[d] - s->f0[d]);
      fn += f * f;
    }
    s->fnorm_trial = sqrt(fn);
    ff_system_begin_increment(&s->S, s->fnorm_committed > 0 ? s->fnorm_trial / s->fnorm_committed : 1.0,
                              s->release);
    /* The last increment stopped after its rounds on the load path: the update of multipliers
     * and active sets its state asks for starts this one (every attempt of it). */
    if (s->carry_augment) {
      double measure;
      if (ff_system_augment(&s->S, s->m, s->u, nlgeom, &measure)) s->st->naugment++;
    }
  }
  s->carry_next = 0;
  iterate I = {.nlgeom = nlgeom, .k_varies = nlgeom || s->m->ncontact > 0};
  I.bfgs = I.k_varies && method == FF_METHOD_BFGS;
  /* BFGS from an extrapolated start keeps the last factorisation of the previous (converged)
   * increment, the tangent near the state it starts from, instead of factorising anew. */
  const int reuse = I.bfgs && extrap && s->factor_reusable;
  attempt_result ar = predictor(s, lam1, extrap, reuse, &I);
  if (ar != ATT_OK) return ar;
  s->nupd = 0;
  s->factor_reusable = 0;
  double e_first = 0;
  int naug = 0, base = 0; /* augmentation rounds so far, and the iterations they took */
  s->round_iter_max = s->round_fresh_max = 0;

  for (int it = 1; it <= max_iter; it++) {
    *iters = base + it;
    double s0 = 0;
    int fresh = I.refactor || !I.bfgs;
    if (!fresh) {
      /* Quasi-Newton step; if the updated inverse does not give a descent direction, take a
       * fresh tangent instead. */
      if ((*err = bfgs_direction(s, s->du)) != FF_OK) return ATT_SINGULAR;
      s0 = dot_free(s, s->du, s->R);
      if (!finite_vec(s->du, n) || !(s0 < 0))
        fresh = 1;
      else
        s->st->nquasi++;
    }
    if (fresh) {
      ar = newton_direction(s, step, incr, it, &I, err);
      if (ar != ATT_OK) return ar;
      s0 = dot_free(s, s->du, s->R);
    }
    if (s->ctx->verbosity >= FF_LOG_DEBUG) {
      int best = 0;
      double b2 = 0;
      for (int a = 0; a < s->m->nnode; a++) {
        double d2 = s->du[3 * a] * s->du[3 * a] + s->du[3 * a + 1] * s->du[3 * a + 1] + s->du[3 * a + 2] * s->du[3 * a + 2];
        if (d2 > b2) b2 = d2, best = a;
      }
      char b[256];
      ff_log(s->ctx, FF_LOG_DEBUG, "iteration %d: largest correction %.3g mm at node %s", base + it, sqrt(b2),
             ff_solver_node_where(s->m, best, b, sizeof(b)));
    }
    if (o->max_distortion > 0) {
      /* A correction that would distort an element by more than max_distortion of its size is
       * shortened to it before the line search (the pad's skin nodes, pressed onto the ground or
       * swung with a toe, take corrections of several millimetres in one iteration, far past the
       * state the tangent describes). */
      const double dist = correction_distortion(s, s->du);
      if (dist > o->max_distortion) {
        const double f = o->max_distortion / dist;
        for (int d = 0; d < n; d++) s->du[d] *= f;
        s0 *= f;
        s->st->ncapped++;
        ff_log(s->ctx, FF_LOG_DEBUG, "iteration %d: correction shortened to %.3g of it (it distorted an element by %.3g "
               "of its size)", base + it, f, dist);
      }
    }
    const double rprev = I.rnorm; /* the residual at the current iterate */
    if (I.bfgs) memcpy(s->Rold, s->R, sizeof(double) * (size_t)n);

    int ok, have_K, rc;
    double eta = line_search(s, it, s0, rprev, &I, &ok, &have_K, &rc);
    I.short_run = eta < 1 ? I.short_run + 1 : 0;
    if (!fresh && (!ok || (!force_converged(s, I.rnorm, I.fref) &&
                           (I.rnorm > rprev ||
                            (it == 1 && !naug && (eta < 1 || I.rnorm > BFGS_REUSE_GAIN * rprev)))))) {
      /* A quasi-Newton step that raises the residual is not taken: the next iteration
       * assembles and factorises the tangent at the current iterate (which also restores its
       * residual) and goes on from there. At the first iteration this means the previous
       * increment's factorisation does not fit this one (the body has rotated since, say), and
       * the increment starts again with its own tangent. */
      I.K_current = 0;
      I.refactor = 1;
      s->st->nrejected++;
      if (it == 1) it = 0;
      continue;
    }
    if (!ok) return inverted_or_nan(s, rc);
    memcpy(s->u, s->utrial, sizeof(double) * (size_t)n);
    I.K_current = have_K || !I.k_varies;
    if (I.bfgs) bfgs_update(s, eta, fresh, rprev, &I);

    /* Convergence test: force and energy. */
    double e_it = fabs(eta * dot_free(s, s->du, s->R));
    if (it == 1) e_first = fabs(s0) > 0 ? fabs(s0) : 1.0;
    double rel = I.rnorm / (I.fref > 0 ? I.fref : 1.0), erel = e_it / e_first;
    if ((*err = push_residual(s, rel)) != FF_OK) return ATT_NAN;
    if (o->progress) {
      ff_progress p = {.step = step + 1, .increment = incr, .iteration = base + it, .load_factor = lam1,
                       .residual = rel, .energy = erel, .line_search = eta, .elapsed = ff_wtime() - s->t0,
                       .tangent = fresh};
      o->progress(o->progress_data, &p);
    }
    if (!isfinite(I.rnorm)) return ATT_NAN;
    if ((force_converged(s, I.rnorm, I.fref) && erel <= o->tol_energy) || I.rnorm <= o->atol_force) {
      if (it > s->round_iter_max) s->round_iter_max = it;
      if (I.nfresh > s->round_fresh_max) s->round_fresh_max = I.nfresh;
      if (augmented(s, step, incr, &naug, &I)) {
        s->factor_reusable = I.bfgs && I.nfresh <= 1;
        return ATT_OK;
      }
      if (naug > MAX_AUGMENT) {
        snprintf(s->detail, sizeof(s->detail),
                 "contact penetration or the rods' slack/taut set not settled after %d augmentations", naug);
        note_residual_peak(s);
        return ATT_ITERLIMIT;
      }
      base += it;
      it = 0; /* a new round: its own iteration budget, energy reference and fresh-tangent count */
      I.nfresh = 0;
      continue;
    }
    if (it >= 3 && I.rnorm > 1e8 * fmax(I.fref, o->atol_force)) {
      note_residual_peak(s);
      return ATT_DIVERGED;
    }
  }
  note_residual_peak(s);
  return ATT_ITERLIMIT;
}
