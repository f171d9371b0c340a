/* The figures of a standing solve that a regression test compares with golden values: read back
 * from the files `footfe mesh --stand` and `footfe solve` write (mesh.inp: element sets and
 * hex8 connectivity; solve/nodes.csv, solve/elements.csv, solve/summary.json). Units mm, N, MPa.
 *
 *   peak_rz       the largest vertical reaction of one plantar (z = 0) node (N)
 *   bone_max[b]   the largest element von Mises stress of bone b (MPa)
 *   bone_p90[b]   its 90th percentile over the bone's elements (MPa): a figure that one element
 *                 cannot move (the robust figure of the regression test)
 *   umax_bone     the largest displacement of a node of a bone element (mm)
 *   taut          rods with a positive axial force
 *   bundle_max    the largest bundle force: the sum of the axial forces of a LIG_* set's rods (N),
 *                 and bundle_name its set
 *   iterations, factorisations   from summary.json */
#ifndef FF_STAND_FIGURES_H
#define FF_STAND_FIGURES_H

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "ff_test_util.h"

#define SF_MAX_BONES 17

typedef struct {
  double peak_rz;
  int nbone;
  char bone[SF_MAX_BONES][48];
  double bone_max[SF_MAX_BONES], bone_p90[SF_MAX_BONES];
  double umax_bone;
  int taut;
  double bundle_max;
  char bundle_name[64];
  int iterations, factorisations;
} stand_figures;

typedef struct {
  char name[64];
  int n, cap;
  int *id;
} sf_set;

static int sf_cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Element sets and C3D8 connectivity of a deck written by footfe mesh (one card per line, ids
 * separated by commas). */
static int sf_read_deck(const char *path, sf_set **sets, int *nset, int **hexnodes, int *maxid) {
  FILE *f = fopen(path, "r");
  if (!f) return 1;
  char line[4096];
  int mode = 0, cur = -1, cap = 0, hcap = 0;
  *sets = NULL, *nset = 0, *hexnodes = NULL, *maxid = 0;
  while (fgets(line, sizeof(line), f)) {
    if (line[0] == '*') {
      mode = 0;
      if (!strncasecmp(line, "*ELSET, ELSET=", 14)) {
        if (*nset == cap) {
          cap = cap ? 2 * cap : 64;
          *sets = realloc(*sets, sizeof(sf_set) * (size_t)cap);
        }
        sf_set *s = &(*sets)[(*nset)++];
        memset(s, 0, sizeof(*s));
        snprintf(s->name, sizeof(s->name), "%.63s", line + 14);
        s->name[strcspn(s->name, " ,\r\n")] = '\0';
        cur = *nset - 1;
        mode = 1;
      } else if (!strncasecmp(line, "*ELEMENT, TYPE=C3D8", 19)) {
        mode = 2;
      }
      continue;
    }
    if (mode == 1) {
      sf_set *s = &(*sets)[cur];
      for (char *p = strtok(line, ", \r\n"); p; p = strtok(NULL, ", \r\n")) {
        if (s->n == s->cap) {
          s->cap = s->cap ? 2 * s->cap : 256;
          s->id = realloc(s->id, sizeof(int) * (size_t)s->cap);
        }
        s->id[s->n++] = atoi(p);
      }
    } else if (mode == 2) {
      int v[9];
      if (sscanf(line, "%d,%d,%d,%d,%d,%d,%d,%d,%d", v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6, v + 7, v + 8) != 9)
        continue;
      if (v[0] >= hcap) {
        int nc = hcap ? 2 * hcap : 16384;
        while (nc <= v[0]) nc *= 2;
        *hexnodes = realloc(*hexnodes, sizeof(int) * 8 * (size_t)nc);
        memset(*hexnodes + 8 * (size_t)hcap, 0, sizeof(int) * 8 * (size_t)(nc - hcap));
        hcap = nc;
      }
      memcpy(*hexnodes + 8 * (size_t)v[0], v + 1, 8 * sizeof(int));
      if (v[0] > *maxid) *maxid = v[0];
    }
  }
  fclose(f);
  return 0;
}

/* Reads the figures of the run in dir (dir/mesh.inp, dir/solve/...); returns 0 or 1 with a
 * message on stderr. */
