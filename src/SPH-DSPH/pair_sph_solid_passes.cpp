/* ----------------------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.

   pair_style sph/solid: the passes of one force evaluation (the set-up is
   in pair_sph_solid.cpp).  Each pass reads as a sequence of the pair terms
   of sph_pair_terms.h; which sums a neighbour enters is decided by the
   interface rule (sph_interface.h) and the plan of the run (plan_).
------------------------------------------------------------------------- */

#include "pair_sph_solid.h"

#include "atom.h"
#include "force.h"
#include "neigh_list.h"

#include "sph_correction.h"
#include "sph_failure.h"
#include "sph_pair_terms.h"
#include "sph_state.h"
#include "sph_stress_update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHDSPH;

// the pair bodies of the passes are lambdas called from the neighbour loop and from the
// axis images' loop: inlined into both, so the hot loop pays no call per pair
#if defined(__GNUC__) || defined(__clang__)
#define DSPH_INLINE __attribute__((always_inline))
#else
#define DSPH_INLINE
#endif

/* ----------------------------------------------------------------------
   p, c, V = m/rho, Z = rho c and sigma (or sigma/rho^2) on owned and ghost atoms
   c^2 = dp/drho|_s + 4G/(3 rho) (longitudinal wave speed of a solid)
------------------------------------------------------------------------- */

void PairSPHSolid::equation_of_state(int from, int to)
{
  const double *rho = atom->rho;
  const double *e = atom->esph;
  const int *type = atom->type;
  double **state = fix_state();
  AtomScratch &a = atoms_;
  const bool volume_form = plan_.volume_form, strength = plan_.strength, astress = plan_.astress;
  const bool failure = plan_.failure, rz = plan_.rz;
  for (int i = from; i < to; ++i) {
    const Material &mat = materials_[type[i]];
    const double r = rho[i];
    double p = mat.eos.pressure(r, e[i]);
    // a damaged atom: sigma_eff = -p_eff I + (1 - Ds) S (sph_failure.h)
    double sfac = 1.0;
    if (failure && mat.failure.active()) {
      const double Ds = failure::stress_damage(mat.failure, state[i][column(DAMAGE)]);
      p = failure::effective_pressure(p, Ds);
      sfac = failure::deviatoric_factor(Ds);
    }
    const double c2 = mat.eos.sound_speed_sq(r, e[i]) + 4.0 * mat.strength.G / (3.0 * r);
    a.p[i] = p;
    a.c[i] = std::sqrt(c2);
    // after the state update of a step the volumes stay those of the gradient
    // pass (predicted rho), so that B = A^-1 and the forces share them.
    // Axisymmetric (x = radius R, m the mass of the whole ring): the volume of the
    // passes is the meridional area A = m / (2 pi R rho), and the volume form's pair
    // force 2 pi A_i A_j (R_i sigma_i + R_j sigma_j) . grad W, weight sqrt(2 pi) A, t = R sigma
    const double radius = rz ? atom->x[i][0] : 1.0;
    if (!keep_volumes_) a.volume[i] = a.mass[i] / (r * (rz ? TWO_PI * radius : 1.0));
    a.impedance[i] = r * a.c[i];
    // standard form: sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2)
    // volume form:   (1/rho_i) sum_j V_j (sigma_i + sigma_j)
    const double ir2 = rz ? radius : volume_form ? 1.0 : 1.0 / (r * r);
    a.weight[i] = rz ? std::sqrt(TWO_PI) * a.volume[i] : volume_form ? a.volume[i] : a.mass[i];
    double *t = a.tensor[i];
    if (strength) {
      const double *S = state[i] + column(STRESS_DEV);
      for (int k = 0; k < 6; ++k) t[k] = sfac * S[k] * ir2;
    } else {
      for (int k = 0; k < 6; ++k) t[k] = 0.0;
    }
    t[0] -= p * ir2;
    t[1] -= p * ir2;
    t[2] -= p * ir2;
    if (astress) artificial_stress(i, ir2);
  }
}

/* ----------------------------------------------------------------------
   artificial stress R_i = V diag(-eps max(lambda_k, 0)) V^T * weight, where
   sigma_i = V diag(lambda) V^T: only tensile principal stresses are countered
------------------------------------------------------------------------- */

void PairSPHSolid::artificial_stress(int i, double weight)
{
  const double *t = atoms_.tensor[i];
  const double iw = 1.0 / weight;
  double m[3][3], v[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) m[a][b] = t[voigt(a, b)] * iw;    // sigma
  detail::jacobi3(m, v);
  double *R = atoms_.rstress[i];
  for (int k = 0; k < 6; ++k) R[k] = 0.0;
  static const int ia[6] = {0, 1, 2, 0, 0, 1}, ib[6] = {0, 1, 2, 1, 2, 2};
  for (int e = 0; e < 3; ++e) {
    if (!(m[e][e] > 0.0)) continue;
    const double r = -opt_.astress_eps * m[e][e] * weight;
    for (int k = 0; k < 6; ++k) R[k] += r * v[ia[k]][e] * v[ib[k]][e];
  }
}

/* ----------------------------------------------------------------------
   the yield check of the stresses the forces see: max sigma_vm / Y over the
   owned atoms of yielding materials (Y of the state's last plastic return)
------------------------------------------------------------------------- */

void PairSPHSolid::check_yield_surface()
{
  double **state = fix_state();
  const int *type = atom->type;
  double worst = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!materials_[type[i]].strength.yields()) continue;
    const double *st = state[i];
    const double svm = von_mises(st + column(STRESS_DEV)), Y = st[column(YIELD)];
    if (svm > 0.0) worst = std::max(worst, Y > 0.0 ? svm / Y : HUGE_VAL);
  }
  yield_ratio_ = worst;
}

/* ----------------------------------------------------------------------
   the packed per-atom records of the passes (owned and ghost atoms)
------------------------------------------------------------------------- */

void PairSPHSolid::pack_solid_atoms(int from, int to)
{
  SolidAtom *rec = solid_atoms_.data();
  const AtomScratch &s = atoms_;
  double **x = atom->x, **vest = atom->vest;
  const double *rho = atom->rho;
  double **state = plan_.failure ? fix_state() : nullptr;
  for (int i = from; i < to; ++i) {
    SolidAtom &a = rec[i];
    for (int k = 0; k < 3; ++k) {
      a.x[k] = x[i][k];
      a.v[k] = vest[i][k];
    }
    a.V = s.volume[i];
    a.m = pair_mass(i);
    a.Z = s.impedance[i];
    for (int k = 0; k < 6; ++k) a.t[k] = s.tensor[i][k];
    for (int k = 0; k < 3; ++k) a.vw[k] = a.v[k];
    a.w = s.weight[i];
    a.im = s.imass[i];
    a.c = s.c[i];
    a.rho = rho[i];
    a.D = state ? state[i][column(DAMAGE)] : 0.0;
  }
}

