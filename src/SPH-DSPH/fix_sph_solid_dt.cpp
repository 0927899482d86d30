/* ----------------------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.

   fix sph/solid/dt: adaptive time step for pair sph/solid
     dt = min( C_cfl min_i h_i / (c_i + |v_i|),  C_a min_i sqrt(h_i / |a_i|),  dtmax )
   with c_i the longitudinal sound speed (c^2 = dp/drho + 4G/(3 rho)) times the pair
   style's signal_scale() (lambda_max(B) of the corrected forces, the damped-leapfrog
   factor of the stress diffusion: doc/fix_sph_solid_dt.rst), the criterion of
   sph_time_step.h (which fix sph/solid also checks a fixed time step against); the run
   stops with an error if dt falls below dtmin.  Simulated time stays correct
   (update->atime) and is kept in restart files by LAMMPS.

   The criteria are taken from the force evaluation of each step, at its end.  A
   run that continues from the last step (a second run, run N upto, a restart
   file written there) takes its first step from the criteria of that step,
   remembered (and written to the restart file) for this purpose, and not from
   the set-up force evaluation: that one is made at the corrected state of the
   step, the step's own at the predicted state, so their sound speeds differ in
   the last digits and the continued run would drift away from the unbroken one.
------------------------------------------------------------------------- */

#include "fix_sph_solid_dt.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "output.h"
#include "pair_sph_solid.h"
#include "update.h"
#include "utils.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace SPHDSPH;

static constexpr const char *STYLE = "Fix sph/solid/dt";

FixSPHSolidDt::FixSPHSolidDt(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), cfl_(ADAPTIVE_STEP_FACTORS.cfl), cacc_(ADAPTIVE_STEP_FACTORS.accel),
    dtmin_(0.0), dtmax_(0.0), dtmin_ratio_(1.0e-3),
    dt_first_(0.0), egrowth_(0.0), energy0_(0.0), dt_cfl_(0.0), dt_acc_(0.0), limiting_(0),
    crit_{0.0, 0.0, 0, 0}, crit_step_(-1), pair_(nullptr), integrator_(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 2 > narg) error->all(FLERR, "{}: keyword {} needs a value", STYLE, key);
    const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (key == "cfl") {
      if (!(v > 0.0 && v <= 1.0)) error->all(FLERR, "{}: cfl must be in (0,1], got {}", STYLE, v);
      cfl_ = v;
    } else if (key == "accel") {
      if (!(v > 0.0 && v <= 1.0)) error->all(FLERR, "{}: accel must be in (0,1], got {}", STYLE, v);
      cacc_ = v;
    } else if (key == "dtmin") {
      if (v < 0.0) error->all(FLERR, "{}: dtmin must be >= 0, got {}", STYLE, v);
      dtmin_ = v;
    } else if (key == "dtmax") {
      if (!(v > 0.0)) error->all(FLERR, "{}: dtmax must be > 0, got {}", STYLE, v);
      dtmax_ = v;
    } else if (key == "dtmin/ratio") {
      if (!(v >= 0.0 && v < 1.0))
        error->all(FLERR, "{}: dtmin/ratio must be in [0,1), got {}", STYLE, v);
      dtmin_ratio_ = v;
    } else if (key == "energy/growth") {
      if (!(v >= 0.0))
        error->all(FLERR, "{}: energy/growth must be >= 0 (0: off), got {}", STYLE, v);
      egrowth_ = v;
    } else {
      error->all(FLERR,
                 "{}: unknown keyword '{}'; expected cfl, accel, dtmin, dtmin/ratio, dtmax or "
                 "energy/growth",
                 STYLE, key);
    }
    iarg += 2;
  }
  if (dtmax_ > 0.0 && dtmin_ > dtmax_)
    error->all(FLERR, "{}: dtmin {} is larger than dtmax {}", STYLE, dtmin_, dtmax_);
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 3;
  extscalar = 0;
  extvector = 0;
  global_freq = 1;
  restart_global = 1;
}

