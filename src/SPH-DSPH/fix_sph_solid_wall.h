/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/solid/wall,FixSPHSolidWall);
// clang-format on
#else

#ifndef LMP_FIX_SPH_SOLID_WALL_H
#define LMP_FIX_SPH_SOLID_WALL_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixSPHSolidWall : public Fix {
 public:
  FixSPHSolidWall(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override {}
  void post_force(int) override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  // the force of a penalty wall on one atom at distance d from the wall
  // (d < delta): normal f_n = K (delta - d), and the Coulomb friction against the
  // tangential velocity vt (magnitude |vt|), at most mu f_n and at most what
  // stops m |vt| in one step dt
  static double normal_force(double K, double delta, double d) { return K * (delta - d); }
  static double friction_force(double mu, double fn, double mass, double vt, double dt)
  {
    const double stop = mass * vt / dt;
    const double slide = mu * fn;
    return stop < slide ? stop : slide;
  }

 private:
  int axis_, side_;         // wall normal: axis 0/1/2, side +1 (lo wall) or -1 (hi wall)
  double coord_;            // wall position
  double stiffness_, delta_, mu_;
  bool per_mass_;           // stiffness/mass: the spring is stiffness_ times the atom's mass
  double energy_local_, normal_local_;
  double friction_work_;    // energy dissipated by friction since the wall was defined
  bigint last_step_;
  // this step's friction force on each local atom (3 per atom) and the step's dt: its
  // work at the full-step velocity, the kinetic energy the kicks take (end_of_step)
  std::vector<double> friction_;
  double friction_dt_ = 0.0;
  bool friction_pending_ = false;
};

}    // namespace LAMMPS_NS

#endif
#endif