// after the state update of a step: the new state, and the velocity whose pair
// work the energy books (positions and v_half are unchanged): v_half itself with
// the SPH energy form (fix sph/solid adds the work of the final kick), the
// predicted v(t+dt) with the CSPM/DSPH forms
void PairSPHSolid::repack_solid_atoms(int from, int to)
{
  SolidAtom *rec = solid_atoms_.data();
  const AtomScratch &s = atoms_;
  const double *rho = atom->rho;
  double **state = fix_state();
  const bool failure = plan_.failure;
  const bool predicted = !plan_.sph_energy;
  for (int i = from; i < to; ++i) {
    SolidAtom &a = rec[i];
    for (int k = 0; k < 6; ++k) a.t[k] = s.tensor[i][k];
    if (failure) a.D = state[i][column(DAMAGE)];
    if (predicted) {
      const double *vp = state[i] + column(VPRED);
      for (int k = 0; k < 3; ++k) a.vw[k] = vp[k];
    }
    a.V = s.volume[i];
    a.m = pair_mass(i);
    a.Z = s.impedance[i];
    a.w = s.weight[i];
    a.c = s.c[i];
    a.rho = rho[i];
  }
}

void PairSPHSolid::pack_fluid_atoms(int from, int to)
{
  FluidAtom *rec = fluid_atoms_.data();
  const AtomScratch &s = atoms_;
  double **x = atom->x, **vest = atom->vest;
  const double *rho = atom->rho;
  for (int i = from; i < to; ++i) {
    FluidAtom &a = rec[i];
    for (int k = 0; k < 3; ++k) {
      a.x[k] = x[i][k];
      a.v[k] = vest[i][k];
    }
    a.t = s.tensor[i][0];
    a.w = s.weight[i];
    a.m = s.mass[i];
    a.im = s.imass[i];
    a.c = s.c[i];
    a.rho = rho[i];
  }
}

/* ----------------------------------------------------------------------
   summation density (eq 13 for DSPH):
     SPH  rho_i = sum_j m_j W_ij
     CSPM rho_i = sum_j m_j W_ij / sum_j V_j W_ij
     DSPH the CSPM form over the same side only
   interface_summation (whatever the estimate): the SPH sum in which a
   neighbour of another side contributes its volume filled with i's own
   density, rho_i = sum_same m_j W_ij + rho_i sum_foreign V_j W_ij:
     rho_i = sum_same m_j W_ij / (1 - sum_foreign V_j W_ij)
   (S_MW holds the same-side mass sum, S_VW the foreign volume sum)
   density_sums: the pair sums (i and, with a half list, j); density_finish:
   the self term and the quotient, on owned atoms
------------------------------------------------------------------------- */

template <int D, bool HALF> void PairSPHSolid::density_sums(int iifrom, int iito)
{
  double **x = atom->x;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair;
  const int ntp1 = atom->ntypes + 1;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double *sums = sums_;
  const int stride = sums_width_;
  const Estimate est = opt_.density;
  const bool split = plan_.interface_summation;
  const double *mass = atoms_.mass, *volume = atoms_.volume;

  for (int ii = iifrom; ii < iito; ++ii) {
    const int i = ilist[ii];
    const int itype = type[i];
    const char *same = rule_.row(itype);
    const CubicSpline *kern = &kernels_[(size_t) itype * ntp1];
    const double *cutsqi = cutsq[itype];
    const double mi = mass[i], vi = volume[i];
    double mw = 0.0, vw = 0.0;
    for (int jj = 0; jj < numneigh[i]; ++jj) {
      const int j = firstneigh[i][jj] & NEIGHMASK;
      const int jtype = type[j];
      double rsq = 0.0;
      for (int a = 0; a < D; ++a) {
        const double d = x[i][a] - x[j][a];
        rsq += d * d;
      }
      if (rsq >= cutsqi[jtype]) continue;
      // interface summation: the same side's masses, the other side's volumes (to be
      // filled with the own density); otherwise both sums over the estimate's pairs
      const bool take_mass = split ? same[jtype] : InterfaceRule::in_estimate(est, same[jtype]);
      const bool take_volume = split ? !same[jtype] : take_mass;
      if (!take_mass && !take_volume) continue;
      const double w = kern[jtype].value(std::sqrt(rsq));
      const bool jsum = HALF && (newton || j < nlocal);
      if (take_mass) {
        mw += mass[j] * w;
        if (jsum) sums[(size_t) j * stride + S_MW] += mi * w;
      }
      if (take_volume) {
        vw += volume[j] * w;
        if (jsum) sums[(size_t) j * stride + S_VW] += vi * w;
      }
    }
    sums[(size_t) i * stride + S_MW] += mw;
    sums[(size_t) i * stride + S_VW] += vw;
  }
}

void PairSPHSolid::density_finish(int iifrom, int iito)
{
  double *rho = atom->rho;
  const int *type = atom->type;
  const int ntp1 = atom->ntypes + 1;
  const int *ilist = list->ilist;
  const bool sph = opt_.density == EST_SPH;
  const bool split = plan_.interface_summation;
  for (int ii = iifrom; ii < iito; ++ii) {
    const int i = ilist[ii];
    const double w0 = kernels_[(size_t) type[i] * (ntp1 + 1)].value(0.0);
    const double mw = sums_row(i)[S_MW] + atoms_.mass[i] * w0;
    if (split) {
      // the foreign volume fraction is below 1 - V_i W(0) for any partition of unity;
      // bound it there so that an atom alone among foreign ones keeps a finite density
      const double fill = std::max(1.0 - sums_row(i)[S_VW], atoms_.volume[i] * w0);
      rho[i] = mw / fill;
      continue;
    }
    const double vw = sums_row(i)[S_VW] + atoms_.volume[i] * w0;
    rho[i] = sph ? mw : mw / vw;
  }
}

