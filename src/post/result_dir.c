/* A footfe run directory read back for post-processing (footfe/sites.h): result.vtu through
 * ff_vtu_read (footfe's own layout), model_labels.json, summary.json; checked against each other
 * so that files of different runs or versions are an error, not a wrong answer. Also the small
 * helpers the sites and compare files share (sites_private.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "footfe/io.h"
#include "footfe/mesh.h"
#include "footfe/model.h"
#include "footfe/sites.h"
#include "post/sites_private.h"

/* ---- shared helpers ----------------------------------------------------------------------- */

int ff_post_slurp(const char *path, char **text, size_t *len, ff_ctx *ctx) {
  int err = FF_OK;
  *text = NULL;
  errno = 0;
  FILE *fp = fopen(path, "rb");
  FF_CHECK(ctx, fp != NULL, FF_ERR_IO, "%s: cannot open (%s)", path, errno ? strerror(errno) : "unknown error");
  FF_CHECK(ctx, fseek(fp, 0, SEEK_END) == 0, FF_ERR_IO, "%s: cannot read", path);
  long n = ftell(fp);
  FF_CHECK(ctx, n >= 0 && fseek(fp, 0, SEEK_SET) == 0, FF_ERR_IO, "%s: cannot read", path);
  FF_CALLOC(ctx, *text, (size_t)n + 1);
  FF_CHECK(ctx, fread(*text, 1, (size_t)n, fp) == (size_t)n, FF_ERR_IO, "%s: read failed", path);
  FF_CHECK(ctx, strlen(*text) == (size_t)n, FF_ERR_INPUT, "%s: holds a NUL byte (not a text file)", path);
  if (len) *len = (size_t)n;
cleanup:
  if (fp) fclose(fp);
  if (err) {
    free(*text);
    *text = NULL;
  }
  return err;
}

int ff_post_written_add(ff_post_written *w, const char *path, ff_ctx *ctx) {
  int err = FF_OK;
  if (w->n == w->cap) {
    int cap = w->cap ? 2 * w->cap : 16;
    char **p = realloc(w->path, sizeof(char *) * (size_t)cap);
    FF_CHECK(ctx, p != NULL, FF_ERR_MEMORY, "out of memory");
    w->path = p, w->cap = cap;
  }
  FF_TRY(ff_strdup(path, &w->path[w->n], ctx));
  w->n++;
cleanup:
  return err;
}

void ff_post_written_remove(ff_post_written *w) {
  for (int i = 0; i < w->n; i++) remove(w->path[i]);
}

void ff_post_written_free(ff_post_written *w) {
  for (int i = 0; i < w->n; i++) free(w->path[i]);
  free(w->path);
  memset(w, 0, sizeof(*w));
}

void ff_post_to_foot(const ff_result_labels *L, const double x[3], double out[3]) {
  double d[3] = {x[0] - L->t[0], x[1] - L->t[1], x[2] - L->t[2]};
  for (int i = 0; i < 3; i++) out[i] = L->R[i] * d[0] + L->R[3 + i] * d[1] + L->R[6 + i] * d[2];
}

const char *const ff_post_aspect_code[6] = {"D", "Pl", "M", "L", "A", "Ps"};

const char *ff_post_aspect_name(int a) {
  static const char *const n[6] = {"dorsal", "plantar", "medial", "lateral", "anterior", "posterior"};
  return a >= 0 && a < 6 ? n[a] : "?";
}

const char *ff_post_third_name(int t) {
  static const char *const n[3] = {"posterior third", "middle third", "anterior third"};
  return t >= 0 && t < 3 ? n[t] : "?";
}

void ff_post_aspect_dir(const double E[9], int a, double d[3]) {
  /* dorsal +e3, plantar -e3, medial +e2, lateral -e2, anterior +e1, posterior -e1 */
  static const int axis[6] = {2, 2, 1, 1, 0, 0};
  static const double sign[6] = {1, -1, 1, -1, 1, -1};
  for (int i = 0; i < 3; i++) d[i] = sign[a] * E[3 * axis[a] + i];
}

