/* Unilateral contact of a node set with a rigid plane, with Coulomb friction (docs/contact.md).
 *
 * Node i of the set, at x = X + u, has the gap g = (x - p).n to the plane (p a point of it, n its
 * unit normal towards the body). Normal force, penalty with an augmented Lagrangian multiplier
 * lam_bar (Simo & Laursen 1992, "An augmented Lagrangian treatment of contact problems involving
 * friction", Comput. Struct. 42: 97-116):
 *   lam = max(0, lam_bar - k g),  force on the body lam n,
 * k = kappa * n.D_i.n with D_i the diagonal 3x3 of the body's own tangent at the node (its element
 * terms at the first tangent of the increment), so that the penalty is kappa times as stiff as the
 * body there whatever its material and state.
 * Friction by return mapping on an elastic stick law (Wriggers, Computational Contact Mechanics,
 * 2nd ed., sec. 5.2) with the slip bound taken from the multiplier, b = mu lam_bar, as in the
 * augmented Lagrangian treatment of Laursen & Simo (1993): with P = I - n n and the node's position
 * x_n and tangential force t_n at the last accepted state,
 *   t_tr = t_n - k_t P (x - x_n);  stick if |t_tr| <= b (t = t_tr), else slip t = b t_tr/|t_tr|,
 * k_t = mu lam_bar / s_el at the increment's start, s_el the elastic slip allowed (the plane's
 * elastic_slip, else 0.005 of the node's size, Abaqus' default), so that stick and slip part at
 * about the same small slip whatever the load; a node whose multiplier is still 0 sticks, with
 * k_t = k, and one held closed whose multiplier pulls has no friction. Within one round of Newton
 * iterations the bound is fixed, so the friction law is Tresca's and its consistent tangent is
 * symmetric: normal k n n; stick k_t P; slip b k_t / |t_tr| (P - tau tau), tau = t_tr/|t_tr|.
 * After Newton has converged, lam_bar <- lam (augmentation) and a new round starts, until the
 * largest penetration of a loaded node is below gap_tol and lam_bar has stopped moving (by less
 * than friction_tol, 1e-2 by default, of the total normal force, summed over the nodes): then the
 * bound is mu lam, Coulomb's law, to that tolerance. The symmetric factorisation is kept; the
 * price is a round or two more where nodes slip.
 * Active set: within a round each node is held closed (lam = lam_bar - k g, whatever its sign)
 * or open (no force), so that the iterations see a smooth problem and converge at Newton's rate;
 * at the round's end a held-closed node pulling on the plane (lam < 0) opens and a held-open
 * node inside it (lam_bar - k g > 0) closes, and another round follows. A node that has changed
 * FLIPS_FREEZE times in an increment is held closed for the rest of the increment (its last
 * change closes it, or it stays closed), so that a node at the edge of the contact patch cannot
 * make the rounds cycle (left to the law max(0, ...) at every iteration instead, such a node makes
 * Newton itself cycle between two states); what the frozen nodes leave (a slight pull) footfe
 * run counts and reports (ff_run_ground_pull). The multipliers of the other nodes are augmented in
 * the same round as the set's changes (plane_augment).
 * Friction's active set: a node that stuck at the last accepted state is held sticking through
 * the rounds (t = t_tr even beyond the bound) until a round's end finds its trial force beyond
 * the bound; from then on in the increment it follows the return mapping above. The stick-to-slip
 * kink at every iteration made full Newton crawl along shortened steps where hundreds of skin
 * nodes cross it (midstance at h = 4 with the load path's rounds: the early increments took 10 to
 * 17 factorisations each without the hold, 2 to 9 with it; docs/contact.md). A slipping node is
 * not held slipping: a reversal of its slip by one elastic slip (about 0.02 mm) would take its
 * trial force through zero, where the held slip force jumps. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "assembly/term.h"

typedef struct plane {
  const ff_model *m;
  ff_ctx *ctx;        /* for the rounds' debug lines */
  const ff_contact_plane *cp;
  int n;              /* candidate nodes */
  const int *node;    /* the set's node indices */
  double p[3], nrm[3];
  double kappa, gap_tol, mu;
  double friction_tol;/* ff_contact_plane.friction_tol, or FRICTION_TOL */
  double close_within;/* ff_contact_plane.close_within (mm) */
  int stick_first;    /* each increment's first round sticks (ff_contact_plane.stick_first) */
  double *k;          /* n: penalty stiffness (N/mm) */
  double *slip;       /* n: elastic slip allowed before a node slides (mm): SLIP_FRACTION of its size */
  double *kt;         /* n: stick stiffness of the friction rounds (N/mm), 0: the normal penalty */
  int friction_rounds;/* the friction law is enforced in this increment (else the skin sticks) */
  double cap_factor;  /* the slip bounds' multiple of Coulomb's in this increment (1 at full release) */
  int coulomb;        /* friction enforced in this increment: slip bounds from the multipliers */
  double *lam_bar;    /* n: multiplier of the current increment (N) */
  double *lam_c;      /* n: multiplier at the last accepted state */
  double *xt;         /* 3n: position at the last accepted state */
  double *tt;         /* 3n: tangential force at the last accepted state (N) */
  unsigned char *state_c; /* n: FF_CONTACT_* at the last accepted state */
  unsigned char *mode;    /* n: NODE_* in this round (the active set) */
  unsigned char *flips;   /* n: active-set changes in this increment */
  unsigned char *fmode;   /* n: FRIC_* in this increment (the friction active set) */
  int *face;          /* 4 per face: skin quads with every corner in the set, as set positions */
  int nface;
  int penalty_pending;/* size k at the next tangent assembly */
  int have_k;
  int changes;        /* nodes whose state changed between accepted states */
  int nactive, nslip; /* at the last assembly: nodes in contact, of which slipping */
} plane;

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* A node's hold in the active set; NODE_FREE (the law max(0, ...) at every evaluation) only
 * before the first increment sets the holds, e.g. for a tangent assembled at set-up. */