int FixSPHSolidDt::setmask()
{
  return END_OF_STEP;
}

void FixSPHSolidDt::init()
{
  pair_ = PairSPHSolid::find(force);
  if (!pair_) error->all(FLERR, "{} requires pair_style sph/solid (or sph/solid/omp)", STYLE);
  const auto integrators = modify->get_fix_by_style("^sph/solid$");
  if (integrators.empty()) error->all(FLERR, "{} requires fix sph/solid", STYLE);
  integrator_ = integrators.front();
}

/* ----------------------------------------------------------------------
   whether fix sph/solid replaces the set-up rates by the ones it saved at this
   step: it publishes that step through extract("rates_step") (null with carry no)
------------------------------------------------------------------------- */

bool FixSPHSolidDt::integrator_carries_rates() const
{
  int dim = -1;
  const auto *step = (const bigint *) integrator_->extract("rates_step", dim);
  return step && dim == 0 && *step == update->ntimestep;
}

/* ----------------------------------------------------------------------
   a run that starts at the step whose criteria were taken at its end, while fix
   sph/solid carries the rates of that step, continues as the unbroken run: same
   criteria, same first step of the run (dtmin/ratio), same reference energy
   (energy/growth).  Any other run starts afresh from the set-up evaluation.
------------------------------------------------------------------------- */

void FixSPHSolidDt::setup(int)
{
  const bigint step = update->ntimestep;
  if (!(crit_step_ == step && integrator_carries_rates())) {
    crit_ = step_criteria(lmp, *pair_, groupbit);
    crit_step_ = -1;    // not an end-of-step evaluation
    dt_first_ = 0.0;
    int tag;
    double speed;
    energy0_ = total_energy(&tag, &speed).total;
  }
  choose(true);
}

void FixSPHSolidDt::end_of_step()
{
  crit_ = step_criteria(lmp, *pair_, groupbit);
  crit_step_ = update->ntimestep;
  choose(false);
  if (egrowth_ <= 0.0) return;
  // a closed system keeps K + sum m e; unbounded growth is a blow-up in progress that
  // the other guard rails may miss (particles flying apart keep rho and dt sane).
  // With the pair-work energy of fix sph/solid, K + sum m e is kept to round-off even
  // then: the internal energy pays for the kinetic one, so K is tested too (it cannot
  // exceed the total while e >= 0)
  int tag;
  double speed;
  const Energies en = total_energy(&tag, &speed);
  const double limit = energy0_ + egrowth_ * std::fabs(energy0_);
  if (!(en.total <= limit && en.kinetic <= limit))
    error->all(FLERR,
               "{}: step {}: the {} energy of the group is {}, more than energy/growth {} "
               "times |{}| above the total energy K + sum m e at the start of the run (fastest "
               "atom {}, speed {}); the run is unstable: raise the viscosity, enable artificial "
               "stress (tension), or raise energy/growth if work is done on the system",
               STYLE, update->ntimestep, en.total <= limit ? "kinetic" : "total K + sum m e",
               en.total <= limit ? en.kinetic : en.total, egrowth_, energy0_, tag, speed);
}

/* ----------------------------------------------------------------------
   K + sum m e over the group (all ranks), and the fastest atom
------------------------------------------------------------------------- */

FixSPHSolidDt::Energies FixSPHSolidDt::total_energy(int *fastest_tag,
                                                    double *fastest_speed) const
{
  double **v = atom->v;
  const double *e = atom->esph;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  double local[2] = {0.0, 0.0}, vmax2 = 0.0;    // K + sum m e, K
  int tag = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    const double v2 = v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2];
    local[0] += m * (0.5 * v2 + e[i]);
    local[1] += 0.5 * m * v2;
    if (v2 > vmax2) {
      vmax2 = v2;
      tag = (int) atom->tag[i];
    }
  }
  double energy[2];
  MPI_Allreduce(local, energy, 2, MPI_DOUBLE, MPI_SUM, world);
  struct {
    double value;
    int rank;
  } mine = {vmax2, comm->me}, best;
  MPI_Allreduce(&mine, &best, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  MPI_Bcast(&tag, 1, MPI_INT, best.rank, world);
  *fastest_tag = tag;
  *fastest_speed = std::sqrt(best.value);
  return {energy[0], energy[1]};
}

