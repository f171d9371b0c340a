/* Load cases: one stance subphase (or any loading of the foot) as a case file
 * (cases/<name>.yaml, format footfe-case-1, docs/cases.md), the tendon lines of action it takes
 * its load directions from (meshes/tendons.yaml, format footfe-tendons-1, docs/loads.md), and
 * the building of a solvable model from a case: the foot meshed and positioned, a rigid ground
 * found by contact, the ankle held in rotation by a coupling at its centre, and the loads on their
 * insertions (docs/cases.md). Units mm, N, MPa, s, degrees; foot frame x heel->toes, y medial, z up. */
#ifndef FOOTFE_CASE_H
#define FOOTFE_CASE_H

#include "footfe/core.h"
#include "footfe/foot.h"
#include "footfe/solver.h"
#include "footfe/surgery.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------------ */
/* Tendon lines of action                                                                      */

/* The body a tendon path point moves with. */
enum { FF_BODY_SHANK = -1 };

typedef struct ff_tendon_point {
  double p[3];   /* mm, foot frame at ankle angle 0 */
  int body;      /* index of a bone of the model file, or FF_BODY_SHANK */
} ff_tendon_point;

typedef struct ff_tendon {
  char *name;          /* Table 2 abbreviation: TA, EHL, ... */
  char *muscle;        /* source muscle (OpenSim name), informative */
  char *insertion;     /* load region of the model file */
  int npoint;
  ff_tendon_point *point; /* origin side first, insertion last */
  char *pulley;        /* region of the pulley it wraps around, NULL if none */
  int pulley_index;    /* the wrap point in point[] (-1 if none) */
  int line;            /* of its entry in the file */
} ff_tendon;

typedef struct ff_tendons {
  char *path;
  double ankle_point[3], ankle_axis[3]; /* + rotation about the axis = dorsiflexion (unit axis) */
  double tibial_axis[3];                /* ankle -> knee at ankle angle 0 (unit) */
  int ntendon;
  ff_tendon *tendon;
} ff_tendons;

void ff_tendons_init(ff_tendons *t);
void ff_tendons_free(ff_tendons *t);
/* Read a tendon file; bodies are resolved against the model file's bones (an unknown bone or
 * region is FF_ERR_INPUT at its line and column). */
int ff_tendons_read(const char *path, const ff_foot *f, ff_tendons *t, ff_ctx *ctx);
int ff_tendons_find(const ff_tendons *t, const char *name);

/* ------------------------------------------------------------------------------------------ */
/* Case files                                                                                  */

typedef enum {
  FF_DIRECTION_VECTOR = 0,  /* a given vector (foot frame, before positioning) */
  FF_DIRECTION_TENDON,      /* along the tendon's last segment, towards its pulley or origin */
  FF_DIRECTION_TIBIAL_AXIS, /* down the shank onto the trochlea */
  FF_DIRECTION_PULLEY,      /* the wrap resultant of the tendons around the region's pulley */
  FF_DIRECTION_PAIR         /* equal and opposite forces between two regions (intrinsic muscle) */
} ff_direction_kind;

typedef enum {
  FF_SPLIT_AREA = 0,  /* a uniform pressure on the region's surface projected across the load */
  FF_SPLIT_PARTS,     /* n equal parts on n nodes spread over the region (seed 001: 10-25 % each) */
  FF_SPLIT_NODES      /* equal shares on every node of the region */
} ff_split_kind;

/* What the shank holds at the ankle reference point (the coupling of the trochlea). */
enum { FF_HOLD_ROTATION = 1u, FF_HOLD_HORIZONTAL = 2u, FF_HOLD_VERTICAL = 4u };

typedef struct ff_case_load {
  char *name;          /* e.g. TA, AJL, MED_PULLEY (Table 2 abbreviations) */
  double force;        /* N, > 0 */
  char *region;        /* load region of the model file (the origin for a pair) */
  char *region_to;     /* the insertion of a pair (FF_DIRECTION_PAIR), else NULL */
  ff_direction_kind direction;
  double vector[3];    /* FF_DIRECTION_VECTOR: unit */
  char *tendon;        /* FF_DIRECTION_TENDON: the tendon's name (default: the load's) */
  ff_split_kind split;
  int parts;           /* FF_SPLIT_PARTS */
  char *source;        /* provenance of the value, may be NULL */
  int line, col;       /* of the entry in the case file */
  int region_line, region_col; /* of its region name */
} ff_case_load;

