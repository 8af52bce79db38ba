/// @file iso_element.hpp
/// The per-element mathematics of the isoparametric solids (quadrilaterals and bricks), private
/// to src/elements: internal force and strain energy of one element from its displacements,
/// written once for any scalar type so that the static solver's tangent is the exact
/// derivative of the same force (forward-mode dual numbers, laws/dual.hpp), never a second
/// hand-written copy that could drift from it. docs/theory/elements.md has the equations.
///
/// Conventions: `G[(q*NPE + a)*DIM + j]` = dN_a/dX_j at integration point q in the reference
/// configuration, `w[q]` = det J x Gauss weight (x thickness in 2-D), `bm[a*DIM + j]` the
/// element-mean gradient (1/V) integral dN_a/dX_j dV, `u[a*DIM + i]`, `f[a*DIM + i]`. Voigt
/// order and engineering shears as SolidStiffness (2-D: 11 22 12; 3-D: 11 22 33 12 13 23).
#pragma once
#include <algorithm>
#include <cmath>
#include <utility>

#include "cleave/laws/dual.hpp"

namespace cleave::elements::iso {

using laws::Dual;
using laws::pow0;
using laws::val;

/// S = C E with E a symmetric tensor (DIM x DIM block of 3x3), Voigt stiffness C (row stride
/// 3 in 2-D, 6 in 3-D).
template <class T, int DIM> inline void stress(const double* C, const T (&E)[3][3], T (&S)[3][3]) {
  if constexpr (DIM == 2) {
    const T ev[3] = {E[0][0], E[1][1], 2.0 * E[0][1]};
    T s[3];
    for (int i = 0; i < 3; ++i)
      s[i] = C[i * 3] * ev[0] + C[i * 3 + 1] * ev[1] + C[i * 3 + 2] * ev[2];
    S[0][0] = s[0], S[1][1] = s[1], S[0][1] = S[1][0] = s[2];
  } else {
    const T ev[6] = {E[0][0], E[1][1], E[2][2], 2.0 * E[0][1], 2.0 * E[0][2], 2.0 * E[1][2]};
    T s[6];
    for (int i = 0; i < 6; ++i) {
      T acc = 0.0;
      for (int j = 0; j < 6; ++j)
        acc += C[i * 6 + j] * ev[j];
      s[i] = acc;
    }
    S[0][0] = s[0], S[1][1] = s[1], S[2][2] = s[2];
    S[0][1] = S[1][0] = s[3], S[0][2] = S[2][0] = s[4], S[1][2] = S[2][1] = s[5];
  }
}

template <class T, int DIM> inline T det(const T (&F)[3][3]) {
  if constexpr (DIM == 2) return F[0][0] * F[1][1] - F[0][1] * F[1][0];
  return F[0][0] * (F[1][1] * F[2][2] - F[1][2] * F[2][1]) -
         F[0][1] * (F[1][0] * F[2][2] - F[1][2] * F[2][0]) +
         F[0][2] * (F[1][0] * F[2][1] - F[1][1] * F[2][0]);
}

/// F^-T (DIM x DIM) of F with determinant J.
template <class T, int DIM> inline void inverse_transpose(const T (&F)[3][3], T J, T (&R)[3][3]) {
  if constexpr (DIM == 2) {
    R[0][0] = F[1][1] / J, R[0][1] = -F[1][0] / J;
    R[1][0] = -F[0][1] / J, R[1][1] = F[0][0] / J;
  } else {
    R[0][0] = (F[1][1] * F[2][2] - F[1][2] * F[2][1]) / J;
    R[0][1] = (F[1][2] * F[2][0] - F[1][0] * F[2][2]) / J;
    R[0][2] = (F[1][0] * F[2][1] - F[1][1] * F[2][0]) / J;
    R[1][0] = (F[0][2] * F[2][1] - F[0][1] * F[2][2]) / J;
    R[1][1] = (F[0][0] * F[2][2] - F[0][2] * F[2][0]) / J;
    R[1][2] = (F[0][1] * F[2][0] - F[0][0] * F[2][1]) / J;
    R[2][0] = (F[0][1] * F[1][2] - F[0][2] * F[1][1]) / J;
    R[2][1] = (F[0][2] * F[1][0] - F[0][0] * F[1][2]) / J;
    R[2][2] = (F[0][0] * F[1][1] - F[0][1] * F[1][0]) / J;
  }
}

/// H_ij += sum_a u_(a,i) g_(a,j) over N vectors (the NPE nodes' gradients, or the DIM
/// incompatible modes with their internal dofs).
template <class T, int DIM, int N>
inline void add_gradient(const T* u, const double* g, T (&H)[3][3]) {
  for (int a = 0; a < N; ++a)
    for (int i = 0; i < DIM; ++i)
      for (int j = 0; j < DIM; ++j)
        H[i][j] += u[a * DIM + i] * g[a * DIM + j];
}

/// f_(a,i) += w sum_j P_ij g_(a,j) over N vectors.
template <class T, int DIM, int N>
inline void add_force(const T (&P)[3][3], const double* g, double w, T* f) {
  for (int a = 0; a < N; ++a)
    for (int i = 0; i < DIM; ++i) {
      T acc = 0.0;
      for (int j = 0; j < DIM; ++j)
        acc += P[i][j] * g[a * DIM + j];
      f[a * DIM + i] += w * acc;
    }
}

/// The response at one point to the displacement gradient H: E = sym H (small strain) or
/// (F^T F - I)/2 with F = I + H (NLGEOM), S = C E, and P = S or F S into `P`; returns S : E.
/// `*inverted` is set when det F <= 0 (NLGEOM).
template <class T, int DIM>
T point_response(const T (&H)[3][3], const double* C, bool nlgeom, T (&P)[3][3], bool* inverted) {
  T E[3][3] = {}, S[3][3] = {};
  for (int i = 0; i < DIM; ++i)
    for (int j = 0; j < DIM; ++j) {
      E[i][j] = 0.5 * (H[i][j] + H[j][i]);
      if (nlgeom)
        for (int k = 0; k < DIM; ++k)
          E[i][j] += 0.5 * H[k][i] * H[k][j];
    }
  if (nlgeom) {
    T F[3][3] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        F[i][j] = (i == j ? 1.0 : 0.0) + (i < DIM && j < DIM ? H[i][j] : T(0.0));
    if (!(val(det<T, DIM>(F)) > 0.0)) *inverted = true;
  }
  stress<T, DIM>(C, E, S);
  T se = 0.0;
  for (int i = 0; i < DIM; ++i)
    for (int j = 0; j < DIM; ++j) {
      se += S[i][j] * E[i][j];
      P[i][j] = S[i][j];
      if (nlgeom)
        for (int k = 0; k < DIM; ++k)
          P[i][j] += H[i][k] * S[k][j];
    }
  return se;
}

/// Full integration with the volume change averaged over the element (selectively reduced
/// integration, B-bar; under NLGEOM F-bar: F = (Jbar/J)^(1/DIM) F at every point, Jbar the
/// element's volume ratio). In 2-D the in-plane dilatation is averaged, as Abaqus does.
/// `average` false: plain Gauss integration (C3D6). Adds the internal force to `f`, returns
/// the strain energy; `*inverted` is set when det F <= 0 at a point.
template <class T, int DIM, int NPE, int NQ>
T full_force(const double* G, const double* w, const double* bm, double V0, bool average,
             const T* u, const double* C, bool nlgeom, T* f, bool* inverted) {
  T energy = 0.0;
  if (!average) {
    for (int q = 0; q < NQ; ++q) {
      const double* g = G + q * NPE * DIM;
      T H[3][3] = {}, P[3][3] = {};
      add_gradient<T, DIM, NPE>(u, g, H);
      energy += 0.5 * w[q] * point_response<T, DIM>(H, C, nlgeom, P, inverted);
      add_force<T, DIM, NPE>(P, g, w[q], f);
    }
    return energy;
  }
  if (!nlgeom) {
    T thb = 0.0; // mean dilatation
    for (int a = 0; a < NPE; ++a)
      for (int i = 0; i < DIM; ++i)
        thb += bm[a * DIM + i] * u[a * DIM + i];
    for (int q = 0; q < NQ; ++q) {
      const double* g = G + q * NPE * DIM;
      T H[3][3] = {};
      for (int a = 0; a < NPE; ++a)
        for (int i = 0; i < DIM; ++i)
          for (int j = 0; j < DIM; ++j)
            H[i][j] += u[a * DIM + i] * g[a * DIM + j];
      T th = 0.0;
      for (int i = 0; i < DIM; ++i)
        th += H[i][i];
      T E[3][3] = {};
      for (int i = 0; i < DIM; ++i)
        for (int j = 0; j < DIM; ++j)
          E[i][j] = 0.5 * (H[i][j] + H[j][i]);
      const T corr = (1.0 / DIM) * (thb - th);
      for (int i = 0; i < DIM; ++i)
        E[i][i] += corr;
      T S[3][3] = {};
      stress<T, DIM>(C, E, S);
      T trs = 0.0, se = 0.0;
      for (int i = 0; i < DIM; ++i) {
        trs += S[i][i];
        for (int j = 0; j < DIM; ++j)
          se += S[i][j] * E[i][j];
      }
      energy += 0.5 * w[q] * se;
      const T p = (1.0 / DIM) * trs;
      for (int a = 0; a < NPE; ++a)
        for (int i = 0; i < DIM; ++i) {
          T acc = 0.0;
          for (int j = 0; j < DIM; ++j)
            acc += S[i][j] * g[a * DIM + j];
          f[a * DIM + i] += w[q] * (acc + p * (bm[a * DIM + i] - g[a * DIM + i]));
        }
    }
    return energy;
  }
  T F[NQ][3][3], J[NQ];
  T Jbar = 0.0;
  for (int q = 0; q < NQ; ++q) {
    const double* g = G + q * NPE * DIM;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        F[q][i][j] = i == j ? 1.0 : 0.0;
    for (int a = 0; a < NPE; ++a)
      for (int i = 0; i < DIM; ++i)
        for (int j = 0; j < DIM; ++j)
          F[q][i][j] += u[a * DIM + i] * g[a * DIM + j];
    J[q] = det<T, DIM>(F[q]);
    if (!(val(J[q]) > 0.0)) {
      *inverted = true;
      return energy;
    }
    Jbar += w[q] * J[q];
  }
  Jbar = Jbar * (1.0 / V0);
  T sum_s = 0.0;
  T kv[NPE * DIM] = {};
  for (int q = 0; q < NQ; ++q) {
    const double* g = G + q * NPE * DIM;
    const T alpha = pow0(Jbar / J[q], 1.0 / DIM);
    T Fb[3][3] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        Fb[i][j] = i < DIM && j < DIM ? alpha * F[q][i][j] : F[q][i][j];
    T E[3][3] = {};
    for (int i = 0; i < DIM; ++i)
      for (int j = 0; j < DIM; ++j) {
        T acc = i == j ? -1.0 : 0.0;
        for (int k = 0; k < DIM; ++k)
          acc += Fb[k][i] * Fb[k][j];
        E[i][j] = 0.5 * acc;
      }
    T S[3][3] = {};
    stress<T, DIM>(C, E, S);
    T P[3][3] = {}, se = 0.0, pf = 0.0; // P = Fb S; pf = P : F
    for (int i = 0; i < DIM; ++i)
      for (int j = 0; j < DIM; ++j) {
        for (int k = 0; k < DIM; ++k)
          P[i][j] += Fb[i][k] * S[k][j];
        se += S[i][j] * E[i][j];
      }
    for (int i = 0; i < DIM; ++i)
      for (int j = 0; j < DIM; ++j)
        pf += P[i][j] * F[q][i][j];
    energy += 0.5 * w[q] * se;
    const T s = (1.0 / DIM) * alpha * pf;
    sum_s += w[q] * s;
    T R[3][3] = {};
    inverse_transpose<T, DIM>(F[q], J[q], R);
    for (int a = 0; a < NPE; ++a)
      for (int i = 0; i < DIM; ++i) {
        T pg = 0.0, rg = 0.0;
        for (int j = 0; j < DIM; ++j) {
          pg += P[i][j] * g[a * DIM + j];
          rg += R[i][j] * g[a * DIM + j];
        }
        f[a * DIM + i] += w[q] * (alpha * pg - s * rg);
        kv[a * DIM + i] += w[q] * J[q] * rg;
      }
  }
  const T c = sum_s / (Jbar * V0);
  for (int k = 0; k < NPE * DIM; ++k)
    f[k] += c * kv[k];
  return energy;
}

/// One point with the element-mean gradient (Flanagan-Belytschko uniform strain) and
/// stiffness hourglass control: q_(m,i) = sum_a u_(a,i) gamma_(m,a) for each of the NH modes,
/// f += khg q gamma, hourglass energy khg q^2 / 2 (added to `*hourglass`). With `hgm` (the
/// enhanced form, NH*DIM x NH*DIM, row (m*DIM + i)) the hourglass forces are f_(a,j) +=
/// sum_m gamma_(m,a) (hgm q)_(m,j), energy q.hgm q / 2, and khg is not used. Adds the internal
/// force to `f`, returns the strain energy.
template <class T, int DIM, int NPE, int NH>
T reduced_force(const double* bm, double V0, const double* gam, double khg, const double* hgm,
                const T* u, const double* C, bool nlgeom, T* f, T* hourglass, bool* inverted) {
  T H[3][3] = {}, P[3][3] = {};
  add_gradient<T, DIM, NPE>(u, bm, H);
  const T se = point_response<T, DIM>(H, C, nlgeom, P, inverted);
  add_force<T, DIM, NPE>(P, bm, V0, f);
  if (hgm) {
    constexpr int NQH = NH * DIM;
    T q[NQH];
    for (int m = 0; m < NH; ++m)
      for (int i = 0; i < DIM; ++i) {
        T acc = 0.0;
        for (int a = 0; a < NPE; ++a)
          acc += u[a * DIM + i] * gam[m * NPE + a];
        q[m * DIM + i] = acc;
      }
    for (int r = 0; r < NQH; ++r) {
      T mq = 0.0;
      for (int c = 0; c < NQH; ++c)
        mq += hgm[r * NQH + c] * q[c];
      *hourglass += 0.5 * q[r] * mq;
      const int m = r / DIM, j = r % DIM;
      for (int a = 0; a < NPE; ++a)
        f[a * DIM + j] += gam[m * NPE + a] * mq;
    }
    return 0.5 * V0 * se;
  }
  for (int m = 0; m < NH; ++m)
    for (int i = 0; i < DIM; ++i) {
      T q = 0.0;
      for (int a = 0; a < NPE; ++a)
        q += u[a * DIM + i] * gam[m * NPE + a];
      for (int a = 0; a < NPE; ++a)
        f[a * DIM + i] += khg * q * gam[m * NPE + a];
      *hourglass += 0.5 * khg * q * q;
    }
  return 0.5 * V0 * se;
}

/// Incompatible modes (Wilson-Taylor, in Simo and Rifai's enhanced-strain form): the
/// displacement gradient at each point is enhanced by sum_k alpha_k (x) gt_k, with alpha_k a
/// DIM-vector of internal dofs per parametric direction k (NA = DIM*DIM in all) and
/// gt_k = (j0/j) J0^-T d(1 - xi_k^2)/dxi the Taylor-corrected mode gradient
/// (`Gt[(q*DIM + k)*DIM + j]`), whose integral over the element vanishes (the patch test).
/// Plain Gauss integration, no averaged dilatation. Small strain: E = sym H; NLGEOM: F = I + H,
/// E = (F^T F - I)/2, S = C E, P = F S (Simo and Armero's enhanced deformation gradient).
/// Adds the internal force to `f` (NPE*DIM) and the internal-dof residual to `fa` (NA);
/// returns the strain energy.
template <class T, int DIM, int NPE, int NQ>
T incompatible_force(const double* G, const double* w, const double* Gt, const T* u, const T* alpha,
                     const double* C, bool nlgeom, T* f, T* fa, bool* inverted) {
  T energy = 0.0;
  for (int q = 0; q < NQ; ++q) {
    const double* g = G + q * NPE * DIM;
    const double* gt = Gt + q * DIM * DIM;
    T H[3][3] = {}, P[3][3] = {};
    add_gradient<T, DIM, NPE>(u, g, H);
    add_gradient<T, DIM, DIM>(alpha, gt, H);
    energy += 0.5 * w[q] * point_response<T, DIM>(H, C, nlgeom, P, inverted);
    add_force<T, DIM, NPE>(P, g, w[q], f);
    add_force<T, DIM, DIM>(P, gt, w[q], fa);
  }
  return energy;
}

/// Solves the NxN system A x = b in place (Gaussian elimination with partial pivoting; A
/// row-major, overwritten). Returns false for a singular A.
template <int N> inline bool solve_small(double* A, double* b) {
  for (int c = 0; c < N; ++c) {
    int p = c;
    for (int r = c + 1; r < N; ++r)
      if (std::abs(A[r * N + c]) > std::abs(A[p * N + c])) p = r;
    if (!(std::abs(A[p * N + c]) > 0.0)) return false;
    if (p != c) {
      for (int k = 0; k < N; ++k)
        std::swap(A[c * N + k], A[p * N + k]);
      std::swap(b[c], b[p]);
    }
    for (int r = c + 1; r < N; ++r) {
      const double m = A[r * N + c] / A[c * N + c];
      for (int k = c; k < N; ++k)
        A[r * N + k] -= m * A[c * N + k];
      b[r] -= m * b[c];
    }
  }
  for (int c = N - 1; c >= 0; --c) {
    double acc = b[c];
    for (int k = c + 1; k < N; ++k)
      acc -= A[c * N + k] * b[k];
    b[c] = acc / A[c * N + c];
  }
  return true;
}

/// Small strain: the inverse of the internal-dof stiffness Kaa = d fa / d alpha, which
/// depends on neither u nor alpha, row-major (NA x NA) into `kinv`. Returns false for a
/// singular Kaa (kinv is then left as it was).
template <int DIM, int NPE, int NQ>
bool internal_inverse(const double* G, const double* w, const double* Gt, const double* C,
                      double* kinv) {
  constexpr int NA = DIM * DIM, ND = NPE * DIM;
  using D = Dual<NA>;
  D ud[ND], ad[NA], f[ND], fa[NA];
  for (int k = 0; k < NA; ++k)
    ad[k].d[k] = 1.0;
  bool inverted = false;
  (void)incompatible_force<D, DIM, NPE, NQ>(G, w, Gt, ud, ad, C, false, f, fa, &inverted);
  double X[NA * NA];
  for (int c = 0; c < NA; ++c) {
    double A[NA * NA], b[NA] = {};
    b[c] = 1.0;
    for (int i = 0; i < NA; ++i)
      for (int j = 0; j < NA; ++j)
        A[i * NA + j] = fa[i].d[j];
    if (!solve_small<NA>(A, b)) return false;
    for (int i = 0; i < NA; ++i)
      X[i * NA + c] = b[i];
  }
  std::copy_n(X, NA * NA, kinv);
  return true;
}

/// Static condensation of the internal dofs: K = Kuu - Kua Kaa^-1 Kau (ND x ND, row-major) from
/// one dual-number evaluation of the forces f (ND) and internal residuals fa (NA), seeded
/// with the ND displacement derivatives first and the NA internal ones after them. Returns
/// false when Kaa is singular (its columns are then taken as Kuu's).
template <int ND, int NA, class D> bool condensed_stiffness(const D* f, const D* fa, double* K) {
  bool ok = true;
  for (int c = 0; c < ND; ++c) {
    double A[NA * NA], b[NA];
    for (int i = 0; i < NA; ++i) {
      b[i] = fa[i].d[c];
      for (int j = 0; j < NA; ++j)
        A[i * NA + j] = fa[i].d[ND + j];
    }
    if (!solve_small<NA>(A, b)) {
      ok = false;
      for (auto& x : b)
        x = 0.0;
    }
    for (int r = 0; r < ND; ++r) {
      double acc = f[r].d[c];
      for (int i = 0; i < NA; ++i)
        acc -= f[r].d[ND + i] * b[i];
      K[r * ND + c] = acc;
    }
  }
  return ok;
}

/// The internal dofs that make the internal-dof residual vanish at displacements u, from the
/// value in `alpha`, which is overwritten. Small strain with `kinv` (internal_inverse; NaN in
/// kinv[0] marks a singular Kaa): the residual is linear in alpha, so alpha -= Kaa^-1
/// fa(u, alpha), one force evaluation in doubles. Otherwise Newton with a dual-number Kaa (one
/// step is exact at small strain).
/// Returns false when the local Newton does not converge (or *inverted is set).
template <int DIM, int NPE, int NQ>
bool solve_internal(const double* G, const double* w, const double* Gt, const double* u,
                    const double* C, bool nlgeom, double* alpha, bool* inverted,
                    const double* kinv = nullptr) {
  constexpr int NA = DIM * DIM, ND = NPE * DIM;
  if (!nlgeom && kinv && !std::isnan(kinv[0])) {
    double f0[ND] = {}, fa0[NA] = {}, da[NA];
    (void)incompatible_force<double, DIM, NPE, NQ>(G, w, Gt, u, alpha, C, false, f0, fa0, inverted);
    for (int i = 0; i < NA; ++i) {
      double acc = 0.0;
      for (int j = 0; j < NA; ++j)
        acc += kinv[i * NA + j] * fa0[j];
      da[i] = acc;
    }
    for (int i = 0; i < NA; ++i)
      alpha[i] -= da[i];
    return !*inverted;
  }
  using D = Dual<NA>;
  D ud[ND], ad[NA], f[ND], fa[NA];
  double umax = 0.0; // the scale of the internal dofs: they are displacements
  for (int k = 0; k < ND; ++k) {
    ud[k] = D(u[k]);
    umax = std::max(umax, std::abs(u[k]));
  }
  for (int it = 0; it < 25; ++it) {
    for (int k = 0; k < NA; ++k) {
      ad[k] = D(alpha[k]);
      ad[k].d[k] = 1.0;
      fa[k] = D(0.0);
    }
    for (auto& x : f)
      x = D(0.0);
    (void)incompatible_force<D, DIM, NPE, NQ>(G, w, Gt, ud, ad, C, nlgeom, f, fa, inverted);
    if (*inverted) return false;
    double K[NA * NA], r[NA];
    for (int i = 0; i < NA; ++i) {
      r[i] = -fa[i].v;
      for (int j = 0; j < NA; ++j)
        K[i * NA + j] = fa[i].d[j];
    }
    if (!solve_small<NA>(K, r)) return false;
    double dn = 0.0, an = 0.0;
    for (int k = 0; k < NA; ++k) {
      alpha[k] += r[k];
      dn = std::max(dn, std::abs(r[k]));
      an = std::max(an, std::abs(alpha[k]));
    }
    if (!nlgeom) return true; // linear in alpha: one step is the solution
    if (dn <= 1e-13 * (an + umax) || dn == 0.0) return true;
  }
  return false;
}

/// The enhanced hourglass stiffness of a reduced element (HOURGLASS=ENHANCED): the matrix M
/// (NH*DIM x NH*DIM) with G^T M G = K_I - K_1, where K_I is the small-strain stiffness of the
/// same element with incompatible modes (full Gauss points G, w, mode gradients Gt, the
/// modes condensed), K_1 the one-point uniform-strain stiffness (bm, V0) and G u the
/// hourglass amplitudes q_(m,i) = sum_a u_(a,i) gamma_(m,a). K_I - K_1 vanishes on linear
/// fields (both elements pass the patch test and the modes integrate to zero), so it lives on
/// the hourglass modes and M = P (K_I - K_1) P^T with P = (G G^T)^-1 G reproduces it exactly:
/// the reduced element then bends as the incompatible-mode one. Returns false when G G^T or
/// the modes' block is singular (a degenerate element).
template <int DIM, int NPE, int NQ, int NH>
bool enhanced_hourglass(const double* G, const double* w, const double* Gt, const double* bm,
                        double V0, const double* gam, const double* C, double* M) {
  constexpr int ND = NPE * DIM, NA = DIM * DIM, N = ND + NA, NQH = NH * DIM;
  using D = Dual<N>;
  D uu[ND], aa[NA], f[ND] = {}, fa[NA] = {};
  for (int k = 0; k < ND; ++k) {
    uu[k] = D(0.0);
    uu[k].d[k] = 1.0;
  }
  for (int k = 0; k < NA; ++k) {
    aa[k] = D(0.0);
    aa[k].d[ND + k] = 1.0;
  }
  bool inv = false;
  (void)incompatible_force<D, DIM, NPE, NQ>(G, w, Gt, uu, aa, C, false, f, fa, &inv);
  double K[ND * ND]; // K_I
  if (!condensed_stiffness<ND, NA>(f, fa, K)) return false;
  using D1 = Dual<ND>;
  D1 u1[ND], f1[ND] = {}, hg = 0.0;
  for (int k = 0; k < ND; ++k) {
    u1[k] = D1(0.0);
    u1[k].d[k] = 1.0;
  }
  (void)reduced_force<D1, DIM, NPE, NH>(bm, V0, gam, 0.0, nullptr, u1, C, false, f1, &hg, &inv);
  for (int r = 0; r < ND; ++r)
    for (int c = 0; c < ND; ++c)
      K[r * ND + c] -= f1[r].d[c];
  // P = (Gamma Gamma^T)^-1 Gamma, per direction
  double Ainv[NH][NPE];
  for (int a = 0; a < NPE; ++a) {
    double A[NH * NH], b[NH];
    for (int m = 0; m < NH; ++m) {
      b[m] = gam[m * NPE + a];
      for (int n = 0; n < NH; ++n) {
        double acc = 0.0;
        for (int k = 0; k < NPE; ++k)
          acc += gam[m * NPE + k] * gam[n * NPE + k];
        A[m * NH + n] = acc;
      }
    }
    if (!solve_small<NH>(A, b)) return false;
    for (int m = 0; m < NH; ++m)
      Ainv[m][a] = b[m];
  }
  // M = P K P^T, P[(m,i)][(a,j)] = Ainv[m][a] delta_ij
  for (int r = 0; r < NQH; ++r)
    for (int c = 0; c < NQH; ++c) {
      const int m = r / DIM, i = r % DIM, n = c / DIM, j = c % DIM;
      double acc = 0.0;
      for (int a = 0; a < NPE; ++a)
        for (int b = 0; b < NPE; ++b)
          acc += Ainv[m][a] * K[(a * DIM + i) * ND + b * DIM + j] * Ainv[n][b];
      M[r * NQH + c] = acc;
    }
  return true;
}

} // namespace cleave::elements::iso
