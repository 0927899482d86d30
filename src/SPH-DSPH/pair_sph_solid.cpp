/* ----------------------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.

   pair_style sph/solid: multi-material SPH solid mechanics with the SPH, CSPM
   or DSPH estimate chosen independently for density, strain rate and energy
   (Yan, Xu & Zhang 2013; src/SPH-DSPH/README.md; doc/pair_sph_solid.rst).

   This file: keywords, materials, the plan of a run, per-atom storage,
   communication and restart.  The passes of one force evaluation are in
   pair_sph_solid_passes.cpp, their pair terms in sph_pair_terms.h, the
   coupling of two neighbours in sph_interface.h.

   One step, over the pairs of a half neighbour list with Newton's third law
   (pair_style sph/solid) or of a full list on OpenMP threads (sph/solid/omp):
     [summation density]  rho_i from sum m_j W_ij (SPH/CSPM/DSPH form)
     equation of state    p_i, c_i, sigma_i on owned and ghost atoms
     gradient pass        the per-side sums of the velocity gradient and its
                          correction matrix (ghosts' sums to their owners),
                          then per atom L_i by SPH/CSPM/DSPH, drho_i/dt and the
                          CSPM/DSPH energy rate
     state update         fix sph/solid advances rho and S to t + dt with this L
                          (not in the set-up evaluation); equation of state again
     momentum pass        dv_i/dt over all neighbours, artificial viscosity,
                          the pair energy terms
   fix sph/solid integrates the result and updates the deviatoric stress.
------------------------------------------------------------------------- */

#include "pair_sph_solid.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include "sph_state.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHDSPH;

static constexpr const char *STYLE = "Pair sph/solid";

/* ---------------------------------------------------------------------- */

PairSPHSolid::PairSPHSolid(LAMMPS *lmp) :
    Pair(lmp), sums_(nullptr), sums_width_(0), grad_width_(0), half_(true), nthreads_(1),
    forward_mode_(0), nfallback_(0.0), nfallback_local_(0.0), yield_ratio_(0.0),
    zero_gradient_(false), keep_volumes_(false), density_fn_(nullptr), gradient_fn_(nullptr), momentum_fn_(nullptr),
    fluid_fn_(nullptr), finish_fn_(nullptr), vfull_(nullptr), maxvfull_(0)
{
  restartinfo = 1;
  single_enable = 0;
  one_coeff = 0;
  manybody_flag = 1;
  no_virial_fdotr_compute = 1;
  comm_forward = 16;    // rho, or B (6, corrected stress force), L (9, hourglass, limited
                        // viscosity) and the viscosity switch (1)
  comm_reverse = S_MAXCOLS;
}

PairSPHSolid::~PairSPHSolid()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
  AtomScratch &a = atoms_;
  memory->destroy(a.p);
  memory->destroy(a.c);
  memory->destroy(a.volume);
  memory->destroy(a.impedance);
  memory->destroy(a.mass);
  memory->destroy(a.imass);
  memory->destroy(a.weight);
  memory->destroy(a.tensor);
  memory->destroy(a.vswitch);
  memory->destroy(a.rstress);
  memory->destroy(a.bmat);
  memory->destroy(a.signal);
  memory->destroy(sums_);
  memory->destroy(vfull_);
}

/* ----------------------------------------------------------------------
   pair_style sph/solid [density continuity|summation|interface_summation] [scheme Q E]...
     [viscosity alpha beta eta] [viscosity_reconstruction yes|no] [hourglass a]
     [interface paper|contact|riemann]
     [contact_velocity yes|no] [interface_tension yes|no]
     [artificial_stress eps n dp] [momentum standard|volume]
     [interface_strain same|contact] [momentum_correction yes|no] [reconstruction yes|no] [bmax b]
     [energy auto|yes|no] [dim 1] [rcond r] [amin a] [density_correction matrix|trace]
   (doc/pair_sph_solid.rst)
------------------------------------------------------------------------- */

PairSPHSolid::Estimate PairSPHSolid::parse_estimate(const char *word, const char *what)
{
  const std::string w = word;
  if (w == "sph") return EST_SPH;
  if (w == "cspm") return EST_CSPM;
  if (w == "dsph") return EST_DSPH;
  error->all(FLERR, "{}: scheme {} estimate '{}' unknown; expected sph, cspm or dsph", STYLE, what,
             w);
  return EST_SPH;
}

