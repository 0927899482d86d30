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

  // the two stability criteria of the current state, without safety factors:
  // min_i h_i / (c_i + |v_i|) and min_i sqrt(h_i / |a_i|) over the group (all
  // ranks), each with the atom that attains it (the smallest ID on a tie)
  struct Criteria {
    double cfl, acc;
    int tag_cfl, tag_acc;
  };
  static Criteria criteria(class LAMMPS *lmp, class PairSPHSolid *pair, int groupbit);

  // the stable time step of the current state: CFL and acceleration criteria,
  // min over atoms, times the safety factors (all ranks)
  static double stable_dt(class LAMMPS *lmp, class PairSPHSolid *pair, int groupbit, double cfl,
                          double cacc, double *dt_cfl, double *dt_acc, int *limiting_tag);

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
  Criteria crit_;
  bigint crit_step_;
  class PairSPHSolid *pair_;
  class FixSPHSolid *integrator_;
  void choose(bool first);
};

}    // namespace LAMMPS_NS

#endif
#endif