enum { NODE_FREE = 0, NODE_CLOSED = 1, NODE_OPEN = 2, NODE_FLIPPED = 4 /* within plane_augment only */ };
enum { FLIPS_FREEZE = 3 };
/* A closed node's friction hold: the return mapping at every evaluation, or held sticking. */
enum { FRIC_FREE = 0, FRIC_STICK = 1 };

/* What node j of the set does at state u: gap, normal force, tangential force, state, and
 * (if K) the 3x3 tangent of the body force's negative. */
typedef struct node_eval {
  double g, lam, t[3], tr_norm, cap;
  int state;
} node_eval;

static void eval_node(const plane *P, int j, const double *u, node_eval *e, double *K) {
  const int v = P->node[j];
  double x[3];
  for (int i = 0; i < 3; i++) x[i] = P->m->x[3 * v + i] + u[3 * v + i];
  double d[3] = {x[0] - P->p[0], x[1] - P->p[1], x[2] - P->p[2]};
  const double *n = P->nrm, k = P->k[j];
  e->g = dot3(d, n);
  e->lam = P->lam_bar[j] - k * e->g;
  memset(e->t, 0, sizeof(e->t));
  e->tr_norm = 0;
  e->cap = INFINITY;
  if (K) memset(K, 0, 9 * sizeof(double));
  /* Held open, or free and not pressed (a node exactly on the plane is in contact, with no force
   * yet); a node held closed keeps its (possibly negative) force. */
  if (P->mode[j] == NODE_OPEN || (P->mode[j] == NODE_FREE && !(e->lam >= 0))) {
    e->lam = 0;
    e->state = FF_CONTACT_OPEN;
    return;
  }
  if (K)
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) K[3 * a + b] = k * n[a] * n[b];
  e->state = FF_CONTACT_STICK;
  if (!(P->mu > 0)) {
    e->state = FF_CONTACT_SLIP;
    return;
  }
  const double lb = P->lam_bar[j];
  /* Trial tangential force from the last accepted state (an open node had no tangential force:
   * its tangential motion since then counts as stick until it slips). */
  double s[3], tr[3];
  for (int i = 0; i < 3; i++) s[i] = x[i] - P->xt[3 * j + i];
  double sn = dot3(s, n);
  /* Stick stiffness: the bound over the elastic slip allowed (a node not yet loaded sticks, with
   * the normal penalty). */
  const double kt = P->kt[j] > 0 ? P->kt[j] : k;
  for (int i = 0; i < 3; i++) tr[i] = P->tt[3 * j + i] - kt * (s[i] - sn * n[i]);
  /* The slip bound from the multiplier; a node that has none yet (it closed in this increment)
   * sticks until its first round's end gives it one; a node held closed whose multiplier pulls
   * (frozen after its changes) has no friction. */
  double trn = sqrt(dot3(tr, tr)), cap = !P->coulomb || lb == 0 ? INFINITY : lb > 0 ? P->cap_factor * P->mu * lb : 0.0;
  e->tr_norm = trn;
  e->cap = cap;
  /* A node held sticking (fmode) sticks whatever its trial force says, so that the iterations
   * see a smooth problem; a free one follows the return mapping. */
  const int slip = trn > cap && P->fmode[j] != FRIC_STICK;
  if (!slip) {
    memcpy(e->t, tr, sizeof(tr));
    if (K)
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) K[3 * a + b] += kt * ((a == b) - n[a] * n[b]);
    return;
  }
  e->state = FF_CONTACT_SLIP;
  double tau[3] = {tr[0] / trn, tr[1] / trn, tr[2] / trn};
  for (int i = 0; i < 3; i++) e->t[i] = cap * tau[i];
  if (K) {
    double c = cap * kt / trn;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) K[3 * a + b] += c * ((a == b) - n[a] * n[b] - tau[a] * tau[b]);
  }
}

