/* ff_stress_invariants: principal values and von Mises stress.
 * Tensors are built as S = Q diag(l) Q^T with known l and a random rotation Q (unit quaternion),
 * so the exact eigenvalues are known independently of any eigen-solver; the error allowed is
 * 1e-12 of the largest |l| for well separated, repeated (double, triple), nearly repeated
 * (1e-9 apart) and widely scaled spectra. Also: uniaxial (vm = |s|), pure shear (vm = sqrt(3) tau,
 * principal tau, 0, -tau), hydrostatic (vm = 0), the zero tensor, invariance of vm under rotation.
 * ctest-label: unit */
#include "footfe/tensor.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int failures = 0;

static void check(int ok, const char *what, int i, double got, double want) {
  if (!ok && failures++ < 10) fprintf(stderr, "test_core_stress_invariants: %s (case %d): got %.17g, expected %.17g\n", what, i, got, want);
}

/* A deterministic uniform [0,1) generator (xorshift64*) so failures reproduce. */
static unsigned long long rng = 0x9E3779B97F4A7C15ull;
static double urand(void) {
  rng ^= rng >> 12, rng ^= rng << 25, rng ^= rng >> 27;
  return (double)((rng * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

static void random_rotation(double Q[3][3]) {
  double q[4], n = 0;
  for (int k = 0; k < 4; k++) q[k] = 2 * urand() - 1, n += q[k] * q[k];
  n = sqrt(n);
  double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                    {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                    {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Q[i][j] = R[i][j];
}

/* s = Q diag(l) Q^T in Voigt order s11 s22 s33 s12 s23 s13. */
static void compose(const double l[3], double Q[3][3], double s[6]) {
  double S[3][3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      S[i][j] = 0;
      for (int k = 0; k < 3; k++) S[i][j] += Q[i][k] * l[k] * Q[j][k];
    }
  s[0] = S[0][0], s[1] = S[1][1], s[2] = S[2][2];
  s[3] = 0.5 * (S[0][1] + S[1][0]), s[4] = 0.5 * (S[1][2] + S[2][1]), s[5] = 0.5 * (S[0][2] + S[2][0]);
}

static void sort_desc(double l[3]) {
  for (int a = 0; a < 3; a++)
    for (int b = a + 1; b < 3; b++)
      if (l[b] > l[a]) {
        double t = l[a];
        l[a] = l[b], l[b] = t;
      }
}

static double vm_of(const double l[3]) {
  return sqrt(0.5 * ((l[0] - l[1]) * (l[0] - l[1]) + (l[1] - l[2]) * (l[1] - l[2]) + (l[2] - l[0]) * (l[2] - l[0])));
}

static void spectrum_case(int id, double l[3]) {
  double Q[3][3], s[6], vm, p[3];
  random_rotation(Q);
  compose(l, Q, s);
  ff_stress_invariants(s, &vm, p);
  sort_desc(l);
  double scale = fmax(fabs(l[0]), fmax(fabs(l[1]), fabs(l[2])));
  for (int k = 0; k < 3; k++) check(fabs(p[k] - l[k]) <= 1e-12 * scale, "principal value", id, p[k], l[k]);
  check(p[0] >= p[1] && p[1] >= p[2], "principal values not descending", id, p[1], p[0]);
  /* von Mises from the principal values; cancellation in forming s costs O(eps*scale). */
  double want = vm_of(l);
  check(fabs(vm - want) <= 1e-12 * scale, "von Mises", id, vm, want);
}

int main(void) {
  int id = 0;
  /* Random well-separated and arbitrary spectra over several magnitudes. */
  for (int i = 0; i < 2000; i++) {
    double mag = pow(10.0, 6 * urand() - 3);
    double l[3] = {mag * (2 * urand() - 1), mag * (2 * urand() - 1), mag * (2 * urand() - 1)};
    spectrum_case(id++, l);
  }
  /* Repeated and nearly repeated eigenvalues, in every position. */
  for (int i = 0; i < 500; i++) {
    double a = 2 * urand() - 1, b = 2 * urand() - 1;
    double l1[3] = {a, a, b}, l2[3] = {b, a, a}, l3[3] = {a, a, a}, l4[3] = {a, a + 1e-9, b};
    double l5[3] = {a, a * (1 + 1e-14), a * (1 - 1e-14)}, l6[3] = {1e3 * a, 1e-6 * b, 1e-6 * b};
    spectrum_case(id++, l1);
    spectrum_case(id++, l2);
    spectrum_case(id++, l3);
    spectrum_case(id++, l4);
    spectrum_case(id++, l5);
    spectrum_case(id++, l6);
  }

  double vm, p[3];
  /* Uniaxial: vm = |s|, principal (s, 0, 0) sorted. */
  const double axial[4] = {2.5, -3.75, 1e-7, -1e5};
  for (int i = 0; i < 4; i++)
    for (int dir = 0; dir < 3; dir++) {
      double s[6] = {0};
      s[dir] = axial[i];
      ff_stress_invariants(s, &vm, p);
      check(fabs(vm - fabs(axial[i])) <= 1e-15 * fabs(axial[i]), "uniaxial von Mises", i, vm, fabs(axial[i]));
      double want0 = axial[i] > 0 ? axial[i] : 0, want2 = axial[i] < 0 ? axial[i] : 0;
      check(p[0] == want0 && p[1] == 0 && p[2] == want2, "uniaxial principal", i, p[0], want0);
    }
  /* Pure shear tau on each plane: vm = sqrt(3) tau, principal (tau, 0, -tau). */
  for (int k = 3; k < 6; k++) {
    double tau = 1.7, s[6] = {0};
    s[k] = tau;
    ff_stress_invariants(s, &vm, p);
    check(fabs(vm - sqrt(3.0) * tau) <= 1e-15 * tau, "pure shear von Mises", k, vm, sqrt(3.0) * tau);
    check(fabs(p[0] - tau) <= 1e-15 * tau && fabs(p[1]) <= 1e-15 * tau && fabs(p[2] + tau) <= 1e-15 * tau,
          "pure shear principal", k, p[0], tau);
  }
  /* Hydrostatic and zero: vm = 0 exactly, triple root exactly. */
  {
    double s[6] = {-4.5, -4.5, -4.5, 0, 0, 0};
    ff_stress_invariants(s, &vm, p);
    check(vm == 0 && p[0] == -4.5 && p[2] == -4.5, "hydrostatic", 0, vm, 0);
    double z[6] = {0};
    ff_stress_invariants(z, &vm, p);
    check(vm == 0 && p[0] == 0 && p[1] == 0 && p[2] == 0, "zero tensor", 0, vm, 0);
  }
  /* A large hydrostatic part does not spoil vm (computed from differences). */
  {
    double s[6] = {1e6 + 1.0, 1e6, 1e6, 0, 0, 0};
    ff_stress_invariants(s, &vm, p);
    check(fabs(vm - 1.0) <= 1e-9, "vm with large mean stress", 0, vm, 1.0);
  }
  /* NULL outputs are allowed. */
  {
    double s[6] = {1, 2, 3, 0, 0, 0};
    ff_stress_invariants(s, NULL, p);
    check(p[0] == 3 && p[1] == 2 && p[2] == 1, "principal with vm NULL", 0, p[0], 3);
    ff_stress_invariants(s, &vm, NULL);
    check(fabs(vm - sqrt(3.0)) <= 1e-15 * 2, "vm with principal NULL", 0, vm, sqrt(3.0));
  }
  if (failures) {
    fprintf(stderr, "test_core_stress_invariants: %d failures\n", failures);
    return 1;
  }
  return 0;
}
