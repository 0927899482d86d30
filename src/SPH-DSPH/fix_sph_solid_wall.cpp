/* ----------------------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.

   fix sph/solid/wall: a rigid plane wall for pair_style sph/solid, as a
   penalty force acting through f (so that fix sph/solid's predicted velocity
   vest sees it) with optional Coulomb friction:
     normal      f_n = K (delta - d)   for atoms closer than delta to the wall,
                 energy K (delta - d)^2 / 2
     friction    f_t = -min(mu f_n, m |vt| / dt) vt/|vt|
   vt = the tangential part of the atom's predicted velocity vest: at most
   the force that stops the sliding in one step (then the atom sticks), so
   that the friction never reverses the sliding.  The energy dissipated by
   friction, the work of that force at the full-step velocity, is accumulated
   (vector element 2) for energy balances.
------------------------------------------------------------------------- */

#include "fix_sph_solid_wall.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr const char *STYLE = "Fix sph/solid/wall";

FixSPHSolidWall::FixSPHSolidWall(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), axis_(2), side_(1), coord_(0.0), stiffness_(0.0), delta_(0.0), mu_(0.0),
    per_mass_(false),
    energy_local_(0.0), normal_local_(0.0), friction_work_(0.0),
    last_step_(-1)
{
  if (!atom->vest_flag) error->all(FLERR, "{} requires atom_style sph", STYLE);
  if (narg < 7)
    error->all(FLERR,
               "{}: expected fix ID group sph/solid/wall xlo|xhi|ylo|yhi|zlo|zhi position "
               "stiffness K (or stiffness/mass k) cutoff delta [friction mu]",
               STYLE);
  const std::string face = arg[3];
  static const char *faces[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  int which = -1;
  for (int k = 0; k < 6; ++k)
    if (face == faces[k]) which = k;
  if (which < 0)
    error->all(FLERR, "{}: wall face '{}' unknown; expected xlo, xhi, ylo, yhi, zlo or zhi",
               STYLE, face);
  axis_ = which / 2;
  side_ = (which % 2 == 0) ? 1 : -1;
  if (axis_ == 2 && domain->dimension == 2)
    error->all(FLERR, "{}: a {} wall needs a 3d system", STYLE, face);
  coord_ = utils::numeric(FLERR, arg[4], false, lmp);

  int iarg = 5;
  bool have_k = false, have_delta = false;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 2 > narg) error->all(FLERR, "{}: keyword {} needs a value", STYLE, key);
    const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (key == "stiffness" || key == "stiffness/mass") {
      if (!(v > 0.0)) error->all(FLERR, "{}: {} must be > 0, got {}", STYLE, key, arg[iarg + 1]);
      if (have_k) error->all(FLERR, "{}: give one of stiffness and stiffness/mass", STYLE);
      stiffness_ = v;
      per_mass_ = key == "stiffness/mass";
      have_k = true;
    } else if (key == "cutoff") {
      if (!(v > 0.0)) error->all(FLERR, "{}: cutoff must be > 0, got {}", STYLE, arg[iarg + 1]);
      delta_ = v;
      have_delta = true;
    } else if (key == "friction") {
      if (!(v >= 0.0))
        error->all(FLERR, "{}: friction coefficient must be >= 0, got {}", STYLE, arg[iarg + 1]);
      mu_ = v;
    } else {
      error->all(FLERR, "{}: unknown keyword '{}'; expected stiffness, stiffness/mass, cutoff or friction", STYLE,
                 key);
    }
    iarg += 2;
  }
  if (!have_k || !have_delta)
    error->all(FLERR, "{}: both stiffness K (or stiffness/mass k) and cutoff delta must be given",
               STYLE);

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  energy_global_flag = 1;
  restart_global = 1;
  dynamic_group_allow = 1;
}

int FixSPHSolidWall::setmask()
{
  return POST_FORCE | END_OF_STEP;
}