int ff_post_bone_faces(const ff_result_dir *r, int bone, const unsigned char *keep, int **quad, int **hex_of,
                       int *nquad, ff_ctx *ctx) {
  int err = FF_OK;
  int *hex = NULL, *map = NULL, *own = NULL;
  ff_model m;
  ff_model_init(&m);
  FF_CALLOC(ctx, hex, 8 * (size_t)r->nhex);
  FF_CALLOC(ctx, map, r->nhex);
  int n = 0;
  for (int e = 0; e < r->nhex; e++) {
    if (r->tissue[e] != FF_TISSUE_BONE || r->bone[e] < 0 || (bone >= 0 && r->bone[e] != bone) || (keep && !keep[e]))
      continue;
    memcpy(hex + 8 * (size_t)n, r->hex + 8 * (size_t)e, 8 * sizeof(int));
    map[n++] = e;
  }
  m.nnode = r->nnode;
  m.nhex = n;
  m.hex = hex;
  FF_TRY(ff_model_skin_faces(&m, quad, &own, nquad, ctx));
  for (int q = 0; q < *nquad; q++) own[q] = map[own[q]];
  *hex_of = own;
  own = NULL;
cleanup:
  free(hex);
  free(map);
  free(own);
  return err;
}

int ff_post_face_nodes(const ff_result_dir *r, int *quad, int nquad, double **xyz, int *n, ff_ctx *ctx) {
  int err = FF_OK, *map = NULL;
  *xyz = NULL, *n = 0;
  FF_CALLOC(ctx, map, r->nnode);
  for (int v = 0; v < r->nnode; v++) map[v] = -1;
  for (int q = 0; q < 4 * nquad; q++)
    if (quad[q] >= 0 && map[quad[q]] < 0) map[quad[q]] = (*n)++;
  FF_CALLOC(ctx, *xyz, 3 * (size_t)*n);
  for (int v = 0; v < r->nnode; v++)
    if (map[v] >= 0) ff_post_to_foot(&r->labels, r->x + 3 * (size_t)v, *xyz + 3 * (size_t)map[v]);
  for (int q = 0; q < 4 * nquad; q++)
    if (quad[q] >= 0) quad[q] = map[quad[q]];
cleanup:
  free(map);
  return err;
}

/* ---- the result directory ----------------------------------------------------------------- */

/* The subphase a case name starts with ("midstance" in "midstance_fasciotomy"), NULL if none. */
static const char *subphase_prefix(const char *name) {
  static const char *const sub[] = {"initial_contact", "heel_strike", "midstance", "forefoot_contact", "push_off",
                                    "toe_off"};
  for (size_t k = 0; name && k < sizeof(sub) / sizeof(sub[0]); k++) {
    size_t n = strlen(sub[k]);
    if (!strncmp(name, sub[k], n) && (name[n] == '\0' || name[n] == '_' || name[n] == '-' || name[n] == '.'))
      return sub[k];
  }
  return NULL;
}

int ff_subphase_known(const char *name) {
  static const char *const sub[] = {"initial_contact", "heel_strike", "midstance", "forefoot_contact", "push_off",
                                    "toe_off"};
  for (size_t k = 0; name && k < sizeof(sub) / sizeof(sub[0]); k++)
    if (!strcmp(name, sub[k])) return 1;
  return 0;
}

void ff_result_dir_init(ff_result_dir *r) {
  memset(r, 0, sizeof(*r));
  ff_result_labels_init(&r->labels);
}

void ff_result_dir_free(ff_result_dir *r) {
  if (!r) return;
  free(r->dir);
  free(r->name);
  free(r->subphase);
  free(r->version);
  free(r->surgery);
  for (int i = 0; i < r->nregion; i++) free(r->region[i]);
  free(r->region);
  free(r->region_force);
  free(r->x);
  free(r->u);
  free(r->hex);
  free(r->vm);
  free(r->bone);
  free(r->tissue);
  free(r->rod);
  free(r->rod_force);
  ff_result_labels_free(&r->labels);
  ff_result_dir_init(r);
}

static const cJSON *get(const cJSON *o, const char *key) { return cJSON_GetObjectItemCaseSensitive(o, key); }

static int vec3(const cJSON *a, double v[3]) {
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 3) return 0;
  for (int i = 0; i < 3; i++) {
    const cJSON *e = cJSON_GetArrayItem(a, i);
    if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble)) return 0;
    v[i] = e->valuedouble;
  }
  return 1;
}

