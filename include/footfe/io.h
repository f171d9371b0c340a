/* File formats: Abaqus/CalculiX decks in and out, VTK XML (VTU, PVD) and CSV out.
 * Every writer writes to a temporary name beside the target and renames it on success, so a
 * failed run never leaves a half-written file that looks complete. Units: mm, N, MPa, s. */
#ifndef FOOTFE_IO_H
#define FOOTFE_IO_H

#include <stdint.h>
#include <stdio.h>

#include "footfe/model.h"
#include "footfe/result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Read an Abaqus/CalculiX deck (the documented subset, README "Deck subset") into m
 * (initialised by the caller with ff_model_init). Errors name file, line and what was expected. */
int ff_inp_read(const char *path, ff_model *m, ff_ctx *ctx);
/* Write m as a deck that ff_inp_read and ccx both read (footfe extensions only where a law has
 * no Abaqus keyword). */
int ff_inp_write(const char *path, const ff_model *m, ff_ctx *ctx);

/* An extra data array for a VTU file. */
typedef struct ff_field {
  const char *name;
  int on_cells;       /* 1: one tuple per cell (hex cells first, then rod cells), 0: per point */
  int ncomp;          /* components per tuple */
  int is_int;         /* 1: data is int32_t, 0: double */
  const void *data;
} ff_field;

/* Write an UnstructuredGrid (binary, zlib-compressed): hex8 as VTK_HEXAHEDRON, rods as VTK_LINE.
 * With r != NULL the standard result fields are added (displacement, reaction_force;
 * cauchy_stress, von_mises, principal_stress, max_principal_strain, material, axial_force).
 * extra fields are appended as given. */
int ff_vtu_write(const char *path, const ff_model *m, const ff_result *r, const ff_field *extra,
                 int nextra, ff_ctx *ctx);
/* Write a ParaView collection of n VTU files (names relative to the .pvd) at the given times. */
int ff_pvd_write(const char *path, int n, const char *const *files, const double *times, ff_ctx *ctx);

/* Reading back a VTU file that ff_vtu_write wrote (src/io/vtu_read.c): footfe's own layout only
 * (binary, zlib-compressed, UInt64 headers, little-endian, one Piece); String arrays are skipped.
 * Every array keeps its section, name, components and values (integers as int64, reals as
 * double). A file of another layout, truncated or garbled is FF_ERR_INPUT naming it (and the
 * array); one that cannot be opened FF_ERR_IO. */
typedef enum {
  FF_VTU_FIELD = 0,     /* FieldData */
  FF_VTU_POINT_DATA,    /* PointData: one tuple per point */
  FF_VTU_CELL_DATA,     /* CellData: one tuple per cell */
  FF_VTU_POINTS,        /* the Points array */
  FF_VTU_CELLS          /* connectivity, offsets, types */
} ff_vtu_section;

typedef struct ff_vtu_array {
  char *name;
  ff_vtu_section section;
  int ncomp;            /* components per tuple */
  size_t ntuple;
  int is_int;           /* 1: values in i, 0: in d */
  double *d;            /* ntuple*ncomp values (real types) */
  int64_t *i;           /* ntuple*ncomp values (integer types) */
} ff_vtu_array;

typedef struct ff_vtu_data {
  char *path;
  char version[32];     /* footfe version from the writer's comment, "" if none */
  size_t npoint, ncell;
  int narray;
  ff_vtu_array *array;
} ff_vtu_data;

void ff_vtu_data_init(ff_vtu_data *v);
void ff_vtu_data_free(ff_vtu_data *v);
int ff_vtu_read(const char *path, ff_vtu_data *v, ff_ctx *ctx);
/* The array of that section and name, NULL if absent. */
const ff_vtu_array *ff_vtu_find(const ff_vtu_data *v, ff_vtu_section s, const char *name);

/* nodes.csv: id,x,y,z,ux,uy,uz,rfx,rfy,rfz ; elements.csv:
 * id,type,material,von_mises,s11,s22,s33,s12,s23,s13,axial_force */
/* A CSV text field, quoted (RFC 4180) when it holds a comma, a quote or a line break. */
void ff_csv_put_text(FILE *fp, const char *s);
int ff_csv_write_nodes(const char *path, const ff_model *m, const ff_result *r, ff_ctx *ctx);
int ff_csv_write_elements(const char *path, const ff_model *m, const ff_result *r, ff_ctx *ctx);
/* The *NODE PRINT / *EL PRINT requests of step s, each as a CSV file in dir holding the one
 * state r (whatever the requests' FREQUENCY). */
int ff_csv_write_requests(const char *dir, const ff_model *m, int s, const ff_result *r, ff_ctx *ctx);

/* The requests of one step written as the step goes (docs/output.md): open starts every
 * request's file (under its temporary name), add appends a block of rows with the state r to
 * the files that are due, commit makes the files appear under their names, destroy aborts
 * whatever is not committed and NULLs the handle. A request is due at r->increment when its
 * frequency divides it (frequency > 0), and with last != 0 (the step's last increment, or the
 * last converged state of a step that fails) every request is due, FREQUENCY=0 included; a
 * request never gets the same increment twice. m must outlive the handle. */
typedef struct ff_csv_requests_private *ff_csv_requests;
int ff_csv_requests_open(const char *dir, const ff_model *m, int s, ff_csv_requests *w, ff_ctx *ctx);
int ff_csv_requests_add(ff_csv_requests w, const ff_result *r, int last, ff_ctx *ctx);
int ff_csv_requests_commit(ff_csv_requests w, ff_ctx *ctx);
void ff_csv_requests_destroy(ff_csv_requests *w);

/* Atomic file writing: open "<path>.tmp-<pid>" for writing; commit renames it to path, abort removes it. */
typedef struct ff_outfile {
  void *fp;        /* FILE * */
  char *path;
  char *tmp_path;
} ff_outfile;
int ff_outfile_open(ff_outfile *f, const char *path, ff_ctx *ctx);
int ff_outfile_commit(ff_outfile *f, ff_ctx *ctx);
void ff_outfile_abort(ff_outfile *f);

#ifdef __cplusplus
}
#endif
#endif
