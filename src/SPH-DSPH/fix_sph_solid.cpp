/* ----------------------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.

   fix sph/solid: time integration of x, v, rho, e and the deviatoric stress S
   for pair_style sph/solid, and owner of the per-atom solid state.  With
   motion no, x and v are left to another velocity-Verlet integrator defined
   after this fix (fix nve: the same update of x and v).

   Per step, a leapfrog (kick-drift-kick) in which the stress and the density
   are advanced from the mid-step velocity, so that the elastic coupling of
   stress and motion is integrated like Stormer-Verlet (stable for
   omega dt < 2, no secular energy growth of undamped oscillations):
     initial:  v_half = v + dt/2 a(t);  x += dt v_half;  vest = v_half
     force evaluation (pair style): L(x(t+dt), v_half) and drho/dt, then
               advance_state(): rho(t+dt) = rho(t) + dt drho/dt,
               S(t+dt) = Q S(t) Q^T + dt 2G dev(eps_dot)  (Hughes-Winget rotation)
               and the plastic return from eps_p(t); then a(t+dt) from the new state
     final:    v(t+dt) = v_half + dt/2 a(t+dt);
               e(t+dt) = e(t) + dt/2 (de/dt(t) + de/dt(t+dt))
   With the SPH (pair-work) energy form the rate of a force evaluation is the
   work of the pair force P at the full-step velocity, m de/dt = -P . v(t+dt):
   the pair loop books it at v_half (pair by pair, Galilean invariant) and
   final_integrate adds -dt/2 P . a(t+dt), the atom's own final kick.  A half
   kick of F over dt/2 also changes K by -+dt^2/8 |F|^2/m beyond F . v dt/2
   (the kick towards and away from the full step); e takes that too, + at the
   final kick, - at the next step's first, so that with no other force
   K + sum m e is conserved to round-off at every step and any dt (and e in
   the force evaluation is the one of the modified energy, the two parts
   cancelling at a fixed dt).  The CSPM/DSPH energy forms book the pair work
   with the predicted velocity v(t) + dt a(t) ~ v(t+dt) (K + sum m e to O(dt^2)).
   A fluid on the pair's fused pass (no velocity gradient) keeps the explicit
   trapezoid (predictor-corrector) for rho and e with vest = v + dt a.
   Every stress the forces, the work terms and the output see is a returned
   one: it lies on or inside the yield surface of its state.  The rates of the
   last step are kept, so that `run N; run M` and a restart continue exactly as
   one run would.
------------------------------------------------------------------------- */

#include "fix_sph_solid.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pair_sph_solid.h"
#include "update.h"
#include "utils.h"

#include "sph_failure.h"
#include "sph_plasticity.h"
#include "sph_state.h"
#include "sph_stress_update.h"
#include "sph_time_step.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHDSPH;
using namespace FixConst;

static constexpr const char *STYLE = "Fix sph/solid";

