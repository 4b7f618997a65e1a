// The added-mass and damping fit of a forced harmonic motion (motion/harmonic_fit.hpp): a
// synthetic linear force F = −m_a ξ̈ − b ξ̇ − c ξ + F₀ is recovered to 1e-10 on uniform and on
// irregular samples, within its standard error under noise, past a transient it skips; a second
// harmonic does not leak into the first on clustered samples; too short a record is refused.
#include "motion/harmonic_fit.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

using sl::motion::fit_harmonic;
using sl::motion::HarmonicFit;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A heave test: A = 2 cm, T = 0.8 s, φ = 0.3, m_a = 12.3 kg, b = 4.5 N s/m, c = 250 N/m, F₀ = −7 N.
struct Linear {
  double A = 0.02, T = 0.8, phase = 0.3, m_a = 12.3, b = 4.5, c = 250.0, F0 = -7.0;
  double force(double t) const {
    const double w = kTwoPi / T, th = w * t + phase;
    const double xi = A * std::sin(th), xi_dot = A * w * std::cos(th), xi_ddot = -A * w * w * std::sin(th);
    return -m_a * xi_ddot - b * xi_dot - c * xi + F0;
  }
};

// A deterministic uniform deviate in [0, 1).
struct Lcg {
  std::uint64_t s = 12345;
  double next() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * (1.0 / 9007199254740992.0);
  }
};

void expect_recovered(const HarmonicFit& f, const Linear& L, double rel) {
  EXPECT_NEAR(f.added_mass, L.m_a, rel * L.m_a);
  EXPECT_NEAR(f.damping, L.b, rel * L.b);
  EXPECT_NEAR(f.mean, L.F0, rel * std::abs(L.F0));
}

}  // namespace

// Uniform samples over 6 periods, 2 skipped: 4 whole periods, t = 1.6..4.8 s, exact to 1e-10.
TEST(HarmonicFit, RecoversAddedMassAndDampingOnUniformSamples) {
  const Linear L;
  std::vector<double> t, F;
  for (int k = 0; k <= 1200; ++k) {
    t.push_back(k * L.T / 200.0);
    F.push_back(L.force(t.back()));
  }
  const HarmonicFit f = fit_harmonic(t, F, L.A, L.T, L.phase, L.c, 2.0);
  expect_recovered(f, L, 1e-10);
  EXPECT_EQ(f.periods, 4);
  EXPECT_NEAR(f.t_from, 1.6, 1e-15);
  EXPECT_NEAR(f.t_to, 4.8, 1e-14);
  EXPECT_LT(f.rms_residual, 1e-12);
  const double w = kTwoPi / L.T;
  EXPECT_NEAR(f.in_phase, L.A * (L.m_a * w * w - L.c), 1e-10 * std::abs(f.in_phase));
  EXPECT_NEAR(f.quadrature, -L.b * L.A * w, 1e-10 * std::abs(f.quadrature));
  // A record a little short of 5 whole periods after the skip still gives 4.
  t.resize(1199);
  F.resize(1199);
  EXPECT_EQ(fit_harmonic(t, F, L.A, L.T, L.phase, L.c, 2.0).periods, 3);
}

// Irregular samples (steps from 0.1 to 1.9 times their mean, as an adaptive time step makes), the
// window's ends between samples, a fractional skip: exact to 1e-10; a rotation (roll) the same.
TEST(HarmonicFit, RecoversOnIrregularSamples) {
  Linear L;
  L.phase = -1.1;
  Lcg rng;
  std::vector<double> t = {0.0}, F = {L.force(0.0)};
  while (t.back() < 7.3 * L.T) {
    t.push_back(t.back() + (0.1 + 1.8 * rng.next()) * L.T / 150.0);
    F.push_back(L.force(t.back()));
  }
  const HarmonicFit f = fit_harmonic(t, F, L.A, L.T, L.phase, L.c, 1.5);
  expect_recovered(f, L, 1e-10);
  EXPECT_EQ(f.periods, 5);
  EXPECT_NEAR(f.t_from, 1.2, 1e-15);

  Linear roll;  // kg m², N m s, N m/rad
  roll.A = 0.1;
  roll.T = 1.7;
  roll.m_a = 0.8;
  roll.b = 0.3;
  roll.c = 15.0;
  roll.F0 = 0.02;
  std::vector<double> tr, Fr;
  for (double s = 0.0; s < 6.0 * roll.T; s += 0.003 + 0.004 * rng.next()) {
    tr.push_back(s);
    Fr.push_back(roll.force(s));
  }
  expect_recovered(fit_harmonic(tr, Fr, roll.A, roll.T, roll.phase, roll.c, 2.0), roll, 1e-10);
}

// Noise of ±5 % of the force amplitude: each coefficient within 5 standard errors of the least
// squares, σ √(2/N) per coefficient with σ = 0.05 |F|/√3 (uniform noise) and N samples in the window.
TEST(HarmonicFit, RecoversWithinTheStandardErrorUnderNoise) {
  const Linear L;
  const double w = kTwoPi / L.T;
  const double amp = std::hypot(L.A * (L.m_a * w * w - L.c), L.b * L.A * w);
  Lcg rng;
  std::vector<double> t, F;
  for (int k = 0; k <= 4000; ++k) {
    t.push_back(k * 10.0 * L.T / 4000.0);
    F.push_back(L.force(t.back()) + 0.05 * amp * (2.0 * rng.next() - 1.0));
  }
  const HarmonicFit f = fit_harmonic(t, F, L.A, L.T, L.phase, L.c, 2.0);
  const double n = 8.0 / 10.0 * 4000.0, se = 0.05 * amp / std::sqrt(3.0) * std::sqrt(2.0 / n);
  EXPECT_NEAR(f.in_phase, L.A * (L.m_a * w * w - L.c), 5.0 * se);
  EXPECT_NEAR(f.quadrature, -L.b * L.A * w, 5.0 * se);
  EXPECT_NEAR(f.added_mass, L.m_a, 5.0 * se / (L.A * w * w));
  EXPECT_NEAR(f.damping, L.b, 5.0 * se / (L.A * w));
  EXPECT_NEAR(f.rms_residual, 0.05 * amp / std::sqrt(3.0), 0.1 * 0.05 * amp);
}

