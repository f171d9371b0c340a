/* Virtual surgery (docs/surgery.md): operations on the foot model applied before it is meshed
 * and solved, from a case file's `surgery:` list or from footfe run's options:
 *
 *   remove_bone       a bone with its cartilage, every ligament bundle attached to it, its
 *                     fat-pad covers and the region parts on it (a load on a region that is gone
 *                     must be re-attached or dropped: an error otherwise, naming the load);
 *   remove_ligament   a whole bundle, or some of its rods (partial release: the rest keep their
 *                     share of the bundle's law);
 *   cut               every bone by a plane, with what lies beyond it (bones wholly beyond are
 *                     removed as by remove_bone, the ones it crosses are cut and capped, the soft
 *                     tissue closes flat on the plane): an amputation or a ray resection;
 *   fuse              an articulation meshed as bone of its first bone (arthrodesis);
 *   scale             a tissue's stiffness times a factor, in a region (a bone, a box, a ball)
 *                     or for a bundle;
 *   reattach / drop   a load moved to another region, or taken out of the case.
 *
 * ff_surgery_apply edits the model file in memory (ff_foot), the tendon lines and the case's
 * loads, and checks that what remains is one supported body; the mesh-level operations (the cut's
 * planes, the fusions, the partial releases, the stiffness scales) then happen in ff_foot_build
 * (ff_foot_build_opts.surgery), which records what each did. Units mm; planes and regions are in
 * the model file's frame (before any positioning). */
#ifndef FOOTFE_SURGERY_H
#define FOOTFE_SURGERY_H

#include "footfe/core.h"
#include "footfe/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

struct ff_foot;
struct ff_tendons;
struct ff_case;

typedef enum {
  FF_SURGERY_REMOVE_BONE = 0,
  FF_SURGERY_REMOVE_LIGAMENT,
  FF_SURGERY_CUT,
  FF_SURGERY_FUSE,
  FF_SURGERY_SCALE,
  FF_SURGERY_REATTACH,
  FF_SURGERY_DROP_LOAD,
  FF_SURGERY_NKIND
} ff_surgery_kind;

/* The keys of the operations in a case file's `surgery:` list (remove_bone, ...). */
extern const char *const ff_surgery_kind_name[FF_SURGERY_NKIND];

/* Where a scale acts. */
typedef enum {
  FF_WHERE_ALL = 0,   /* every element of the tissue */
  FF_WHERE_BONE,      /* the elements of one bone (bone tissue), or of the articulations and pad
                         parts at that bone (cartilage: its articulations; fat pad: its covers'
                         elements are not told apart, so not allowed) */
  FF_WHERE_BOX,       /* elements whose reference centroid lies in the box */
  FF_WHERE_BALL,      /* elements whose reference centroid lies within radius of a point */
  FF_WHERE_BUNDLE     /* the rods of one ligament bundle (rod tissues) */
} ff_surgery_where;

typedef struct ff_surgery_op {
  ff_surgery_kind kind;
  char *name;          /* the bone, bundle, load or tissue (tissue-set key: bone, cartilage,
                          fat_pad, ligament, plantar_fascia) it acts on; NULL for a cut */
  char *name2;         /* fuse: the second bone; reattach: the new region */
  int nrods;           /* remove_ligament: rods removed by number (1-based, in the bundle's
                          order); 0 = the whole bundle */
  int *rods;
  double point[3], normal[3]; /* cut: removed is what lies where (x - point).normal > 0 */
  int nbones;          /* cut: the bones it cuts (names; 0 = every bone, and all soft tissue beyond);
                          with bones, only their parts beyond the plane go, with the soft tissue
                          nearer to those parts than to any other bone (a ray resection) */
  char **bones;
  int *bone_ids;       /* their indices in the model as read (resolved) */
  double factor;       /* scale: > 0 */
  ff_surgery_where where;
  char *where_name;    /* FF_WHERE_BONE / FF_WHERE_BUNDLE */
  double box[6];       /* FF_WHERE_BOX: lo[3], hi[3] */
  double at[3], radius; /* FF_WHERE_BALL */
  char *origin;        /* "file:line:col" of the entry, or "option --remove ..."; for messages */
  char *note;          /* the entry's note (why, as the surgeon would say it), may be NULL */
  /* Filled when applied (ff_surgery_apply, then ff_foot_build). */
  int bone, bone2;     /* resolved bone indices of the edited model (-1) */
  int bundle, art;     /* resolved bundle / articulation (-1) */
  int tissue;          /* scale: the tissue (FF_FOOT_MAT_*) */
  int count;           /* rods removed, elements fused or scaled, bones cut */
  char done[768];      /* what it did, one line (for summary.json and the report) */
} ff_surgery_op;

/* A cut as ff_foot_build needs it (model frame). */
typedef struct ff_surgery_cut {
  double plane[4];           /* {n (unit), d}: beyond is n.x > d */
  unsigned char *bone;       /* per bone of the edited model: 1 if the plane cuts it; NULL: every bone */
  int nremoved;              /* with bone: the parts of its bones beyond the plane, as they were */
  ff_surface *removed;
} ff_surgery_cut;

typedef struct ff_surgery {
  int nop;
  ff_surgery_op *op;
  /* Set by ff_surgery_apply for ff_foot_build. */
  int ncut;
  ff_surgery_cut *cut;
} ff_surgery;

void ff_surgery_init(ff_surgery *s);
void ff_surgery_free(ff_surgery *s);
/* A new operation at the end of the list (zeroed but for bone/bone2/bundle/art = -1 and factor
 * 1); NULL on allocation failure (recorded in ctx). */
ff_surgery_op *ff_surgery_add(ff_surgery *s, ff_surgery_kind kind, ff_ctx *ctx);

/* Parse one command-line operation: --remove NAME[:R1,R2,...] (a bone or a bundle, by name; with
 * rods: those rods of the bundle), --cut PX,PY,PZ,NX,NY,NZ[@BONE,BONE...], --fuse A,B, --scale
 * TISSUE=FACTOR[@BONE|@BUNDLE], --reattach LOAD=REGION, --drop-load LOAD. The model decides
 * later whether a --remove names a bone or a bundle (FF_SURGERY_REMOVE_BONE is set and
 * ff_surgery_apply turns it into a bundle removal if no bone has the name). */
int ff_surgery_parse_option(ff_surgery *s, const char *option, const char *value, ff_ctx *ctx);

/* Apply the model-level operations in order: f (the model file, edited in place), t (its tendon
 * lines, may be NULL; path points on removed bones are dropped) and c (the case, may be NULL:
 * loads re-attached or dropped; every load must still have its regions). Then check that every
 * remaining bone is joined to the talus (by articulations and ligaments) and that some pad still
 * reaches the ground. Every problem is FF_ERR_INPUT at the operation's origin: an unknown bone or
 * bundle (the message lists the names), a cut that removes everything or nothing, bones that do
 * not articulate, a loose bone, a load left without its region, ... The cut planes are put in
 * s->cut for ff_foot_build. */
int ff_surgery_apply(ff_surgery *s, struct ff_foot *f, struct ff_tendons *t, struct ff_case *c, ff_ctx *ctx);

/* One line saying what op did: its done text and, for the mesh-level part, count (the
 * ff_foot_mesh's surgery_count: elements fused or scaled, rods removed). */
void ff_surgery_describe(const ff_surgery_op *op, int count, char *buf, size_t size);

#ifdef __cplusplus
}
#endif
#endif
