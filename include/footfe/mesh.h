/* Geometry to hexahedra: closed triangle surfaces of the bones (imported with assimp), their
 * checks, and the voxel hex8 mesher that fills bones, the cartilage of the articulations and the
 * plantar fat pad, smooths the staircase and reports the mesh quality.
 *
 * Plain struct-of-arrays, 0-based indices, mm. Every fallible function returns FF_OK or an
 * error code recorded in ctx (the last argument). Geometry problems in user input are
 * FF_ERR_INPUT with a message saying what is wrong and where (surface name, count, first
 * coordinates). */
#ifndef FOOTFE_MESH_H
#define FOOTFE_MESH_H

#include "footfe/core.h"
#include "footfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------------ */
/* Triangle surfaces                                                                          */

/* A triangle surface. Triangles are counter-clockwise seen from outside (outward normal by the
 * right-hand rule) once ff_surface_validate has accepted it. All arrays are owned. */
typedef struct ff_surface {
  char *name;  /* where it came from (file path or a label), used in messages; may be NULL */
  int nvert;
  double *x;   /* 3*nvert vertex coordinates (mm) */
  int ntri;
  int *tri;    /* 3*ntri vertex indices */
} ff_surface;

void ff_surface_init(ff_surface *s);
void ff_surface_free(ff_surface *s);
/* Deep copy of src into dst (dst need not be initialised; it is overwritten). */
int ff_surface_copy(const ff_surface *src, ff_surface *dst, ff_ctx *ctx);
/* Add src's vertices and triangles to dst (a surface of several closed pieces; dst keeps its name). */
int ff_surface_append(ff_surface *dst, const ff_surface *src, ff_ctx *ctx);
/* Build from arrays (copied). name may be NULL. */
int ff_surface_set(ff_surface *s, const char *name, int nvert, const double *x, int ntri, const int *tri,
                   ff_ctx *ctx);

/* Read any format assimp reads (STL ascii/binary, OBJ, PLY, OFF, glTF, ...). All meshes of the
 * scene are merged with their node transforms, polygons triangulated (points and lines
 * dropped), vertices welded by position (ff_surface_weld with FF_WELD_REL_TOL), then
 * x' = A (scale x) + t applied, with transform = {A row-major 3x3 | t} as 12 numbers
 * {a00 a01 a02 t0, a10 a11 a12 t1, a20 a21 a22 t2}, or NULL for the identity. A transform with
 * negative determinant mirrors the surface; the triangles are then reversed to stay outward.
 * Unreadable or empty files: FF_ERR_INPUT naming the file and assimp's message. */
int ff_surface_import(const char *path, double scale, const double *transform, ff_surface *out, ff_ctx *ctx);

/* Default weld tolerance, relative to the bounding-box diagonal. */
#define FF_WELD_REL_TOL 1e-6
/* Merge vertices closer than rel_tol * (bounding-box diagonal). Deterministic: each vertex is
 * merged into the lowest-numbered earlier kept vertex within the tolerance; unused vertices are
 * removed, the order of the kept ones is preserved. *nmerged (may be NULL) = vertices removed. */
int ff_surface_weld(ff_surface *s, double rel_tol, int *nmerged, ff_ctx *ctx);
/* Apply x' = A (scale x) + t in place (transform as in ff_surface_import, NULL = identity). */
void ff_surface_transform(ff_surface *s, double scale, const double *transform);
/* Reverse every triangle (swap its second and third vertex). */
void ff_surface_flip(ff_surface *s);

/* Closed-form measures. Signed volume by the divergence theorem (sum over triangles of
 * x0 . (x1 x x2) / 6): positive for an outward surface. */
double ff_surface_volume(const ff_surface *s);
double ff_surface_area(const ff_surface *s);
/* The principal (longest) axis of the surface's vertices (unit; its sign is arbitrary), by power
 * iteration on their covariance. */
void ff_surface_long_axis(const ff_surface *s, double e[3]);
/* Volume (signed: negative for an inside-out surface), volume centroid c and volume covariance
 * C = (1/V) int (x - c)(x - c)^T dV (row-major 3x3, mm^2) of a closed surface. */
