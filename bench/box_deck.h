/* Structured hex8 decks for the ccx comparisons (tests/test_verify_ccx.c) and the benchmark
 * (bench/ffbench.c): a cantilever clamped at x = 0 with a tip shear load, or a block compressed
 * by a prescribed displacement of its top face, in linear (*ELASTIC) or neo-Hookean
 * (*HYPERELASTIC, NEO HOOKE) material, linear or NLGEOM. The deck asks for the tip (or top)
 * displacements with *NODE PRINT, NSET=TIP, which ccx writes to <job>.dat and footfe to
 * node_print_TIP.csv. Units: mm, N, MPa. Header-only. */
#ifndef FF_BOX_DECK_H
#define FF_BOX_DECK_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct box_deck {
  int cube;            /* 0: cantilever with tip load; 1: block, top face pressed down */
  int nx, ny, nz;
  double lx, ly, lz;   /* mm */
  int neo;             /* 0: *ELASTIC E, nu; 1: neo-Hookean with the same small-strain E, nu */
  double E, nu;
  int nlgeom;
  int increments;      /* fixed increments for NLGEOM (DIRECT) */
  double load;         /* cantilever: total tip force (N, -z); cube: top displacement (mm, -z) */
  int full;            /* add *FOOTFE SECTION CONTROLS, FORMULATION=FULL (ccx ignores it with a warning) */
} box_deck;

static inline int box_node(const box_deck *b, int i, int j, int k) { return 1 + i + (b->nx + 1) * (j + (b->ny + 1) * k); }

/* Print one member of a set list, eight per line, without a trailing comma. */
static inline void box_item(FILE *f, int *cnt, int id) {
  if (*cnt) fputs((*cnt % 8) ? ", " : ",\n", f);
  fprintf(f, "%d", id);
  (*cnt)++;
}

/* Write the deck; returns 0 or -1 on an I/O error. */
static inline int box_deck_write(const box_deck *b, const char *path) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fprintf(f, "*HEADING\nfootfe box deck: %s %dx%dx%d %s %s (units mm, N, MPa)\n", b->cube ? "block" : "cantilever",
          b->nx, b->ny, b->nz, b->neo ? "neo-Hookean" : "elastic", b->nlgeom ? "NLGEOM" : "linear");
  fprintf(f, "*NODE, NSET=NALL\n");
  for (int k = 0; k <= b->nz; k++)
    for (int j = 0; j <= b->ny; j++)
      for (int i = 0; i <= b->nx; i++)
        fprintf(f, "%d, %.10g, %.10g, %.10g\n", box_node(b, i, j, k), b->lx * i / b->nx, b->ly * j / b->ny,
                b->lz * k / b->nz);
  fprintf(f, "*ELEMENT, TYPE=C3D8, ELSET=EALL\n");
  int e = 1;
  for (int k = 0; k < b->nz; k++)
    for (int j = 0; j < b->ny; j++)
      for (int i = 0; i < b->nx; i++)
        fprintf(f, "%d, %d, %d, %d, %d, %d, %d, %d, %d\n", e++, box_node(b, i, j, k), box_node(b, i + 1, j, k),
                box_node(b, i + 1, j + 1, k), box_node(b, i, j + 1, k), box_node(b, i, j, k + 1),
                box_node(b, i + 1, j, k + 1), box_node(b, i + 1, j + 1, k + 1), box_node(b, i, j + 1, k + 1));
  /* Supports and the loaded set. */
  fprintf(f, "*NSET, NSET=FIX\n");
  int cnt = 0;
  if (!b->cube) {
    for (int k = 0; k <= b->nz; k++)
      for (int j = 0; j <= b->ny; j++) box_item(f, &cnt, box_node(b, 0, j, k));
  } else {
    for (int j = 0; j <= b->ny; j++)
      for (int i = 0; i <= b->nx; i++) box_item(f, &cnt, box_node(b, i, j, 0));
  }
  fprintf(f, "\n*NSET, NSET=TIP\n");
  cnt = 0;
  if (!b->cube) {
    for (int k = 0; k <= b->nz; k++)
      for (int j = 0; j <= b->ny; j++) box_item(f, &cnt, box_node(b, b->nx, j, k));
  } else {
    for (int j = 0; j <= b->ny; j++)
      for (int i = 0; i <= b->nx; i++) box_item(f, &cnt, box_node(b, i, j, b->nz));
  }
  fprintf(f, "\n*MATERIAL, NAME=MAT\n");
  if (b->neo) {
    double mu = b->E / (2 * (1 + b->nu)), kappa = b->E / (3 * (1 - 2 * b->nu));
    fprintf(f, "*HYPERELASTIC, NEO HOOKE\n%.17g, %.17g\n", mu / 2, 2 / kappa);
  } else {
    fprintf(f, "*ELASTIC\n%.17g, %.17g\n", b->E, b->nu);
  }
  fprintf(f, "*SOLID SECTION, ELSET=EALL, MATERIAL=MAT\n\n");
  if (b->full) fprintf(f, "*FOOTFE SECTION CONTROLS, ELSET=EALL, FORMULATION=FULL\n");
  if (!b->cube) {
    fprintf(f, "*BOUNDARY\nFIX, 1, 3, 0.\n");
  } else {
    /* Bottom face on rollers, with one corner held in x and y and one more in y. */
    fprintf(f, "*BOUNDARY\nFIX, 3, 3, 0.\n%d, 1, 2, 0.\n%d, 2, 2, 0.\n", box_node(b, 0, 0, 0), box_node(b, b->nx, 0, 0));
  }
  if (b->nlgeom) {
    double dt = 1.0 / (b->increments > 0 ? b->increments : 1);
    fprintf(f, "*STEP, NLGEOM, INC=%d\n*STATIC, DIRECT\n%.17g, 1.0\n", 10 * (b->increments + 1), dt);
  } else {
    fprintf(f, "*STEP\n*STATIC\n");
  }
  if (!b->cube) {
    /* Tip load lumped with the weights of bilinear faces, so both codes get identical nodal forces. */
    fprintf(f, "*CLOAD\n");
    for (int k = 0; k <= b->nz; k++)
      for (int j = 0; j <= b->ny; j++) {
        double wj = (j == 0 || j == b->ny) ? 0.5 : 1.0, wk = (k == 0 || k == b->nz) ? 0.5 : 1.0;
        fprintf(f, "%d, 3, %.17g\n", box_node(b, b->nx, j, k), -b->load * wj * wk / (b->ny * b->nz));
      }
  } else {
    fprintf(f, "*BOUNDARY\nTIP, 3, 3, %.17g\n", -b->load);
  }
  fprintf(f, "*NODE PRINT, NSET=TIP\nU, RF\n*END STEP\n");
  return fclose(f) == 0 ? 0 : -1;
}

