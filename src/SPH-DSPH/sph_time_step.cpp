/* ----------------------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
   The stability criterion of the time step (sph_time_step.h).
------------------------------------------------------------------------- */

#include "sph_time_step.h"

#include "atom.h"
#include "lammps.h"
#include "pair_sph_solid.h"

#include <climits>
#include <cmath>
#include <limits>

namespace LAMMPS_NS {
namespace SPHDSPH {

StepCriteria step_criteria(LAMMPS *lmp, const PairSPHSolid &pair, int groupbit)
{
  Atom *atom = lmp->atom;
  double **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  const double *c = pair.sound_speed();
  const double *cscale = pair.signal_scale();    // corrected momentum: c B_max
  const double big = std::numeric_limits<double>::max();
  struct {
    double value;
    int tag;
  } local[2] = {{big, INT_MAX}, {big, INT_MAX}}, global[2];
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double h = pair.smoothing_length(type[i]);
    const double speed = std::sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
    const double m = rmass ? rmass[i] : mass[type[i]];
    const double acc = std::sqrt(f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]) / m;
    const double ci = c ? (cscale ? c[i] * cscale[i] : c[i]) : 0.0;
    const double d[2] = {c ? h / (ci + speed) : big, acc > 0.0 ? std::sqrt(h / acc) : big};
    const int tag = (int) atom->tag[i];
    for (int k = 0; k < 2; ++k)
      if (d[k] < local[k].value || (d[k] == local[k].value && tag < local[k].tag)) {
        local[k].value = d[k];
        local[k].tag = tag;
      }
  }
  MPI_Allreduce(local, global, 2, MPI_DOUBLE_INT, MPI_MINLOC, lmp->world);
  StepCriteria crit;
  crit.cfl = global[0].value;
  crit.acc = global[1].value;
  crit.tag_cfl = global[0].value < big ? global[0].tag : 0;
  crit.tag_acc = global[1].value < big ? global[1].tag : 0;
  return crit;
}

StableStep stable_step(const StepCriteria &crit, const StepFactors &factors)
{
  StableStep step;
  step.dt_cfl = factors.cfl * crit.cfl;
  step.dt_acc = factors.accel * crit.acc;
  step.tag = step.dt_cfl <= step.dt_acc ? crit.tag_cfl : crit.tag_acc;
  step.dt = std::fmin(step.dt_cfl, step.dt_acc);
  return step;
}

}    // namespace SPHDSPH
}    // namespace LAMMPS_NS
