/* Total-Lagrangian hex8 with a mean-dilatation (Q1/P0) volumetric part (see footfe/element.h).
 *
 * With G_aA = dN_a/dX_A at a Gauss point of weight w = w_g det(dX/dxi), F = I + sum_a u_a (x) G_a,
 * V = sum w and v = sum w J, theta = v/V, the element potential for a split law is
 *   Pi = sum_g w W_iso(F_g) + V U(theta),
 * so with p = U'(theta), kappa = U''(theta) and g_ai = sum_g w J (F^-T)_iA G_aA (= int dN_a/dx_i dv):
 *   f_ai    = sum_g w P_iA G_aA + p g_ai
 *   K_aibk  = sum_g w G_aA A_iAkB G_bB
 *           + p sum_g w J (n_ai n_bk - n_ak n_bi),  n_ai = (F^-T)_iA G_aA  (spatial gradient)
 *           + (kappa / V) g_ai g_bk.
 * A law that is not split (or FF_HEX_FULL) is integrated pointwise with its total P and A. */
#include "footfe/element.h"
#include "footfe/tensor.h"

#include <math.h>
#include <string.h>

void ff_hex8_shape(const double xi[3], double N[8], double dN[24]) {
  static const double s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                 {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  for (int a = 0; a < 8; a++) {
    double p0 = 1 + s[a][0] * xi[0], p1 = 1 + s[a][1] * xi[1], p2 = 1 + s[a][2] * xi[2];
    N[a] = 0.125 * p0 * p1 * p2;
    dN[3 * a + 0] = 0.125 * s[a][0] * p1 * p2;
    dN[3 * a + 1] = 0.125 * p0 * s[a][1] * p2;
    dN[3 * a + 2] = 0.125 * p0 * p1 * s[a][2];
  }
}

static double det3(const double M[9]) {
  return M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
         M[2] * (M[3] * M[7] - M[4] * M[6]);
}

/* Inverse transpose and determinant of a 3x3 (row-major). */
static double inv_transpose3(const double M[9], double Mit[9]) {
  double d = det3(M);
  double id = 1.0 / d;
  Mit[0] = (M[4] * M[8] - M[5] * M[7]) * id;
  Mit[1] = (M[5] * M[6] - M[3] * M[8]) * id;
  Mit[2] = (M[3] * M[7] - M[4] * M[6]) * id;
  Mit[3] = (M[2] * M[7] - M[1] * M[8]) * id;
  Mit[4] = (M[0] * M[8] - M[2] * M[6]) * id;
  Mit[5] = (M[1] * M[6] - M[0] * M[7]) * id;
  Mit[6] = (M[1] * M[5] - M[2] * M[4]) * id;
  Mit[7] = (M[2] * M[3] - M[0] * M[5]) * id;
  Mit[8] = (M[0] * M[4] - M[1] * M[3]) * id;
  return d;
}

/* Shape-function gradients with respect to X at the 8 Gauss points, G[g][3a + A] = dN_a/dX_A at
 * point g, and the weights w[g] = det(dX/dxi) (the 2x2x2 rule's own weights are 1). Returns 0, or
 * -1 if the element's reference configuration X is inverted or degenerate at a Gauss point
 * (det <= 0). The reference-cube
 * derivatives are the same for every element: a table fixed at compile time (constant, so
 * threads share it without synchronisation), written with ff_hex8_shape's formula in its order
 * of operations so that its entries are the same doubles ff_hex8_shape computes. */
typedef struct {
  double dN[8][24];
} hex8_ref;

/* Corner signs of node a (ff_hex8_shape's table s[a]) and coordinate k of Gauss point g (bit k of
 * g: +1/sqrt(3) if set). */
#define HEX8_S0(a) ((((a) + 1) >> 1 & 1) ? 1.0 : -1.0)
#define HEX8_S1(a) (((a)&2) ? 1.0 : -1.0)
#define HEX8_S2(a) (((a)&4) ? 1.0 : -1.0)
#define HEX8_GAUSS 0.57735026918962576451 /* 1/sqrt(3): the 2-point Gauss abscissa */
#define HEX8_XI(g, k) (((g) >> (k)&1) ? HEX8_GAUSS : -HEX8_GAUSS)
#define HEX8_P(s, g, k) (1 + (s) * HEX8_XI(g, k))
#define HEX8_DN(g, a)                                                     \
  0.125 * HEX8_S0(a) * HEX8_P(HEX8_S1(a), g, 1) * HEX8_P(HEX8_S2(a), g, 2), \
  0.125 * HEX8_P(HEX8_S0(a), g, 0) * HEX8_S1(a) * HEX8_P(HEX8_S2(a), g, 2), \
  0.125 * HEX8_P(HEX8_S0(a), g, 0) * HEX8_P(HEX8_S1(a), g, 1) * HEX8_S2(a)
#define HEX8_POINT(g)                                                                                  \
  {HEX8_DN(g, 0), HEX8_DN(g, 1), HEX8_DN(g, 2), HEX8_DN(g, 3), HEX8_DN(g, 4), HEX8_DN(g, 5), HEX8_DN(g, 6), \
   HEX8_DN(g, 7)}

static const hex8_ref hex8_ref_table = {{HEX8_POINT(0), HEX8_POINT(1), HEX8_POINT(2), HEX8_POINT(3), HEX8_POINT(4),
                                         HEX8_POINT(5), HEX8_POINT(6), HEX8_POINT(7)}};

static int hex8_gradients(const double X[24], double G[8][24], double w[8]) {
  const hex8_ref *ref = &hex8_ref_table;
  for (int g = 0; g < 8; g++) {
    const double *dN = ref->dN[g];
    double J0[9] = {0}; /* J0[3A+j] = dX_A/dxi_j */
    for (int a = 0; a < 8; a++)
      for (int A = 0; A < 3; A++)
        for (int j = 0; j < 3; j++) J0[3 * A + j] += X[3 * a + A] * dN[3 * a + j];
    double Jit[9];
    double d = inv_transpose3(J0, Jit); /* Jit[3A+j] = (J0^-1)_{jA} */
    if (!(d > 0)) return -1;
    w[g] = d; /* Gauss weights are 1 for the 2x2x2 rule */
    for (int a = 0; a < 8; a++)
      for (int A = 0; A < 3; A++) {
        double s = 0;
        for (int j = 0; j < 3; j++) s += dN[3 * a + j] * Jit[3 * A + j];
        G[g][3 * a + A] = s;
      }
  }
  return 0;
}

/* Largest eigenvalue of a symmetric 3x3 given as s11 s22 s33 s12 s23 s13. */
static double max_eig_sym(const double e[6]) {
  double vm, pr[3];
  double s[6] = {e[0], e[1], e[2], e[3], e[4], e[5]};
  ff_stress_invariants(s, &vm, pr);
  return pr[0];
}

/* Accumulate K_aibk += w sum_AB G_aA M_iAkB G_bB for a 9x9 tensor M with major symmetry,
 * node blocks b >= a only (the lower blocks are mirrored once at the end, see mirror_blocks). */
static void add_gAg(double *K, const double *G, const double *M, double w) {
  for (int a = 0; a < 8; a++) {
    /* T[i][k][B] = sum_A G_aA M_iAkB */
    double T[27];
    for (int i = 0; i < 3; i++)
      for (int k = 0; k < 3; k++)
        for (int B = 0; B < 3; B++) {
          double s = 0;
          for (int A = 0; A < 3; A++) s += G[3 * a + A] * M[9 * (3 * i + A) + 3 * k + B];
          T[9 * i + 3 * k + B] = w * s;
        }
    for (int b = a; b < 8; b++) {
      const double *Gb = G + 3 * b;
      for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) {
          const double *t = T + 9 * i + 3 * k;
          K[24 * (3 * a + i) + 3 * b + k] += t[0] * Gb[0] + t[1] * Gb[1] + t[2] * Gb[2];
        }
    }
  }
}

