/* ----------------------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
   compute sph/solid/atom: per-atom pressure, stress, von Mises stress,
   plastic strain, temperature, strain, ..., chosen by name.
------------------------------------------------------------------------- */

#include "compute_sph_solid_atom.h"

#include "atom.h"
#include "error.h"
#include "fix_sph_solid.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pair_sph_solid.h"
#include "update.h"

#include "sph_failure.h"
#include "sph_state.h"
#include "sph_stress_update.h"

#include <string>

using namespace LAMMPS_NS;
using namespace SPHDSPH;

static constexpr const char *STYLE = "Compute sph/solid/atom";

namespace {
const char *const COMPONENTS[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};

struct Name {
  const char *name;
  ComputeSPHSolidAtom::Quantity q;
  bool tensor;
};
const Name NAMES[] = {{"pressure", ComputeSPHSolidAtom::Q_PRESSURE, false},
                      {"stress", ComputeSPHSolidAtom::Q_STRESS, true},
                      {"stress_dev", ComputeSPHSolidAtom::Q_STRESS_DEV, true},
                      {"von_mises", ComputeSPHSolidAtom::Q_VON_MISES, false},
                      {"epsp", ComputeSPHSolidAtom::Q_EPSP, false},
                      {"temperature", ComputeSPHSolidAtom::Q_TEMPERATURE, false},
                      {"strain", ComputeSPHSolidAtom::Q_STRAIN, true},
                      {"fallback", ComputeSPHSolidAtom::Q_FALLBACK, false},
                      {"yield", ComputeSPHSolidAtom::Q_YIELD, false},
                      {"rate", ComputeSPHSolidAtom::Q_RATE, false},
                      {"rho_rel", ComputeSPHSolidAtom::Q_RHO_REL, false},
                      {"energy", ComputeSPHSolidAtom::Q_ENERGY, false},
                      {"yield_ratio", ComputeSPHSolidAtom::Q_YIELD_RATIO, false},
                      {"plastic_work", ComputeSPHSolidAtom::Q_PLASTIC_WORK, false},
                      {"damage", ComputeSPHSolidAtom::Q_DAMAGE, false}};

// the default columns (no keywords): the 21 of earlier versions, in their order
const char *const DEFAULT_COLUMNS[] = {
    "pressure",  "stress/xx", "stress/yy", "stress/zz", "stress/xy", "stress/xz", "stress/yz",
    "von_mises", "epsp",      "temperature", "strain/xx", "strain/yy", "strain/zz", "strain/xy",
    "strain/xz", "strain/yz", "fallback",  "yield",     "rate",      "rho_rel",   "energy"};

// the hoop components of the axisymmetric mode (pair_style sph/solid axisymmetric yes:
// x = R, y = z, the third axis theta)
struct Alias {
  const char *name;
  ComputeSPHSolidAtom::Column col;
};
const Alias ALIASES[] = {{"hoop_stress", {ComputeSPHSolidAtom::Q_STRESS, 2}},
                         {"hoop_strain", {ComputeSPHSolidAtom::Q_STRAIN, 2}}};

// "name" or "name/component" -> column; false if unknown
bool lookup(const std::string &word, ComputeSPHSolidAtom::Column &col)
{
  for (const auto &a : ALIASES)
    if (word == a.name) {
      col = a.col;
      return true;
    }
  const size_t slash = word.find('/');
  const std::string base = word.substr(0, slash);
  for (const auto &n : NAMES) {
    if (base != n.name) continue;
    if (!n.tensor) {
      if (slash != std::string::npos) return false;
      col = {n.q, 0};
      return true;
    }
    if (slash == std::string::npos) return false;
    const std::string comp = word.substr(slash + 1);
    for (int k = 0; k < 6; ++k)
      if (comp == COMPONENTS[k]) {
        col = {n.q, k};
        return true;
      }
    return false;
  }
  return false;
}
}    // namespace

ComputeSPHSolidAtom::ComputeSPHSolidAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax_(0), out_(nullptr), vector_out_(nullptr), pair_(nullptr),
    fix_(nullptr)
{
  if (!atom->rho_flag) error->all(FLERR, "{} requires atom_style sph", STYLE);
  std::vector<std::string> words;
  if (narg == 3)
    words.assign(std::begin(DEFAULT_COLUMNS), std::end(DEFAULT_COLUMNS));
  else
    words.assign(arg + 3, arg + narg);
  for (const auto &w : words) {
    Column col{};
    if (!lookup(w, col))
      error->all(FLERR,
                 "{}: unknown output '{}'; expected pressure, stress/C, stress_dev/C, von_mises, "
                 "epsp, temperature, strain/C, fallback, yield, rate, rho_rel, energy, "
                 "yield_ratio, plastic_work, damage, hoop_stress or hoop_strain (C = xx, yy, zz, "
                 "xy, xz or yz)",
                 STYLE, w);
    columns_.push_back(col);
  }
  peratom_flag = 1;
  size_peratom_cols = columns_.size() == 1 ? 0 : (int) columns_.size();
}

