/* Sites of elevated stress and the comparison of two results (docs/sites.md).
 *
 * A result directory written by footfe run is read back (result.vtu through ff_vtu_read,
 * model_labels.json for what the VTU does not hold, summary.json for the case), each bone is
 * divided into six anatomical aspects, and each (bone, aspect) gets a site: its peak von Mises
 * stress, a robust figure a single bad element cannot make, where that is, the nearest named
 * landmark and whether a load or a rod is attached there. Sites are ranked and compared with
 * Table 4 of seed 001; two results (before and after surgery, or two resolutions) are compared
 * bone by bone, site by site and element by element (matched by position).
 * Units: mm, N, MPa. Frames: the result frame is that of result.vtu (the ground frame of the
 * run); the foot frame (x heel -> toes, y medial, z up, before the case's inclination) is
 * result = R foot + t with R, t from model_labels.json. */
#ifndef FOOTFE_SITES_H
#define FOOTFE_SITES_H

#include "footfe/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------------ */
/* The labels of a result (model_labels.json)                                                  */

enum { FF_LANDMARK_LOAD = 0, FF_LANDMARK_ROD = 1 };

/* A named place on a bone: a load region (or one part of it) or one end of a ligament bundle. */
typedef struct ff_landmark {
  char *name;        /* e.g. "Achilles tendon insertion (TS)", "plantar_aponeurosis_1 on calcaneus" */
  char *source;      /* the load region or bundle of the model file it comes from */
  int kind;          /* FF_LANDMARK_* */
  int bone;          /* index into ff_result_labels.bone, -1 if none */
  int active;        /* 1: the case applies a load there (rod ends: always 1) */
  double at[3];      /* centroid of its nodes (mm, result frame) */
  int nnode;
  int *node;         /* its nodes (0-based indices of result.vtu's points) */
} ff_landmark;

typedef struct ff_result_labels {
  int nnode, nhex, nrod;     /* the model they belong to (checked against result.vtu) */
  int nbone;
  char **bone;               /* bone names; result.vtu's cell data `bone` indexes them */
  int nbundle;
  char **bundle;             /* ligament bundle names */
  int *fascia;               /* nbundle: 1 for the plantar aponeurosis components */
  int *rod_bundle;           /* nrod: the bundle of each rod (result.vtu's line cells, in order) */
  double R[9], t[3];         /* result frame = R (row-major) foot frame + t */
  int nlandmark;
  ff_landmark *landmark;
} ff_result_labels;

#define FF_LABELS_FORMAT "footfe-labels-1"

void ff_result_labels_init(ff_result_labels *L);
void ff_result_labels_free(ff_result_labels *L);
/* model_labels.json (atomically; format FF_LABELS_FORMAT, docs/sites.md). */
int ff_result_labels_write(const char *path, const ff_result_labels *L, ff_ctx *ctx);
/* Read it back; a missing file is FF_ERR_IO, another format or a garbled file FF_ERR_INPUT. */
int ff_result_labels_read(const char *path, ff_result_labels *L, ff_ctx *ctx);

/* ------------------------------------------------------------------------------------------ */
/* A result directory read back                                                                */

typedef struct ff_result_dir {
  char *dir;
  /* summary.json */
  char *name;                /* the case's name */
  char *subphase;            /* the stance subphase (summary's "subphase", else the name if it is one of
                                the six or starts with one and '_', '-' or '.'), NULL if none */
  char *version;             /* footfe version that wrote it */
  int converged;
  double h_case;             /* the mesh size the run used (mm), 0 if not recorded */
  char *surgery;             /* what summary's "surgery" operations did ("done", joined by "; "), NULL if none */
  int has_grf;
  double grf[3];             /* ground reaction (N, result frame) */
  int has_plantar;
  double plantar_peak;       /* peak plantar pressure (MPa) */
  double contact_area;       /* plantar contact area (mm^2) */
  int nregion;
  char **region;             /* plantar footprint regions */
  double *region_force;      /* their vertical force (N) */
  /* result.vtu */
  int nnode;
  double *x;                 /* 3*nnode reference coordinates (result frame) */
  double *u;                 /* 3*nnode displacements (NULL if absent) */
  int nhex;
  int *hex;                  /* 8*nhex */
  double *vm;                /* nhex von Mises (MPa) */
  int *bone;                 /* nhex: bone index or -1 */
  int *tissue;               /* nhex: FF_TISSUE_* */
  int nrod;
  int *rod;                  /* 2*nrod */
  double *rod_force;         /* nrod axial force (N) */
  ff_result_labels labels;
} ff_result_dir;

void ff_result_dir_init(ff_result_dir *r);
void ff_result_dir_free(ff_result_dir *r);
/* Read result.vtu, model_labels.json and summary.json of a footfe run directory. A missing
 * directory or file, a garbled file, or files that do not belong together (counts differ, an
 * older format) is an error naming the file and what is wrong. */
