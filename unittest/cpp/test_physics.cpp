// Unit tests of the package's physics functions (no LAMMPS needed):
// kernel, correction-matrix inversion, equations of state, Johnson-Cook yield,
// Jaumann rate, radial return, the uniaxial-strain elastic-plastic response and the
// pair terms of sph_pair_terms.h (hand values, exactness, symmetry).
// Built and run by unittest/test_physics_units.py; prints "N passed, M failed".

#include "sph_correction.h"
#include "sph_failure.h"
#include "sph_kernel.h"
#include "sph_material.h"
#include "sph_pair_terms.h"
#include "sph_plasticity.h"
#include "sph_stress_update.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace LAMMPS_NS::SPHDSPH;

static int npass = 0, nfail = 0;

static void check(bool ok, const std::string &what)
{
  if (ok) {
    ++npass;
  } else {
    ++nfail;
    std::printf("FAIL: %s\n", what.c_str());
  }
}

static bool close(double a, double b, double rel, double abs = 0.0)
{
  return std::fabs(a - b) <= rel * std::fabs(b) + abs;
}

static void test_kernel()
{
  // normalisation: integral of W over 1D line, 2D plane, 3D space = 1
  const double h = 0.7;
  for (int dim = 1; dim <= 3; ++dim) {
    CubicSpline k(dim, h);
    const int n = 20000;
    const double dr = k.cutoff() / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = (i + 0.5) * dr;
      const double shell = dim == 1 ? 2.0 : (dim == 2 ? 2.0 * M_PI * r : 4.0 * M_PI * r * r);
      sum += k.value(r) * shell * dr;
    }
    check(close(sum, 1.0, 1e-6), "kernel normalisation dim " + std::to_string(dim));
    // derivative against a central difference
    for (double r : {0.1, 0.5, 0.9, 1.2, 1.9}) {
      const double rr = r * h, eps = 1e-6 * h;
      const double fd = (k.value(rr + eps) - k.value(rr - eps)) / (2 * eps);
      check(close(k.derivative(rr), fd, 1e-6, 1e-9), "kernel derivative");
    }
    check(k.value(2.0 * h) == 0.0 && k.derivative(2.0 * h) == 0.0, "kernel support 2h");
  }
}

static void test_correction()
{
  double a[2][2] = {{2.0, 0.5}, {0.5, 1.0}}, inv[2][2];
  check(invert_correction<2>(a, inv, 1e-3) == CORRECTION_OK, "2x2 regular");
  check(close(a[0][0] * inv[0][0] + a[0][1] * inv[1][0], 1.0, 1e-14), "2x2 inverse");
  // singular (collinear neighbours): pseudo-inverse keeps the resolved direction
  double s[2][2] = {{2.0, 0.0}, {0.0, 0.0}};
  check(invert_correction<2>(s, inv, 1e-3) == CORRECTION_PSEUDO, "2x2 singular flagged");
  check(close(inv[0][0], 0.5, 1e-14) && inv[1][1] == 0.0, "2x2 pseudo-inverse");
  double z[3][3] = {}, inv3[3][3];
  check(invert_correction<3>(z, inv3, 1e-3) == CORRECTION_EMPTY, "3x3 empty");
  double b[3][3] = {{3, 1, 0}, {1, 2, 0.5}, {0, 0.5, 1}};
  check(invert_correction<3>(b, inv3, 1e-3) == CORRECTION_OK, "3x3 regular");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) sum += b[i][k] * inv3[k][j];
      check(close(sum, i == j ? 1.0 : 0.0, 0.0, 1e-13), "3x3 inverse");
    }
  // rank-2 3x3: pseudo-inverse, finite
  double r2[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1e-12}};
  check(invert_correction<3>(r2, inv3, 1e-3) == CORRECTION_PSEUDO, "3x3 rank-2 flagged");
  check(close(inv3[0][0], 1.0, 1e-12) && inv3[2][2] == 0.0, "3x3 pseudo-inverse");
}

// the bounded inverse of momentum_correction: the exact inverse where every eigenvalue
// of A is at least 1/bmax; eigenvalues of B capped at bmax otherwise
static void test_clipped_inverse()
{
  double lb = 0.0;
  double b[3][3] = {{3, 1, 0}, {1, 2, 0.5}, {0, 0.5, 1}}, inv3[3][3];
  check(clipped_inverse<3>(b, inv3, 1e-3, 2.0, &lb) == CORRECTION_OK, "clipped: regular");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) sum += b[i][k] * inv3[k][j];
      check(close(sum, i == j ? 1.0 : 0.0, 0.0, 1e-12), "clipped: exact inverse above 1/bmax");
    }
  check(lb > 1.0 && lb <= 2.0, "clipped: largest eigenvalue of B (bound)");
  // the fast path's bound is at least the true largest eigenvalue of B = A^-1
  {
    double m[3][3], v[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = b[i][j];
    detail::jacobi3(m, v);
    const double lmin = std::fmin(m[0][0], std::fmin(m[1][1], m[2][2]));
    check(lb >= 1.0 / lmin - 1e-12, "clipped: the bound covers 1/lambda_min");
  }
  // near-isotropic (inside a body): the fast path, exact inverse, bound close to 1
  double c[3][3] = {{1.0, 0.05, -0.02}, {0.05, 0.98, 0.01}, {-0.02, 0.01, 1.02}};
  check(clipped_inverse<3>(c, inv3, 1e-3, 2.0, &lb) == CORRECTION_OK && lb < 1.1, "clipped: interior");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) sum += c[i][k] * inv3[k][j];
      check(close(sum, i == j ? 1.0 : 0.0, 0.0, 1e-13), "clipped: interior inverse");
    }
  // a free surface (normal eigenvalue 0.25 < 1/bmax): B = diag(1, bmax)
  double s[2][2] = {{1.0, 0.0}, {0.0, 0.25}}, inv[2][2];
  check(clipped_inverse<2>(s, inv, 1e-3, 2.0, &lb) == CORRECTION_OK, "clipped: surface");
  check(close(inv[0][0], 1.0, 1e-14) && close(inv[1][1], 2.0, 1e-14) && inv[0][1] == 0.0 &&
            close(lb, 2.0, 1e-14),
        "clipped: surface capped at bmax");
  // a single row (singular): flagged, B = bmax in the missing direction
  double r[2][2] = {{2.0, 0.0}, {0.0, 0.0}};
  check(clipped_inverse<2>(r, inv, 1e-3, 2.0, &lb) == CORRECTION_PSEUDO, "clipped: singular flagged");
  check(close(inv[0][0], 0.5, 1e-14) && close(inv[1][1], 2.0, 1e-14), "clipped: singular bounded");
  double z[3][3] = {};
  check(clipped_inverse<3>(z, inv3, 1e-3, 2.0, &lb) == CORRECTION_EMPTY, "clipped: empty");
  check(close(inv3[1][1], 2.0, 1e-14) && close(lb, 2.0, 1e-14), "clipped: empty is bmax I");
}

static Material parse(const std::vector<std::string> &args)
{
  Material m;
  std::string msg;
  if (!parse_material(args, m, msg)) std::printf("parse error: %s\n", msg.c_str());
  return m;
}