void ff_surface_volume_moments(const ff_surface *s, double c[3], double *vol, double C[9]);
/* bbox = {xmin, ymin, zmin, xmax, ymax, zmax}; zeros for an empty surface. */
void ff_surface_bbox(const ff_surface *s, double bbox[6]);
/* Winding number of the closed surface about p, counted exactly along the ray from p in +x with
 * a symbolic perturbation of the ray (consistent on shared edges and vertices, so a point is
 * counted once even when the ray hits an edge): 1 inside an outward surface, 0 outside, -1
 * inside a reversed one. O(ntri) per call; the voxeliser uses the same rule per grid column. */
int ff_surface_winding(const ff_surface *s, const double p[3]);

/* Distance from p to the surface; q (may be NULL) gets the closest point and tri (may be NULL)
 * its triangle (-1 for an empty surface, distance HUGE_VAL). O(ntri) per call. */
double ff_surface_closest(const ff_surface *s, const double p[3], double q[3], int *tri);

/* ------------------------------------------------------------------------------------------ */
/* Non-rigid registration (mesh/register.c)                                                   */

/* A smooth warp of space, p -> p + the sum over its levels of a normalised-Gaussian mean of the
 * pulls at the level's points (the source's vertices gathered in cells of half its width). */
typedef struct ff_warp {
  int nlevel;
  double *sigma;     /* nlevel: each level's width (mm) */
  int *start;        /* nlevel + 1: level l's points are start[l] .. start[l + 1] of c, wr, w */
  double *c;         /* 3 per point: their places (mm) */
  double *wr;        /* 3 per point: mass times pull (summed over the level's iterations) */
  double *w;         /* per point: mass */
} ff_warp;

typedef struct ff_register_report {
  double before_mean, before_max; /* symmetric surface distance before (area-weighted mean, largest; mm) */
  double after_mean, after_max;   /* and after the warp */
  int iterations;
} ff_register_report;

void ff_warp_init(ff_warp *w);
void ff_warp_free(ff_warp *w);
/* Fit a warp that carries surface `from` onto `to` (both closed, in the same frame, roughly
 * aligned already, e.g. by an affine map): coarse to fine, from the source's radius of gyration
 * to a tenth of it (docs/foot_model.md, "Deformable registration"). Identical surfaces
 * give the identity. */
int ff_surface_register(const ff_surface *from, const ff_surface *to, ff_warp *w, ff_register_report *rep, ff_ctx *ctx);
/* q = the warp of p (q may alias p). */
void ff_warp_apply(const ff_warp *w, const double p[3], double q[3]);

/* What ff_surface_check found. Counts are 0 when the property holds; *_at is the location
 * (mm) of the first instance found (in a deterministic order). */
typedef struct ff_surface_report {
  int nvert, ntri;
  int nboundary_edges;       /* edges used by one triangle only (holes) */
  double boundary_at[3];     /* midpoint of the first */
  int nnonmanifold_edges;    /* edges used by more than two triangles */
  double nonmanifold_at[3];
  int nnonmanifold_verts;    /* vertices whose triangle fan is not a single disc/fan */
  double nonmanifold_vert_at[3];
  int ninconsistent_edges;   /* two-triangle edges traversed in the same direction by both */
  int nunbalanced_edges;     /* edges not traversed as often a->b as b->a (boundary edges
                                included): 0 means a closed oriented 2-cycle, for which the
                                winding number (and so the voxeliser) is well defined even if
                                the surface is not manifold */
  double unbalanced_at[3];
  double inconsistent_at[3];
  int ndegenerate;           /* triangles with a repeated vertex or (near) zero area */
  double degenerate_at[3];   /* centroid of the first */
  int nself_intersections;   /* pairs of non-adjacent triangles that cross */
  double self_intersection_at[3];
  int ncomponents;           /* edge-connected components of triangles */
  int reversed;              /* 1 if orientation is consistent but signed volume is negative */
  double volume;             /* signed volume (mm^3) */
  double area;               /* mm^2 */
  double bbox[6];
} ff_surface_report;

/* Inspect s without changing it. Geometry problems are reported in rep, not as errors (only
 * FF_ERR_MEMORY can be returned). Self-intersection tests use a uniform grid; coplanar
 * touching triangles are not counted. */