/* Penalties from the body's diagonal (elements only): kappa n.D.n, with a floor of 1e-6 of the
 * largest, so that a node next to nothing stiff still gets some. */
static void size_penalty(plane *P, const double *diag) {
  double kmax = 0;
  for (int j = 0; j < P->n; j++) {
    const int v = P->node[j];
    double kd = 0;
    for (int i = 0; i < 3; i++) kd += P->nrm[i] * P->nrm[i] * fabs(diag[3 * v + i]);
    P->k[j] = P->kappa * kd;
    if (P->k[j] > kmax) kmax = P->k[j];
  }
  for (int j = 0; j < P->n; j++)
    if (P->k[j] < 1e-6 * kmax) P->k[j] = 1e-6 * kmax;
  if (!(kmax > 0))
    for (int j = 0; j < P->n; j++) P->k[j] = 1.0;
  P->have_k = 1;
  P->penalty_pending = 0;
}

static int plane_nodes(const void *data, int b, int *nodes) {
  const plane *P = data;
  nodes[0] = P->node[b];
  return 1;
}

static int plane_eval(void *data, int b, const ff_term_state *s, double *fe, double *Ke, double *energy,
                      ff_result *r) {
  (void)r;
  plane *P = data;
  if (b == 0 && s->want_K && s->diag_elem && (P->penalty_pending || !P->have_k)) size_penalty(P, s->diag_elem);
  if (!P->have_k) { /* residual before any tangent: no contact force yet */
    memset(fe, 0, 3 * sizeof(double));
    if (s->want_K) memset(Ke, 0, 9 * sizeof(double));
    *energy = 0;
    return FF_OK;
  }
  node_eval e;
  eval_node(P, b, s->u, &e, s->want_K ? Ke : NULL);
  if (b == 0) P->nactive = P->nslip = 0;
  P->nactive += e.lam > 0;
  P->nslip += e.lam > 0 && e.state == FF_CONTACT_SLIP;
  for (int i = 0; i < 3; i++) fe[i] = -(e.lam * P->nrm[i] + e.t[i]);
  *energy = e.state != FF_CONTACT_OPEN ? 0.5 * e.lam * e.lam / P->k[b] : 0.0;
  return FF_OK;
}

/* Friction enforced from here on in the increment: the slip bounds mu lam_bar and the stick
 * stiffnesses k_t = mu lam_bar / s_el from the current multipliers (the normal penalty where a
 * node has none yet), kept through the rounds that follow. */