static void test_eos()
{
  // Mie-Gruneisen, steel 7900, c0 4570, s 1.49, Gamma0 1.93: hand values
  Material st = parse({"rho0", "7900", "h", "1", "eos", "mie-gruneisen", "4570", "1.49", "1.93"});
  const double rho0 = 7900, c0 = 4570, s = 1.49, g0 = 1.93;
  const double a0 = rho0 * c0 * c0, b0 = a0 * (1 + 2 * (s - 1)), c3 = a0 * (2 * (s - 1) + 3 * (s - 1) * (s - 1));
  for (double eta : {-0.02, 0.0, 0.01, 0.05, 0.2}) {
    const double rho = rho0 * (1 + eta), e = 1.0e5;
    const double pH = eta > 0 ? a0 * eta + b0 * eta * eta + c3 * eta * eta * eta : a0 * eta;
    const double p = (1 - 0.5 * g0 * eta) * pH + g0 * rho * e;
    check(close(st.eos.pressure(rho, e), p, 1e-13, 1e-6), "mie-gruneisen pressure");
    // sound speed against a numerical isentropic derivative: dp = dp/drho|e drho + dp/de de, de = p/rho^2 drho
    const double d = 1e-6 * rho0;
    const double pp = st.eos.pressure(rho + d, e + st.eos.pressure(rho, e) / (rho * rho) * d);
    const double pm = st.eos.pressure(rho - d, e - st.eos.pressure(rho, e) / (rho * rho) * d);
    check(close(st.eos.sound_speed_sq(rho, e), (pp - pm) / (2 * d), 1e-5), "mie-gruneisen c^2");
  }
  // a Hugoniot point: with e = 0 at eta = 0, p(eta) ~ rho0 c0^2 eta for small eta
  check(close(st.eos.pressure(rho0 * 1.001, 0.0), a0 * 0.001, 2e-3), "mie-gruneisen small strain");
  check(st.needs_energy(), "mie-gruneisen needs energy");

  Material lin = parse({"rho0", "1000", "h", "1", "eos", "linear", "10"});
  check(close(lin.eos.pressure(1010, 0), 100 * 10, 1e-14), "linear pressure");
  check(!lin.needs_energy(), "linear needs no energy");
  Material tait = parse({"rho0", "1000", "h", "1", "eos", "tait", "20", "7"});
  check(close(tait.eos.pressure(1010, 0), 1000 * 400 / 7.0 * (std::pow(1.01, 7) - 1), 1e-13), "tait pressure");
  check(close(tait.eos.sound_speed_sq(1010, 0), 400 * std::pow(1.01, 6), 1e-13), "tait c^2");
  Material gas = parse({"rho0", "1", "h", "1", "eos", "ideal-gas", "1.4"});
  check(close(gas.eos.pressure(1.0, 2.5), 1.0, 1e-14), "ideal gas p = (gamma-1) rho e");
  check(close(gas.eos.sound_speed_sq(1.0, 2.5), 1.4, 1e-14), "ideal gas c^2 = gamma p/rho");
}

static void test_parse_errors()
{
  Material m;
  std::string msg;
  check(!parse_material({"h", "1", "eos", "linear", "1"}, m, msg) && msg.find("rho0") != std::string::npos, "missing rho0");
  check(!parse_material({"rho0", "-1", "h", "1", "eos", "linear", "1"}, m, msg) && msg.find("rho0 must be > 0") != std::string::npos, "negative rho0");
  check(!parse_material({"rho0", "1", "h", "1", "eos", "foo"}, m, msg) && msg.find("unknown eos 'foo'") != std::string::npos, "unknown eos");
  check(!parse_material({"rho0", "1", "h", "1", "eos", "linear"}, m, msg) && msg.find("needs 1 value") != std::string::npos, "eos missing value");
  check(!parse_material({"rho0", "1", "h", "1", "eos", "linear", "1", "strength", "johnson-cook", "1", "1", "1", "1", "1", "1", "1000", "300"}, m, msg) && msg.find("cv") != std::string::npos, "JC needs cv");
  check(!parse_material({"rho0", "1", "h", "1", "eos", "linear", "1", "bogus"}, m, msg) && msg.find("unknown keyword 'bogus'") != std::string::npos, "unknown keyword");
}

static void test_johnson_cook()
{
  // 4340 steel: A 792 MPa, B 510 MPa, n 0.26, C 0.014, m 1.03, Tmelt 1793, Troom 294
  Material s = parse({"rho0", "7830", "h", "1", "eos", "linear", "4500", "strength", "johnson-cook", "77.5e9",
                      "792e6", "510e6", "0.26", "0.014", "1.03", "1793", "294", "cv", "477"});
  check(close(s.strength.yield(0.0, 0.5, 294), 792e6, 1e-14), "JC yield at rest");
  const double ep = 0.1, rate = 1000.0, T = 600.0;
  const double Ts = (T - 294) / (1793 - 294);
  const double y = (792e6 + 510e6 * std::pow(ep, 0.26)) * (1 + 0.014 * std::log(rate)) * (1 - std::pow(Ts, 1.03));
  check(close(s.strength.yield(ep, rate, T), y, 1e-13), "JC yield hand value");
  check(s.strength.yield(0.0, 1.0, 1800.0) == 0.0, "JC melted");
  // default heating: Taylor-Quinney 0.9 of the plastic work; or the internal energy
  check(s.heating == Material::HEAT_PLASTIC_WORK && s.taylor_quinney == 0.9, "JC heating default");
  check(close(s.temperature(0.0, 477.0 * 100), 294.0 + 90.0, 1e-14), "T = Troom + beta w_p/cv");
  check(!s.needs_energy(), "JC with plastic-work heating needs no internal energy");
  Material se = parse({"rho0", "7830", "h", "1", "eos", "linear", "4500", "strength", "johnson-cook",
                       "77.5e9", "792e6", "510e6", "0.26", "0.014", "1.03", "1793", "294", "cv", "477",
                       "temperature", "internal_energy", "strain_rate", "total"});
  check(close(se.temperature(477.0 * 100, 0.0), 394.0, 1e-14), "T = Troom + e/cv");
  check(se.needs_energy() && se.strength.rate_measure == Strength::RATE_TOTAL, "JC options parsed");
  check(s.strength.rate_measure == Strength::RATE_PLASTIC, "JC rate default: plastic");
}