int ff_surface_check(const ff_surface *s, ff_surface_report *rep, ff_ctx *ctx);
/* Whether a report shows a defect of topology ff_surface_validate refuses: boundary edges,
 * non-manifold edges or vertices, degenerate triangles, inconsistently oriented edges. */
static inline int ff_surface_report_topology_bad(const ff_surface_report *r) {
  return r->nboundary_edges || r->nnonmanifold_edges || r->nnonmanifold_verts || r->ndegenerate || r->ninconsistent_edges;
}
/* Check s and accept it as a closed solid, or return FF_ERR_INPUT for the first problem (in the
 * order: empty, boundary edges, non-manifold edges/vertices, degenerate faces, inconsistent
 * orientation, self-intersections) with a message naming s->name, the count and the first
 * location. A consistently reversed surface is flipped in place (rep->reversed tells). rep may
 * be NULL. */
int ff_surface_validate(ff_surface *s, ff_surface_report *rep, ff_ctx *ctx);

/* Overlap of two closed solids: vertices of a inside b and of b inside a (winding number), and
 * crossing triangle pairs. */
typedef struct ff_overlap_report {
  int nverts_inside;       /* vertices of either surface inside the other */
  double vert_at[3];
  int ncrossing;           /* triangle pairs (one of a, one of b) that intersect */
  double crossing_at[3];
} ff_overlap_report;
int ff_surface_overlap(const ff_surface *a, const ff_surface *b, ff_overlap_report *rep, ff_ctx *ctx);
/* The smallest distance between two surfaces if below cap (*dist = cap otherwise), and where
 * (pa on a, pb on b; may be NULL): every vertex of each against the other's triangles, on a
 * bounding-box tree. Disjoint closed surfaces only (for overlapping ones it is not the depth). */
int ff_surface_distance(const ff_surface *a, const ff_surface *b, double cap, double *dist, double pa[3], double pb[3],
                        ff_ctx *ctx);
/* Every pair (i < j) of n disjoint-or-not closed surfaces at once, each surface's indexes built
 * once: out[i*n + j].overlap as ff_surface_overlap gives it and, when they do not overlap,
 * .dist (and .pa, .pb) as ff_surface_distance with cap[i*n + j] (0 when they overlap). */
typedef struct ff_pair_report {
  ff_overlap_report overlap;
  double dist;
  double pa[3], pb[3];
} ff_pair_report;
int ff_surfaces_pairs(int n, const ff_surface *s, const double *cap, ff_pair_report *out, ff_ctx *ctx);
/* Validate n surfaces (ff_surface_validate each) and check every pair for overlap; the first
 * problem is FF_ERR_INPUT naming both surfaces. */
int ff_surfaces_validate(int n, ff_surface *s, ff_ctx *ctx);

/* The part of a closed outward surface on the side n.x <= d of a plane (n need not be unit; d is
 * then taken as n.x <= d as given), with each loop of the section closed by a flat cap
 * (virtual surgery: src/mesh/clip.c). *state: 1 cut, 0 nothing lay beyond (out is a copy), -1
 * nothing lay on the kept side (out is empty). The plane moves by at most ~1e-8 of the
 * surface's size so that no vertex lies on it. A section with a hole or a loop crossing itself
 * is FF_ERR_INPUT naming the surface and the place. */
int ff_surface_clip(const ff_surface *s, const double n[3], double d, ff_surface *out, int *state, ff_ctx *ctx);
/* Test shapes (also handy for users): an icosphere of 20*4^level triangles, and a box. */
int ff_surface_make_sphere(ff_surface *s, const double centre[3], double radius, int level, ff_ctx *ctx);
int ff_surface_make_box(ff_surface *s, const double lo[3], const double hi[3], ff_ctx *ctx);

/* ------------------------------------------------------------------------------------------ */
/* Hex8 mesher                                                                                */

enum { FF_TISSUE_BONE = 0, FF_TISSUE_CARTILAGE = 1, FF_TISSUE_FAT_PAD = 2, FF_NTISSUE = 3 };