ComputeSPHSolidAtom::~ComputeSPHSolidAtom()
{
  memory->destroy(out_);
  memory->destroy(vector_out_);
}

void ComputeSPHSolidAtom::init()
{
  pair_ = PairSPHSolid::find(force);
  if (!pair_) error->all(FLERR, "{} requires pair_style sph/solid (or sph/solid/omp)", STYLE);
  auto fixes = modify->get_fix_by_style("^sph/solid$");
  if (fixes.empty()) error->all(FLERR, "{} requires fix sph/solid", STYLE);
  fix_ = dynamic_cast<FixSPHSolid *>(fixes[0]);
  if (!fix_) error->all(FLERR, "{}: fix sph/solid is not the SPH-DSPH fix", STYLE);
}

void ComputeSPHSolidAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  const int ncols = (int) columns_.size();
  if (atom->nmax > nmax_) {
    nmax_ = atom->nmax;
    if (ncols == 1) {
      memory->destroy(vector_out_);
      memory->create(vector_out_, nmax_, "sph/solid/atom:out");
      vector_atom = vector_out_;
    } else {
      memory->destroy(out_);
      memory->create(out_, nmax_, ncols, "sph/solid/atom:out");
      array_atom = out_;
    }
  }
  const double *rho = atom->rho, *e = atom->esph;
  const int *type = atom->type, *mask = atom->mask;
  double **state = fix_->state();
  for (int i = 0; i < atom->nlocal; ++i) {
    double *o = ncols == 1 ? vector_out_ + i : out_[i];
    for (int k = 0; k < ncols; ++k) o[k] = 0.0;
    if (!(mask[i] & groupbit)) continue;
    const Material &mat = pair_->material(type[i]);
    const double *st = state[i];
    const double *S = st + column(STRESS_DEV);
    const bool yields = mat.strength.yields();
    // the total stress is the effective one the forces see (of a damaged atom)
    const double Ds = failure::stress_damage(mat.failure, st[column(DAMAGE)]);
    const bool damaged = mat.failure.active() && Ds > 0.0;
    for (int k = 0; k < ncols; ++k) {
      const int c = columns_[k].component;
      double value = 0.0;
      switch (columns_[k].q) {
        case Q_PRESSURE: value = mat.eos.pressure(rho[i], e[i]); break;
        case Q_STRESS: {
          const double p = mat.eos.pressure(rho[i], e[i]);
          value = damaged ? failure::deviatoric_factor(Ds) * S[c] -
                  (c < 3 ? failure::effective_pressure(p, Ds) : 0.0)
                          : S[c] - (c < 3 ? p : 0.0);
          break;
        }
        case Q_STRESS_DEV: value = S[c]; break;
        case Q_VON_MISES: value = von_mises(S); break;
        case Q_EPSP: value = st[column(EPSP)]; break;
        case Q_TEMPERATURE: value = mat.temperature(e[i], st[column(PLASTIC_WORK)]); break;
        case Q_STRAIN: value = st[column(STRAIN) + c]; break;
        case Q_FALLBACK: value = st[column(FLAG)]; break;
        case Q_YIELD: value = yields ? st[column(YIELD)] : 0.0; break;
        case Q_RATE: value = st[column(RATE)]; break;
        case Q_RHO_REL: value = rho[i] / mat.rho0 - 1.0; break;
        case Q_ENERGY: value = e[i]; break;
        case Q_YIELD_RATIO: {
          const double Y = st[column(YIELD)], svm = von_mises(S);
          value = (yields && svm > 0.0) ? (Y > 0.0 ? svm / Y : HUGE_VAL) : 0.0;
          break;
        }
        case Q_PLASTIC_WORK: value = st[column(PLASTIC_WORK)]; break;
        case Q_DAMAGE: value = st[column(DAMAGE)]; break;
      }
      o[k] = value;
    }
  }
}

double ComputeSPHSolidAtom::memory_usage()
{
  return (double) nmax_ * columns_.size() * sizeof(double);
}