// dt^2/4 |F|^2/m^2 (dtfm = dt/(2m)): twice the kinetic energy per unit mass that a half
// kick of F gives beyond F . v dt/2, v the full-step velocity
static inline double kick_energy(double dtfm, const double *f)
{
  return dtfm * dtfm * (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
}

static_assert(PHYSICAL_COLUMNS <= MIGRATING_COLUMNS && MIGRATING_COLUMNS <= STATE_COLUMNS,
              "state groups must be contiguous: PHYSICAL, STEP, SCRATCH");
// the columns of the fields used below
static constexpr int C_S = column(STRESS_DEV), C_EPSP = column(EPSP),
                     C_WP = column(PLASTIC_WORK), C_STRAIN = column(STRAIN),
                     C_YIELD = column(YIELD), C_RATE = column(RATE),
                     C_LAST_L = column(LAST_VELGRAD), C_LAST_F = column(LAST_FORCE),
                     C_LAST_DRHO = column(LAST_DRHO), C_LAST_DE = column(LAST_DE),
                     C_LAST_FLAG = column(LAST_FLAG), C_LAST_RHO = column(LAST_RHO), C_RHO0 = column(RHO0), C_E0 = column(E0),
                     C_S0 = column(STRESS0), C_DRHO0 = column(DRHO0), C_DE0 = column(DE0),
                     C_EPSP0 = column(EPSP0),
                     C_WP0 = column(PLASTIC_WORK0), C_L = column(VELGRAD), C_FLAG = column(FLAG),
                     C_VPRED = column(VPRED), C_PF = column(PAIR_FORCE);
// failure (damage_stage)
static constexpr int C_D = column(DAMAGE), C_D0 = column(DAMAGE0), C_FLAW = column(FLAW_STRAIN);

/* ---------------------------------------------------------------------- */

FixSPHSolid::FixSPHSolid(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), state_(nullptr), dtv_(0.0), dtf_(0.0), carry_(true), motion_(true),
    rhomin_(1.0e-3),
    fallback_warn_(0.1), warned_fallback_(false), rates_step_(-1),
    pair_(nullptr), yield_ratio_last_(0.0), yield_ratio_run_(0.0), forward_rho_(false), restore_pending_(false)
{
  if (!atom->rho_flag || !atom->esph_flag || !atom->vest_flag)
    error->all(FLERR, "{} requires atom_style sph", STYLE);
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "carry") {
      if (iarg + 2 > narg) error->all(FLERR, "{}: keyword carry needs yes or no", STYLE);
      carry_ = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (key == "motion") {
      if (iarg + 2 > narg) error->all(FLERR, "{}: keyword motion needs yes or no", STYLE);
      motion_ = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (key == "rhomin") {
      if (iarg + 2 > narg) error->all(FLERR, "{}: keyword rhomin needs a fraction of rho0", STYLE);
      rhomin_ = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (rhomin_ < 0.0 || rhomin_ >= 1.0)
        error->all(FLERR, "{}: rhomin must be in [0,1), got {}", STYLE, arg[iarg + 1]);
      iarg += 2;
    } else if (key == "fallback_warn") {
      if (iarg + 2 > narg) error->all(FLERR, "{}: keyword fallback_warn needs a fraction", STYLE);
      fallback_warn_ = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (fallback_warn_ < 0.0 || fallback_warn_ > 1.0)
        error->all(FLERR, "{}: fallback_warn must be in [0,1], got {}", STYLE, arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR,
                 "{}: unknown keyword '{}'; expected carry, motion, rhomin or fallback_warn",
                 STYLE, key);
    }
  }

  time_integrate = motion_ ? 1 : 0;
  restart_global = 1;
  restart_peratom = 1;
  peratom_flag = 1;
  size_peratom_cols = STATE_COLUMNS;
  peratom_freq = 1;
  vector_flag = 1;
  size_vector = 2;
  extvector = 0;
  global_freq = 1;
  comm_reverse = 3;    // the pair force P
  comm_forward = 20;    // S, the damage (failure), rho and the predicted velocity, or S, the
                        // damage and the last L (the pair's reconstruction)

  FixSPHSolid::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; ++i) FixSPHSolid::set_arrays(i);
}

FixSPHSolid::~FixSPHSolid()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(state_);
}

int FixSPHSolid::setmask()
{
  return INITIAL_INTEGRATE | PRE_FORCE | PRE_REVERSE | FINAL_INTEGRATE;
}

/* ---------------------------------------------------------------------- */

void FixSPHSolid::init()
{
  pair_ = PairSPHSolid::find(force);
  if (!pair_) error->all(FLERR, "{} requires pair_style sph/solid (or sph/solid/omp)", STYLE);
  pair_->attach_state(&state_);
  if (modify->get_fix_by_style("^sph/solid$").size() > 1)
    error->all(FLERR, "{}: only one fix sph/solid may be defined", STYLE);
  if (!motion_ && comm->me == 0) {
    bool other = false;
    for (const auto *ifix : modify->get_fix_list()) other = other || ifix->time_integrate;
    if (!other)
      error->warning(FLERR, "{} {}: motion no, but no fix integrates x and v (e.g. fix nve)",
                     STYLE, id);
  }
  reset_dt();
  check_start_state();

  // a fresh start: the estimated velocity is the velocity
  if (!(carry_ && rates_step_ == update->ntimestep)) {
    double **v = atom->v, **vest = atom->vest;
    for (int i = 0; i < atom->nlocal; ++i)
      for (int k = 0; k < 3; ++k) vest[i][k] = v[i][k];
  }
}

/* ----------------------------------------------------------------------
   the state a run starts from: a density at or below rhomin rho0 (e.g. never
   set: sph/rho is 0 after create_atoms; not with summation density, which the
   pair computes) or a non-finite position, velocity or
   energy (a variable or a Python scatter that produced NaN or inf) is named
   with its atom before the first force evaluation can spread it
------------------------------------------------------------------------- */