static void coulomb_on(plane *P) {
  P->coulomb = 1;
  for (int j = 0; j < P->n; j++)
    P->kt[j] = P->lam_bar[j] > 0 ? P->cap_factor * P->mu * P->lam_bar[j] / P->slip[j] : 0.0;
}

/* The increment's multipliers are the accepted ones scaled with the loads (a prediction of where
 * the augmentation will take them under proportional loading); with friction enforced, the slip
 * bounds and the stick stiffnesses k_t = mu lam_bar / s_el follow from them at once and are kept
 * through the increment's rounds, so that a round moves only the bounds. */
static void plane_begin_increment(void *data, double load_ratio, double release) {
  plane *P = data;
  const double r = isfinite(load_ratio) && load_ratio > 0 ? load_ratio : 1.0;
  /* With nothing in contact at the last accepted state (the first increment, or a body lifted
   * off), a foot set on the plane at its lowest node would fall through the first iterations
   * onto it (a correction of tens of millimetres, shortened, then a round per ring of nodes that
   * closes): nodes within close_within of it start closed instead. */
  int touched = 0;
  for (int j = 0; j < P->n && !touched; j++) touched = P->state_c[j] != FF_CONTACT_OPEN;
  const double g_closed = touched ? 0.0 : P->close_within;
  for (int j = 0; j < P->n; j++) {
    P->lam_bar[j] = r * P->lam_c[j];
    P->kt[j] = 0.0; /* stick with the normal penalty until the friction rounds set it */
    /* The active set starts as the accepted state left it: closed where the node was in contact
     * or touched the plane (or, with nothing in contact, came within close_within of it). */
    const double g = (P->xt[3 * j] - P->p[0]) * P->nrm[0] + (P->xt[3 * j + 1] - P->p[1]) * P->nrm[1] +
                     (P->xt[3 * j + 2] - P->p[2]) * P->nrm[2];
    P->mode[j] = P->state_c[j] != FF_CONTACT_OPEN || g <= g_closed ? NODE_CLOSED : NODE_OPEN;
    P->flips[j] = 0;
    P->fmode[j] = P->state_c[j] == FF_CONTACT_SLIP ? FRIC_FREE : FRIC_STICK;
  }
  P->friction_rounds = release > 0;
  P->cap_factor = release > 0 ? ff_release_bound(release) : 1.0;
  P->coulomb = 0;
  P->penalty_pending = 1;
  if (P->friction_rounds && P->mu > 0 && !P->stick_first) coulomb_on(P);
}

/* Converged round: no node on the wrong side of its hold, penetration within gap_tol, and (with
 * friction) the multipliers, which set the slip bounds, moved in all by less than friction_tol of
 * the total normal force, so that the friction forces are within that share of Coulomb's. The
 * default, FRICTION_TOL: where the skin's shear and normal loads are coupled the rounds contract
 * slowly, each slip bound mu lam_bar moving the normal forces it comes from (push-off at h = 3:
 * by 0.82 to 0.9 a round, and at h = 2 its last increment did not settle in 20 rounds at 1e-3);
 * at 1e-2 its ground reaction differs by 0.33 N (0.1 %) from that at 3e-3.
 * Otherwise the nodes on the wrong side open or close, and in the same round the multipliers of
 * the others are augmented, lam_bar <- lam: at the edge of a patch that peels or spreads (the
 * friction release lets the skin relax) the set takes a round for every ring of nodes, and the
 * multipliers settle alongside instead of waiting for it. */