// the plastic return: on the yield surface of the state it ends in, with the
// consistency condition s* - 3G d = Y(eps0 + d, rate(d), T)
static void test_plastic_return()
{
  Material cu = parse({"rho0", "8960", "h", "1", "eos", "linear", "3940", "strength", "johnson-cook",
                       "46e9", "90e6", "292e6", "0.31", "0.025", "1.09", "1356", "294", "cv", "383"});
  const Strength &s = cu.strength;
  const double G = s.G;
  for (double eps0 : {0.0, 1e-6, 0.05, 1.0}) {
    for (double dt : {1e-9, 1e-8, 1e-7}) {
      // a trial state: 1D-strain deviator scaled to sigma_vm = 2 Y(eps0)
      double S[6] = {-2.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.1, 0.0, -0.05};
      const double target = 2.0 * s.yield(eps0, 0.0, 400.0);
      const double v0 = von_mises(S);
      for (double &x : S) x *= target / v0;
      double S1[6];
      for (int k = 0; k < 6; ++k) S1[k] = S[k];
      const ReturnResult r = plastic_return(s, S1, eps0, 5e3, 400.0, dt);
      const double Yend = s.yield(eps0 + r.depsp, r.depsp / dt, 400.0);
      check(close(von_mises(S1), r.yield, 1e-14), "return lands on the surface");
      check(close(r.yield, Yend, 1e-12), "return: Y of the final state (plastic rate)");
      check(close(target - 3.0 * G * r.depsp, r.yield, 1e-12), "return: consistency");
      // radial: the direction is kept
      check(close(S1[0] / S1[3], S[0] / S[3], 1e-13), "return is radial");
    }
  }
  // total-rate measure: the rate is that of the stage, the hardening implicit
  Strength st = s;
  st.rate_measure = Strength::RATE_TOTAL;
  double S[6] = {-600e6, 300e6, 300e6, 0, 0, 0};
  const double svm = von_mises(S);
  const ReturnResult r = plastic_return(st, S, 0.02, 1e4, 294.0, 1e-8);
  check(close(r.yield, st.yield(0.02 + r.depsp, 1e4, 294.0), 1e-12), "return: Y of the final state (total rate)");
  check(close(svm - 3.0 * G * r.depsp, r.yield, 1e-12), "return: consistency (total rate)");
  // elastic: unchanged, yield of the state reported
  double E[6] = {-10e6, 5e6, 5e6, 0, 0, 0};
  const ReturnResult re = plastic_return(st, E, 0.0, 1e4, 294.0, 1e-8);
  check(re.depsp == 0.0 && E[0] == -10e6 && close(re.yield, st.yield(0.0, 1e4, 294.0), 1e-14),
        "return: elastic state untouched");
  // melted: no deviatoric stress
  double M[6] = {-10e6, 5e6, 5e6, 0, 0, 0};
  const ReturnResult rm = plastic_return(st, M, 0.0, 1e4, 1400.0, 1e-8);
  check(rm.yield == 0.0 && M[0] == 0.0, "return: melted material carries no shear");
  // the plastic rate converges in dt: the same steady flow (rate 1e4/s) at three steps
  // gives the same yield (the increment scales with dt)
  double Yr[3];
  int k = 0;
  for (double dt : {4e-8, 2e-8, 1e-8}) {
    const double d = 1e4 * dt;    // plastic increment of the step at rate 1e4/s
    double T6[6] = {-2.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0, 0, 0};
    const double Yd = s.yield(0.1 + d, 1e4, 294.0);
    const double trial = Yd + 3.0 * G * d;
    const double v0 = von_mises(T6);
    for (double &x : T6) x *= trial / v0;
    Yr[k++] = plastic_return(s, T6, 0.1, 0.0, 294.0, dt).yield;
    check(close(Yr[k - 1], Yd, 1e-10), "return recovers the steady-flow state");
  }
  // perfect plasticity: closed form
  Material pp = parse({"rho0", "8930", "h", "1", "eos", "linear", "3940", "strength", "plastic", "45e9", "90e6"});
  double P[6] = {-200e6, 100e6, 100e6, 0, 0, 0};
  const ReturnResult rp = plastic_return(pp.strength, P, 0.0, 0.0, 0.0, 1e-8);
  check(close(von_mises(P), 90e6, 1e-14) && close(rp.depsp, (300e6 - 90e6) / (3 * 45e9), 1e-14),
        "return: perfect plasticity");
}

static void test_mie_gruneisen_hugoniot()
{
  // the Hugoniot-referenced form: p = (1 - G0 eta/(2(1+eta))) pH + G0 rho0 e,
  // pH = rho0 c0^2 eta (1+eta) / (1 - (s-1) eta)^2, and on the Hugoniot
  // (e = eH = pH (1/rho0 - 1/rho)/2) p = pH exactly
  Material cu = parse({"rho0", "8930", "h", "1", "eos", "mie-gruneisen", "3940", "1.49", "2.0", "form", "hugoniot"});
  const double rho0 = 8930, c0 = 3940, s = 1.49;
  for (double eta : {0.01, 0.1, 0.3}) {
    const double rho = rho0 * (1 + eta);
    const double pH = rho0 * c0 * c0 * eta * (1 + eta) / std::pow(1 - (s - 1) * eta, 2);
    const double eH = 0.5 * pH * (1 / rho0 - 1 / rho);
    check(close(cu.eos.pressure(rho, eH), pH, 1e-13), "hugoniot form: p = pH on the Hugoniot");
    // the Hugoniot itself: Us = c0 + s up with up = sqrt(pH (1/rho0 - 1/rho)), Us = up rho/(rho-rho0)
    const double up = std::sqrt(pH * (1 / rho0 - 1 / rho)), us = up * rho / (rho - rho0);
    check(close(us, c0 + s * up, 1e-12), "hugoniot form: Us = c0 + s up");
    const double e = 2e5, d = 1e-6 * rho0;
    const double pp = cu.eos.pressure(rho + d, e + cu.eos.pressure(rho, e) / (rho * rho) * d);
    const double pm = cu.eos.pressure(rho - d, e - cu.eos.pressure(rho, e) / (rho * rho) * d);
    check(close(cu.eos.sound_speed_sq(rho, e), (pp - pm) / (2 * d), 1e-5), "hugoniot form c^2");
  }
  check(close(cu.eos.pressure(rho0 * 0.99, 1e5), rho0 * c0 * c0 * -0.01 + 2.0 * rho0 * 1e5, 1e-13),
        "hugoniot form in expansion");
}

static void test_numbers()
{
  double v = 0.0;
  for (const char *ok : {"1", "-1.5", "+2.", ".5", "1e5", "1.5E-3", "-0.0"})
    check(read_number(ok, v), std::string("number accepted: ") + ok);
  for (const char *bad : {"0x10", "inf", "nan", "1e", "1.5x", "", "e5", "--1", " 1", "1 "})
    check(!read_number(bad, v), std::string("number rejected: '") + bad + "'");
  Material m;
  std::string msg;
  check(!parse_material({"rho0", "1", "h", "1", "eos", "linear", "0x10"}, m, msg) &&
            msg.find("'0x10'") != std::string::npos,
        "hex rejected by pair_coeff");
  check(!parse_material({"rho0", "-1e-300", "h", "1", "eos", "linear", "1"}, m, msg) &&
            msg.find("-1e-300") != std::string::npos,
        "message shows the value given: " + msg);
}

static void test_jaumann_rotation()
{
  // a rigid rotation (L antisymmetric) must leave the invariants of S unchanged
  double S[6] = {100.0, -40.0, -60.0, 30.0, 10.0, -20.0};
  const double vm0 = von_mises(S);
  const double I1 = S[0] + S[1] + S[2];
  const double omega = 2.0;
  double L[9] = {0, -omega, 0, omega, 0, 0.3, 0, -0.3, 0};
  const double dt = 1e-4;
  const int nsteps = (int) (M_PI / 2 / omega / dt);
  for (int n = 0; n < nsteps; ++n) {
    // the integrator of fix sph/solid: explicit trapezoid (predictor-corrector)
    double d0[6], Sp[6], d1[6];
    jaumann_rate(77e9, L, S, d0);
    for (int k = 0; k < 6; ++k) Sp[k] = S[k] + dt * d0[k];
    jaumann_rate(77e9, L, Sp, d1);
    for (int k = 0; k < 6; ++k) S[k] += 0.5 * dt * (d0[k] + d1[k]);
  }
  check(close(von_mises(S), vm0, 1e-6), "von Mises invariant under rotation");
  check(close(S[0] + S[1] + S[2], I1, 0.0, 1e-9), "trace invariant under rotation");
  // a quarter turn about z swaps xx and yy (with omega about z only)
  double T[6] = {100.0, -40.0, -60.0, 0.0, 0.0, 0.0};
  double Lz[9] = {0, -omega, 0, omega, 0, 0, 0, 0, 0};
  for (int n = 0; n < nsteps; ++n) {
    double d0[6], Sp[6], d1[6];
    jaumann_rate(77e9, Lz, T, d0);
    for (int k = 0; k < 6; ++k) Sp[k] = T[k] + dt * d0[k];
    jaumann_rate(77e9, Lz, Sp, d1);
    for (int k = 0; k < 6; ++k) T[k] += 0.5 * dt * (d0[k] + d1[k]);
  }
  check(close(T[0], -40.0, 1e-3, 1e-3) && close(T[1], 100.0, 1e-3), "quarter turn swaps xx and yy");
}