void PairSPHSolid::settings(int narg, char **arg)
{
  // every pair_style command starts from the defaults
  opt_ = Options();
  Options &o = opt_;
  settings_args_.assign(arg, arg + narg);
  int iarg = 0;
  auto need = [&](int n, const char *usage) {
    if (iarg + n > narg) error->all(FLERR, "{}: keyword {} needs {}", STYLE, arg[iarg], usage);
  };
  // the index of the value of keyword arg[iarg] in a list of allowed words
  auto pick = [&](const std::vector<std::string> &words) -> int {
    std::string allowed;
    for (const auto &w : words) allowed += (allowed.empty() ? "" : " or ") + w;
    need(2, allowed.c_str());
    for (size_t k = 0; k < words.size(); ++k)
      if (words[k] == arg[iarg + 1]) return (int) k;
    error->all(FLERR, "{}: {} '{}' unknown; expected {}", STYLE, arg[iarg], arg[iarg + 1], allowed);
    return -1;
  };
  // the value of a yes/no keyword arg[iarg] (also on/off, true/false, 1/0)
  auto yesno = [&]() -> int {
    need(2, "yes or no");
    const std::string v = arg[iarg + 1];
    if (v == "yes" || v == "on" || v == "true" || v == "1") return 1;
    if (v == "no" || v == "off" || v == "false" || v == "0") return 0;
    error->all(FLERR, "{}: {} '{}' unknown; expected yes or no", STYLE, arg[iarg], v);
    return 0;
  };
  auto number = [&](int k) { return utils::numeric(FLERR, arg[iarg + k], false, lmp); };
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "density") {
      o.density_form = pick({"continuity", "summation", "interface_summation"});
      iarg += 2;
    } else if (key == "scheme") {
      need(3, "a quantity (density, strain, energy) and an estimate (sph, cspm, dsph)");
      const std::string q = arg[iarg + 1];
      const Estimate est = parse_estimate(arg[iarg + 2], q.c_str());
      if (q == "density")
        o.density = est;
      else if (q == "strain")
        o.strain = est;
      else if (q == "energy")
        o.energy = est;
      else
        error->all(FLERR, "{}: scheme quantity '{}' unknown; expected density, strain or energy",
                   STYLE, q);
      iarg += 3;
    } else if (key == "viscosity") {
      need(4, "alpha beta eta");
      o.alpha = number(1);
      o.beta = number(2);
      o.eta = number(3);
      if (o.alpha < 0.0 || o.beta < 0.0 || !(o.eta > 0.0))
        error->all(FLERR, "{}: viscosity needs alpha >= 0, beta >= 0 and eta > 0, got {} {} {}",
                   STYLE, arg[iarg + 1], arg[iarg + 2], arg[iarg + 3]);
      iarg += 4;
    } else if (key == "viscosity_reconstruction") {
      o.viscosity_reconstruction = yesno() == 1;
      iarg += 2;
    } else if (key == "viscosity_switch") {
      o.viscosity_switch = pick({"none", "balsara", "compression"});
      iarg += 2;
      if (o.viscosity_switch > 0 && iarg < narg && utils::is_double(arg[iarg])) {
        o.switch_eps = number(0);
        if (!(o.switch_eps > 0.0))
          error->all(FLERR, "{}: viscosity_switch {} eps must be > 0, got {}", STYLE,
                     arg[iarg - 1], arg[iarg]);
        iarg += 1;
      }
    } else if (key == "hourglass") {
      need(2, "a coefficient alpha_hg >= 0");
      o.hourglass = number(1);
      if (!(o.hourglass >= 0.0))
        error->all(FLERR, "{}: hourglass needs a coefficient >= 0, got {}", STYLE, arg[iarg + 1]);
      iarg += 2;
    } else if (key == "stress_diffusion") {
      need(2, "a coefficient kappa >= 0");
      o.stress_diffusion = number(1);
      if (!(o.stress_diffusion >= 0.0))
        error->all(FLERR, "{}: stress_diffusion needs a coefficient >= 0, got {}", STYLE,
                   arg[iarg + 1]);
      iarg += 2;
    } else if (key == "interface") {
      static const InterfaceModel models[3] = {InterfaceModel::PAPER, InterfaceModel::CONTACT,
                                               InterfaceModel::RIEMANN};
      o.interface = models[pick({"paper", "contact", "riemann"})];
      iarg += 2;
    } else if (key == "contact_velocity") {
      o.contact_velocity = yesno();
      iarg += 2;
    } else if (key == "interface_tension") {
      o.interface_tension = yesno();
      iarg += 2;
    } else if (key == "artificial_stress") {
      need(4, "epsilon n dp (e.g. 0.3 4 <particle spacing>)");
      o.astress_eps = number(1);
      o.astress_n = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
      o.astress_dp = number(3);
      if (o.astress_eps < 0.0 || o.astress_n < 1 || !(o.astress_dp > 0.0))
        error->all(FLERR,
                   "{}: artificial_stress needs epsilon >= 0, integer n >= 1 and dp > 0, got {} {} "
                   "{}",
                   STYLE, arg[iarg + 1], arg[iarg + 2], arg[iarg + 3]);
      iarg += 4;
    } else if (key == "momentum") {
      o.momentum_form = pick({"standard", "volume"});
      iarg += 2;
    } else if (key == "interface_strain") {
      o.interface_strain = pick({"same", "contact"});
      iarg += 2;
    } else if (key == "momentum_correction") {
      o.momentum_correction = yesno();
      iarg += 2;
    } else if (key == "reconstruction") {
      o.reconstruction = yesno();
      iarg += 2;
    } else if (key == "bmax") {
      need(2, "a value >= 1");
      o.bmax = number(1);
      if (!(o.bmax >= 1.0))
        error->all(FLERR,
                   "{}: bmax must be >= 1 (the bound on the eigenvalues of the momentum "
                   "correction), got {}",
                   STYLE, arg[iarg + 1]);
      iarg += 2;
    } else if (key == "energy") {
      static const int modes[3] = {-1, 1, 0};    // auto, yes, no
      o.energy_mode = modes[pick({"auto", "yes", "no"})];
      iarg += 2;
    } else if (key == "dim") {
      need(2, "1 (a row of atoms along x) or the box dimension");
      o.dim = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (o.dim < 1 || o.dim > domain->dimension)
        error->all(FLERR, "{}: dim must be 1..{} (the box dimension), got {}", STYLE,
                   domain->dimension, arg[iarg + 1]);
      iarg += 2;
    } else if (key == "rcond") {
      need(2, "a value in (0,1)");
      o.rcond = number(1);
      if (!(o.rcond > 0.0 && o.rcond < 1.0))
        error->all(FLERR, "{}: rcond must be in (0,1), got {}", STYLE, arg[iarg + 1]);
      iarg += 2;
    } else if (key == "density_correction") {
      o.density_trace = pick({"matrix", "trace"}) == 1;
      iarg += 2;
    } else if (key == "axisymmetric") {
      o.axisymmetric = yesno() == 1;
      iarg += 2;
    } else if (key == "axis") {
      o.axis_conservative = pick({"consistent", "conservative"}) == 1;
      iarg += 2;
    } else if (key == "amin") {
      need(2, "a value in [0,1)");
      o.amin = number(1);
      if (!(o.amin >= 0.0 && o.amin < 1.0))
        error->all(FLERR, "{}: amin must be in [0,1), got {}", STYLE, arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR,
                 "{}: unknown keyword '{}'; expected density, scheme, viscosity, viscosity_reconstruction, "
                 "viscosity_switch, hourglass, stress_diffusion, interface, "
                 "contact_velocity, interface_tension, interface_strain, artificial_stress, momentum, "
                 "momentum_correction, reconstruction, bmax, energy, dim, rcond, amin, density_correction, "
                 "axisymmetric or axis",
                 STYLE, key);
    }
  }
}

