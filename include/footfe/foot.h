/* The foot pipeline: the model file (meshes/foot.yaml, format footfe-foot-1, docs/foot_model.md)
 * and the tissue set (materials/tissues.yaml, docs/materials.md) read into plain structs, then
 * turned into a labelled finite-element model: bones imported and placed, hex-meshed with their
 * cartilage and fat pad, materials assigned, ligament bundles as rods, node and element sets
 * for every named region (docs/pipeline.md). Units mm, N, MPa, s; foot frame x heel->toes,
 * y medial, z up, ground z = 0. */
#ifndef FOOTFE_FOOT_H
#define FOOTFE_FOOT_H

#include "footfe/core.h"
#include "footfe/mesh.h"
#include "footfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------------ */
/* The model file                                                                             */

/* One part of a region: the surface nodes of `bone` within `radius` of `at`. */
typedef struct ff_foot_part {
  int bone;          /* index into ff_foot.bone */
  double at[3];      /* mm, foot frame */
  double radius;     /* mm, > 0 */
  double weight;     /* share of the region's force (load regions) or rods (ligaments); 1 if absent */
  int line;          /* 1-based line of the part in the yaml, for messages */
} ff_foot_part;

/* A region: one part or a list of them. */
typedef struct ff_foot_region {
  char *name;        /* region name (load regions), NULL for ligament ends */
  int npart;
  ff_foot_part *part;
} ff_foot_region;

typedef struct ff_foot_bone {
  char *name;
  char *file;            /* resolved path (relative paths are taken from the yaml's directory) */
  int nmore;             /* a bone of several surfaces (a toe as its phalanges, `file: [a, b, ...]`):
                            the files after the first, resolved; meshed as one body */
  char **more;
  double scale;          /* file units to mm, default 1 */
  int has_transform;
  double transform[12];  /* {A | t} row-major 3x4 as in ff_surface_import */
  int line;              /* 1-based line of the bone's entry in the yaml, for messages */
} ff_foot_bone;

typedef enum { FF_LAW_LIGAMENT = 0, FF_LAW_PLANTAR_FASCIA = 1 } ff_foot_law;

typedef struct ff_foot_ligament {
  char *name;
  ff_foot_region from, to;
  int rods;          /* rods in the bundle, >= 1 */
  ff_foot_law law;
  int fascia;        /* 1 for the plantar aponeurosis components */
} ff_foot_ligament;

/* The plantar aspect a fat-pad cover attaches to. */
typedef enum {
  FF_ASPECT_PLANTAR = 0,       /* the whole bone's underside, filled from the ground */
  FF_ASPECT_PLANTAR_HEAD = 1,  /* its distal quarter, filled from the ground */
  FF_ASPECT_PLANTAR_LAYER = 2  /* a layer of the cover's thickness under the bone (toes) */
} ff_foot_cover_aspect;

typedef struct ff_foot_cover {
  int bone;
  ff_foot_cover_aspect aspect;
  double thickness;  /* mm, the layer's (plantar_layer only) */
} ff_foot_cover;

typedef struct ff_foot_fatpad {
  int ncover;
  ff_foot_cover *cover;
  double ground_z;           /* default 0 */
  int has_x_range;
  double x_range[2];
  double side_margin;        /* mm, default 10 */
  double thickness_heel;     /* informative (0 if absent) */
  int nthickness_mth;
  double thickness_mth[5];   /* informative */
} ff_foot_fatpad;

typedef struct ff_foot_box {
  char *name;
  double x[2], y[2];         /* footprint box in the ground plane */
} ff_foot_box;

typedef struct ff_foot_axis {
  int set;                   /* 1 if given */
  double point[3];
  double axis[3];            /* unit (normalised by the reader) */
} ff_foot_axis;

typedef struct ff_foot_positioning {
  int nmtp;
  int *mtp_toe;              /* nmtp bone indices */
  ff_foot_axis *mtp;         /* nmtp MTP axes */
  ff_foot_axis ankle, heel_pivot, forefoot_pivot;
} ff_foot_positioning;