static void test_uniaxial_strain_hel()
{
  // uniaxial-strain compression: elastic until the Hugoniot elastic limit
  // sigma_HEL = (K + 4G/3) Y / (2G), then |S_xx| stays at 2Y/3 (perfect plasticity)
  const double K = 160e9, G = 80e9, Y = 1e9;
  Strength st;
  st.kind = Strength::PLASTIC;
  st.G = G;
  st.Y0 = Y;
  double S[6] = {0, 0, 0, 0, 0, 0};
  const double rate = -1e4, dt = 1e-9;    // L_xx (compression)
  double L[9] = {rate, 0, 0, 0, 0, 0, 0, 0, 0};
  double eps = 0.0, eps_yield = 0.0, sig_yield = 0.0;
  for (int n = 0; n < 2000; ++n) {
    double d[6];
    jaumann_rate(G, L, S, d);
    for (int k = 0; k < 6; ++k) S[k] += dt * d[k];
    eps += rate * dt;
    const double dep = radial_return(S, st.yield(0, 0, 0), G);
    const double p = -K * eps;
    if (dep > 0.0 && eps_yield == 0.0) {
      eps_yield = eps;
      sig_yield = -p + S[0];
    }
  }
  const double hel = (K + 4.0 * G / 3.0) * Y / (2.0 * G);
  check(close(-sig_yield, hel, 2e-3), "yield at the HEL");
  check(close(-eps_yield, Y / (2 * G), 2e-3), "yield strain Y/2G");
  check(close(S[0], -2.0 * Y / 3.0, 1e-9), "plastic S_xx = -2Y/3");
  check(close(von_mises(S), Y, 1e-12), "on the yield surface");
}


// failure models (sph_failure.h) against hand values
static void test_failure()
{
  using namespace failure;
  // the largest principal stress: diag(5, -1, 2) rotated by 30 degrees about z
  const double c = std::cos(M_PI / 6), sn = std::sin(M_PI / 6);
  const double t[6] = {5 * c * c - sn * sn, 5 * sn * sn - c * c, 2.0, 6.0 * sn * c, 0.0, 0.0};
  check(close(max_principal(t), 5.0, 1e-13), "max principal of a rotated tensor");
  const double iso[6] = {-3.0, -3.0, -3.0, 0.0, 0.0, 0.0};
  check(close(max_principal(iso), -3.0, 1e-15), "max principal of an isotropic tensor");
  const double tri[6] = {1.0, 2.0, 3.0, 0.5, -0.25, 0.75};
  // the characteristic polynomial vanishes at the root
  const double l = max_principal(tri);
  const double a = tri[0] - l, b = tri[1] - l, cc = tri[2] - l;
  const double det = a * (b * cc - tri[5] * tri[5]) - tri[3] * (tri[3] * cc - tri[5] * tri[4]) +
      tri[4] * (tri[3] * tri[5] - b * tri[4]);
  check(std::fabs(det) < 1e-12 && l > 3.0, "max principal: a root of det(t - l I), the largest");

  // the effective stress of a damaged atom
  check(effective_pressure(100.0, 0.25) == 100.0, "damaged: compression kept");
  check(close(effective_pressure(-100.0, 0.25), -75.0, 1e-15), "damaged: (1-D) of the tension");
  check(deviatoric_factor(0.25) == 0.75 && deviatoric_factor(1.0) == 0.0, "damaged: (1-D) S");
  Failure gk;
  gk.kind = Failure::GRADY_KIPP;
  Failure sp;
  sp.kind = Failure::SPALL;
  check(stress_damage(gk, 0.4) == 0.4 && stress_damage(sp, 0.4) == 0.0 && stress_damage(sp, 1.0) == 1.0,
        "stress damage: continuous (flaws) or 0/1 (criteria)");

  // spall criteria; in uniaxial tension sigma_xx = s: p = -s/3, triaxiality 1/3
  sp.limit = 1e9;
  sp.criterion = Failure::PRESSURE;
  const double sig[6] = {0.9e9, 0.0, 0.0, 0.0, 0.0, 0.0};
  check(spall_reached(sp, -1.0e9, sig) && !spall_reached(sp, -0.99e9, sig), "spall pressure");
  sp.criterion = Failure::PRINCIPAL;
  const double sig2[6] = {1.0e9, 0.0, 0.0, 0.0, 0.0, 0.0};
  check(spall_reached(sp, 0.0, sig2) && !spall_reached(sp, 0.0, sig), "spall principal");
  check(close(triaxiality(-1.0 / 3.0, 1.0), 1.0 / 3.0, 1e-15) && triaxiality(1.0, 0.0) == 0.0,
        "triaxiality of uniaxial tension");

  // Johnson-Cook failure strain (Johnson & Cook 1985)
  Failure jc;
  jc.kind = Failure::JOHNSON_COOK;
  jc.D1 = 0.1;
  jc.D2 = 0.3;
  jc.D3 = -1.5;
  check(close(jc_failure_strain(jc, 1.0 / 3.0, 1.0, 0.0), 0.1 + 0.3 * std::exp(-0.5), 1e-15),
        "JC eps_f at triaxiality 1/3");
  jc.D4 = 0.02;
  jc.D5 = 0.5;
  check(close(jc_failure_strain(jc, 0.0, std::exp(2.0), 0.4), 0.4 * 1.04 * 1.2, 1e-14), "JC eps_f rate, T");
  check(close(jc_failure_strain(jc, 0.0, 0.5, 0.0), 0.4, 1e-15), "JC eps_f: no rate term below rate0");
  check(close(jc_failure_strain(jc, 0.0, 1.0, 3.0), 0.4 * 1.5, 1e-15), "JC eps_f: T* at most 1");
  check(close(jc_damage(0.5, 0.05, 0.2), 0.75, 1e-15) && jc_damage(0.9, 0.1, 0.2) == 1.0, "JC damage");

  // flaws: the weakest threshold inverts P(eps_1 > eps) = exp(-k V eps^m)
  check(close(weakest_flaw_strain(1e6, 4.0, 1.0, std::exp(-1.0)), std::pow(1e-6, 0.25), 1e-13),
        "weakest flaw strain");
  // over many atoms, the fraction with eps_1 < eps is 1 - exp(-k V eps^m)
  int below = 0;
  const int natoms = 200000;
  const double kV = 1e6, m = 4.0, eps = std::pow(std::log(2.0) / kV, 0.25);    // median
  for (int i = 0; i < natoms; ++i) {    // the sites of a 500 x 400 lattice of spacing 1e-4
    const double x[3] = {1.0e-4 * (i % 500), 1.0e-4 * (i / 500), 0.0};
    if (weakest_flaw_strain(kV, m, 1.0, position_uniform(x, 7)) < eps) ++below;
  }
  check(std::fabs(below / (double) natoms - 0.5) < 0.005, "flaw thresholds: Weibull median");
  const double xa[3] = {1.0e-3, -2.0e-3, 0.0}, xb[3] = {1.0e-3, -2.0e-3, -0.0},
               xc[3] = {-2.0e-3, 1.0e-3, 0.0};
  check(position_uniform(xa, 3) == position_uniform(xb, 3) &&
            position_uniform(xa, 3) != position_uniform(xa, 4) &&
            position_uniform(xa, 3) != position_uniform(xc, 3),
        "position_uniform: a function of the position (-0 = +0, x and y not exchangeable) "
        "and the seed");
  check(active_flaws(1e6, 4.0, 1.0, 0.03, 0.02) == 0.0, "no active flaw below the weakest");
  check(close(active_flaws(1e6, 4.0, 1.0, 0.03, 0.04), 1.0 + 1e6 * (std::pow(0.04, 4) - std::pow(0.03, 4)), 1e-14),
        "active flaws");
  check(close(activation_strain(70e6, 70e9), 1e-3, 1e-15) && activation_strain(-1.0, 1.0) == 0.0,
        "activation strain sigma_1/E");
  // D^(1/3) grows by n^(1/3) c_g dt / R_s: 2 * 1000 * 1e-7 / 1e-3 = 0.2
  check(close(flaw_damage(0.0, 8.0, 1000.0, 1e-3, 1e-7), 0.008, 1e-13), "flaw damage growth");
  check(flaw_damage(0.9, 8.0, 1000.0, 1e-3, 1e-5) == 1.0 && flaw_damage(0.3, 0.0, 1.0, 1.0, 1.0) == 0.3,
        "flaw damage: capped at 1, no growth without active flaws");
  // Grady-Kipp: D(t_c) = 1 and the closed form against a quadrature of
  // D = int (4 pi/3) (c_g (t - s))^3 dn(s), n = k (rate s)^m
  const double k = 1e20, mm = 6.0, cg = 2000.0, rate = 1e4;
  const double tc = grady_kipp_fracture_time(k, mm, cg, rate);
  check(close(grady_kipp_damage(k, mm, cg, rate, tc), 1.0, 1e-12), "GK fracture time");
  double sum = 0.0;
  const int nq = 200000;
  for (int i = 0; i < nq; ++i) {
    const double s = (i + 0.5) * tc / nq;
    const double dn = k * mm * std::pow(rate, mm) * std::pow(s, mm - 1.0) * tc / nq;
    sum += 4.0 * M_PI / 3.0 * std::pow(cg * (tc - s), 3) * dn;
  }
  check(close(sum, 1.0, 1e-6), "GK damage: closed form against the quadrature");
}