static int read_summary(const char *path, ff_result_dir *r, ff_ctx *ctx) {
  int err = FF_OK;
  char *text = NULL;
  cJSON *root = NULL;
  FF_TRY(ff_post_slurp(path, &text, NULL, ctx));
  root = cJSON_Parse(text);
  FF_CHECK(ctx, cJSON_IsObject(root), FF_ERR_INPUT, "%s: not a JSON object (garbled or truncated)", path);
  const cJSON *ver = get(root, "footfe_version"), *name = get(root, "name");
  FF_CHECK(ctx, cJSON_IsString(ver), FF_ERR_INPUT, "%s: no 'footfe_version' (not a footfe run summary)", path);
  FF_CHECK(ctx, cJSON_IsString(name), FF_ERR_INPUT,
           "%s: no case 'name' (a footfe solve summary? footfe sites reads the directories of footfe run)", path);
  FF_TRY(ff_strdup(ver->valuestring, &r->version, ctx));
  FF_TRY(ff_strdup(name->valuestring, &r->name, ctx));
  const cJSON *sub = get(root, "subphase");
  if (cJSON_IsString(sub) && sub->valuestring[0]) FF_TRY(ff_strdup(sub->valuestring, &r->subphase, ctx));
  else if (subphase_prefix(r->name)) FF_TRY(ff_strdup(subphase_prefix(r->name), &r->subphase, ctx));
  r->converged = cJSON_IsTrue(get(root, "converged"));
  const cJSON *h = get(root, "h");
  r->h_case = cJSON_IsNumber(h) ? h->valuedouble : 0;
  const cJSON *sg = get(root, "surgery");
  if (cJSON_IsArray(sg) && cJSON_GetArraySize(sg) > 0) {
    /* footfe run's list of operations: what each did, joined */
    size_t len = 1;
    const cJSON *op;
    cJSON_ArrayForEach(op, sg) {
      const cJSON *d = get(op, "done");
      len += (cJSON_IsString(d) ? strlen(d->valuestring) : 1) + 2;
    }
    FF_CALLOC(ctx, r->surgery, len);
    cJSON_ArrayForEach(op, sg) {
      const cJSON *d = get(op, "done");
      if (r->surgery[0]) strcat(r->surgery, "; ");
      strcat(r->surgery, cJSON_IsString(d) ? d->valuestring : "?");
    }
  } else if (sg && !cJSON_IsNull(sg) && !cJSON_IsArray(sg)) {
    r->surgery = cJSON_PrintUnformatted(sg);
    FF_CHECK(ctx, r->surgery != NULL, FF_ERR_MEMORY, "out of memory (summary)");
  }
  const cJSON *re = get(root, "reactions");
  r->has_grf = cJSON_IsObject(re) && vec3(get(re, "ground_N"), r->grf);
  const cJSON *pl = get(root, "plantar");
  if (cJSON_IsObject(pl)) {
    const cJSON *pk = get(pl, "peak_pressure_MPa"), *ar = get(pl, "contact_area_mm2"), *rg = get(pl, "regions_N");
    if (cJSON_IsNumber(pk) && cJSON_IsNumber(ar)) {
      r->has_plantar = 1;
      r->plantar_peak = pk->valuedouble;
      r->contact_area = ar->valuedouble;
    }
    if (cJSON_IsObject(rg)) {
      int n = cJSON_GetArraySize(rg);
      FF_CALLOC(ctx, r->region, n);
      FF_CALLOC(ctx, r->region_force, n);
      const cJSON *e;
      cJSON_ArrayForEach(e, rg) {
        if (!cJSON_IsNumber(e) || !e->string) continue;
        FF_TRY(ff_strdup(e->string, &r->region[r->nregion], ctx));
        r->region_force[r->nregion++] = e->valuedouble;
      }
    }
  }
cleanup:
  free(text);
  cJSON_Delete(root);
  return err;
}