PairSPHSolid *PairSPHSolid::find(Force *force)
{
  auto *pair = dynamic_cast<PairSPHSolid *>(force->pair_match("sph/solid", 1));
  if (!pair) pair = dynamic_cast<PairSPHSolid *>(force->pair_match("sph/solid/omp", 1));
  return pair;
}

/* ---------------------------------------------------------------------- */

void PairSPHSolid::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  // every type pair is "set": cross pairs mix from the two materials, and
  // init_style() reports a type without a material by name
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) setflag[i][j] = (i > 0 && j > 0) ? 1 : 0;
  materials_.assign(n + 1, Material());
  coeff_args_.assign((size_t) (n + 1) * (n + 1), {});
  material_set_.assign(n + 1, 0);
  rule_.resize(n);
  kernels_.assign((size_t) (n + 1) * (n + 1), CubicSpline());
  hpair_.assign((size_t) (n + 1) * (n + 1), 0.0);
  inv_wdp_.assign((size_t) (n + 1) * (n + 1), 0.0);
}

/* ----------------------------------------------------------------------
   pair_coeff I I rho0 R h H eos <model> ... [strength <model> ...] [cv C]
   pair_coeff I J interface discontinuous|continuous      (I != J)
------------------------------------------------------------------------- */

void PairSPHSolid::coeff(int narg, char **arg)
{
  if (narg < 3)
    error->all(FLERR,
               "{}: pair_coeff needs I J and either a material (rho0 .. h .. eos ..) for I = J "
               "or 'interface discontinuous|continuous' for I != J",
               STYLE);
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  std::vector<std::string> rest(arg + 2, arg + narg);

  if (rest[0] == "interface") {
    if (rest.size() != 2 || (rest[1] != "discontinuous" && rest[1] != "continuous"))
      error->all(FLERR, "{}: pair_coeff {} {} interface needs discontinuous or continuous", STYLE,
                 arg[0], arg[1]);
    const bool cont = rest[1] == "continuous";
    int count = 0;
    for (int i = ilo; i <= ihi; ++i)
      for (int j = jlo; j <= jhi; ++j) {
        if (i == j) continue;
        rule_.set_continuous(i, j, cont);
        const int lo = std::min(i, j), hi = std::max(i, j);
        coeff_args_[(size_t) lo * (atom->ntypes + 1) + hi] = rest;
        ++count;
      }
    if (count == 0)
      error->all(FLERR, "{}: pair_coeff {} {} interface names no pair of different types", STYLE,
                 arg[0], arg[1]);
    return;
  }

  Material mat;
  std::string message;
  // numbers as LAMMPS's own commands read them
  auto number = [](const std::string &text, double &value) {
    if (!utils::is_double(text)) return false;
    value = std::stod(text);
    return std::isfinite(value);
  };
  if (!parse_material(rest, mat, message, number))
    error->all(FLERR, "{}: pair_coeff {} {}: {}", STYLE, arg[0], arg[1], message);
  // a material belongs to a type: it is set for the I = J pairs of the ranges
  int count = 0;
  for (int i = std::max(ilo, jlo); i <= std::min(ihi, jhi); ++i) {
    materials_[i] = mat;
    material_set_[i] = 1;
    coeff_args_[(size_t) i * (atom->ntypes + 1) + i] = rest;
    ++count;
  }
  if (count == 0)
    error->all(FLERR,
               "{}: pair_coeff {} {}: a material is given for I = J only; for I != J use "
               "'interface discontinuous|continuous'",
               STYLE, arg[0], arg[1]);
}

/* ---------------------------------------------------------------------- */

