/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
   Inversion of the kernel-gradient correction matrix
     A^{gb} = sum_j V_j (x_j - x_i)^g d_b W_ij
   used by the CSPM and DSPH gradient estimates.  With a radial kernel A is
   symmetric positive semi-definite.  When it is singular or ill-conditioned
   (too few or collinear neighbours) a pseudo-inverse restricted to the
   well-resolved directions is returned and the call reports a fallback.
------------------------------------------------------------------------- */

#ifndef LMP_SPH_CORRECTION_H
#define LMP_SPH_CORRECTION_H

#include <cmath>

namespace LAMMPS_NS {
namespace SPHDSPH {

enum CorrectionStatus { CORRECTION_OK = 0, CORRECTION_PSEUDO = 1, CORRECTION_EMPTY = 2 };

namespace detail {

  // eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations
  inline void jacobi3(double a[3][3], double v[3][3])
  {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) v[i][j] = (i == j) ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 50; ++sweep) {
      const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
      const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
      if (off <= 1.0e-30 * diag || off == 0.0) return;
      for (int p = 0; p < 2; ++p) {
        for (int q = p + 1; q < 3; ++q) {
          if (a[p][q] == 0.0) continue;
          const double theta = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
          const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
          const double c = 1.0 / std::sqrt(t * t + 1.0);
          const double s = t * c;
          for (int k = 0; k < 3; ++k) {
            const double akp = a[k][p], akq = a[k][q];
            a[k][p] = c * akp - s * akq;
            a[k][q] = s * akp + c * akq;
          }
          for (int k = 0; k < 3; ++k) {
            const double apk = a[p][k], aqk = a[q][k];
            a[p][k] = c * apk - s * aqk;
            a[q][k] = s * apk + c * aqk;
          }
          for (int k = 0; k < 3; ++k) {
            const double vkp = v[k][p], vkq = v[k][q];
            v[k][p] = c * vkp - s * vkq;
            v[k][q] = s * vkp + c * vkq;
          }
        }
      }
    }
  }

  // pseudo-inverse of a symmetric D x D matrix from its eigen-decomposition,
  // dropping eigenvalues below rcond * (largest eigenvalue)
  // eigen-decomposition of the symmetric part of A (D x D in a 3 x 3 frame): the
  // eigenvalues on the diagonal of m, the eigenvectors in the columns of v
  template <int D> inline void symmetric_eigen(const double a[D][D], double m[3][3], double v[3][3])
  {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = 0.0;
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) m[i][j] = 0.5 * (a[i][j] + a[j][i]);
    jacobi3(m, v);
  }

  template <int D> inline int pseudo_inverse(const double a[D][D], double inv[D][D], double rcond)
  {
    double m[3][3], v[3][3];
    symmetric_eigen<D>(a, m, v);
    double lmax = 0.0;
    for (int k = 0; k < D; ++k) lmax = std::fmax(lmax, std::fabs(m[k][k]));
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) inv[i][j] = 0.0;
    if (!(lmax > 0.0)) return CORRECTION_EMPTY;
    int status = CORRECTION_OK;
    for (int k = 0; k < D; ++k) {
      const double lam = m[k][k];
      if (lam <= rcond * lmax) {
        status = CORRECTION_PSEUDO;
        continue;
      }
      for (int i = 0; i < D; ++i)
        for (int j = 0; j < D; ++j) inv[i][j] += v[i][k] * v[j][k] / lam;
    }
    return status;
  }

}    // namespace detail

// Invert the symmetric correction matrix a (D = 1, 2, 3).  Returns
// CORRECTION_OK when the matrix is well conditioned (smallest/largest eigenvalue
// above rcond; det/trace^D >= rcond guarantees it cheaply, otherwise the
// eigenvalues decide), otherwise a pseudo-inverse
// (CORRECTION_PSEUDO) or zero (CORRECTION_EMPTY).
template <int D> inline int invert_correction(const double a[D][D], double inv[D][D], double rcond)
{
  if constexpr (D == 1) {
    if (a[0][0] > 0.0) {
      inv[0][0] = 1.0 / a[0][0];
      return CORRECTION_OK;
    }
    inv[0][0] = 0.0;
    return CORRECTION_EMPTY;
  } else if constexpr (D == 2) {
    const double tr = a[0][0] + a[1][1];
    const double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if (tr > 0.0 && det >= rcond * tr * tr) {
      const double idet = 1.0 / det;
      inv[0][0] = a[1][1] * idet;
      inv[1][1] = a[0][0] * idet;
      inv[0][1] = -a[0][1] * idet;
      inv[1][0] = -a[1][0] * idet;
      return CORRECTION_OK;
    }
    return detail::pseudo_inverse<2>(a, inv, rcond);
  } else {
    const double tr = a[0][0] + a[1][1] + a[2][2];
    const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    const double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    const double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    if (tr > 0.0 && det >= rcond * tr * tr * tr) {
      const double idet = 1.0 / det;
      inv[0][0] = c00 * idet;
      inv[1][0] = c01 * idet;
      inv[2][0] = c02 * idet;
      inv[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) * idet;
      inv[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) * idet;
      inv[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) * idet;
      inv[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) * idet;
      inv[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) * idet;
      inv[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) * idet;
      return CORRECTION_OK;
    }
    return detail::pseudo_inverse<3>(a, inv, rcond);
  }
}