/* Sum of the z components of set TIP in the last block of a ccx .dat file whose title contains
 * `title` ("displacements (vx,vy,vz)" or "forces (fx,fy,fz)"); *count gets the number of nodes. */
static inline double box_ccx_sum_z(const char *dat_path, const char *title, int *count) {
  FILE *f = fopen(dat_path, "r");
  *count = 0;
  if (!f) return 0.0 / 0.0;
  char line[512];
  double sum = 0;
  int n = 0, in_block = 0;
  while (fgets(line, sizeof(line), f)) {
    if (strstr(line, title)) {
      in_block = 1;
      sum = 0;
      n = 0;
      continue;
    }
    if (!in_block) continue;
    int id;
    double ux, uy, uz;
    if (sscanf(line, "%d %lf %lf %lf", &id, &ux, &uy, &uz) == 4) {
      sum += uz;
      n++;
    } else if (n > 0 && strspn(line, " \t\r\n") != strlen(line)) {
      in_block = 0;
    }
  }
  fclose(f);
  *count = n;
  return n ? sum : 0.0 / 0.0;
}

/* Mean uz of set TIP from a ccx .dat file. */
static inline double box_ccx_tip_uz(const char *dat_path, int *count) {
  double s = box_ccx_sum_z(dat_path, "displacements (vx,vy,vz)", count);
  return *count ? s / *count : s;
}

/* Sum over the nodes of footfe's node_print_TIP.csv (last increment) of the column named col
 * ("uz" or "rfz"); *count gets the number of nodes. */
static inline double box_footfe_sum(const char *csv_path, const char *col, int *count) {
  FILE *f = fopen(csv_path, "r");
  *count = 0;
  if (!f) return 0.0 / 0.0;
  char line[1024];
  int ccol = -1, cinc = -1, k = 0;
  if (!fgets(line, sizeof(line), f)) {
    fclose(f);
    return 0.0 / 0.0;
  }
  for (char *tok = strtok(line, ",\r\n"); tok; tok = strtok(NULL, ",\r\n"), k++) {
    if (!strcmp(tok, col)) ccol = k;
    if (!strcmp(tok, "increment")) cinc = k;
  }
  double sum = 0;
  int n = 0, last_inc = -1;
  while (ccol >= 0 && fgets(line, sizeof(line), f)) {
    double v = 0;
    int inc = 0;
    k = 0;
    for (char *p = line; p; k++) {
      if (k == ccol) v = atof(p);
      if (k == cinc) inc = atoi(p);
      p = strchr(p, ',');
      if (p) p++;
    }
    if (inc != last_inc) {
      last_inc = inc;
      sum = 0;
      n = 0;
    }
    sum += v;
    n++;
  }
  fclose(f);
  *count = n;
  return n ? sum : 0.0 / 0.0;
}

static inline double box_footfe_tip_uz(const char *csv_path, int *count) {
  double s = box_footfe_sum(csv_path, "uz", count);
  return *count ? s / *count : s;
}

#endif