void PairSPHSolid::init_style()
{
  if (!atom->rho_flag || !atom->esph_flag || !atom->vest_flag)
    error->all(FLERR, "{} requires atom_style sph (per-atom rho, esph and vest)", STYLE);
  if (domain->dimension != 2 && domain->dimension != 3)
    error->all(FLERR, "{} works in 2D (plane strain) or 3D", STYLE);
  for (int i = 1; i <= atom->ntypes; ++i)
    if (!material_set_[i])
      error->all(FLERR,
                 "{}: atom type {} has no material; give pair_coeff {} {} rho0 .. h .. eos .. "
                 "[strength ..]",
                 STYLE, i, i, i);

  if (modify->get_fix_by_style("^sph/solid$").empty())
    error->all(FLERR, "{} requires fix sph/solid (it integrates and stores the stress state)",
               STYLE);

  make_plan();
  if (!plan_.rz) axis_.clear();
  if (plan_.rz) {
    if (domain->dimension != 2)
      error->all(FLERR, "{}: axisymmetric yes needs a 2D box (dimension 2: x = R >= 0 the distance "
                 "from the axis, y = z along it); this box is {}D", STYLE, domain->dimension);
    if (domain->xperiodic)
      error->all(FLERR, "{}: axisymmetric yes needs a non-periodic x boundary (x = R is the distance "
                 "from the axis at x = 0); use boundary f or s in x", STYLE);
    if (!atom->rmass_flag)
      error->all(FLERR, "{}: axisymmetric yes needs per-atom masses, each the mass of its whole ring "
                 "(2 pi R rho dx dz): add 'fix ID all property/atom rmass ghost yes' and set them "
                 "with 'set ... mass'", STYLE);
    if (!half_)
      error->all(FLERR, "{}: axisymmetric yes needs pair_style sph/solid (a half neighbour list); "
                 "sph/solid/omp does not support it", STYLE);
  }
  update_kernels();
  select_passes();

  // half list with Newton's third law; the threaded variant a full list
  neighbor->add_request(this, half_ ? NeighConst::REQ_DEFAULT : NeighConst::REQ_FULL);
}

/* ----------------------------------------------------------------------
   what the passes do, from the keywords and the materials, once per run
------------------------------------------------------------------------- */

void PairSPHSolid::make_plan()
{
  const Options &o = opt_;
  Plan &p = plan_;
  p = Plan();
  p.dim = o.dim ? o.dim : domain->dimension;
  for (int i = 1; i <= atom->ntypes; ++i) {
    p.energy = p.energy || materials_[i].needs_energy();
    p.strength = p.strength || materials_[i].strength.has_shear();
    p.yields = p.yields || materials_[i].strength.yields();
    p.failure = p.failure || materials_[i].failure.active();
  }
  if (o.energy_mode == 1) p.energy = true;
  if (o.energy_mode == 0)
    for (int i = 1; i <= atom->ntypes; ++i)
      if (materials_[i].needs_energy())
        error->all(FLERR,
                   "{}: energy no, but the material of type {} depends on the internal energy "
                   "({}, {})",
                   STYLE, i, materials_[i].eos.describe(), materials_[i].strength.describe());

  // the interface model and what overrides it
  const bool riemann = o.interface == InterfaceModel::RIEMANN;
  const bool paper = o.interface == InterfaceModel::PAPER;
  p.riemann = riemann;
  p.contact = o.contact_velocity >= 0 ? o.contact_velocity == 1 : !paper;
  p.clamp = o.interface_tension >= 0 ? o.interface_tension == 0 : !paper;
  if (riemann && !p.contact)
    error->all(FLERR, "{}: interface riemann uses the interface velocity; contact_velocity no "
               "contradicts it", STYLE);
  p.reconstruct = riemann && o.reconstruction != 0;
  if (o.reconstruction == 1 && !riemann)
    error->all(FLERR, "{}: reconstruction yes needs interface riemann (it reconstructs the states of "
               "its Riemann problem)", STYLE);
  // the deviatoric rate takes the admitted contact pairs, like the density: then the
  // strain rate that loads the stress is the one whose work the stress forces do
  // across the interface (with the same side alone, a transverse mode of a loaded
  // contact grows: examples/interface-lattice)
  p.strain_contact = p.contact && o.interface_strain != 0;
  if (o.interface_strain >= 0 && !p.contact)
    error->all(FLERR, "{}: interface_strain needs contact pairs in the estimates (interface riemann or "
               "contact, or contact_velocity yes)", STYLE);
  p.correction = o.momentum_correction >= 0 ? o.momentum_correction == 1 : riemann;
  // riemann: the B of the DSPH estimate with its admitted contact pairs, whatever
  // estimate the density and the strain rate take; otherwise that of the strain rate
  p.correction_of = riemann ? EST_DSPH : o.strain;
  if (p.correction && p.correction_of == EST_SPH)
    error->all(FLERR,
               "{}: the corrected stress force (momentum_correction yes) needs the strain estimate "
               "cspm or dsph (it uses its correction matrix); got scheme strain sph",
               STYLE);
  p.any_contact = rule_.any_contact() || p.failure;
  // the density: as given, or (auto) the interface-aware summation for a scene of ideal
  // gases with the riemann interface and the DSPH density estimate, continuity otherwise
  bool all_gas = true;
  for (int i = 1; i <= atom->ntypes; ++i)
    all_gas = all_gas && materials_[i].eos.kind == SPHDSPH::EquationOfState::IDEAL_GAS &&
        materials_[i].strength.kind == SPHDSPH::Strength::NONE;
  const bool gas_default = riemann && all_gas && o.density == EST_DSPH && !o.axisymmetric;
  const int form = o.density_form >= 0 ? o.density_form : gas_default ? 2 : 0;
  p.summation = form >= 1;
  p.interface_summation = form == 2;
  // the momentum form: as given, or (auto) the standard form sigma/rho^2 that pairs with a
  // summation density for the gas scene above, the volume form otherwise
  p.volume_form = o.momentum_form >= 0 ? o.momentum_form == 1 : !(gas_default && form == 2);
  p.continuity = !p.summation;
  p.sph_rho = p.continuity && o.density == EST_SPH;
  p.sph_energy = o.energy == EST_SPH;
  p.viscosity = o.alpha > 0.0 || o.beta > 0.0;
  p.astress = o.astress_eps > 0.0;
  p.hourglass = o.hourglass > 0.0;
  p.stress_diffusion = o.stress_diffusion > 0.0;
  p.limited_viscosity = p.viscosity && o.viscosity_reconstruction;
  if (o.viscosity_reconstruction && !p.viscosity)
    error->all(FLERR, "{}: viscosity_reconstruction yes needs a viscosity (keyword viscosity "
               "alpha beta eta with alpha or beta > 0)", STYLE);
  p.ghost_velgrad = p.hourglass || p.limited_viscosity;
  // no strength, no artificial stress, an SPH (or summation) density and the SPH
  // energy form: nothing needs the velocity gradient, every term is a pair sum
  p.fused_fluid = !p.strength && !p.astress && !p.correction && !p.failure && !p.ghost_velgrad &&
      !p.stress_diffusion && !(p.viscosity && o.viscosity_switch > 0) &&
      (p.summation || o.density == EST_SPH) && (!p.energy || o.energy == EST_SPH);
  // the viscosity switch reads the velocity gradient (a fluid asking for one leaves the
  // fused pass above)
  p.rz = o.axisymmetric;
  p.axis_conservative = o.axis_conservative;
  if (o.axis_conservative && !p.rz)
    error->all(FLERR, "{}: axis conservative needs axisymmetric yes", STYLE);
  if (p.rz) {
    // the hoop terms: the velocity gradient on every path, continuity in the form
    // -rho div v (div v with v_r / R), the volume form of the stress force
    p.fused_fluid = false;
    if (p.summation)
      error->all(FLERR, "{}: axisymmetric yes needs density continuity (a kernel sum in the "
                 "meridional plane is not the density of the rings); got density {}", STYLE,
                 p.interface_summation ? "interface_summation" : "summation");
    if (p.sph_rho)
      error->all(FLERR, "{}: axisymmetric yes needs scheme density cspm or dsph (drho/dt = -rho div v "
                 "with the hoop rate v_r / R); got scheme density sph", STYLE);
    if (!p.volume_form)
      error->all(FLERR, "{}: axisymmetric yes needs momentum volume (the pair force on R sigma); got "
                 "momentum standard", STYLE);
    if (o.dim == 1)
      error->all(FLERR, "{}: axisymmetric yes works on the 2D meridional plane; dim 1 contradicts it",
                 STYLE);
  }
  p.vswitch = p.viscosity ? o.viscosity_switch : 0;
  p.switch_eps = o.switch_eps > 0.0 ? o.switch_eps : p.vswitch == 1 ? 1.0e-4 : 1.0e-6;
  const bool dens = p.continuity;
  const bool estimate_energy = p.energy;
  p.need_cspm = o.strain == EST_CSPM || (dens && o.density == EST_CSPM) ||
      (estimate_energy && o.energy == EST_CSPM) || (p.correction && p.correction_of == EST_CSPM);
  p.need_dsph = o.strain == EST_DSPH || (dens && o.density == EST_DSPH) ||
      (estimate_energy && o.energy == EST_DSPH) || (p.correction && p.correction_of == EST_DSPH);
}