/* Node flags (bit mask). */
enum {
  FF_NODE_SKIN = 1u,         /* on the outer boundary of the meshed body */
  FF_NODE_BONE_SURFACE = 2u, /* on the boundary of a bone's elements (skin or interface) */
  FF_NODE_INTERFACE = 4u,    /* shared by elements of different tissue or owner */
  FF_NODE_GROUND = 8u,       /* fat-pad node on the flat sole: on the ground plane z = z_ground
                                where the skin is that plane (kept there); the nodes of the
                                rounded edges that leave the ground are not flagged */
  FF_NODE_MOVED = 16u,       /* moved by the smoothing */
  FF_NODE_BRIDGE = 32u       /* on a bridge between the pieces of one bone: not projected onto
                                the bone's surfaces, between which it lies */
};

/* Kinds of soft-tissue part (docs/mesher.md 3.4). */
typedef enum {
  FF_FATPAD_FILL = 0,  /* the soft tissue fills from the ground up to the part (heel, metatarsal pads) */
  FF_FATPAD_LAYER = 1  /* a layer of constant thickness under the part, following it wherever it is (toes) */
} ff_fatpad_kind;

/* A part of a bone's plantar aspect covered by the plantar soft tissue: the bone's voxels whose
 * centre lies in the fraction [from, to] of the bone's x extent (0 = posterior end, 1 = anterior
 * end), e.g. {calcaneus, 0, 1} or a metatarsal head {metatarsal_1, 0.75, 1}. The fields after
 * `to` may be left 0: a FILL part whose ground edge is rounded with the default radius. */
typedef struct ff_fatpad_part {
  int bone;
  double from, to;
  ff_fatpad_kind kind; /* FILL (0, the default) or LAYER */
  double thickness;  /* LAYER: thickness of the layer under the bone's plantar surface (mm, > 0) */
  double radius;     /* FILL: radius (mm) of the skin's rounded edge where it leaves the ground;
                        <= 0: the part's own pad thickness (its lowest point above the ground, at
                        least h), e.g. 17 mm under the calcaneus; at most fatpad_margin + 0.8 x
                        the inscribed radius of the part's footprint (docs/mesher.md 3.4) */
} ff_fatpad_part;

typedef struct ff_mesh_input {
  int nbone;
  const ff_surface *bone;        /* nbone closed, outward, already placed surfaces */
  const char *const *bone_name;  /* nbone names for messages, or NULL (then surface names) */
  int nart;
  const int *art;                /* 2*nart bone indices joined by cartilage */
  const char *const *art_where;  /* nart "file:line" of each articulation for messages, or NULL */
  const double *art_max_gap;     /* nart: each joint's widest space for cartilage (mm, > 0), or NULL / 0:
                                    ff_mesh_opts.cartilage_max_gap */
  const double *art_slack;       /* nart: each joint's cartilage slack (mm, >= 0), or NULL / < 0: the
                                    options' */
  int nfat;
  const ff_fatpad_part *fat;     /* fat-pad parts (nfat = 0: no fat pad) */
  const int *bone_pieces;        /* nbone: the closed surfaces each bone is made of (a toe given as
                                    its phalanges), or NULL (one each). A bone of several is meshed
                                    as one body: its pieces bridged by bone across the spaces
                                    between them (as an arthrodesis), where the cartilage of an
                                    articulation would lie; docs/mesher.md */
} ff_mesh_input;

/* A plane cutting the body (virtual surgery), in the mesh's frame. Beyond it is n.x > d. With
 * nremoved = 0 nothing beyond it is meshed and the pad's skin closes flat on it everywhere; else
 * only what lies beyond it and nearer to one of the removed surfaces (the parts of the bones it
 * cuts that lie beyond it, as they were before the cut) than to any bone meshed: a ray resection
 * takes its ray's soft tissue and leaves the neighbours'. The bones themselves are cut by the
 * caller (ff_surface_clip), so that their nodes are projected onto the cut surface. */
typedef struct ff_mesh_cut {
  double plane[4];           /* {n (unit), d} */
  int nremoved;
  const ff_surface *removed;
} ff_mesh_cut;

