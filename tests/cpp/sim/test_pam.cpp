#include <gtest/gtest.h>

#include <cmath>

#include "myoctl/core/rng.h"
#include "myoctl/sim/pam.h"

namespace myoctl::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Chou & Hannaford's force in its original form, written from the braid
// angle theta of the deformed muscle (cos theta = (1 - eps) cos theta0):
//   F = pi r0^2 P (3 cos^2 theta - 1) / sin^2 theta0,
// a different algebraic route from pam_static_force's a, b form.
double chou_hannaford_reference(double r0, double theta0, double pressure_pa, double eps) {
  const double c = (1.0 - eps) * std::cos(theta0);
  return std::max(0.0, M_PI * r0 * r0 * pressure_pa * (3 * c * c - 1) / std::pow(std::sin(theta0), 2));
}

PamConfig ideal_muscle() {
  PamConfig p;
  p.tondu_k = 1.0;  // Chou & Hannaford's cylinder
  p.radius = 0.007;
  p.braid_angle = 25 * kDeg;
  return p;
}

TEST(PamForce, MatchesChouHannafordFromTheBraidAngle) {
  const PamConfig p = ideal_muscle();
  for (double bar : {0.5, 2.0, 6.0}) {
    for (double eps : {-0.05, 0.0, 0.1, 0.2, 0.3}) {
      const double ref = chou_hannaford_reference(p.radius, p.braid_angle, bar * 1e5, eps);
      EXPECT_NEAR(pam_static_force(p, bar, eps), ref, 1e-9 * std::max(1.0, ref)) << bar << " bar, eps " << eps;
    }
  }
  // The textbook number: at rest length F = pi r0^2 P (3 cos^2 theta0 - 1) / sin^2 theta0.
  EXPECT_NEAR(pam_static_force(p, 1.0, 0.0), M_PI * 0.007 * 0.007 * 1e5 * (3 * std::pow(std::cos(25 * kDeg), 2) - 1) /
                                                 std::pow(std::sin(25 * kDeg), 2),
              1e-9);
}

TEST(PamForce, TonduFactorShrinksTheContractionRange) {
  PamConfig p = ideal_muscle();
  const double ideal_max = pam_max_contraction(p);
  EXPECT_NEAR(ideal_max, 1.0 - 1.0 / (std::sqrt(3.0) * std::cos(p.braid_angle)), 1e-12);
  p.tondu_k = 1.25;
  EXPECT_NEAR(pam_max_contraction(p), ideal_max / 1.25, 1e-12);
  // Tondu & Lopez: F = pi r0^2 P [a (1 - k eps)^2 - b].
  const double a = 3 / std::pow(std::tan(p.braid_angle), 2), b = 1 / std::pow(std::sin(p.braid_angle), 2);
  EXPECT_NEAR(pam_static_force(p, 3.0, 0.1), M_PI * 0.007 * 0.007 * 3e5 * (a * std::pow(1 - 0.125, 2) - b), 1e-9);
}

TEST(PamForce, IsZeroAtAndBeyondMaximalContractionAndWithoutPressure) {
  PamConfig p;
  const double eps_max = pam_max_contraction(p);
  EXPECT_GT(pam_static_force(p, 6.0, eps_max - 1e-3), 0.0);
  EXPECT_EQ(pam_static_force(p, 6.0, eps_max), 0.0);
  EXPECT_EQ(pam_static_force(p, 6.0, eps_max + 0.05), 0.0);
  EXPECT_EQ(pam_static_force(p, 6.0, 0.9), 0.0);
  EXPECT_EQ(pam_static_force(p, 6.0, 2.0), 0.0);  // beyond 1/k: (1 - k eps) < 0 must not count
  EXPECT_EQ(pam_static_force(p, 0.0, 0.1), 0.0);
  EXPECT_EQ(pam_static_force(p, -1.0, 0.1), 0.0);
}

TEST(PamForce, GrowsWithPressureAndFallsWithContraction) {
  PamConfig p;
  double last = 0.0;
  for (double bar = 0.5; bar <= 6.0; bar += 0.5) {
    const double f = pam_static_force(p, bar, 0.1);
    EXPECT_GT(f, last);
    EXPECT_NEAR(f / bar, pam_static_force(p, 1.0, 0.1), 1e-9 * f);  // linear in pressure
    last = f;
  }
  last = 1e12;
  for (double eps = -0.05; eps < pam_max_contraction(p); eps += 0.01) {
    const double f = pam_static_force(p, 3.0, eps);
    EXPECT_LT(f, last) << eps;
    last = f;
  }
}

