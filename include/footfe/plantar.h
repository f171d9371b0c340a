/* footfe plantar post-processing: the contact state of the plantar skin turned into what a gait
 * laboratory reads — pressure on a grid of square sensors (a pressure plate), contact area,
 * centre of pressure, peak pressure, loads per plantar region, the Stress Intensity Parameters
 * (SIP) of seed 001 (Gefen et al. 2000, eqs. 3-7, Fig. 5) with the one-sample t test of its
 * Table 3, the CSV files and the footprint picture. Independent of the solver: the input is a
 * plain struct of arrays. Definitions and every choice: docs/plantar.md.
 *
 * Units: mm, N, MPa (the CSV and the picture also give kPa). Right foot; ground plane (x, y):
 * x heel -> toes, y towards the medial side. */
#ifndef FOOTFE_PLANTAR_H
#define FOOTFE_PLANTAR_H

#include "footfe/core.h"
#include "footfe/plot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The contact state of the skin that can touch the ground. */
typedef struct ff_plantar_contact {
  int nnode;
  const double *xy;        /* 2*nnode current ground-plane coordinates (mm) */
  const double *force;     /* nnode normal contact force (N, >= 0) */
  const double *area;      /* nnode tributary area (mm^2, >= 0; > 0 where force > 0): nodal
                              pressure p_i = force_i / area_i (MPa), 0 where both are 0 */
  const double *traction;  /* optional 2*nnode tangential traction (x, y) (MPa); NULL = none */
  const int *region;       /* optional nnode plantar-region label: index into region_names, -1
                              = none; NULL = every node -1 */
  int nface;
  const int *face;         /* 4*nface node indices (0-based), corners in order around each quad;
                              a triangle repeats its last node */
  int nregion;
  const char *const *region_names; /* nregion names, e.g. meshes/foot.yaml plantar_regions */
} ff_plantar_contact;

/* Sensor grid and contact options. */
typedef struct ff_plantar_opts {
  double pitch;            /* sensor side s (mm); default 5 (the sensor pitch of common
                              pressure plates, e.g. 4 sensors/cm^2) */
  double origin[2];        /* a sensor corner (mm); default (0, 0): grids of different
                              subphases share their sensor lines, as a plate fixed in the lab */
  double threshold;        /* a sensor is in contact when its mean pressure exceeds this (MPa);
                              default 0.01 (10 kPa, the lowest pressure a capacitive plate
                              reports) */
} ff_plantar_opts;

void ff_plantar_opts_default(ff_plantar_opts *o);

/* Loads per plantar region. */
typedef struct ff_plantar_region {
  char *name;
  double force;            /* sum of the nodal forces labelled with this region (N), exact */
  double share;            /* force / total force (0 when the total is 0) */
  double peak;             /* largest mean pressure of a sensor of this region (MPa); 0 if none */
  int peak_sensor;         /* that sensor (index j*nx + i), -1 if the region has no sensor */
  int nsensor;             /* sensors of this region (see ff_plantar_grid.region) */
  int ncontact;            /* of which in contact */
  double contact_area;     /* ncontact * pitch^2 (mm^2) */
  double cop[2];           /* centre of pressure of the region's sensors (mm); meaningful when
                              grid_force > 0 */
  double grid_force;       /* the pressure field integrated over the region's sensors (N) */
} ff_plantar_region;

/* The pressure grid and its summary. Sensor (i, j), i along x, j along y, covers
 * [x0 + i s, x0 + (i+1) s] x [y0 + j s, y0 + (j+1) s] and has index k = j*nx + i. */
typedef struct ff_plantar_grid {
  double pitch;            /* s (mm) */
  double x0, y0;           /* corner of sensor (0, 0) (mm) */
  int nx, ny;              /* sensors along x and y */
  double threshold;        /* contact threshold (MPa) */
  double *pressure;        /* nx*ny mean pressure (MPa) */
  double *shear;           /* 2*nx*ny mean tangential traction (MPa); NULL without traction */
  double *moment;          /* 2*nx*ny first moments int x p dA, int y p dA over the sensor (N mm) */
  double *coverage;        /* nx*ny fraction of the sensor covered by skin faces */
  int *region;             /* nx*ny region of the sensor: the region with the largest share of its
                              covered area (a node's label holds over its quarter of each face),
                              -1 for none or no coverage */
  unsigned char *contact;  /* nx*ny 1 if pressure > threshold */
  /* Summary */
  double force;            /* sum of the nodal forces (N), exact: the vertical reaction */
  double grid_force;       /* sum of pressure * s^2 over all sensors (N): equals force when the
                              tributary areas are the faces' integrals of the shape functions */
  double shear_force[2];   /* sum of traction_i * area_i (N); 0 without traction */
  double cop[2];           /* centre of pressure of the pressure field (mm): first moments over
                              grid_force; (0, 0) when grid_force is 0 */
  double cop_nodes[2];     /* centre of the nodal forces (mm) */
  int ncontact;            /* sensors in contact */
  double contact_area;     /* ncontact * s^2 (mm^2) */
  double peak;             /* largest sensor pressure (MPa) */
  int peak_sensor;         /* its index, -1 if no pressure anywhere */
  double force_unlabelled; /* nodal force of nodes without a region (N) */
  int nface_folded;        /* faces skipped because their ground-plane projection is folded or
                              of zero area (their force is then missing from grid_force) */
  int nregion;
  ff_plantar_region *regions;
} ff_plantar_grid;