void PairSPHSolid::update_kernels()
{
  const int n = atom->ntypes;
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) {
      const size_t ij = (size_t) i * (n + 1) + j;
      const double h = 0.5 * (materials_[i].h + materials_[j].h);
      hpair_[ij] = h;
      kernels_[ij].set(plan_.dim, h);
      const double wdp = opt_.astress_dp > 0.0 ? kernels_[ij].value(opt_.astress_dp) : 0.0;
      if (opt_.astress_eps > 0.0 && !(wdp > 0.0))
        error->all(FLERR,
                   "{}: artificial_stress dp = {} must be smaller than the kernel support 2h = {} "
                   "of type pair {} {}",
                   STYLE, opt_.astress_dp, 2.0 * h, i, j);
      inv_wdp_[ij] = wdp > 0.0 ? 1.0 / wdp : 0.0;
    }
}

double PairSPHSolid::init_one(int i, int j)
{
  if (!material_set_[i] || !material_set_[j])
    error->all(FLERR, "{}: type pair {} {} lacks a material for one of its types", STYLE, i, j);
  const double h = 0.5 * (materials_[i].h + materials_[j].h);
  return CubicSpline::support * h;
}

/* ----------------------------------------------------------------------
   the passes of this run: templates on the dimension and the list kind only
------------------------------------------------------------------------- */

template <int D, bool HALF> void PairSPHSolid::select_for()
{
  density_fn_ = &PairSPHSolid::density_sums<D, HALF>;
  gradient_fn_ = &PairSPHSolid::gradient_sums<D, HALF>;
  momentum_fn_ = &PairSPHSolid::momentum_pass<D, HALF>;
  finish_fn_ = &PairSPHSolid::gradient_finish<D>;
  fluid_fn_ = plan_.fused_fluid ? &PairSPHSolid::fluid_pass<D, HALF> : nullptr;
  grad_width_ = Slots<D>::width(plan_.any_contact, plan_.stress_diffusion);
}

void PairSPHSolid::select_passes()
{
  zero_gradient_ = plan_.fused_fluid;
  const int dim = plan_.dim;
  if (dim == 1)
    half_ ? select_for<1, true>() : select_for<1, false>();
  else if (dim == 2)
    half_ ? select_for<2, true>() : select_for<2, false>();
  else
    half_ ? select_for<3, true>() : select_for<3, false>();
}

/* ---------------------------------------------------------------------- */