/* Fill node blocks b < a from the symmetric counterparts: K[3b+k][3a+i] = K[3a+i][3b+k]. */
static void mirror_blocks(double *K) {
  for (int a = 0; a < 8; a++)
    for (int b = 0; b < a; b++)
      for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) K[24 * (3 * a + i) + 3 * b + k] = K[24 * (3 * b + k) + 3 * a + i];
}

static int hex8_eval(const double X[24], const double u[24], const ff_material *mat, int form, int nlgeom,
                     int want_K, int want_stress, ff_hex8_out *out);

/* A stiffness scale c multiplies the energy density, so the forces, the tangent, the energy and
 * the stress, and leaves the strain. */
int ff_hex8_eval(const double X[24], const double u[24], const ff_material *mat, int form, int nlgeom,
                 int want_K, int want_stress, ff_hex8_out *out) {
  int rc = hex8_eval(X, u, mat, form, nlgeom, want_K, want_stress, out);
  const double c = mat->solid_scale;
  if (rc != FF_OK || c == 0.0 || c == 1.0) return rc;
  for (int k = 0; k < 24; k++) out->f[k] *= c;
  if (want_K)
    for (int k = 0; k < 576; k++) out->K[k] *= c;
  out->energy *= c;
  if (want_stress)
    for (int k = 0; k < 6; k++) out->stress[k] *= c;
  return rc;
}