void ff_plantar_grid_init(ff_plantar_grid *g);
void ff_plantar_grid_free(ff_plantar_grid *g);

/* Compute the grid over the bounding box of all faces (snapped outwards to sensor lines). Each
 * sensor's mean pressure is the integral over the sensor of the bilinear interpolation of the
 * nodal pressures on every face, divided by s^2: each face is split into its four quarters,
 * each quarter clipped against each sensor square, the clipped polygon fanned into triangles
 * and each triangle integrated by the 7-point degree-5 rule (Radon), the field evaluated at each
 * point through the inverse bilinear map. Exact for constant and linear fields on any faces
 * and for any bilinear field on parallelogram faces. o may be NULL (defaults). FF_ERR_INPUT,
 * naming the node, face or option, for a negative or non-finite force, area, coordinate or
 * traction, a force on zero area, a face index or region label out of range, a pitch that is
 * not positive, or a grid of more than a million sensors. */
int ff_plantar_grid_compute(const ff_plantar_contact *c, const ff_plantar_opts *o, ff_plantar_grid *g,
                            ff_ctx *ctx);

/* The tributary area of each node: the integral over the faces (projected on the ground) of its
 * bilinear shape function, area[nnode] (mm^2). With these areas grid_force equals force. Uses
 * c->xy, c->face and c->nnode only. */
int ff_plantar_tributary_area(const ff_plantar_contact *c, double *area, ff_ctx *ctx);

/* Index of the region called name in g (exact match), -1 if absent. */
int ff_plantar_region_index(const ff_plantar_grid *g, const char *name);

/* Label nodes by boxes: label[i] = the first box b with xmin <= x <= xmax and ymin <= y <= ymax,
 * box[4b..4b+3] = xmin, xmax, ymin, ymax (mm) (the plantar_regions of meshes/foot.yaml), -1 if
 * none. */
void ff_plantar_label_nodes(int nnode, const double *xy, int nbox, const double *box, int *label);

/* plantar_pressure.csv: a '#' comment header (units, pitch, origin, threshold, totals) and one
 * row per sensor: x_mm,y_mm,i,j,pressure_mpa,pressure_kpa,contact,coverage,region
 * [,shear_x_mpa,shear_y_mpa]; x, y the sensor centre, region its name or empty. */
int ff_plantar_write_csv(const char *path, const ff_plantar_grid *g, ff_ctx *ctx);
/* regions.csv: a '#' comment header and one row per region:
 * region,force_n,share,peak_mpa,peak_kpa,contact_area_mm2,cop_x_mm,cop_y_mm ; then a row
 * "(none)" for unlabelled nodes and a row "(total)". A value that does not exist (the COP of a
 * region without pressure) is an empty field. */
int ff_plantar_write_regions_csv(const char *path, const ff_plantar_grid *g, ff_ctx *ctx);

/* ---------------------------------------------------------------------------------------- */
/* Stress Intensity Parameters (seed 001, eqs. 3-7, Fig. 5; docs/plantar.md)                  */

typedef enum { FF_SIP_H = 0, FF_SIP_M, FF_SIP_F, FF_SIP_E_H, FF_SIP_E_MH, FF_NSIP } ff_sip_kind;
/* Denominator of m (eq. 4 writes sigma_max; see docs/plantar.md for why the default is avg). */
typedef enum { FF_SIP_M_OVER_AVG = 0, FF_SIP_M_OVER_PEAK = 1 } ff_sip_m_denominator;

typedef struct ff_sip_opts {
  const char *heel;        /* region of h and e_h; default "heel" */
  const char *arch;        /* region of m; default "midfoot" */
  const char *heads_prefix;/* regions of f and e_mh: every name starting so; default
                              "metatarsal_head_" */
  ff_sip_m_denominator m_denominator; /* default FF_SIP_M_OVER_AVG */
  int strip_by_load;       /* how the strips of m and f are chosen: 0 (default) the strip with the
                              lowest (m) / the pair with the highest (f) mean pressure; 1 the one
                              carrying the least / most force (its mean pressure is reported) */
  double load;             /* > 0: sigma_avg = load / contact area (e.g. the midstance load, the
                              seed's literal wording); 0 (default): this state's own force */
} ff_sip_opts;

