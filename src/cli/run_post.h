/* The post-processed results of one case run (run_post.c): plantar pressure and SIP, stresses per
 * bone, cartilage tension, ligament forces, and the pictures. */
#ifndef FF_RUN_POST_H
#define FF_RUN_POST_H

#include "cli/run_job.h"
#include "footfe/plantar.h"

/* Names are copies: the stance report reads them after each subphase's job is freed. */
#define FF_RUN_NAME 96
typedef struct ff_run_bone {
  char name[FF_RUN_NAME];
  int nelem;
  double max_vm;   /* largest element von Mises (MPa) */
  double p99_vm;   /* 99th percentile over the bone's elements (MPa) */
  double at[3];    /* centroid of the element with the largest (reference, mm) */
} ff_run_bone;

typedef struct ff_run_ligament {
  char name[FF_RUN_NAME];
  int fascia;
  int rods, taut, overstretched;
  double force;    /* sum of its rods' forces (N) */
} ff_run_ligament;

typedef struct ff_run_joint {
  char a[FF_RUN_NAME], b[FF_RUN_NAME]; /* the articulation's bones */
  int nelem;
  double max_vm, mean_vm; /* over its cartilage elements (MPa) */
} ff_run_joint;

struct ff_run_post {
  ff_plantar_grid grid;
  ff_sip sip;
  int nbone;
  ff_run_bone *bone;
  int nlig;
  ff_run_ligament *lig;
  double cart_max_principal; /* largest principal stress in cartilage (MPa); > 0 is tension */
  int cart_tension, ncart;   /* cartilage elements with a principal stress above 10 kPa, of all */
  double pad_max_vm;
  int njoint;
  ff_run_joint *joint;
  /* The arch (navicular, cuneiforms, cuboid, metatarsals): the mean of the most compressive
   * principal stress of the elements on the bones' dorsal aspects and of the most tensile of those
   * on their plantar aspects (MPa). */
  double arch_dorsal_s3, arch_plantar_s1;
  double lpl_insertion_vm;   /* largest von Mises of calcaneus elements within 5 mm of the long
                                plantar ligament's calcaneal rod ends (MPa) */
  double mt3_peak_at;        /* where metatarsal_3's largest von Mises lies along it: 0 proximal
                                end, 1 distal end (NaN without the bone) */
  /* the plantar input kept for the writers */
  double *xy, *force, *area;
  int *face, nface, *region;
};
typedef struct ff_run_post ff_run_post;

int ff_run_post_compute(const ff_run_job *job, ff_run_post *p, ff_ctx *ctx);
int ff_run_post_write(const ff_run_job *job, const ff_run_post *p, const char *outdir, ff_ctx *ctx);
void ff_run_post_free(ff_run_post *p);
/* report.md: the case, its loads, reactions, plantar pressure, bones, ligaments (with the pictures). */
int ff_run_report(const char *path, const ff_run_job *job, const ff_run_post *p, double t_wall, ff_ctx *ctx);

#endif