void FixSPHSolid::check_start_state()
{
  double **x = atom->x, **v = atom->v;
  const double *rho = atom->rho, *e = atom->esph;
  const int *type = atom->type, *mask = atom->mask;
  const bool continuity = !pair_->density_summation();    // else the pair sums rho
  tagint first = 0;    // the smallest ID of a bad atom on this rank (0: none)
  std::string msg;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    if (first > 0 && atom->tag[i] >= first) continue;
    const double rho0 = pair_->material(type[i]).rho0;
    if (continuity && !(rho[i] > rhomin_ * rho0 && std::isfinite(rho[i]))) {
      first = atom->tag[i];
      msg = fmt::format("{}: atom {} (type {}) starts the run with rho = {}, expected a finite "
                        "density above rhomin {} times rho0 = {}; set it with 'set ... sph/rho' "
                        "(create_atoms leaves it 0)",
                        STYLE, atom->tag[i], type[i], rho[i], rhomin_, rho0);
    } else if (!std::isfinite(x[i][0] + x[i][1] + x[i][2]) ||
               !std::isfinite(v[i][0] + v[i][1] + v[i][2]) || !std::isfinite(e[i])) {
      first = atom->tag[i];
      msg = fmt::format("{}: atom {} (type {}) starts the run with a non-finite state: x = ({}, "
                        "{}, {}), v = ({}, {}, {}), e = {}; check the commands or the Python "
                        "calls that set it",
                        STYLE, atom->tag[i], type[i], x[i][0], x[i][1], x[i][2], v[i][0],
                        v[i][1], v[i][2], e[i]);
    }
  }
  error_all_from_owner(first, msg);
}

/* ----------------------------------------------------------------------
   a message found on some ranks, reported by all ranks: the one of the atom
   with the smallest ID (first > 0 on the ranks that found one). error->all
   prints it once from rank 0; error->one on another rank can lose its output
   when the abort ends the job first (the start-of-run check and the per-step
   guard rails; one MPI_Allreduce per call)
------------------------------------------------------------------------- */

