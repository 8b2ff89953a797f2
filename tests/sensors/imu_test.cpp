#include "marssim/sensors/imu.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/error.hpp"
#include "marssim/core/planet.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/sensors/allan_deviation.hpp"

namespace marssim::sensors {
namespace {

constexpr double kDegPerHour = core::kPi / 180.0 / 3600.0;

ImuKinematics Static(const core::Planet& planet, double lat) {
  ImuKinematics k;
  k.w_IB_B = planet.rotation_rate_radps * Eigen::Vector3d(std::cos(lat), 0, -std::sin(lat));
  k.f_U_B = Eigen::Vector3d(0, 0, -planet.surface_gravity_mps2);
  return k;
}

/// Per-axis gyro and accel samples of a static recording.
struct Recording {
  std::vector<std::vector<double>> gyro{3}, accel{3};
  double dt = 0;
};

Recording Record(const ImuConfig& c, const ImuKinematics& k, double seconds, std::uint64_t seed) {
  Imu imu(c, core::RandomStream::Derive(seed, "test", c.model.name));
  Recording r;
  r.dt = core::ToSeconds(imu.output_period());
  const auto n = static_cast<std::int64_t>(seconds / r.dt);
  for (std::int64_t i = 1; i <= n; ++i) {
    const ImuReading s = imu.Sample(i * imu.output_period(), [&](core::Time) { return k; });
    for (int a = 0; a < 3; ++a) {
      r.gyro[a].push_back(s.gyro_radps[a]);
      r.accel[a].push_back(s.accel_mps2[a]);
    }
  }
  return r;
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

/// The model without its once-per-run errors (turn-on bias, scale factor,
/// misalignment): what "within the noise" can be asked of.
ImuConfig StochasticOnly(const std::string& model) {
  ImuConfig c;
  c.model = ImuPreset(model);
  for (TriadErrors* e : {&c.model.gyro, &c.model.accel}) {
    e->turn_on_bias_sigma = e->scale_factor_sigma = e->misalignment_sigma = 0.0;
  }
  c.output_rate_hz = 100.0;
  return c;
}

}  // namespace

class ImuPresets : public ::testing::TestWithParam<std::pair<std::string, std::pair<double, double>>> {};

TEST_P(ImuPresets, TwoHourAllanFitMatchesTheDatasheetWithin15Percent) {
  const auto& [model, datasheet] = GetParam();
  ImuConfig c;
  c.model = ImuPreset(model);
  c.output_rate_hz = 100.0;
  const Recording r = Record(c, Static(core::Mars(), 0.3), 7200.0, 1);
  std::vector<std::vector<AllanPoint>> axes;
  for (int a = 0; a < 3; ++a) axes.push_back(OverlappingAllanVariance(r.gyro[a], r.dt));
  const AllanFit fit = FitAllan(PoolAxes(axes), 7200.0);
  const double arw = fit.white_density * 180.0 / core::kPi * 60.0;  // °/√h
  const double bias = fit.bias_instability / kDegPerHour;           // °/h
  std::printf("%s: ARW %.3f °/√h (datasheet %.2f), bias instability %.2f °/h (datasheet %.1f) at τ = %.0f s\n",
              model.c_str(), arw, datasheet.first, bias, datasheet.second, fit.tau_at_minimum_s);
  EXPECT_NEAR(arw, datasheet.first, 0.15 * datasheet.first);
  EXPECT_NEAR(bias, datasheet.second, 0.15 * datasheet.second);
}

INSTANTIATE_TEST_SUITE_P(Datasheets, ImuPresets,
                         ::testing::Values(std::make_pair("adis16488", std::make_pair(0.26, 5.1)),
                                           std::make_pair("adis16375", std::make_pair(0.6, 12.0))));

TEST(Imu, ModelAllanMinimumIsTheBiasInstability) {
  for (const char* m : {"adis16488", "adis16375"}) {
    for (const TriadErrors* e : {&ImuPreset(m).gyro, &ImuPreset(m).accel}) {
      const double sigma = CalibratedMarkovSigma(*e);
      double best = INFINITY;
      for (double lt = -1; lt <= 3; lt += 0.005) best = std::min(best, ModelAllanVariance(*e, sigma, std::pow(10, lt)));
      EXPECT_NEAR(std::sqrt(best), e->bias_instability, 0.002 * e->bias_instability) << m;
    }
  }
}

class ImuStatic : public ::testing::TestWithParam<const core::Planet*> {};

TEST_P(ImuStatic, ReadsThePlanetsRotationAndGravityWithinTheNoise) {
  const core::Planet& planet = *GetParam();
  const double lat = core::DegToRad(planet.name == "mars" ? 18.4 : 52.3);
  const ImuConfig c = StochasticOnly("adis16488");
  const double seconds = 1800.0;
  const Recording r = Record(c, Static(planet, lat), seconds, 7);
  const Eigen::Vector3d w = Static(planet, lat).w_IB_B;
  // The mean of a record of length T scatters by about the Allan deviation at T.
  const double tol_w = 4.0 * std::sqrt(ModelAllanVariance(c.model.gyro, CalibratedMarkovSigma(c.model.gyro), seconds));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(Mean(r.gyro[a]), w[a], tol_w) << "gyro axis " << a;
  const Eigen::Vector3d f(Mean(r.accel[0]), Mean(r.accel[1]), Mean(r.accel[2]));
  const double tol_f = 4.0 * std::sqrt(ModelAllanVariance(c.model.accel, CalibratedMarkovSigma(c.model.accel), seconds));
  EXPECT_NEAR(f.norm(), planet.surface_gravity_mps2, tol_f);
  std::printf("%s: mean rate (%.3e, %.3e, %.3e) rad/s vs (%.3e, %.3e, %.3e); |f| = %.5f m/s²\n", planet.name.c_str(),
              Mean(r.gyro[0]), Mean(r.gyro[1]), Mean(r.gyro[2]), w[0], w[1], w[2], f.norm());
}

INSTANTIATE_TEST_SUITE_P(Planets, ImuStatic, ::testing::Values(&core::Mars(), &core::Earth()),
                         [](const auto& test_param) { return std::string(test_param.param->name); });

TEST(Imu, ErrorsOffIsTheIdealSensor) {
  ImuConfig c;
  c.model = ImuPreset("adis16488");
  c.errors = false;
  const Recording r = Record(c, Static(core::Mars(), 0.5), 1.0, 1);
  const ImuKinematics k = Static(core::Mars(), 0.5);
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(r.gyro[a].front(), k.w_IB_B[a]);
    EXPECT_DOUBLE_EQ(r.accel[a].back(), k.f_U_B[a]);
  }
}

// The case's axes, not its position, change what it reports (the position is
// the truth's: see VehicleKinematics).
TEST(Imu, ReportsInTheCasesAxes) {
  ImuConfig c;
  c.model = ImuPreset("adis16488");
  c.errors = false;
  c.X_BU.translation() = Eigen::Vector3d(0.5, 0, 0);
  c.X_BU.linear() = core::RotZ(1.5707963267948966);  // U's x along B's y
  Imu imu(c, core::RandomStream(1));
  ImuKinematics k;
  k.w_IB_B = Eigen::Vector3d(0, 2.0, 0);
  k.f_U_B = Eigen::Vector3d(1.0, 0, -3.0);
  const ImuReading s = imu.Sample(imu.output_period(), [&](core::Time) { return k; });
  EXPECT_NEAR(s.gyro_radps.x(), 2.0, 1e-12);
  EXPECT_NEAR(s.accel_mps2.y(), -1.0, 1e-12);
  EXPECT_NEAR(s.accel_mps2.z(), -3.0, 1e-12);
}

TEST(Imu, DecimationAveragesTheTruthAtTheInternalRate) {
  ImuConfig c;
  c.model = ImuPreset("adis16488");
  c.errors = false;
  c.output_rate_hz = 100.0;
  Imu imu(c, core::RandomStream(1));
  EXPECT_EQ(imu.decimation(), 25);
  EXPECT_NEAR(imu.output_rate_hz(), 98.4, 1e-9);
  // A rate ramp: the output is the mean over the window's 25 internal samples.
  const ImuReading s = imu.Sample(imu.output_period(), [](core::Time t) {
    ImuKinematics k;
    k.w_IB_B.x() = core::ToSeconds(t);
    return k;
  });
  EXPECT_NEAR(s.gyro_radps.x(), core::ToSeconds(imu.output_period()) - 12.0 / 2460.0, 1e-9);
}

TEST(Imu, SaturatesAtItsRangeAndIsDeterministic) {
  ImuConfig c;
  c.model = ImuPreset("adis16488");
  ImuKinematics k;
  k.w_IB_B = Eigen::Vector3d(core::DegToRad(1000), 0, 0);
  k.f_U_B = Eigen::Vector3d(0, 0, -200.0);
  const Recording a = Record(c, k, 0.1, 5), b = Record(c, k, 0.1, 5);
  EXPECT_NEAR(a.gyro[0][0], core::DegToRad(450), 1e-6);
  EXPECT_NEAR(a.accel[2][0], -18.0 * 9.80665, 1e-3);
  EXPECT_EQ(a.gyro[1], b.gyro[1]);
  EXPECT_THROW(ImuPreset("mpu6050"), core::InputError);
}

// Each sample says whether a triad was held at its range, so runs can report it.
TEST(Imu, FlagsTheSamplesHeldAtItsRange) {
  ImuConfig c;
  c.model = ImuPreset("adis16488");
  Imu imu(c, core::RandomStream(3));
  ImuKinematics fast, calm;
  fast.w_IB_B = Eigen::Vector3d(0, 0, core::DegToRad(600));
  calm.f_U_B = Eigen::Vector3d(0, 0, -3.71);
  const ImuReading spinning = imu.Sample(imu.output_period(), [&](core::Time) { return fast; });
  EXPECT_TRUE(spinning.gyro_saturated);
  EXPECT_FALSE(spinning.accel_saturated);
  const ImuReading resting = imu.Sample(2 * imu.output_period(), [&](core::Time) { return calm; });
  EXPECT_FALSE(resting.gyro_saturated);
  EXPECT_FALSE(resting.accel_saturated);
}

}  // namespace marssim::sensors