typedef struct ff_mesh_opts {
  double h;                  /* voxel edge (mm); default FF_MESH_DEFAULT_H */
  double z_ground;           /* ground plane (mm), default 0; a grid plane of voxel faces */
  double cartilage_slack;    /* cartilage fills voxels with d_a + d_b <= gap + slack (mm); default h */
  double cartilage_max_gap;  /* max distance (mm) of a cartilage voxel from either bone; default 8 */
  double fatpad_margin;      /* soft tissue beyond the bony outline of FILL parts (mm): the skin's
                                side walls stand this far outside it; default 4 */
  double fatpad_xrange[2];   /* FILL parts anchor the pad only in columns whose centre has
                                xmin <= x <= xmax (foot.yaml's fat_pad.x_range); the skin then
                                ends fatpad_margin beyond them, rounded; default unbounded */
  int fatpad_blur;           /* passes of the (1,2,1)/4 filter over the skin's distance field
                                (removes the voxel staircase from it); default 2, 0 = none */
  int fatpad_project;        /* 1 (default): move the pad's free skin nodes onto the smooth skin */
  int smooth_iters;          /* Taubin iterations (each one lambda and one mu step); default 6 */
  double smooth_lambda;      /* default 0.5 */
  double smooth_mu;          /* default -0.53 (Taubin 1995: 1/lambda + 1/mu ~ 0.1) */
  double min_scaled_jacobian; /* a move is undone if it takes an element below this; default 0.3 */
  int project_bones;         /* 1 (default): after smoothing, move bone boundary nodes onto the surface */
  int project_rounds;        /* passes of that projection (default 1; more put more nodes on the
                                surface but flatten more elements towards the guard and, with
                                straight element faces between surface points, shrink bones) */
  int keep_fragments;        /* 0 (default): drop bone voxels not in the bone's largest component */
  int ncut;                  /* planes that cut the body (virtual surgery; default 0, at most 32) */
  const struct ff_mesh_cut *cut;
  int check_surfaces;        /* 1 (default): check each bone is closed and outward first */
  size_t parallel_min;       /* loops over fewer items (voxels, ...) than this run on one thread:
                                a small parallel region costs more than it saves on a busy
                                machine; default 4e6; 0 = always parallel. Never changes results. */
} ff_mesh_opts;

#define FF_MESH_DEFAULT_H 2.0
#define FF_CARTILAGE_MAX_GAP 8.0 /* mm: ff_mesh_opts.cartilage_max_gap's default */
void ff_mesh_opts_default(ff_mesh_opts *o);

/* Statistics of one meshing run (arrays owned by the ff_hexmesh). */
typedef struct ff_hexmesh_stats {
  int nhex_tissue[FF_NTISSUE];
  int *nhex_bone;            /* nbone: bone elements of each bone */
  int *nhex_art;             /* nart: cartilage elements of each articulation */
  double *bone_volume_surface; /* nbone: closed-surface volume (mm^3) */
  double *bone_volume_voxel;   /* nbone: voxel volume nhex*h^3 before separation/cleanup */
  double *bone_volume_mesh;    /* nbone: volume of the bone's final (smoothed) elements */
  int *bone_demoted;         /* nbone: voxels removed to keep bones apart (no shared node) */
  int *bone_fragments;       /* nbone: components of the bone's voxels before cleanup (after the
                                bridges of a bone of several pieces) */
  int *bone_bridge;          /* nbone: voxels bridging a bone's pieces (bone_pieces > 1) */
  int *bone_components;      /* nbone: face-connected components in the final mesh (1 = ok) */
  int *art_gap_vox;          /* nart: narrowest joint space found, in voxels between the bones */
  int *art_components;       /* nart: cartilage components in the final mesh (1 = ok) */
  int nbody_components;      /* face-connected components of the whole mesh (1 = one body) */
  int noverlap_voxels;       /* voxel centres inside more than one bone (given to the first) */
  double min_scaled_jacobian;  /* over all elements and their 8 corners, after smoothing */
  double min_scaled_jacobian_tissue[FF_NTISSUE];
  int sj_hist[10];           /* elements by min corner scaled Jacobian in [i/10, (i+1)/10) */
  int nsj_negative;          /* elements with a corner scaled Jacobian <= 0 (must be 0) */
  int smooth_moved;          /* node moves accepted over all iterations */
  int smooth_rejected;       /* node moves undone because they degraded an element */
  int project_moved;         /* bone boundary nodes moved towards their surface */
  int project_partial;       /* of which not all the way (the last step accepted was 1/2 or 1/4) */
  int project_rejected;      /* never moved (every step would have degraded an element) */
  int skin_moved;            /* free skin nodes of the pad moved onto the smooth skin */
  int skin_partial;          /* of which not all the way (1/2 or 1/4 of the step accepted) */
  int skin_rejected;         /* never moved */
  double skin_max_off;       /* largest distance (mm) of a free pad skin node from the smooth skin */
  /* wall-clock seconds per stage (time_smooth includes the projection) and in all */
  double time_voxelise, time_cartilage, time_fatpad, time_extract, time_smooth, time_total;
  size_t peak_rss;           /* bytes, at the end of the run */
} ff_hexmesh_stats;