/* ----------------------------------------------------------------------
   velocity gradient L^{ab} = dv^a/dx^b with the sums split by side:
     G_s^{ab} = sum_{j in side s} V_j (v_j - v_i)^a d_b W_ij
     A_s^{gb} = sum_{j in side s} V_j (x_j - x_i)^g d_b W_ij
   s = same side, far side (contact pairs, their own velocity) and the
   contact pairs the interface model admits, with the interface velocity:
     contact  pairs in compression (t* < 0, as riemann), v_j -> 2 v* - v_i with
              v* = (Z_i v_i + Z_j v_j)/(Z_i + Z_j) (stick)
     riemann  pairs in compression (t* < 0), v_j -> 2 v* - v_i with the normal
              part of v* the acoustic Riemann velocity u* (tangential: slip)
     SPH  L = G_same + G_far    CSPM L = (G_same + G_far)(A_same + A_far)^-1
     DSPH L = (G_same [+ G_con]) (A_same [+ A_con])^-1
------------------------------------------------------------------------- */

template <int D, bool HALF> void PairSPHSolid::gradient_sums(int iifrom, int iito)
{
  using S = Slots<D>;
  constexpr int NA = S::NA;
  const int *type = pass_types();
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair;
  const int ntp1 = atom->ntypes + 1;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double *sums = sums_;
  const int stride = sums_width_;
  double *pair_dwr = pair_dwr_.data();    // dW/dr / r and j, reused by the momentum pass
  int *pair_j = pair_j_.data();
  char *pair_contact = pair_contact_.data();
  const SolidAtom *rec = solid_atoms_.data();
  const bool sph_rho = plan_.sph_rho, contact = plan_.contact, riemann = plan_.riemann;
  const bool failure = plan_.failure;
  const bool diffusion = plan_.stress_diffusion;
  // the last step's L of each atom (owned and ghosts) for the riemann reconstruction
  double *const *lastl = plan_.reconstruct ? state_rows() : nullptr;

  // the terms of one pair (i, j): i's same-side sums into gs, as and rhodot, its other
  // sums into the row si; j's into its row when jsum.  Returns 1 for a contact pair
  // in the estimates (and the forces).  The axis images of the axisymmetric mode call it
  // with an image in the role of i and jsum only.
  // vi: i's velocity (a local copy: the sums written here cannot alias it)
  auto pair_terms = [&](int i, int itype, const SolidAtom &ai, const double *vi, double *si,
                        double *gs, double *as, double &rhodot, int j, int jtype,
                        const SolidAtom &aj, const double *dx, double r, double dwr,
                        bool jsum) DSPH_INLINE -> char {
    char in_contact = 0;
    double dv[D];    // v_j - v_i
    for (int k = 0; k < D; ++k) dv[k] = aj.v[k] - vi[k];
    const double wi = aj.V * dwr, wj = ai.V * dwr;
    double *sj = sums + (size_t) j * stride;
    if (failure ? !rule_.contact(itype, jtype, ai.D, aj.D) : rule_.row(itype)[jtype]) {
      terms::add_gradient<D>(gs, as, wi, dv, dx);
      if (jsum) terms::add_gradient<D>(sj + S::G, sj + S::A, wj, dv, dx);
      if (diffusion) {
        // sigma_j - sigma_i (stress_scale: t is sigma / rho^2 in the standard form)
        const double sci = stress_scale(ai), scj = stress_scale(aj);
        double dsig[S::NA], mdx[D];
        for (int c = 0; c < S::NA; ++c) {
          const int v = terms::plane_component<D>(c);
          dsig[c] = aj.t[v] * scj - ai.t[v] * sci;
        }
        terms::add_stress_diffusion<D>(si + S::SLAP, si + S::SXR, si + S::SF, si + S::SGRAD,
                                       aj.V, dwr, dsig, dx);
        if (jsum) {
          for (int c = 0; c < S::NA; ++c) dsig[c] = -dsig[c];
          for (int k = 0; k < D; ++k) mdx[k] = -dx[k];
          terms::add_stress_diffusion<D>(sj + S::SLAP, sj + S::SXR, sj + S::SF, sj + S::SGRAD,
                                         ai.V, dwr, dsig, mdx);
        }
      }
    } else {
      terms::add_gradient<D>(si + S::GFAR, si + S::AFAR, wi, dv, dx);
      si[S::NFAR] += 1.0;
      if (jsum) {
        terms::add_gradient<D>(sj + S::GFAR, sj + S::AFAR, wj, dv, dx);
        sj[S::NFAR] += 1.0;
      }
      if (contact) {
        // the acoustic Riemann problem along e = (x_j - x_i)/r = -dx/r decides the
        // contact pairs of both interface models (riemann implies contact): t* < 0
        double e[D], ui = 0.0, uj = 0.0;
        for (int k = 0; k < D; ++k) {
          e[k] = -dx[k] / r;
          ui += vi[k] * e[k];
          uj += aj.v[k] * e[k];
        }
        if (lastl) {
          // (riemann) each side's normal velocity extrapolated to the pair midpoint with
          // its own velocity gradient of the last step, limited to the jump
          terms::limited_midpoint_states(
              ui, uj, terms::midpoint_increment<D>(lastl[i] + column(LAST_VELGRAD), e, dx, -0.5),
              terms::midpoint_increment<D>(lastl[j] + column(LAST_VELGRAD), e, dx, 0.5));
        }
        const terms::InterfaceState star = terms::riemann_interface(
            ai.Z, ui, terms::normal_component<D>(ai.t, e) * stress_scale(ai), aj.Z, uj,
            terms::normal_component<D>(aj.t, e) * stress_scale(aj));
        if (star.t < 0.0) {
          // in contact: v_j -> 2 v* - v_i for i (and v_i -> 2 v* - v_j for j), with v*
          // the Riemann velocity (normal part u*, tangential slip) or, for the contact
          // model, the impedance-weighted v* = (Z_i v_i + Z_j v_j)/(Z_i + Z_j)
          in_contact = 1;
          double dvi[D], dvj[D];
          if (riemann) {
            for (int k = 0; k < D; ++k) {
              dvi[k] = 2.0 * (star.u - ui) * e[k];
              dvj[k] = -2.0 * (star.u - uj) * e[k];
            }
          } else {
            terms::contact_mirror_increments<D>(ai.Z, aj.Z, dv, dvi, dvj);
          }
          terms::add_gradient<D>(si + S::GCON, si + S::ACON, wi, dvi, dx);
          if (jsum) terms::add_gradient<D>(sj + S::GCON, sj + S::ACON, wj, dvj, dx);
        }
      }
    }
    if (sph_rho) {
      // drho_i/dt = sum_j m_j v_ij . grad_i W (symmetric in i, j)
      rhodot += terms::continuity_term<D>(aj.m, dv, dx, dwr);
      if (jsum) sj[S::RHODOT] += terms::continuity_term<D>(ai.m, dv, dx, dwr);
    }
    return in_contact;
  };

  for (int ii = iifrom; ii < iito; ++ii) {
    const int i = ilist[ii];
    const int itype = type[i];
    const CubicSpline *kern = &kernels_[(size_t) itype * ntp1];
    const double *cutsqi = cutsq[itype];
    const SolidAtom &ai = rec[i];
    double xi[D], vi[D];
    for (int k = 0; k < D; ++k) {
      xi[k] = ai.x[k];
      vi[k] = ai.v[k];
    }
    double *si = sums + (size_t) i * stride;
    double gs[D * D] = {}, as[NA] = {};
    double rhodot = 0.0;
    size_t pairs = pair_offset_[ii];

    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const SolidAtom &aj = rec[j];
      double dx[D], rsq = 0.0;
      for (int k = 0; k < D; ++k) {
        dx[k] = xi[k] - aj.x[k];
        rsq += dx[k] * dx[k];
      }
      if (rsq >= cutsqi[jtype] || rsq == 0.0) continue;
      const double r = std::sqrt(rsq);
      const double dwr = kern[jtype].derivative(r) / r;    // grad_i W = dx * dwr
      pair_dwr[pairs] = dwr;
      pair_j[pairs] = j;
      pair_contact[pairs] = pair_terms(i, itype, ai, vi, si, gs, as, rhodot, j, jtype, aj, dx, r,
                                       dwr, HALF && (newton || j < nlocal));
      ++pairs;
    }
    for (int k = 0; k < D * D; ++k) si[S::G + k] += gs[k];
    for (int k = 0; k < NA; ++k) si[S::A + k] += as[k];
    si[S::RHODOT] += rhodot;
    pair_count_[ii] = (int) (pairs - pair_offset_[ii]);
  }

  // the axis images (axisymmetric mode, sph_axis.h): the image b' of atom b acts on its
  // target a as a neighbour; its own sums are dropped
  if (iifrom == 0 && !axis_.pairs.empty()) {
    std::vector<double> scratch((size_t) stride, 0.0);
    for (size_t e = 0; e < axis_.pairs.size(); ++e) {
      const int a = axis_.pairs[e].target, m = axis_.pairs[e].image;
      const int atype = type[a], mtype = type[m];
      const SolidAtom &am = rec[m], &aa = rec[a];
      double dx[D], rsq = 0.0;
      for (int k = 0; k < D; ++k) {
        dx[k] = am.x[k] - aa.x[k];
        rsq += dx[k] * dx[k];
      }
      const double r = std::sqrt(rsq);
      const double dwr = kernels_[(size_t) mtype * ntp1 + atype].derivative(r) / r;
      double gs[D * D], as[NA], rhodot = 0.0;
      axis_.contact[e] = pair_terms(m, mtype, am, am.v, scratch.data(), gs, as, rhodot, a, atype,
                                    aa, dx, r, dwr, true);
      axis_.dwr[e] = dwr;
    }
  }
}

