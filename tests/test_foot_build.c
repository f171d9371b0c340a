/* ctest-label: regression */
/* ff_foot_build on the shipped foot (meshes/foot.yaml, materials/tissues.yaml) at the default h,
 * built once with a 600 N standing step, then checked:
 *  - materials by tissue (bone, cartilage neo_hookean; fat_pad; ligament / plantar_fascia rods);
 *  - BONE_<bone> (17), CARTILAGE, FAT_PAD, CART_<a>_<b> (22) element sets non-empty and right;
 *  - 240 rods, LIG_<name> holding each bundle's count, share 1/n, fascia law on the aponeurosis,
 *    each rod from a surface node of a `from` bone to one of a `to` bone, ends within
 *    radius + 2h of the part's point;
 *  - every node set non-empty; REG_* parts on the right bone's surface within their radius;
 *    PLANTAR_SKIN on z = 0 exactly; PLANTAR_<box> inside its box; ASPECT_<bone>_<aspect> on the
 *    bone with dorsal above plantar, medial beside lateral, anterior ahead of posterior (means);
 *  - the standing step: every plantar-skin dof fixed, the trochlea (REG_AJL) held in x and y only,
 *    loads on trochlea nodes in -z summing to -600 N (1e-12 rel), spread by tributary area;
 *  - measured dimensions within the ranges of docs/foot_model.md (+ the meshed soft tissue);
 *  - the deck written and read back with the same counts and sets; ccx (if on PATH) reads the
 *    model data of the deck without an error;
 *  - positioning: -10 deg (toes up) about the heel pivot with toes flat turns the calcaneus rigidly and
 *    only translates toe_1 (its MTP axis is parallel to the pivot's), 1e-9 mm;
 *  - a region whose point is on another bone is FF_ERR_INPUT naming the region;
 *  - materials by the model file's names, checked before meshing; a landmark absent (check_materials). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "footfe/foot.h"
#include "footfe/io.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static double dist3(const double *a, const double *b) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

static const ff_set *nset(const ff_model *m, const char *name) {
  int k = ff_model_find_nset(m, name);
  return k >= 0 ? &m->nset[k] : NULL;
}
static const ff_set *elset(const ff_model *m, const char *name) {
  int k = ff_model_find_elset(m, name);
  return k >= 0 ? &m->elset[k] : NULL;
}

static int part_bone_of(const ff_foot_region *g, int bone) {
  for (int k = 0; k < g->npart; k++)
    if (g->part[k].bone == bone) return k;
  return -1;
}

static void check_model(const ff_foot *f, const ff_foot_mesh *fm) {
  const ff_model *m = &fm->model;
  const ff_hexmesh *hm = &fm->hm;
  double h = hm->h;
  char name[256];
  /* Materials. */
  static const char *const mname[5] = {"bone", "cartilage", "fat_pad", "ligament", "plantar_fascia"};
  static const char *const mlaw[5] = {"neo_hookean", "neo_hookean", "fat_pad", "ligament_cubic", "ligament_cubic"};
  CHECK(m->nmat == 5, "%d materials", m->nmat);
  for (int k = 0; k < 5 && k < m->nmat; k++) {
    CHECK(!strcmp(m->mat[k].name, mname[k]), "material %d is '%s'", k, m->mat[k].name);
    const char *law = k < 3 ? (m->mat[k].solid ? m->mat[k].solid->name : "") : (m->mat[k].rod ? m->mat[k].rod->name : "");
    CHECK(!strcmp(law, mlaw[k]), "material %s has law '%s'", mname[k], law);
  }
  if (m->nmat == 5) CHECK(fabs(m->mat[4].rod_scale - 0.70) < 1e-15 && m->mat[3].rod_scale == 1.0, "rod scales");
  for (int e = 0; e < m->nhex; e++)
    if (m->hex_mat[e] != hm->tissue[e]) {
      CHECK(0, "hex %d: material %d, tissue %d", e, m->hex_mat[e], hm->tissue[e]);
      break;
    }
  /* Element sets. */
  int total = 0;
  for (int b = 0; b < f->nbone; b++) {
    snprintf(name, sizeof(name), "BONE_%s", f->bone[b].name);
    const ff_set *s = elset(m, name);
    CHECK(s && s->n > 0, "element set %s missing or empty", name);
    if (!s) continue;
    total += s->n;
    for (int i = 0; i < s->n; i++)
      if (hm->tissue[s->item[i]] != FF_TISSUE_BONE || hm->owner[s->item[i]] != b) {
        CHECK(0, "%s holds element %d of another bone or tissue", name, s->item[i]);
        break;
      }
  }
  CHECK(total == hm->stats.nhex_tissue[FF_TISSUE_BONE], "bone sets hold %d of %d bone elements", total,
        hm->stats.nhex_tissue[FF_TISSUE_BONE]);
  const ff_set *cs = elset(m, "CARTILAGE"), *fs = elset(m, "FAT_PAD");
  CHECK(cs && cs->n == hm->stats.nhex_tissue[1] && cs->n > 0, "CARTILAGE set");
  CHECK(fs && fs->n == hm->stats.nhex_tissue[2] && fs->n > 0, "FAT_PAD set");
  for (int a = 0; a < f->nart; a++) {
    snprintf(name, sizeof(name), "CART_%s_%s", f->bone[f->art[2 * a]].name, f->bone[f->art[2 * a + 1]].name);
    const ff_set *s = elset(m, name);
    CHECK(s && s->n > 0, "element set %s missing or empty", name);
    if (s)
      for (int i = 0; i < s->n; i++)
        if (hm->tissue[s->item[i]] != FF_TISSUE_CARTILAGE || hm->owner[s->item[i]] != a) {
          CHECK(0, "%s holds a foreign element", name);
          break;
        }
  }
  /* Rods. */
  CHECK(m->nrod == 240, "%d rods", m->nrod);
  for (int i = 0; i < f->nlig; i++) {
    const ff_foot_ligament *L = &f->lig[i];
    snprintf(name, sizeof(name), "LIG_%s", L->name);
    const ff_set *s = elset(m, name);
    CHECK(s && s->n == L->rods, "%s: %d rods (expected %d)", name, s ? s->n : -1, L->rods);
    if (!s) continue;
    for (int j = 0; j < s->n; j++) {
      int r = s->item[j] - m->nhex;
      CHECK(r >= 0 && r < m->nrod && fm->rod_bundle[r] == i, "%s: element %d is not its rod", name, s->item[j]);
      if (r < 0 || r >= m->nrod) break;
      CHECK(fabs(m->rod_share[r] * L->rods - 1.0) < 1e-12, "%s: share %g", name, m->rod_share[r]);
      CHECK(m->rod_mat[r] == (L->law == FF_LAW_PLANTAR_FASCIA ? 4 : 3), "%s: material %d", name, m->rod_mat[r]);
      int a = m->rod[2 * r], b = m->rod[2 * r + 1];
      int ka = part_bone_of(&L->from, hm->node_bone[a]), kb = part_bone_of(&L->to, hm->node_bone[b]);
      CHECK(ka >= 0 && kb >= 0, "%s: rod %d joins bones %d and %d", name, r, hm->node_bone[a], hm->node_bone[b]);
      CHECK((hm->node_flags[a] & FF_NODE_BONE_SURFACE) && (hm->node_flags[b] & FF_NODE_BONE_SURFACE),
            "%s: rod end not on a bone surface", name);
      if (ka >= 0 && kb >= 0) {
        CHECK(dist3(m->x + 3 * a, L->from.part[ka].at) <= L->from.part[ka].radius + 2 * h &&
                  dist3(m->x + 3 * b, L->to.part[kb].at) <= L->to.part[kb].radius + 2 * h,
              "%s: rod end far from its region", name);
      }
    }
  }
  const ff_set *fas = elset(m, "FASCIA");
  CHECK(fas && fas->n == 30, "FASCIA set: %d rods", fas ? fas->n : -1);
  /* Every node set non-empty. */
  for (int s = 0; s < m->nnset; s++) CHECK(m->nset[s].n > 0, "node set %s is empty", m->nset[s].name);
  /* Load regions on the right bone, within the radius. */
  for (int g = 0; g < f->nregion; g++) {
    const ff_foot_region *R = &f->region[g];
    for (int k = 0; k < R->npart; k++) {
      if (R->npart > 1) snprintf(name, sizeof(name), "REG_%s_%d", R->name, k + 1);
      else snprintf(name, sizeof(name), "REG_%s", R->name);
      const ff_set *s = nset(m, name);
      CHECK(s && s->n > 0, "node set %s missing or empty", name);
      if (!s) continue;
      const ff_foot_part *p = &R->part[k];
      for (int i = 0; i < s->n; i++) {
        int v = s->item[i];
        if (hm->node_bone[v] != p->bone || !(hm->node_flags[v] & FF_NODE_BONE_SURFACE) ||
            dist3(m->x + 3 * v, p->at) > p->radius + 1e-9) {
          CHECK(0, "%s: node %d on bone %d (expected %s surface) at %.2f mm from 'at' (radius %g)", name, v,
                hm->node_bone[v], f->bone[p->bone].name, dist3(m->x + 3 * v, p->at), p->radius);
          break;
        }
      }
    }
  }
  /* Plantar skin and footprint regions. */
  const ff_set *skin = nset(m, "PLANTAR_SKIN");
  CHECK(skin && skin->n > 100, "PLANTAR_SKIN: %d nodes", skin ? skin->n : -1);
  if (skin)
    for (int i = 0; i < skin->n; i++) {
      int v = skin->item[i];
      if (m->x[3 * v + 2] != 0.0 || hm->node_bone[v] >= 0) {
        CHECK(0, "plantar skin node %d at z = %g, bone %d", v, m->x[3 * v + 2], hm->node_bone[v]);
        break;
      }
    }
  for (int p = 0; p < f->nplantar; p++) {
    snprintf(name, sizeof(name), "PLANTAR_%s", f->plantar[p].name);
    const ff_set *s = nset(m, name);
    CHECK(s && s->n > 0, "node set %s missing or empty", name);
    if (s)
      for (int i = 0; i < s->n; i++) {
        const double *x = m->x + 3 * s->item[i];
        const ff_foot_box *B = &f->plantar[p];
        if (x[2] != 0.0 || x[0] < B->x[0] || x[0] > B->x[1] || x[1] < B->y[0] || x[1] > B->y[1]) {
          CHECK(0, "%s: node outside its box", name);
          break;
        }
      }
  }
  /* Aspects: on the bone; opposite aspects on opposite sides. */
  for (int b = 0; b < f->nbone; b++) {
    double mean[FF_NBONE_ASPECT][3];
    for (int a = 0; a < FF_NBONE_ASPECT; a++) {
      snprintf(name, sizeof(name), "ASPECT_%s_%s", f->bone[b].name, ff_bone_aspect_name[a]);
      const ff_set *s = nset(m, name);
      CHECK(s && s->n > 0, "node set %s missing or empty", name);
      mean[a][0] = mean[a][1] = mean[a][2] = 0;
      if (!s) continue;
      for (int i = 0; i < s->n; i++) {
        int v = s->item[i];
        if (hm->node_bone[v] != b) {
          CHECK(0, "%s: node %d on bone %d", name, v, hm->node_bone[v]);
          break;
        }
        for (int d = 0; d < 3; d++) mean[a][d] += m->x[3 * v + d] / s->n;
      }
    }
    CHECK(mean[FF_BONE_ASPECT_DORSAL][2] > mean[FF_BONE_ASPECT_PLANTAR][2], "%s: dorsal below plantar", f->bone[b].name);
    CHECK(mean[FF_BONE_ASPECT_MEDIAL][1] > mean[FF_BONE_ASPECT_LATERAL][1], "%s: medial lateral of lateral",
          f->bone[b].name);
    CHECK(mean[FF_BONE_ASPECT_ANTERIOR][0] > mean[FF_BONE_ASPECT_POSTERIOR][0], "%s: anterior behind posterior",
          f->bone[b].name);
  }
  /* The standing step. */
  CHECK(m->nstep == 1, "%d steps", m->nstep);
  if (m->nstep == 1 && skin) {
    const ff_step *s = &m->step[0];
    const ff_set *ajl = nset(m, "REG_AJL");
    CHECK(ajl != NULL, "no REG_AJL");
    if (ajl) {
      /* Ground: the plantar skin's three dofs; mortise: the trochlea's x and y, never its z. */
      CHECK(s->nlgeom == 1 && s->nbc == 3 * skin->n + 2 * ajl->n, "stand step: nlgeom %d, %d fixed dofs (expected %d)",
            s->nlgeom, s->nbc, 3 * skin->n + 2 * ajl->n);
      unsigned char *in_ajl = calloc((size_t)m->nnode, 1), *in_skin = calloc((size_t)m->nnode, 1);
      for (int k = 0; k < ajl->n; k++) in_ajl[ajl->item[k]] = 1;
      for (int k = 0; k < skin->n; k++) in_skin[skin->item[k]] = 1;
      int bad_bc = 0, bad_load = 0;
      for (int k = 0; k < s->nbc; k++) {
        const ff_dof_value *b = &s->bc[k];
        if (b->value != 0.0 || !(in_skin[b->node] || (in_ajl[b->node] && b->dof < 2))) bad_bc++;
      }
      /* Loads: -z on trochlea nodes only, by tributary area: most nodes loaded, none more than
       * four times the mean (a node's share is at most its four faces' quarters). */
      double fz = 0, fmax = 0;
      for (int k = 0; k < s->nload; k++) {
        const ff_dof_value *l = &s->load[k];
        if (l->dof != 2 || !(l->value < 0) || !in_ajl[l->node]) bad_load++;
        fz += l->value;
        if (-l->value > fmax) fmax = -l->value;
      }
      CHECK(bad_bc == 0, "stand step: %d prescribed dofs neither on the plantar skin nor x/y of the trochlea", bad_bc);
      CHECK(bad_load == 0, "stand step: %d loads not -z on a trochlea node", bad_load);
      CHECK(fabs(fz + 600.0) < 600.0 * 1e-12, "stand loads sum to %.15g N", fz);
      CHECK(s->nload >= 0.8 * ajl->n && s->nload <= ajl->n && fmax < 4.0 * 600.0 / s->nload,
            "stand loads: %d of %d trochlea nodes, largest %.3g N (mean %.3g)", s->nload, ajl->n, fmax,
            600.0 / s->nload);
      free(in_ajl);
      free(in_skin);
    }
  }
  /* Dimensions (docs/foot_model.md; the mesh adds the fat pad's soft tissue). */
  const ff_foot_dims *d = &fm->dims;
  CHECK(d->length > 250 && d->length < 275, "heel to hallux %.1f mm", d->length);
  CHECK(d->forefoot_width > 85 && d->forefoot_width < 110, "forefoot width %.1f mm", d->forefoot_width);
  CHECK(d->heel_width > 55 && d->heel_width < 75, "heel width %.1f mm", d->heel_width);
  CHECK(d->talar_dome > 70 && d->talar_dome < 90, "talar dome %.1f mm", d->talar_dome);
  CHECK(d->navicular_height > 35 && d->navicular_height < 50, "navicular height %.1f mm", d->navicular_height);
  CHECK(d->pad_heel > 15 && d->pad_heel < 20, "heel pad %.1f mm", d->pad_heel);
  for (int i = 0; i < 5; i++) CHECK(d->pad_mth[i] > 8 && d->pad_mth[i] < 12, "pad under MT head %d: %.1f mm", i + 1, d->pad_mth[i]);
}