/* The tissues of the model: the mesher's three (FF_TISSUE_*, same order) and the two rod laws
 * of the ligaments (FF_LAW_*). Each takes the entry of the tissue set that the model file's
 * `materials:` names; by default the entry of the tissue's own name (ff_foot_material_key). */
typedef enum {
  FF_FOOT_MAT_BONE = 0,
  FF_FOOT_MAT_CARTILAGE = 1,
  FF_FOOT_MAT_FAT_PAD = 2,
  FF_FOOT_MAT_LIGAMENT = 3,        /* ligaments with law: ligament */
  FF_FOOT_MAT_PLANTAR_FASCIA = 4,  /* ligaments with law: plantar_fascia */
  FF_FOOT_NMAT = 5
} ff_foot_material;
/* The keys of `materials:` ("bone", "cartilage", "fat_pad", "ligament", "plantar_fascia"). */
extern const char *const ff_foot_material_key[FF_FOOT_NMAT];

/* A name the model file gives, with where it stands (line 0: not in the file, a default). */
typedef struct ff_foot_name {
  char *name;
  int line, col;
} ff_foot_name;

/* The bones the foot's dimensions (ff_foot_dims) are measured on: the model file's
 * `landmarks:`, each by default the bone of that name in the default foot (calcaneus, talus,
 * navicular, toe_1, metatarsal_1..5). -1: the model has no such bone; the dimension is then
 * NaN and ff_foot_build warns. */
typedef struct ff_foot_landmarks {
  int heel;                  /* calcaneus: the heel pad under it */
  int talus;                 /* the talar dome */
  int navicular;             /* the navicular height */
  int hallux;                /* the foot's length (heel to the tip of the hallux) */
  int metatarsal[5];         /* 1st to 5th: the forefoot pads and width */
} ff_foot_landmarks;

/* The bones' files as a scan gives them (the model file's `scan:`): in other units, in the
 * scanner's frame. Each bone's file is read with its own scale and transform, then times
 * scale, then moved by transform (or by the automatic alignment), into the model's frame, in
 * which every coordinate of the model file is written. */
typedef struct ff_foot_scan {
  double scale;              /* file units to mm for every bone (default 1) */
  int has_transform;         /* transform given ({A | t} row-major 3x4) */
  double transform[12];
  int automatic;             /* transform: auto (ff_foot_align) */
} ff_foot_scan;

typedef struct ff_foot {
  char *path;                /* the yaml file */
  char *format;              /* "footfe-foot-1" */
  int nbone;
  ff_foot_bone *bone;
  int nart;
  int *art;                  /* 2*nart bone indices */
  int *art_line;             /* nart: the line of each in the yaml (0 if not from a file) */
  double *art_max_gap;       /* nart: the joint's own `max_gap` (mm), 0 if not given */
  double *art_slack;         /* nart: the joint's own `slack` (mm), -1 if not given */
  ff_foot_fatpad fat;
  int nlig;
  ff_foot_ligament *lig;
  int nregion;
  ff_foot_region *region;    /* load regions (muscle insertions, AJL, pulleys) */
  int nplantar;
  ff_foot_box *plantar;      /* plantar footprint regions */
  ff_foot_positioning pos;
  ff_foot_name material[FF_FOOT_NMAT]; /* the tissue-set entry each tissue takes (names always set) */
  ff_foot_landmarks landmarks;
  ff_foot_scan scan;
} ff_foot;

void ff_foot_init(ff_foot *f);
void ff_foot_free(ff_foot *f);
/* Read a model file. Every error is FF_ERR_INPUT "file:line:col: ..." naming what was expected
 * (unknown or missing key, wrong type, unknown bone, duplicate name, ...); a file that cannot
 * be opened is FF_ERR_IO. */
