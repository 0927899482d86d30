/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.
   Failure models (doc/pair_sph_solid.rst, "Failure"): the per-material
   parameters (a value type in the Material) and each equation a small
   function next to its formula, called by fix sph/solid (damage_stage) and
   by pair sph/solid (the effective stress of a damaged atom).
   Unit tests: unittest/cpp/test_physics.cpp (hand values).

   The damage D in [0, 1] of an atom is a PHYSICAL field of the solid state.
   Its stress damage Ds (what the forces see) is D for the continuous
   damage of the flaw model, and 0 or 1 for the two failure criteria (spall,
   Johnson-Cook: the material keeps its full strength until it fails):
       sigma_eff = -p I + (1 - Ds) S          p >= 0 (compression)
       sigma_eff = -(1 - Ds) p I + (1 - Ds) S  p <  0 (tension)
   A pair in which either atom has D >= 1 is a contact pair (no tension across).
------------------------------------------------------------------------- */

#ifndef LMP_SPH_FAILURE_H
#define LMP_SPH_FAILURE_H

#include <cmath>
#include <cstdint>
#include <cstring>

namespace LAMMPS_NS {
namespace SPHDSPH {

struct Failure {
  enum Kind { NONE, SPALL, JOHNSON_COOK, GRADY_KIPP };
  // spall: fails when p <= -limit (PRESSURE) or when the largest principal
  // stress of sigma = -p I + S reaches limit (PRINCIPAL)
  enum Criterion { PRESSURE, PRINCIPAL };
  Kind kind = NONE;
  Criterion criterion = PRESSURE;
  double limit = 0.0;
  double D1 = 0.0, D2 = 0.0, D3 = 0.0, D4 = 0.0, D5 = 0.0;    // Johnson-Cook (1985)
  double k = 0.0, m = 0.0;    // Weibull flaws: n(eps) = k V eps^m in a volume V
  double cg = 0.0;            // crack growth speed (0 in the input: 0.4 c_L)
  double young = 0.0;         // Young's modulus of the activation strain (from eos and G)
  int seed = 0;               // of the flaw thresholds (per atom ID)