void FixSPHSolid::error_all_from_owner(tagint first, const std::string &msg)
{
  struct {
    double tag;
    int rank;
  } mine = {first > 0 ? (double) first : HUGE_VAL, comm->me}, lowest;
  MPI_Allreduce(&mine, &lowest, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
  if (lowest.tag == HUGE_VAL) return;
  int n = comm->me == lowest.rank ? (int) msg.size() : 0;
  MPI_Bcast(&n, 1, MPI_INT, lowest.rank, world);
  std::string text = comm->me == lowest.rank ? msg : std::string(n, ' ');
  MPI_Bcast(&text[0], n, MPI_CHAR, lowest.rank, world);
  error->all(FLERR, text);
}

void FixSPHSolid::reset_dt()
{
  dtv_ = update->dt;
  dtf_ = 0.5 * update->dt;
}

void FixSPHSolid::setup(int)
{
  // the saved rates replace those of the set-up evaluation; again at the first
  // step, after every other fix's set-up has added its force (a fix addforce or a
  // wall would otherwise be counted twice in the carried force)
  if (pair_->has_failure()) assign_flaws();
  restore_pending_ = carry_ && rates_step_ == update->ntimestep;
  if (restore_pending_) restore_rates();
  yield_ratio_run_ = yield_ratio_last_ = pair_->yield_ratio_local();

  // a fixed time step above the stable one is reported (fix sph/solid/dt adapts it)
  if (modify->get_fix_by_style("^sph/solid/dt$").empty()) {
    const SPHDSPH::StepFactors &factors = SPHDSPH::FIXED_STEP_CHECK_FACTORS;
    const SPHDSPH::StableStep stable =
        SPHDSPH::stable_step(SPHDSPH::step_criteria(lmp, *pair_, groupbit), factors);
    if (update->dt > stable.dt && comm->me == 0)
      error->warning(FLERR,
                     "{}: the time step {} exceeds the stable estimate {} ({} h/(c+|v|) = {}, "
                     "{} sqrt(h/|a|) = {}, limited by atom {}); reduce it or use fix "
                     "sph/solid/dt",
                     STYLE, update->dt, stable.dt, factors.cfl, stable.dt_cfl, factors.accel,
                     stable.dt_acc, stable.tag);
  }
}

/* ----------------------------------------------------------------------
   the first half of a force evaluation, before the pair style's forces: its
   estimates from the state at the start of the step (the set-up's: from the
   initial state), then, in a step, the state at t + dt from this step's L
------------------------------------------------------------------------- */

void FixSPHSolid::setup_pre_force(int)
{
  step_estimates(false);
}

void FixSPHSolid::pre_force(int)
{
  step_estimates(true);
}

void FixSPHSolid::step_estimates(bool advance)
{
  pair_->begin_step();
  if (pair_->needs_stress_ghosts()) communicate_stress();
  pair_->estimate_step();
  if (advance && pair_->velocity_gradient()) {
    advance_state();
    communicate_state();
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHSolid::initial_integrate(int)
{
  double **x = atom->x, **v = atom->v, **f = atom->f, **vest = atom->vest;
  double *rho = atom->rho, *e = atom->esph, *drho = atom->drho, *de = atom->desph;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool continuity = !pair_->density_summation();
  const bool energy = pair_->needs_energy();
  const bool leapfrog = pair_->velocity_gradient();
  const bool pair_work = books_kick_work();
  if (restore_pending_) {
    restore_rates();
    restore_pending_ = false;
  }
  tagint bad = 0;    // the first atom of this rank that fails the guard rail, and why
  std::string why;

  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf_ / (rmass ? rmass[i] : mass[type[i]]);
    double vh[3];    // v(t + dt/2) of velocity Verlet (this fix's, or fix nve's with motion no)
    for (int k = 0; k < 3; ++k) {
      vh[k] = v[i][k] + dtfm * f[i][k];
      if (motion_) {
        v[i][k] = vh[k];
        x[i][k] += dtv_ * vh[k];
      }
      vest[i][k] = leapfrog ? vh[k] : vh[k] + dtfm * f[i][k];
    }
    // guard rail: no particle may move more than its smoothing length h in one step
    const double h = pair_->smoothing_length(type[i]);
    const double step2 = dtv_ * dtv_ * (vh[0] * vh[0] + vh[1] * vh[1] + vh[2] * vh[2]);
    if (!bad && !std::isfinite(step2)) {
      bad = atom->tag[i];
      why = fmt::format(
          "{}: step {}: atom {} (type {}) has a non-finite velocity or force: v = ({}, {}, "
          "{}), f = ({}, {}, {}); the state was set to NaN or inf (a command or a Python "
          "call between runs), or the run is unstable",
          STYLE, update->ntimestep, atom->tag[i], type[i], v[i][0], v[i][1], v[i][2], f[i][0],
          f[i][1], f[i][2]);
    } else if (!bad && !(step2 < h * h)) {
      bad = atom->tag[i];
      why = fmt::format(
          "{}: step {}: atom {} (type {}) moved {} in one step, more than h = {} (v = ({}, "
          "{}, {})); the run is unstable: reduce the time step, raise the artificial "
          "viscosity or check the interface options",
          STYLE, update->ntimestep, atom->tag[i], type[i], std::sqrt(step2), h, vh[0], vh[1],
          vh[2]);
    }
    double *st = state_[i];
    if (!pair_work)
      for (int k = 0; k < 3; ++k) st[C_VPRED + k] = vh[k] + dtfm * f[i][k];
    else if (energy)
      e[i] -= 0.5 * kick_energy(dtfm, f[i]);    // the first half kick's dt^2/8 |F|^2/m
    st[C_RHO0] = rho[i];
    st[C_E0] = e[i];
    st[C_DRHO0] = drho[i];
    st[C_DE0] = de[i];
    if (leapfrog) {
      // the start of the step of the quantities advance_state() advances; the
      // density is predicted (the volumes V = m/rho of this step's force evaluation)
      if (continuity) rho[i] += dtv_ * drho[i];
      for (int k = 0; k < 6; ++k) st[C_S0 + k] = st[C_S + k];
      st[C_EPSP0] = st[C_EPSP];
      st[C_WP0] = st[C_WP];
      st[C_D0] = st[C_D];
    } else {
      // a fluid on the fused pass: the predictor of the trapezoid rule
      if (continuity) rho[i] += dtv_ * drho[i];
      if (energy) e[i] += dtv_ * de[i];
    }
  }
  error_all_from_owner(bad, why);
}

/* ----------------------------------------------------------------------
   the force of this step's evaluation before the other fixes add theirs (the
   pair style's, and any other force style's): P of the final kick's pair work.
   With newton on, the ghosts' parts are summed onto their owners here, as the
   reverse communication of f that follows does for f.
------------------------------------------------------------------------- */

bool FixSPHSolid::books_kick_work() const
{
  return pair_->velocity_gradient() && pair_->pair_work_energy();
}

void FixSPHSolid::pre_reverse(int, int)
{
  if (!books_kick_work()) return;
  double **f = atom->f;
  const int n = atom->nlocal + (force->newton ? atom->nghost : 0);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) state_[i][C_PF + k] = f[i][k];
  if (force->newton) comm->reverse_comm(this);
}

int FixSPHSolid::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; ++i)
    for (int k = 0; k < 3; ++k) buf[m++] = state_[i][C_PF + k];
  return m;
}

void FixSPHSolid::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) state_[list[i]][C_PF + k] += buf[m++];
}

