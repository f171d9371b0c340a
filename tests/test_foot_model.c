/* footfe model (issue 10, item 3): a model file for a folder of bone surfaces from the template.
 *  - the default bones themselves: every attachment point comes back where the template has it
 *    (in the aligned frame the model is written in), within 0.02 mm (the template's points are
 *    its surfaces' vertices rounded to 0.01 mm);
 *  - the same bones 8 % larger, turned, moved, in metres, and mirrored into a left foot: every
 *    point lands where the similarity puts it (x and y times 1.08, z times 1.08 about the heel
 *    pad's 17 mm), within 0.05 mm, and the mirror is reported;
 *  - without the toes: 12 bones, the MTP bundles and axes gone, the fascia's five bands and the toe
 *    muscles' regions moved to the metatarsal heads (flexors plantar, extensors dorsal);
 *  - every bone 15 % longer along its long axis and 5 % thinner across (about its centroid): every
 *    point lands where that stretch takes it, within 0.5 mm (the map stretches along the template
 *    bone's principal axes to the user bone's extent), and the check names the overlaps that
 *    stretching in place makes;
 *  - every bone bent, swayed and tapered about its centroid (a smooth non-affine warp of up to
 *    about 4 mm): the points land nearer where that warp takes them than the affine maps alone
 *    (--affine) put them, under 0.4 times as far on average and 0.6 times at most (the
 *    deformable registration, ff_surface_register);
 *  - the toes as their phalanges (each default toe cut into two pieces 2.5 mm apart, the third
 *    into three, under the names segmentations use): 17 bones, the toes' points within 0.5 mm
 *    of where the whole toes have them, and at h = 2 every toe meshed as one body (its pieces
 *    bridged);
 * each written model read back and passing footfe check with no error, and the larger left foot's
 * model meshed with a standing step (600 N, h = 4) and solved to convergence.
 * ctest-label: unit
 * ctest-timeout: 600 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"
#include "footfe/foot.h"
#include "footfe/mesh.h"
#include "footfe/tensor.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* Write s as an OBJ after x' = M (x / 1000 * sigma) + t (M 3x3 row-major), metres. */
static int write_obj(const char *path, const ff_surface *s, const double *M, const double *t, double sigma) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  for (int v = 0; v < s->nvert; v++) {
    const double *p = s->x + 3 * v;
    double q[3];
    for (int i = 0; i < 3; i++) q[i] = (M[3 * i] * p[0] + M[3 * i + 1] * p[1] + M[3 * i + 2] * p[2]) * sigma / 1000 + t[i];
    fprintf(f, "v %.17g %.17g %.17g\n", q[0], q[1], q[2]);
  }
  for (int k = 0; k < s->ntri; k++) fprintf(f, "f %d %d %d\n", s->tri[3 * k] + 1, s->tri[3 * k + 1] + 1, s->tri[3 * k + 2] + 1);
  return fclose(f);
}

/* Run footfe model on dir; read the model back into m. */
static int model(const char *exe, const char *dir, const char *out, const char *extra, ff_foot *m, char *log, size_t n) {
  char cmd[4096], lp[1100];
  snprintf(lp, sizeof(lp), "%s.log", out);
  snprintf(cmd, sizeof(cmd), "'%s' model '%s' -o '%s' %s > '%s' 2>&1", exe, dir, out, extra, lp);
  int rc = tu_run(cmd);
  tu_read_text(lp, log, n);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_foot_init(m);
  if (rc == 0 && ff_foot_read(out, m, &ctx)) {
    fprintf(stderr, "%s: %s\n", out, ctx.err_msg);
    return -1;
  }
  return rc;
}

/* Every attachment point of the template t (bundle ends' and regions' parts) paired with the
 * same point of a model m mapped from it: their count (at most MAX_PAIRS). */
