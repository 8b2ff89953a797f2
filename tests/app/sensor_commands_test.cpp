// `marssim imu static`, `imu allan` and `baro` through the command line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::RunMarssim;
using marssim::testing::TempDir;

nlohmann::json LastLineJson(const std::string& out) {
  const auto end = out.find_last_not_of('\n');
  const auto start = out.rfind('\n', end);
  return nlohmann::json::parse(out.substr(start == std::string::npos ? 0 : start + 1, end - start));
}

}  // namespace

TEST(ImuCommands, StaticRecordingFeedsTheAllanFit) {
  TempDir dir;
  auto r = RunMarssim({"imu", "static", "--model", "adis16488", "--seconds", "600", "--rate", "200", "--out",
                       dir / "imu.csv", "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "imu.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t_s,gx,gy,gz,ax,ay,az");
  r = RunMarssim({"imu", "allan", dir / "imu.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = LastLineJson(r.out);
  EXPECT_NEAR(j["gyro"]["arw_deg_per_sqrt_h"].get<double>(), 0.26, 0.04);
  EXPECT_NEAR(j["accel"]["vrw_m_per_s_per_sqrt_h"].get<double>(), 0.029, 0.0045);
  EXPECT_GT(j["samples"].get<int>(), 100000);
}

TEST(ImuCommands, IdealStaticImuReadsExactlyThePlanet) {
  TempDir dir;
  const auto r = RunMarssim({"imu", "static", "--seconds", "1", "--rate", "100", "--planet", "earth", "--lat-deg", "45",
                             "--errors", "off", "--out", dir / "imu.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "imu.csv");
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  double t, g[3], a[3];
  ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, g, g + 1, g + 2, a, a + 1, a + 2), 7);
  EXPECT_NEAR(g[0], 7.2921e-5 * std::cos(M_PI / 4), 1e-15);
  EXPECT_NEAR(g[1], 0.0, 1e-15);
  EXPECT_NEAR(g[2], -7.2921e-5 * std::sin(M_PI / 4), 1e-15);
  // Gravity at 45°, to J2 with the planet's rotation: the WGS 84 normal gravity
  // (9.806199 m/s², Somigliana), within what the J2 truncation leaves.
  EXPECT_NEAR(a[2], -9.806199, 1e-3);
  EXPECT_NEAR(a[0], 0.0, 1e-3);
  EXPECT_NEAR(a[1], 0.0, 1e-15);
}

TEST(BaroCommand, MarsDatumAndInversion) {
  auto r = RunMarssim({"baro", "--planet", "mars", "--altitude-m", "0", "--errors", "off"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = LastLineJson(r.out);
  EXPECT_DOUBLE_EQ(j["pressure_pa"].get<double>(), 699.0);
  EXPECT_NEAR(j["altitude_m"].get<double>(), 0.0, 1e-9);
  r = RunMarssim({"baro", "--planet", "earth", "--altitude-m", "1500", "--seed", "4"});
  j = LastLineJson(r.out);
  EXPECT_NEAR(j["altitude_m"].get<double>(), 1500.0, 5.0);
}

TEST(SensorCommands, BadInputIsOneLine) {
  TempDir dir;
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"imu", "static", "--model", "mpu6050", "--seconds", "1", "--rate", "100", "--out", dir / "x.csv"},
           {"imu", "static", "--seconds", "-1", "--rate", "100", "--out", dir / "x.csv"},
           {"imu", "static", "--seconds", "1", "--rate", "5000", "--out", dir / "x.csv"},
           {"imu", "allan", dir / "missing.csv"},
           {"baro", "--planet", "venus", "--altitude-m", "0"},
           {"baro", "--planet", "mars", "--altitude-m", "-9000"}}) {
    const auto r = RunMarssim(args);
    EXPECT_NE(r.exit_code, 0) << args[1];
    EXPECT_FALSE(r.signalled);
    EXPECT_LE(marssim::testing::LineCount(r.err), 2) << r.err;  // CLI11 adds a "Run with --help" line
  }
}

}  // namespace marssim::app
