/* The deck reader's step data cards: *STEP, *STATIC, *BOUNDARY and *CLOAD in a step, *NODE PRINT,
 * *EL PRINT, *FOOTFE STEP CONTROLS, the skipped output requests and *END STEP (inp_private.h).
 *
 * The boundary conditions of a step are those of the previous step (the model-level ones for
 * the first) plus the step's own, a later entry for the same (node, dof) replacing the earlier
 * value (Abaqus OP=MOD); OP=NEW removes all of them, the model-level ones included, as CalculiX
 * does. Loads likewise. */
#include "io/inp_private.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------------------------------------
 * Steps. */

static ff_step *cur_step(ff_inp_reader *r) { return &r->m->step[r->m->nstep - 1]; }

static int kw_op_new(ff_inp_reader *r, int *op_new) {
  int err = FF_OK;
  const char *op;
  FF_TRY(ff_inp_kw_value(r, "OP", 0, &op));
  *op_new = 0;
  if (!op || ff_strcasecmp(op, "MOD") == 0) return FF_OK;
  if (ff_strcasecmp(op, "NEW") == 0)
    *op_new = 1;
  else
    FF_INP_FAIL(r, r->kw.line, "*%s: expected OP=MOD or OP=NEW, got OP=%s", r->kw.name, op);
cleanup:
  return err;
}

static int fld_dof(ff_inp_reader *r, int i, int *dof) {
  int err = FF_OK;
  FF_TRY(ff_inp_fld_int(r, i, "the degree of freedom", dof));
  if (*dof < 1 || *dof > 3)
    FF_INP_FAIL(r, r->fld[i].line, "*%s: expected a degree of freedom 1, 2 or 3 (x, y, z displacement) in field %d, got %d (rotations 4-6 do not exist on C3D8/T3D2)",
            r->kw.name, i + 1, *dof);
cleanup:
  return err;
}

int ff_inp_boundary_params(ff_inp_reader *r, int *op_new) {
  int err = FF_OK;
  const char *type;
  FF_TRY(kw_op_new(r, op_new));
  FF_TRY(ff_inp_kw_value(r, "TYPE", 0, &type));
  if (type && ff_strcasecmp(type, "DISPLACEMENT") != 0) FF_INP_FAIL(r, r->kw.line, "*BOUNDARY: TYPE=%s is not supported; expected TYPE=DISPLACEMENT", type);
cleanup:
  return err;
}

int ff_inp_boundary_lines(ff_inp_reader *r, ff_inp_dofs *l, int op_new) {
  int err = FF_OK;
  int got, any = 0;
  for (;;) {
    FF_TRY(ff_inp_record(r, 0, &got));
    if (!got) break;
    any = 1;
    if (r->nfld < 2 || r->nfld > 4)
      FF_INP_FAIL(r, r->fld[0].line, "*BOUNDARY: expected 'node or node set, first dof[, last dof[, value]]', got %d fields", r->nfld);
    int one, n, d0, d1;
    const int *nodes;
    double value = 0.0;
    FF_TRY(ff_inp_fld_nodes(r, 0, &one, &nodes, &n));
    FF_TRY(fld_dof(r, 1, &d0));
    d1 = d0;
    if (r->nfld >= 3 && r->fld[2].s[0]) FF_TRY(fld_dof(r, 2, &d1));
    if (d1 < d0) FF_INP_FAIL(r, r->fld[0].line, "*BOUNDARY: expected last dof >= first dof, got %d < %d", d1, d0);
    if (r->nfld == 4 && r->fld[3].s[0]) FF_TRY(ff_inp_fld_double(r, 3, "the prescribed value", &value));
    for (int k = 0; k < n; k++)
      for (int d = d0; d <= d1; d++) FF_TRY(ff_inp_dofs_set(l, nodes[k], d - 1, value, r->ctx));
  }
  if (!any && !op_new) FF_INP_FAIL(r, r->kw.line, "*BOUNDARY: expected data lines 'node or node set, first dof, last dof, value'");
cleanup:
  return err;
}

/* *BOUNDARY in a step adds to what the previous step had. As in CalculiX (checked with ccx
 * 2.20), OP=NEW removes every boundary condition in effect, the model-level ones included. */
int ff_inp_card_step_boundary(ff_inp_reader *r) {
  int err = FF_OK;
  int op_new;
  FF_TRY(ff_inp_boundary_params(r, &op_new));
  if (op_new) ff_inp_dofs_clear(&r->cur_bc);
  FF_TRY(ff_inp_boundary_lines(r, &r->cur_bc, op_new));
cleanup:
  return err;
}