#define MAX_PAIRS 512
static int part_pairs(const ff_foot *t, const ff_foot *m, const ff_foot_part **tp, const ff_foot_part **mp) {
  int n = 0;
  for (int i = 0; i < t->nlig + t->nregion; i++) {
    const ff_foot_region *a[2], *o[2];
    int ne = 1;
    if (i < t->nlig) a[0] = &t->lig[i].from, a[1] = &t->lig[i].to, o[0] = &m->lig[i].from, o[1] = &m->lig[i].to, ne = 2;
    else a[0] = &t->region[i - t->nlig], o[0] = &m->region[i - t->nlig];
    for (int e = 0; e < ne; e++)
      for (int k = 0; k < a[e]->npart && n < MAX_PAIRS; k++) tp[n] = &a[e]->part[k], mp[n++] = &o[e]->part[k];
  }
  return n;
}

/* A smooth non-affine warp of one bone about its centroid c, in its principal axes e1 (longest),
 * e2, e3 with half-length l = sqrt(3 var1), t = (p - c).e1 / l:
 *   p' = p + 0.08 l (t^2 - 1/3) e2 + 0.04 l sin(pi t) e3 + 0.05 ((p - c).e2) t e2,
 * a bend, an S-shaped sway and a taper. */
typedef struct bend_info {
  double c[3], e[3][3], l;
} bend_info;

static void bend_setup(const ff_surface *s, bend_info *bi) {
  double V, C[9], w[3], E[9];
  ff_surface_volume_moments(s, bi->c, &V, C);
  ff_sym3_eigen(C, w, E);
  int o[3] = {0, 1, 2};
  for (int a = 0; a < 3; a++)
    for (int b = a + 1; b < 3; b++)
      if (w[o[b]] > w[o[a]]) {
        int tmp = o[a];
        o[a] = o[b], o[b] = tmp;
      }
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < 3; i++) bi->e[k][i] = E[3 * i + o[k]];
  bi->l = sqrt(3 * w[o[0]]);
}