/* The hex mesh. Hex connectivity in Abaqus C3D8 / VTK_HEXAHEDRON order (bottom face
 * counter-clockwise seen from +z, then the top face), positive Jacobian. */
typedef struct ff_hexmesh {
  int nbone, nart;
  int nnode;
  double *x;          /* 3*nnode coordinates after smoothing */
  double *x0;         /* 3*nnode voxel-grid coordinates before smoothing */
  unsigned *node_flags; /* nnode FF_NODE_* */
  int *node_bone;     /* nnode: the bone whose bone elements use the node, -1 if none (bones
                         never share a node, so it is unique) */
  int nhex;
  int *hex;           /* 8*nhex node indices */
  int *tissue;        /* nhex FF_TISSUE_* */
  int *owner;         /* nhex: bone index (bone), articulation index (cartilage), -1 (fat pad) */
  int *ijk;           /* 3*nhex voxel indices of each element */
  double h;           /* voxel edge */
  double origin[3];   /* coordinates of grid corner (0,0,0) */
  int dims[3];        /* voxels per axis */
  ff_hexmesh_stats stats;
} ff_hexmesh;

void ff_hexmesh_init(ff_hexmesh *m);
void ff_hexmesh_free(ff_hexmesh *m);

/* Mesh the bones, the cartilage of the articulations and the fat pad (see docs/mesher.md).
 * Deterministic: the same input gives the same arrays for any number of threads. Input
 * problems (an open surface, a bone thinner than h, an articulation whose bones are further
 * apart than cartilage_max_gap, ...) are FF_ERR_INPUT naming the bone or articulation. */
int ff_hexmesh_build(const ff_mesh_input *in, const ff_mesh_opts *opts, ff_hexmesh *out, ff_ctx *ctx);

/* Minimum over the 8 corners of the scaled Jacobian det[e1 e2 e3]/(|e1||e2||e3|) of one hex
 * (C3D8 order; 1 for a cube, <= 0 inverted). x is the 3*nnode array, hex the 8 node indices. */
double ff_hex8_min_scaled_jacobian(const double *x, const int *hex);
/* Volume of one trilinear hex (2x2x2 Gauss quadrature of det J, exact for trilinear maps). */
double ff_hex8_volume(const double *x, const int *hex);
/* Recompute the quality part of m->stats (scaled Jacobians, histogram, element counts and
 * bone_volume_mesh, components). */
int ff_hexmesh_quality(ff_hexmesh *m, ff_ctx *ctx);
/* A human-readable report of m->stats (counts per tissue and bone, quality, histogram,
 * connectivity problems named, times, memory) into buf (always NUL-terminated). bone_name may be
 * NULL (then "bone <i>"). Returns the length it needed, like snprintf. */
int ff_hexmesh_summary(const ff_hexmesh *m, const char *const *bone_name, char *buf, size_t size);
/* The node nearest to p (smoothed coordinates) among those with node_bone == bone (any node if
 * bone < 0) whose flags contain all bits of mask (e.g. FF_NODE_BONE_SURFACE for an attachment
 * point on a bone); -1 if none. *dist (may be NULL) gets the distance. O(nnode). */
int ff_hexmesh_nearest_node(const ff_hexmesh *m, int bone, unsigned mask, const double p[3], double *dist);
/* Copy nodes and hexes into a model (initialised with ff_model_init): x (smoothed), node_id and
 * hex_id 1-based, hex_mat -1 (materials are the caller's), hex_form FF_HEX_DEFAULT. */
int ff_hexmesh_to_model(const ff_hexmesh *m, ff_model *model, ff_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