int ff_inp_card_cload(ff_inp_reader *r) {
  int err = FF_OK;
  int op_new, got;
  FF_TRY(kw_op_new(r, &op_new));
  if (op_new) ff_inp_dofs_clear(&r->cur_load);
  int any = 0;
  for (;;) {
    FF_TRY(ff_inp_record(r, 0, &got));
    if (!got) break;
    any = 1;
    if (r->nfld != 3) FF_INP_FAIL(r, r->fld[0].line, "*CLOAD: expected 'node or node set, dof, magnitude', got %d fields", r->nfld);
    int one, n, d;
    const int *nodes;
    double value;
    FF_TRY(ff_inp_fld_nodes(r, 0, &one, &nodes, &n));
    FF_TRY(fld_dof(r, 1, &d));
    FF_TRY(ff_inp_fld_double(r, 2, "the magnitude", &value));
    for (int k = 0; k < n; k++) FF_TRY(ff_inp_dofs_set(&r->cur_load, nodes[k], d - 1, value, r->ctx));
  }
  if (!any && !op_new) FF_INP_FAIL(r, r->kw.line, "*CLOAD: expected data lines 'node or node set, dof, magnitude'");
cleanup:
  return err;
}

int ff_inp_card_step(ff_inp_reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *nl, *name;
  char buf[32];
  if (r->in_step) FF_INP_FAIL(r, r->kw.line, "*STEP inside the step of line %d; expected *END STEP first", r->step_line);
  ff_inp_param *p = ff_inp_kw_find(r, "NLGEOM");
  int nlgeom = 0;
  if (p) {
    nl = p->value;
    if (!nl || ff_strcasecmp(nl, "YES") == 0)
      nlgeom = 1;
    else if (ff_strcasecmp(nl, "NO") != 0)
      FF_INP_FAIL(r, r->kw.line, "*STEP: expected NLGEOM, NLGEOM=YES or NLGEOM=NO, got NLGEOM=%s", nl);
  }
  int inc = 100;
  FF_TRY(ff_inp_kw_int(r, "INC", &inc, 1));
  FF_TRY(ff_inp_kw_value(r, "NAME", 0, &name));
  FF_TRY(ff_inp_grow(&m->step, &r->cap_step, m->nstep + 1, sizeof(ff_step), r->ctx));
  ff_step *st = &m->step[m->nstep++];
  memset(st, 0, sizeof(*st));
  if (!name) {
    snprintf(buf, sizeof(buf), "Step-%d", m->nstep);
    name = buf;
  }
  FF_TRY(ff_strdup(name, &st->name, r->ctx));
  st->nlgeom = nlgeom;
  st->max_inc = inc;
  st->max_iter = 25;
  st->dt0 = st->period = st->dtmax = 1.0;
  st->dtmin = 1e-5;
  r->in_step = 1;
  r->step_line = r->kw.line;
  r->have_static = 0;
  r->cap_req = 0;
  if (r->nsteps_seen == 0) FF_TRY(ff_inp_dofs_copy(&r->cur_bc, &r->model_bc, r->ctx));
  r->nsteps_seen++;
  FF_TRY(ff_inp_no_data(r));
cleanup:
  return err;
}

int ff_inp_card_static(ff_inp_reader *r) {
  int err = FF_OK;
  int got;
  ff_step *st = cur_step(r);
  if (r->have_static) FF_INP_FAIL(r, r->kw.line, "*STATIC given twice in the step of line %d", r->step_line);
  r->have_static = 1;
  FF_TRY(ff_inp_kw_flag(r, "DIRECT", &st->direct));
  FF_TRY(ff_inp_record(r, 0, &got));
  double v[4] = {1.0, 1.0, 0.0, 0.0};
  int set[4] = {0, 0, 0, 0};
  static const char *const what[] = {"the initial increment", "the step period", "the minimum increment", "the maximum increment"};
  if (got) {
    if (r->nfld > 4) FF_INP_FAIL(r, r->fld[0].line, "*STATIC: expected 'initial increment, period, minimum, maximum', got %d fields", r->nfld);
    for (int k = 0; k < r->nfld; k++) {
      if (r->fld[k].s[0] == '\0') continue;
      FF_TRY(ff_inp_fld_double(r, k, what[k], &v[k]));
      if (!(v[k] > 0.0)) FF_INP_FAIL(r, r->fld[k].line, "*STATIC: expected a positive value for %s, got %.17g", what[k], v[k]);
      set[k] = 1;
    }
  }
  int line = got ? r->fld[0].line : r->kw.line;
  st->dt0 = v[0];
  st->period = v[1];
  st->dtmin = set[2] ? v[2] : 1e-5 * st->period;
  st->dtmax = set[3] ? v[3] : st->period;
  if (st->dt0 > st->period) FF_INP_FAIL(r, line, "*STATIC: expected initial increment <= period, got %.17g > %.17g", st->dt0, st->period);
  if (st->dtmin > st->dtmax) FF_INP_FAIL(r, line, "*STATIC: expected minimum increment <= maximum increment, got %.17g > %.17g", st->dtmin, st->dtmax);
  if (got) {
    FF_TRY(ff_inp_record(r, 0, &got));
    if (got) FF_INP_FAIL(r, r->fld[0].line, "*STATIC: expected one data line");
  }
cleanup:
  return err;
}