/* An array of result.vtu that must be there with ncomp components. */
static int need(const ff_vtu_data *v, ff_vtu_section s, const char *name, int ncomp, int is_int,
                const ff_vtu_array **a, ff_ctx *ctx) {
  int err = FF_OK;
  *a = ff_vtu_find(v, s, name);
  FF_CHECK(ctx, *a != NULL, FF_ERR_INPUT,
           "%s: no %s array '%s' (not written by footfe run, or by a footfe older than this one's result layout)",
           v->path, s == FF_VTU_CELL_DATA ? "cell" : s == FF_VTU_POINT_DATA ? "point" : "mesh", name);
  FF_CHECK(ctx, (*a)->ncomp == ncomp && (*a)->is_int == is_int, FF_ERR_INPUT,
           "%s: array '%s' has %d %s components, expected %d %s", v->path, name, (*a)->ncomp,
           (*a)->is_int ? "integer" : "real", ncomp, is_int ? "integer" : "real");
cleanup:
  return err;
}

static int read_mesh(const char *path, ff_result_dir *r, ff_ctx *ctx) {
  int err = FF_OK;
  ff_vtu_data v;
  ff_vtu_data_init(&v);
  const ff_vtu_array *pts, *conn, *off, *typ, *vm, *bone, *tis, *ax, *disp;
  FF_TRY(ff_vtu_read(path, &v, ctx));
  FF_TRY(need(&v, FF_VTU_POINTS, "Points", 3, 0, &pts, ctx));
  FF_TRY(need(&v, FF_VTU_CELLS, "connectivity", 1, 1, &conn, ctx));
  FF_TRY(need(&v, FF_VTU_CELLS, "offsets", 1, 1, &off, ctx));
  FF_TRY(need(&v, FF_VTU_CELLS, "types", 1, 1, &typ, ctx));
  FF_TRY(need(&v, FF_VTU_CELL_DATA, "von_mises", 1, 0, &vm, ctx));
  FF_TRY(need(&v, FF_VTU_CELL_DATA, "bone", 1, 1, &bone, ctx));
  FF_TRY(need(&v, FF_VTU_CELL_DATA, "tissue", 1, 1, &tis, ctx));
  FF_TRY(need(&v, FF_VTU_CELL_DATA, "axial_force", 1, 0, &ax, ctx));
  disp = ff_vtu_find(&v, FF_VTU_POINT_DATA, "displacement");
  /* footfe's cell order: hexes first, then rods (VTK_HEXAHEDRON 12, VTK_LINE 3). */
  size_t nc = v.ncell, nh = 0;
  while (nh < nc && typ->i[nh] == 12) nh++;
  for (size_t c = nh; c < nc; c++)
    FF_CHECK(ctx, typ->i[c] == 3, FF_ERR_INPUT, "%s: cell %zu has VTK type %lld (footfe writes hexahedra, then lines)",
             path, c, (long long)typ->i[c]);
  size_t want = 8 * nh + 2 * (nc - nh);
  FF_CHECK(ctx, conn->ntuple == want, FF_ERR_INPUT, "%s: %zu connectivity entries, expected %zu", path, conn->ntuple,
           want);
  for (size_t c = 0; c < nc; c++) {
    int64_t o = c < nh ? 8 * (int64_t)(c + 1) : 8 * (int64_t)nh + 2 * (int64_t)(c + 1 - nh);
    FF_CHECK(ctx, off->i[c] == o, FF_ERR_INPUT, "%s: offsets of cell %zu is %lld, expected %lld", path, c,
             (long long)off->i[c], (long long)o);
  }
  for (size_t k = 0; k < want; k++)
    FF_CHECK(ctx, conn->i[k] >= 0 && (size_t)conn->i[k] < v.npoint, FF_ERR_INPUT,
             "%s: connectivity entry %zu refers to point %lld of %zu", path, k, (long long)conn->i[k], v.npoint);
  r->nnode = (int)v.npoint, r->nhex = (int)nh, r->nrod = (int)(nc - nh);
  FF_CALLOC(ctx, r->x, 3 * (size_t)r->nnode);
  memcpy(r->x, pts->d, sizeof(double) * 3 * (size_t)r->nnode);
  for (size_t k = 0; k < 3 * (size_t)r->nnode; k++)
    FF_CHECK(ctx, isfinite(r->x[k]), FF_ERR_INPUT, "%s: point %zu: a coordinate is not finite", path, k / 3);
  if (disp && disp->ncomp == 3 && !disp->is_int) {
    FF_CALLOC(ctx, r->u, 3 * (size_t)r->nnode);
    memcpy(r->u, disp->d, sizeof(double) * 3 * (size_t)r->nnode);
  }
  FF_CALLOC(ctx, r->hex, 8 * nh);
  FF_CALLOC(ctx, r->vm, nh);
  FF_CALLOC(ctx, r->bone, nh);
  FF_CALLOC(ctx, r->tissue, nh);
  FF_CALLOC(ctx, r->rod, 2 * (nc - nh));
  FF_CALLOC(ctx, r->rod_force, nc - nh);
  for (size_t k = 0; k < 8 * nh; k++) r->hex[k] = (int)conn->i[k];
  for (size_t k = 0; k < 2 * (nc - nh); k++) r->rod[k] = (int)conn->i[8 * nh + k];
  for (size_t e = 0; e < nh; e++) {
    r->vm[e] = vm->d[e];
    r->bone[e] = (int)bone->i[e];
    r->tissue[e] = (int)tis->i[e];
    FF_CHECK(ctx, isfinite(r->vm[e]) && r->vm[e] >= 0, FF_ERR_INPUT, "%s: cell %zu: von Mises %g", path, e, r->vm[e]);
    FF_CHECK(ctx, r->tissue[e] >= 0 && r->tissue[e] < FF_NTISSUE, FF_ERR_INPUT, "%s: cell %zu: tissue %d", path, e,
             r->tissue[e]);
  }
  for (size_t q = 0; q < nc - nh; q++) r->rod_force[q] = ax->d[nh + q];
cleanup:
  ff_vtu_data_free(&v);
  return err;
}