#define FRICTION_TOL 1e-2 /* default of friction_tol */
#define FRICTION_HOLD_TOL 1e-3 /* a held stick is wrong beyond this share of the bound */
#define GRAZE_TOL 1e-6         /* a frozen node's pull at most this share of the plane's force grazes it */
static int plane_augment(void *data, const ff_term_state *s, double *measure) {
  plane *P = data;
  if (!P->have_k) return 0;
  double worst = 0, dlam = 0, lsum = 0, total = 0;
  double dslip = 0, sexcess = 0; /* the debug line's: what moves at slipping nodes, sticks beyond the new bound */
  const int debug = P->ctx && P->ctx->verbosity >= FF_LOG_DEBUG;
  int changed = 0, nopen = 0, nclose = 0, nfree = 0, nfrozen = 0;
  for (int j = 0; j < P->n; j++) { /* the normal force the plane carries, for the grazing nodes below */
    node_eval e;
    eval_node(P, j, s->u, &e, NULL);
    if (e.lam > 0) total += e.lam;
  }
  for (int j = 0; j < P->n; j++) {
    node_eval e;
    eval_node(P, j, s->u, &e, NULL);
    const double lt = P->lam_bar[j] - P->k[j] * e.g;
    if (P->mode[j] == NODE_CLOSED && P->flips[j] + 1 >= FLIPS_FREEZE && P->flips[j] <= FLIPS_FREEZE && lt < 0 &&
        -lt <= GRAZE_TOL * total) {
      /* A node held closed that pulls by no more than GRAZE_TOL of the plane's force (the cases'
       * force tolerance) grazes the plane: it opens, even as its third change or frozen. Should it
       * then sink into the plane beyond gap_tol it closes for good (below), with its slight pull. */
      changed = 1, nopen++;
      P->flips[j] = FLIPS_FREEZE + 1;
      P->mode[j] = NODE_OPEN | NODE_FLIPPED;
      P->lam_bar[j] = 0.0;
      continue;
    }
    if (P->mode[j] == NODE_OPEN && P->flips[j] == FLIPS_FREEZE + 1 && -e.g > P->gap_tol) {
      changed = 1, nclose++;
      P->flips[j]++;
      P->mode[j] = NODE_CLOSED | NODE_FLIPPED;
      P->lam_bar[j] = 0.0;
      continue;
    }
    if (P->mode[j] != NODE_FREE && P->flips[j] < FLIPS_FREEZE) {
      const int wrong = (P->mode[j] == NODE_CLOSED && lt < 0) || (P->mode[j] == NODE_OPEN && lt > 0);
      /* The last change a node may make leaves it closed: frozen open it could sit inside the
       * ground with no force (push-off at h = 4: one node 0.034 mm in, an 89 N hole in the
       * balance), frozen closed it carries at most a slight pull, which is reported. */
      if (wrong && (++P->flips[j] < FLIPS_FREEZE || P->mode[j] == NODE_OPEN)) {
        changed = 1;
        if (P->mode[j] == NODE_CLOSED) nopen++;
        else nclose++;
        P->mode[j] = P->mode[j] == NODE_CLOSED ? NODE_OPEN : NODE_CLOSED;
        /* Opened: no force; closed: the penalty alone (lam_bar of an open node is 0) at first. */
        P->lam_bar[j] = 0.0;
        P->mode[j] |= NODE_FLIPPED;
        continue;
      }
      if (wrong) nfrozen++;
    }
    if ((P->mode[j] & NODE_CLOSED) && P->fmode[j] == FRIC_STICK && e.tr_norm > (1 + FRICTION_HOLD_TOL) * e.cap) {
      /* The friction hold: a node held sticking whose trial force is beyond the bound follows
       * the return mapping for the rest of the increment (so it changes at most once). */
      changed = 1, nfree++;
      P->fmode[j] = FRIC_FREE;
    }
    if (e.lam > 0 && fabs(e.g) > worst) worst = fabs(e.g);
    dlam += fabs(e.lam - P->lam_bar[j]);
    lsum += e.lam;
    if (debug) {
      const double cap_new = P->cap_factor * P->mu * fmax(e.lam, 0);
      if (e.state == FF_CONTACT_SLIP) dslip += fabs(e.lam - P->lam_bar[j]);
      else if (e.state == FF_CONTACT_STICK && e.tr_norm > cap_new) sexcess += e.tr_norm - cap_new;
    }
  }
  *measure = worst;
  const int friction = P->mu > 0 && P->friction_rounds;
  if (debug)
    ff_log(P->ctx, FF_LOG_DEBUG,
           "contact '%s' round: %d opened, %d closed, %d frozen on the wrong side, %d let slip; largest "
           "penetration %.3g mm (tolerance %.3g); multipliers moved %.3g of the normal force (%s%.0e), %.3g at "
           "slipping nodes; sticks beyond their bound by %.3g",
           P->cp->name ? P->cp->name : "contact", nopen, nclose, nfrozen, nfree, worst, P->gap_tol,
           lsum > 0 ? dlam / lsum : 0.0, friction && P->coulomb ? "tolerance " : "not tested, ", P->friction_tol,
           lsum > 0 ? dslip / lsum : 0.0, lsum > 0 ? sexcess / lsum : 0.0);
  if (!changed && worst <= P->gap_tol && (!friction || (P->coulomb && dlam <= P->friction_tol * lsum))) return 0;
  for (int j = 0; j < P->n; j++) {
    if (P->mode[j] & NODE_FLIPPED) {
      P->mode[j] &= (unsigned char)~NODE_FLIPPED;
      continue;
    }
    node_eval e;
    eval_node(P, j, s->u, &e, NULL);
    P->lam_bar[j] = e.lam;
  }
  if (friction && !P->coulomb) { /* stick_first: the first round has converged sticking */
    coulomb_on(P);
    return FF_AUGMENT_TANGENT;
  }
  return changed ? FF_AUGMENT_TANGENT : FF_AUGMENT_FORCES;
}

