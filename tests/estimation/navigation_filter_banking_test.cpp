// The loosely coupled filter on a quadrotor's banked turns: once the vehicle
// banks, the barometer shows it the tilt that standing still hid.
#include "marssim/estimation/navigation_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "marssim/estimation/alignment.hpp"
#include "marssim/estimation/navigation_aids.hpp"
#include "synthetic_motion.hpp"

namespace marssim::estimation {

using testing::Adis16488;
using testing::AttitudeError;
using testing::IdealIncrement;
using testing::LevellingSecond;
using testing::Motion;
using testing::NoisyImu;
using testing::kDeg;

namespace {

/// A quadrotor's flight in N: still for 20 s, then round a level circle of
/// radius r at a rate that rises smoothly to ω over 5 s; its attitude is the
/// one its thrust must have (body down against the specific force), facing
/// along its velocity.
Motion BankedCircle(const core::LocalGravity& gravity, double r, double omega) {
  auto angle = [=](double t) {
    const double s = std::clamp((t - 20.0) / 5.0, 0.0, 1.0);
    // ∫ of the quintic smoothstep 6s⁵ − 15s⁴ + 10s³ of the rate over the ramp, then the full rate.
    const double ramp = 5.0 * (s * s * s * s * (s * s - 3.0 * s + 2.5));
    return omega * (t <= 25.0 ? ramp : 2.5 + (t - 25.0));
  };
  auto p = [=](double t) {
    const double a = angle(t);
    return Eigen::Vector3d(r * std::sin(a), r * (1.0 - std::cos(a)), 0.0);  // north, east: leaving north
  };
  auto R = [=](double t) {
    const double h = 1e-3;
    const Eigen::Vector3d a = (p(t + h) - 2 * p(t) + p(t - h)) / (h * h);
    const Eigen::Vector3d f = a - gravity.g_N(p(t));
    const Eigen::Vector3d z = -f.normalized();
    const double heading = angle(t);  // the velocity's direction from north
    const Eigen::Vector3d fwd(std::cos(heading), std::sin(heading), 0.0);
    const Eigen::Vector3d x = (fwd - fwd.dot(z) * z).normalized();
    Eigen::Matrix3d C;
    C << x, z.cross(x), z;
    return C;
  };
  return Motion{R, p};
}

}  // namespace

// Banking shows the vertical channel the tilt that standing still hid: the
// barometer then tells the tilt from the accelerometer bias, and the filter
// learns it no surer than it is, while that tilt is small (below).
TEST(NavigationFilter, BankedTurnsWithBarometricHeightsLearnTheTiltConsistently) {
  const core::LocalGravity gravity(core::Mars(), 0.3, -2000.0);
  // A tenth of the ADIS16488's bias repeatability (1.6 mg, a tactical-grade
  // accelerometer's): with the datasheet's 16 mg the tilt that standing still
  // hides is 2.4° on Mars, and the product of that tilt with the bias it hides,
  // ψ × C·δb, which the filter's first-order model drops, is no longer small
  // (b²/g = 6.6 mm/s², against the g·ψ·sin β ≈ 30 mm/s² a 12° bank shows): then
  // the tilt's error reaches 4.5σ and the position's 5.4σ, one source of the
  // simulated quadrotor's overconfidence (issue 11). Adding that product's mean,
  // E[ψ × C·δb] from the covariance, to the velocity (a second-order filter,
  // Gelb 1974, §6.1) brings them to 2.3σ and 2.4σ here, but not the simulated
  // quadrotor into its σ, so it is not in the filter.
  ImuNoiseFigures fig = Adis16488();
  fig.accel_turn_on_bias *= 0.1;
  const double tau = 1.0 / 200.0;
  const Motion flight = BankedCircle(gravity, 5.0, 0.4);
  double worst = 0.0, worst_position = 0.0;
  for (std::uint64_t seed : {21u, 22u, 23u, 24u, 25u}) {
    NoisyImu imu(fig, seed);
    const auto [w_mean, f_mean] = LevellingSecond(imu, flight, gravity, tau);
    InitialUncertainty u;
    u.heading_rad = 1.0 * kDeg;
    const AlignmentPrior prior = CoarseAlignment(w_mean, f_mean, 1.0, 0.0, Eigen::Vector3d::Zero(), u, fig, gravity);
    NavigationFilter filter(gravity, fig, prior.state, prior.covariance, 0.0, prior.gyro_bias, prior.accel_bias);
    core::RandomStream baro_noise(seed + 100);
    Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero();
    for (int k = 200; k < 200 * 80; ++k) {
      const double t = (k + 1) * tau;
      const ImuIncrement raw = imu.Corrupt(IdealIncrement(flight, gravity, k * tau, tau, 2));
      filter.Propagate(raw);
      gyro_sum += raw.dtheta_rad / tau;
      if ((k + 1) % 20 != 0) continue;
      if (t <= 20.0) {
        filter.Still();
        ZeroVelocity(filter, 0.001);
        ZeroAngularRate(filter, gyro_sum / 20.0, fig.gyro_noise_density / std::sqrt(0.1));
      } else {
        filter.Moving();
        BaroAltitude(filter, ImuMounting{}, -flight.p_OU_N(t).z() + 0.1 * baro_noise.Normal(), 0.1, 0.0);
      }
      gyro_sum.setZero();
      if (t > 20.0 && (k + 1) % 1000 == 0) {
        const Eigen::Vector3d psi = AttitudeError(flight.R_NU(t), filter.state().q_NU);
        const NavigationFilter::Covariance& P = filter.covariance();
        const Eigen::Vector3d dp = filter.state().p_OU_N - flight.p_OU_N(t);
        std::printf("seed %llu t %.0f: tilt error %.3f %.3f deg (sigma %.3f %.3f), position error %.2f %.2f m (sigma %.2f %.2f)\n",
                    static_cast<unsigned long long>(seed), t, psi.x() / kDeg, psi.y() / kDeg, std::sqrt(P(6, 6)) / kDeg,
                    std::sqrt(P(7, 7)) / kDeg, dp.x(), dp.y(), std::sqrt(P(0, 0)), std::sqrt(P(1, 1)));
        for (int i = 0; i < 2; ++i) {
          worst = std::max(worst, std::abs(psi[i]) / std::sqrt(P(6 + i, 6 + i)));
          worst_position = std::max(worst_position, std::abs(dp[i]) / std::sqrt(P(i, i)));
        }
      }
    }
  }
  std::printf("largest tilt error %.2f sigma, largest horizontal position error %.2f sigma\n", worst, worst_position);
  EXPECT_LT(worst, 3.0);
  EXPECT_LT(worst_position, 3.0);  // 8.7σ when the bias reaches N through the attitude the stop began with
}


}  // namespace marssim::estimation