void PairSPHSolid::grow_peratom(int nrows)
{
  AtomScratch &a = atoms_;
  // the pair sums of this run's passes: the widest row (density pass: 3 columns)
  const int cols = std::max(grad_width_, 3);
  const bool signal = plan_.correction || plan_.stress_diffusion;
  const int need = std::max(atom->nmax, nrows);
  if (need <= a.nmax && (!plan_.correction || a.bmat) && (!signal || a.signal) &&
      cols <= a.sums_cols)
    return;
  a.sums_cols = std::max(a.sums_cols, cols);
  a.nmax = std::max(a.nmax, need);
  const int n = a.nmax;
  memory->destroy(a.bmat);
  memory->destroy(a.signal);
  if (plan_.correction) memory->create(a.bmat, n, 6, "sph/solid:bmat");
  if (signal) {
    memory->create(a.signal, n, "sph/solid:signal");
    // until the first force evaluation
    for (int i = 0; i < n; ++i) a.signal[i] = plan_.correction ? opt_.bmax : 1.0;
  }
  memory->grow(sums_, n * a.sums_cols, "sph/solid:sums");
  memory->grow(a.mass, n, "sph/solid:mass");
  memory->grow(a.imass, n, "sph/solid:imass");
  memory->grow(a.rstress, n, 6, "sph/solid:rstress");
  memory->grow(a.weight, n, "sph/solid:weight");
  memory->grow(a.p, n, "sph/solid:p");
  memory->grow(a.c, n, "sph/solid:c");
  memory->grow(a.volume, n, "sph/solid:volume");
  memory->grow(a.impedance, n, "sph/solid:impedance");
  memory->grow(a.tensor, n, 6, "sph/solid:tensor");
  memory->grow(a.vswitch, n, "sph/solid:vswitch");
}

/* ---------------------------------------------------------------------- */

void PairSPHSolid::begin_step()
{
  grow_peratom();
  const int nall = atom->nlocal + atom->nghost;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const double *rho = atom->rho;
  nthreads_ = half_ ? 1 : std::max(1, comm->nthreads);
  if (!fluid_fn_) count_pairs();
  for (int i = 0; i < nall; ++i) {
    atoms_.mass[i] = rmass ? rmass[i] : mass[type[i]];
    atoms_.imass[i] = 1.0 / atoms_.mass[i];
  }
  if (plan_.summation) {
    for (int i = 0; i < nall; ++i) atoms_.volume[i] = atoms_.mass[i] / rho[i];
    clear_sums(S_NDENSITY);
    run_pass(density_fn_, list->inum);
    reverse_sums(S_NDENSITY);
    density_finish(0, list->inum);
    comm->forward_comm(this);
  }
}

void PairSPHSolid::estimate_step()
{
  const int nall = atom->nlocal + atom->nghost;
  run_pass(&PairSPHSolid::equation_of_state, nall);
  if (plan_.yields && (fluid_fn_ || update->setupflag)) check_yield_surface();
  if (fluid_fn_) return;    // the fused fluid pass needs no estimate
  if (solid_atoms_.size() < (size_t) nall) solid_atoms_.resize(nall);
  run_pass(&PairSPHSolid::pack_solid_atoms, nall);
  if (plan_.rz) build_axis_images();
  clear_sums(grad_width_);
  run_pass(gradient_fn_, list->inum);
  reverse_sums(grad_width_);
  nfallback_local_ = run_finish(finish_fn_, list->inum);
}

void PairSPHSolid::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (!state_)
    error->all(FLERR, "{}: no fix sph/solid has attached its state (the pair style runs inside "
               "fix sph/solid's step)", STYLE);
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int inum = list->inum;

  if (fluid_fn_) {
    if (zero_gradient_) {
      double **state = fix_state();
      for (int i = 0; i < nlocal; ++i) {
        for (int k = 0; k < 9; ++k) state[i][column(VELGRAD) + k] = 0.0;
        state[i][column(FLAG)] = 0.0;
      }
      zero_gradient_ = false;
    }
    if (fluid_atoms_.size() < (size_t) nall) fluid_atoms_.resize(nall);
    run_pass(&PairSPHSolid::pack_fluid_atoms, nall);
    run_pass(fluid_fn_, inum);
    nfallback_local_ = 0.0;
  } else {
    if (!update->setupflag) {
      // a step: fix sph/solid has advanced the state to t + dt from this step's L;
      // the forces from the new state
      keep_volumes_ = true;
      run_pass(&PairSPHSolid::equation_of_state, nall);
      keep_volumes_ = false;
      if (plan_.yields) check_yield_surface();
      run_pass(&PairSPHSolid::repack_solid_atoms, nall);
      if (plan_.rz) refresh_axis_records();
    }
    if (plan_.correction || plan_.ghost_velgrad || plan_.vswitch > 0) {
      // the neighbours' B for the corrected stress force, their L for the hourglass term
      // and the limited viscosity (Plan::ghost_velgrad), their viscosity switch
      forward_mode_ = 1;
      comm->forward_comm(this, (plan_.correction ? 6 : 0) + (plan_.ghost_velgrad ? 9 : 0) +
                                   (plan_.vswitch > 0 ? 1 : 0));
      forward_mode_ = 0;
    }
    if (plan_.rz) refresh_axis_gradients();
    run_pass(momentum_fn_, inum);
  }

  if (evflag) finish_tallies();
}

/* ----------------------------------------------------------------------
   the offset of each atom's pairs in pair_dwr_ (the passes may run on
   ranges of ilist in any order)
------------------------------------------------------------------------- */

