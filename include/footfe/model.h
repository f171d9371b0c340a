/* The finite-element model: nodes, hex8 and rod2 elements, materials, sets, boundary
 * conditions, loads and steps. Read from an Abaqus/CalculiX deck (footfe/io.h) or built by the
 * foot mesher; consumed by the solver. Plain struct-of-arrays; indices are 0-based, the user's
 * node and element ids are kept beside them for output. Units: mm, N, MPa, s. */
#ifndef FOOTFE_MODEL_H
#define FOOTFE_MODEL_H

#include "footfe/core.h"
#include "footfe/material.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Hex8 formulations. FF_HEX_DEFAULT integrates split laws with the element's mean dilatation
 * (Q1/P0, no volumetric locking) and other laws fully; FF_HEX_FULL integrates every law fully
 * with 2x2x2 Gauss points (the plain element, e.g. to compare with a code that does so). */
enum { FF_HEX_DEFAULT = 0, FF_HEX_FULL = 1 };

/* A material as referenced by sections: a solid law, a rod law, or both (e.g. *ELASTIC used by
 * C3D8 and T3D2 elements alike). Parameter blocks are owned. */
typedef struct ff_material {
  char *name;
  const ff_solid_ops *solid; /* NULL if the material has no solid law */
  void *solid_params;
  const ff_rod_ops *rod;     /* NULL if the material has no rod law */
  void *rod_params;
  double rod_scale;          /* factor on the rod law's force (plantar fascia 0.70), default 1 */
  double solid_scale;        /* factor on the solid law's energy, so on its stress and tangent (a
                                stiffness scale of virtual surgery); 0 or 1: none */
} ff_material;

/* A named set of node indices or of element indices. Element indices are unified: e < nhex is
 * hex e, e >= nhex is rod e - nhex. */
typedef struct ff_set {
  char *name;
  int n;
  int *item;
} ff_set;

/* A prescribed value on one degree of freedom (dof 0, 1, 2 = x, y, z). */
typedef struct ff_dof_value {
  int node;
  int dof;
  double value;
} ff_dof_value;

/* Output request fields (bit mask). */
enum {
  FF_OUT_U = 1u,   /* displacement */
  FF_OUT_RF = 2u,  /* reaction force */
  FF_OUT_S = 4u,   /* Cauchy stress (element average) and von Mises */
  FF_OUT_E = 8u,   /* strain */
  FF_OUT_AXIAL = 16u /* rod axial force */
};

typedef struct ff_output_request {
  int elements;    /* 0: *NODE PRINT (set is a node set), 1: *EL PRINT (set is an element set) */
  int set;         /* index into nset or elset; -1 for all */
  unsigned fields; /* FF_OUT_* */
  int frequency;   /* every n-th increment (0 = last only) */
} ff_output_request;

typedef struct ff_step {
  char *name;
  int nlgeom;      /* 1: large deformation (NLGEOM), 0: linear (small strain, one solve) */
  int direct;      /* 1: fixed increments (*STATIC, DIRECT) */
  double dt0;      /* initial time increment, in step time (the first value of *STATIC) */
  double period;   /* step time period (the load ramps from 0 to 1 over it) */
  double dtmin, dtmax;
  int max_inc;     /* maximum number of increments (*STEP, INC=), default 100 */
  int max_iter;    /* Newton iterations per increment, default 25 (seed 001) */
  int friction_ramp; /* contact with friction: 1, the friction law from the second increment on (along
                        the load ramp; the first finds the contact patch sticking); 0 (a deck's
                        default), the skin sticks through the ramp and friction is released at the
                        full load (docs/contact.md, "Friction path") */
  int nbc;         /* prescribed displacements active in this step (model-level ones included) */
  ff_dof_value *bc;
  int nload;       /* concentrated loads (N), dead loads ramped over the step */
  ff_dof_value *load;
  int nreq;
  ff_output_request *req;
} ff_step;

/* A rigid plane that a node set of the model may touch: unilateral contact with Coulomb
 * friction, solved by penalty and augmented Lagrangian inside the Newton loop (src/contact/,
 * docs/contact.md). Active in every step. */
typedef struct ff_contact_plane {
  char *name;
  int nset;          /* index of the candidate node set (e.g. the plantar skin) */
  double point[3];   /* a point of the plane (mm) */
  double normal[3];  /* unit normal, pointing to the side the body is on */
  double mu;         /* Coulomb friction coefficient (>= 0; 0 = frictionless) */
  double kappa;      /* penalty factor: each node's penalty stiffness is kappa times the body's own
                        stiffness at that node (the tangent's diagonal); <= 0: default (100) */
  double gap_tol;    /* augmented Lagrangian: largest penetration accepted at convergence (mm);
                        <= 0: default (1e-3 mm) */
  double friction_tol; /* friction's rounds converge when the multipliers (which set the slip bounds
                          mu lam) move in all by at most this share of the total normal force;
                          <= 0: default (1e-2; docs/contact.md "Augmentation") */
  double elastic_slip; /* friction: the tangential slip a node takes elastically before it slides
                          (mm); <= 0: default, 0.005 of the square root of the node's tributary
                          area on the skin (Abaqus' default) */
  int stick_first;   /* 1: each increment's first round has every node in contact sticking (the
                        normal penalty as stick stiffness), Coulomb's bounds from the second;
                        0 (default): the bounds from the first round (docs/contact.md) */
  double close_within; /* an increment that starts with no node in contact (the first; or after the
                          body has lifted off) starts its active set closed at every node within
                          this distance of the plane (mm), the augmented Lagrangian opening
                          those that pull; 0 (default): only the nodes on or inside it
                          (docs/contact.md "The first active set") */
} ff_contact_plane;