/* ----------------------------------------------------------------------
   the state at t + dt from the velocity gradient L of this step's force
   evaluation (x(t+dt), v_half), called by the pair style between its
   gradient and momentum passes: rho (continuity), the deviatoric stress
   (objective increment and plastic return), the plastic strain
------------------------------------------------------------------------- */

void FixSPHSolid::advance_state()
{
  double *rho = atom->rho;
  const double *drho = atom->drho, *e = atom->esph;
  const int *type = atom->type, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool continuity = !pair_->density_summation();
  const bool proportional = pair_->density_rate_proportional();
  const bool strength = pair_->has_strength();
  const bool failure = pair_->has_failure();
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    double *st = state_[i];
    // drho/dt = -rho div v with rho at mid-step: rho(t+dt) = rho(t) (1 - a)/(1 + a),
    // a = dt div v / 2 (the midpoint rule; drho holds -rho div v with the predicted
    // rho of the force evaluation); the SPH sum as is
    if (proportional) {
      const double a = -0.5 * dtv_ * drho[i] / rho[i];
      rho[i] = st[C_RHO0] * (1.0 - a) / (1.0 + a);
    } else if (continuity) {
      rho[i] = st[C_RHO0] + dtv_ * drho[i];
    }
    const Material &mat = pair_->material(type[i]);
    const bool shear = strength && mat.strength.has_shear();
    const double *L = st + C_L;
    if (shear) {
      for (int k = 0; k < 6; ++k) st[C_S + k] = st[C_S0 + k];
      objective_increment(mat.strength.G, L, dtv_, st + C_S);
      st[C_RATE] = equivalent_rate(L);
      if (mat.strength.yields()) plastic_stage(mat, st, rho[i], e[i], st[C_RATE]);
    }
    if (failure && mat.failure.active()) damage_stage(mat, i, rho[i], e[i], st[C_RATE], false);
  }
}

/* ----------------------------------------------------------------------
   the plastic return of a step: the trial S of the row onto the yield
   surface, from the start-of-step plastic strain; rate: the step's total
   equivalent strain rate; T from the start-of-step plastic work (or e)
------------------------------------------------------------------------- */

void FixSPHSolid::plastic_stage(const Material &mat, double *st, double rho, double e, double rate)
{
  const double T = mat.temperature(e, st[C_WP0]);
  const ReturnResult r = plastic_return(mat.strength, st + C_S, st[C_EPSP0], rate, T, dtv_);
  st[C_EPSP] = st[C_EPSP0] + r.depsp;
  st[C_YIELD] = r.yield;
  st[C_WP] = st[C_WP0] + r.yield * r.depsp / rho;
}

/* ---------------------------------------------------------------------- */

void FixSPHSolid::final_integrate()
{
  double **v = atom->v, **f = atom->f;
  double *rho = atom->rho, *e = atom->esph, *drho = atom->drho, *de = atom->desph;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool continuity = !pair_->density_summation();
  const bool energy = pair_->needs_energy();
  const bool leapfrog = pair_->velocity_gradient();
  const bool pair_work = books_kick_work();

  // the largest sigma_vm / Y that the force evaluation of this step saw
  yield_ratio_last_ = pair_->yield_ratio_local();
  yield_ratio_run_ = std::max(yield_ratio_run_, yield_ratio_last_);
  tagint bad = 0;    // the first atom of this rank with a bad state, and why
  std::string why;

  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf_ / (rmass ? rmass[i] : mass[type[i]]);
    if (motion_)
      for (int k = 0; k < 3; ++k) v[i][k] += dtfm * f[i][k];
    double *st = state_[i];
    if (leapfrog) {
      // the trapezoid of the pair work of this and the last force evaluation, each at
      // its full-step velocity (the SPH form: the pair loop booked it at v_half, the
      // final kick's part -dt/2 P . F / m is added here; see the head of the file)
      if (pair_work) {
        const double m = rmass ? rmass[i] : mass[type[i]];
        const double *P = st + C_PF;
        de[i] -= dtf_ * (P[0] * f[i][0] + P[1] * f[i][1] + P[2] * f[i][2]) / (m * m);
      }
      if (energy) e[i] = st[C_E0] + dtf_ * (st[C_DE0] + de[i]);
      if (pair_work && energy) e[i] += 0.5 * kick_energy(dtfm, f[i]);    // the final kick's
    } else {
      // a fluid on the fused pass: the corrector of the trapezoid rule
      if (continuity) rho[i] = st[C_RHO0] + dtf_ * (st[C_DRHO0] + drho[i]);
      if (energy) e[i] = st[C_E0] + dtf_ * (st[C_DE0] + de[i]);
    }
    if (!bad && (!(rho[i] > rhomin_ * pair_->material(type[i]).rho0) ||
                 !std::isfinite(v[i][0] + v[i][1] + v[i][2] + e[i]))) {
      bad = atom->tag[i];
      why = fmt::format(
          "{}: step {}: atom {} (type {}) has rho = {} (rhomin {} rho0), v = ({}, {}, {}), "
          "e = {}; the run is unstable: reduce the time step, raise the artificial "
          "viscosity, enable artificial stress (tension) or check the interface options",
          STYLE, update->ntimestep, atom->tag[i], type[i], rho[i], rhomin_, v[i][0], v[i][1],
          v[i][2], e[i]);
    }

    if (!leapfrog) continue;    // a fluid on the pair's fused pass: L = 0, no strain
    const double *L = st + C_L;
    st[C_STRAIN + 0] += dtv_ * L[0];
    st[C_STRAIN + 1] += dtv_ * L[4];
    st[C_STRAIN + 2] += dtv_ * L[8];
    st[C_STRAIN + 3] += dtv_ * 0.5 * (L[1] + L[3]);
    st[C_STRAIN + 4] += dtv_ * 0.5 * (L[2] + L[6]);
    st[C_STRAIN + 5] += dtv_ * 0.5 * (L[5] + L[7]);
  }
  error_all_from_owner(bad, why);
  save_rates();
  check_fallbacks();
}

