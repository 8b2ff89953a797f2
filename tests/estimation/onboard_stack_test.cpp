// The on-board stack fed only messages: a still vehicle aligns, then holds its
// pose with what aids it; a bad configuration is refused naming the field.
#include "marssim/estimation/onboard_stack.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "marssim/core/atmosphere.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"
#include "synthetic_motion.hpp"

namespace marssim::estimation {
namespace {

using testing::Adis16488;
using testing::IdealIncrement;
using testing::kDeg;
using testing::Motion;
using testing::NoisyImu;

StackConfig StillUavConfig() {
  StackConfig c;
  c.planet = &core::Mars();
  c.latitude_rad = 0.3;
  c.origin_elevation_m = -2000.0;
  c.imu = Adis16488();
  c.imu_period_s = 0.005;
  c.mounting.X_BU.linear() = core::RotZ(90 * kDeg);  // the case turned a quarter on the body
  c.mounting.X_BU.translation() = Eigen::Vector3d(0.1, 0.0, -0.05);
  c.start_p_OB_N = Eigen::Vector3d(4.0, -3.0, -10.0);
  c.start_heading_rad = 30 * kDeg;
  c.uncertainty.heading_rad = 1 * kDeg;
  c.ground_vehicle = false;
  c.baro_sigma_m = 0.3;
  c.baro_bias_walk = 0.001;
  return c;
}

/// Feeds `seconds` of a still body at `config`'s start (heading and position as
/// given) as IMU samples at 200 Hz and barometer readings at 10 Hz; returns every
/// solution. The IMU has `config`'s figures unless `simulated` gives others;
/// `levelled_gyro_bias_error` (optional) gets the stack's gyro-bias error as it levels.
std::vector<NavigationSolution> FeedStill(const StackConfig& config, double seconds, std::uint64_t seed,
                                          const ImuNoiseFigures* simulated = nullptr,
                                          Eigen::Vector3d* levelled_gyro_bias_error = nullptr) {
  const core::LocalGravity gravity(*config.planet, config.latitude_rad, config.origin_elevation_m);
  const Eigen::Matrix3d R_NB = core::RotationFromYawPitchRoll(config.start_heading_rad, 0.01, -0.02);
  const Eigen::Matrix3d R_NU = R_NB * config.mounting.X_BU.linear();
  const Eigen::Vector3d p_U = config.start_p_OB_N + R_NB * config.mounting.X_BU.translation();
  const Motion still{[&](double) { return R_NU; }, [&](double) { return p_U; }};
  const ImuIncrement ideal = IdealIncrement(still, gravity, 0.0, config.imu_period_s, 1);
  NoisyImu imu(simulated ? *simulated : config.imu, seed);
  core::RandomStream baro_noise(seed + 7);
  std::vector<NavigationSolution> out;
  OnboardStack stack(config, [&](const NavigationSolution& s) { out.push_back(s); });
  const int samples = static_cast<int>(seconds * 200);
  for (int k = 1; k <= samples; ++k) {
    const ImuIncrement raw = imu.Corrupt(ideal);
    const comm::Message imu_message =
        comm::ImuSample{core::FromSeconds(0.005 * k), raw.dtheta_rad / 0.005, raw.dv_mps / 0.005};
    stack.Consume({comm::kImuSource, std::nullopt, imu_message});
    if (levelled_gyro_bias_error && stack.filter() && out.size() == 1) *levelled_gyro_bias_error = stack.filter()->gyro_bias() - imu.b_g;
    if (k % 20 == 0) {
      const double h = config.origin_elevation_m - config.start_p_OB_N.z() + 0.3 * baro_noise.Normal();
      const comm::Message baro = comm::BaroSample{core::FromSeconds(0.005 * k), core::Atmosphere(*config.planet, h).pressure_pa};
      stack.Consume({comm::kBarometerSource, std::nullopt, baro});
    }
  }
  return out;
}

/// A UGV's straight drive along its heading on level ground: still until 12 s,
/// up to 0.5 m/s in 2 s, on until 40 s, down in 2 s, then still to 50 s.
double DriveDistance(double t) {
  auto ramp = [](double s) { return s <= 0 ? 0.0 : s >= 2 ? s - 1.0 : s * s * s / 4 - s * s * s * s / 16; };  // ∫ of a smooth 0→1 in 2 s
  return 0.5 * (ramp(t - 12.0) - ramp(t - 40.0));
}

StackConfig UgvConfig(bool wheels) {
  StackConfig c = StillUavConfig();
  c.ground_vehicle = true;
  c.baro_sigma_m = 0.0;
  c.start_p_OB_N = Eigen::Vector3d(1.0, 2.0, 0.0);
  if (wheels) c.wheels = comm::WheelOdometryGeometry{};
  return c;
}

/// Feeds the drive to a stack: IMU samples at 200 Hz from a NoisyImu of the
/// config's figures, and the four wheels' counts at 50 Hz (rolling without
/// slip). Returns every solution.
std::vector<NavigationSolution> FeedDrive(const StackConfig& config, std::uint64_t seed) {
  const core::LocalGravity gravity(*config.planet, config.latitude_rad, config.origin_elevation_m);
  const Eigen::Matrix3d R_NB = core::RotZ(config.start_heading_rad);
  const Eigen::Matrix3d R_NU = R_NB * config.mounting.X_BU.linear();
  const Eigen::Vector3d p_U0 = config.start_p_OB_N + R_NB * config.mounting.X_BU.translation();
  const Motion drive{[&](double) { return R_NU; },
                     [&](double t) { return Eigen::Vector3d(p_U0 + R_NB.col(0) * DriveDistance(t)); }};
  NoisyImu imu(config.imu, seed);
  std::vector<NavigationSolution> out;
  OnboardStack stack(config, [&](const NavigationSolution& s) { out.push_back(s); });
  const comm::WheelOdometryGeometry wheels;
  for (int k = 1; k <= 50 * 200; ++k) {
    const double t = 0.005 * k;
    const ImuIncrement raw = imu.Corrupt(IdealIncrement(drive, gravity, t - 0.005, 0.005, 2));
    const comm::Message m = comm::ImuSample{core::FromSeconds(t), raw.dtheta_rad / 0.005, raw.dv_mps / 0.005};
    stack.Consume({comm::kImuSource, std::nullopt, m});
    if (k % 4 != 0) continue;
    const auto count = static_cast<std::int64_t>(std::floor(DriveDistance(t) / wheels.metres_per_count()));
    const comm::Message e = comm::WheelEncoderSample{core::FromSeconds(t), {count, count, count, count}};
    stack.Consume({comm::kWheelEncoderSource, std::nullopt, e});
  }
  return out;
}

}  // namespace

// A UAV standing on its feet, then hovering still for 5 min with nothing but its
// barometer: the vertical stays within a metre, the heading and position are
// the scene's, and the horizontal error, growing as free inertial navigation
// does, stays inside the filter's 3σ.
TEST(OnboardStack, AStillUavAlignsAndHoldsItsHeightWithTheBarometer) {
  const StackConfig config = StillUavConfig();
  for (std::uint64_t seed : {31u, 32u}) {
    const std::vector<NavigationSolution> sol = FeedStill(config, 310.0, seed);
    ASSERT_EQ(sol.size(), 310u * 200u - 199u) << "one solution per IMU sample from the levelled second on";
    EXPECT_FALSE(sol.front().aligned);
    EXPECT_TRUE(sol.back().aligned);
    EXPECT_NEAR(core::YawPitchRollFromRotation(sol.front().X_NB.linear()).x(), config.start_heading_rad, 1e-9);
    EXPECT_LT((sol.front().X_NB.translation() - config.start_p_OB_N).norm(), 1e-9);
    const NavigationSolution& end = sol.back();
    const Eigen::Vector3d e = end.X_NB.translation() - config.start_p_OB_N;
    const double sigma_h = std::sqrt(end.covariance(0, 0) + end.covariance(1, 1));
    std::printf("seed %llu, 5 min: vertical %.3f m (1σ %.3f), horizontal %.2f m (1σ %.2f)\n",
                static_cast<unsigned long long>(seed), e.z(), std::sqrt(end.covariance(2, 2)), e.head<2>().norm(), sigma_h);
    EXPECT_LT(std::abs(e.z()), 1.0) << seed;
    EXPECT_LT(e.head<2>().norm(), 3 * sigma_h) << seed;
    EXPECT_GT(sigma_h, 1.0) << "unaided, the horizontal uncertainty must grow";
  }
}

// The levelling takes the gyro biases as the mean rate less the planet's rotation
// seen at the start attitude, heading included. With a quiet IMU (its noise a
// thousandth of the datasheet's) all that is left is the planet's rotation seen
// through the tilt the accelerometer bias leaves, b/g·ω_IE ≈ 3e-6 rad/s, whatever
// the heading; at a wrong heading it would be 2·ω_IE·sin(Δψ/2), 8.6e-5 rad/s at 75°.
TEST(OnboardStack, TheLevelledGyroBiasesSeeThePlanetTurnAtTheScenesHeading) {
  for (const double heading_deg : {0.0, 120.0, -75.0}) {
    StackConfig config = StillUavConfig();
    config.start_heading_rad = heading_deg * kDeg;
    ImuNoiseFigures quiet = config.imu;
    quiet.gyro_noise_density *= 1e-3;
    quiet.accel_noise_density *= 1e-3;
    Eigen::Vector3d error = Eigen::Vector3d::Constant(1.0);
    FeedStill(config, 1.5, 41, &quiet, &error);
    EXPECT_LT(error.cwiseAbs().maxCoeff(), 1e-5) << heading_deg << "°: " << error.transpose();
  }
}

// The wheel encoders give the forward speed, and their stillness the stops:
// a 14 m drive with ADIS16488 errors ends within 1 % of it and inside the
// filter's 3σ, and
// standing after it, zero-velocity updates hold the velocity to mm/s. Without
// encoders the same drive has no forward aid and no stop updates.
TEST(OnboardStack, WheelOdometryHoldsTheDriveAndItsStopsBecomeZeroVelocityUpdates) {
  const double driven = DriveDistance(50.0);
  for (std::uint64_t seed : {41u, 42u, 43u}) {
    const std::vector<NavigationSolution> with = FeedDrive(UgvConfig(true), seed);
    const std::vector<NavigationSolution> without = FeedDrive(UgvConfig(false), seed);
    ASSERT_FALSE(with.empty());
    const StackConfig c = UgvConfig(true);
    const Eigen::Vector3d truth = c.start_p_OB_N + core::RotZ(c.start_heading_rad).col(0) * driven;
    const double error = (with.back().X_NB.translation() - truth).head<2>().norm();
    const double error_without = (without.back().X_NB.translation() - truth).head<2>().norm();
    const double sigma_p = std::sqrt(with.back().covariance.block<2, 2>(0, 0).trace());
    const double sigma_v = std::sqrt(with.back().covariance.block<3, 3>(3, 3).trace());
    const double sigma_v_without = std::sqrt(without.back().covariance.block<3, 3>(3, 3).trace());
    std::printf("seed %llu: %.1f m driven; with encoders %.3f m off (1σ %.3f m), velocity 1σ %.4f m/s standing; "
                "without %.3f m, %.4f m/s\n", static_cast<unsigned long long>(seed), driven, error, sigma_p, sigma_v,
                error_without, sigma_v_without);
    EXPECT_LT(error, 0.01 * driven) << seed;
    EXPECT_LT(error, 3 * sigma_p) << seed;
    EXPECT_LT(sigma_v, 0.003) << seed;
    EXPECT_GT(sigma_v_without, 10 * sigma_v) << seed;
    EXPECT_LT(with.back().v_NB_N.norm(), 0.005) << seed;
  }
}

TEST(OnboardStack, RefusesAConfigurationItCannotRunNamingTheField) {
  StackConfig c = StillUavConfig();
  c.uncertainty.heading_rad = -1.0;
  EXPECT_THROW(OnboardStack(c, nullptr), core::InputError);
  c = StillUavConfig();
  c.alignment_s = 0.5;
  try {
    OnboardStack stack(c, nullptr);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("alignment_s"), std::string::npos) << e.what();
  }
  c = StillUavConfig();
  c.uncertainty.position_m.x() = std::nan("");
  EXPECT_THROW(OnboardStack(c, nullptr), core::InputError);
  c = StillUavConfig();  // not a ground vehicle
  c.wheels = comm::WheelOdometryGeometry{};
  EXPECT_THROW(OnboardStack(c, nullptr), core::InputError);
  c = UgvConfig(true);
  c.wheels->counts_per_revolution = 0;
  EXPECT_THROW(OnboardStack(c, nullptr), core::InputError);
}

}  // namespace marssim::estimation
