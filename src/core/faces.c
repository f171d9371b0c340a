/* Boundary faces of a hex8 mesh (see ff_model_skin_faces in footfe/model.h). */
#include <stdlib.h>
#include <string.h>

#include "footfe/model.h"

/* C3D8 faces with outward normals by the right-hand rule (Abaqus face order S1..S6). */
static const int hex_face[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

typedef struct face_key {
  int v[4];  /* sorted corners */
  int id;    /* 6 * hex + face */
} face_key;

static int key_cmp(const void *a, const void *b) {
  const face_key *p = a, *q = b;
  for (int k = 0; k < 4; k++)
    if (p->v[k] != q->v[k]) return p->v[k] < q->v[k] ? -1 : 1;
  return (p->id > q->id) - (p->id < q->id);
}

static int id_cmp(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

int ff_model_skin_faces(const ff_model *m, int **quad, int **hex_of, int *nquad, ff_ctx *ctx) {
  int err = FF_OK;
  face_key *F = NULL;
  int *ids = NULL, n = 0;
  *quad = NULL;
  if (hex_of) *hex_of = NULL;
  *nquad = 0;
  const size_t nf = 6 * (size_t)m->nhex;
  FF_CALLOC(ctx, F, nf);
  for (int e = 0; e < m->nhex; e++)
    for (int j = 0; j < 6; j++) {
      face_key *q = &F[6 * (size_t)e + j];
      for (int k = 0; k < 4; k++) q->v[k] = m->hex[8 * (size_t)e + hex_face[j][k]];
      for (int a = 1; a < 4; a++) /* insertion sort of the four corners */
        for (int b = a; b > 0 && q->v[b - 1] > q->v[b]; b--) {
          int t = q->v[b];
          q->v[b] = q->v[b - 1];
          q->v[b - 1] = t;
        }
      q->id = 6 * e + j;
    }
  qsort(F, nf, sizeof(face_key), key_cmp);
  FF_CALLOC(ctx, ids, nf);
  for (size_t i = 0; i < nf;) {
    size_t j = i + 1;
    while (j < nf && !memcmp(F[j].v, F[i].v, sizeof(F[i].v))) j++;
    if (j - i == 1) ids[n++] = F[i].id;
    i = j;
  }
  qsort(ids, (size_t)n, sizeof(int), id_cmp);
  FF_CALLOC(ctx, *quad, 4 * (size_t)n);
  if (hex_of) FF_CALLOC(ctx, *hex_of, n);
  for (int i = 0; i < n; i++) {
    int e = ids[i] / 6, j = ids[i] % 6;
    for (int k = 0; k < 4; k++) (*quad)[4 * i + k] = m->hex[8 * (size_t)e + hex_face[j][k]];
    if (hex_of) (*hex_of)[i] = e;
  }
  *nquad = n;
cleanup:
  free(F);
  free(ids);
  if (err) {
    free(*quad);
    *quad = NULL;
    if (hex_of) free(*hex_of), *hex_of = NULL;
  }
  return err;
}

int ff_model_projected_weights(const ff_model *m, const ff_set *set, const double d[3], double *w, double *sum,
                               ff_ctx *ctx) {
  int err = FF_OK, *quad = NULL, nq = 0, *pos = NULL;
  *sum = 0;
  for (int k = 0; k < set->n; k++) w[k] = 0;
  FF_TRY(ff_model_skin_faces(m, &quad, NULL, &nq, ctx));
  FF_CALLOC(ctx, pos, m->nnode);
  for (int v = 0; v < m->nnode; v++) pos[v] = -1;
  for (int k = 0; k < set->n; k++) pos[set->item[k]] = k;
  for (int f = 0; f < nq; f++) {
    const int *q = quad + 4 * (size_t)f;
    int all = 1;
    for (int k = 0; k < 4 && all; k++) all = pos[q[k]] >= 0;
    if (!all) continue;
    const double *x0 = m->x + 3 * q[0], *x1 = m->x + 3 * q[1], *x2 = m->x + 3 * q[2], *x3 = m->x + 3 * q[3];
    /* Outward vector area of the quad, 0.5 (x2 - x0) x (x3 - x1). */
    double d1[3], d2[3];
    for (int k = 0; k < 3; k++) d1[k] = x2[k] - x0[k], d2[k] = x3[k] - x1[k];
    double A[3] = {0.5 * (d1[1] * d2[2] - d1[2] * d2[1]), 0.5 * (d1[2] * d2[0] - d1[0] * d2[2]),
                   0.5 * (d1[0] * d2[1] - d1[1] * d2[0])};
    double a = -(A[0] * d[0] + A[1] * d[1] + A[2] * d[2]);
    if (a <= 0) continue; /* a face looking along the load gets nothing from it */
    for (int k = 0; k < 4; k++) w[pos[q[k]]] += 0.25 * a;
    *sum += a;
  }
cleanup:
  free(quad);
  free(pos);
  return err;
}