static int card_print(ff_inp_reader *r, int elements) {
  int err = FF_OK;
  const char *setname;
  int got;
  ff_step *st = cur_step(r);
  ff_output_request q = {elements, -1, 0, 1};
  FF_TRY(ff_inp_kw_value(r, elements ? "ELSET" : "NSET", 0, &setname));
  if (setname) {
    q.set = elements ? ff_model_find_elset(r->m, setname) : ff_model_find_nset(r->m, setname);
    if (q.set < 0) FF_INP_FAIL(r, r->kw.line, "*%s: %s set '%s' is not defined", r->kw.name, elements ? "element" : "node", setname);
  }
  FF_TRY(ff_inp_kw_int(r, "FREQUENCY", &q.frequency, 0));
  for (;;) {
    FF_TRY(ff_inp_record(r, 0, &got));
    if (!got) break;
    for (int k = 0; k < r->nfld; k++) {
      const ff_inp_field *f = &r->fld[k];
      unsigned bit = 0;
      if (f->s[0] == '\0') continue;
      if (!elements) {
        if (ff_strcasecmp(f->s, "U") == 0) bit = FF_OUT_U;
        if (ff_strcasecmp(f->s, "RF") == 0) bit = FF_OUT_RF;
        if (!bit) FF_INP_FAIL(r, f->line, "*NODE PRINT: unknown variable '%s'; expected U or RF", f->s);
      } else {
        if (ff_strcasecmp(f->s, "S") == 0) bit = FF_OUT_S;
        if (ff_strcasecmp(f->s, "E") == 0) bit = FF_OUT_E;
        if (ff_strcasecmp(f->s, "SF") == 0) bit = FF_OUT_AXIAL;
        if (!bit) FF_INP_FAIL(r, f->line, "*%s: unknown variable '%s'; expected S, E or SF (rod axial force)", r->kw.name, f->s);
      }
      q.fields |= bit;
    }
  }
  if (!q.fields) FF_INP_FAIL(r, r->kw.line, "*%s: expected a data line with the variables (%s)", r->kw.name, elements ? "S, E, SF" : "U, RF");
  FF_TRY(ff_inp_grow(&st->req, &r->cap_req, st->nreq + 1, sizeof(*st->req), r->ctx));
  st->req[st->nreq++] = q;
cleanup:
  return err;
}

/* *FOOTFE STEP CONTROLS, ITERATIONS=n: Newton iterations per increment (default 25). */
int ff_inp_card_step_controls(ff_inp_reader *r) {
  int err = FF_OK;
  int n = -1;
  FF_TRY(ff_inp_kw_int(r, "ITERATIONS", &n, 1));
  if (n < 0) FF_INP_FAIL(r, r->kw.line, "*FOOTFE STEP CONTROLS: expected parameter ITERATIONS=");
  cur_step(r)->max_iter = n;
cleanup:
  return err;
}

/* ccx's .frd requests: footfe writes its own VTU, so the data lines are skipped, with a note. */
int ff_inp_card_skip(ff_inp_reader *r) {
  int err = FF_OK;
  int got, n = 0, line = r->kw.line;
  for (int i = 0; i < r->kw.np; i++) r->kw.p[i].used = 1;
  for (;;) {
    FF_TRY(ff_inp_record(r, 0, &got));
    if (!got) break;
    n++;
  }
  ff_log(r->ctx, FF_LOG_INFO, "%s:%d: *%s skipped with its %d data line(s): footfe writes its own VTU output", r->path, line,
         r->kw.name, n);
cleanup:
  return err;
}

static int copy_dofs(const ff_inp_dofs *l, ff_dof_value **out, int *n, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CALLOC(ctx, *out, l->n);
  if (l->n) memcpy(*out, l->v, (size_t)l->n * sizeof(**out));
  *n = l->n;
cleanup:
  return err;
}

int ff_inp_card_end_step(ff_inp_reader *r) {
  int err = FF_OK;
  if (!r->in_step) FF_INP_FAIL(r, r->kw.line, "*END STEP without a *STEP");
  if (!r->have_static) FF_INP_FAIL(r, r->kw.line, "*END STEP: the step of line %d has no procedure; expected *STATIC", r->step_line);
  ff_step *st = cur_step(r);
  FF_TRY(copy_dofs(&r->cur_bc, &st->bc, &st->nbc, r->ctx));
  FF_TRY(copy_dofs(&r->cur_load, &st->load, &st->nload, r->ctx));
  r->in_step = 0;
  FF_TRY(ff_inp_no_data(r));
cleanup:
  return err;
}


int ff_inp_card_node_print(ff_inp_reader *r) { return card_print(r, 0); }
int ff_inp_card_el_print(ff_inp_reader *r) { return card_print(r, 1); }
