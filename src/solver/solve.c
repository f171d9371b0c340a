/* The static solve (see footfe/solver.h): set-up, the steps with their load stepping and
 * increment control (cut back on failure, grow after easy increments), and the final state.
 * One increment's iterations are in newton.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

#include "footfe/element.h"
#include "solver/solver_private.h"

const char *ff_reason_name(ff_reason r) {
  switch (r) {
    case FF_REASON_CONVERGED: return "converged";
    case FF_REASON_DIVERGED: return "diverged";
    case FF_REASON_ITERATION_LIMIT: return "iteration limit";
    case FF_REASON_STEP_TOO_SMALL: return "increment below minimum";
    case FF_REASON_INVERTED_ELEMENT: return "inverted element";
    case FF_REASON_SINGULAR_TANGENT: return "singular tangent";
    case FF_REASON_NAN: return "not a number";
    case FF_REASON_INCREMENT_LIMIT: return "increment limit";
  }
  return "unknown";
}

void ff_solver_options_default(ff_solver_options *o) {
  memset(o, 0, sizeof(*o));
  o->tol_force = 1e-4;
  o->atol_force = 1e-9;
  o->tol_energy = 1e-6;
  o->line_search = 1;
  o->ls_tol = 0.9;
  o->grow = 1.5;
  o->easy_iter = 5;
  o->cutback = 0.25;
  o->extrapolate = 1;
  o->damped_fallback = 1;
  o->method = FF_METHOD_BFGS;
  o->max_updates = 12;
}

void ff_solve_stats_free(ff_solve_stats *s) {
  if (!s) return;
  free(s->inc);
  free(s->residuals);
  s->inc = NULL;
  s->residuals = NULL;
}

/* ---- checks ------------------------------------------------------------------------------- */

static int uf_find(int *parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]]; /* path halving */
    x = parent[x];
  }
  return x;
}

/* Every connected part of the mesh must be held in each direction by some prescribed dof or
 * boundary term (a contact plane with friction holds every direction, a frictionless one its
 * normal's main axis, a coupling the translations it holds); otherwise the tangent is singular and the user gets a clear error
 * instead. (A part held in each direction can still rotate freely; the factorisation reports
 * that as a singular tangent.) */
static int check_rigid_modes(solver_state *s, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_model *m = s->m;
  int *parent = NULL;
  unsigned char *dirs = NULL, *used = NULL;
  FF_CALLOC(ctx, parent, m->nnode);
  FF_CALLOC(ctx, dirs, m->nnode);
  FF_CALLOC(ctx, used, m->nnode);
  for (int i = 0; i < m->nnode; i++) parent[i] = i;
  for (int e = 0; e < m->nhex + m->nrod; e++) {
    const int *c = e < m->nhex ? m->hex + 8 * (size_t)e : m->rod + 2 * (size_t)(e - m->nhex);
    int k = e < m->nhex ? 8 : 2;
    int r0 = uf_find(parent, c[0]);
    used[c[0]] = 1;
    for (int a = 1; a < k; a++) {
      int ra = uf_find(parent, c[a]);
      used[c[a]] = 1;
      if (ra != r0) parent[ra] = r0;
    }
  }
  for (int i = 0; i < m->nnode; i++) {
    if (!used[i]) continue;
    int r = uf_find(parent, i);
    for (int k = 0; k < 3; k++)
      if (s->fixed[3 * i + k]) dirs[r] |= (unsigned char)(1u << k);
  }
  for (int c = 0; c < m->ncontact; c++) {
    const ff_contact_plane *cp = &m->contact[c];
    int axis = 0;
    for (int k = 1; k < 3; k++)
      if (fabs(cp->normal[k]) > fabs(cp->normal[axis])) axis = k;
    unsigned char held = cp->mu > 0 ? 7 : (unsigned char)(1u << axis);
    const ff_set *set = &m->nset[cp->nset];
    for (int j = 0; j < set->n; j++)
      if (used[set->item[j]]) dirs[uf_find(parent, set->item[j])] |= held;
  }
  for (int c = 0; c < m->ncoupling; c++) {
    const ff_coupling *cp = &m->coupling[c];
    unsigned char held = (unsigned char)((cp->hold >> 1) & 7u); /* FF_HOLD_X, _Y, _Z -> bits 0, 1, 2 */
    const ff_set *set = &m->nset[cp->nset];
    for (int j = 0; j < set->n; j++)
      if (used[set->item[j]]) dirs[uf_find(parent, set->item[j])] |= held;
  }
  for (int i = 0; i < m->nnode; i++) {
    if (!used[i] || uf_find(parent, i) != i || dirs[i] == 7) continue;
    int count = 0;
    for (int j = 0; j < m->nnode; j++) count += used[j] && uf_find(parent, j) == i;
    char b[256];
    FF_RAISE(ctx, FF_ERR_INPUT,
             "%s: unconstrained rigid-body mode: the part containing node %s (%d nodes) has no boundary "
             "condition in %s%s%s- fix at least one node of it in each direction",
             m->source ? m->source : "model", ff_solver_node_where(m, i, b, sizeof(b)), count, (dirs[i] & 1) ? "" : "x ",
             (dirs[i] & 2) ? "" : "y ", (dirs[i] & 4) ? "" : "z ");
  }
cleanup:
  free(parent);
  free(dirs);
  free(used);
  return err;
}