static void test_failure_parse()
{
  const std::vector<std::string> base = {"rho0", "2700", "h", "1", "eos", "linear", "5000",
                                         "strength", "elastic", "26e9"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  Material m;
  std::string msg;
  check(parse_material(with({"failure", "spall", "principal", "1e9"}), m, msg) &&
            m.failure.kind == Failure::SPALL && m.failure.criterion == Failure::PRINCIPAL &&
            m.failure.limit == 1e9,
        "failure spall parsed");
  check(!parse_material(with({"failure", "spall", "principal", "-1e9"}), m, msg) &&
            msg.find("limit") != std::string::npos && msg.find("got -1e9") != std::string::npos,
        "spall limit > 0, value shown");
  check(!parse_material(with({"failure", "spall", "tension", "1e9"}), m, msg) &&
            msg.find("pressure or principal, got 'tension'") != std::string::npos,
        "spall criterion");
  check(!parse_material(with({"failure", "cracks"}), m, msg) &&
            msg.find("unknown failure 'cracks'") != std::string::npos, "unknown failure model");
  check(!parse_material(with({"failure", "johnson-cook", "0.1", "0.3", "-1.5", "0", "0"}), m, msg) &&
            msg.find("strength plastic or johnson-cook") != std::string::npos,
        "JC failure needs plastic strain");
  const std::vector<std::string> pl = {"rho0", "2700", "h", "1", "eos", "linear", "5000",
                                       "strength", "plastic", "26e9", "300e6"};
  auto plw = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = pl;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  check(parse_material(plw({"failure", "johnson-cook", "0.1", "0.3", "-1.5", "0", "0"}), m, msg) &&
            m.failure.D3 == -1.5, "JC failure parsed");
  check(!parse_material(plw({"failure", "johnson-cook", "-0.3", "0.3", "-1.5", "0", "0"}), m, msg) &&
            msg.find("D1 + D2 > 0") != std::string::npos && msg.find("got -0.3") != std::string::npos,
        "JC D1 + D2 > 0");
  check(!parse_material(plw({"failure", "johnson-cook", "0.1", "0.3", "1.5", "0", "0"}), m, msg) &&
            msg.find("D3 must be <= 0") != std::string::npos, "JC D3 <= 0");
  check(!parse_material(plw({"failure", "johnson-cook", "0.1", "0.3", "-1.5", "-0.1", "0"}), m, msg) &&
            msg.find("D4") != std::string::npos, "JC D4 >= 0");
  check(!parse_material(plw({"failure", "johnson-cook", "0.1", "0.3", "-1.5", "0", "0.5"}), m, msg) &&
            msg.find("D5 > 0 needs") != std::string::npos, "JC D5 needs the JC temperature");
  check(!parse_material(plw({"failure", "johnson-cook", "0.1", "0.3"}), m, msg) &&
            msg.find("needs 5 value(s)") != std::string::npos, "JC failure: 5 values");
  check(parse_material(with({"failure", "grady-kipp", "1e20", "6", "3"}), m, msg) &&
            m.failure.seed == 3, "grady-kipp parsed");
  const double K = 2700.0 * 5000.0 * 5000.0, G = 26e9;
  check(close(m.failure.young, 9 * K * G / (3 * K + G), 1e-14), "grady-kipp: Young's modulus");
  check(close(m.failure.cg, 0.4 * std::sqrt((K + 4 * G / 3) / 2700.0), 1e-14), "grady-kipp: cg = 0.4 c_L");
  check(parse_material(with({"failure", "grady-kipp", "1e20", "6", "3", "cg", "1500"}), m, msg) &&
            m.failure.cg == 1500.0, "grady-kipp cg");
  check(!parse_material(with({"failure", "grady-kipp", "1e20", "0", "3"}), m, msg) &&
            msg.find("m (Weibull exponent) must be > 0") != std::string::npos, "grady-kipp m > 0");
  check(!parse_material(with({"failure", "grady-kipp", "1e20", "6", "0"}), m, msg) &&
            msg.find("seed must be an integer >= 1, got 0") != std::string::npos, "grady-kipp seed");
  check(!parse_material(with({"failure", "grady-kipp", "1e20", "6", "2.5"}), m, msg) &&
            msg.find("seed") != std::string::npos, "grady-kipp seed integer");
  Material fresh;
  check(!parse_material({"rho0", "2700", "h", "1", "eos", "linear", "5000", "failure", "spall", "pressure", "1e9"},
                        fresh, msg) && msg.find("needs a strength model") != std::string::npos,
        "failure needs strength");
}

// ---------------------------------------------------------------- pair terms (sph_pair_terms.h)

static void test_pair_terms()
{
  using namespace terms;
  // gradient and correction matrix: G += w dv (x) dx, A -= w dx (x) dx (packed xx xy yy)
  {
    double g[4] = {}, a[3] = {};
    const double dv[2] = {1.0, 3.0}, dx[2] = {0.5, -1.0};
    add_gradient<2>(g, a, 2.0, dv, dx);
    check(g[0] == 1.0 && g[1] == -2.0 && g[2] == 3.0 && g[3] == -6.0, "add_gradient G hand values");
    check(a[0] == -0.5 && a[1] == 1.0 && a[2] == -2.0, "add_gradient A hand values");
  }
  // a linear field v = M x: G A^-1 = M for any neighbour set (the CSPM exactness)
  {
    const double M[2][2] = {{0.3, -1.2}, {2.0, 0.7}};
    const double nb[5][2] = {{0.9, 0.1}, {-0.4, 0.8}, {0.2, -1.1}, {-0.7, -0.3}, {1.3, 1.0}};
    double g[4] = {}, a[3] = {};
    for (const auto &xj : nb) {
      const double dx[2] = {-xj[0], -xj[1]};    // x_i = 0
      const double dv[2] = {M[0][0] * xj[0] + M[0][1] * xj[1], M[1][0] * xj[0] + M[1][1] * xj[1]};
      const double r = std::sqrt(xj[0] * xj[0] + xj[1] * xj[1]);
      add_gradient<2>(g, a, 0.37 * (-1.0 / (r + 0.2)), dv, dx);    // V_j dW/dr / r < 0
    }
    double A[2][2];
    unpack_symmetric<2>(a, A);
    const double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    const double B[2][2] = {{A[1][1] / det, -A[0][1] / det}, {-A[1][0] / det, A[0][0] / det}};
    bool ok = true;
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q) {
        const double l = g[p * 2 + 0] * B[0][q] + g[p * 2 + 1] * B[1][q];
        ok = ok && close(l, M[p][q], 1e-12, 1e-14);
      }
    check(ok, "G A^-1 is the gradient of a linear field");
  }
  // continuity: m_j (v_i - v_j) . grad_i W = -m_j dv . dx dwr
  {
    const double dv[2] = {1.0, 2.0}, dx[2] = {0.5, 0.25};
    check(continuity_term<2>(3.0, dv, dx, -4.0) == 12.0, "continuity_term hand value");
  }
  // stress force (t_i + t_j) dx dwr, antisymmetric in dx (Newton's third law)
  {
    const double ti[6] = {1.0, 2.0, 0.0, 0.5, 0.0, 0.0}, tj[6] = {3.0, 0.0, 0.0, -0.5, 0.0, 0.0};
    const double dx[2] = {1.0, 2.0}, mdx[2] = {-1.0, -2.0};
    double f[2], fm[2];
    stress_force<2>(ti, tj, dx, 0.5, f);
    stress_force<2>(ti, tj, mdx, 0.5, fm);
    check(f[0] == 2.0 && f[1] == 2.0, "stress_force hand value");
    check(fm[0] == -f[0] && fm[1] == -f[1], "stress_force antisymmetric");
    // an isotropic stress: pressure_force is the same force
    const double pi[6] = {-1.5, -1.5, -1.5, 0, 0, 0}, pj[6] = {-0.5, -0.5, -0.5, 0, 0, 0};
    double fs[3], fp[3];
    const double d3[3] = {0.3, -0.2, 0.9};
    stress_force<3>(pi, pj, d3, -2.0, fs);
    pressure_force<3>(-1.5, -0.5, d3, -2.0, fp);
    check(close(fs[0], fp[0], 1e-15) && close(fs[1], fp[1], 1e-15) && close(fs[2], fp[2], 1e-15),
          "pressure_force = stress_force of -p I");
  }
  // corrected stress force: with B = I the parts add up to the plain force; hand value of t B dx
  {
    const double ti[6] = {1.0, 2.0, 0.0, 0.5, 0.0, 0.0}, tj[6] = {3.0, 0.0, 0.0, -0.5, 0.0, 0.0};
    const double eye[6] = {1, 1, 1, 0, 0, 0}, bi[6] = {2.0, 3.0, 1.0, 0.0, 0.0, 0.0};
    const double dx[2] = {1.0, 1.0};
    double oi[2], oj[2], f[2];
    corrected_stress_force<2>(ti, eye, tj, eye, dx, 0.5, oi, oj);
    stress_force<2>(ti, tj, dx, 0.5, f);
    check(oi[0] + oj[0] == f[0] && oi[1] + oj[1] == f[1], "corrected force with B = I is the plain one");
    corrected_stress_force<2>(ti, bi, tj, eye, dx, 0.5, oi, oj);
    check(oi[0] == 1.75 && oi[1] == 3.5, "corrected force t_i B_i dx dwr hand value");
  }
  // artificial stress f^n (R_i + R_j) dx dwr; the tension clamp
  {
    const double r[6] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0}, dx[2] = {0.5, 2.0};
    double f[2];
    artificial_stress_force<2>(r, r, 0.25, dx, -2.0, f);
    check(f[0] == -0.5 && f[1] == 0.0, "artificial_stress_force hand value");
    const double push[2] = {1.0, 0.0}, right[2] = {1.0, 0.0}, left[2] = {-1.0, 0.0};
    check(!pulls_together<2>(push, right) && pulls_together<2>(push, left), "pulls_together");
  }
  // Monaghan viscosity: Pi = (-alpha cbar phi + beta phi^2)/rhobar, phi = h v.x/(r^2 + eta^2 h^2)
  {
    const double h = 0.5, eta2 = 0.01, vr = -2.0, rsq = 1.0;
    const double phi = h * vr / (rsq + eta2 * h * h);
    const double ref = (-1.0 * 10.0 * phi + 2.0 * phi * phi) / 4.0;
    check(close(monaghan_pi(vr, rsq, h, eta2, 1.0, 2.0, 10.0, 4.0), ref, 1e-14), "monaghan_pi");
    check(monaghan_pi(0.3, rsq, h, eta2, 1.0, 2.0, 10.0, 4.0) == 0.0, "monaghan_pi receding pair");
  }
  // reconstruction residual (v_ij - 1/2 (L_i + L_j) x_ij) . x_ij: 0 for every linear field
  // (stretch, shear, rigid rotation) even when L_i != L_j average to it; the hourglass Pi
  {
    const double L[9] = {0.3, -1.2, 0.0, 1.2, -0.1, 0.0, 0.0, 0.0, 0.0};    // shear + rotation
    const double xi[2] = {0.4, -0.7}, xj[2] = {-0.2, 0.5};
    double dx[2], vr = 0.0;
    for (int a = 0; a < 2; ++a) dx[a] = xi[a] - xj[a];
    for (int a = 0; a < 2; ++a) {
      double vij = 0.0;    // v = L x + v0: v_i - v_j = L (x_i - x_j)
      for (int b = 0; b < 2; ++b) vij += L[3 * a + b] * dx[b];
      vr += vij * dx[a];
    }
    double li[9], lj[9];
    for (int k = 0; k < 9; ++k) {
      li[k] = L[k] + 0.05 * k;
      lj[k] = L[k] - 0.05 * k;
    }
    check(std::fabs(reconstruction_residual<2>(vr, L, L, dx)) < 1e-15, "reconstruction residual of a linear field");
    check(std::fabs(reconstruction_residual<2>(vr, li, lj, dx)) < 1e-15, "reconstruction residual, L averaged");
    const double zero[9] = {};
    check(reconstruction_residual<2>(vr, zero, zero, dx) == vr, "reconstruction residual without L is v_ij . x_ij");
    // a pairing mode: i and j approach while L says nothing; hand value and the sign
    // (Pi < 0 when the residual closes the pair: the force pushes them apart)
    const double h = 0.5, eta2 = 0.01, rsq = 1.0;
    check(close(hourglass_pi(-2.0, rsq, h, eta2, 0.4, 10.0, 4.0), 0.4 * 10.0 * 0.5 * 2.0 / ((1.0 + 0.0025) * 4.0), 1e-14),
          "hourglass_pi hand value");
    check(hourglass_pi(2.0, rsq, h, eta2, 0.4, 10.0, 4.0) == -hourglass_pi(-2.0, rsq, h, eta2, 0.4, 10.0, 4.0),
          "hourglass_pi acts on opening residuals too, with the opposite sign");
    check(close(hourglass_pi(-2.0, rsq, h, eta2, 0.4, 10.0, 4.0), monaghan_pi(-2.0, rsq, h, eta2, 0.4, 0.0, 10.0, 4.0), 1e-14),
          "hourglass_pi with L = 0 on an approaching pair is Monaghan's linear term");
  }
  // the viscosity switches: the compression switch is 1 in uniaxial strain (any
  // dimension, either sign) and in a dilatation, 0 in isochoric flow (simple shear, a
  // straining flow, a rigid rotation) and at rest; Balsara's is 0 in a shear or a
  // rotation but ~1 in an irrotational straining flow with a small compression
  {
    const double c = 4000.0, h = 1e-3, eps = 1e-6;
    double uni[9] = {}, dil[9] = {}, shear[9] = {}, strain[9] = {}, rot[9] = {}, rest[9] = {};
    uni[0] = -300.0;                                        // v_x = -300 x
    for (int k = 0; k < 3; ++k) dil[4 * k] = 50.0;          // v = 50 x
    shear[1] = 200.0;                                       // v_x = 200 y
    strain[0] = -100.0, strain[4] = 100.0;                  // v = (-100 x, 100 y)
    rot[1] = -70.0, rot[3] = 70.0;                          // rigid rotation about z
    check(close(compression_factor<2>(uni, c, h, eps), 1.0, 1e-12) &&
              close(compression_factor<3>(uni, c, h, eps), 1.0, 1e-12),
          "compression switch: 1 in uniaxial strain, 2D and 3D");
    uni[0] = 300.0;
    check(close(compression_factor<3>(uni, c, h, eps), 1.0, 1e-12),
          "compression switch: 1 in uniaxial extension (Pi acts only on approaching pairs)");
    check(compression_factor<3>(dil, c, h, eps) == 1.0 && compression_factor<1>(uni, c, h, eps) == 1.0,
          "compression switch: 1 in a dilatation, and in 1D wherever div v != 0");
    check(compression_factor<2>(shear, c, h, eps) == 0.0 && compression_factor<3>(strain, c, h, eps) == 0.0 &&
              compression_factor<3>(rot, c, h, eps) == 0.0 && compression_factor<3>(rest, c, h, eps) == 0.0,
          "compression switch: 0 in simple shear, a straining flow, a rotation and at rest");
    // half the compression of uniaxial strain on top of a shear of the same size
    double mixed[9] = {};
    mixed[0] = -100.0, mixed[1] = 100.0;
    const double dev = std::sqrt(2.0 * 50.0 * 50.0 + 100.0 * 100.0);    // |L - div/2 I|, 2D
    check(close(compression_factor<2>(mixed, c, h, eps), 100.0 / (std::sqrt(2.0) * dev), 1e-12),
          "compression switch hand value, compression plus shear");
    check(balsara_factor<2>(shear, c, h, 1e-4) == 0.0 && balsara_factor<3>(rot, c, h, 1e-4) == 0.0,
          "balsara: 0 in a shear and a rotation");
    check(close(balsara_factor<3>(uni, c, h, 1e-4), 300.0 / (300.0 + 1e-4 * c / h), 1e-12),
          "balsara hand value: |div| / (|div| + |curl| + eps c / h)");
    double strain_c[9] = {};
    strain_c[0] = -110.0, strain_c[4] = 100.0;    // a straining flow with a small compression
    check(balsara_factor<2>(strain_c, c, h, 1e-8) > 0.9 && compression_factor<2>(strain_c, c, h, 1e-8) < 0.1,
          "an irrotational straining flow: balsara ~1, the compression switch ~0");
  }
  // stress diffusion: the residual R = lap - grad . xr of a linear stress field is 0 on a
  // one-sided (truncated) support; an odd-even pattern gives the whole jump; the strain
  // rate of a stress rate gives that stress rate back through lambda tr(e) I + 2 G e
  {
    const double h = 0.6;
    const double g[3] = {0.7, -0.3, 0.2};    // sigma_c(x) = s0_c + g_c x + 0.5 g_c y
    double lap[3] = {}, xr[2] = {}, grad[6] = {}, a[3] = {}, sf = 0.0;
    double lap_oe[3] = {}, xr_oe[2] = {}, grad_oe[6] = {}, a_oe[3] = {}, sf_oe = 0.0;
    struct Neighbour {
      double v, dwr, dx[2];
    };
    std::vector<Neighbour> half;    // the one-sided support, for the rate bound
    // atom i at the origin: the linear field over one side only (ix <= 0), the odd-even
    // columns over the whole support (their gradient estimate is 0 by symmetry)
    for (int ix = -2; ix <= 2; ++ix)
      for (int iy = -2; iy <= 2; ++iy) {
        if (ix == 0 && iy == 0) continue;
        const double xj[2] = {0.5 * ix, 0.5 * iy};
        const double dx[2] = {-xj[0], -xj[1]};
        const double r = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1]);
        if (r >= 2.0 * h) continue;
        const double dwr = -(2.0 * h - r) / r;    // any dW/dr < 0 does for the identity
        double dsig[3], dsig_oe[3];
        for (int c = 0; c < 3; ++c) {
          dsig[c] = g[c] * (xj[0] + 0.5 * xj[1]);
          dsig_oe[c] = (ix % 2 != 0) ? -2.0 * (c + 1) : 0.0;    // columns alternate
        }
        if (ix <= 0) {
          add_stress_diffusion<2>(lap, xr, &sf, grad, 0.25, dwr, dsig, dx);
          add_correction_matrix<2>(a, 0.25 * dwr, dx);
          half.push_back({0.25, dwr, {dx[0], dx[1]}});
        }
        add_stress_diffusion<2>(lap_oe, xr_oe, &sf_oe, grad_oe, 0.25, dwr, dsig_oe, dx);
        add_correction_matrix<2>(a_oe, 0.25 * dwr, dx);
      }
    double am[2][2], inv[2][2], am_oe[2][2], inv_oe[2][2];
    unpack_symmetric<2>(a, am);
    unpack_symmetric<2>(a_oe, am_oe);
    check(invert_correction<2>(am, inv, 1e-6) == CORRECTION_OK, "stress diffusion: A of a half support");
    check(invert_correction<2>(am_oe, inv_oe, 1e-6) == CORRECTION_OK, "stress diffusion: A of a full support");
    for (int c = 0; c < 3; ++c) {
      double r = lap[c], r_oe = lap_oe[c];
      for (int q = 0; q < 2; ++q) {
        double gq = 0.0, gq_oe = 0.0;
        for (int k = 0; k < 2; ++k) {
          gq += grad[c * 2 + k] * inv[k][q];
          gq_oe += grad_oe[c * 2 + k] * inv_oe[k][q];
        }
        r -= gq * xr[q];
        r_oe -= gq_oe * xr_oe[q];
      }
      check(std::fabs(r) < 1e-13 * std::fabs(lap[c]), "stress diffusion residual of a linear field, one-sided");
      check(r_oe < 0.0 && close(r_oe, lap_oe[c], 1e-13), "stress diffusion: the whole jump of odd-even columns");
      // the odd-even pattern (sigma_i = c + 1, its odd columns -(c + 1)) decays at the rate
      // -R / sigma_i, within the Gershgorin bound of the full support (u = 0 by symmetry)
      const double decay = -r_oe / (c + 1.0);
      const double gamma_oe = diffusion_rate_bound(sf_oe, 0.0);
      check(decay > 0.25 * gamma_oe && decay <= gamma_oe, "stress diffusion: odd-even decay within its bound");
    }
    // the bound on the one-sided support: 2 sum_j |c_ij|, c_ij = V_j [F_ij - grad_i W_ij . u]
    // with u = A^-1 xr, computed pair by pair, is below diffusion_rate_bound and close to it
    {
      double u[2] = {};
      for (int k = 0; k < 2; ++k)
        for (int q = 0; q < 2; ++q) u[k] += inv[k][q] * xr[q];
      double exact = 0.0;
      for (const Neighbour &nb : half) {
        const double f = -2.0 * nb.v * nb.dwr;
        const double gu = nb.v * nb.dwr * (nb.dx[0] * u[0] + nb.dx[1] * u[1]);
        exact += 2.0 * std::fabs(f - gu);
      }
      const double unorm = std::sqrt(u[0] * u[0] + u[1] * u[1]);
      const double gamma = diffusion_rate_bound(sf, xr[0] * u[0] + xr[1] * u[1]);
      check(unorm > 0.1 / h && exact <= gamma * (1.0 + 1e-14) && gamma < 1.5 * exact,
            "stress diffusion: the Gershgorin bound of a one-sided support");
    }
    // the leapfrog's step with explicit damping: factor 1 without it, and 2 / gamma
    // (the explicit diffusion limit) as the frequency goes to 0
    check(damped_step_factor(0.0) == 1.0, "damped_step_factor(0) = 1");
    {
      const double omega = 1e-6, gamma = 3.0;
      check(close(omega * damped_step_factor(gamma / (2.0 * omega)), gamma, 1e-9),
            "damped_step_factor: the step 2 / gamma of a pure diffusion");
    }
    // strain rate of a stress rate: back through sigma_dot = lambda tr(e) I + 2 G e (2D plane)
    const double sdot[3] = {3.0, -1.0, 0.5}, M = 10.0, G = 2.5, lambda = M - 2.0 * G;
    double e[3][3];
    strain_rate_of_stress_rate<2>(sdot, M, G, e);
    const double tre = e[0][0] + e[1][1];
    check(close(lambda * tre + 2.0 * G * e[0][0], 3.0, 1e-14) && close(lambda * tre + 2.0 * G * e[1][1], -1.0, 1e-14) &&
              close(2.0 * G * e[0][1], 0.5, 1e-14) && e[0][1] == e[1][0] && e[2][2] == 0.0,
          "strain_rate_of_stress_rate inverts Hooke's law in the plane");
    double e0[3][3];
    const double sd3[6] = {3.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    strain_rate_of_stress_rate<3>(sd3, 4.0, 0.0, e0);
    check(close(e0[0][0], 1.0 / 12.0, 1e-15) && e0[0][0] == e0[2][2] && e0[0][1] == 0.0,
          "strain_rate_of_stress_rate without strength: the isotropic strain of the pressure rate");
  }
  // limited approach velocity of the viscosity: 0 for a linear field (both gradients
  // agree with the jump), the whole jump for a pairing mode (L = 0) or when the two
  // gradients disagree in sign, 0 for a receding pair, never beyond the jump
  {
    const double dx[2] = {1.0, 0.0};
    const double l1[9] = {-2.0, 0, 0, 0, 0, 0, 0, 0, 0};       // du/dx = -2: x . L x = -2
    const double l3[9] = {-6.0, 0, 0, 0, 0, 0, 0, 0, 0};
    const double lp[9] = {2.0, 0, 0, 0, 0, 0, 0, 0, 0};
    const double zero[9] = {};
    check(limited_approach_velocity<2>(-2.0, l1, l1, dx) == 0.0, "limited viscosity: a linear field");
    check(limited_approach_velocity<2>(-2.0, zero, zero, dx) == -2.0, "limited viscosity: L = 0");
    check(limited_approach_velocity<2>(-2.0, l1, lp, dx) == -2.0, "limited viscosity: opposite gradients");
    check(limited_approach_velocity<2>(2.0, l1, l1, dx) == 0.0, "limited viscosity: a receding pair");
    // a_i = -2, a_j = -6: phi = 4 * 12 / 64 = 3/4, vr* = -5 + 3/4 * 4 = -2 (hand value)
    check(close(limited_approach_velocity<2>(-5.0, l1, l3, dx), -2.0, 1e-15),
          "limited viscosity: van Leer hand value");
    // the same gradients on a smaller jump: the reconstruction would overshoot, kept at 0
    check(limited_approach_velocity<2>(-1.0, l1, l3, dx) == 0.0, "limited viscosity: no sign change");
    // gradients that predict less than the jump: the rest is viscous
    check(close(limited_approach_velocity<2>(-8.0, l1, l1, dx), -6.0, 1e-15),
          "limited viscosity: what the gradients do not explain");
  }
  // midpoint reconstruction of the normal velocities: for a linear field v = L x + v0 both
  // sides reach the same midpoint value, e . v((x_i + x_j)/2)
  {
    const double L[9] = {0.3, -1.2, 0.0, 1.2, -0.1, 0.0, 0.0, 0.0, 0.0}, v0[2] = {2.0, -1.0};
    const double xi[2] = {0.4, -0.7}, xj[2] = {-0.2, 0.5};
    double dx[2], e[2], r = 0.0, ui = 0.0, uj = 0.0, umid = 0.0;
    for (int a = 0; a < 2; ++a) {
      dx[a] = xi[a] - xj[a];
      r += dx[a] * dx[a];
    }
    r = std::sqrt(r);
    for (int a = 0; a < 2; ++a) e[a] = -dx[a] / r;
    for (int a = 0; a < 2; ++a) {
      double vi = v0[a], vj = v0[a], vm = v0[a];
      for (int b = 0; b < 2; ++b) {
        vi += L[3 * a + b] * xi[b];
        vj += L[3 * a + b] * xj[b];
        vm += L[3 * a + b] * 0.5 * (xi[b] + xj[b]);
      }
      ui += vi * e[a];
      uj += vj * e[a];
      umid += vm * e[a];
    }
    check(close(ui + midpoint_increment<2>(L, e, dx, -0.5), umid, 1e-14) &&
              close(uj + midpoint_increment<2>(L, e, dx, 0.5), umid, 1e-14),
          "midpoint_increment reconstructs a linear field from both sides");
  }
  // limited midpoint states: increments towards the other side, at most half the jump
  {
    double ui = 0.0, uj = 1.0;
    limited_midpoint_states(ui, uj, 0.4, -0.4);
    check(ui == 0.4 && uj == 0.6, "limited_midpoint_states keeps a smooth field's increments");
    ui = 0.0, uj = 1.0;
    limited_midpoint_states(ui, uj, 0.8, 0.3);
    check(ui == 0.5 && uj == 1.0, "limited_midpoint_states: overshoot cut at half the jump, no step away");
    ui = 2.0, uj = -2.0;
    limited_midpoint_states(ui, uj, -0.5, 5.0);
    check(ui == 1.5 && uj == 0.0, "limited_midpoint_states, a decreasing jump");
  }
  // pair work f . v_ij
  {
    const double f[3] = {1.0, -2.0, 0.5}, v[3] = {4.0, 1.0, 2.0};
    check(work<3>(f, v) == 3.0, "work hand value");
  }
  // acoustic Riemann state: both characteristics hold, t* - t_i = Z_i (u* - u_i) and
  // t* - t_j = -Z_j (u* - u_j); equal impedances, one at rest: u* = v/2, t* = -Z v/2
  {
    const InterfaceState s = riemann_interface(1.0, 2.0, -1.0, 3.0, 0.0, -5.0);
    check(s.u == -0.5 && s.t == -3.5, "riemann_interface hand values");
    check(close(s.t - (-1.0), 1.0 * (s.u - 2.0), 1e-15) && close(s.t - (-5.0), -3.0 * (s.u - 0.0), 1e-15),
          "riemann_interface characteristics");
    const InterfaceState e = riemann_interface(7.0, 10.0, 0.0, 7.0, 0.0, 0.0);
    check(e.u == 5.0 && e.t == -35.0, "riemann_interface identical bodies");
    const double t[6] = {1.0, 2.0, 0.0, 0.5, 0.0, 0.0}, n[2] = {std::sqrt(0.5), std::sqrt(0.5)};
    check(close(normal_component<2>(t, n), 2.0, 1e-15), "normal_component e.t.e");
  }
  // the contact interface: the mirrored contact velocity
  {
    double dvi[2], dvj[2];
    const double dv[2] = {2.0, -4.0};
    contact_mirror_increments<2>(3.0, 1.0, dv, dvi, dvj);
    // v* - v_i = Z_j/(Z_i+Z_j) dv = dv/4: twice that for i, and 2 Z_i/(Z_i+Z_j) = 3/2 for j
    check(dvi[0] == 1.0 && dvi[1] == -2.0 && dvj[0] == 3.0 && dvj[1] == -6.0,
          "contact_mirror_increments hand values");
    contact_mirror_increments<2>(5.0, 5.0, dv, dvi, dvj);
    check(dvi[0] == dv[0] && dvi[1] == dv[1] && dvj[0] == dv[0] && dvj[1] == dv[1],
          "contact_mirror_increments: equal impedances give the same-side increment");
  }
}

int main()
{
  test_kernel();
  test_correction();
  test_clipped_inverse();
  test_eos();
  test_parse_errors();
  test_johnson_cook();
  test_plastic_return();
  test_mie_gruneisen_hugoniot();
  test_numbers();
  test_jaumann_rotation();
  test_uniaxial_strain_hel();
  test_failure();
  test_failure_parse();
  test_pair_terms();
  std::printf("%d passed, %d failed\n", npass, nfail);
  return nfail == 0 ? 0 : 1;
}