int ff_foot_read(const char *path, ff_foot *f, ff_ctx *ctx);
/* Index of a bone by name (exact), -1 if absent. */
int ff_foot_find_bone(const ff_foot *f, const char *name);
/* Index of a load region by name, -1 if absent. */
int ff_foot_find_region(const ff_foot *f, const char *name);
/* Total rods of all ligament bundles. */
int ff_foot_nrods(const ff_foot *f);

/* ------------------------------------------------------------------------------------------ */
/* The tissue set                                                                             */

typedef struct ff_tissue {
  char *name;
  char *law;                 /* a registered solid or rod law */
  ff_params params;          /* the law's parameters (scale excluded); params.where = where */
  double scale;              /* rod force factor, default 1 */
  char *where;               /* "file:line:col" of the entry (owned) */
} ff_tissue;

typedef struct ff_tissues {
  char *path;
  int n;
  ff_tissue *item;
} ff_tissues;

void ff_tissues_init(ff_tissues *t);
void ff_tissues_free(ff_tissues *t);
/* Read a tissue file (top-level key `materials:`, a list of {name, law, parameters..., scale}).
 * Errors as ff_foot_read; an unknown law is FF_ERR_INPUT at its line. */
int ff_tissues_read(const char *path, ff_tissues *t, ff_ctx *ctx);
int ff_tissues_find(const ff_tissues *t, const char *name);
/* Fill a model material from a tissue entry (law looked up, parameters created). */
int ff_tissue_material(const ff_tissue *t, ff_material *mat, ff_ctx *ctx);

/* ------------------------------------------------------------------------------------------ */
/* Building the FE model                                                                      */

/* The axis a whole-foot inclination turns about (ff_foot_positioning). */
typedef enum { FF_PIVOT_HEEL = 0, FF_PIVOT_ANKLE = 1, FF_PIVOT_FOREFOOT = 2 } ff_pivot;

typedef struct ff_foot_build_opts {
  ff_mesh_opts mesh;         /* mesher options; h, fatpad_margin and fatpad_xrange are set from
                                the file unless mesh_h etc. below override (see ff_foot_build) */
  double incline_deg;        /* sagittal inclination of the whole foot (deg) about `pivot`'s axis
                                (right-hand rule: + about the medial axis lifts the heel) */
  ff_pivot pivot;
  double toe_turn_deg;       /* each toe turned about its MTP axis by this (deg; + lowers the tip),
                                before any inclination (the realigned toes of a stance subphase) */
  int toes_flat;             /* 1: each toe is turned by -incline_deg about its MTP axis first, so
                                the toes keep their orientation to the ground */
  int tolerate_self_crossing; /* 1: a bone surface crossing itself is a warning, not an error (the
                                other checks stay); default 0 (ff_surfaces_validate) */
  const struct ff_surgery *surgery; /* applied by ff_surgery_apply to the model file; its mesh-level
                                parts (cut planes, fusions, partial releases, stiffness scales)
                                are done here (NULL: none; docs/surgery.md) */
  double rod_patch_radius;   /* mm, > 0: each rod end spread over its bone's surface nodes within
                                this distance of its node, equal shares (ff_model.rod_patch_*;
                                at least the node itself); 0: each end on its node alone */
  double stand_load;         /* > 0: add a static NLGEOM step, plantar skin fixed, this many N
                                downwards over the AJL (talar trochlea) region nodes */
  /* Called after each stage with a short line (may be NULL); the library itself never prints. */
  void (*progress)(void *data, const char *line);
  void *progress_data;
} ff_foot_build_opts;

void ff_foot_build_opts_default(ff_foot_build_opts *o);
/* Farthest-point sampling: m of the n nodes node[] (coordinates x), node[0] first, then
 * repeatedly the one farthest from those chosen (ties: the earlier), into out; mind is scratch of
 * n doubles. Spreads rod ends and load parts evenly over a region. */
void ff_foot_spread_nodes(const double *x, const int *node, int n, int m, int *out, double *mind);
/* Rotation by deg about the unit axis through point (right-hand rule) as {A | t}, row-major 3x4
 * (x' = A x + t), Rodrigues' formula. */