static int check_model(const ff_model *m, ff_ctx *ctx) {
  int err = FF_OK;
  const char *src = m->source ? m->source : "model";
  FF_CHECK(ctx, m->nnode > 0 && m->nhex + m->nrod > 0, FF_ERR_INPUT, "%s: the model has no elements", src);
  FF_CHECK(ctx, m->nstep > 0, FF_ERR_INPUT, "%s: the model has no *STEP", src);
  for (int e = 0; e < m->nhex; e++)
    FF_CHECK(ctx, m->hex_mat[e] >= 0 && m->mat[m->hex_mat[e]].solid, FF_ERR_INPUT,
             "%s: element %d has no solid section with a solid material law", src, m->hex_id[e]);
  for (int e = 0; e < m->nrod; e++)
    FF_CHECK(ctx, m->rod_mat[e] >= 0 && m->mat[m->rod_mat[e]].rod, FF_ERR_INPUT,
             "%s: rod element %d has no section with a rod law", src, m->rod_id[e]);
  FF_TRY(ff_model_check_elements(m, NULL, NULL, ctx));
cleanup:
  return err;
}

/* ---- state -------------------------------------------------------------------------------- */

static void state_free(solver_state *s) {
  ff_linsol_destroy(&s->ls);
  ff_system_destroy(&s->S);
  double *arrays[] = {s->u,   s->u_n,    s->fint,   s->fext,  s->R,     s->du, s->du_presc, s->utrial, s->u_prev,
                      s->extrap, s->ubar0, s->ubar1, s->f0,   s->f1,    s->bs, s->by,       s->brho,   s->Rold,
                      s->hex_size};
  for (size_t i = 0; i < sizeof(arrays) / sizeof(arrays[0]); i++) free(arrays[i]);
  free(s->fixed);
}