/* ----------------------------------------------------------------------
   the damage of a stage (sph_failure.h), like the plastic return from the
   start-of-step damage D0 (the predictor saves it): right after the plastic
   return of the stage, from the returned S and the stage's rho, e, the
   plastic increment and rate; the damage never decreases
     spall          D = 1 once p <= -limit (or sigma_1 >= limit)
     johnson-cook   D = D0 + d eps_p / eps_f(sigma*, rate*, T*)
     grady-kipp     D^(1/3) = D0^(1/3) + n_act^(1/3) c_g dt / R_s, R_s = h,
                    n_act the flaws active at eps = sigma_1 / E
------------------------------------------------------------------------- */

void FixSPHSolid::damage_stage(const Material &mat, int i, double rho, double e, double rate,
                               bool predictor)
{
  double *st = state_[i];
  if (predictor) st[C_D0] = st[C_D];
  const double D0 = st[C_D0];
  if (D0 >= 1.0) {
    st[C_D] = 1.0;
    return;
  }
  const Failure &f = mat.failure;
  const double *S = st + C_S;
  const double p = mat.eos.pressure(rho, e);
  double sigma[6];
  for (int k = 0; k < 6; ++k) sigma[k] = S[k] - (k < 3 ? p : 0.0);
  double D = D0;
  if (f.kind == Failure::SPALL) {
    if (failure::spall_reached(f, p, sigma)) D = 1.0;
  } else if (f.kind == Failure::JOHNSON_COOK) {
    const double depsp = st[C_EPSP] - st[C_EPSP0];
    if (depsp > 0.0) {
      const Strength &s = mat.strength;
      const double r = s.rate_measure == Strength::RATE_PLASTIC ? depsp / dtv_ : rate;
      double Tstar = 0.0;
      if (f.D5 > 0.0) Tstar = (mat.temperature(e, st[C_WP0]) - s.Troom) / (s.Tmelt - s.Troom);
      const double ef =
          failure::jc_failure_strain(f, failure::triaxiality(p, von_mises(S)), r / s.rate0, Tstar);
      D = failure::jc_damage(D0, depsp, ef);
    }
  } else if (f.kind == Failure::GRADY_KIPP) {
    const double eps = failure::activation_strain(failure::max_principal(sigma), f.young);
    const double V = (atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]]) / mat.rho0;
    const double nact = failure::active_flaws(f.k, f.m, V, st[C_FLAW], eps);
    D = failure::flaw_damage(D0, nact, f.cg, mat.h, dtv_);
  }
  st[C_D] = D;
}

/* ----------------------------------------------------------------------
   the weakest flaw of each atom of a grady-kipp material that has none yet
   (new atoms; restarted atoms keep theirs): from a uniform number of its
   position at this set-up and the seed, as velocity ... loop geom draws its
   velocities, so that the flaws depend neither on the ranks nor on the IDs
   (create_atoms numbers the atoms by rank)
------------------------------------------------------------------------- */

void FixSPHSolid::assign_flaws()
{
  const int *type = atom->type;
  double **x = atom->x;
  const double *rmass = atom->rmass, *mass = atom->mass;
  for (int i = 0; i < atom->nlocal; ++i) {
    const Material &mat = pair_->material(type[i]);
    if (mat.failure.kind != Failure::GRADY_KIPP || state_[i][C_FLAW] > 0.0) continue;
    const Failure &f = mat.failure;
    const double V = (rmass ? rmass[i] : mass[type[i]]) / mat.rho0;
    state_[i][C_FLAW] =
        failure::weakest_flaw_strain(f.k, f.m, V, failure::position_uniform(x[i], f.seed));
  }
}