void ff_foot_rotation(const double *point, const double *axis, double deg, double m[12]);
/* A map {A | t} (row-major 3x4) applied to a point (A p + t) and to a vector (A v); q and w may be
 * p and v. */
void ff_foot_xform_point(const double m[12], const double p[3], double q[3]);
void ff_foot_xform_vector(const double m[12], const double v[3], double w[3]);
/* The positioning axis of a pivot (FF_PIVOT_*): heel_pivot, ankle or forefoot_pivot. */
const ff_foot_axis *ff_foot_pivot(const ff_foot *f, ff_pivot pivot);

/* Figures measured on the finished mesh (mm), on the bones of ff_foot.landmarks; NaN where the
 * landmark is absent. */
typedef struct ff_foot_dims {
  double length;             /* heel to hallux: max x of the hallux - min x of the whole mesh (without a
                                hallux landmark: the whole mesh's x extent) */
  double forefoot_width;     /* y extent of the mesh across the metatarsal heads */
  double heel_width;         /* y extent of the mesh over its posterior 30 mm */
  double talar_dome;         /* max z of the talus */
  double navicular_height;   /* min z of the navicular */
  double pad_heel;           /* min z of the calcaneus - ground (the soft tissue under it) */
  double pad_mth[5];         /* min z of the distal 15 mm of metatarsal i - ground */
} ff_foot_dims;

/* The built model with its labels. */
typedef struct ff_foot_mesh {
  ff_hexmesh hm;             /* the mesher's output (stats, tissues, owners, node flags) */
  ff_model model;            /* nodes, hexes, rods, materials, sets (and the stand step) */
  int nbone;
  int *rod_bundle;           /* model.nrod: ligament index of each rod */
  int *node_region;          /* model.nnode: load-region index of a node (first match), -1 */
  unsigned *node_label;      /* model.nnode: FF_LABEL_* bits */
  int *node_aspect;          /* model.nnode: FF_BONE_ASPECT_* of bone-surface nodes, -1 */
  double *bone_xform;        /* 12 per bone: the rigid motion {A | t} its surface (and its regions'
                                points) went through before meshing (positioning) */
  ff_foot_dims dims;
  double time_import, time_mesh, time_label, time_total; /* s */
  int nrod_fallback;         /* ligament ends that had to take nearest nodes beyond `radius` */
  int nsurgery;              /* the surgery's operations (opts.surgery->nop), and per operation */
  int *surgery_count;        /* what the mesh-level part did: elements fused or scaled, rods removed */
} ff_foot_mesh;

enum {
  FF_LABEL_PLANTAR_SKIN = 1u,   /* fat-pad node on the ground plane */
  FF_LABEL_LOAD_REGION = 2u,    /* in some load region */
  FF_LABEL_LIGAMENT = 4u,       /* end of some rod */
  FF_LABEL_PLANTAR_REGION = 8u  /* in some plantar footprint region */
};

/* Bone aspects (docs/pipeline.md: by the outward direction from the bone's centroid). */
enum {
  FF_BONE_ASPECT_DORSAL = 0, FF_BONE_ASPECT_PLANTAR = 1, FF_BONE_ASPECT_MEDIAL = 2,
  FF_BONE_ASPECT_LATERAL = 3, FF_BONE_ASPECT_ANTERIOR = 4, FF_BONE_ASPECT_POSTERIOR = 5,
  FF_NBONE_ASPECT = 6
};
extern const char *const ff_bone_aspect_name[FF_NBONE_ASPECT];

void ff_foot_mesh_init(ff_foot_mesh *fm);
void ff_foot_mesh_free(ff_foot_mesh *fm);

/* Place the bones (import with scale/transform, validate, positioning) into surf[f->nbone]
 * (initialised here; the caller frees each with ff_surface_free). The same rigid motions are
 * applied to xform[12*nbone] (may be NULL): {A | t} per bone, used for the regions' points. */