static int state_alloc(solver_state *s, ff_ctx *ctx) {
  int err = FF_OK;
  double **arrays[] = {&s->u,      &s->u_n,   &s->fint,  &s->fext, &s->R,  &s->du, &s->du_presc,
                       &s->utrial, &s->u_prev, &s->extrap, &s->ubar0, &s->ubar1, &s->f0, &s->f1};
  for (size_t i = 0; i < sizeof(arrays) / sizeof(arrays[0]); i++) FF_CALLOC(ctx, *arrays[i], s->n);
  FF_CALLOC(ctx, s->fixed, s->n);
  if (s->m->nhex > 0 && s->opt->max_distortion > 0) { /* the correction limit's element sizes (newton.c) */
    const ff_model *m = s->m;
    FF_CALLOC(ctx, s->hex_size, m->nhex);
    for (int e = 0; e < m->nhex; e++) {
      const int *c = m->hex + 8 * e;
      double xc[3] = {0, 0, 0}, r2 = 0;
      for (int a = 0; a < 8; a++)
        for (int i = 0; i < 3; i++) xc[i] += 0.125 * m->x[3 * c[a] + i];
      for (int a = 0; a < 8; a++) {
        double d2 = 0;
        for (int i = 0; i < 3; i++) d2 += (m->x[3 * c[a] + i] - xc[i]) * (m->x[3 * c[a] + i] - xc[i]);
        if (d2 > r2) r2 = d2;
      }
      s->hex_size[e] = sqrt(r2);
    }
  }
  if (s->opt->method == FF_METHOD_BFGS) {
    s->max_upd = s->opt->max_updates > 0 ? s->opt->max_updates : 12;
    FF_CALLOC(ctx, s->bs, (size_t)s->max_upd * s->n);
    FF_CALLOC(ctx, s->by, (size_t)s->max_upd * s->n);
    FF_CALLOC(ctx, s->brho, 2 * (size_t)s->max_upd);
    FF_CALLOC(ctx, s->Rold, s->n);
  }
cleanup:
  return err;
}

/* Fixed dofs, prescribed values and loads of step `step` (from the end of the previous one). */
static void step_setup(solver_state *s, const ff_step *sp, const unsigned char *orphan) {
  const ff_model *m = s->m;
  memset(s->fixed, 0, (size_t)s->n);
  memcpy(s->f0, s->f1, sizeof(double) * (size_t)s->n);
  memset(s->f1, 0, sizeof(double) * (size_t)s->n);
  for (int i = 0; i < m->nnode; i++)
    if (orphan[i]) s->fixed[3 * i] = s->fixed[3 * i + 1] = s->fixed[3 * i + 2] = 1;
  for (int d = 0; d < s->n; d++) s->ubar0[d] = s->ubar1[d] = s->u[d];
  for (int q = 0; q < sp->nbc; q++) {
    int d = 3 * sp->bc[q].node + sp->bc[q].dof;
    s->fixed[d] = 1;
    s->ubar1[d] = sp->bc[q].value;
  }
  for (int q = 0; q < sp->nload; q++) s->f1[3 * sp->load[q].node + sp->load[q].dof] += sp->load[q].value;
  s->st->nfree = 0;
  for (int d = 0; d < s->n; d++) s->st->nfree += !s->fixed[d];
}

static int fill_result(solver_state *s, ff_result *r, int nlgeom, int step, int inc, double time) {
  double energy;
  const double period = s->m->step[step].period > 0 ? s->m->step[step].period : 1.0;
  s->lam_eval = time / period; /* the state filled (after a cut-back, not the attempt's) */
  memcpy(r->u, s->u, sizeof(double) * (size_t)s->n);
  if (r->fc) {
    memset(r->fc, 0, 3 * sizeof(double) * (size_t)r->nnode);
    memset(r->contact_area, 0, sizeof(double) * (size_t)r->nnode);
    memset(r->contact_state, 0, (size_t)r->nnode);
  }
  int rc = ff_solver_assemble(s, s->u, nlgeom, 0, NULL, r, &energy);
  if (rc != FF_OK) return ff_error(s->ctx, FF_ERR_INTERNAL, __FILE__, __LINE__, "converged state fails to evaluate");
  for (int d = 0; d < s->n; d++) r->rf[d] = s->fixed[d] ? s->fint[d] - s->fext[d] : 0.0;
  for (int e = 0; e < r->nhex; e++)
    ff_stress_invariants(r->hex_stress + 6 * (size_t)e, &r->hex_vm[e], r->hex_principal + 3 * (size_t)e);
  int over = 0;
  for (int q = 0; q < r->nrod; q++) over += (r->rod_flags[q] & FF_ROD_OVERSTRETCHED) != 0;
  s->st->overstretched_rods = over;
  r->step = step;
  r->increment = inc;
  r->time = time;
  return FF_OK;
}