void FixSPHSolidWall::init()
{
  if (domain->dimension == 2 && axis_ == 2)
    error->all(FLERR, "{}: a z wall needs a 3d system", STYLE);
}

void FixSPHSolidWall::setup(int vflag)
{
  post_force(vflag);
}

void FixSPHSolidWall::post_force(int)
{
  double **x = atom->x, **f = atom->f, **vest = atom->vest;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  energy_local_ = normal_local_ = 0.0;
  // this step's friction forces, for end_of_step (once per step, not at set-up)
  const bool count = mu_ > 0.0 && update->ntimestep != last_step_ && update->setupflag == 0;
  if (count) {
    friction_.assign(3 * (size_t) nlocal, 0.0);
    friction_dt_ = dt;
    friction_pending_ = true;    // on every rank, also one without atoms
  }
  const int a = axis_;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double d = side_ * (x[i][a] - coord_);
    if (d >= delta_) continue;
    if (d <= 0.0)
      error->one(FLERR, "{}: step {}: atom {} is behind the wall (distance {}); raise the stiffness",
                 STYLE, update->ntimestep, atom->tag[i], d);
    const double m = rmass ? rmass[i] : mass[type[i]];
    // stiffness/mass: the same spring per unit mass for every atom (the rings of the
    // axisymmetric mode, whose masses grow with R)
    const double K = per_mass_ ? stiffness_ * m : stiffness_;
    const double fn = normal_force(K, delta_, d);
    f[i][a] += side_ * fn;
    energy_local_ += 0.5 * K * (delta_ - d) * (delta_ - d);
    normal_local_ += fn;
    if (!(mu_ > 0.0)) continue;
    double vt[3] = {vest[i][0], vest[i][1], vest[i][2]};
    vt[a] = 0.0;
    const double speed = std::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
    if (!(speed > 0.0)) continue;
    const double ft = friction_force(mu_, fn, m, speed, dt);
    for (int k = 0; k < 3; ++k) {
      f[i][k] -= ft * vt[k] / speed;
      if (count) friction_[3 * (size_t) i + k] = -ft * vt[k] / speed;
    }
  }
  last_step_ = update->ntimestep;
}

/* ----------------------------------------------------------------------
   the energy the friction of this step took: the work of its force at the
   full-step velocity v(t+dt), which is what the leapfrog's kicks take from the
   kinetic energy (fix sph/solid books the pair work the same way), so that
   K + sum m e + spring + friction is kept to the integrator's O(dt^2)
------------------------------------------------------------------------- */

void FixSPHSolidWall::end_of_step()
{
  if (!friction_pending_) return;
  friction_pending_ = false;
  double **v = atom->v;
  const int n = std::min(atom->nlocal, (int) (friction_.size() / 3));
  double local = 0.0, power = 0.0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) local -= friction_[3 * (size_t) i + k] * v[i][k];
  MPI_Allreduce(&local, &power, 1, MPI_DOUBLE, MPI_SUM, world);
  friction_work_ += power * friction_dt_;
  friction_.clear();
}

double FixSPHSolidWall::compute_scalar()
{
  double e = 0.0;
  MPI_Allreduce(&energy_local_, &e, 1, MPI_DOUBLE, MPI_SUM, world);
  return e;
}

/* ----------------------------------------------------------------------
   1 = spring energy (as the scalar), 2 = energy dissipated by friction since
   the fix was defined, 3 = total normal force on the wall
------------------------------------------------------------------------- */

double FixSPHSolidWall::compute_vector(int n)
{
  if (n == 0) return compute_scalar();
  if (n == 1) return friction_work_;
  double total = 0.0;
  MPI_Allreduce(&normal_local_, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return total;
}

void FixSPHSolidWall::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  int size = sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(&friction_work_, sizeof(double), 1, fp);
}

void FixSPHSolidWall::restart(char *buf)
{
  std::memcpy(&friction_work_, buf, sizeof(double));
}