/* ----------------------------------------------------------------------
   many atoms on the pseudo-inverse fallback (too few or collinear same-side
   neighbours) make the corrected estimates unreliable: warn once per run
------------------------------------------------------------------------- */

void FixSPHSolid::check_fallbacks()
{
  if (warned_fallback_ || fallback_warn_ >= 1.0 || update->ntimestep % 100) return;
  double local[2] = {0.0, (double) atom->nlocal}, global[2];
  for (int i = 0; i < atom->nlocal; ++i)
    if (state_[i][C_FLAG] != 0.0) local[0] += 1.0;
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
  if (global[1] > 0.0 && global[0] > fallback_warn_ * global[1]) {
    warned_fallback_ = true;
    if (comm->me == 0)
      error->warning(FLERR,
                     "{}: step {}: {} of {} atoms use the correction-matrix fallback (too few or "
                     "collinear same-side neighbours); check h / spacing and the particle order",
                     STYLE, update->ntimestep, (bigint) global[0], (bigint) global[1]);
  }
}

/* ----------------------------------------------------------------------
   the rates of the step just finished, for an exact continuation
------------------------------------------------------------------------- */

void FixSPHSolid::save_rates()
{
  double **f = atom->f;
  const double *rho = atom->rho, *drho = atom->drho, *de = atom->desph;
  const bool gradient = pair_->velocity_gradient();
  for (int i = 0; i < atom->nlocal; ++i) {
    double *st = state_[i];
    for (int k = 0; k < 3; ++k) st[C_LAST_F + k] = f[i][k];
    st[C_LAST_RHO] = rho[i];
    st[C_LAST_DRHO] = drho[i];
    st[C_LAST_DE] = de[i];
    if (!gradient) continue;
    for (int k = 0; k < 9; ++k) st[C_LAST_L + k] = st[C_L + k];
    st[C_LAST_FLAG] = st[C_FLAG];
  }
  rates_step_ = update->ntimestep;
}

void FixSPHSolid::restore_rates()
{
  double **f = atom->f;
  double *rho = atom->rho, *drho = atom->drho, *de = atom->desph;
  const bool gradient = pair_->velocity_gradient();
  // the corrected (CSPM, DSPH) density sum weighs the neighbours by m / rho: the
  // set-up evaluation, a second sum, has changed rho; take back the step's own
  const bool summation = pair_->density_summation();
  for (int i = 0; i < atom->nlocal; ++i) {
    double *st = state_[i];
    for (int k = 0; k < 3; ++k) f[i][k] = st[C_LAST_F + k];
    if (summation) rho[i] = st[C_LAST_RHO];
    drho[i] = st[C_LAST_DRHO];
    de[i] = st[C_LAST_DE];
    if (!gradient) continue;
    for (int k = 0; k < 9; ++k) st[C_L + k] = st[C_LAST_L + k];
    st[C_FLAG] = st[C_LAST_FLAG];
  }
}

/* ----------------------------------------------------------------------
   deviatoric stress of ghost atoms, on the pair style's request
------------------------------------------------------------------------- */

void FixSPHSolid::communicate_stress()
{
  forward_rho_ = false;
  forward_last_l_ = pair_->reconstructs();
  comm->forward_comm(this, (pair_->has_failure() ? 7 : 6) + (forward_last_l_ ? 9 : 0));
  forward_last_l_ = false;
}

void FixSPHSolid::communicate_state()
{
  forward_rho_ = true;
  // the predicted velocity only where the pair work is booked with it
  forward_vpred_ = !books_kick_work();
  comm->forward_comm(this, (pair_->has_failure() ? 8 : 7) + (forward_vpred_ ? 3 : 0));
  forward_rho_ = false;
}

int FixSPHSolid::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  int m = 0;
  const double *rho = atom->rho;
  const bool damage = pair_->has_failure();
  for (int i = 0; i < n; ++i) {
    const double *st = state_[list[i]];
    for (int k = 0; k < 6; ++k) buf[m++] = st[C_S + k];
    if (damage) buf[m++] = st[C_D];
    if (forward_last_l_)
      for (int k = 0; k < 9; ++k) buf[m++] = st[C_LAST_L + k];
    if (forward_rho_) {
      buf[m++] = rho[list[i]];
      if (forward_vpred_)
        for (int k = 0; k < 3; ++k) buf[m++] = st[C_VPRED + k];
    }
  }
  return m;
}