/* ----------------------------------------------------------------------
   density_correction trace: div v = D tr(G)/tr(A) over the estimate's
   neighbours (CSPM: all, DSPH: same side + contact).  Exact for a linear
   velocity field whenever A is isotropic (inside a body, on a plane surface
   or interface, at lattice edges and corners), and bounded where A is
   ill-conditioned, since it divides by the mean eigenvalue, not the smallest.
------------------------------------------------------------------------- */

template <int D>
double PairSPHSolid::trace_divergence(const double *s, Estimate est, bool far) const
{
  using S = Slots<D>;
  double trg = 0.0, tra = 0.0;
  for (int k = 0; k < D; ++k) trg += s[S::G + k * D + k];
  for (int k = 0, m = 0; k < D; m += D - k, ++k) tra += s[S::A + m];
  if (far) {
    const int gs = est == EST_CSPM ? S::GFAR : S::GCON, as = est == EST_CSPM ? S::AFAR : S::ACON;
    for (int k = 0; k < D; ++k) trg += s[gs + k * D + k];
    for (int k = 0, m = 0; k < D; m += D - k, ++k) tra += s[as + m];
  }
  return tra > 0.0 ? D * trg / tra : 0.0;
}

namespace {
// L = G B with B = A^-1 (or its fallback, returned in inv: I for the uncorrected sum)
// bmax > 0 (corrected stress force): the bounded inverse, its largest eigenvalue in *lmax_b
template <int D>
inline void corrected(const double g[D][D], const double a[D][D], double rcond, double amin,
                      double bmax, double out[3][3], double inv[D][D], double *lmax_b,
                      int &status)
{
  *lmax_b = 1.0;
  // too incomplete a neighbourhood (a fragment, a particle leaving a surface):
  // the correction would amplify a few pair terms; keep the uncorrected sum
  double tr = 0.0;
  for (int k = 0; k < D; ++k) tr += a[k][k];
  if (tr < amin * D) {
    for (int r = 0; r < D; ++r)
      for (int c = 0; c < D; ++c) {
        out[r][c] = g[r][c];
        inv[r][c] = r == c ? 1.0 : 0.0;
      }
    status = CORRECTION_PSEUDO;
    return;
  }
  status = bmax > 0.0 ? scaled_inverse<D>(a, inv, rcond, bmax, lmax_b)
                      : invert_correction<D>(a, inv, rcond);
  for (int r = 0; r < D; ++r)
    for (int c = 0; c < D; ++c) {
      double sum = 0.0;
      for (int k = 0; k < D; ++k) sum += g[r][k] * inv[k][c];
      out[r][c] = sum;
    }
}

// unpack G (DxD) and the symmetric A of a slot pair
template <int D>
inline void get_ga(const double *s, int gslot, int aslot, double g[D][D], double a[D][D])
{
  for (int p = 0; p < D; ++p)
    for (int q = 0; q < D; ++q) g[p][q] = s[gslot + p * D + q];
  int k = 0;
  for (int p = 0; p < D; ++p)
    for (int q = p; q < D; ++q) a[p][q] = a[q][p] = s[aslot + k++];
}

// the estimates of L an atom can have: SPH, CSPM, DSPH (with the interface
// model's contact pairs) and DSPH over the same side alone
enum { L_SPH = 0, L_CSPM = 1, L_DSPH = 2, L_DSPH_SAME = 3, L_COUNT = 4 };
}    // namespace