/* ---- increment control -------------------------------------------------------------------- */

static int log_increment(ff_solve_stats *st, int *cap, int step, double time, int iters, int cuts, ff_ctx *ctx) {
  int err = FF_OK;
  if (st->nincrements >= *cap) {
    *cap = *cap ? 2 * *cap : 64;
    ff_increment_log *p = realloc(st->inc, sizeof(*p) * (size_t)*cap);
    FF_CHECK(ctx, p != NULL, FF_ERR_MEMORY, "out of memory (increment log)");
    st->inc = p;
  }
  st->inc[st->nincrements++] = (ff_increment_log){step, time, iters, cuts};
cleanup:
  return err;
}

static const char *attempt_name(attempt_result ar) {
  return ar == ATT_DIVERGED ? "residual diverged"
         : ar == ATT_ITERLIMIT ? "iteration limit reached"
         : ar == ATT_INVERTED ? "element inverted"
         : ar == ATT_SINGULAR ? "singular tangent"
                              : "NaN in the solution";
}

/* The reason a step ends with when it can be cut back no further. */
static ff_reason final_reason(attempt_result ar, int exhausted) {
  switch (ar) {
    case ATT_INVERTED: return FF_REASON_INVERTED_ELEMENT;
    case ATT_SINGULAR: return FF_REASON_SINGULAR_TANGENT;
    case ATT_DIVERGED: return exhausted ? FF_REASON_STEP_TOO_SMALL : FF_REASON_DIVERGED;
    case ATT_ITERLIMIT: return exhausted ? FF_REASON_STEP_TOO_SMALL : FF_REASON_ITERATION_LIMIT;
    default: return exhausted ? FF_REASON_STEP_TOO_SMALL : FF_REASON_NAN;
  }
}

/* One attempt at the increment to lam1; BFGS that fails is retried by full Newton first. */
#define NEWTON_HOLD 4
static attempt_result attempt(solver_state *s, int step, int incr, double lam1, int nlgeom, int max_iter,
                              const double *extrap, int *iters, int *err) {
  /* A linear step is solved in one Newton iteration, unless contact makes it nonlinear. */
  int method = nlgeom || s->m->ncontact ? s->opt->method : FF_METHOD_NEWTON;
  if (s->newton_hold > 0) method = FF_METHOD_NEWTON, s->newton_hold--;
  attempt_result ar = ff_newton_increment(s, step, incr, lam1, nlgeom, max_iter, extrap, method, iters, err);
  if (method == FF_METHOD_BFGS && !*err && (ar == ATT_ITERLIMIT || ar == ATT_DIVERGED || ar == ATT_NAN)) {
    /* Quasi-Newton can fail where full Newton converges (a strongly nonlinear increment):
     * retry the increment with full Newton before cutting it back. */
    ff_log(s->ctx, FF_LOG_INFO,
           "step %d increment %d (load factor %.4g): BFGS did not converge in %d iterations; retrying with full Newton",
           step + 1, incr, lam1, *iters);
    memcpy(s->u, s->u_n, sizeof(double) * (size_t)s->n);
    s->st->nretries++;
    ar = ff_newton_increment(s, step, incr, lam1, nlgeom, max_iter, extrap, FF_METHOD_NEWTON, iters, err);
    /* Where Newton did what BFGS could not, the next increments go to Newton at once (a stretch
     * of the load path where quasi-Newton updates do not capture the tangent, as when the
     * contact patch's stick and slip keep changing), and they can then count as easy and grow. */
    if (ar == ATT_OK) s->newton_hold = NEWTON_HOLD;
  }
  return ar;
}

#define PATH_HOLD 4

/* An attempt converged: its state is the accepted one (the boundary terms' history committed),
 * and what the load path carries to the next increment follows it. */