/* The labels belong to this result.vtu. */
static int check_labels(const ff_result_dir *r, const char *lpath, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_result_labels *L = &r->labels;
  FF_CHECK(ctx, L->nnode == r->nnode && L->nhex == r->nhex && L->nrod == r->nrod, FF_ERR_INPUT,
           "%s: labels of a model of %d nodes, %d hexes, %d rods, but result.vtu has %d, %d, %d (files of different "
           "runs)", lpath, L->nnode, L->nhex, L->nrod, r->nnode, r->nhex, r->nrod);
  for (int e = 0; e < r->nhex; e++) {
    if (r->tissue[e] == FF_TISSUE_BONE)
      FF_CHECK(ctx, r->bone[e] >= 0 && r->bone[e] < L->nbone, FF_ERR_INPUT,
               "%s/result.vtu: bone element %d has bone index %d, the labels name %d bones", r->dir, e, r->bone[e],
               L->nbone);
    else r->bone[e] = -1;
  }
cleanup:
  return err;
}

int ff_result_dir_read(const char *dir, ff_result_dir *r, ff_ctx *ctx) {
  int err = FF_OK;
  char path[4096];
  ff_result_dir_init(r);
  struct stat sb;
  errno = 0;
  FF_CHECK(ctx, dir && stat(dir, &sb) == 0, FF_ERR_IO, "%s: no such result directory (%s)", dir ? dir : "(null)",
           errno ? strerror(errno) : "unknown error");
  FF_CHECK(ctx, S_ISDIR(sb.st_mode), FF_ERR_INPUT, "%s: not a directory (footfe sites and compare take the output "
                                                   "directory of footfe run)", dir);
  FF_TRY(ff_strdup(dir, &r->dir, ctx));
  /* Name what is missing before reading anything big. */
  static const char *const need_files[] = {"summary.json", "model_labels.json", "result.vtu"};
  for (int k = 0; k < 3; k++) {
    snprintf(path, sizeof(path), "%s/%s", dir, need_files[k]);
    FF_CHECK(ctx, access(path, R_OK) == 0, FF_ERR_IO, "%s: no %s%s", dir, need_files[k],
             k == 1
                 ? " (written by footfe run from this version on; re-run the case, or it is a footfe solve directory)"
                 : " (not a footfe run directory, or the run did not finish)");
  }
  snprintf(path, sizeof(path), "%s/summary.json", dir);
  FF_TRY(read_summary(path, r, ctx));
  snprintf(path, sizeof(path), "%s/model_labels.json", dir);
  FF_TRY(ff_result_labels_read(path, &r->labels, ctx));
  char lpath[4096];
  snprintf(lpath, sizeof(lpath), "%s", path);
  snprintf(path, sizeof(path), "%s/result.vtu", dir);
  FF_TRY(read_mesh(path, r, ctx));
  FF_TRY(check_labels(r, lpath, ctx));
cleanup:
  if (err) ff_result_dir_free(r);
  return err;
}
