/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/solid/dt,FixSPHSolidDt);
// clang-format on
#else

#ifndef LMP_FIX_SPH_SOLID_DT_H
#define LMP_FIX_SPH_SOLID_DT_H

#include "fix.h"
#include "sph_time_step.h"

namespace LAMMPS_NS {

class FixSPHSolidDt : public Fix {
 public:
  FixSPHSolidDt(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  double cfl_, cacc_, dtmin_, dtmax_;
  double dtmin_ratio_;    // stop when dt < dtmin_ratio * the first dt of the run
  double dt_first_;
  double egrowth_;    // stop when K + sum m e exceeds its start by egrowth |start| (0: off)
  double energy0_;
  struct Energies {
    double total, kinetic;    // K + sum m e, K
  };
  Energies total_energy(int *fastest_tag, double *fastest_speed) const;
  double dt_cfl_, dt_acc_;
  int limiting_;
  // the criteria of the force evaluation of step crit_step_ (-1: none), taken at
  // the end of that step: a run that continues from there takes its first step
  // from them, as the unbroken run did
  SPHDSPH::StepCriteria crit_;
  bigint crit_step_;
  class PairSPHSolid *pair_;
  Fix *integrator_;    // fix sph/solid, read through its extract() only
  bool integrator_carries_rates() const;
  void choose(bool first);
};

}    // namespace LAMMPS_NS

#endif
#endif
