/* Contributions to the residual and the tangent: the terms the assembly adds up.
 *
 * A term is a const ops table and its data, as materials are (STYLE.md: plug-ins by table). It
 * owns a number of blocks, each acting on a short list of nodes (a hex8 on its 8 corners, a rod
 * on its 2 ends, a contact node on itself, a coupling on its whole node set), and evaluates a
 * block's internal force fe[3k] and tangent Ke[3k x 3k] (row-major, node-major dofs) at a state.
 * The assembly builds the sparsity pattern and each block's scatter map from the node lists
 * once, evaluates the blocks of parallel terms concurrently into buffers and scatters every
 * block serially in a fixed order, so that sums do not depend on the thread count.
 *
 * Element kinds (hex8, rod2) are terms; so are boundary terms: the rigid-plane contact and the
 * rotational coupling (src/contact/). Boundary terms may keep history (friction anchors,
 * augmented Lagrangian multipliers): the solver tells them when an increment starts, when a
 * state has converged (augment: update multipliers, maybe ask for more iterations) and when it is
 * accepted (commit). A term with no history leaves those hooks NULL. */
#ifndef FF_TERM_H
#define FF_TERM_H

#include <math.h>

#include "footfe/model.h"
#include "footfe/result.h"

enum { FF_AUGMENT_FORCES = 1, FF_AUGMENT_TANGENT = 2 }; /* augment's answers, below */

/* What a term sees when it evaluates. */
typedef struct ff_term_state {
  const ff_model *m;
  const double *u;        /* 3*nnode displacement */
  int nlgeom;
  int want_K;             /* Ke wanted (also for a prescribed-displacement predictor) */
  int want_post;          /* per-block results wanted (ff_result fields), written by post() */
  const double *diag_elem;/* 3*nnode: the tangent's diagonal from the element terms of the current
                             assembly (NULL unless want_K); boundary terms size penalties with it */
  double load;            /* the step's load factor at this state (cables scale with it) */
} ff_term_state;

/* Friction release (begin_increment below): the slip bounds' multiple of Coulomb's at release r,
 * FF_RELEASE_MAX^(1 - r) in (0, 1), 1 from r = 1 on. */
#define FF_RELEASE_MAX 16.0
static inline double ff_release_bound(double r) { return r < 1 ? pow(FF_RELEASE_MAX, 1.0 - r) : 1.0; }

typedef struct ff_term_ops {
  const char *name;
  int parallel;  /* 1: blocks may be evaluated concurrently (no shared writes) */
  int element;   /* 1: an element kind (its tangent enters diag_elem), 0: a boundary term */
  /* Nodes of block b into nodes[] (at most max_nodes); returns their count. */
  int (*nodes)(const void *data, int b, int *nodes);
  /* Force fe[3k] (added to the internal force) and, if s->want_K, Ke[(3k)^2] of block b; *energy
   * (stored energy of the block, N mm). Returns FF_OK or FF_ERR_NUMERIC (state cannot be
   * evaluated: an inverted element). With s->want_post the block's results go to r (may be NULL). */
  int (*eval)(void *data, int b, const ff_term_state *s, double *fe, double *Ke, double *energy, ff_result *r);
  /* Optional hooks for terms with history. */
  /* A new increment starts from the last commit; the applied loads are load_ratio times those of
   * the last accepted state (multipliers may be scaled by it as a prediction). release: 0 while
   * the loads are ramped (a contact's friction holds: every node in contact sticks); in (0, 1]
   * in the increments that follow at the full load, where the friction law is enforced with its
   * slip bounds brought down from a multiple of Coulomb's at small release to Coulomb's at 1
   * (solve.c, "Friction release"; plane.c). */
  void (*begin_increment)(void *data, double load_ratio, double release);
  /* At a converged state u: update multipliers or active sets; returns 0 if the term is
   * satisfied, FF_AUGMENT_FORCES if another round of iterations is needed and only the forces
   * have moved (the tangent holds), FF_AUGMENT_TANGENT if the tangent has changed too (a rod let
   * go slack); *measure gets the term's violation (the largest penetration in mm) for the
   * progress report. */
  int (*augment)(void *data, const ff_term_state *s, double *measure);
  /* At a converged state u, without changing anything: how far the term's active sets are from
   * right, as the force their wrong holds misplace over the term's total force (a contact node
   * held open inside the plane, one held closed that pulls, a stick beyond its bound); 0 if
   * they are right. The load path's single rounds (newton.c) go on while this is large. May be
   * NULL (0). */
  double (*violation)(void *data, const ff_term_state *s);
  void (*commit)(void *data, const ff_term_state *s); /* the converged state is accepted */
  /* Term-level results at state s (contact forces, coupling moments) into r. */
  void (*post)(void *data, const ff_term_state *s, ff_result *r);
  /* Counters for the solve statistics (may be NULL): e.g. active-set changes. */
  int (*counter)(const void *data);
  /* Why the last evaluated state may have no equilibrium, for a failed increment's message (may
   * be NULL): writes a sentence into buf (size n) or nothing; returns its length. */
  int (*diagnose)(const void *data, char *buf, size_t n);
  void (*destroy)(void *data);
} ff_term_ops;

typedef struct ff_term {
  const ff_term_ops *ops;
  void *data;
  int nblock;
  int max_nodes;  /* largest block */
} ff_term;

/* The element kinds of a model (src/assembly/elements.c). */
int ff_term_hex8(const ff_model *m, ff_term *t, ff_ctx *ctx);
int ff_term_rod2(const ff_model *m, ff_term *t, ff_ctx *ctx);
/* Boundary terms (src/contact/). */
int ff_term_contact_plane(const ff_model *m, int k, ff_term *t, ff_ctx *ctx);
int ff_term_coupling(const ff_model *m, int k, ff_term *t, ff_ctx *ctx);
int ff_term_cables(const ff_model *m, ff_term *t, ff_ctx *ctx);

#endif