static void bend(const bend_info *bi, const double p[3], double q[3]) {
  double d[3] = {p[0] - bi->c[0], p[1] - bi->c[1], p[2] - bi->c[2]};
  const double t = (d[0] * bi->e[0][0] + d[1] * bi->e[0][1] + d[2] * bi->e[0][2]) / bi->l;
  const double s2 = d[0] * bi->e[1][0] + d[1] * bi->e[1][1] + d[2] * bi->e[1][2];
  const double a2 = 0.08 * bi->l * (t * t - 1.0 / 3) + 0.05 * s2 * t, a3 = 0.04 * bi->l * sin(M_PI * t);
  for (int i = 0; i < 3; i++) q[i] = p[i] + a2 * bi->e[1][i] + a3 * bi->e[2][i];
}

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  if (!exe) return 1;
  char tmp[256], path[1024], d1[512], d2[512], d3[512], log[65536];
  const ff_foot_part *tp[MAX_PAIRS], *mp[MAX_PAIRS];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_model")) return 1;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_foot t;
  snprintf(path, sizeof(path), "%s/meshes/foot.yaml", FF_SOURCE_DIR);
  if (ff_foot_read(path, &t, &ctx)) return 1;
  ff_surface *s = calloc((size_t)t.nbone, sizeof(*s));
  double Ts[12], At[12];
  if (ff_foot_import(&t, s, Ts, NULL, &ctx) || ff_foot_align(&t, s, At, NULL, &ctx)) {
    fprintf(stderr, "%s\n", ctx.err_msg);
    return 1;
  }
  /* the three folders */
  snprintf(d1, sizeof(d1), "%s/self", tmp);
  snprintf(d2, sizeof(d2), "%s/left", tmp);
  snprintf(d3, sizeof(d3), "%s/notoes", tmp);
  const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, zero[3] = {0, 0, 0};
  const double c = cos(0.7), sn = sin(0.7);
  /* a turn by 0.7 rad about z then a mirror in y (a left foot), moved, in metres, 8 % larger */
  const double Mleft[9] = {c, -sn, 0, -sn, -c, 0, 0, 0, 1};
  const double tl[3] = {0.31, -0.12, 0.9};
  const double sigma = 1.08;
  char cmd[2048];
  snprintf(cmd, sizeof(cmd), "mkdir -p '%s' '%s' '%s'", d1, d2, d3);
  tu_run(cmd);
  /* an extra surface the template has no bone for: named as not used */
  snprintf(path, sizeof(path), "%s/tibia.stl", d3);
  tu_write_text(path, "solid tibia\nendsolid tibia\n");
  for (int b = 0; b < t.nbone; b++) {
    snprintf(path, sizeof(path), "%s/%s.obj", d1, t.bone[b].name);
    write_obj(path, &s[b], I, zero, 1000.0);
    snprintf(path, sizeof(path), "%s/%s.obj", d2, t.bone[b].name);
    write_obj(path, &s[b], Mleft, tl, sigma);
    if (strncmp(t.bone[b].name, "toe_", 4)) {
      snprintf(path, sizeof(path), "%s/%s.obj", d3, t.bone[b].name);
      write_obj(path, &s[b], I, zero, 1000.0);
    }
  }
  /* 1. the bones themselves */
  ff_foot m;
  snprintf(path, sizeof(path), "%s/self.yaml", tmp);
  int rc = model(exe, d1, path, "", &m, log, sizeof(log));
  CHECK(rc == 0 && strstr(log, "0 errors"), "footfe model on the default bones: exit %d\n%s", rc, log);
  if (rc == 0) {
    double worst = 0;
    for (int i = 0; i < t.nlig; i++) {
      const ff_foot_region *a[2] = {&t.lig[i].from, &t.lig[i].to}, *b[2] = {&m.lig[i].from, &m.lig[i].to};
      for (int e = 0; e < 2; e++)
        for (int k = 0; k < a[e]->npart; k++) {
          double q[3];
          ff_foot_xform_point(At, a[e]->part[k].at, q);
          for (int d = 0; d < 3; d++) worst = fmax(worst, fabs(q[d] - b[e]->part[k].at[d]));
        }
    }
    char png[1100];
    snprintf(png, sizeof(png), "%s/self_medial.png", tmp);
    CHECK(tu_file_size(png) > 10000, "%s: no picture of the attachments", png);
    CHECK(m.nlig == t.nlig && worst < 0.02, "the default bones onto themselves: %d bundles, points off by %.4f mm", m.nlig, worst);
    printf("the default bones onto themselves: attachment points within %.4f mm\n", worst);
    ff_foot_free(&m);
  }
  /* 2. larger, turned, moved, in metres, a left foot */
  snprintf(path, sizeof(path), "%s/left.yaml", tmp);
  rc = model(exe, d2, path, "--scale 1000", &m, log, sizeof(log));
  CHECK(rc == 0 && strstr(log, "0 errors") && strstr(log, "a left foot mirrored") && strstr(log, "foot 1.080 x"),
        "footfe model on the larger left foot: exit %d\n%s", rc, log);
  if (rc == 0) {
    const double pad = t.fat.thickness_heel;
    double worst = 0;
    for (int g = 0; g < t.nregion; g++)
      for (int k = 0; k < t.region[g].npart; k++) {
        double q[3], w[3];
        ff_foot_xform_point(At, t.region[g].part[k].at, q);
        w[0] = sigma * q[0], w[1] = sigma * q[1], w[2] = sigma * q[2] + pad * (1 - sigma);
        for (int d = 0; d < 3; d++) worst = fmax(worst, fabs(w[d] - m.region[g].part[k].at[d]));
      }
    CHECK(worst < 0.05, "the larger left foot: region points off their similar place by %.4f mm", worst);
    printf("the larger, turned, mirrored foot: region points within %.4f mm of their similar place\n", worst);
    ff_foot_free(&m);
  }
  /* 2b. and that model meshes and stands: footfe mesh --stand 600 and footfe solve converge */
  snprintf(cmd, sizeof(cmd),
           "cd '%s' && '%s' mesh left.yaml -o left_out --stand 600 --h 4 --tissues '%s/materials/tissues.yaml' > mesh.log 2>&1 "
           "&& '%s' solve left_out/mesh.inp -o left_out/solve > solve.log 2>&1",
           tmp, exe, FF_SOURCE_DIR, exe);
  rc = tu_run(cmd);
  snprintf(path, sizeof(path), "%s/solve.log", tmp);
  tu_read_text(path, log, sizeof(log));
  CHECK(rc == 0 && strstr(log, "converged:"), "the larger left foot's model, meshed and stood on 600 N at h = 4: exit %d\n%s",
        rc, log);
  /* 3. no toes */
  snprintf(path, sizeof(path), "%s/notoes.yaml", tmp);
  rc = model(exe, d3, path, "", &m, log, sizeof(log));
  CHECK(rc == 0 && strstr(log, "0 errors") && strstr(log, "no file for toe_1, toe_2, toe_3, toe_4, toe_5") &&
            strstr(log, "not used (no bone of the template has their names): tibia.stl"),
        "footfe model without the toes: exit %d\n%s", rc, log);
  if (rc == 0) {
    int toe = 0;
    for (int i = 0; i < m.nlig; i++)
      for (int e = 0; e < 2; e++) {
        const ff_foot_region *r = e ? &m.lig[i].to : &m.lig[i].from;
        for (int k = 0; k < r->npart; k++) toe += !strncmp(m.bone[r->part[k].bone].name, "toe_", 4);
      }
    CHECK(m.nbone == 12 && toe == 0 && m.pos.nmtp == 0, "without the toes: %d bones, %d ends on toes, %d MTP axes",
          m.nbone, toe, m.pos.nmtp);
    /* the fascia's five bands and the toe muscles moved to the metatarsal heads: the flexor's
     * below the extensor's */
    int bands = 0;
    for (int i = 0; i < m.nlig; i++)
      bands += m.lig[i].fascia && !strncmp(m.bone[m.lig[i].to.part[0].bone].name, "metatarsal_", 11);
    int ehl = ff_foot_find_region(&m, "EHL"), fhl = ff_foot_find_region(&m, "FHL");
    CHECK(bands == 5 && ehl >= 0 && fhl >= 0 && !strcmp(m.bone[m.region[ehl].part[0].bone].name, "metatarsal_1") &&
              m.region[fhl].part[0].at[2] < m.region[ehl].part[0].at[2] - 5,
          "without the toes: %d fascia bands on metatarsals, EHL %d, FHL %d", bands, ehl, fhl);
    ff_foot_free(&m);
  }
  /* 4. every bone 15 % longer along its long axis and 5 % thinner across, about its centroid (a
   * shape the similarity cannot follow): every point lands where that stretch takes it */
  {
    char d4[512];
    snprintf(d4, sizeof(d4), "%s/stretched", tmp);
    snprintf(cmd, sizeof(cmd), "mkdir -p '%s'", d4);
    tu_run(cmd);
    double *Mb = calloc(9 * (size_t)t.nbone, sizeof(double)), *cb = calloc(3 * (size_t)t.nbone, sizeof(double));
    for (int b = 0; b < t.nbone; b++) {
      bend_info ax; /* the bone's centroid and long axis */
      bend_setup(&s[b], &ax);
      memcpy(cb + 3 * b, ax.c, sizeof(ax.c));
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) Mb[9 * b + 3 * i + j] = 0.95 * (i == j) + 0.20 * ax.e[0][i] * ax.e[0][j];
      /* x' = M (x - c) + c, written in mm: M x / 1000 * 1000 + (c - M c) */
      double tb[3];
      for (int i = 0; i < 3; i++) {
        tb[i] = cb[3 * b + i];
        for (int j = 0; j < 3; j++) tb[i] -= Mb[9 * b + 3 * i + j] * cb[3 * b + j];
      }
      snprintf(path, sizeof(path), "%s/%s.obj", d4, t.bone[b].name);
      write_obj(path, &s[b], Mb + 9 * b, tb, 1000.0);
    }
    snprintf(path, sizeof(path), "%s/stretched.yaml", tmp);
    /* stretched in place the bones overlap their neighbours: the model is written, and its check
     * says so (exit 1) */
    rc = model(exe, d4, path, "", &m, log, sizeof(log));
    CHECK(rc == 1 && strstr(log, "error: bones 'talus' and 'navicular' overlap"),
          "footfe model on the stretched bones: exit %d, expected 1 with the overlaps named\n%s", rc, log);
    ff_ctx_init(&ctx);
    ff_foot_init(&m);
    rc = ff_foot_read(path, &m, &ctx);
    CHECK(rc == 0, "%s: %s", path, ctx.err_msg);
    if (rc == 0) {
      double worst = 0, sim = 0;
      const int np = part_pairs(&t, &m, tp, mp);
      for (int j = 0; j < np; j++) {
        const int b = tp[j]->bone;
        const double *p = tp[j]->at, *c = cb + 3 * b, *M = Mb + 9 * b;
        double x[3], q[3], xs[3], qs[3];
        /* the stretch, and the similarity of the same volume, both in the files' frame */
        const double sv = cbrt(1.15 * 0.95 * 0.95);
        for (int r = 0; r < 3; r++) {
          x[r] = c[r] + M[3 * r] * (p[0] - c[0]) + M[3 * r + 1] * (p[1] - c[1]) + M[3 * r + 2] * (p[2] - c[2]);
          xs[r] = c[r] + sv * (p[r] - c[r]);
        }
        ff_foot_xform_point(m.scan.transform, x, q);
        ff_foot_xform_point(m.scan.transform, xs, qs);
        for (int d = 0; d < 3; d++) worst = fmax(worst, fabs(q[d] - mp[j]->at[d]));
        sim = fmax(sim, sqrt((q[0] - qs[0]) * (q[0] - qs[0]) + (q[1] - qs[1]) * (q[1] - qs[1]) +
                             (q[2] - qs[2]) * (q[2] - qs[2])));
      }
      /* 0.5 mm: the longer calcaneus tilts the aligned frame by 0.2 deg (pitch 12.4 against 12.2 deg), which
       * the map, built in the two aligned frames, does not undo (0.2 deg x 70 mm = 0.25 mm) */
      CHECK(worst < 0.5, "the stretched bones: points off where the stretch takes them by %.4f mm", worst);
      printf("the stretched bones: attachment points within %.4f mm of where the stretch takes them (a similarity "
             "would be up to %.2f mm off before the step onto the bone)\n",
             worst, sim);
      ff_foot_free(&m);
    }
    free(Mb);
    free(cb);
  }
  /* 5. every bone bent and twisted about its centroid (a smooth non-affine warp, up to about
   * 4 mm): with the warp every point lands near where the bend takes it, far nearer than by the
   * affine maps alone (--affine) */
  {
    char d5[512];
    snprintf(d5, sizeof(d5), "%s/bent", tmp);
    snprintf(cmd, sizeof(cmd), "mkdir -p '%s'", d5);
    tu_run(cmd);
    bend_info *bi = calloc((size_t)t.nbone, sizeof(*bi));
    for (int b = 0; b < t.nbone; b++) {
      bend_setup(&s[b], &bi[b]);
      ff_surface bs;
      ff_surface_copy(&s[b], &bs, &ctx);
      for (int v = 0; v < bs.nvert; v++) bend(&bi[b], s[b].x + 3 * v, bs.x + 3 * v);
      snprintf(path, sizeof(path), "%s/%s.obj", d5, t.bone[b].name);
      write_obj(path, &bs, I, zero, 1000.0);
      ff_surface_free(&bs);
    }
    double mean[2] = {0, 0}, worst[2] = {0, 0};
    int npt = 0;
    for (int pass = 0; pass < 2; pass++) {
      snprintf(path, sizeof(path), "%s/bent%s.yaml", tmp, pass ? "_affine" : "");
      rc = model(exe, d5, path, pass ? "--affine" : "", &m, log, sizeof(log));
      if (pass == 0)
        CHECK(strstr(log, "warped onto these"), "footfe model on the bent bones: no registration reported\n%s", log);
      ff_ctx_init(&ctx);
      ff_foot_init(&m);
      rc = ff_foot_read(path, &m, &ctx);
      CHECK(rc == 0, "%s: %s", path, ctx.err_msg);
      if (rc) continue;
      npt = part_pairs(&t, &m, tp, mp);
      for (int j = 0; j < npt; j++) {
        double x[3], q[3];
        bend(&bi[tp[j]->bone], tp[j]->at, x);
        ff_foot_xform_point(m.scan.transform, x, q);
        const double *g = mp[j]->at;
        const double d = sqrt((q[0] - g[0]) * (q[0] - g[0]) + (q[1] - g[1]) * (q[1] - g[1]) + (q[2] - g[2]) * (q[2] - g[2]));
        mean[pass] += d, worst[pass] = fmax(worst[pass], d);
      }
      if (npt) mean[pass] /= npt;
      ff_foot_free(&m);
    }
    /* Bounds relative to the affine maps': the warp takes the surfaces onto each other to
     * about 0.05 mm, but a point may slide along its surface where the bend leaves no trace in
     * the shape (along a straight shaft; a frame the bent calcaneus tilts by 1.2 deg), which no
     * surface matching sees: measured 0.30 against 0.97 mm on average, 1.8 against 3.9 at most. */
    CHECK(mean[0] < 0.4 * mean[1] && worst[0] < 0.6 * worst[1],
          "the bent bones: attachment points %.3f mm off where the bend takes them on average (at most %.3f mm), "
          "against %.3f (%.3f) mm by the affine maps alone",
          mean[0], worst[0], mean[1], worst[1]);
    printf("the bent bones: %d attachment points %.3f mm from where the bend takes them on average (at most %.3f mm) "
           "with the warp, %.3f (at most %.3f) mm by the affine maps alone\n",
           npt, mean[0], worst[0], mean[1], worst[1]);
    free(bi);
  }
  /* 6. the toes as their phalanges: each default toe cut across its long axis into a proximal
   * and a distal piece 2.5 mm apart (the third toe into three), under the names segmentations
   * use; the model makes each toe one bone of its files, maps its points as onto the whole toe,
   * and the mesher joins the pieces into one body */
  {
    char d6[512];
    snprintf(d6, sizeof(d6), "%s/phalanges", tmp);
    snprintf(cmd, sizeof(cmd), "mkdir -p '%s'", d6);
    tu_run(cmd);
    static const char *const prox[5] = {"prox_phalanx1_rvs", "Proximal_Phalanx_2", "phalanx3-proximal", "prox phalanx 4",
                                        "PROXPHALANX5_R"};
    static const char *const dist[5] = {"hallux_distal", "distal_phalanx2", "phalanx_3_distal", "Distal_Phalanx_4_L",
                                        "dist_phalanx5"};
    int nwritten = 0;
    for (int b = 0; b < t.nbone; b++) {
      if (strncmp(t.bone[b].name, "toe_", 4)) {
        snprintf(path, sizeof(path), "%s/%s.obj", d6, t.bone[b].name);
        write_obj(path, &s[b], I, zero, 1000.0);
        continue;
      }
      const int ray = t.bone[b].name[4] - '1';
      bend_info ax;
      bend_setup(&s[b], &ax);
      double n[3] = {ax.e[0][0], ax.e[0][1], ax.e[0][2]};
      if (n[0] < 0) n[0] = -n[0], n[1] = -n[1], n[2] = -n[2]; /* towards the tip */
      const double nc = n[0] * ax.c[0] + n[1] * ax.c[1] + n[2] * ax.c[2], mn[3] = {-n[0], -n[1], -n[2]};
      /* cuts (along n from the centroid): two pieces at 0; the third toe three, at -3 and +3 mm */
      const double cuts[2] = {ray == 2 ? -3.0 : 0.0, 3.0};
      const int ncut = ray == 2 ? 2 : 1;
      for (int p = 0; p <= ncut; p++) {
        ff_surface a, piece;
        int st1 = 1, st2 = 1, ok = 1;
        ff_surface_init(&a);
        ff_surface_init(&piece);
        /* the part between cut p-1 (+1.25 mm) and cut p (-1.25 mm) */
        if (p < ncut) ok = !ff_surface_clip(&s[b], n, nc + cuts[p] - 1.25, &a, &st1, &ctx);
        else ok = !ff_surface_copy(&s[b], &a, &ctx);
        if (ok && p > 0) ok = !ff_surface_clip(&a, mn, -(nc + cuts[p - 1] + 1.25), &piece, &st2, &ctx);
        else if (ok) ok = !ff_surface_copy(&a, &piece, &ctx);
        CHECK(ok && st1 == 1 && st2 == 1, "cutting %s into phalanges: %s", t.bone[b].name, ctx.err_msg);
        const char *nm = p == 0 ? prox[ray] : p == ncut ? dist[ray] : "mid_phalanx3";
        snprintf(path, sizeof(path), "%s/%s.obj", d6, nm);
        if (ok) nwritten += !write_obj(path, &piece, I, zero, 1000.0);
        ff_surface_free(&a);
        ff_surface_free(&piece);
      }
    }
    snprintf(path, sizeof(path), "%s/phalanges.yaml", tmp);
    rc = model(exe, d6, path, "", &m, log, sizeof(log));
    CHECK(nwritten == 11 && rc == 0 && strstr(log, "0 errors") && strstr(log, "5 toes made of their phalanges") &&
              !strstr(log, "not used"),
          "footfe model on the toes as %d phalanges: exit %d\n%s", nwritten, rc, log);
    if (rc == 0) {
      int files = 0;
      for (int b = 0; b < m.nbone; b++) files += !strncmp(m.bone[b].name, "toe_", 4) ? 1 + m.bone[b].nmore : 0;
      /* the toes' points where the template has them on its whole toes (the aligned frame) */
      double worst = 0, mean = 0;
      int npt = 0;
      const int np = part_pairs(&t, &m, tp, mp);
      for (int j = 0; j < np; j++) {
        if (strncmp(t.bone[tp[j]->bone].name, "toe_", 4)) continue;
        double q[3];
        ff_foot_xform_point(At, tp[j]->at, q);
        const double *g = mp[j]->at;
        const double d = sqrt((q[0] - g[0]) * (q[0] - g[0]) + (q[1] - g[1]) * (q[1] - g[1]) + (q[2] - g[2]) * (q[2] - g[2]));
        worst = fmax(worst, d), mean += d, npt++;
      }
      if (npt) mean /= npt;
      CHECK(m.nbone == 17 && files == 11 && npt > 20 && worst < 0.5,
            "the toes as phalanges: %d bones, %d toe files, %d toe points off the whole toes' by %.3f mm at most", m.nbone,
            files, npt, worst);
      printf("the toes as 11 phalanges: %d toe attachment points %.3f mm from the whole toes' on average (at most %.3f mm)\n",
             npt, mean, worst);
      ff_foot_free(&m);
      /* meshed at the default resolution: each toe one body, joined by bridges */
      snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' mesh phalanges.yaml -o phal_out --h 2 --tissues '%s/materials/tissues.yaml' "
               "> phal_mesh.log 2>&1", tmp, exe, FF_SOURCE_DIR);
      rc = tu_run(cmd);
      snprintf(path, sizeof(path), "%s/phal_mesh.log", tmp);
      tu_read_text(path, log, sizeof(log));
      int joined = 0;
      for (const char *p = log; (p = strstr(p, "surfaces joined by")); p++) joined++;
      CHECK(rc == 0 && joined == 5 && !strstr(log, "pieces in the mesh") && !strstr(log, "voxel fragments"),
            "the toes as phalanges meshed at h = 2: exit %d, %d toes joined\n%s", rc, joined, log);
    }
  }
  for (int b = 0; b < t.nbone; b++) ff_surface_free(&s[b]);
  free(s);
  ff_foot_free(&t);
  if (!fails && !getenv("FF_TEST_KEEP")) tu_rmrf(tmp);
  else printf("kept %s\n", tmp);
  return fails ? 1 : 0;
}