/* ----------------------------------------------------------------------
   stress diffusion (stress_diffusion kappa): the stress rate
     dsigma_i/dt = kappa c_i h_i R_i,   R_i = lap_i - (grad sigma_i) . xr_i
   (sph_pair_terms.h, add_stress_diffusion) with grad sigma_i = (sum V dsigma grad W) A^-1
   over the same side, returned as the strain rate of the material's elastic moduli,
   so that it enters the density and the deviatoric stress as a strain would.
   Returns the factor of c_i in the time-step criterion, damped_step_factor(xi) with
   xi = gamma / (2 omega): omega_i = c_i lb / h_i the criterion's frequency (lb =
   lambda_max(B_i), 1 without the correction) and gamma = 3 kappa c h Gamma_i
   (diffusion_rate_bound).  The 3: the force evaluation sees the pressure of the
   predicted density rho(t) + dt drho/dt(t - dt), and a decay rate g on it,
   p(t+dt) = p(t) - g dt [p(t) + dt dp/dt(t - dt)], is stable for g dt < 2/3 (the root
   -1 of z^2 + (2 g dt - 1) z - g dt = 0), three times below forward Euler's 2
------------------------------------------------------------------------- */

template <int D>
double PairSPHSolid::stress_diffusion_strain(int i, const double *s, double lb, double e[3][3]) const
{
  using S = Slots<D>;
  double a[D][D], inv[D][D];
  terms::unpack_symmetric<D>(s + S::A, a);    // the same side's A
  if (invert_correction<D>(a, inv, opt_.rcond) != CORRECTION_OK) return 1.0;
  const int itype = atom->type[i];
  const Material &mat = materials_[itype];
  const double h = hpair_[(size_t) itype * (atom->ntypes + 1) + itype];
  const double rate = opt_.stress_diffusion * atoms_.c[i] * h;
  double sdot[S::NA];
  for (int c = 0; c < S::NA; ++c) {
    double r = s[S::SLAP + c];
    for (int q = 0; q < D; ++q) {
      double grad = 0.0;
      for (int k = 0; k < D; ++k) grad += s[S::SGRAD + c * D + k] * inv[k][q];
      r -= grad * s[S::SXR + q];
    }
    sdot[c] = rate * r;
  }
  const double M = atom->rho[i] * atoms_.c[i] * atoms_.c[i];
  terms::strain_rate_of_stress_rate<D>(sdot, M, mat.strength.G, e);

  double xu = 0.0;    // xr . A^-1 xr
  for (int k = 0; k < D; ++k)
    for (int q = 0; q < D; ++q) xu += s[S::SXR + k] * inv[k][q] * s[S::SXR + q];
  const double gamma = terms::diffusion_rate_bound(s[S::SF], xu);
  return terms::damped_step_factor(3.0 * opt_.stress_diffusion * h * h * gamma / (2.0 * lb));
}

/* ----------------------------------------------------------------------
   the estimates of L from the sums, on owned atoms: the strain-scheme L for
   the stress update, drho/dt, the CSPM/DSPH energy rate and B of the
   corrected stress force; returns the number of atoms whose correction
   matrix needed the fallback
------------------------------------------------------------------------- */