int ff_result_dir_read(const char *dir, ff_result_dir *r, ff_ctx *ctx);
/* The six subphases of seed 001 ("initial_contact", ... "toe_off"): 1 if name is one. */
int ff_subphase_known(const char *name);

/* ------------------------------------------------------------------------------------------ */
/* Sites                                                                                       */

/* Third of the bone along its long axis (posterior to anterior). */
enum { FF_THIRD_POSTERIOR = 0, FF_THIRD_MIDDLE = 1, FF_THIRD_ANTERIOR = 2 };

typedef struct ff_site {
  int bone, aspect;          /* bone index, FF_BONE_ASPECT_* (footfe/foot.h) */
  int nelem;                 /* the bone's elements in this aspect */
  double max_vm;             /* largest element von Mises (MPa) */
  int max_elem;              /* that element (hex index) */
  double robust_vm;          /* the robust figure (MPa): the largest, over the aspect's elements, of the
                                lower median of von Mises over the bone's elements within `radius` */
  int robust_elem;           /* the element where it is: the site */
  double at[3];              /* the site's element centroid (mm, result frame) */
  double at_foot[3];         /* the same in the foot frame */
  int third;                 /* FF_THIRD_* of the site */
  int landmark;              /* nearest landmark (on the same bone if it has any), -1 if none */
  double landmark_dist;      /* mm */
  int attachment;            /* an active load region or rod end at the site (a node within h of the site's
                                element centroid), the landmark's index; -1 if none */
  int elevated;              /* 1: robust_vm >= bone_share x its bone's highest and >= model_share x the
                                model's highest (ff_sites_opts) */
  int rank;                  /* 1-based, by robust_vm, descending */
} ff_site;

typedef struct ff_sites_opts {
  double radius;             /* robust figure's ball (mm); <= 0: max(3, 1.5 h) */
  double bone_share;         /* elevated: share of the bone's highest robust figure (default 0.8) */
  double model_share;        /* elevated: share of the model's highest (default 0.1) */
} ff_sites_opts;

void ff_sites_opts_default(ff_sites_opts *o);

typedef struct ff_sites {
  double h;                  /* element size: median edge length of the bone elements (mm) */
  double radius;             /* the ball used (mm) */
  int nbone;
  double *centre;            /* 3*nbone: bone centroids (foot frame) */
  double *axes;              /* 9*nbone: per bone e1 (long axis, anterior), e2 (medial), e3 (dorsal) */
  double *sd;                /* 3*nbone: standard deviation of the bone's element centroids along e_k */
  double *bone_max;          /* nbone: largest element von Mises (0 without elements) */
  double *bone_robust;       /* nbone: largest robust figure */
  int *bone_nelem;           /* nbone */
  double *centroid;          /* 3*nhex element centroids (result frame) */
  double *centroid_foot;     /* 3*nhex element centroids (foot frame) */
  int *aspect;               /* nhex: FF_BONE_ASPECT_* of bone elements, -1 for other tissue */
  double *robust;            /* nhex: the ball median of bone elements, 0 elsewhere */
  int nsite;
  ff_site *site;             /* ranked by robust_vm, descending; one per (bone, aspect) with elements */
} ff_sites;

void ff_sites_init(ff_sites *s);
void ff_sites_free(ff_sites *s);
/* Sites of a result (docs/sites.md, "Rules"). o may be NULL (defaults). */
int ff_sites_compute(const ff_result_dir *r, const ff_sites_opts *o, ff_sites *s, ff_ctx *ctx);
/* The site of (bone, aspect), NULL if that bone has no elements there. */
const ff_site *ff_sites_find(const ff_sites *s, int bone, int aspect);
/* Six-sector aspect of a point p relative to a bone frame (centre c, axes E as in ff_sites.axes,
 * standard deviations sd): the axis with the largest |(p - c) . e_k| / sd_k, its sign choosing
 * anterior/posterior, medial/lateral, dorsal/plantar. */
int ff_sites_aspect_of(const double p[3], const double c[3], const double E[9], const double sd[3]);

/* ------------------------------------------------------------------------------------------ */
/* Table 4 of seed 001                                                                         */

typedef struct ff_table4_row {
  char *subphase;
  char *bone;                /* a bone or a group: "cuneiforms", "metatarsals_1_3" */
  char *aspect;              /* Table 4 codes: Pl, D, L, M, A, Ps, or two joined by '-' (Ps-M) */
  double max_vm;             /* MPa */
  int line;
} ff_table4_row;

typedef struct ff_table4 {
  char *path;
  int n;
  ff_table4_row *row;
} ff_table4;

void ff_table4_init(ff_table4 *t);
void ff_table4_free(ff_table4 *t);
/* Read cases/reference/elevated_stress_sites.csv (# comments, a header
 * subphase,bone,aspect,max_von_mises_mpa, then rows); errors at file:line. */
int ff_table4_read(const char *path, ff_table4 *t, ff_ctx *ctx);
/* The bones of a Table 4 bone entry (a bone name, "cuneiforms", "metatarsals_I_J"): indices
 * into names[] written to out (up to nout); the count, 0 if none is present. */