  bool active() const { return kind != NONE; }
  // the damage is continuous (flaws) or a failure indicator (spall, Johnson-Cook)
  bool continuous() const { return kind == GRADY_KIPP; }
};

namespace failure {

// the stress damage of an atom of damage D: D (flaw model) or 0/1 (criteria)
inline double stress_damage(const Failure &f, double D)
{
  if (f.continuous()) return D < 1.0 ? D : 1.0;
  return D >= 1.0 ? 1.0 : 0.0;
}

// the effective pressure of the forces: -p_eff I + (1 - Ds) S is the stress;
// a damaged atom keeps its compression and loses (1 - Ds) of its tension
inline double effective_pressure(double p, double Ds)
{
  return p >= 0.0 ? p : (1.0 - Ds) * p;
}

// the factor on the deviatoric stress S
inline double deviatoric_factor(double Ds)
{
  return 1.0 - Ds;
}

// the largest eigenvalue of a symmetric 3x3 tensor t (6-vector xx yy zz xy xz yz),
// by the trigonometric solution of the characteristic cubic
inline double max_principal(const double t[6])
{
  const double q = (t[0] + t[1] + t[2]) / 3.0;
  const double off = t[3] * t[3] + t[4] * t[4] + t[5] * t[5];
  const double a = t[0] - q, b = t[1] - q, c = t[2] - q;
  const double p2 = a * a + b * b + c * c + 2.0 * off;
  if (!(p2 > 1.0e-30 * (q * q + 1.0e-300))) return q;    // isotropic
  const double p = std::sqrt(p2 / 6.0);
  // det((t - q I)/p) / 2 = cos(3 phi)
  const double ia = a / p, ib = b / p, ic = c / p, x = t[3] / p, y = t[4] / p, z = t[5] / p;
  double r = 0.5 * (ia * (ib * ic - z * z) - x * (x * ic - z * y) + y * (x * z - ib * y));
  r = r < -1.0 ? -1.0 : (r > 1.0 ? 1.0 : r);
  return q + 2.0 * p * std::cos(std::acos(r) / 3.0);
}

// spall: has the state (p, sigma) reached the limit?
inline bool spall_reached(const Failure &f, double p, const double sigma[6])
{
  if (f.criterion == Failure::PRESSURE) return p <= -f.limit;
  return max_principal(sigma) >= f.limit;
}

// stress triaxiality sigma* = -p / sigma_vm (1/3 in uniaxial tension; 0 without shear)
inline double triaxiality(double p, double svm)
{
  return svm > 0.0 ? -p / svm : 0.0;
}

// Johnson & Cook (1985) failure strain
//   eps_f = [D1 + D2 exp(D3 sigma*)] [1 + D4 ln(rate*)] [1 + D5 T*]
// with the dimensionless rate rate* = rate/rate0 (the log term for rate* > 1 only)
// and the homologous temperature T* in [0, 1]; floored at 1e-6
inline double jc_failure_strain(const Failure &f, double sigma_star, double rate_star, double Tstar)
{
  double ef = f.D1 + f.D2 * std::exp(f.D3 * sigma_star);
  if (f.D4 != 0.0 && rate_star > 1.0) ef *= 1.0 + f.D4 * std::log(rate_star);
  if (f.D5 != 0.0 && Tstar > 0.0) ef *= 1.0 + f.D5 * (Tstar < 1.0 ? Tstar : 1.0);
  return ef > 1.0e-6 ? ef : 1.0e-6;
}

// Johnson-Cook damage: D = sum d eps_p / eps_f (capped at 1)
inline double jc_damage(double D0, double depsp, double eps_f)
{
  const double D = D0 + depsp / eps_f;
  return D < 1.0 ? D : 1.0;
}

// A uniform number in (0, 1) of a position and a seed: the bit patterns of the
// three coordinates (-0 taken as +0) chained through the splitmix64 finaliser.
// An atom created at the same place gets the same number on any number of ranks,
// whatever its ID (create_atoms numbers the atoms by rank)
inline uint64_t mix_bits(uint64_t z)
{
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

inline double position_uniform(const double *x, int seed)
{
  uint64_t z = mix_bits((uint64_t) (uint32_t) seed * 0xD1B54A32D192ED03ULL + 0x2545F4914F6CDD1DULL);
  for (int k = 0; k < 3; ++k) {
    const double c = x[k] == 0.0 ? 0.0 : x[k];
    uint64_t bits;
    std::memcpy(&bits, &c, sizeof(bits));
    z = mix_bits(z + 0x9E3779B97F4A7C15ULL * (uint64_t) (k + 1) + bits);
  }
  return ((double) (z >> 11) + 0.5) * (1.0 / 9007199254740992.0);    // (0, 1)
}

// Weibull flaws (Grady & Kipp 1980; Benz & Asphaug 1995): a volume V holds
// n(eps) = k V eps^m flaws that activate at tensile strains below eps.  The
// threshold of its weakest flaw has P(eps_1 > eps) = exp(-k V eps^m), so that
// for a uniform u in (0, 1):  eps_1 = (-ln u / (k V))^(1/m)
inline double weakest_flaw_strain(double k, double m, double V, double u)
{
  return std::pow(-std::log(u) / (k * V), 1.0 / m);
}

// the flaws active at strain eps in a volume V whose weakest flaw is at eps_1:
// 0 below eps_1, else 1 + k V (eps^m - eps_1^m) (the expected count of the
// others, given the weakest)
inline double active_flaws(double k, double m, double V, double eps1, double eps)
{
  if (!(eps >= eps1)) return 0.0;
  return 1.0 + k * V * (std::pow(eps, m) - std::pow(eps1, m));
}

// the local tensile strain that activates flaws: the largest principal stress
// over Young's modulus, eps = max(sigma_1, 0) / E (Benz & Asphaug 1995)
inline double activation_strain(double sigma1, double young)
{
  return sigma1 > 0.0 ? sigma1 / young : 0.0;
}

// crack growth of the active flaws over dt (Benz & Asphaug 1995):
//   d D^(1/3) / dt = n_act^(1/3) c_g / R_s,  D <= 1
inline double flaw_damage(double D0, double nact, double cg, double Rs, double dt)
{
  if (!(nact > 0.0)) return D0;
  const double c = std::cbrt(D0) + std::cbrt(nact) * cg / Rs * dt;
  return c < 1.0 ? c * c * c : 1.0;
}

// Grady & Kipp (1980): the damage of a volume under a constant tensile strain
// rate, when every flaw activated at time tau (at strain rate*tau) grows a
// crack of radius c_g (t - tau):
//   D(t) = 8 pi c_g^3 k rate^m t^(m+3) / ((m+1)(m+2)(m+3))
// and the fracture time t_c at which D = 1
inline double grady_kipp_damage(double k, double m, double cg, double rate, double t)
{
  return 8.0 * M_PI * cg * cg * cg * k * std::pow(rate, m) * std::pow(t, m + 3.0) /
      ((m + 1.0) * (m + 2.0) * (m + 3.0));
}
inline double grady_kipp_fracture_time(double k, double m, double cg, double rate)
{
  return std::pow((m + 1.0) * (m + 2.0) * (m + 3.0) /
                      (8.0 * M_PI * cg * cg * cg * k * std::pow(rate, m)),
                  1.0 / (m + 3.0));
}

}    // namespace failure
}    // namespace SPHDSPH
}    // namespace LAMMPS_NS

#endif