static void accept_state(solver_state *s, int nlgeom) {
  ff_system_commit(&s->S, s->m, s->u, nlgeom);
  s->fnorm_committed = s->fnorm_trial;
  if (s->path_hold > 0) s->path_hold--;
  s->carry_augment = s->carry_next;
}

/* A rejected attempt: what the boundary terms make of the failed state added to the detail, the
 * last converged state restored, the cut-back counted and logged (`what`: the load factor or
 * the release tried). Returns the attempt's name. */
static const char *reject(solver_state *s, int step, int incr, const char *what, attempt_result ar) {
  if (s->m->ncontact) {
    char note[512];
    ff_system_diagnose(&s->S, note, sizeof(note));
    if (note[0]) {
      size_t len = strlen(s->detail);
      snprintf(s->detail + len, sizeof(s->detail) - len, "%s%s", len ? "; " : "", note);
    }
  }
  memcpy(s->u, s->u_n, sizeof(double) * (size_t)s->n);
  s->st->ncutbacks++;
  /* Where the load path is hard, the increments that follow converge every round (newton.c,
   * `augmented`): a state left with its multipliers and sets one round behind can be what made
   * the next increment fail. */
  s->path_hold = PATH_HOLD;
  const char *why = attempt_name(ar);
  ff_log(s->ctx, FF_LOG_WARN, "step %d increment %d (%s): %s%s%s; cutting back", step + 1, incr, what, why,
         s->detail[0] ? ": " : "", s->detail);
  ff_error_clear(s->ctx);
  return why;
}

/* ---- Friction release ----------------------------------------------------------------------
 * The loads of a step are ramped with every node in contact sticking to its plane; then, at the
 * full load, the friction law is brought in by increments of a release r: from r = 0 (the
 * sticking state) to r = 1 (Coulomb's law), the slip bounds at r in (0, 1) a multiple of
 * Coulomb's (FF_RELEASE_MAX^(1 - r), term.h), the friction coefficient brought down from 16 mu.
 * The first increment tries the whole release at once (it is all most states need); one that
 * does not converge is cut back like a load increment, and an easy one lets the next grow. A
 * release that cannot be cut back further ends the step unconverged with the last released
 * state kept, and the message says how far it got. */
#define RELEASE_MIN 1.0 / 64
static int release_friction(solver_state *s, int step, int ninc, ff_result *r, int *cap_inc, int *result_current) {
  int err = FF_OK;
  const ff_model *m = s->m;
  const ff_solver_options *o = s->opt;
  ff_solve_stats *st = s->st;
  ff_ctx *ctx = s->ctx;
  const ff_step *sp = &m->step[step];
  const int max_iter = sp->max_iter > 0 ? sp->max_iter : 25, max_inc = sp->max_inc > 0 ? sp->max_inc : 100;
  const double period = sp->period > 0 ? sp->period : 1.0;
  double rcur = 0, dr = 1.0;
  int cut_here = 0;
  while (rcur < 1.0) {
    if (ninc >= max_inc) {
      st->reason = FF_REASON_INCREMENT_LIMIT;
      snprintf(st->message, sizeof(st->message), "step %d needed more than %d increments (INC=) to release friction",
               step + 1, max_inc);
      break;
    }
    const double r1 = fmin(1.0, rcur + dr);
    memcpy(s->u_n, s->u, sizeof(double) * (size_t)s->n);
    s->release = r1;
    s->last_increment = r1 >= 1.0;
    int iters, aerr, nretry0 = st->nretries;
    *result_current = 0;
    attempt_result ar = attempt(s, step, ninc + 1, 1.0, 1, max_iter, NULL, &iters, &aerr);
    if (aerr && aerr != FF_ERR_NUMERIC) return aerr;
    if (ar == ATT_OK) {
      accept_state(s, 1);
      s->release_committed = rcur = r1;
      ninc++;
      FF_TRY(log_increment(st, cap_inc, step, period, iters, cut_here, ctx));
      ff_log(ctx, FF_LOG_INFO, "step %d increment %d: friction released to %.4g (slip bounds %.3g times Coulomb's)",
             step + 1, ninc, rcur, ff_release_bound(rcur));
      cut_here = 0;
      if (o->increment_done) {
        FF_TRY(fill_result(s, r, 1, step, ninc, period));
        *result_current = 1;
        FF_TRY(o->increment_done(o->increment_data, m, r, rcur >= 1.0));
      }
      const int easy = st->nretries == nretry0 && s->round_iter_max <= 3 * o->easy_iter;
      if (easy) dr = fmin(2 * dr, 1.0);
      continue;
    }
    char what[64];
    snprintf(what, sizeof(what), "friction release %.4g", r1);
    const char *why = reject(s, step, ninc + 1, what, ar);
    cut_here++;
    dr *= o->cutback > 0 && o->cutback < 1 ? fmax(o->cutback, 0.5) : 0.5;
    if (dr < RELEASE_MIN) {
      st->reason = final_reason(ar, 1);
      snprintf(st->message, sizeof(st->message),
               "step %d at full load: friction released only to %.4g (slip bounds %.3g times Coulomb's): %s%s%s%s; "
               "the next release increment %.3g would be below the minimum %.3g",
               step + 1, rcur, ff_release_bound(rcur), why, s->detail[0] ? " (" : "", s->detail,
               s->detail[0] ? ")" : "", dr, RELEASE_MIN);
      break;
    }
  }
  s->release = s->release_committed;
cleanup:
  return err;
}