/* The force the wrong holds misplace: |lam_bar - k g| of a node held open inside the plane or
 * held closed pulling, and the excess |t_tr| - b of a stick held beyond its bound, over the
 * total normal force. */
static double plane_violation(void *data, const ff_term_state *s) {
  plane *P = data;
  if (!P->have_k) return 0;
  /* a sticking first round (stick_first) is not where the path may stop: friction has not acted */
  if (P->mu > 0 && P->friction_rounds && !P->coulomb) return INFINITY;
  double wrong = 0, lsum = 0;
  for (int j = 0; j < P->n; j++) {
    node_eval e;
    eval_node(P, j, s->u, &e, NULL);
    const double lt = P->lam_bar[j] - P->k[j] * e.g;
    if ((P->mode[j] == NODE_CLOSED && lt < 0) || (P->mode[j] == NODE_OPEN && lt > 0)) wrong += fabs(lt);
    if (P->mode[j] == NODE_CLOSED && P->fmode[j] == FRIC_STICK && e.tr_norm > e.cap) wrong += e.tr_norm - e.cap;
    if (e.lam > 0) lsum += e.lam;
  }
  return wrong > 0 ? (lsum > 0 ? wrong / lsum : INFINITY) : 0.0;
}

static void plane_commit(void *data, const ff_term_state *s) {
  plane *P = data;
  for (int j = 0; j < P->n; j++) {
    node_eval e;
    eval_node(P, j, s->u, &e, NULL);
    const int v = P->node[j];
    for (int i = 0; i < 3; i++) {
      P->xt[3 * j + i] = P->m->x[3 * v + i] + s->u[3 * v + i];
      P->tt[3 * j + i] = e.t[i];
    }
    P->lam_c[j] = P->lam_bar[j];
    P->changes += e.state != P->state_c[j];
    P->state_c[j] = (unsigned char)e.state;
  }
}

/* Contact forces, states and the current tributary areas projected on the plane. */
static void plane_post(void *data, const ff_term_state *s, ff_result *r) {
  plane *P = data;
  if (!r->fc) return;
  for (int j = 0; j < P->n; j++) {
    const int v = P->node[j];
    node_eval e = {0};
    if (P->have_k) eval_node(P, j, s->u, &e, NULL);
    /* At the accepted state (post follows commit) the tangential force is the committed one and
     * the state is as the commit found it (re-evaluated there, a slipping node sits exactly on its
     * bound and would read as stick). A node held closed carries its tangential force whatever
     * the sign of its normal one, as in the residual (a frozen node that pulls slightly). */
    const int closed = e.lam > 0 || e.state != FF_CONTACT_OPEN;
    for (int i = 0; i < 3; i++) r->fc[3 * v + i] += e.lam * P->nrm[i] + (closed ? P->tt[3 * j + i] : 0.0);
    if (e.lam > 0 || e.state != FF_CONTACT_OPEN) r->contact_state[v] = P->state_c[j];
  }
  for (int f = 0; f < P->nface; f++) {
    double c[4][3];
    for (int a = 0; a < 4; a++) {
      const int v = P->node[P->face[4 * f + a]];
      for (int i = 0; i < 3; i++) c[a][i] = P->m->x[3 * v + i] + s->u[3 * v + i];
    }
    /* Vector area of the quad: half the cross product of its diagonals. */
    double d1[3] = {c[2][0] - c[0][0], c[2][1] - c[0][1], c[2][2] - c[0][2]};
    double d2[3] = {c[3][0] - c[1][0], c[3][1] - c[1][1], c[3][2] - c[1][2]};
    double A[3] = {0.5 * (d1[1] * d2[2] - d1[2] * d2[1]), 0.5 * (d1[2] * d2[0] - d1[0] * d2[2]),
                   0.5 * (d1[0] * d2[1] - d1[1] * d2[0])};
    double an = -dot3(A, P->nrm); /* outward normal against the plane's: the face looks at the plane */
    if (an <= 0) continue;
    for (int a = 0; a < 4; a++) r->contact_area[P->node[P->face[4 * f + a]]] += 0.25 * an;
  }
}