template <int D> double PairSPHSolid::gradient_finish(int iifrom, int iito)
{
  using S = Slots<D>;
  const double *rho = atom->rho;
  double *drho = atom->drho;
  double *desph = atom->desph;
  double **state = fix_state();
  const int *ilist = list->ilist;
  const Plan &pl = plan_;
  const Estimate sd = opt_.density, ss = opt_.strain, se = opt_.energy;
  // the strain rate of the riemann interface: DSPH over the same side only
  const int strain_l = (ss == EST_DSPH && !pl.strain_contact && pl.riemann) ? (int) L_DSPH_SAME : (int) ss;
  const bool need_same = strain_l == L_DSPH_SAME;
  const bool diffusion = pl.stress_diffusion;
  double **bmat = pl.correction ? atoms_.bmat : nullptr;
  const double bmax = pl.correction ? opt_.bmax : 0.0;
  double fallbacks = 0.0;

  for (int ii = iifrom; ii < iito; ++ii) {
    const int i = ilist[ii];
    const double *s = sums_row(i);
    const bool far = pl.any_contact && s[S::NFAR] > 0.0;
    // a failed atom (D >= 1; all its pairs are contact pairs) deforms with all its
    // neighbours: its DSPH estimates are the CSPM ones, so that its density follows
    // an opening crack instead of counting only the approaching pairs (a ratchet)
    const bool failed = pl.failure && far && state[i][column(DAMAGE)] >= 1.0;
    double gall[D][D], aall[D][D], gfar[D][D] = {}, afar[D][D] = {};
    get_ga<D>(s, S::G, S::A, gall, aall);
    if (far) get_ga<D>(s, S::GFAR, S::AFAR, gfar, afar);
    for (int p = 0; p < D; ++p)
      for (int q = 0; q < D; ++q) {
        gall[p][q] += gfar[p][q];
        aall[p][q] += afar[p][q];
      }

    // the estimates this step needs
    double L[L_COUNT][3][3] = {};
    int flag = 0;
    for (int p = 0; p < D; ++p)
      for (int q = 0; q < D; ++q) L[L_SPH][p][q] = gall[p][q];
    int status = CORRECTION_OK;
    double B[L_COUNT][D][D] = {};                    // the correction of each estimate
    double lb[L_COUNT] = {1.0, 1.0, 1.0, 1.0};       // their largest eigenvalues
    for (int k = 0; k < D; ++k) B[L_SPH][k][k] = 1.0;
    if (pl.need_cspm || (pl.need_dsph && (!far || failed))) {
      corrected<D>(gall, aall, opt_.rcond, opt_.amin, bmax, L[L_CSPM], B[L_CSPM], &lb[L_CSPM],
                   status);
      if (status != CORRECTION_OK) flag |= 1;
    }
    if (pl.need_dsph) {
      if (!far || failed) {
        std::memcpy(L[L_DSPH], L[L_CSPM], sizeof(L[L_DSPH]));
        std::memcpy(B[L_DSPH], B[L_CSPM], sizeof(B[L_DSPH]));
        lb[L_DSPH] = lb[L_CSPM];
        if (status != CORRECTION_OK) flag |= 2;
      } else {
        double g1[D][D], a1[D][D], gc[D][D], ac[D][D];
        get_ga<D>(s, S::G, S::A, g1, a1);
        if (need_same) {
          int st1 = CORRECTION_OK;
          double bb[D][D], lbs;
          // with the corrected force, the bounded inverse of its B: the deviatoric rate
          // and the force's same-side pairs then pair exactly, as away from the interface
          corrected<D>(g1, a1, opt_.rcond, opt_.amin, bmax, L[L_DSPH_SAME], bb, &lbs, st1);
          if (st1 != CORRECTION_OK) flag |= 2;
        }
        get_ga<D>(s, S::GCON, S::ACON, gc, ac);
        for (int p = 0; p < D; ++p)
          for (int q = 0; q < D; ++q) {
            g1[p][q] += gc[p][q];
            a1[p][q] += ac[p][q];
          }
        corrected<D>(g1, a1, opt_.rcond, opt_.amin, bmax, L[L_DSPH], B[L_DSPH], &lb[L_DSPH],
                     status);
        if (status != CORRECTION_OK) flag |= 2;
      }
      if (need_same && (!far || failed)) std::memcpy(L[L_DSPH_SAME], L[L_DSPH], sizeof(L[L_DSPH]));
    }
    if (flag) fallbacks += 1.0;
    // axisymmetric: the hoop rate L_thetatheta = v_r / r of every estimate
    if (pl.rz) {
      const double hoop = atom->vest[i][0] / atom->x[i][0];
      for (int k = 0; k < L_COUNT; ++k) L[k][2][2] = hoop;
    }
    double signal = 1.0;    // the factor of c in the time-step criterion
    if (bmat) {
      const int bc = pl.correction_of;
      double *b = bmat[i];
      for (int k = 0; k < 6; ++k) b[k] = 0.0;
      for (int p = 0; p < D; ++p)
        for (int q = p; q < D; ++q) b[voigt(p, q)] = 0.5 * (B[bc][p][q] + B[bc][q][p]);
      signal = lb[bc];
    }

    // the strain rate of the stress diffusion: what the strain and density updates add,
    // not the energy (the diffusion does no work: it moves stored energy into heat)
    double ediff[3][3] = {};
    double trdiff = 0.0;
    if (diffusion) {
      signal *= stress_diffusion_strain<D>(i, s, signal, ediff);
      for (int k = 0; k < D; ++k) trdiff += ediff[k][k];
    }
    if (atoms_.signal) atoms_.signal[i] = signal;

    // strain-scheme velocity gradient for the stress update (3x3, zero in z for 2D)
    double *Ls = state[i] + column(VELGRAD);
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) Ls[3 * p + q] = L[strain_l][p][q] + ediff[p][q];
    state[i][column(FLAG)] = flag;
    if (pl.vswitch) {
      const double *lv = &L[strain_l][0][0], ci = atoms_.c[i], hi = materials_[atom->type[i]].h;
      // axisymmetric: the 3D gradient (the r-z block and the hoop rate)
      atoms_.vswitch[i] = pl.rz
          ? (pl.vswitch == 1 ? terms::balsara_factor<3>(lv, ci, hi, pl.switch_eps)
                             : terms::compression_factor<3>(lv, ci, hi, pl.switch_eps))
          : (pl.vswitch == 1 ? terms::balsara_factor<D>(lv, ci, hi, pl.switch_eps)
                             : terms::compression_factor<D>(lv, ci, hi, pl.switch_eps));
    }

    // continuity: drho/dt = -rho tr(L) (CSPM/DSPH) or the SPH sum
    if (pl.continuity) {
      const double drho_before = drho[i];
      if (pl.sph_rho)
        drho[i] += s[S::RHODOT];
      else if (opt_.density_trace)
        drho[i] -= rho[i] * (trace_divergence<D>(s, failed ? EST_CSPM : sd, far) + (pl.rz ? L[sd][2][2] : 0.0));
      else {
        double tr = 0.0;    // (L_zz: the hoop rate of the axisymmetric mode, else 0)
        for (int k = 0; k < 3; ++k) tr += L[sd][k][k];
        drho[i] -= rho[i] * tr;
      }
      // a failed atom does not expand below rho0: the opening of a crack is not a
      // strain of the material (else the atoms of a debris cloud thin out without bound)
      if (failed && drho[i] < drho_before && rho[i] <= materials_[atom->type[i]].rho0)
        drho[i] = drho_before;
      drho[i] -= rho[i] * trdiff;
    }

    // energy, CSPM/DSPH form: de/dt = sigma : eps_dot / rho
    //   = -(p/rho) tr(L_e) + S : eps_dot_e / rho   with L_e from the energy estimate
    // (the SPH form is the pair sum of the momentum pass)
    if (pl.energy && se != EST_SPH) {
      double work = -atoms_.p[i] * (L[se][0][0] + L[se][1][1] + L[se][2][2]);
      if (pl.strength) {
        const double *Sd = state[i] + column(STRESS_DEV);
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) work += Sd[voigt(p, q)] * 0.5 * (L[se][p][q] + L[se][q][p]);
      }
      desph[i] += work / rho[i];
    }
  }
  return fallbacks;
}

/* ----------------------------------------------------------------------
   momentum (all neighbours, both materials), pair force on i
     F_ij = w_i w_j (t_i + t_j) . grad_i W_ij - m_i m_j Pi_ij grad_i W_ij = -F_ji
   with t = sigma/rho^2, w = m (standard form) or t = sigma, w = V (volume form):
   dv_i/dt = sum_j F_ij / m_i; with the corrected stress force, for the pairs of
   the estimate whose B it uses (same side; every pair for CSPM; the admitted
   contact pairs of the riemann interface)
     F_ij = w_i w_j (t_i B_i + t_j B_j) . grad_i W_ij.
   A contact pair transmits no tension (the clamp drops a stress force that
   pulls i towards j); a contact pair the riemann interface does not admit
   (opening) has no stress force at all.
   Energy (SPH form), m_i de_i/dt = sum_j E_i(ij) with the pair work of
   sph_pair_terms.h plus 1/2 m_i m_j Pi_ij v_ij . grad_i W_ij for each atom.
------------------------------------------------------------------------- */