/* The increments of one step: grow after easy ones, cut back on failure. *result_current tells
 * whether r holds the current state (the callback filled it). */
static int solve_step(solver_state *s, int step, ff_result *r, int *cap_inc, int *result_current) {
  int err = FF_OK;
  const ff_model *m = s->m;
  const ff_step *sp = &m->step[step];
  const ff_solver_options *o = s->opt;
  ff_solve_stats *st = s->st;
  ff_ctx *ctx = s->ctx;
  const int nlgeom = sp->nlgeom;
  double period = sp->period > 0 ? sp->period : 1.0;
  double dt = nlgeom ? (sp->dt0 > 0 ? sp->dt0 : period) : period;
  double dtmin = nlgeom ? (sp->dtmin > 0 ? sp->dtmin : 1e-5 * period) : period;
  double dtmax = sp->dtmax > 0 ? sp->dtmax : period;
  if (dt > dtmax) dt = dtmax;
  int max_iter = sp->max_iter > 0 ? sp->max_iter : 25;
  int max_inc = sp->max_inc > 0 ? sp->max_inc : 100;
  double tcur = 0, dt_prev = 0;
  int ninc = 0, cut_here = 0;
  /* Friction is released after the ramp (below), the loads ramped with the skin sticking, unless
   * the step has friction act along the ramp. */
  int release = 0;
  for (int k = 0; k < m->ncontact; k++) release |= m->contact[k].mu > 0;
  /* (A linear step has one increment: it enforces the friction law at once.) */
  s->release = s->release_committed = release && !nlgeom ? 1.0 : 0.0;
  /* Along the ramp, friction acts from the second increment on: the first one finds the contact
   * patch (the body comes down onto the plane) with the skin sticking, and the next lets go the
   * little tangential force that left beyond Coulomb's bound at 1 % of the load. */
  const int ramp = release && nlgeom && sp->friction_ramp;
  release = release && nlgeom && !sp->friction_ramp;
  while (tcur < period * (1 - 1e-12)) {
    if (ninc >= max_inc) {
      st->reason = FF_REASON_INCREMENT_LIMIT;
      snprintf(st->message, sizeof(st->message), "step %d needed more than %d increments (INC=)", step + 1, max_inc);
      break;
    }
    if (dt > period - tcur) dt = period - tcur;
    double lam1 = (tcur + dt) / period;
    memcpy(s->u_n, s->u, sizeof(double) * (size_t)s->n);
    /* Linear extrapolation of the last increment of this step (Abaqus' default); with contact
     * not from the step's first increment, which brings the body down onto the plane, a motion
     * the load does not scale (initial contact at h = 2: the extrapolated start pushed the foot
     * into the ground with a residual of 8e8 N, and the increment cut back after 25 iterations
     * of full Newton; the stance at h = 4: 790 -> 841 factorisations, 272.5 -> 265.1 s). */
    int use_extrap = nlgeom && o->extrapolate && ninc > (s->m->ncontact > 0) && dt_prev > 0;
    if (use_extrap)
      for (int d = 0; d < s->n; d++) s->extrap[d] = (dt / dt_prev) * (s->u[d] - s->u_prev[d]);
    int iters, aerr, nretry0 = st->nretries;
    *result_current = 0;
    s->last_increment = tcur + dt >= period * (1 - 1e-12) && !release;
    attempt_result ar = attempt(s, step, ninc + 1, lam1, nlgeom, max_iter, use_extrap ? s->extrap : NULL, &iters, &aerr);
    if (aerr && aerr != FF_ERR_NUMERIC) return aerr;
    if (ar == ATT_OK) {
      accept_state(s, nlgeom);
      if (ramp) s->release = s->release_committed = 1.0;
      memcpy(s->u_prev, s->u_n, sizeof(double) * (size_t)s->n);
      dt_prev = dt;
      tcur += dt;
      ninc++;
      FF_TRY(log_increment(st, cap_inc, step, tcur, iters, cut_here, ctx));
      cut_here = 0;
      int last = tcur >= period * (1 - 1e-12) && !release;
      if (o->increment_done) {
        FF_TRY(fill_result(s, r, nlgeom, step, ninc, tcur));
        *result_current = 1;
        FF_TRY(o->increment_done(o->increment_data, m, r, last));
      }
      /* Easy: few iterations, or under BFGS few factorisations (its iterations are cheap), in
       * every round of the increment. The rounds that follow an augmentation are not added up:
       * they re-balance a changed active set or moved multipliers, which a smaller increment
       * does not spare (on midstance at h = 4 the total of 6 to 8 rounds never fell below 15,
       * and the increment stayed at dt0 for the whole load). An increment that BFGS could not
       * do and full Newton redid is not easy. */
      const int ri = s->round_iter_max, rf = s->round_fresh_max;
      int easy = st->nretries == nretry0 &&
                 (ri <= o->easy_iter ||
                  (o->method == FF_METHOD_BFGS && (nlgeom || m->ncontact) && rf <= 2 && ri <= 3 * o->easy_iter));
      if (!sp->direct && easy) dt = fmin(dt * o->grow, dtmax);
      continue;
    }
    /* Rejected: say what the boundary terms make of the failed state, restore the last converged
     * state and cut back. */
    char what[64];
    snprintf(what, sizeof(what), "load factor %.4g", lam1);
    const char *why = reject(s, step, ninc + 1, what, ar);
    cut_here++;
    double ndt = dt * o->cutback;
    if (sp->direct || !nlgeom || ndt < dtmin) {
      /* No further cut-back: a fixed-increment or linear step, or the minimum increment. */
      int exhausted = !sp->direct && nlgeom;
      st->reason = final_reason(ar, exhausted);
      snprintf(st->message, sizeof(st->message), "step %d at load factor %.6g: %s%s%s%s", step + 1, tcur / period, why,
               s->detail[0] ? " (" : "", s->detail, s->detail[0] ? ")" : "");
      if (exhausted)
        snprintf(st->message + strlen(st->message), sizeof(st->message) - strlen(st->message),
                 "; the next increment %.3g would be below the minimum %.3g", ndt, dtmin);
      break;
    }
    dt = ndt;
  }
  if (release && tcur >= period * (1 - 1e-12) && st->reason == FF_REASON_CONVERGED)
    FF_TRY(release_friction(s, step, ninc, r, cap_inc, result_current));
cleanup:
  return err;
}