typedef struct ff_case {
  char *path;
  char *name;
  char *description;
  char *model, *tissues, *tendons; /* resolved paths (tissues NULL: beside the model; tendons may be NULL) */
  double h;                  /* mesh size (mm) */
  double rod_patch;          /* mm: rod ends spread over the bone-surface nodes within it (mesh:
                                rod_patch:, default FF_CASE_ROD_PATCH; 0: each end on one node) */
  double body_weight;        /* N */
  double stance_s[2];        /* timing from initial contact (s), informative (Table 1) */
  int has_timing;
  double stance_pct;         /* the subphase's share of stance (%), informative (the stance report's x) */
  int has_stance_pct;
  double inclination_deg;    /* Table 1 convention: + heel down / toes up, 0 foot flat */
  ff_pivot pivot;            /* default: heel for an inclination >= 0, forefoot below */
  int toes_flat;             /* 1: the toes keep their orientation to the ground (flat on it) */
  double ankle_deg;          /* the shank's angle to the foot, + dorsiflexion */
  char *position_source, *shank_source;
  double mu;                 /* friction of the ground */
  int friction_release;      /* ground: friction_path: release (1): stick through the load ramp, release at full
                                load; ramp (0, the default): friction along the load ramp */
  double kappa, gap_tol;     /* contact controls (0: defaults) */
  double friction_tol;       /* ground: friction_tol, ff_contact_plane.friction_tol (0: default) */
  double elastic_slip;       /* ground: elastic_slip (mm), friction's slip before sliding; default
                                FF_CASE_ELASTIC_SLIP */
  double touch_within;       /* ground: touch_within (mm), the skin nodes the first increment starts
                                in contact with (ff_contact_plane.close_within); default
                                FF_CASE_TOUCH_WITHIN */
  int friction_start_stick;  /* ground: friction_start: stick (1) | coulomb (0, the default); docs/contact.md */
  unsigned hold_ankle;       /* FF_HOLD_* bits: what the ankle reference point holds */
  double ankle_stiffness;    /* rotational hold, N mm/rad (0: default) */
  int nload;
  ff_case_load *load;
  char *subphase;             /* the stance subphase it is (one of the six, or NULL), for Table 4 */
  ff_surgery surgery;        /* the `surgery:` list, then footfe run's options (docs/surgery.md) */
  /* solver controls */
  ff_method method;
  double tol_force, tol_energy;
  double dt0, dtmin, dtmax;
  int max_increments, max_iterations;
  int path_rounds;           /* rounds of iterations at most in the increments before the last (0: all the
                                boundary terms ask for); default FF_CASE_PATH_ROUNDS */
  double tol_force_path;     /* force tolerance of those increments; default FF_CASE_TOL_FORCE_PATH */
  double max_distortion;     /* the Newton correction's largest element distortion (ff_solver_options;
                                0: off); default FF_CASE_MAX_DISTORTION */
} ff_case;
/* The load path of a case's solve (docs/contact.md, "Rounds on the load path"): the increments
 * before the last stop after one round of iterations at a force tolerance of 1e-4 (where their
 * active sets are nearly right), the next increment starting with the update of multipliers and
 * sets; the last increment converges every round to the case's tolerances. (On midstance at
 * h = 4: 231 to 185 factorisations, 114 s to 91 s, the ground reaction within 0.1 N.) */
#define FF_CASE_PATH_ROUNDS 1
#define FF_CASE_TOL_FORCE_PATH 1e-4
/* A Newton correction of a case's solve moves no hex8's nodes by more than a quarter of its size
 * away from their mean move (a turn of 14 degrees; it is shortened to that first, newton.c): the
 * pad's skin nodes otherwise take corrections of millimetres in an iteration. The stance at
 * h = 4: 1065 -> 788 factorisations (heel strike 360 -> 241, push-off 232 -> 127, forefoot
 * contact 151 -> 101; at 0.1 heel strike took 387, at 0.5 302), the reactions within 0.2 N.
 * Off for decks (footfe solve): there the full Newton step of a
 * bending-dominated body is the better one (ffbench --quick: more iterations with it on). */
#define FF_CASE_MAX_DISTORTION 0.25
/* The ground's elastic slip (docs/contact.md, "Elastic slip"): 0.1 mm. Abaqus' default, 0.005 of
 * the node size (0.02 mm at h = 4), made the stick-slip kink cost midstance at h = 4 170
 * factorisations against 89 at 0.1 mm, where the antero-posterior ground reaction is 2 % lower. */
#define FF_CASE_ELASTIC_SLIP 0.1
#define FF_CASE_TOUCH_WITHIN 0.5

