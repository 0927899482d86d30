/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
   The stability criterion of the time step, in one place: fix sph/solid/dt
   adapts the time step with it, fix sph/solid checks a fixed time step against it.

     dt = min( C_cfl min_i h_i / (c_i + |v_i|),  C_a min_i sqrt(h_i / |a_i|) )

   c_i the pair style's sound speed times its signal_scale() (lambda_max(B) of the
   corrected forces, the factor of the stress diffusion).  Equations:
   doc/fix_sph_solid_dt.rst.  This file depends on the pair style only; neither
   fix includes the other.
------------------------------------------------------------------------- */

#ifndef LMP_SPH_TIME_STEP_H
#define LMP_SPH_TIME_STEP_H

namespace LAMMPS_NS {
class LAMMPS;
class PairSPHSolid;
namespace SPHDSPH {

// the safety factors C_cfl and C_a of the two criteria
struct StepFactors {
  double cfl, accel;
};
// fix sph/solid/dt: the defaults of its cfl and accel keywords
inline constexpr StepFactors ADAPTIVE_STEP_FACTORS = {0.3, 0.25};
// fix sph/solid: a fixed time step above this estimate is reported with a warning
inline constexpr StepFactors FIXED_STEP_CHECK_FACTORS = {0.5, 0.5};

// the two criteria of the current state, without safety factors:
// min_i h_i / (c_i + |v_i|) and min_i sqrt(h_i / |a_i|) over the group (all ranks),
// each with the atom that attains it (the smallest ID on a tie, so that it depends
// neither on the order of the atoms nor on the ranks; 0 if no atom limits it)
struct StepCriteria {
  double cfl, acc;
  int tag_cfl, tag_acc;
};

// the stable time step of some criteria and safety factors: the smaller of the
// two limits, each limit, and the atom that sets the time step
struct StableStep {
  double dt, dt_cfl, dt_acc;
  int tag;
};

// collective: every rank of the world calls it
StepCriteria step_criteria(LAMMPS *lmp, const PairSPHSolid &pair, int groupbit);

StableStep stable_step(const StepCriteria &crit, const StepFactors &factors);

}    // namespace SPHDSPH
}    // namespace LAMMPS_NS

#endif