static int hex8_eval(const double X[24], const double u[24], const ff_material *mat, int form, int nlgeom,
                     int want_K, int want_stress, ff_hex8_out *out) {
  const ff_solid_ops *ops = mat->solid;
  double G[8][24], w[8];
  double F[72], P[72], A[648], Wd[8];
  if (hex8_gradients(X, G, w) != 0) return FF_ERR_NUMERIC;
  const int mixed = ops->split && form != FF_HEX_FULL;

  memset(out->f, 0, sizeof(out->f));
  if (want_K) memset(out->K, 0, sizeof(out->K));
  out->energy = 0;

  /* Displacement gradients H = grad_X u and F = I + H. */
  double H[72];
  for (int g = 0; g < 8; g++) {
    double *h = H + 9 * g;
    memset(h, 0, 9 * sizeof(double));
    for (int a = 0; a < 8; a++)
      for (int i = 0; i < 3; i++)
        for (int B = 0; B < 3; B++) h[3 * i + B] += u[3 * a + i] * G[g][3 * a + B];
    for (int k = 0; k < 9; k++) F[9 * g + k] = h[k] + ((k % 4) == 0 ? 1.0 : 0.0);
  }

  if (!nlgeom) {
    /* Linearisation at the reference state: tangent at F = I, f = K u. */
    double I9[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double P0[9], A0[81], A0tot[81];
    if (ops->stress(mat->solid_params, 1, I9, NULL, P0, A0) != FF_OK) return FF_ERR_NUMERIC;
    double U0, dU0, kappa0 = 0;
    if (ops->split) {
      double one = 1.0;
      ops->volumetric(mat->solid_params, 1, &one, &U0, &dU0, &kappa0);
    }
    memcpy(A0tot, A0, sizeof(A0));
    if (ops->split && !mixed) /* add the volumetric part kappa0 I (x) I pointwise */
      for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) A0tot[9 * (3 * i + i) + 3 * k + k] += kappa0;
    double V = 0, gref[24] = {0}, trH = 0;
    double Kl[576] = {0};
    for (int g = 0; g < 8; g++) {
      add_gAg(Kl, G[g], A0tot, w[g]);
      V += w[g];
      for (int k = 0; k < 24; k++) gref[k] += w[g] * G[g][k];
      trH += w[g] * (H[9 * g] + H[9 * g + 4] + H[9 * g + 8]);
    }
    if (mixed)
      for (int r = 0; r < 24; r++)
        for (int c = 3 * (r / 3); c < 24; c++) Kl[24 * r + c] += kappa0 / V * gref[r] * gref[c];
    mirror_blocks(Kl);
    for (int r = 0; r < 24; r++) {
      double s = 0;
      for (int c = 0; c < 24; c++) s += Kl[24 * r + c] * u[c];
      out->f[r] = s;
      out->energy += 0.5 * s * u[r];
    }
    if (want_K) memcpy(out->K, Kl, sizeof(Kl));
    if (want_stress) {
      double p = mixed ? kappa0 * trH / V : 0.0;
      double sig[9] = {0}, eps[6] = {0};
      for (int g = 0; g < 8; g++) {
        const double *h = H + 9 * g;
        for (int r = 0; r < 9; r++) {
          double s = 0;
          for (int c = 0; c < 9; c++) s += A0tot[9 * r + c] * h[c];
          sig[r] += w[g] * s;
        }
        eps[0] += w[g] * h[0];
        eps[1] += w[g] * h[4];
        eps[2] += w[g] * h[8];
        eps[3] += w[g] * 0.5 * (h[1] + h[3]);
        eps[4] += w[g] * 0.5 * (h[5] + h[7]);
        eps[5] += w[g] * 0.5 * (h[2] + h[6]);
      }
      out->stress[0] = sig[0] / V + p;
      out->stress[1] = sig[4] / V + p;
      out->stress[2] = sig[8] / V + p;
      out->stress[3] = 0.5 * (sig[1] + sig[3]) / V;
      out->stress[4] = 0.5 * (sig[5] + sig[7]) / V;
      out->stress[5] = 0.5 * (sig[2] + sig[6]) / V;
      for (int k = 0; k < 6; k++) eps[k] /= V;
      out->strain_max = max_eig_sym(eps);
    }
    return FF_OK;
  }

  /* Large deformation. */
  double Jg[8], Fit[72];
  for (int g = 0; g < 8; g++) {
    Jg[g] = inv_transpose3(F + 9 * g, Fit + 9 * g);
    if (!(Jg[g] > 0) || !isfinite(Jg[g])) return FF_ERR_NUMERIC;
  }
  if (ops->stress(mat->solid_params, 8, F, Wd, P, want_K ? A : NULL) != FF_OK) return FF_ERR_NUMERIC;

  double V = 0, v = 0;
  for (int g = 0; g < 8; g++) {
    V += w[g];
    v += w[g] * Jg[g];
    out->energy += w[g] * Wd[g];
  }

  /* Pointwise volumetric part for split laws integrated fully. */
  double pg[8] = {0}, kg[8] = {0};
  if (ops->split && !mixed) {
    double Ug[8];
    ops->volumetric(mat->solid_params, 8, Jg, Ug, pg, kg);
    for (int g = 0; g < 8; g++) out->energy += w[g] * Ug[g];
  }
  double p = 0, kappa = 0;
  if (mixed) {
    double theta = v / V, U;
    ops->volumetric(mat->solid_params, 1, &theta, &U, &p, &kappa);
    out->energy += V * U;
    for (int g = 0; g < 8; g++) pg[g] = p;
  }

  double gsp[24] = {0}; /* g_ai = sum_g w J n_ai */
  double nsp[8][24];    /* spatial gradients n_ai per Gauss point */
  for (int g = 0; g < 8; g++) {
    const double *fit = Fit + 9 * g;
    for (int a = 0; a < 8; a++)
      for (int i = 0; i < 3; i++) {
        double s = 0;
        for (int B = 0; B < 3; B++) s += fit[3 * i + B] * G[g][3 * a + B];
        nsp[g][3 * a + i] = s;
        gsp[3 * a + i] += w[g] * Jg[g] * s;
      }
  }

  for (int g = 0; g < 8; g++) {
    const double *Pg = P + 9 * g;
    double wj = w[g] * Jg[g];
    for (int a = 0; a < 8; a++)
      for (int i = 0; i < 3; i++) {
        double s = 0;
        for (int A2 = 0; A2 < 3; A2++) s += Pg[3 * i + A2] * G[g][3 * a + A2];
        out->f[3 * a + i] += w[g] * s + wj * pg[g] * nsp[g][3 * a + i];
      }
  }

  if (want_K) {
    for (int g = 0; g < 8; g++) {
      add_gAg(out->K, G[g], A + 81 * g, w[g]);
      /* Pressure part: p J (n_ai n_bk - n_ak n_bi), plus kappa J^2 n_ai n_bk when pointwise. */
      double wj = w[g] * Jg[g], pw = wj * pg[g];
      double kw = (ops->split && !mixed) ? w[g] * kg[g] * Jg[g] * Jg[g] : 0.0;
      const double *n = nsp[g];
      for (int a = 0; a < 8; a++)
        for (int i = 0; i < 3; i++) {
          double *Krow = out->K + 24 * (3 * a + i);
          double nai = n[3 * a + i];
          for (int b = a; b < 8; b++)
            for (int k = 0; k < 3; k++)
              Krow[3 * b + k] += pw * (nai * n[3 * b + k] - n[3 * a + k] * n[3 * b + i]) + kw * nai * n[3 * b + k];
        }
    }
    if (mixed) {
      double c = kappa / V;
      for (int r = 0; r < 24; r++)
        for (int q = 3 * (r / 3); q < 24; q++) out->K[24 * r + q] += c * gsp[r] * gsp[q];
    }
    mirror_blocks(out->K);
  }

  if (want_stress) {
    /* Cauchy stress sigma = J^-1 P F^T (+ p I for the mean-dilatation pressure), averaged over
     * the current volume; Green-Lagrange strain averaged over the reference volume. */
    double sig[6] = {0}, E[6] = {0};
    for (int g = 0; g < 8; g++) {
      const double *Pg = P + 9 * g, *Fg = F + 9 * g;
      double s[9];
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
          double t = 0;
          for (int A2 = 0; A2 < 3; A2++) t += Pg[3 * i + A2] * Fg[3 * j + A2];
          s[3 * i + j] = t; /* J sigma_iso (Kirchhoff) */
        }
      double wq = w[g]; /* J sigma dV-weighted = tau dV */
      sig[0] += wq * (s[0] + Jg[g] * pg[g]);
      sig[1] += wq * (s[4] + Jg[g] * pg[g]);
      sig[2] += wq * (s[8] + Jg[g] * pg[g]);
      sig[3] += wq * 0.5 * (s[1] + s[3]);
      sig[4] += wq * 0.5 * (s[5] + s[7]);
      sig[5] += wq * 0.5 * (s[2] + s[6]);
      double C[9];
      for (int A2 = 0; A2 < 3; A2++)
        for (int B = 0; B < 3; B++) {
          double t = 0;
          for (int k = 0; k < 3; k++) t += Fg[3 * k + A2] * Fg[3 * k + B];
          C[3 * A2 + B] = t;
        }
      E[0] += wq * 0.5 * (C[0] - 1);
      E[1] += wq * 0.5 * (C[4] - 1);
      E[2] += wq * 0.5 * (C[8] - 1);
      E[3] += wq * 0.5 * C[1];
      E[4] += wq * 0.5 * C[5];
      E[5] += wq * 0.5 * C[2];
    }
    for (int k = 0; k < 6; k++) {
      out->stress[k] = sig[k] / v;
      E[k] /= V;
    }
    out->strain_max = max_eig_sym(E);
  }
  return FF_OK;
}