int ff_table4_bones(const char *entry, int nname, char *const *names, int *out, int nout);
/* Aspect bits (1 << FF_BONE_ASPECT_*) of a Table 4 aspect code; 0 for an unknown code. */
unsigned ff_table4_aspects(const char *code);

typedef struct ff_table4_match {
  int row;                   /* index into ff_table4.row */
  int nbones;                /* the row's bones present in the result */
  int matched;               /* 1: one of the row's (bone, aspect) sites is elevated */
  int site;                  /* footfe's site for the row: the elevated one with the highest robust figure if
                                matched, else the row's highest; index into ff_sites.site, -1 if none */
  double ratio;              /* site's robust figure / Table 4 value (NaN without a site) */
  double ratio_max;          /* site's max / Table 4 value */
} ff_table4_match;

/* Every row of `subphase` matched against the sites: *m (allocated, *nm rows; free()) and the
 * count of matched rows. No row for the subphase (or subphase NULL): *nm = 0. */
int ff_table4_compare(const ff_table4 *t, const char *subphase, const ff_result_dir *r, const ff_sites *s,
                      ff_table4_match **m, int *nm, int *nmatched, ff_ctx *ctx);

/* ------------------------------------------------------------------------------------------ */
/* Writing the sites                                                                           */

typedef struct ff_sites_report {
  const ff_result_dir *r;
  const ff_sites *s;
  const ff_table4 *table4;     /* NULL: not available (why says so) */
  const char *table4_why;      /* reason without Table 4 */
  const ff_table4_match *match;
  int nmatch, nmatched;
  int pictures;                /* 1: sites_<bone>.png for each loaded bone */
} ff_sites_report;

/* sites.csv, sites_table4.csv, sites.md and the pictures into dir (each file atomically). On an
 * error the files this call already wrote are removed. */
int ff_sites_write(const char *dir, const ff_sites_report *rep, ff_ctx *ctx);
/* Loaded bones (those drawn): highest robust figure >= 0.1 x the model's highest. */
int ff_sites_bone_loaded(const ff_sites *s, int bone);

/* ------------------------------------------------------------------------------------------ */
/* Comparing two results                                                                       */

enum { FF_SITE_SAME = 0, FF_SITE_APPEARS = 1, FF_SITE_VANISHES = 2, FF_SITE_MOVES = 3 };

/* Distance beyond which a site that is elevated in both results has moved (mm). */
#define FF_SITE_MOVE_MM 5.0

/* Names in the comparison point into the two results' labels: valid while those live. */
typedef struct ff_compare_bone {
  const char *name;
  int in[2];                 /* present (with elements) before / after */
  double max[2], robust[2];  /* MPa */
} ff_compare_bone;

typedef struct ff_compare_site {
  const char *bone;
  int aspect;
  int in[2];                 /* the site exists before / after */
  int elevated[2];
  double robust[2], max[2];  /* MPa (0 where absent) */
  double dist;               /* distance between the two sites (mm, foot frame; NaN unless both exist) */
  int change;                /* FF_SITE_*; among elevated sites only (SAME otherwise) */
} ff_compare_site;

typedef struct ff_compare_value {
  const char *name;
  int in[2];
  double v[2];
} ff_compare_value;

typedef struct ff_compare {
  double tol;                /* element matching tolerance (mm): max of the two element sizes */
  int nbone;
  ff_compare_bone *bone;
  int nsite;
  ff_compare_site *site;
  int nbundle;
  ff_compare_value *bundle;  /* ligament and fascia bundle forces (N) */
  int *bundle_fascia;
  int nregion;
  ff_compare_value *region;  /* plantar region forces (N) */
  double grf[2][3];
  int has_grf[2];
  double plantar_peak[2], contact_area[2];
  int has_plantar[2];
  /* Element matching: for each hex of AFTER the matched hex of BEFORE (same tissue, same bone
   * name, nearest centroid in the foot frame within tol), -1 if none. */
  int nhex;
  int *match;
  double *match_dist;        /* mm */
  int nmatched;
  int nmatched_bone;         /* matched bone elements */
  double max_abs_delta;      /* largest |after - before| von Mises over matched bone elements (MPa) */
} ff_compare;

void ff_compare_init(ff_compare *c);
void ff_compare_free(ff_compare *c);
int ff_compare_compute(const ff_result_dir *before, const ff_sites *sb, const ff_result_dir *after,
                       const ff_sites *sa, ff_compare *c, ff_ctx *ctx);
/* compare.md, compare_bones.csv, compare_sites.csv, compare_forces.csv, difference.vtu and the
 * pictures into dir (atomically each; on an error what this call wrote is removed). */
int ff_compare_write(const char *dir, const ff_result_dir *before, const ff_sites *sb, const ff_result_dir *after,
                     const ff_sites *sa, const ff_compare *c, ff_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