static int plane_counter(const void *data) { return ((const plane *)data)->changes; }

static int plane_diagnose(const void *data, char *buf, size_t n) {
  const plane *P = data;
  const char *name = P->cp->name ? P->cp->name : "contact";
  if (P->nactive == 0)
    return snprintf(buf, n, "no node of '%s' touches its plane: nothing holds the body against it", name);
  if (P->mu > 0 && 2 * P->nslip > P->nactive)
    return snprintf(buf, n,
                    "%d of the %d loaded nodes of '%s' slip: the loads may push the body along the plane harder "
                    "than friction (mu = %g) can hold it",
                    P->nslip, P->nactive, name, P->mu);
  return 0;
}

static void plane_destroy(void *data) {
  plane *P = data;
  if (!P) return;
  free(P->k);
  free(P->slip);
  free(P->kt);
  free(P->lam_bar);
  free(P->lam_c);
  free(P->xt);
  free(P->tt);
  free(P->state_c);
  free(P->mode);
  free(P->flips);
  free(P->fmode);
  free(P->face);
  free(P);
}

static const ff_term_ops plane_ops = {.name = "contact plane",
                                      .parallel = 0,
                                      .element = 0,
                                      .nodes = plane_nodes,
                                      .eval = plane_eval,
                                      .begin_increment = plane_begin_increment,
                                      .augment = plane_augment,
                                      .violation = plane_violation,
                                      .commit = plane_commit,
                                      .post = plane_post,
                                      .counter = plane_counter,
                                      .diagnose = plane_diagnose,
                                      .destroy = plane_destroy};

/* The skin quads whose four corners are all candidates, as positions in the set. */
static int plane_faces(const ff_model *m, plane *P, ff_ctx *ctx) {
  int err = FF_OK, *quad = NULL, nq = 0, *pos = NULL;
  FF_TRY(ff_model_skin_faces(m, &quad, NULL, &nq, ctx));
  FF_CALLOC(ctx, pos, m->nnode);
  for (int v = 0; v < m->nnode; v++) pos[v] = -1;
  for (int j = 0; j < P->n; j++) pos[P->node[j]] = j;
  FF_CALLOC(ctx, P->face, 4 * (size_t)nq);
  for (int f = 0; f < nq; f++) {
    int all = 1;
    for (int a = 0; a < 4 && all; a++) all = pos[quad[4 * f + a]] >= 0;
    if (!all) continue;
    for (int a = 0; a < 4; a++) P->face[4 * P->nface + a] = pos[quad[4 * f + a]];
    P->nface++;
  }
cleanup:
  free(quad);
  free(pos);
  return err;
}

/* The elastic slip of each node: the plane's elastic_slip where given, else SLIP_FRACTION of the
 * square root of its tributary area on the skin (the mean over the nodes for one without a face),
 * as Abaqus' default allowed elastic slip is 0.005 of the characteristic contact surface length. */