void PairSPHSolid::count_pairs()
{
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  pair_offset_.resize((size_t) inum + 1);
  size_t npairs = 0;
  for (int ii = 0; ii < inum; ++ii) {
    pair_offset_[ii] = npairs;
    npairs += numneigh[ilist[ii]];
  }
  pair_offset_[inum] = npairs;
  pair_count_.resize((size_t) inum + 1);
  if (pair_dwr_.size() < npairs) {
    pair_dwr_.resize(npairs);
    pair_j_.resize(npairs);
    pair_contact_.resize(npairs);
  }
}

/* ----------------------------------------------------------------------
   run a pass over [0, n) in one piece, or in chunks shared by the threads
   (full list: each chunk writes only its own atoms)
------------------------------------------------------------------------- */

void PairSPHSolid::run_pass(Pass fn, int n)
{
  if (nthreads_ <= 1) {
    (this->*fn)(0, n);
    return;
  }
  const int nchunk = 8 * nthreads_;
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic) num_threads(nthreads_)
#endif
  for (int c = 0; c < nchunk; ++c)
    (this->*fn)((int) ((long) n * c / nchunk), (int) ((long) n * (c + 1) / nchunk));
}

double PairSPHSolid::run_finish(Finish fn, int n)
{
  if (nthreads_ <= 1) return (this->*fn)(0, n);
  const int nchunk = 8 * nthreads_;
  double total = 0.0;
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic) num_threads(nthreads_) reduction(+ : total)
#endif
  for (int c = 0; c < nchunk; ++c)
    total += (this->*fn)((int) ((long) n * c / nchunk), (int) ((long) n * (c + 1) / nchunk));
  return total;
}

/* ----------------------------------------------------------------------
   zero the pair sums of the atoms that receive them; add the ghosts' sums
   to their owners
------------------------------------------------------------------------- */

void PairSPHSolid::clear_sums(int width)
{
  sums_width_ = width;
  const int n = atom->nlocal + ((half_ && force->newton_pair) ? atom->nghost : 0);
  std::memset(sums_, 0, sizeof(double) * width * (size_t) n);
}

void PairSPHSolid::reverse_sums(int width)
{
  sums_width_ = width;
  if (half_ && force->newton_pair) comm->reverse_comm(this);
}

/* ----------------------------------------------------------------------
   forward communication of the summation density or of B; reverse
   communication of the ghosts' pair sums (half list with Newton)
------------------------------------------------------------------------- */

int PairSPHSolid::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  if (forward_mode_ == 1) {
    int m = 0;
    double **state = plan_.ghost_velgrad ? fix_state() : nullptr;
    for (int i = 0; i < n; ++i) {
      if (plan_.correction)
        for (int k = 0; k < 6; ++k) buf[m++] = atoms_.bmat[list_[i]][k];
      if (state)
        for (int k = 0; k < 9; ++k) buf[m++] = state[list_[i]][column(VELGRAD) + k];
      if (plan_.vswitch > 0) buf[m++] = atoms_.vswitch[list_[i]];
    }
    return m;
  }
  const double *rho = atom->rho;
  for (int i = 0; i < n; ++i) buf[i] = rho[list_[i]];
  return n;
}

void PairSPHSolid::unpack_forward_comm(int n, int first, double *buf)
{
  if (forward_mode_ == 1) {
    int m = 0;
    double **state = plan_.ghost_velgrad ? fix_state() : nullptr;
    for (int i = first; i < first + n; ++i) {
      if (plan_.correction)
        for (int k = 0; k < 6; ++k) atoms_.bmat[i][k] = buf[m++];
      if (state)
        for (int k = 0; k < 9; ++k) state[i][column(VELGRAD) + k] = buf[m++];
      if (plan_.vswitch > 0) atoms_.vswitch[i] = buf[m++];
    }
    return;
  }
  double *rho = atom->rho;
  for (int i = 0; i < n; ++i) rho[first + i] = buf[i];
}

int PairSPHSolid::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; ++i)
    for (int k = 0; k < sums_width_; ++k) buf[m++] = sums_row(i)[k];
  return m;
}

void PairSPHSolid::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < sums_width_; ++k) sums_row(list_[i])[k] += buf[m++];
}

/* ----------------------------------------------------------------------
   energy and virial tallies (see pair_sph_solid.h)
------------------------------------------------------------------------- */

void PairSPHSolid::ev_setup(int eflag, int vflag, int alloc)
{
  Pair::ev_setup(eflag, vflag, alloc);
  if (half_ || !vflag_either) return;
  if (atom->nmax > maxvfull_) {
    maxvfull_ = atom->nmax;
    memory->destroy(vfull_);
    memory->create(vfull_, maxvfull_, 6, "sph/solid:vfull");
  }
  if (atom->nlocal > 0) std::memset(&vfull_[0][0], 0, sizeof(double) * 6 * (size_t) atom->nlocal);
}