template <int D, bool HALF> void PairSPHSolid::momentum_pass(int iifrom, int iito)
{
  double **f = atom->f;
  double *desph = atom->desph;
  const int *type = pass_types();
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair;
  const int ntp1 = atom->ntypes + 1;
  const int *ilist = list->ilist;
  const Plan &pl = plan_;
  const double alpha = opt_.alpha, beta = opt_.beta, eta2 = opt_.eta * opt_.eta;
  const int astress_n = opt_.astress_n;
  // E_i = -pe_form w_i w_j 2 out_i . v_ij: the pair work in the SPH energy form
  const double pe_form = (pl.sph_energy && pl.energy) ? 0.5 : 0.0;
  const double e_on = pl.energy ? 0.5 : 0.0;
  const double *pair_dwr = pair_dwr_.data();
  const int *pair_j = pair_j_.data();
  const char *pair_contact = pair_contact_.data();
  const SolidAtom *rec = solid_atoms_.data();
  const bool full_tensor = pl.strength || pl.astress;
  const bool corr = pl.correction, corr_all = pl.correction_of == EST_CSPM;
  const bool riemann = pl.riemann, clamp = pl.clamp, av = pl.viscosity, as = pl.astress;
  const bool failure = pl.failure;
  double **bmat = atoms_.bmat, **rstress = atoms_.rstress;
  const bool hg = pl.hourglass, limited = pl.limited_viscosity;
  const double alpha_hg = opt_.hourglass;
  double *const *state = pl.ghost_velgrad ? state_rows() : nullptr;
  const bool vsw = pl.vswitch > 0;
  const double *vswitch = atoms_.vswitch;

  // the force of one pair (i, j) onto fi and i's energy rate ei, and with jsum onto j;
  // tally: the pair's virial (not for the axis images)
  auto pair_force = [&](int i, int itype, const SolidAtom &ai, double *fi, double &ei, int j,
                        int jtype, const SolidAtom &aj, double dwr, bool in_contact, bool jsum,
                        bool tally) DSPH_INLINE {
    const bool same_side = failure ? !rule_.contact(itype, jtype, ai.D, aj.D) : rule_.row(itype)[jtype];
    const size_t ij = (size_t) itype * ntp1 + jtype;
    // v_ij of the viscosity (this step's velocity) and of the pair work (vw: see
    // repack_solid_atoms)
    double dx[D], vij[D], rsq = 0.0, vr = 0.0, vrw = 0.0;
    for (int k = 0; k < D; ++k) {
      dx[k] = ai.x[k] - aj.x[k];
      rsq += dx[k] * dx[k];
      vr += (ai.v[k] - aj.v[k]) * dx[k];
      vij[k] = ai.vw[k] - aj.vw[k];
      vrw += vij[k] * dx[k];
    }

    // the stress force, and the parts of it whose work goes to i and to j
    double fs[D] = {}, part_i[D], part_j[D];
    const bool admitted = same_side || !riemann || in_contact;
    const bool corr_pair = corr && admitted && (same_side || corr_all || riemann);
    if (corr_pair) {
      terms::corrected_stress_force<D>(ai.t, bmat[i], aj.t, bmat[j], dx, dwr, part_i, part_j);
      for (int k = 0; k < D; ++k) fs[k] = part_i[k] + part_j[k];
    } else if (admitted) {
      if (full_tensor)
        terms::stress_force<D>(ai.t, aj.t, dx, dwr, fs);
      else
        terms::pressure_force<D>(ai.t[0], aj.t[0], dx, dwr, fs);
      for (int k = 0; k < D; ++k) part_i[k] = part_j[k] = 0.5 * fs[k];
    } else {
      for (int k = 0; k < D; ++k) part_i[k] = part_j[k] = 0.0;
    }
    if (as && admitted) {
      // with the corrected force the artificial stress's work is shared half and half
      const double fr = kernels_[ij].value(std::sqrt(rsq)) * inv_wdp_[ij];
      double fn = fr;
      for (int k = 1; k < astress_n; ++k) fn *= fr;
      double fa[D];
      terms::artificial_stress_force<D>(rstress[i], rstress[j], fn, dx, dwr, fa);
      for (int k = 0; k < D; ++k) {
        fs[k] += fa[k];
        part_i[k] += 0.5 * fa[k];
        part_j[k] += 0.5 * fa[k];
      }
    }
    if (clamp && !same_side && terms::pulls_together<D>(fs, dx))
      for (int k = 0; k < D; ++k) fs[k] = part_i[k] = part_j[k] = 0.0;

    const double ww = ai.w * aj.w, mm = ai.m * aj.m, hij = hpair_[ij];
    // the viscosity's approach velocity: the limited reconstructed jump between same-side
    // atoms (limited), the whole jump otherwise
    const double vr_av = (limited && same_side)
        ? terms::limited_approach_velocity<D>(vr, state[i] + column(VELGRAD),
                                              state[j] + column(VELGRAD), dx)
        : vr;
    const double fsw = vsw ? 0.5 * (vswitch[i] + vswitch[j]) : 1.0;
    const double visc = av ? fsw * terms::monaghan_pi(vr_av, rsq, hij, eta2, alpha, beta,
                                                      0.5 * (ai.c + aj.c), 0.5 * (ai.rho + aj.rho))
                           : 0.0;
    // the hourglass viscosity: same-side pairs, on what a linear field does not explain
    const double vhg = (hg && same_side)
        ? terms::hourglass_pi(terms::reconstruction_residual<D>(vr, state[i] + column(VELGRAD),
                                                                state[j] + column(VELGRAD), dx),
                              rsq, hij, eta2, alpha_hg, 0.5 * (ai.c + aj.c),
                              0.5 * (ai.rho + aj.rho))
        : 0.0;
    const double fv = mm * (visc + vhg) * dwr;
    double fij[D];
    for (int k = 0; k < D; ++k) fij[k] = ww * fs[k] - fv * dx[k];
    if (tally && vflag_either) tally_virial(i, j, fij, dx, D);
    const double ev = e_on * fv * vrw;
    for (int k = 0; k < D; ++k) fi[k] += fij[k];
    ei += -pe_form * ww * 2.0 * terms::work<D>(part_i, vij) + ev;
    if (jsum) {
      for (int k = 0; k < D; ++k) f[j][k] -= fij[k];
      desph[j] += (-pe_form * ww * 2.0 * terms::work<D>(part_j, vij) + ev) * aj.im;
    }
  };

  for (int ii = iifrom; ii < iito; ++ii) {
    const int i = ilist[ii];
    const int itype = type[i];
    const SolidAtom &ai = rec[i];
    double fi[D] = {};
    double ei = 0.0;
    // the pairs within the cutoff, from the gradient pass
    const size_t pfirst = pair_offset_[ii], plast = pfirst + pair_count_[ii];
    for (size_t pp = pfirst; pp < plast; ++pp) {
      const int j = pair_j[pp];
      pair_force(i, itype, ai, fi, ei, j, type[j], rec[j], pair_dwr[pp], pair_contact[pp] != 0,
                 HALF && (newton || j < nlocal), true);
    }
    if (pl.rz) {
      // the hoop stress: f_r = -V sigma_thetatheta / r, V = m/rho, t_zz = r sigma_thetatheta;
      // its work goes to i (the SPH energy form)
      const double r = ai.x[0];
      const double fh = -atoms_.mass[i] / ai.rho * ai.t[2] / (r * r);
      fi[0] += fh;
      ei += -2.0 * pe_form * fh * ai.vw[0];
    }
    for (int k = 0; k < D; ++k) f[i][k] += fi[k];
    desph[i] += ei * ai.im;
  }

  // the axis images (axisymmetric mode): image m acts on its target a, as the j of the pair
  if (iifrom == 0) {
    for (size_t e = 0; e < axis_.pairs.size(); ++e) {
      const int a = axis_.pairs[e].target, m = axis_.pairs[e].image;
      double fm[D] = {}, em = 0.0;
      pair_force(m, type[m], rec[m], fm, em, a, type[a], rec[a], axis_.dwr[e], axis_.contact[e] != 0,
                 true, false);
    }
  }
}