#define SLIP_FRACTION 0.005
static void node_sizes(const ff_model *m, plane *P) {
  if (P->cp->elastic_slip > 0) { /* given: the same for every node */
    for (int j = 0; j < P->n; j++) P->slip[j] = P->cp->elastic_slip;
    return;
  }
  double total = 0;
  int counted = 0;
  for (int f = 0; f < P->nface; f++) {
    const int *q = P->face + 4 * f;
    const double *c0 = m->x + 3 * P->node[q[0]], *c1 = m->x + 3 * P->node[q[1]], *c2 = m->x + 3 * P->node[q[2]],
                 *c3 = m->x + 3 * P->node[q[3]];
    double d1[3] = {c2[0] - c0[0], c2[1] - c0[1], c2[2] - c0[2]}, d2[3] = {c3[0] - c1[0], c3[1] - c1[1], c3[2] - c1[2]};
    double A[3] = {d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2], d1[0] * d2[1] - d1[1] * d2[0]};
    double a = 0.5 * sqrt(dot3(A, A));
    for (int k = 0; k < 4; k++) P->slip[q[k]] += 0.25 * a;
  }
  for (int j = 0; j < P->n; j++)
    if (P->slip[j] > 0) total += sqrt(P->slip[j]), counted++;
  const double mean = counted ? total / counted : 1.0;
  for (int j = 0; j < P->n; j++) P->slip[j] = SLIP_FRACTION * (P->slip[j] > 0 ? sqrt(P->slip[j]) : mean);
}

int ff_term_contact_plane(const ff_model *m, int kc, ff_term *t, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_contact_plane *cp = &m->contact[kc];
  plane *P = NULL;
  const char *src = m->source ? m->source : "model";
  FF_CHECK(ctx, cp->nset >= 0 && cp->nset < m->nnset, FF_ERR_INPUT, "%s: contact '%s': no node set", src,
           cp->name ? cp->name : "?");
  double nl = sqrt(dot3(cp->normal, cp->normal));
  FF_CHECK(ctx, nl > 0 && isfinite(nl), FF_ERR_INPUT, "%s: contact '%s': the plane's normal is zero", src, cp->name);
  FF_CHECK(ctx, cp->mu >= 0 && isfinite(cp->mu), FF_ERR_INPUT, "%s: contact '%s': friction coefficient %g < 0", src,
           cp->name, cp->mu);
  FF_CALLOC(ctx, P, 1);
  P->m = m;
  P->ctx = ctx;
  P->cp = cp;
  P->n = m->nset[cp->nset].n;
  P->node = m->nset[cp->nset].item;
  for (int i = 0; i < 3; i++) P->p[i] = cp->point[i], P->nrm[i] = cp->normal[i] / nl;
  P->kappa = cp->kappa > 0 ? cp->kappa : 100.0;
  P->gap_tol = cp->gap_tol > 0 ? cp->gap_tol : 1e-3;
  P->friction_tol = cp->friction_tol > 0 ? cp->friction_tol : FRICTION_TOL;
  P->close_within = cp->close_within > 0 ? cp->close_within : 0.0;
  P->mu = cp->mu;
  P->stick_first = cp->stick_first;
  FF_CALLOC(ctx, P->k, P->n);
  FF_CALLOC(ctx, P->lam_bar, P->n);
  FF_CALLOC(ctx, P->lam_c, P->n);
  FF_CALLOC(ctx, P->xt, 3 * (size_t)P->n);
  FF_CALLOC(ctx, P->tt, 3 * (size_t)P->n);
  FF_CALLOC(ctx, P->state_c, P->n);
  FF_CALLOC(ctx, P->mode, P->n);
  FF_CALLOC(ctx, P->flips, P->n);
  FF_CALLOC(ctx, P->fmode, P->n);
  for (int j = 0; j < P->n; j++)
    for (int i = 0; i < 3; i++) P->xt[3 * j + i] = m->x[3 * P->node[j] + i];
  FF_TRY(plane_faces(m, P, ctx));
  FF_CALLOC(ctx, P->slip, P->n);
  FF_CALLOC(ctx, P->kt, P->n);
  node_sizes(m, P);
  P->penalty_pending = 1;
  *t = (ff_term){.ops = &plane_ops, .data = P, .nblock = P->n, .max_nodes = 1};
  P = NULL;
cleanup:
  plane_destroy(P);
  return err;
}