static int stand_figures_read(const char *dir, stand_figures *F) {
  char path[1024], line[2048];
  int rc = 1, nset = 0, maxhex = 0, maxnode = 0, maxel = 0;
  sf_set *sets = NULL;
  int *hexnodes = NULL;
  double *u = NULL, *vm = NULL, *axial = NULL;
  unsigned char *isrod = NULL;
  memset(F, 0, sizeof(*F));
  snprintf(path, sizeof(path), "%s/mesh.inp", dir);
  if (sf_read_deck(path, &sets, &nset, &hexnodes, &maxhex)) {
    fprintf(stderr, "stand figures: cannot read %s\n", path);
    goto done;
  }
  /* Nodes: displacement magnitudes and the plantar reactions. */
  snprintf(path, sizeof(path), "%s/solve/nodes.csv", dir);
  FILE *f = fopen(path, "r");
  if (!f || !fgets(line, sizeof(line), f)) {
    fprintf(stderr, "stand figures: cannot read %s\n", path);
    if (f) fclose(f);
    goto done;
  }
  int ucap = 0;
  while (fgets(line, sizeof(line), f)) {
    double v[10];
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6, v + 7,
               v + 8, v + 9) != 10)
      continue;
    int id = (int)v[0];
    if (id >= ucap) {
      int nc = ucap ? 2 * ucap : 16384;
      while (nc <= id) nc *= 2;
      u = realloc(u, sizeof(double) * (size_t)nc);
      for (int k = ucap; k < nc; k++) u[k] = 0;
      ucap = nc;
    }
    u[id] = sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
    if (id > maxnode) maxnode = id;
    if (v[3] == 0.0 && v[9] > F->peak_rz) F->peak_rz = v[9];
  }
  fclose(f);
  /* Elements: von Mises of the hexes, axial forces of the rods. */
  snprintf(path, sizeof(path), "%s/solve/elements.csv", dir);
  f = fopen(path, "r");
  if (!f || !fgets(line, sizeof(line), f)) {
    fprintf(stderr, "stand figures: cannot read %s\n", path);
    if (f) fclose(f);
    goto done;
  }
  int ecap = 0;
  while (fgets(line, sizeof(line), f)) {
    char type[16];
    int id;
    if (sscanf(line, "%d,%15[^,],", &id, type) != 2 || id < 0) continue;
    if (id >= ecap) {
      int nc = ecap ? 2 * ecap : 16384;
      while (nc <= id) nc *= 2;
      vm = realloc(vm, sizeof(double) * (size_t)nc);
      axial = realloc(axial, sizeof(double) * (size_t)nc);
      isrod = realloc(isrod, (size_t)nc);
      for (int k = ecap; k < nc; k++) vm[k] = axial[k] = 0, isrod[k] = 0;
      ecap = nc;
    }
    if (id > maxel) maxel = id;
    if (!strcmp(type, "C3D8")) {
      char mat[64];
      sscanf(line, "%*d,%*[^,],%63[^,],%lf", mat, &vm[id]);
    } else {
      const char *last = strrchr(line, ',');
      axial[id] = last ? atof(last + 1) : 0;
      isrod[id] = 1;
      if (axial[id] > 0) F->taut++;
    }
  }
  fclose(f);
  /* Per bone, and the bundles. */
  for (int s = 0; s < nset; s++) {
    const sf_set *S = &sets[s];
    if (!strncmp(S->name, "BONE_", 5) && F->nbone < SF_MAX_BONES) {
      double *val = malloc(sizeof(double) * (size_t)(S->n ? S->n : 1));
      int nv = 0;
      for (int i = 0; i < S->n; i++) {
        int e = S->id[i];
        if (e <= 0 || e >= ecap || e > maxhex) continue;
        val[nv++] = vm[e];
        for (int a = 0; a < 8; a++) {
          int nd = hexnodes[8 * (size_t)e + a];
          if (nd > 0 && nd < ucap && u[nd] > F->umax_bone) F->umax_bone = u[nd];
        }
      }
      if (nv > 0) {
        qsort(val, (size_t)nv, sizeof(double), sf_cmp_double);
        int b = F->nbone++;
        snprintf(F->bone[b], sizeof(F->bone[b]), "%s", S->name + 5);
        F->bone_max[b] = val[nv - 1];
        F->bone_p90[b] = val[(int)floor(0.9 * (nv - 1))];
      }
      free(val);
    } else if (!strncmp(S->name, "LIG_", 4)) {
      double sum = 0;
      for (int i = 0; i < S->n; i++)
        if (S->id[i] > 0 && S->id[i] < ecap && isrod[S->id[i]]) sum += axial[S->id[i]];
      if (sum > F->bundle_max) {
        F->bundle_max = sum;
        snprintf(F->bundle_name, sizeof(F->bundle_name), "%s", S->name + 4);
      }
    }
  }
  snprintf(path, sizeof(path), "%s/solve/summary.json", dir);
  char *js = tu_slurp(path, NULL);
  cJSON *sum = js ? cJSON_Parse(js) : NULL;
  free(js);
  const cJSON *it = sum ? cJSON_GetObjectItem(sum, "newton_iterations") : NULL;
  const cJSON *fa = sum ? cJSON_GetObjectItem(sum, "factorisations") : NULL;
  if (!cJSON_IsNumber(it) || !cJSON_IsNumber(fa)) {
    fprintf(stderr, "stand figures: %s has no newton_iterations or factorisations\n", path);
    cJSON_Delete(sum);
    goto done;
  }
  F->iterations = it->valueint;
  F->factorisations = fa->valueint;
  cJSON_Delete(sum);
  rc = F->nbone == SF_MAX_BONES ? 0 : 1;
  if (rc) fprintf(stderr, "stand figures: %d bones in %s/mesh.inp (expected %d)\n", F->nbone, dir, SF_MAX_BONES);
done:
  for (int s = 0; s < nset; s++) free(sets[s].id);
  free(sets);
  free(hexnodes);
  free(u);
  free(vm);
  free(axial);
  free(isrod);
  return rc;
}

/* The figures as C initialisers, to refresh a golden table after a deliberate change. */
static void stand_figures_print(const stand_figures *F) {
  printf("  .peak_rz = %.6g, .umax_bone = %.6g, .taut = %d, .bundle_max = %.6g, .bundle_name = \"%s\",\n", F->peak_rz,
         F->umax_bone, F->taut, F->bundle_max, F->bundle_name);
  printf("  .iterations = %d, .factorisations = %d,\n", F->iterations, F->factorisations);
  for (int b = 0; b < F->nbone; b++)
    printf("  /* %-24s */ max %.6g, p90 %.6g\n", F->bone[b], F->bone_max[b], F->bone_p90[b]);
}

#endif