int ff_foot_place_bones(const ff_foot *f, const ff_foot_build_opts *o, ff_surface *surf, double *xform,
                        ff_ctx *ctx);
/* The whole pipeline: place, mesh, fill fm->model (materials from tissues, sets, rods, step). */
int ff_foot_build(const ff_foot *f, const ff_tissues *t, const ff_foot_build_opts *o, ff_foot_mesh *fm,
                  ff_ctx *ctx);

/* ------------------------------------------------------------------------------------------ */
/* Bones from a scan                                                                          */

/* The heel pad the automatic alignment leaves under the lowest bone point when the model file
 * gives no fat_pad: thickness_heel (mm). */
#define FF_ALIGN_HEEL_PAD 15.0

typedef struct ff_foot_alignment {
  int mirrored;              /* a left foot, mirrored into a right one (det -1) */
  double pad;                /* the heel pad left under the lowest bone point (mm) */
  double calcaneal_pitch_deg;  /* the calcaneus' long (principal) axis to the ground (not the radiographic
                                  inclination, which takes the plantar tangent) */
  double mt1_declination_deg;  /* the first metatarsal's long axis to the ground */
} ff_foot_alignment;

/* The automatic alignment of surf (the bones as read, in the scan's frame) into footfe's frame,
 * as a map {A | t} (3x4 row-major; det -1 for a left foot): the ground the plane of the tripod
 * (the calcaneus' lowest point and the lowest points of the first and fifth metatarsal heads),
 * x from the heel to between the heads, y towards the first metatarsal, z up; the calcaneus
 * starts at x = 0 with its tuberosity at y = 0, and the lowest bone point stands the heel pad
 * (fat_pad: thickness_heel, else FF_ALIGN_HEEL_PAD) above the ground. Needs the landmarks heel,
 * talus and metatarsals 1 and 5. It depends on the bones' shapes only: moved, turned or mirrored
 * bones give the same aligned bones. */
int ff_foot_align(const ff_foot *f, const ff_surface *surf, double T[12], ff_foot_alignment *info, ff_ctx *ctx);
/* Read every bone (its scale and transform, then the scan's) into surf[f->nbone] (initialised
 * here) and move them by the scan's transform or alignment, which T receives (the identity
 * without one); info (may be NULL) gets the alignment's figures. */
int ff_foot_import(const ff_foot *f, ff_surface *surf, double T[12], ff_foot_alignment *info, ff_ctx *ctx);
/* Bone b's surface as its file(s) give it, times its scale and the scan's, moved by its own
 * transform (not by the scan's): a bone of several files is their surfaces in one (out is
 * initialised here). */
int ff_foot_bone_import(const ff_foot *f, int b, ff_surface *out, ff_ctx *ctx);

/* Write f as a model file (footfe-foot-1) that ff_foot_read reads back to it; comment (may be
 * NULL) goes first, as given (lines starting with '#'). */
int ff_foot_write(const ff_foot *f, const char *path, const char *comment, ff_ctx *ctx);

/* What ff_foot_map did. */
typedef struct ff_foot_map_report {
  int nbone, nmissing;       /* the template's bones found in the folder, and not */
  int nphalanx_toes;         /* of those found, toes made of their phalanges' files */
  int ndropped;              /* phalanx files left out of their toes: their surfaces cannot be meshed */
  char dropped[1024];        /* their file names (and toes) */
  char missing[1024];        /* the names of those not found */
  int nrerouted;             /* fascia ends and load-region parts moved from missing toes to their
                                metatarsal heads */
  int nignored;              /* surfaces in the folder that are no template bone (tibia, fibula, ...) */
  char ignored[1024];        /* their file names: not used */
  int npoints;               /* attachment points moved onto the user's bones */
  double mean_move, max_move;  /* how far the last step (onto the bone's surface) moved them (mm) */
  char worst[256];           /* the point that moved most */
  double affine_mean_move;   /* the same mean had the points been moved by the affine maps alone */
  int deformable;            /* the template's bones were warped onto the user's (ff_surface_register) */
  double reg_before_mean, reg_after_mean; /* mean over the bones of the template-user surface distance
                                             after the affine map and after the warp (mm) */
  double reg_before_max, reg_after_max;   /* the largest over all bones (mm) */
  char reg_worst[64];        /* the bone with the largest distance after the warp */
  double foot_scale;         /* the user's foot's size to the template's (cube root of the bones' volumes) */
  ff_foot_alignment alignment; /* the user's bones' alignment */
} ff_foot_map_report;