/* A coupling of a node set to a reference point (src/contact/coupling.c): the reference point
 * follows the weighted mean of the nodes' motion; the set's mean rotation about it and any of its
 * translations can be held (penalties of the given stiffnesses), as the tibia holds the talus in
 * the ankle mortise. The reaction force and moment are reported. */
enum { FF_HOLD_ROT = 1u, FF_HOLD_X = 2u, FF_HOLD_Y = 4u, FF_HOLD_Z = 8u };

typedef struct ff_coupling {
  char *name;
  int nset;          /* index of the coupled node set */
  double ref[3];     /* reference point (mm) */
  double *weight;    /* one per node of the set, summing to 1 (NULL: equal weights) */
  unsigned hold;     /* FF_HOLD_* bits; 0 means FF_HOLD_ROT */
  double stiffness;  /* rotational stiffness of the hold (N mm/rad); <= 0: default (1e9) */
  double stiffness_t;/* translational stiffness of the hold (N/mm); <= 0: default (1e6) */
} ff_coupling;

/* A tendon segment of constant tension between two nodes (a follower load: its pull on node a is
 * along the current line to node p, and p is pulled back). The tension is `tension` times the
 * step's load factor. */
typedef struct ff_cable {
  int a, p;
  double tension; /* N at the full load */
} ff_cable;

typedef struct ff_model {
  char *source;    /* path of the file the model came from, or a description */
  char *heading;   /* *HEADING text, may be NULL */

  int nnode;
  double *x;       /* 3*nnode reference coordinates (mm) */
  int *node_id;    /* user id of each node */

  int nhex;
  int *hex;        /* 8*nhex node indices, Abaqus C3D8 order */
  int *hex_id;     /* user id */
  int *hex_mat;    /* material index, -1 if no section assigned */
  int *hex_form;   /* FF_HEX_* formulation of each hex */

  int nrod;
  int *rod;        /* 2*nrod node indices */
  int *rod_id;
  int *rod_mat;
  double *rod_area;  /* cross-section (mm^2) */
  double *rod_share; /* fraction of a bundle law carried by this rod (1/n for n rods), default 1 */
  /* Rod ends spread over patches (NULL: each end is its node): end e of rod q (index 2q + e) is
   * the weighted mean of nodes rod_patch_node[rod_patch_start[2q+e] .. rod_patch_start[2q+e+1]-1]
   * with weights rod_patch_w (summing to 1), and its force is shared among them by the same
   * weights: a distributing coupling of the end to the patch (docs/mesher.md, "Rod ends"). */
  int *rod_patch_start; /* 2*nrod + 1 */
  int *rod_patch_node;
  double *rod_patch_w;

  int nmat;
  ff_material *mat;

  int nnset;
  ff_set *nset;
  int nelset;
  ff_set *elset;

  int nstep;
  ff_step *step;

  int ncontact;
  ff_contact_plane *contact;
  int ncoupling;
  ff_coupling *coupling;
  int ncable;
  ff_cable *cable;
} ff_model;

/* The boundary faces of the model's hex8 (faces used by exactly one hex), each as 4 node
 * indices ordered so that the right-hand rule gives the outward normal, sorted by (hex, face).
 * *quad is allocated (4 * *nquad ints), and *hex_of (if hex_of is not NULL; *nquad ints) the hex
 * each face belongs to; free() them. */
int ff_model_skin_faces(const ff_model *m, int **quad, int **hex_of, int *nquad, ff_ctx *ctx);
/* The shares of a load of direction d (unit) spread over a node set as a uniform pressure on its
 * surface projected across d: w[k] (set->n values) is a quarter of the projected area (against d)
 * of every boundary face whose four corners are in the set and that looks against d; *sum their
 * total (0 if no face qualifies). */
int ff_model_projected_weights(const ff_model *m, const ff_set *set, const double d[3], double *w, double *sum,
                               ff_ctx *ctx);

void ff_model_init(ff_model *m);
void ff_model_free(ff_model *m);
/* Index of a set by name (case-insensitive), -1 if absent. */
int ff_model_find_nset(const ff_model *m, const char *name);
int ff_model_find_elset(const ff_model *m, const char *name);
int ff_model_find_material(const ff_model *m, const char *name);

/* The tolerance of ff_model_check_elements (dimensionless, see there). */
#define FF_MODEL_SHAPE_TOL 1e-6

/* Check the reference shape of every element, so that a bad element is an input error and not a
 * failed solve. A hex8 needs 8 distinct nodes at distinct points and, at its 8 corners and its
 * 8 Gauss points, a scaled Jacobian s = det J / (|J_1| |J_2| |J_3|) above FF_MODEL_SHAPE_TOL
 * (J = dX/dxi, J_d its columns; s is 1 for a rectangular box of any aspect ratio, 0 where the
 * map folds or the element is flat, negative where it is inverted; Knupp 2000). A rod's two
 * nodes must lie more than FF_MODEL_SHAPE_TOL times the model's size (the diagonal of the
 * nodes' bounding box) apart. Node indices must be in range and coordinates finite.
 * hex_line and rod_line (either may be NULL) give the source line of each element; an error is
 * FF_ERR_INPUT "<m->source>:<line>: element <id> ..." (without ":<line>" when not given) saying
 * what is wrong: inverted (det J < 0, and where), zero or near-zero volume, degenerate
 * (repeated node, nodes at one point, det J = 0 at a corner), zero length. */
int ff_model_check_elements(const ff_model *m, const int *hex_line, const int *rod_line, ff_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