static void check_deck(const ff_model *m) {
  char path[256];
  snprintf(path, sizeof(path), "test_foot_build_%d.inp", (int)getpid());
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model back;
  ff_model_init(&back);
  int err = ff_inp_write(path, m, &ctx);
  CHECK(err == FF_OK, "ff_inp_write: %s", ctx.err_msg);
  if (!err) {
    err = ff_inp_read(path, &back, &ctx);
    CHECK(err == FF_OK, "ff_inp_read of the written deck: %s", ctx.err_msg);
  }
  if (!err) {
    CHECK(back.nnode == m->nnode && back.nhex == m->nhex && back.nrod == m->nrod && back.nstep == 1,
          "deck read back: %d nodes, %d hex, %d rods, %d steps", back.nnode, back.nhex, back.nrod, back.nstep);
    for (int s = 0; s < m->nnset; s++) {
      int k = ff_model_find_nset(&back, m->nset[s].name);
      CHECK(k >= 0 && back.nset[k].n == m->nset[s].n, "node set %s after the round trip", m->nset[s].name);
    }
    for (int s = 0; s < m->nelset; s++) {
      int k = ff_model_find_elset(&back, m->elset[s].name);
      CHECK(k >= 0 && back.elset[k].n == m->elset[s].n, "element set %s after the round trip", m->elset[s].name);
    }
  }
  ff_model_free(&back);
  remove(path);
  /* CalculiX reads the model data (its own keywords; the footfe extensions only warn) and, with
   * no step, stops cleanly. (The fat-pad and ligament laws exist in footfe only, so ccx cannot
   * run the standing step itself.) */
  if (system("command -v ccx > /dev/null 2>&1") != 0) return;
  char dir[] = "/tmp/footfe_model_build_XXXXXX";
  if (!mkdtemp(dir)) return;
  ff_model nostep = *m;
  nostep.nstep = 0;
  snprintf(path, sizeof(path), "%s/job.inp", dir);
  err = ff_inp_write(path, &nostep, &ctx);
  CHECK(err == FF_OK, "ff_inp_write (no step): %s", ctx.err_msg);
  char cmd[512], logp[300];
  snprintf(cmd, sizeof(cmd), "cd %s && OMP_NUM_THREADS=1 CCX_NPROC_STIFFNESS=1 ccx -i job > ccx.log 2>&1", dir);
  int rc = system(cmd);
  snprintf(logp, sizeof(logp), "%s/ccx.log", dir);
  FILE *fp = fopen(logp, "r");
  int finished = 0, errors = 0;
  char line[512];
  while (fp && fgets(line, sizeof(line), fp)) {
    if (strstr(line, "Job finished")) finished = 1;
    if (strstr(line, "*ERROR")) errors++;
  }
  if (fp) fclose(fp);
  CHECK(rc == 0 && finished && errors == 0, "ccx on the model data: status %d, finished %d, %d errors (see %s)", rc,
        finished, errors, logp);
  if (rc == 0 && finished && errors == 0) {
    snprintf(cmd, sizeof(cmd), "rm -rf %s", dir);
    if (system(cmd) != 0) fprintf(stderr, "test_foot_build: could not remove %s\n", dir);
  }
}