// pair (i, j) with the force fij on i (-fij on j) and dx = x_i - x_j, dim
// components: x_ij (x) F_ij in LAMMPS's order xx yy zz xy xz yz (xy = dx_x F_y,
// as the virial of the atoms' forces sum x_i (x) f_i)
void PairSPHSolid::tally_virial(int i, int j, const double *fij, const double *dx, int dim)
{
  double v[6] = {dx[0] * fij[0], 0.0, 0.0, 0.0, 0.0, 0.0};
  if (dim > 1) {
    v[1] = dx[1] * fij[1];
    v[3] = dx[0] * fij[1];
  }
  if (dim > 2) {
    v[2] = dx[2] * fij[2];
    v[4] = dx[0] * fij[2];
    v[5] = dx[1] * fij[2];
  }
  if (!half_) {
    // full list: this visit is i's half; j's half comes from the visit of (j, i)
    double *vi = vfull_[i];
    for (int k = 0; k < 6; ++k) vi[k] += 0.5 * v[k];
    return;
  }
  // half list: each pair once; with newton off a pair with a ghost is also
  // visited by the ghost's owner, and each side counts its own half
  const bool newton = force->newton_pair;
  const int nlocal = atom->nlocal;
  const double wi = (newton || i < nlocal) ? 0.5 : 0.0;
  const double wj = (newton || j < nlocal) ? 0.5 : 0.0;
  if (vflag_global)
    for (int k = 0; k < 6; ++k) virial[k] += (wi + wj) * v[k];
  if (vflag_atom)
    for (int k = 0; k < 6; ++k) {
      vatom[i][k] += wi * v[k];
      vatom[j][k] += wj * v[k];
    }
}

// a central pair force F_ij = fscal dx
void PairSPHSolid::tally_virial(int i, int j, double fscal, const double *dx, int dim)
{
  double fij[3] = {0.0, 0.0, 0.0};
  for (int k = 0; k < dim; ++k) fij[k] = fscal * dx[k];
  tally_virial(i, j, fij, dx, dim);
}

// end of compute(): the energy sum_i m_i e_i (so that etotal = KE + sum m e) and,
// with the full list, the owned atoms' virial halves
void PairSPHSolid::finish_tallies()
{
  const int nlocal = atom->nlocal;
  if (eflag_either) {
    const double *e = atom->esph;
    for (int i = 0; i < nlocal; ++i) {
      const double ei = atoms_.mass[i] * e[i];
      if (eflag_global) eng_vdwl += ei;
      if (eflag_atom) eatom[i] += ei;
    }
  }
  if (!half_ && vflag_either)
    for (int i = 0; i < nlocal; ++i)
      for (int k = 0; k < 6; ++k) {
        if (vflag_global) virial[k] += vfull_[i][k];
        if (vflag_atom) vatom[i][k] += vfull_[i][k];
      }
}

/* ----------------------------------------------------------------------
   restart: the pair_style and pair_coeff arguments, re-parsed on reading
------------------------------------------------------------------------- */

namespace {
void write_strings(FILE *fp, const std::vector<std::string> &v)
{
  int n = (int) v.size();
  fwrite(&n, sizeof(int), 1, fp);
  for (const auto &s : v) {
    int len = (int) s.size() + 1;
    fwrite(&len, sizeof(int), 1, fp);
    fwrite(s.c_str(), sizeof(char), len, fp);
  }
}

std::vector<std::string> read_strings(FILE *fp, LAMMPS *lmp, int me)
{
  int n = 0;
  if (me == 0) utils::sfread(FLERR, &n, sizeof(int), 1, fp, nullptr, lmp->error);
  MPI_Bcast(&n, 1, MPI_INT, 0, lmp->world);
  std::vector<std::string> out;
  for (int k = 0; k < n; ++k) {
    int len = 0;
    if (me == 0) utils::sfread(FLERR, &len, sizeof(int), 1, fp, nullptr, lmp->error);
    MPI_Bcast(&len, 1, MPI_INT, 0, lmp->world);
    std::vector<char> buf(len);
    if (me == 0) utils::sfread(FLERR, buf.data(), sizeof(char), len, fp, nullptr, lmp->error);
    MPI_Bcast(buf.data(), len, MPI_CHAR, 0, lmp->world);
    out.emplace_back(buf.data());
  }
  return out;
}
}    // namespace

void PairSPHSolid::write_restart(FILE *fp)
{
  write_strings(fp, settings_args_);
  const int n = atom->ntypes;
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j) write_strings(fp, coeff_args_[(size_t) i * (n + 1) + j]);
}

void PairSPHSolid::read_restart(FILE *fp)
{
  const int me = comm->me;
  auto sargs = read_strings(fp, lmp, me);
  std::vector<char *> argv;
  for (auto &s : sargs) argv.push_back(const_cast<char *>(s.c_str()));
  settings((int) argv.size(), argv.data());
  allocate();
  const int n = atom->ntypes;
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j) {
      auto cargs = read_strings(fp, lmp, me);
      if (cargs.empty()) continue;
      std::vector<std::string> full = {std::to_string(i), std::to_string(j)};
      full.insert(full.end(), cargs.begin(), cargs.end());
      std::vector<char *> cv;
      for (auto &s : full) cv.push_back(const_cast<char *>(s.c_str()));
      coeff((int) cv.size(), cv.data());
    }
}

/* ---------------------------------------------------------------------- */

double PairSPHSolid::memory_usage()
{
  return (double) atoms_.nmax * (18 + 6 * (plan_.correction ? 1 : 0) + atoms_.sums_cols) * sizeof(double) +
      (double) pair_dwr_.capacity() * (sizeof(double) + sizeof(int) + sizeof(char)) +
      (double) pair_offset_.capacity() * sizeof(size_t) +
      (double) fluid_atoms_.capacity() * sizeof(FluidAtom) +
      (double) solid_atoms_.capacity() * sizeof(SolidAtom);
}

void *PairSPHSolid::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "fallbacks") == 0) {
    MPI_Allreduce(&nfallback_local_, &nfallback_, 1, MPI_DOUBLE, MPI_SUM, world);
    return (void *) &nfallback_;
  }
  return nullptr;
}
