/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/solid,PairSPHSolid);
// clang-format on
#else

#ifndef LMP_PAIR_SPH_SOLID_H
#define LMP_PAIR_SPH_SOLID_H

#include "pair.h"
#include "sph_axis.h"
#include "sph_interface.h"
#include "sph_kernel.h"
#include "sph_material.h"

#include <cmath>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairSPHSolid : public Pair {
 public:
  using Estimate = SPHDSPH::Estimate;
  static constexpr Estimate EST_SPH = SPHDSPH::EST_SPH, EST_CSPM = SPHDSPH::EST_CSPM,
                            EST_DSPH = SPHDSPH::EST_DSPH;

  // the keywords of pair_style, as given (defaults in the initialisers)
  struct Options {
    int density_form = -1;    // -1 auto (as the interface model says), 0 continuity, 1 summation,
                              // 2 interface_summation
    Estimate density = EST_DSPH, strain = EST_DSPH, energy = EST_SPH;
    double alpha = 0.0, beta = 0.0, eta = 0.1;    // Monaghan viscosity
    double hourglass = 0.0;    // viscosity on the linear-reconstruction residual, same side
    double stress_diffusion = 0.0;    // diffusion of the stress's reconstruction residual
    bool viscosity_reconstruction = false;    // Pi on the limited reconstructed jump
    int viscosity_switch = 0;     // 0 none (constant alpha), 1 balsara, 2 compression
    double switch_eps = -1.0;     // the floor eps c/h of the switch's denominator (-1: default)
    SPHDSPH::InterfaceModel interface = SPHDSPH::InterfaceModel::RIEMANN;
    int contact_velocity = -1, interface_tension = -1;    // -1: as the interface model says
    int momentum_form = -1;    // -1 auto, 0 standard sigma/rho^2, 1 volume (sigma_i + sigma_j)/(rho_i rho_j)
    double astress_eps = 0.0, astress_dp = 0.0;    // artificial stress
    int astress_n = 4;
    int momentum_correction = -1;    // -1: as the interface model says
    int interface_strain = -1;    // deviatoric rate: -1 as the interface model says, 0 same side, 1 + contact pairs
    int reconstruction = -1;    // riemann: states extrapolated to the pair midpoint (-1: yes)
    double bmax = 2.0;
    int energy_mode = -1;    // -1 auto, 0 no, 1 yes
    int dim = 0;             // kernel dimension: 0 = the box dimension
    double rcond = 1.0e-3, amin = 0.0;
    bool density_trace = false;    // continuity: div v = D tr(G)/tr(A)
    bool axisymmetric = false;     // 2D box as the meridional plane x = R >= 0, y = z
    bool axis_conservative = false;    // axis images: even continuation of R sigma (else odd)
  };

  // what the passes do, resolved from the options and the materials before the loops
  struct Plan {
    int dim = 3;
    bool continuity = true, sph_rho = false;    // SPH continuity sum in the gradient pass
    bool summation = false;              // rho from a kernel sum at each force evaluation
    bool volume_form = true;             // momentum: volume form, else standard
    bool interface_summation = false;    // ... SPH sum, foreign neighbours filled with own density
    bool energy = false, sph_energy = true;      // integrate e; SPH (pair) energy form
    bool strength = false, yields = false;
    bool viscosity = false, astress = false;
    int vswitch = 0;                // Pi scaled by a per-atom switch from L: 0 none, 1 balsara,
                                    // 2 compression (Options::viscosity_switch)
    double switch_eps = 0.0;
    bool hourglass = false;         // same-side pairs: viscosity on the reconstruction residual
    bool limited_viscosity = false;    // same-side pairs: Pi on the limited reconstructed jump
    bool ghost_velgrad = false;     // the momentum pass reads the neighbours' L (hourglass, limited)
    bool stress_diffusion = false;  // same-side pairs: diffuse the stress residual (as a strain)
    bool clamp = true;              // contact pairs transmit no tension
    bool contact = false;           // contact pairs enter DSPH with an interface velocity
    bool riemann = false;           // ... the acoustic Riemann velocity of pairs in compression
    bool reconstruct = false;       // ... from the normal velocities extrapolated with the last L
    bool strain_contact = false;    // the strain-rate DSPH estimate takes the contact pairs too
    bool correction = false;        // corrected stress force B grad W
    Estimate correction_of = EST_DSPH;    // the estimate whose B the forces use
    bool any_contact = false;       // some type pair is discontinuous (or failure: cracks)
    bool failure = false;           // some material has a failure model (damage)
    bool fused_fluid = false;       // no velocity gradient needed: one fused pass
    bool need_cspm = false, need_dsph = false;
    bool rz = false;                // axisymmetric (Options::axisymmetric)
    bool axis_conservative = false;    // Options::axis_conservative
  };

  PairSPHSolid(class LAMMPS *);
  ~PairSPHSolid() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override {}
  void read_restart_settings(FILE *) override {}
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // the active pair_style sph/solid or sph/solid/omp (nullptr if none)
  static PairSPHSolid *find(class Force *force);

  // The step as fix sph/solid runs it (its pre_force and setup_pre_force hooks): the
  // estimates of this step from the state at its start, then the fix advances the state,
  // then compute() evaluates the forces.  The pair style never calls the fix.
  void attach_state(double ***state) { state_ = state; }
  void begin_step();       // per-atom storage, masses, the summation density
  void estimate_step();    // the equation of state, the kernel sums, L and the rates
  // the fix communicates the ghosts' stress (and last L) before estimate_step()
  bool needs_stress_ghosts() const { return plan_.strength || plan_.reconstruct; }

  // used by fix sph/solid, fix sph/solid/dt and compute sph/solid/atom
  const SPHDSPH::Material &material(int type) const { return materials_[type]; }
  bool density_summation() const { return plan_.summation; }
  // continuity in the form drho/dt = -rho div v (CSPM, DSPH) rather than the SPH sum
  bool density_rate_proportional() const { return plan_.continuity && !plan_.sph_rho; }
  bool needs_energy() const { return plan_.energy; }
  // the energy rate is the work of the pair forces (the SPH energy form): booked at the
  // step's velocity v(t+dt/2), completed by fix sph/solid at the final kick
  bool pair_work_energy() const { return plan_.energy && plan_.sph_energy; }
  bool has_strength() const { return plan_.strength; }
  bool has_failure() const { return plan_.failure; }
  // the Riemann states are reconstructed with each atom's L of the last step: the fix
  // communicates it to the ghosts with the stress
  bool reconstructs() const { return plan_.reconstruct; }
  const double *pressure() const { return atoms_.p; }
  const double *sound_speed() const { return atoms_.c; }
  double smoothing_length(int type) const { return materials_[type].h; }
  // false for a fluid on the fused pass: no velocity gradient (state L stays 0)
  bool velocity_gradient() const { return !plan_.fused_fluid; }
  // per owned atom, the factor of c_i in the time-step criterion (fix sph/solid/dt):
  // lambda_max(B_i) of the corrected forces times the stress diffusion's (nullptr: 1)
  const double *signal_scale() const
  {
    return (plan_.correction || plan_.stress_diffusion) ? atoms_.signal : nullptr;
  }
  // the largest sigma_vm / Y over the owned atoms of yielding materials in the
  // stresses of the last force evaluation (0 if none yields)
  double yield_ratio_local() const { return yield_ratio_; }

 protected:
  Options opt_;
  Plan plan_;
  std::vector<std::string> settings_args_;

  // per type
  std::vector<SPHDSPH::Material> materials_;
  std::vector<std::vector<std::string>> coeff_args_;    // for restart
  std::vector<char> material_set_;
  SPHDSPH::InterfaceRule rule_;
  std::vector<SPHDSPH::CubicSpline> kernels_;    // per type pair, (n+1)^2
  std::vector<double> hpair_;                    // h_ij
  std::vector<double> inv_wdp_;                  // 1 / W(dp) per type pair (artificial stress)

  // Per-atom scratch of one force evaluation, owned and ghost atoms (rebuilt
  // every step; nothing here migrates or is restarted).  Ghost values come from
  // the owners' communicated state (rho, S, B) through the equation of state.
  struct AtomScratch {
    int nmax = 0;
    int sums_cols = 0;                    // the columns of a row of sums_ allocated
    double *p = nullptr, *c = nullptr;    // pressure, longitudinal sound speed
    double *volume = nullptr;             // V = m/rho
    double *impedance = nullptr;          // Z = rho c
    double *mass = nullptr, *imass = nullptr;
    double *weight = nullptr;             // factor of a pair term: m (standard) or V (volume form)
    double **tensor = nullptr;            // sigma/rho^2 (standard) or sigma (volume form)
    double **rstress = nullptr;           // artificial stress R (weighted like tensor)
    double **bmat = nullptr;              // B = A^-1 of the estimate the forces use (6-vector)
    double *signal = nullptr;             // lambda_max(B) x the diffusion factor (signal_scale)
    double *vswitch = nullptr;            // the viscosity switch's factor, from L (owned; ghosts by comm)
  } atoms_;

  // the pairs within the cutoff, found by the gradient pass and reused by the
  // momentum pass: neighbour j, dW/dr / r and the coupling of a contact pair
  // (1: a contact pair in the estimates and the forces), atom ilist[ii]'s from
  // pair_offset_[ii], pair_count_[ii] of them
  std::vector<double> pair_dwr_;
  std::vector<int> pair_j_;
  std::vector<char> pair_contact_;
  std::vector<size_t> pair_offset_;
  std::vector<int> pair_count_;

  // Per-atom sums of the pair passes, owned and ghost atoms, one row of
  // sums_width_ doubles per atom; with a half list and Newton's third law the
  // ghosts' sums are added to their owners (reverse comm).  Gradient pass
  // (layout Slots<D>): same-side G (DxD) and A (symmetric, D(D+1)/2), the SPH
  // continuity sum, the far-neighbour count, and, when some type pair is
  // discontinuous, far-side and contact G and A.  Density summation: sum m W, sum V W.
  template <int D> struct Slots {
    static constexpr int NA = D * (D + 1) / 2;
    static constexpr int G = 0, A = D * D, RHODOT = A + NA, NFAR = RHODOT + 1;
    static constexpr int GFAR = NFAR + 1, AFAR = GFAR + D * D, GCON = AFAR + NA,
                         ACON = GCON + D * D, ALL = ACON + NA;
    // stress diffusion: sum V F dsigma (NA), sum V F x_ji (D), sum V F (the bound of its
    // rate, for the time step), sum V dsigma grad W (NA D)
    static constexpr int SLAP = ALL, SXR = SLAP + NA, SF = SXR + D, SGRAD = SF + 1,
                         EXT = SGRAD + NA * D;
    static constexpr int width(bool far, bool diffusion = false)
    {
      return diffusion ? EXT : (far ? ALL : GFAR);
    }
  };
  enum { S_MW = 0, S_VW = 1, S_NDENSITY = 2, S_MAXCOLS = Slots<3>::EXT };
  double *sums_;
  int sums_width_;    // the columns of a row (and communicated) this pass
  int grad_width_;    // the row width of the gradient pass
  double *sums_row(int i) const { return sums_ + (size_t) i * sums_width_; }

  // half list + Newton (pair_style sph/solid) or full list, each atom summing
  // only its own terms so that threads need no reduction (sph/solid/omp)
  bool half_;
  int nthreads_;
  int forward_mode_;    // what pack_forward_comm sends: 0 rho, 1 B
  double nfallback_, nfallback_local_;
  double yield_ratio_;

  // fix sph/solid's per-atom state (sph_state.h), given by the fix (attach_state)
  double ***state_ = nullptr;
  double **fix_state() const { return *state_; }

  // what the passes read of a neighbour, in one record per atom (64-byte aligned:
  // the gradient pass reads the first cache line only)
  struct alignas(64) SolidAtom {
    double x[3], v[3], V, m;    // position, estimated velocity, volume m/rho, mass
    double Z, t[6], w, im;      // impedance rho c, sigma/rho^2 (or sigma), pair weight, 1/m
    double c, rho;
    double vw[3];               // the velocity of the pair work: v(t+dt/2), or the predicted
                                // v(t+dt) with the CSPM/DSPH energy forms
    double D;                   // damage (failure); 0 without
  };
  std::vector<SolidAtom> solid_atoms_;
  // the fused fluid pass reads less
  struct FluidAtom {
    double x[3], v[3];
    double t, w, m, im, c, rho;    // -p/rho^2 (or -p), pair weight, m, 1/m, c, rho
  };
  std::vector<FluidAtom> fluid_atoms_;
  bool zero_gradient_;    // the fused pass starts: set the state's L to 0 once
  bool keep_volumes_;     // the equation of state after the state update keeps V

  // the axisymmetric mode (pair_sph_solid_axis.cpp, sph_axis.h)
  SPHDSPH::AxisImages axis_;
  void build_axis_images();
  void refresh_axis_records();
  void refresh_axis_gradients();
  void check_axis_positions();
  // the arrays the passes index: atom types and fix sph/solid's state rows, with the
  // axis images' appended in the axisymmetric mode
  const int *pass_types() const;
  double *const *state_rows() const;
  // the factor turning a record's t into sigma: 1 (volume form), rho^2 (standard form),
  // 1/R (axisymmetric: t = R sigma)
  double stress_scale(const SolidAtom &a) const
  {
    return plan_.rz ? 1.0 / std::fabs(a.x[0]) : plan_.volume_form ? 1.0 : a.rho * a.rho;
  }
  // the mass of the viscosity's pair term m_i m_j Pi_ij: m, or m / sqrt(2 pi R) in the
  // axisymmetric mode (the pair term m_i m_j Pi / (2 pi sqrt(R_i R_j)))
  double pair_mass(int i) const;

  // the passes, chosen once per run (dimension and list kind are template
  // parameters; every other option is read from plan_)
  using Pass = void (PairSPHSolid::*)(int, int);
  using Finish = double (PairSPHSolid::*)(int, int);
  Pass density_fn_, gradient_fn_, momentum_fn_, fluid_fn_;
  Finish finish_fn_;
  template <int D, bool HALF> void select_for();
  void select_passes();

  // set-up (pair_sph_solid.cpp)
  void allocate();
  void make_plan();
  void update_kernels();
  void grow_peratom(int nrows = 0);    // rows for nmax atoms, or nrows if more
  void count_pairs();
  void run_pass(Pass fn, int n);
  double run_finish(Finish fn, int n);
  void clear_sums(int width);
  void reverse_sums(int width);
  Estimate parse_estimate(const char *word, const char *what);

  // the per-atom and per-pair passes (pair_sph_solid_passes.cpp)
  void equation_of_state(int from, int to);
  void artificial_stress(int i, double weight);
  void check_yield_surface();
  void pack_solid_atoms(int from, int to);
  void repack_solid_atoms(int from, int to);
  void pack_fluid_atoms(int from, int to);
  template <int D, bool HALF> void density_sums(int iifrom, int iito);
  void density_finish(int iifrom, int iito);
  template <int D, bool HALF> void gradient_sums(int iifrom, int iito);
  template <int D> double gradient_finish(int iifrom, int iito);
  template <int D> double trace_divergence(const double *sums, Estimate est, bool far) const;
  template <int D>
  double stress_diffusion_strain(int i, const double *sums, double lb, double e[3][3]) const;
  template <int D, bool HALF> void momentum_pass(int iifrom, int iito);
  template <int D, bool HALF> void fluid_pass(int iifrom, int iito);

  // Energy and virial as LAMMPS expects them (thermo pe and press, compute
  // pe/atom and stress/atom).  The energy is the internal energy, sum_i m_i e_i,
  // one term per atom; the virial is the pair virial sum_pairs x_ij (x) F_ij of
  // the pairwise (F_ij = -F_ji, not central) forces, half of each pair to each
  // atom.  tally_virial() is called once per pair visit when vflag_either is
  // set, with the force fij on i (or fscal of a central fij = fscal dx),
  // dx = x_i - x_j and the dimension of the pass; with the full list
  // (sph/solid/omp) each pair is visited from both atoms and each visit adds
  // its atom's half to vfull_ (a row per owned atom, so threads never share a
  // row), summed in order by finish_tallies().
  void ev_setup(int, int, int alloc = 1) override;
  void tally_virial(int i, int j, const double *fij, const double *dx, int dim);
  void tally_virial(int i, int j, double fscal, const double *dx, int dim);
  void finish_tallies();
  double **vfull_;
  int maxvfull_;
};

}    // namespace LAMMPS_NS

#endif
#endif