/* ----------------------------------------------------------------------
   fused pass of a fluid (no strength, no artificial stress, SPH or summation
   density, SPH energy form): the pressure and viscosity force, the SPH energy
   rate and the SPH continuity rate of the momentum pass's equations, over the
   neighbour list once, reading each neighbour's packed record.  With a half
   list the j terms go to f, desph and drho of j; LAMMPS's reverse
   communication of atom_style sph brings the ghosts' ones to their owners.
   The velocity gradient is not needed: the state's L is 0.
------------------------------------------------------------------------- */

template <int D, bool HALF> void PairSPHSolid::fluid_pass(int iifrom, int iito)
{
  double **f = atom->f;
  double *drho = atom->drho;
  double *desph = atom->desph;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair;
  const int ntp1 = atom->ntypes + 1;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const FluidAtom *rec = fluid_atoms_.data();
  const double alpha = opt_.alpha, beta = opt_.beta, eta2 = opt_.eta * opt_.eta;
  const double e_half = plan_.energy ? 0.5 : 0.0;    // fused: the SPH energy form
  const bool av = plan_.viscosity, clamp = plan_.clamp, sph_rho = plan_.sph_rho;

  for (int ii = iifrom; ii < iito; ++ii) {
    const int i = ilist[ii];
    const int itype = type[i];
    const char *same = rule_.row(itype);
    const CubicSpline *kern = &kernels_[(size_t) itype * ntp1];
    const double *hrow = &hpair_[(size_t) itype * ntp1];
    const double *cutsqi = cutsq[itype];
    const FluidAtom &ai = rec[i];
    double fi[D] = {};
    double ei = 0.0, rhodot = 0.0;

    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const FluidAtom &aj = rec[j];
      double dx[D], rsq = 0.0, vr = 0.0;
      for (int k = 0; k < D; ++k) {
        dx[k] = ai.x[k] - aj.x[k];
        rsq += dx[k] * dx[k];
      }
      if (rsq >= cutsqi[jtype] || rsq == 0.0) continue;
      for (int k = 0; k < D; ++k) vr += (ai.v[k] - aj.v[k]) * dx[k];
      const double r = std::sqrt(rsq);
      const double dwr = kern[jtype].derivative(r) / r;    // grad_i W = dx * dwr

      // pressure term (t_i + t_j) grad W, t = -p/rho^2 (standard) or -p (volume)
      double tt = (ai.t + aj.t) * dwr;
      // the clamp: a contact pair transmits no tension (tt < 0 pulls i to j)
      if (clamp && !same[jtype] && tt < 0.0) tt = 0.0;

      const double fv = av ? ai.m * aj.m * dwr *
              terms::monaghan_pi(vr, rsq, hrow[jtype], eta2, alpha, beta, 0.5 * (ai.c + aj.c),
                                 0.5 * (ai.rho + aj.rho))
                           : 0.0;
      const double fscal = ai.w * aj.w * tt - fv;    // F_ij = fscal dx
      if (vflag_either) tally_virial(i, j, fscal, dx, D);
      // E_ij = -1/2 ww (t_i + t_j) : (v_ij grad W) + 1/2 m_i m_j Pi v_ij . grad W
      const double eij = e_half * (fv - ai.w * aj.w * tt) * vr;
      for (int k = 0; k < D; ++k) fi[k] += fscal * dx[k];
      ei += eij;
      if (sph_rho) rhodot += aj.m * vr * dwr;    // drho_i/dt = sum_j m_j v_ij . grad_i W
      if (HALF && (newton || j < nlocal)) {
        for (int k = 0; k < D; ++k) f[j][k] -= fscal * dx[k];
        desph[j] += eij * aj.im;
        if (sph_rho) drho[j] += ai.m * vr * dwr;
      }
    }

    for (int k = 0; k < D; ++k) f[i][k] += fi[k];
    desph[i] += ei * ai.im;
    if (sph_rho) drho[i] += rhodot;
  }
}

/* ----------------------------------------------------------------------
   the instantiations select_for() takes: dimension x list kind
------------------------------------------------------------------------- */

#define SPH_SOLID_PASSES(D, HALF)                                             \
  template void PairSPHSolid::density_sums<D, HALF>(int, int);              \
  template void PairSPHSolid::gradient_sums<D, HALF>(int, int);             \
  template void PairSPHSolid::momentum_pass<D, HALF>(int, int);             \
  template void PairSPHSolid::fluid_pass<D, HALF>(int, int);
SPH_SOLID_PASSES(1, true)
SPH_SOLID_PASSES(1, false)
SPH_SOLID_PASSES(2, true)
SPH_SOLID_PASSES(2, false)
SPH_SOLID_PASSES(3, true)
SPH_SOLID_PASSES(3, false)
template double PairSPHSolid::gradient_finish<1>(int, int);
template double PairSPHSolid::gradient_finish<2>(int, int);
template double PairSPHSolid::gradient_finish<3>(int, int);
