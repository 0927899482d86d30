/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/solid,FixSPHSolid);
// clang-format on
#else

#ifndef LMP_FIX_SPH_SOLID_H
#define LMP_FIX_SPH_SOLID_H

#include "fix.h"
#include "sph_material.h"

#include <string>

namespace LAMMPS_NS {

class PairSPHSolid;

class FixSPHSolid : public Fix {
 public:
  FixSPHSolid(class LAMMPS *, int, char **);
  ~FixSPHSolid() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void initial_integrate(int) override;
  void pre_reverse(int, int) override;
  void final_integrate() override;
  void reset_dt() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;
  double compute_vector(int) override;
  void *extract(const char *, int &) override;

  double **state() { return state_; }
  void communicate_stress();
  // the state at t + dt from this step's velocity gradient (between the pair style's
  // estimates and its forces, in pre_force), and its ghosts' copies
  void advance_state();
  void communicate_state();

 private:
  double **state_;
  void step_estimates(bool advance);    // pre_force: the pair's estimates, the state update
  double dtv_, dtf_;
  bool carry_;
  bool motion_;    // false: x and v are left to another integrator (e.g. fix nve)
  double rhomin_;          // ERROR below rhomin * rho0
  double fallback_warn_;   // WARNING when this fraction of atoms uses a fallback
  bool warned_fallback_;
  bigint rates_step_;    // step at which the saved rates are valid (-1 if none)
  PairSPHSolid *pair_;
  double yield_ratio_last_, yield_ratio_run_;
  bool forward_last_l_ = false;    // forward comm: with S, the last step's L (reconstruction)
  bool forward_rho_;        // forward comm: S, rho and vpred (communicate_state) or S alone
  bool restore_pending_;    // a carried run: restore the saved rates at its first step
  bool forward_vpred_ = true;    // communicate_state: also the predicted velocity
  // the SPH energy form on the leapfrog: the pair loop books the pair work at v_half,
  // this fix the atoms' own kicks (P in pre_reverse, the rest in the integrate steps)
  bool books_kick_work() const;
  void plastic_stage(const SPHDSPH::Material &mat, double *st, double rho, double e, double rate);
  void damage_stage(const SPHDSPH::Material &mat, int i, double rho, double e, double rate,
                    bool predictor);
  void assign_flaws();
  void save_rates();
  void restore_rates();
  void check_fallbacks();
  void check_start_state();    // ERROR naming an atom whose state cannot start a run
  void error_all_from_owner(tagint first, const std::string &msg);
};

}    // namespace LAMMPS_NS

#endif
#endif