namespace detail {
// The fast path of the bounded inverses (most atoms, inside a body): when every
// Gershgorin disc of A lies above 1/bmax, every eigenvalue does, B = A^-1 needs no
// bound, and 1/g >= 1/lambda_min bounds B's largest eigenvalue (*lmax_b).  Returns
// false when the eigen-decomposition is needed (the caller then overwrites inv).
template <int D>
inline bool gershgorin_inverse(const double a[D][D], double inv[D][D], double rcond, double bmax,
                               double *lmax_b)
{
  double g = a[0][0], tr = 0.0;
  for (int i = 0; i < D; ++i) {
    double r = a[i][i];
    for (int j = 0; j < D; ++j)
      if (j != i) r -= std::fabs(a[i][j]);
    g = std::fmin(g, r);
    tr += a[i][i];
  }
  if (g * bmax >= 1.0 && g > rcond * tr && invert_correction<D>(a, inv, rcond) == CORRECTION_OK) {
    *lmax_b = 1.0 / g;
    return true;
  }
  return false;
}

}    // namespace detail

namespace detail {
// clipped_inverse from the eigen-decomposition A = V diag(m_kk) V^T
template <int D>
inline int clipped_from_eigen(const double m[3][3], const double v[3][3], double inv[D][D],
                              double rcond, double bmax, double *lmax_b)
{
  double lmax = 0.0;
  for (int k = 0; k < D; ++k) lmax = std::fmax(lmax, m[k][k]);
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) inv[i][j] = 0.0;
  int status = lmax > 0.0 ? CORRECTION_OK : CORRECTION_EMPTY;
  double bbig = 0.0;
  for (int k = 0; k < D; ++k) {
    const double lam = m[k][k];
    if (status == CORRECTION_OK && lam <= rcond * lmax) status = CORRECTION_PSEUDO;
    const double b = lam * bmax > 1.0 ? 1.0 / lam : bmax;
    bbig = std::fmax(bbig, b);
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) inv[i][j] += v[i][k] * v[j][k] * b;
  }
  *lmax_b = bbig;
  return status;
}
}    // namespace detail

// The correction of the corrected momentum (pair sph/solid momentum_correction):
// B = V diag(min(1/lambda_k, bmax)) V^T for A = V diag(lambda_k) V^T.  Bounded, so
// that the stiffness the corrected stress terms add is at most bmax^2 times that
// of the uncorrected sum, and continuous in A (no switch between inverse and
// fallback).  Returns CORRECTION_PSEUDO when an eigenvalue falls below rcond
// times the largest (the neighbourhood is degenerate in that direction),
// CORRECTION_EMPTY for A = 0 (then B = bmax I); *lmax_b is the largest eigenvalue of B
// (or, on the fast path, an upper bound on it).
template <int D>
inline int clipped_inverse(const double a[D][D], double inv[D][D], double rcond, double bmax,
                           double *lmax_b)
{
  // fast path inside a body; the eigen-decomposition is needed only near a surface
  if (detail::gershgorin_inverse<D>(a, inv, rcond, bmax, lmax_b)) return CORRECTION_OK;
  double m[3][3], v[3][3];
  detail::symmetric_eigen<D>(a, m, v);
  return detail::clipped_from_eigen<D>(m, v, inv, rcond, bmax, lmax_b);
}

// The correction of the corrected stress force, bounded by a uniform scale:
//   B = s A^-1,  s = min(1, bmax lambda_min(A)),
// so that the largest eigenvalue of B is at most bmax and A B = s I stays
// isotropic: sum_j V_j (x_j - x_i) (x) B grad W = s I, and s sigma is symmetric,
// so the corrected pair forces keep their zero total torque (angular momentum
// is conserved) where the bound acts (a surface, an edge, a corner).  B is
// continuous in A.  A singular A (an eigenvalue below rcond times the largest:
// a row, a fragment) falls back to the clipped inverse (CORRECTION_PSEUDO; its
// torque is not zero).  *lmax_b is the largest eigenvalue of B (or, on the fast
// path, an upper bound on it).
template <int D>
inline int scaled_inverse(const double a[D][D], double inv[D][D], double rcond, double bmax,
                          double *lmax_b)
{
  // fast path: every Gershgorin disc of A lies above 1/bmax, no scaling
  if (detail::gershgorin_inverse<D>(a, inv, rcond, bmax, lmax_b)) return CORRECTION_OK;
  double m[3][3], v[3][3];
  detail::symmetric_eigen<D>(a, m, v);
  double lmin = HUGE_VAL, lmax = 0.0;
  for (int k = 0; k < D; ++k) {
    lmin = std::fmin(lmin, m[k][k]);
    lmax = std::fmax(lmax, m[k][k]);
  }
  // singular: the clipped inverse of the same decomposition
  if (!(lmax > 0.0) || !(lmin > rcond * lmax))
    return detail::clipped_from_eigen<D>(m, v, inv, rcond, bmax, lmax_b);
  const double s = std::fmin(1.0, bmax * lmin);
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) {
      double sum = 0.0;
      for (int k = 0; k < D; ++k) sum += v[i][k] * v[j][k] / m[k][k];
      inv[i][j] = s * sum;
    }
  *lmax_b = s / lmin;
  return CORRECTION_OK;
}

}    // namespace SPHDSPH
}    // namespace LAMMPS_NS

#endif
