/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
   The interface rule: how two neighbours couple, asked by every pass of
   pair_style sph/solid and by compute sph/interp.  No other place tests
   atom types for DSPH.

   Side membership is keyed on atom type: j is on the same side as i (in
   Omega_1(i)) when type(j) == type(i) or the type pair was declared
   continuous (a bonded interface); otherwise the pair is a contact pair
   (j in Omega_2(i)).  Which sums a neighbour enters, per estimate:
     SPH, CSPM   every neighbour (Omega)
     DSPH        Omega_1, plus the contact pairs the interface model admits
                 with their interface velocity (contact: pairs in
                 compression, mirrored about the impedance-weighted
                 velocity; riemann: pairs in compression, acoustic Riemann
                 velocity; paper: none), for the density and the strain rate
   Details: src/SPH-DSPH/README.md, doc/pair_sph_solid.rst.
------------------------------------------------------------------------- */

#ifndef LMP_SPH_INTERFACE_H
#define LMP_SPH_INTERFACE_H

#include <vector>

namespace LAMMPS_NS {
namespace SPHDSPH {

// the three estimates of a field and its gradient
enum Estimate { EST_SPH = 0, EST_CSPM = 1, EST_DSPH = 2 };

// how a discontinuous (contact) pair couples in the DSPH estimates and the forces
enum class InterfaceModel {
  PAPER,      // the source paper: one-sided estimates, forces over all pairs (tension too)
  CONTACT,    // pairs in compression, mirrored about the impedance-weighted velocity; no tension
  RIEMANN     // pairs in compression with the acoustic Riemann velocity; no tension
};

class InterfaceRule {
 public:
  void resize(int ntypes)
  {
    n_ = ntypes;
    same_.assign((size_t) (n_ + 1) * (n_ + 1), 0);
    for (int i = 1; i <= n_; ++i) same_[index(i, i)] = 1;
  }
  // a bonded (continuous) interface: the two types are one body for the estimates
  void set_continuous(int i, int j, bool flag)
  {
    if (i == j) return;
    same_[index(i, j)] = same_[index(j, i)] = flag ? 1 : 0;
  }
  bool same_side(int itype, int jtype) const { return same_[index(itype, jtype)] != 0; }
  // row of same_side(itype, .) for inner loops (1 same side, 0 contact pair)
  const char *row(int itype) const { return same_.data() + (size_t) itype * (n_ + 1); }
  bool bonded(int itype, int jtype) const { return itype != jtype && same_side(itype, jtype); }
  // with failure: a contact pair across types, or across a crack, i.e. when
  // either atom is fully damaged (D >= 1), so that fragments separate
  bool contact(int itype, int jtype, double damage_i, double damage_j) const
  {
    return !same_side(itype, jtype) || damage_i >= 1.0 || damage_j >= 1.0;
  }
  // some pair of types is a contact pair: the passes need the far-side sums
  bool any_contact() const
  {
    for (int i = 1; i <= n_; ++i)
      for (int j = 1; j <= n_; ++j)
        if (!same_side(i, j)) return true;
    return false;
  }
  int ntypes() const { return n_; }

  // does a neighbour on side `same` enter the sums of estimate est (without the
  // contact-pair terms of the interface model, which the passes add apart)
  static bool in_estimate(Estimate est, bool same) { return same || est != EST_DSPH; }

 private:
  size_t index(int i, int j) const { return (size_t) i * (n_ + 1) + j; }
  int n_ = 0;
  std::vector<char> same_;
};

}    // namespace SPHDSPH
}    // namespace LAMMPS_NS

#endif
