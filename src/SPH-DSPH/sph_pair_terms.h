/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
   The pair terms of pair_style sph/solid, one small function each, next to
   its formula (doc/pair_sph_solid.rst gives the equations they add up to).

   Notation: dx = x_i - x_j, r = |dx|, dwr = (dW/dr)/r so that
   grad_i W_ij = dx dwr; dv = v_j - v_i; tensors sigma (or sigma/rho^2) in the
   6-vector layout xx yy zz xy xz yz (voigt() of sph_state.h).  D is the
   kernel dimension (1, 2, 3): only the first D components are used.
   Unit tests: unittest/cpp/test_physics.cpp (hand values).
------------------------------------------------------------------------- */

#ifndef LMP_SPH_PAIR_TERMS_H
#define LMP_SPH_PAIR_TERMS_H

#include "sph_state.h"

#include <algorithm>
#include <cmath>

namespace LAMMPS_NS {
namespace SPHDSPH {
namespace terms {

// Velocity gradient and correction matrix, one pair's share for one atom:
//   G^{pq} += w dv^p dx^q        (G = sum_j V_j (v_j - v_i) (x) grad_i W)
//   A^{pq} -= w dx^p dx^q        (A = sum_j V_j (x_j - x_i) (x) grad_i W, symmetric:
//                                 D(D+1)/2 terms, p <= q)
// with w = V_other dwr.  The same call with the same dv adds j's share
// (weighted by V_i): (v_i - v_j) (x) grad_j W = dv (x) dx dwr.
template <int D> inline void add_correction_matrix(double *a, double w, const double *dx)
{
  double wdx[D];
  for (int k = 0; k < D; ++k) wdx[k] = w * dx[k];
  int k = 0;
  for (int p = 0; p < D; ++p)
    for (int q = p; q < D; ++q) a[k++] -= wdx[p] * dx[q];
}

template <int D>
inline void add_gradient(double *g, double *a, double w, const double *dv, const double *dx)
{
  double wdv[D];
  for (int k = 0; k < D; ++k) wdv[k] = w * dv[k];
  for (int p = 0; p < D; ++p)
    for (int q = 0; q < D; ++q) g[p * D + q] += wdv[p] * dx[q];
  add_correction_matrix<D>(a, w, dx);
}

// The same for a scalar field f (compute sph/interp): g^q += w (f_j - f_i) dx^q
template <int D>
inline void add_field_gradient(double *g, double *a, double w, double df, const double *dx)
{
  const double wdf = w * df;
  for (int q = 0; q < D; ++q) g[q] += wdf * dx[q];
  add_correction_matrix<D>(a, w, dx);
}

// the symmetric D x D matrix of the packed upper triangle (p <= q) of a sum
template <int D> inline void unpack_symmetric(const double *packed, double a[D][D])
{
  int k = 0;
  for (int p = 0; p < D; ++p)
    for (int q = p; q < D; ++q) a[p][q] = a[q][p] = packed[k++];
}

// SPH continuity, the pair term: drho_i/dt += m_j (v_i - v_j) . grad_i W = -m_j dv . dx dwr
template <int D> inline double continuity_term(double mj, const double *dv, const double *dx, double dwr)
{
  double vdot = 0.0;
  for (int k = 0; k < D; ++k) vdot -= dv[k] * dx[k];
  return mj * vdot * dwr;
}

// Stress force direction: out = (t_i + t_j) . grad_i W = (t_i + t_j) dx dwr
// (t = sigma/rho^2 with weights m, or sigma with weights V: F_ij = w_i w_j out)
template <int D>
inline void stress_force(const double *ti, const double *tj, const double *dx, double dwr, double *out)
{
  double ts[6];
  for (int k = 0; k < 6; ++k) ts[k] = (ti[k] + tj[k]) * dwr;
  for (int p = 0; p < D; ++p) {
    double sum = 0.0;
    for (int q = 0; q < D; ++q) sum += ts[voigt(p, q)] * dx[q];
    out[p] = sum;
  }
}

// The same for an isotropic stress (a fluid, t = -p/rho^2 or -p): (t_i + t_j) dx dwr
template <int D>
inline void pressure_force(double ti, double tj, const double *dx, double dwr, double *out)
{
  const double tt = (ti + tj) * dwr;
  for (int p = 0; p < D; ++p) out[p] = tt * dx[p];
}

// Corrected stress force: the kernel gradient of each atom's own estimate,
//   out_i = t_i (B_i grad_i W),  out_j = t_j (B_j grad_i W),  F_ij = w_i w_j (out_i + out_j)
// with B = A^-1 (symmetric, 6-vector); out_i is the part whose work goes to i
template <int D>
inline void corrected_stress_force(const double *ti, const double *bi, const double *tj,
                                   const double *bj, const double *dx, double dwr, double *out_i,
                                   double *out_j)
{
  double gi[D], gj[D];    // B grad W / dwr
  for (int p = 0; p < D; ++p) {
    double si = 0.0, sj = 0.0;
    for (int q = 0; q < D; ++q) {
      si += bi[voigt(p, q)] * dx[q];
      sj += bj[voigt(p, q)] * dx[q];
    }
    gi[p] = si;
    gj[p] = sj;
  }
  for (int p = 0; p < D; ++p) {
    double si = 0.0, sj = 0.0;
    for (int q = 0; q < D; ++q) {
      si += ti[voigt(p, q)] * gi[q];
      sj += tj[voigt(p, q)] * gj[q];
    }
    out_i[p] = si * dwr;
    out_j[p] = sj * dwr;
  }
}

// Artificial stress (Monaghan 2000, Gray et al. 2001): out = f^n (R_i + R_j) . grad_i W,
// f = W(r)/W(dp); R = -epsilon times the tensile principal stresses (weighted like t)
template <int D>
inline void artificial_stress_force(const double *ri, const double *rj, double fn, const double *dx,
                                    double dwr, double *out)
{
  for (int p = 0; p < D; ++p) {
    double sum = 0.0;
    for (int q = 0; q < D; ++q) sum += (ri[voigt(p, q)] + rj[voigt(p, q)]) * dx[q];
    out[p] = fn * sum * dwr;
  }
}

// Tension clamp of a contact pair: true when its stress force pulls i towards j
// (f . dx < 0), i.e. the pair would transmit tension across the interface
template <int D> inline bool pulls_together(const double *f, const double *dx)
{
  double push = 0.0;
  for (int k = 0; k < D; ++k) push += f[k] * dx[k];
  return push < 0.0;
}

// Monaghan viscosity, Pi_ij = (-alpha cbar phi + beta phi^2)/rhobar when approaching,
// phi = h min(v_ij . x_ij, 0) / (r^2 + (eta h)^2): 0 for receding pairs, one division
inline double monaghan_pi(double vr, double rsq, double h, double eta2, double alpha, double beta,
                          double cbar, double rhobar)
{
  const double vm = std::min(vr, 0.0);
  const double q = rsq + eta2 * h * h;
  return h * vm * (beta * h * vm - alpha * cbar * q) / (q * q * rhobar);
}

// Balsara's switch (Balsara 1995), the fraction of the flow at an atom that is compression:
//   f = |div v| / (|div v| + |curl v| + eps c / h)     in [0, 1)
// from the velocity gradient L^{ab} = dv^a/dx^b (row-major 3x3, D components used),
// div v = tr L, curl v = (L_zy - L_yz, L_xz - L_zx, L_yx - L_xy).  Monaghan's Pi_ij is
// scaled by (f_i + f_j)/2: ~1 in a compression front, 0 in a shear or a rotation, but ~1
// in an irrotational straining flow with a small compression (see compression_factor);
// eps c/h keeps it 0 in a flow at rest.
template <int D> inline double balsara_factor(const double *l, double c, double h, double eps)
{
  double div = 0.0;
  for (int k = 0; k < D; ++k) div += l[4 * k];
  double curl2 = 0.0;
  if (D >= 2) {
    const double wz = l[3] - l[1];
    curl2 += wz * wz;
  }
  if (D == 3) {
    const double wx = l[7] - l[5], wy = l[2] - l[6];
    curl2 += wx * wx + wy * wy;
  }
  const double adiv = std::fabs(div);
  return adiv / (adiv + std::sqrt(curl2) + eps * c / h);
}

// The compression switch, the fraction of the deformation at an atom that is a
// uniaxial-or-stronger compression:
//   f = min(1, |div v| / max(k_D |L - (div v / D) I|, eps c / h)),   k_D = sqrt(D / (D - 1))
// with |.| the Frobenius norm of the traceless part of L (shear strain rate and spin).
// f = 1 in uniaxial strain (a plane shock or wave front: |L - div/D I| = |div| / k_D) and
// in any stronger compression, 0 in isochoric flow (plastic flow, shear, rotation) and at
// rest; in 1D f = 1 wherever div v != 0.  Unlike Balsara's |div|/(|div| + |curl|), it is
// also 0 in an irrotational isochoric flow (a straining flow, the mushrooming of an impact
// face), where Pi acts as a shear viscosity.
template <int D> inline double compression_factor(const double *l, double c, double h, double eps)
{
  double div = 0.0;
  for (int k = 0; k < D; ++k) div += l[4 * k];
  if (D == 1) return div != 0.0 ? 1.0 : 0.0;
  double dev2 = 0.0;
  for (int p = 0; p < D; ++p)
    for (int q = 0; q < D; ++q) {
      const double d = l[3 * p + q] - (p == q ? div / D : 0.0);
      dev2 += d * d;
    }
  const double kd = std::sqrt((double) D / (D - 1));
  const double adiv = std::fabs(div);
  const double den = std::max(kd * std::sqrt(dev2), eps * c / h);
  return adiv >= den ? 1.0 : adiv / den;
}

// a . L b for a velocity gradient L^{ab} = dv^a/dx^b stored row-major 3x3
template <int D> inline double bilinear(const double *l, const double *a, const double *b)
{
  double s = 0.0;
  for (int p = 0; p < D; ++p)
    for (int q = 0; q < D; ++q) s += a[p] * l[3 * p + q] * b[q];
  return s;
}

// Linear-reconstruction residual of a pair (the velocity jump that a linear field with
// the two atoms' velocity gradients does not explain), times r:
//   delta_r = (v_ij - 1/2 (L_i + L_j) x_ij) . x_ij,   x_ij = x_i - x_j, v_ij = v_i - v_j,
// L^{ab} = dv^a/dx^b stored row-major 3x3.  It is 0 for every linear velocity field
// (rigid rotation included), so a dissipation built on it leaves smooth motion alone
// and acts on the zero-energy (hourglass, pairing) modes the corrected gradient
// does not see.
template <int D>
inline double reconstruction_residual(double vr, const double *li, const double *lj,
                                      const double *dx)
{
  return vr - 0.5 * (bilinear<D>(li, dx, dx) + bilinear<D>(lj, dx, dx));
}

// Approach velocity of the viscosity from a limited linear reconstruction (times r):
//   a_i = x_ij . L_i x_ij,  a_j = x_ij . L_j x_ij     (the jump each atom's gradient predicts)
//   phi = 4 a_i a_j / (a_i + a_j)^2  in [0, 1]          (van Leer: 1 when the two agree,
//                                                        0 when they differ in sign)
//   vr* = vr - phi (a_i + a_j) / 2,  kept between vr and 0 for an approaching pair,
//         0 for a receding one
// so that Monaghan's Pi sees only what a linear field with the two gradients does not
// explain: 0 in smooth compression (an elastic wave's front once it spans a few atoms, a
// rigid rotation), the whole jump at a discontinuity or in a pairing (odd-even) mode,
// whose gradient estimate is ~0.  Pi stays a symmetric pair scalar along x_ij, so the
// force conserves linear and angular momentum and its heat keeps K + sum m e.
template <int D>
inline double limited_approach_velocity(double vr, const double *li, const double *lj,
                                        const double *dx)
{
  if (!(vr < 0.0)) return 0.0;
  const double ai = bilinear<D>(li, dx, dx), aj = bilinear<D>(lj, dx, dx);
  const double sum = ai + aj;
  const double phi = (ai * aj > 0.0) ? 4.0 * ai * aj / (sum * sum) : 0.0;
  const double rec = vr - 0.5 * phi * sum;
  return std::min(std::max(rec, vr), 0.0);
}

// Normal-velocity increment of a linear reconstruction: e . (L d) times f, L^{ab} =
// dv^a/dx^b row-major 3x3.  With d = x_i - x_j and f = -1/2 it carries u_i = v_i . e
// from x_i to the pair midpoint, with f = +1/2 it carries u_j there.  The Riemann
// interface solves its acoustic problem between these midpoint states, so that the
// smooth part of the velocity field across the pair is not taken for a jump.
template <int D>
inline double midpoint_increment(const double *l, const double *e, const double *d, double f)
{
  return f * bilinear<D>(l, e, d);
}

// The reconstructed pair states, limited (minmod-like): each side moves towards the
// other by at most half of the jump u_j - u_i and never away from it, so that the
// midpoint states stay between u_i and u_j (no new extrema from a noisy gradient, e.g.
// at a surface where the bounded B scales L) and a smooth monotone field keeps its
// increments.  di, dj: the increments of midpoint_increment for i (f = -1/2) and j.
inline void limited_midpoint_states(double &ui, double &uj, double di, double dj)
{
  const double half = 0.5 * (uj - ui);
  const double lo = std::min(0.0, half), hi = std::max(0.0, half);
  ui += std::min(std::max(di, lo), hi);
  uj += std::min(std::max(dj, -hi), -lo);
}

// Hourglass (zero-energy mode) viscosity on the reconstruction residual, of either sign:
//   Pi^hg_ij = -alpha_hg cbar h delta_r / ((r^2 + (eta h)^2) rhobar)
// entering the pair force like Monaghan's Pi (F_ij = -m_i m_j Pi grad_i W_ij); with
// L_i = L_j = 0 and an approaching pair it is Monaghan's linear term.  Its heat,
// 1/2 m_i m_j Pi v_ij . grad_i W per atom, keeps K + sum m e.
inline double hourglass_pi(double delta_r, double rsq, double h, double eta2, double alpha_hg,
                           double cbar, double rhobar)
{
  return -alpha_hg * cbar * h * delta_r / ((rsq + eta2 * h * h) * rhobar);
}

// The NA = D(D+1)/2 components of a symmetric tensor in the D-plane, as indices of the
// 6-vector layout: xx (1D); xx, yy, xy (2D); all six (3D)
template <int D> constexpr int plane_component(int c)
{
  return (D == 2 && c == 2) ? 3 : c;
}
// and the in-plane index of component (a, b)
template <int D> constexpr int in_plane(int a, int b)
{
  return (D == 2 && a != b) ? 2 : voigt(a, b);
}

// Stress diffusion on the linear-reconstruction residual (same-side pairs), the sums
// of atom i over its neighbours j (x_ji = x_j - x_i = -dx, F_ij = -2 dW/dr / r > 0),
// for the NA in-plane components c of sigma:
//   lap += V_j F_ij (sigma_j - sigma_i)      xr += V_j F_ij x_ji
//   grad += V_j (sigma_j - sigma_i) grad_i W  (corrected with A^-1 in the finish)
//   sf += V_j F_ij                           (for the rate's bound, diffusion_rate_bound)
// so that R_i = lap - (grad sigma_i) . xr = sum_j V_j F_ij [sigma_j - sigma_i -
// grad sigma_i . x_ji] is 0 for every linear stress field, whatever the support (a
// free surface, an interface's one side), ~ lap sigma for a smooth one, and the whole
// jump of an odd-even pattern, which no pair force can see (such a pattern is
// mirror-symmetric about every atom of a uniform lattice).
template <int D>
inline void add_stress_diffusion(double *lap, double *xr, double *sf, double *grad, double v,
                                 double dwr, const double *dsig, const double *dx)
{
  constexpr int NA = D * (D + 1) / 2;
  const double f = -2.0 * v * dwr;
  for (int c = 0; c < NA; ++c) {
    lap[c] += f * dsig[c];
    const double g = v * dwr * dsig[c];
    for (int k = 0; k < D; ++k) grad[c * D + k] += g * dx[k];
  }
  for (int k = 0; k < D; ++k) xr[k] -= f * dx[k];
  *sf += f;
}

// R_i is linear in the stress: R_i = sum_j c_ij (sigma_j - sigma_i) with
// c_ij = V_j [F_ij - grad_i W_ij . u_i] = V_j |dW/dr|/r (2 + dx . u_i), u_i = A_i^-1 xr_i.
// Its Gershgorin bound Gamma_i = 2 sum_j |c_ij| bounds the decay rate kappa c h Gamma of
// the fastest stress pattern it damps, and by Cauchy-Schwarz with the weights
// w_j = V_j |dW/dr|/r (sum w = sf/2, sum w dx = -xr/2, sum w dx dx = A):
//   (sum_j |c_ij|)^2 <= (sum w)(sum w (2 + dx . u)^2) = (sf/2)(2 sf - xr . u)
// (2 sf inside a uniform body, where xr = 0; smaller on a one-sided support)
inline double diffusion_rate_bound(double sf, double xr_dot_u)
{
  return 2.0 * std::sqrt(std::fmax(0.0, 0.5 * sf * (2.0 * sf - xr_dot_u)));
}

// The time-step factor of a damping gamma on a mode of frequency omega in the
// leapfrog: stable for dt < 2 / (omega (sqrt(1 + xi^2) + xi)), xi = gamma / (2 omega)
// (the central-difference limit with explicit damping; 2 / gamma as omega -> 0), so
// the criterion's signal speed c is multiplied by sqrt(1 + xi^2) + xi >= 1
inline double damped_step_factor(double xi)
{
  return std::sqrt(1.0 + xi * xi) + xi;
}

// The strain rate (D x D block of e) whose isotropic elastic stress rate in the D-plane
// is sdot (6-vector), with M = lambda + 2G (P-wave modulus) and shear modulus G:
//   sdot_ab = lambda tr_D(e) delta_ab + 2 G e_ab
//   => tr_D(e) = tr_D(sdot) / (D lambda + 2 G),  e_ab = (sdot_ab - lambda tr_D(e) delta_ab) / (2 G)
// and for G = 0 (no strength) the isotropic e = tr_D(sdot) / (D^2 lambda) I
// (sdot holds the NA in-plane components, in the order of plane_component)
template <int D>
inline void strain_rate_of_stress_rate(const double *sdot, double M, double G, double e[3][3])
{
  const double lambda = M - 2.0 * G;
  double tr = 0.0;
  for (int a = 0; a < D; ++a) tr += sdot[a];    // xx, yy, zz come first
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) e[a][b] = 0.0;
  if (!(G > 0.0)) {
    for (int a = 0; a < D; ++a) e[a][a] = tr / (D * D * lambda);
    return;
  }
  const double tre = tr / (D * lambda + 2.0 * G);
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b)
      e[a][b] = (sdot[in_plane<D>(a, b)] - (a == b ? lambda * tre : 0.0)) / (2.0 * G);
}

// Pair work of the stress term (SPH energy form), what i and j receive:
//   plain:      E_i = E_j = -1/2 w_i w_j f . v_ij        (f = (t_i + t_j) grad W)
//   corrected:  E_i = -w_i w_j out_i . v_ij,  E_j = -w_i w_j out_j . v_ij
// so that E_i + E_j = -F_ij . v_ij, the work the pair's force does on the motion
// (v_ij = v_i - v_j): K + sum m e is conserved by the semi-discrete equations
template <int D> inline double work(const double *f, const double *vij)
{
  double s = 0.0;
  for (int k = 0; k < D; ++k) s += f[k] * vij[k];
  return s;
}

// The velocity increments of a contact pair in the gradient sums of i and of j (the
// argument dv = v_j - v_i, as add_gradient takes it for both): the other atom's velocity
// mirrored about the impedance-weighted contact velocity v* = (Z_i v_i + Z_j v_j)/(Z_i + Z_j),
//   for i: (2 v* - v_i) - v_i = 2 Z_j/(Z_i + Z_j) dv,   for j: 2 Z_i/(Z_i + Z_j) dv,
// which for equal impedances is dv itself: the pair then enters as a same-side one
template <int D>
inline void contact_mirror_increments(double zi, double zj, const double *dv, double *dvi, double *dvj)
{
  const double fi = 2.0 * zj / (zi + zj), fj = 2.0 * zi / (zi + zj);
  for (int k = 0; k < D; ++k) {
    dvi[k] = fi * dv[k];
    dvj[k] = fj * dv[k];
  }
}

// Acoustic Riemann problem of a contact pair along e = (x_j - x_i)/r: with the
// normal velocities u = v . e and normal stresses t = e . sigma . e (tension
// positive), impedances Z = rho c_L, the interface velocity and traction
//   u* = [Z_i u_i + Z_j u_j + (t_j - t_i)] / (Z_i + Z_j)
//   t* = [Z_j t_i + Z_i t_j + Z_i Z_j (u_j - u_i)] / (Z_i + Z_j)   (the same from both sides)
struct InterfaceState {
  double u;    // u*
  double t;    // t*: < 0 in compression (the pair is in contact), >= 0 it opens
};
inline InterfaceState riemann_interface(double zi, double ui, double ti, double zj, double uj,
                                        double tj)
{
  const double iz = 1.0 / (zi + zj);
  return {(zi * ui + zj * uj + (tj - ti)) * iz, (zj * ti + zi * tj + zi * zj * (uj - ui)) * iz};
}

// e . t . e for a symmetric tensor t and a unit vector e (D components)
template <int D> inline double normal_component(const double *t, const double *e)
{
  double s = 0.0;
  for (int p = 0; p < D; ++p)
    for (int q = 0; q < D; ++q) s += e[p] * t[voigt(p, q)] * e[q];
  return s;
}

}    // namespace terms
}    // namespace SPHDSPH
}    // namespace LAMMPS_NS

#endif