void FixSPHSolid::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  double *rho = atom->rho;
  const bool damage = pair_->has_failure();
  for (int i = first; i < first + n; ++i) {
    double *st = state_[i];
    for (int k = 0; k < 6; ++k) st[C_S + k] = buf[m++];
    if (damage) st[C_D] = buf[m++];
    if (forward_last_l_)
      for (int k = 0; k < 9; ++k) st[C_LAST_L + k] = buf[m++];
    if (forward_rho_) {
      rho[i] = buf[m++];
      if (forward_vpred_)
        for (int k = 0; k < 3; ++k) st[C_VPRED + k] = buf[m++];
    }
  }
}

/* ----------------------------------------------------------------------
   per-atom arrays: the PHYSICAL and STEP fields migrate with their atom, the
   PHYSICAL ones are written to restart files (sph_state.h)
------------------------------------------------------------------------- */

void FixSPHSolid::grow_arrays(int nmax)
{
  memory->grow(state_, nmax, STATE_COLUMNS, "sph/solid:state");
  array_atom = state_;
}

void FixSPHSolid::copy_arrays(int i, int j, int)
{
  std::memcpy(state_[j], state_[i], sizeof(double) * STATE_COLUMNS);
}

void FixSPHSolid::set_arrays(int i)
{
  std::memset(state_[i], 0, sizeof(double) * STATE_COLUMNS);
}

int FixSPHSolid::pack_exchange(int i, double *buf)
{
  std::memcpy(buf, state_[i], sizeof(double) * MIGRATING_COLUMNS);
  return MIGRATING_COLUMNS;
}

int FixSPHSolid::unpack_exchange(int nlocal, double *buf)
{
  std::memcpy(state_[nlocal], buf, sizeof(double) * MIGRATING_COLUMNS);
  std::memset(state_[nlocal] + MIGRATING_COLUMNS, 0,
              sizeof(double) * (STATE_COLUMNS - MIGRATING_COLUMNS));
  return MIGRATING_COLUMNS;
}

int FixSPHSolid::pack_restart(int i, double *buf)
{
  buf[0] = PHYSICAL_COLUMNS + 1;
  std::memcpy(buf + 1, state_[i], sizeof(double) * PHYSICAL_COLUMNS);
  return PHYSICAL_COLUMNS + 1;
}

void FixSPHSolid::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; ++i) m += static_cast<int>(extra[nlocal][m]);
  const int n = static_cast<int>(extra[nlocal][m]) - 1;
  if (n != PHYSICAL_COLUMNS)
    error->one(FLERR,
               "{}: the restart file holds {} state values per atom, this version expects {} "
               "(a restart file of another version of the package)",
               STYLE, n, PHYSICAL_COLUMNS);
  std::memset(state_[nlocal], 0, sizeof(double) * STATE_COLUMNS);
  std::memcpy(state_[nlocal], &extra[nlocal][m + 1], sizeof(double) * PHYSICAL_COLUMNS);
}

int FixSPHSolid::size_restart(int)
{
  return PHYSICAL_COLUMNS + 1;
}

int FixSPHSolid::maxsize_restart()
{
  return PHYSICAL_COLUMNS + 1;
}

void FixSPHSolid::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  double list[2] = {(double) rates_step_, carry_ ? 1.0 : 0.0};
  int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 2, fp);
}

void FixSPHSolid::restart(char *buf)
{
  auto list = (double *) buf;
  rates_step_ = (bigint) list[0];
  // the carry keyword of the fix command in the new input takes precedence
}

/* ----------------------------------------------------------------------
   "rates_step" (global scalar, bigint): the step whose saved rates a run that
   starts there carries over instead of the set-up ones (-1: none); null with
   carry no.  fix sph/solid/dt reads it to continue its own criteria.
------------------------------------------------------------------------- */

void *FixSPHSolid::extract(const char *name, int &dim)
{
  if (std::strcmp(name, "rates_step") == 0) {
    dim = 0;
    return carry_ ? &rates_step_ : nullptr;
  }
  return nullptr;
}

double FixSPHSolid::memory_usage()
{
  return (double) atom->nmax * STATE_COLUMNS * sizeof(double);
}

/* ----------------------------------------------------------------------
   global vector: 1 = the largest sigma_vm / Y of the plastic atoms at the last
   force evaluation, 2 = the largest since the start of the run
------------------------------------------------------------------------- */

double FixSPHSolid::compute_vector(int n)
{
  double local[2] = {yield_ratio_last_, yield_ratio_run_}, global[2];
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_MAX, world);
  return global[n];
}