void ff_case_init(ff_case *c);
void ff_case_free(ff_case *c);
/* Read a case file. Every problem is FF_ERR_INPUT "file:line:col: message" (unknown key,
 * negative force, zero direction, inclination beyond +-45 deg, negative friction, ...); a file
 * that cannot be opened FF_ERR_IO. References to the model file are checked by ff_case_check. */
int ff_case_read(const char *path, ff_case *c, ff_ctx *ctx);
/* Check the case against its model file and tendon file (t may be NULL if no load needs it):
 * every region exists (the message lists the model's regions), every tendon direction has its
 * tendon, pulley loads have tendons around their pulley. Errors at the case file's line. */
int ff_case_check(const ff_case *c, const ff_foot *f, const ff_tendons *t, ff_ctx *ctx);

/* ------------------------------------------------------------------------------------------ */
/* A case as a model                                                                           */

enum { FF_CHAIN_MAX = 8 }; /* path points a tendon's cables run on through (ff_case_applied.chain) */

/* One load of the case as applied. Ground frame (after positioning). */
typedef struct ff_case_applied {
  const ff_case_load *load;  /* the case's entry */
  double dir[3];             /* unit direction at the region */
  double F[3];               /* resultant on the region (N) */
  double at[3];              /* centroid of its loaded nodes (mm, reference configuration) */
  int nnodes;                /* nodes loaded */
  double F2[3], at2[3];      /* a pair's second force (on region_to) and where it acts */
  int nnodes2;
  double M[3];               /* its moment about the ankle centre (N mm): (at - ref) x F, plus
                                (at2 - ref) x F2 for a pair; the loads' sum is ff_case_model.M */
  double wrap;               /* pulleys: |sum T (u_in + u_out)| of the case's tendons around it (N), the
                                wrap resultant Table 2's reaction is compared with; else 0 */
  char note[256];            /* where the direction comes from */
  double prev[3];            /* a tendon acting where it leaves its bone: the path point it heads for */
  int prev_bone;             /* ... and that point's bone (-1 if none or the shank): the pull is then
                                cables from the loaded nodes to that point's node (model.h ff_cable),
                                on from there through the chain's nodes, and the dead load (F,
                                nnodes 1, at) at the last of them */
  double chain[FF_CHAIN_MAX][3]; /* the tendon's further path points on the foot, from prev towards the
                                leg, up to its pulley or the shank (both exclusive) */
  int chain_bone[FF_CHAIN_MAX], nchain; /* their bones, and how many */
  int cable0, ncable;        /* its cables in the model's list */
} ff_case_applied;

typedef struct ff_case_model {
  ff_foot_mesh fm;           /* the mesh, its labels and the model (contact plane, ankle coupling, step) */
  double R[9], t[3];         /* positioning after meshing: x = R x_neutral + t (ground at z = 0) */
  double *x_neutral;         /* 3*nnode reference coordinates before that (plantar regions use them) */
  int contact_set;           /* model node set: the contact candidates (the skin) */
  int ankle_set;             /* model node set of the ankle coupling (the trochlea), -1 if none */
  double ankle_ref[3];       /* the ankle reference point (ground frame) */
  double tibial_axis[3];     /* ankle -> knee (ground frame), zero without a tendon file */
  int napplied;
  ff_case_applied *applied;
  double F[3], M[3];         /* sum of the applied loads and their moment about ankle_ref */
  double foot_length;        /* heel to hallux (mm) */
} ff_case_model;

/* The default radius of the rod ends' patches (mm): about a ligament insertion's footprint
 * shared among a bundle's rods (docs/mesher.md, "Rod ends"). */
#define FF_CASE_ROD_PATCH 2.5

typedef struct ff_case_build_opts {
  double h;                  /* > 0: overrides the case's mesh size */
  int nthreads;              /* mesher threads (<= 0: default) */
  void (*progress)(void *data, const char *line);
  void *progress_data;
} ff_case_build_opts;

void ff_case_model_init(ff_case_model *cm);
void ff_case_model_free(ff_case_model *cm);
/* Mesh the case's foot (toes realigned), position it (inclination about the pivot, ground at the
 * lowest skin point, z = 0), and add the ground contact, the ankle coupling and the loads as one
 * NLGEOM step (docs/cases.md). c must have passed ff_case_check. */
int ff_case_build(const ff_case *c, const ff_foot *f, const ff_tissues *tis, const ff_tendons *td,
                  const ff_case_build_opts *o, ff_case_model *cm, ff_ctx *ctx);
/* Whether the ground can balance the loads: FF_ERR_INPUT with the reason (they pull the foot off
 * the ground, or push it sideways harder than friction can hold when nothing else holds it). */
int ff_case_check_balance(const ff_case *c, const ff_case_model *cm, ff_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
