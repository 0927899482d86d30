/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
   The per-atom solid state owned by fix sph/solid: one row per atom, named
   fields (column(F) is the first column of field F), in contiguous groups:
     PHYSICAL  carried from step to step: migrates with its atom and is
               written to restart files
     STEP      the start-of-step values of the predictor-corrector: migrate
               (atoms move between ranks inside a step), not in restart files
     SCRATCH   written by the force evaluation and read in the same step:
               neither migrates nor is restarted
   Symmetric tensors are stored as xx, yy, zz, xy, xz, yz; the velocity
   gradient L^{ab} = dv^a/dx^b as a full 3x3 row-major block.
------------------------------------------------------------------------- */

#ifndef LMP_SPH_STATE_H
#define LMP_SPH_STATE_H

namespace LAMMPS_NS {
namespace SPHDSPH {

enum class StateGroup { PHYSICAL, STEP, SCRATCH };

enum Field : int {
  // physical state
  STRESS_DEV = 0,    // deviatoric stress S (6)
  EPSP,              // equivalent plastic strain
  PLASTIC_WORK,      // plastic work per unit mass (Taylor-Quinney heating)
  STRAIN,            // accumulated (small) strain, integral of the strain rate (6)
  YIELD,             // yield stress of the current state
  RATE,              // equivalent total strain rate sqrt(2/3 e':e') of the last step
  // the rates of the last completed step, so that a continued or restarted run
  // goes on exactly as one run would (the set-up force evaluation replaces them)
  LAST_VELGRAD,      // (9)
  LAST_FORCE,        // (3)
  LAST_DRHO,
  LAST_DE,
  LAST_FLAG,
  LAST_RHO,          // density (with density summation the set-up evaluation changes it)
  DAMAGE,            // damage D in [0, 1] of the failure model (sph_failure.h)
  FLAW_STRAIN,       // activation strain of the atom's weakest flaw (grady-kipp; 0: not drawn)
  // start of the step
  RHO0,
  E0,
  STRESS0,           // (6)
  DRHO0,             // drho/dt and de/dt at the start of the step (a fluid's trapezoid)
  DE0,
  EPSP0,
  PLASTIC_WORK0,
  DAMAGE0,
  // scratch of the force evaluation
  VELGRAD,           // velocity gradient of the strain-rate estimate (9)
  FLAG,              // correction fallback flag: 1 CSPM, 2 DSPH
  VPRED,             // the predicted velocity v(t) + dt a(t) of a step: the pair work's
                     // with the CSPM/DSPH energy forms (3)
  PAIR_FORCE,        // the force of this step's force evaluation, before other fixes add
                     // theirs: the part of the pair work booked at the final kick (3)
  NFIELDS
};

struct FieldSpec {
  const char *name;
  int width;
  StateGroup group;
};

// in the order of Field: the groups are contiguous, PHYSICAL first, then STEP, SCRATCH
inline constexpr FieldSpec FIELD_SPECS[NFIELDS] = {
    {"stress_dev", 6, StateGroup::PHYSICAL},  {"epsp", 1, StateGroup::PHYSICAL},
    {"plastic_work", 1, StateGroup::PHYSICAL}, {"strain", 6, StateGroup::PHYSICAL},
    {"yield", 1, StateGroup::PHYSICAL},        {"rate", 1, StateGroup::PHYSICAL},
    {"last_velgrad", 9, StateGroup::PHYSICAL}, {"last_force", 3, StateGroup::PHYSICAL},
    {"last_drho", 1, StateGroup::PHYSICAL},    {"last_de", 1, StateGroup::PHYSICAL},
    {"last_flag", 1, StateGroup::PHYSICAL},    {"last_rho", 1, StateGroup::PHYSICAL},
    {"damage", 1, StateGroup::PHYSICAL},       {"flaw_strain", 1, StateGroup::PHYSICAL},
    {"rho0", 1, StateGroup::STEP},
    {"e0", 1, StateGroup::STEP},               {"stress0", 6, StateGroup::STEP},
    {"drho0", 1, StateGroup::STEP},            {"de0", 1, StateGroup::STEP},
    {"epsp0", 1, StateGroup::STEP},
    {"plastic_work0", 1, StateGroup::STEP},    {"damage0", 1, StateGroup::STEP},
    {"velgrad", 9, StateGroup::SCRATCH},
    {"flag", 1, StateGroup::SCRATCH},          {"vpred", 3, StateGroup::SCRATCH},
    {"pair_force", 3, StateGroup::SCRATCH}};

// the column of the first component of field f in a state row
constexpr int column(Field f)
{
  int c = 0;
  for (int k = 0; k < f; ++k) c += FIELD_SPECS[k].width;
  return c;
}

// the number of leading columns of a row that belong to the groups up to g
constexpr int columns_through(StateGroup g)
{
  int c = 0;
  for (int k = 0; k < NFIELDS; ++k)
    if ((int) FIELD_SPECS[k].group <= (int) g) c += FIELD_SPECS[k].width;
  return c;
}

constexpr int STATE_COLUMNS = column(NFIELDS);
constexpr int PHYSICAL_COLUMNS = columns_through(StateGroup::PHYSICAL);    // restart
constexpr int MIGRATING_COLUMNS = columns_through(StateGroup::STEP);       // exchange

// index of component (a, b) of a symmetric tensor in the 6-vector layout
constexpr int voigt(int a, int b)
{
  // {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}}: folds to a constant in unrolled loops
  return a == b ? a : a + b + 2;
}

}    // namespace SPHDSPH
}    // namespace LAMMPS_NS

#endif