/* ----------------------------------------------------------------------
   the time step from the criteria crit_ and this fix's keywords
------------------------------------------------------------------------- */

void FixSPHSolidDt::choose(bool first)
{
  const StableStep stable = stable_step(crit_, {cfl_, cacc_});
  dt_cfl_ = stable.dt_cfl;
  dt_acc_ = stable.dt_acc;
  limiting_ = stable.tag;
  double dt = stable.dt;
  if (dtmax_ > 0.0 && dt > dtmax_) dt = dtmax_;
  if (!(dt >= dtmin_) || !std::isfinite(dt) || !(dt > 0.0))
    error->all(FLERR,
               "{}: step {}: the stable time step {} (CFL {}, acceleration {}, set by atom {}) "
               "fell below dtmin {}; the run is unstable or the material too stiff for this "
               "resolution: check the particle state, raise the viscosity or lower dtmin",
               STYLE, update->ntimestep, dt, dt_cfl_, dt_acc_, limiting_, dtmin_);
  // a collapse of the time step by orders of magnitude is a blow-up in progress
  // (velocities growing without bound keep the motion per step small)
  if (dt_first_ <= 0.0) dt_first_ = dt;
  if (dt < dtmin_ratio_ * dt_first_)
    error->all(FLERR,
               "{}: step {}: the stable time step {} (CFL {}, acceleration {}, set by atom {}) "
               "fell below dtmin/ratio {} times the first one, {}: the run is blowing up; raise "
               "the viscosity (a linear term alpha > 0), enable artificial stress, or lower "
               "dtmin/ratio if the collapse is physical",
               STYLE, update->ntimestep, dt, dt_cfl_, dt_acc_, limiting_, dtmin_ratio_, dt_first_);
  if (first && update->dt == dt) return;
  update->update_time();
  update->dt = dt;
  update->dt_default = 0;
  if (force->pair) force->pair->reset_dt();
  for (auto &ifix : modify->get_fix_list()) ifix->reset_dt();
  output->reset_dt();
}

double FixSPHSolidDt::compute_scalar()
{
  return update->dt;
}

double FixSPHSolidDt::compute_vector(int n)
{
  if (n == 0) return dt_cfl_;
  if (n == 1) return dt_acc_;
  return (double) limiting_;
}

/* ----------------------------------------------------------------------
   the criteria of the last step and the state a continued run needs; the
   keywords are not stored: those of the fix command in the new input apply
------------------------------------------------------------------------- */

static constexpr int NRESTART = 8;

void FixSPHSolidDt::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double list[NRESTART] = {(double) NRESTART, (double) crit_step_, crit_.cfl, crit_.acc,
                                 (double) crit_.tag_cfl, (double) crit_.tag_acc, dt_first_,
                                 energy0_};
  const int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), NRESTART, fp);
}

void FixSPHSolidDt::restart(char *buf)
{
  const auto *list = (const double *) buf;
  if ((int) list[0] != NRESTART)
    error->all(FLERR, "{}: the restart file holds {} values for this fix, expected {}", STYLE,
               (int) list[0], NRESTART);
  crit_step_ = (bigint) list[1];
  crit_.cfl = list[2];
  crit_.acc = list[3];
  crit_.tag_cfl = (int) list[4];
  crit_.tag_acc = (int) list[5];
  dt_first_ = list[6];
  energy0_ = list[7];
}