// A start transient that has died out by the end of the skipped periods does not enter the fit.
TEST(HarmonicFit, SkipsTheTransient) {
  const Linear L;
  auto bump = [&](double t) {  // 40 N, zero from t = 1.5 T on
    const double s = t / (1.5 * L.T);
    return s < 1.0 ? 40.0 * std::pow(std::sin(std::numbers::pi * s), 2) : 0.0;
  };
  std::vector<double> t, F;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(k * L.T / 125.0);
    F.push_back(L.force(t.back()) + bump(t.back()));
  }
  expect_recovered(fit_harmonic(t, F, L.A, L.T, L.phase, L.c, 2.0), L, 1e-10);
  const HarmonicFit early = fit_harmonic(t, F, L.A, L.T, L.phase, L.c, 0.0);
  EXPECT_GT(std::abs(early.mean - L.F0), 1.0);  // the bump biases a fit that keeps it
  EXPECT_EQ(early.periods, 8);
}

// A second harmonic (a nonlinear force) on samples clustered in one half of each period: the
// trapezoidal weights keep it orthogonal to the first (error O(h²)); unweighted least squares
// over the same samples would not.
TEST(HarmonicFit, SecondHarmonicDoesNotLeakOnClusteredSamples) {
  const Linear L;
  const double w = kTwoPi / L.T;
  auto force = [&](double t) {
    return L.force(t) + 3.0 * std::cos(2.0 * (w * t + L.phase)) + 2.0 * std::sin(2.0 * w * t);
  };
  std::vector<double> t, F;
  for (double s = 0.0; s < 6.0 * L.T;) {
    t.push_back(s);
    F.push_back(force(s));
    const double frac = std::fmod(s / L.T, 1.0);
    s += (frac < 0.5 ? 1.0 : 8.0) * L.T / 2000.0;  // 8 times denser in the first half
  }
  const HarmonicFit f = fit_harmonic(t, F, L.A, L.T, L.phase, L.c, 1.0);
  expect_recovered(f, L, 1e-4);
  // The residual is the second harmonic, (3 − 2 sin 2φ) cos 2θ + 2 cos 2φ sin 2θ, θ = ωt + φ.
  const double c2 = 3.0 - 2.0 * std::sin(2.0 * L.phase), s2 = 2.0 * std::cos(2.0 * L.phase);
  EXPECT_NEAR(f.rms_residual, std::sqrt((c2 * c2 + s2 * s2) / 2.0), 1e-3);
  // Unweighted least squares over the same window's samples.
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < f.t_from || t[k] > f.t_to) continue;
    const double th = w * t[k] + L.phase;
    const Eigen::Vector3d phi(1.0, std::cos(th), std::sin(th));
    N += phi * phi.transpose();
    r += F[k] * phi;
  }
  const Eigen::Vector3d plain = N.ldlt().solve(r);
  EXPECT_GT(std::abs(-plain(1) / (L.A * w) - L.b), 0.05 * L.b);  // its damping is off by more than 5 %
}

// Too short a record after the skip, and inconsistent inputs, are refused with a message.
TEST(HarmonicFit, RefusesWhatCannotBeFitted) {
  const Linear L;
  std::vector<double> t, F;
  for (int k = 0; k <= 500; ++k) {  // 2.5 periods
    t.push_back(k * L.T / 200.0);
    F.push_back(L.force(t.back()));
  }
  try {
    fit_harmonic(t, F, L.A, L.T, L.phase, L.c, 2.0);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("less than one whole period (T = 0.8 s) after the 2 skipped periods"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(fit_harmonic(t, F, L.A, L.T, L.phase, L.c, 1.5));
  EXPECT_THROW(fit_harmonic(t, std::vector<double>(3, 0.0), L.A, L.T, L.phase, L.c, 0.0), std::invalid_argument);
  EXPECT_THROW(fit_harmonic(t, F, 0.0, L.T, L.phase, L.c, 0.0), std::invalid_argument);
  EXPECT_THROW(fit_harmonic(t, F, L.A, -1.0, L.phase, L.c, 0.0), std::invalid_argument);
  EXPECT_THROW(fit_harmonic(t, F, L.A, L.T, L.phase, L.c, -1.0), std::invalid_argument);
  std::vector<double> back = t;
  std::swap(back[10], back[11]);
  EXPECT_THROW(fit_harmonic(back, F, L.A, L.T, L.phase, L.c, 0.0), std::invalid_argument);
  // One sample per period (aliased: cos and sin constant over the samples) does not resolve it.
  std::vector<double> ta, Fa;
  for (int k = 0; k <= 6; ++k) {
    ta.push_back(k * L.T);
    Fa.push_back(L.force(ta.back()));
  }
  try {
    fit_harmonic(ta, Fa, L.A, L.T, L.phase, L.c, 0.0);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("do not resolve the period"), std::string::npos) << e.what();
  }
}