void ff_sip_opts_default(ff_sip_opts *o);

typedef struct ff_sip {
  double value[FF_NSIP];   /* h, m, f, e_h, e_mh */
  int defined[FF_NSIP];    /* 0: absent for this state (why[] says why); value is then NaN */
  const char *why[FF_NSIP];/* static text: why a SIP is absent, NULL when defined */
  /* The pieces (mm, MPa) */
  double sigma_avg;        /* load / contact area; NaN without contact */
  double sigma_sharp_h;    /* mean of the maximal 2x2 block of heel contact sensors */
  int sharp_i, sharp_j;    /* its lower-left sensor */
  double sigma_min_m;      /* mean of the minimally loaded transverse strip under the arch */
  int min_strip_i;         /* its column */
  int min_strip_j[2];      /* first and last row of its arch sensors */
  double sigma_mh;         /* mean of the two adjacent maximally loaded strips under the heads */
  int mh_strip_i;          /* the first of the two columns */
  int mh_strip_j[2];       /* first and last row of their head contact sensors */
  double w_h, d_h;         /* heel contact width and the COP's distance from its medial edge */
  double w_mh, d_mh;       /* the same under the metatarsal heads */
  double cop_h[2], cop_mh[2]; /* COP of the heel / heads contact sensors */
} ff_sip;

/* "h", "m", "f", "e_h", "e_mh" (the parameter names of spec/sip_validation.csv); NULL if out of
 * range. */
const char *ff_sip_name(ff_sip_kind k);

/* The SIP of one state from its grid. o may be NULL (defaults). FF_ERR_INPUT if a region named
 * by o does not exist in the grid; a SIP that cannot be formed (no contact in its region) is
 * absent, not an error. */
int ff_sip_compute(const ff_plantar_grid *g, const ff_sip_opts *o, ff_sip *sip, ff_ctx *ctx);

/* sip.csv: parameter,subphase,value,note for n states (subphase[k] names state k); an absent
 * SIP has an empty value and its reason in note. */
int ff_sip_write_csv(const char *path, int n, const char *const *subphase, const ff_sip *sip, ff_ctx *ctx);

/* The one-sample comparison of seed 001's Table 3: a model value against the mean and sd of n
 * measurements (36 stance phases there). */
typedef struct ff_sip_comparison {
  double diff_sd;          /* (model - mean) / sd */
  double t;                /* (model - mean) / (sd / sqrt(n)) */
  double t_crit;           /* t(0.975, n - 1): 2.030 for n = 36 */
  double p;                /* two-sided p value of t with n - 1 degrees of freedom */
  int significant;         /* 1 if |model - mean| >= t_crit sd / sqrt(n) (5 % level) */
} ff_sip_comparison;

/* FF_ERR_INPUT if n < 2 or n > 10^6, sd <= 0 or a value is not finite. */
int ff_sip_compare(double model, double mean, double sd, int n, ff_sip_comparison *out, ff_ctx *ctx);

/* Student's t distribution with nu >= 1 degrees of freedom: P(T <= t) (closed form for integer
 * nu, Abramowitz & Stegun 26.7.3-4: a finite sum of nu/2 terms) and its inverse for 0 < p < 1
 * (bisection to 1e-13). NaN outside the domain. */
double ff_student_t_cdf(double t, int nu);
double ff_student_t_quantile(double p, int nu);

/* ---------------------------------------------------------------------------------------- */
/* Footprint picture                                                                          */

typedef struct ff_plantar_png_opts {
  const char *title;       /* title line (may be NULL) */
  double pmax_kpa;         /* top of the colour scale (kPa); 0 = the grid's peak (use one value
                              for all subphases to compare them) */
  int width, height;       /* picture size (px); 0 = 700 x 1000 */
  int regions;             /* 1 (default): outline and name the plantar regions */
  const ff_sip *sip;       /* optional: mark the sensors the SIP were taken from, as the seed's
                              Fig. 5 does: the heel block (h), the arch strip (m), the two head
                              strips (f); NULL (default) = none */
} ff_plantar_png_opts;

void ff_plantar_png_opts_default(ff_plantar_png_opts *o);

/* plantar_pressure.png: the footprint seen from above (the subject's view down onto the plate:
 * toes up, medial side on the left for the right foot, both sides labelled), each sensor filled
 * by its pressure in kPa (zero white, then the reversed viridis-like map: lightness falls with
 * pressure), a colour bar with ticks and unit, the region outlines and names, the centre of
 * pressure (circled cross), a 50 mm scale bar, a summary line and the title. frame (may be NULL)
 * receives the placement (right = -y, up = +x). o may be NULL (defaults). */
int ff_plantar_write_png(const char *path, const ff_plantar_grid *g, const ff_plantar_png_opts *o,
                         ff_view_frame *frame, ff_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