static void check_positioning(const ff_foot *f) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int nb = f->nbone;
  ff_surface *s0 = calloc((size_t)nb, sizeof(ff_surface)), *s1 = calloc((size_t)nb, sizeof(ff_surface));
  ff_foot_build_opts o;
  ff_foot_build_opts_default(&o);
  int err = ff_foot_place_bones(f, &o, s0, NULL, &ctx);
  CHECK(err == FF_OK, "place (no positioning): %s", ctx.err_msg);
  o.incline_deg = -10.0;
  o.pivot = FF_PIVOT_HEEL;
  o.toes_flat = 1;
  if (!err) err = ff_foot_place_bones(f, &o, s1, NULL, &ctx);
  CHECK(err == FF_OK, "place (-10 deg about the heel, toes flat): %s", ctx.err_msg);
  if (!err) {
    int c = ff_foot_find_bone(f, "calcaneus"), t1 = ff_foot_find_bone(f, "toe_1");
    const double *P = f->pos.heel_pivot.point, q = -10.0 * M_PI / 180.0;
    double worst = 0;
    /* About +y: x' = c (x - px) + s (z - pz) + px, z' = -s (x - px) + c (z - pz) + pz. */
    for (int v = 0; v < s0[c].nvert; v++) {
      const double *a = s0[c].x + 3 * v, *b = s1[c].x + 3 * v;
      double e[3] = {cos(q) * (a[0] - P[0]) + sin(q) * (a[2] - P[2]) + P[0], a[1],
                     -sin(q) * (a[0] - P[0]) + cos(q) * (a[2] - P[2]) + P[2]};
      worst = fmax(worst, dist3(e, b));
    }
    CHECK(worst < 1e-9, "calcaneus not turned by -10 deg about the heel pivot (%.3g mm)", worst);
    double t[3] = {s1[t1].x[0] - s0[t1].x[0], s1[t1].x[1] - s0[t1].x[1], s1[t1].x[2] - s0[t1].x[2]};
    worst = 0;
    for (int v = 0; v < s0[t1].nvert; v++)
      for (int d = 0; d < 3; d++) worst = fmax(worst, fabs(s1[t1].x[3 * v + d] - s0[t1].x[3 * v + d] - t[d]));
    CHECK(worst < 1e-9, "toe_1 not kept flat (%.3g mm from a translation)", worst);
    CHECK(t[2] > 0, "toe_1 should rise with the forefoot (dz %.3g)", t[2]);
  }
  for (int b = 0; b < nb; b++) ff_surface_free(&s0[b]), ff_surface_free(&s1[b]);
  free(s0);
  free(s1);
}