/* A model file for a folder of a user's bone surfaces (named as the template's bones:
 * calcaneus.stl, ...; any format assimp reads, file units times scale = mm) from the template
 * (the bundled meshes/foot.yaml): out is the template with the user's files, the bones without a
 * file removed as virtual surgery removes them, the scan transform the user's bones' automatic
 * alignment, and every attachment point, axis and box moved onto the user's bones (per bone by
 * the affine map that takes the template bone's volume centroid onto the user bone's and stretches
 * it along its principal axes to the user bone's extent along them, in their aligned frames, then
 * onto its surface; the rest with the foot's scale). */
typedef struct ff_foot_map_opts {
  double scale;              /* the files' units times scale = mm (1) */
  int affine_only;           /* 1: move the points by the per-bone affine maps alone (no warp) */
} ff_foot_map_opts;
void ff_foot_map_opts_default(ff_foot_map_opts *o);
int ff_foot_map(const ff_foot *tmpl, const char *dir, const ff_foot_map_opts *opt, ff_foot *out, ff_foot_map_report *rep,
                ff_ctx *ctx);

/* ------------------------------------------------------------------------------------------ */
/* Checking a model before meshing (footfe check)                                             */

typedef struct ff_foot_check_opts {
  double h;                  /* the mesh size the joint spaces are judged for (mm; default 2) */
  double max_gap;            /* the widest joint space cartilage may fill (mm; default 8, the mesher's) */
  double contact_gap;        /* bones closer than this that are not an articulation are reported (mm;
                                default 2.5: a contact that would get no cartilage) */
  int tolerate_self_crossing; /* 1: a surface crossing itself is a warning (as footfe mesh
                                 --tolerate-self-crossing meshes it), not an error */
  /* Each problem as one line "file:line: error|warning: ..." (error 1 or 0); the progress line
   * of a stage that took more than a second. Either may be NULL. */
  void (*problem)(void *data, int error, const char *line);
  void (*progress)(void *data, const char *line);
  void *data;
} ff_foot_check_opts;

typedef struct ff_foot_check_report {
  int nerror, nwarning;
  long ntriangles;           /* read */
  int nart_checked;          /* articulations whose joint space was measured */
  double min_gap;            /* the narrowest of those (mm; 0 if none) */
  int nparts_checked;        /* ligament ends and region parts whose point was checked */
  int aligned;               /* the scan's transform (or alignment) was applied */
  double transform[12];      /* that transform */
  ff_foot_alignment alignment; /* the automatic alignment's figures */
  double seconds;
} ff_foot_check_report;

void ff_foot_check_opts_default(ff_foot_check_opts *o);
/* Every check of the model's files and surfaces, all problems reported (not the first): missing
 * files; each surface closed, manifold, oriented, not crossing itself, in mm; no bone below the
 * ground; no two bones overlapping; every articulation's joint space measured (too wide for
 * cartilage: an error; narrower than h/2: a warning with the h that keeps it); bones close
 * together that are not an articulation; every ligament end's and region part's point within
 * its radius of its bone; missing landmarks. Returns FF_OK when it ran (rep says what it found),
 * an error code only when it could not (memory). */
int ff_foot_check(const ff_foot *f, const ff_foot_check_opts *o, ff_foot_check_report *rep, ff_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