/* ---- the solve ---------------------------------------------------------------------------- */

int ff_solve(const ff_model *m, const ff_solver_options *opt_in, ff_result *r, ff_solve_stats *st, ff_ctx *ctx) {
  int err = FF_OK;
  ff_solver_options opt_default;
  unsigned char *orphan = NULL;
  if (!opt_in) {
    ff_solver_options_default(&opt_default);
    opt_in = &opt_default;
  }
  solver_state s;
  memset(&s, 0, sizeof(s));
  memset(st, 0, sizeof(*st));
  s.m = m;
  s.opt = opt_in;
  s.st = st;
  s.ctx = ctx;
  s.t0 = ff_wtime();
  s.n = 3 * m->nnode;
  st->nthreads = opt_in->nthreads > 0 ? opt_in->nthreads : omp_get_max_threads();
  st->ndof = s.n;
  int cap_inc = 0, result_current = 0; /* r holds the current state s.u with its stresses */

  FF_TRY(check_model(m, ctx));
  FF_TRY(state_alloc(&s, ctx));
  double t = ff_wtime();
  FF_TRY(ff_system_create(m, &s.S, ctx));
  FF_TRY(ff_linsol_create_by_name(opt_in->linear_solver, FF_LINSOL_UPPER, s.n, s.S.colptr, s.S.rowind, &s.ls, ctx));
  st->t_setup = ff_wtime() - t;
  {
    const ff_linsol_stats *ls = ff_linsol_get_stats(s.ls);
    st->nnz_factor = ls->nnz_factor;
    st->flops_factor = ls->flops;
    st->ordering = ls->ordering;
  }

  /* Nodes that belong to no element carry no stiffness: fix them (they stay where they are). */
  FF_CALLOC(ctx, orphan, m->nnode);
  for (int i = 0; i < m->nnode; i++) orphan[i] = 1;
  for (int e = 0; e < 8 * m->nhex; e++) orphan[m->hex[e]] = 0;
  for (int e = 0; e < 2 * m->nrod; e++) orphan[m->rod[e]] = 0;

  /* Fixed dofs get identity rows scaled by the mean diagonal of the free dofs (diag_fixed <= 0
   * asks the assembly to compute it), which keeps the matrix well conditioned. */
  s.diag_fixed = 0.0;

  st->reason = FF_REASON_CONVERGED;
  for (int step = 0; step < m->nstep && st->reason == FF_REASON_CONVERGED; step++) {
    step_setup(&s, &m->step[step], orphan);
    FF_TRY(check_rigid_modes(&s, ctx));
    FF_TRY(solve_step(&s, step, r, &cap_inc, &result_current));
    if (st->reason == FF_REASON_CONVERGED) st->nsteps_done++;
  }
  st->contact_changes = ff_system_counter(&s.S);
  st->converged = st->reason == FF_REASON_CONVERGED;
  if (st->converged) snprintf(st->message, sizeof(st->message), "all %d steps converged", m->nstep);
  /* The result holds the last converged state (already, if the callback's result is of the
   * state the solve ended in). */
  if (!result_current) {
    ff_system_begin_increment(&s.S, 1.0, s.release_committed); /* boundary terms back to the last accepted state */
    int last_step = st->nincrements ? st->inc[st->nincrements - 1].step : 0, inc_in_step = 0;
    for (int q = 0; q < st->nincrements; q++) inc_in_step += st->inc[q].step == last_step;
    FF_TRY(fill_result(&s, r, m->step[last_step].nlgeom, last_step, inc_in_step,
                       st->nincrements ? st->inc[st->nincrements - 1].time : 0.0));
  }

cleanup:
  if (s.ls) {
    const ff_linsol_stats *ls = ff_linsol_get_stats(s.ls);
    st->t_factor = ls->t_factor;
    st->t_solve = ls->t_solve;
  }
  st->t_total = ff_wtime() - s.t0;
  free(orphan);
  state_free(&s);
  return err;
}