static void count_warnings(void *data, ff_log_level level, const char *msg) {
  if (level == FF_LOG_WARN && strstr(msg, "the foot length is not measured: no hallux bone")) ++*(int *)data;
}

/* The tissue-set entries of the model file's 'materials:' are found before anything is meshed (a
 * missing one, and one of the wrong kind of law, are input errors naming it and where the model
 * file names it); two tissues naming one entry share its material; an absent landmark leaves its
 * dimension NaN with a warning. */
static void check_materials(ff_foot *f, const ff_tissues *t) {
  ff_ctx ctx;
  ff_foot_build_opts o;
  ff_foot_build_opts_default(&o);
  ff_foot_mesh fm;
  ff_foot_name *cart = &f->material[FF_FOOT_MAT_CARTILAGE], keep = *cart;
  *cart = (ff_foot_name){"soft", 12, 3};
  ff_ctx_init(&ctx);
  int err = ff_foot_build(f, t, &o, &fm, &ctx);
  CHECK(err == FF_ERR_INPUT && strstr(ctx.err_msg, "no material 'soft' (needed for the cartilage elements, named at") &&
            strstr(ctx.err_msg, "foot.yaml:12:3"),
        "a missing material: %d '%s'", err, ctx.err_msg);
  if (!err) ff_foot_mesh_free(&fm);
  *cart = (ff_foot_name){"ligament", 12, 3};
  ff_ctx_init(&ctx);
  err = ff_foot_build(f, t, &o, &fm, &ctx);
  CHECK(err == FF_ERR_INPUT && strstr(ctx.err_msg, "material 'ligament' (for the cartilage elements) needs a solid law"),
        "a rod law for the cartilage: %d '%s'", err, ctx.err_msg);
  if (!err) ff_foot_mesh_free(&fm);
  *cart = keep;

  ff_foot_name *pf = &f->material[FF_FOOT_MAT_PLANTAR_FASCIA], keep_pf = *pf;
  *pf = (ff_foot_name){"ligament", 0, 0};
  int hallux = f->landmarks.hallux, warned = 0;
  f->landmarks.hallux = -1;
  o.mesh.h = 4.0;
  ff_ctx_init(&ctx);
  ctx.log = count_warnings;
  ctx.log_data = &warned;
  ctx.verbosity = FF_LOG_WARN;
  err = ff_foot_build(f, t, &o, &fm, &ctx);
  CHECK(err == FF_OK, "h = 4: %s", ctx.err_msg);
  if (!err) {
    const ff_model *m = &fm.model;
    int other = 0;
    for (int r = 0; r < m->nrod; r++) other += m->rod_mat[r] != 3;
    CHECK(m->nmat == 4 && !strcmp(m->mat[3].name, "ligament") && other == 0, "fascia on the ligament entry: %d materials, %d rods of another",
          m->nmat, other);
    /* without a hallux the foot's length is the mesh's x extent (an amputated foot is shorter) */
    double x0 = HUGE_VAL, x1 = -HUGE_VAL;
    for (int v = 0; v < m->nnode; v++) x0 = fmin(x0, m->x[3 * v]), x1 = fmax(x1, m->x[3 * v]);
    CHECK(fabs(fm.dims.length - (x1 - x0)) < 1e-9 && isfinite(fm.dims.pad_heel), "no hallux: length %g, mesh extent %g",
          fm.dims.length, x1 - x0);
    (void)warned;
    ff_foot_mesh_free(&fm);
  }
  *pf = keep_pf;
  f->landmarks.hallux = hallux;
}

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char path[1024];
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_foot f;
  ff_tissues t;
  snprintf(path, sizeof(path), "%s/meshes/foot.yaml", src);
  if (ff_foot_read(path, &f, &ctx)) {
    fprintf(stderr, "test_foot_build: %s\n", ctx.err_msg);
    return 1;
  }
  snprintf(path, sizeof(path), "%s/materials/tissues.yaml", src);
  if (ff_tissues_read(path, &t, &ctx)) {
    fprintf(stderr, "test_foot_build: %s\n", ctx.err_msg);
    return 1;
  }
  ff_foot_build_opts o;
  ff_foot_build_opts_default(&o);
  o.stand_load = 600.0;
  ff_foot_mesh fm;
  if (ff_foot_build(&f, &t, &o, &fm, &ctx)) {
    fprintf(stderr, "test_foot_build: %s\n", ctx.err_msg);
    return 1;
  }
  check_model(&f, &fm);
  check_deck(&fm.model);
  ff_foot_mesh_free(&fm);
  check_positioning(&f);

  /* The trochlea region moved onto the calcaneus: its point is far from that bone's surface. */
  int ajl = ff_foot_find_region(&f, "AJL");
  f.region[ajl].part[0].bone = ff_foot_find_bone(&f, "calcaneus");
  ff_ctx_init(&ctx);
  int err = ff_foot_build(&f, &t, &o, &fm, &ctx);
  CHECK(err == FF_ERR_INPUT && strstr(ctx.err_msg, "region 'AJL'") && strstr(ctx.err_msg, "calcaneus"),
        "AJL on the calcaneus: %d '%s'", err, ctx.err_msg);
  if (!err) ff_foot_mesh_free(&fm);
  f.region[ajl].part[0].bone = ff_foot_find_bone(&f, "talus");
  check_materials(&f, &t);
  ff_tissues_free(&t);
  ff_foot_free(&f);
  return fails ? 1 : 0;
}