TEST(PamParamsText, KeysApplyAndBadOnesAreNamed) {
  const PamConfig p = pam_params_from_keys({{"radius_m", 0.01}, {"braid_angle_deg", 20}, {"p_max_bar", 3}},
                                           PamConfig{}, "field");
  EXPECT_DOUBLE_EQ(p.radius, 0.01);
  EXPECT_NEAR(p.braid_angle, 20 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(p.p_max, 3.0);
  EXPECT_DOUBLE_EQ(p.rest_length, PamConfig{}.rest_length);
  try {
    pam_params_from_keys({{"radius", 0.01}}, PamConfig{}, "model text pam:x");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("model text pam:x: unknown PAM parameter 'radius'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("radius_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pam_params_from_keys({{"braid_angle_deg", 60}}, PamConfig{}, "f"), std::invalid_argument);
  EXPECT_THROW(pam_params_from_keys({{"tondu_k", 0.9}}, PamConfig{}, "f"), std::invalid_argument);
  EXPECT_THROW(pam_params_from_keys({{"home_contraction", 0.5}}, PamConfig{}, "f"), std::invalid_argument);
  EXPECT_THROW(pam_params_from_keys({{"lag_inflate_s", 0}}, PamConfig{}, "f"), std::invalid_argument);
}

// One muscle on a transmission whose length the test prescribes.
struct OneMuscle {
  PamConfig p;
  double dt = 1e-3;
  double home = 0.5;  // transmission length at home, m
  PamBank bank;
  explicit OneMuscle(const PamConfig& params) : p(params), bank({params}, dt, Vector::Constant(1, 0.5)) {}
  // Transmission length at which the muscle has contraction eps.
  double length_at(double eps) const { return home - p.rest_length * (1 - p.home_contraction) + p.rest_length * (1 - eps); }
  void step(double desired, double length, double velocity) {
    bank.step(Vector::Constant(1, desired), Vector::Constant(1, length), Vector::Constant(1, velocity));
  }
};

TEST(PamBank, CableOffsetPutsTheMuscleAtItsHomeContraction) {
  PamConfig p;
  p.home_contraction = 0.12;
  OneMuscle m(p);
  m.step(0.0, m.home, 0.0);
  EXPECT_NEAR(m.bank.contractions()[0], 0.12, 1e-12);
  m.step(0.0, m.length_at(0.2), 0.0);
  EXPECT_NEAR(m.bank.contractions()[0], 0.2, 1e-12);
}

TEST(PamBank, PressureWaitsOutTheValveDeadTimeThenLagsFirstOrder) {
  PamConfig p;
  p.valve_dead_time = 0.012;  // 12 steps
  p.lag_inflate = 0.05;
  p.lag_deflate = 0.02;
  p.p_max = 6.0;
  OneMuscle m(p);
  EXPECT_EQ(m.bank.valve_dead_time_steps(0), 12);
  const double L = m.length_at(0.1);
  for (int k = 0; k < 12; ++k) {
    m.step(4.0, L, 0.0);
    EXPECT_EQ(m.bank.pressures()[0], 0.0) << "pressure rose at step " << k << ", inside the dead time";
  }
  m.step(4.0, L, 0.0);
  EXPECT_GT(m.bank.pressures()[0], 0.0);
  // After one time constant (50 steps after the dead time) 1 - 1/e of the step.
  for (int k = 1; k < 50; ++k) m.step(4.0, L, 0.0);
  EXPECT_NEAR(m.bank.pressures()[0], 4.0 * (1 - std::exp(-1.0)), 1e-9);
  for (int k = 0; k < 1000; ++k) m.step(4.0, L, 0.0);
  EXPECT_NEAR(m.bank.pressures()[0], 4.0, 1e-6);
  // Venting uses the deflation constant (and its own dead time).
  for (int k = 0; k < 12 + 20; ++k) m.step(0.0, L, 0.0);
  EXPECT_NEAR(m.bank.pressures()[0], 4.0 * std::exp(-1.0), 1e-6);
}

TEST(PamBank, PressureNeverLeavesZeroToPmax) {
  PamConfig p;
  p.p_max = 3.0;
  p.valve_dead_time = 0.0;
  OneMuscle m(p);
  Rng rng(3);
  for (int k = 0; k < 5000; ++k) {
    m.step(rng.uniform(-5.0, 20.0), m.length_at(rng.uniform(-0.05, 0.4)), rng.uniform(-2, 2));
    ASSERT_GE(m.bank.pressures()[0], 0.0);
    ASSERT_LE(m.bank.pressures()[0], 3.0);
  }
  for (int k = 0; k < 2000; ++k) m.step(100.0, m.length_at(0.1), 0.0);
  EXPECT_NEAR(m.bank.pressures()[0], 3.0, 1e-9);  // a desired 100 bar is a desired 3 bar
}

TEST(PamBank, OnlyPullsWhateverTheMotion) {
  PamConfig p;
  p.damping = 500;  // a large viscous term tries to push while shortening fast
  OneMuscle m(p);
  Rng rng(7);
  int negative_sums = 0;
  for (int k = 0; k < 20000; ++k) {
    const double eps = rng.uniform(-0.1, 0.5), v = rng.uniform(-5.0, 5.0);
    m.step(rng.uniform(0, 6), m.length_at(eps), v);
    ASSERT_GE(m.bank.tensions()[0], 0.0) << "pushed at eps " << eps << ", v " << v;
    if (v < -1.0 && m.bank.tensions()[0] == 0.0) ++negative_sums;
  }
  EXPECT_GT(negative_sums, 0) << "the clamp was never needed: the test did not test it";
}

TEST(PamBank, SlackBeyondMaximalContraction) {
  PamConfig p;
  p.valve_dead_time = 0.0;
  OneMuscle m(p);
  const double eps_max = pam_max_contraction(p);
  for (int k = 0; k < 500; ++k) m.step(6.0, m.length_at(0.1), 0.0);
  ASSERT_GT(m.bank.tensions()[0], 100.0);
  for (double eps : {eps_max, eps_max + 0.01, eps_max + 0.2}) {
    // Moving (damping, friction) and at full pressure, still nothing.
    m.step(6.0, m.length_at(eps), 0.3);
    EXPECT_EQ(m.bank.tensions()[0], 0.0) << eps;
    EXPECT_EQ(m.bank.friction_forces()[0], 0.0);
  }
  m.step(6.0, m.length_at(eps_max - 0.02), 0.0);
  EXPECT_GT(m.bank.tensions()[0], 0.0);
}

TEST(PamBank, PassiveStretchPullsWithoutPressure) {
  PamConfig p;
  p.passive_stiffness = 5000;
  p.friction = 0.0;
  p.friction_per_bar = 0.0;
  OneMuscle m(p);
  m.step(0.0, m.length_at(-0.02), 0.0);
  EXPECT_NEAR(m.bank.tensions()[0], 100.0, 1e-9);
  m.step(0.0, m.length_at(0.05), 0.0);
  EXPECT_EQ(m.bank.tensions()[0], 0.0);
}

// Quasi-static force-length loop at fixed pressure: lengthening needs more
// tension than shortening at the same length, by about 2 F_c, at any speed.
double loop_width(double speed_m_per_s) {
  PamConfig p;
  p.valve_dead_time = 0.0;
  p.damping = 0.0;
  p.friction = 2.0;
  p.friction_per_bar = 5.0;  // F_c = 2 + 5 * 3 = 17 N at 3 bar
  OneMuscle m(p);
  const double lo = m.length_at(0.2), hi = m.length_at(0.05), mid = 0.5 * (lo + hi);
  for (int k = 0; k < 2000; ++k) m.step(3.0, lo, 0.0);
  const double step = speed_m_per_s * m.dt;
  double up = 0, down = 0;
  for (double L = lo; L <= hi; L += step) {
    m.step(3.0, L, 0.0);
    if (std::abs(L - mid) < 0.5 * step) up = m.bank.tensions()[0];
  }
  for (double L = hi; L >= lo; L -= step) {
    m.step(3.0, L, 0.0);
    if (std::abs(L - mid) < 0.5 * step) down = m.bank.tensions()[0];
  }
  return up - down;
}

TEST(PamBank, FrictionMakesARateIndependentHysteresisLoop) {
  const double slow = loop_width(0.002), fast = loop_width(0.05);
  EXPECT_NEAR(slow, 2 * 17.0, 0.5);
  EXPECT_NEAR(fast, slow, 0.5);
}

TEST(PamBank, RejectsBadArguments) {
  EXPECT_THROW(PamBank({PamConfig{}}, 0.0, Vector::Zero(1)), std::invalid_argument);
  EXPECT_THROW(PamBank({PamConfig{}}, 1e-3, Vector::Zero(2)), std::invalid_argument);
  PamConfig bad;
  bad.radius = -1;
  EXPECT_THROW(PamBank({bad}, 1e-3, Vector::Zero(1)), std::invalid_argument);
  PamBank ok({PamConfig{}}, 1e-3, Vector::Zero(1));
  EXPECT_THROW(ok.step(Vector::Zero(2), Vector::Zero(1), Vector::Zero(1)), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::sim
