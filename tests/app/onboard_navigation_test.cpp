// A vehicle's stack is built from what its designers know: the datasheets, the
// mounts, the wheels and the start pose its scene gives, the one the fleet
// starts it in; and with an ADIS16488's errors it navigates the drive scene,
// steered by what it believes.
#include "onboard_navigation.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "marssim/app/runner.hpp"
#include "marssim/app/scene_config.hpp"
#include "marssim/core/rotation.hpp"
#include "test_support.hpp"

namespace marssim::app {

TEST(StackConfigFor, TheDatasheetsTheMountsTheWheelsAndTheScenesStartPose) {
  marssim::testing::TempDir dir;
  marssim::testing::WriteFile(dir / "s.yaml", R"(name: t
planet: mars
duration_s: 4
terrain:
  generate: {size_m: [30, 30], resolution_m: 0.2}
vehicles:
  - name: rover
    kind: ugv
    imu: {model: adis16488, rate_hz: 200, position_m: [0.05, 0, -0.05]}
    barometer: {rate_hz: 10}
    wheel_encoders: {counts_per_revolution: 2048}
    navigation: {alignment_s: 2, position_sigma_m: 0.3, heading_sigma_deg: 2}
    mission:
      - {east_north_m: [10, 15], hold_s: 3}
      - {east_north_m: [12, 17]}
)");
  const World w = BuildWorld(LoadScene(dir / "s.yaml"));
  const estimation::StackConfig c = StackConfigFor(w, 0);
  EXPECT_NEAR(c.start_heading_rad, core::DegToRad(45.0), 1e-9);  // facing the first leg, north-east
  EXPECT_DOUBLE_EQ(c.uncertainty.position_m.x(), 0.3);
  EXPECT_DOUBLE_EQ(c.uncertainty.heading_rad, core::DegToRad(2.0));
  EXPECT_DOUBLE_EQ(c.alignment_s, 2.0);
  EXPECT_NEAR(c.imu_period_s, 12.0 / 2460.0, 1e-15);  // 2460 Hz decimated by 12
  EXPECT_DOUBLE_EQ(c.imu.gyro_turn_on_bias, w.vehicles[0].imu->model.gyro.turn_on_bias_sigma);
  EXPECT_EQ(c.mounting.X_BU.translation(), Eigen::Vector3d(0.05, 0, -0.05));
  ASSERT_TRUE(c.wheels.has_value());
  EXPECT_EQ(c.wheels->counts_per_revolution, 2048);
  EXPECT_TRUE(c.ground_vehicle);
  // 0.012 Pa of noise at Mars's ρ·g of about 0.05–0.1 Pa/m: one to a few decimetres.
  EXPECT_GT(c.baro_sigma_m, 0.05);
  EXPECT_LT(c.baro_sigma_m, 0.5);
  // The start pose is the one the fleet starts the rover in (read here as an evaluator would).
  Simulation sim(w, "", false);
  EXPECT_LT((sim.truth(0).X_NB(0).translation() - c.start_p_OB_N).norm(), 0.01);
}

// The drive scene with the ADIS16488's turn-on biases: the levelled tilt is off
// by b/g (2.4° per axis, 1σ, on Mars), and nothing in a straight 19 m drive can
// see it. The filter must carry that, not run away with it: a coupling that kept
// the whole accelerometer bias in the specific force let roll and bias feed each
// other until the estimate turned over (tens of metres and degrees off).
// Guided by its estimate, the rover holds what it believes on the drive's line
// (north 30 m), so its truth ends off that line by its estimate's error; the
// same seed guided by truth holds the truth on the line and drives another path.
TEST(OnboardNavigation, AnAdis16488OnTheDriveSceneCarriesItsTiltAndIsSteeredByIt) {
  SceneConfig scene = LoadScene(marssim::testing::SourceDir() + "/scenes/ugv_navigation_drive.yaml");
  ASSERT_EQ(scene.vehicles[0].navigation->guidance, Guidance::kEstimate);
  double largest_path_difference = 0.0;
  for (const std::uint64_t seed : {201u, 202u, 203u}) {
    scene.seed = seed;
    std::map<Guidance, std::pair<double, double>> north_at_end;  // truth, estimate
    for (const Guidance guidance : {Guidance::kEstimate, Guidance::kTruth}) {
      marssim::testing::TempDir dir;
      scene.vehicles[0].navigation->guidance = guidance;
      const World world = BuildWorld(scene);
      Simulation(world, dir / "run", false).WriteOutputs();
      const auto summary = nlohmann::json::parse(marssim::testing::ReadFile(dir / "run/summary.json"));
      const auto& nav = summary["vehicles"][0]["navigation"];
      EXPECT_LT(nav["final_error_percent_of_distance"].get<double>(), 5.0) << seed;
      EXPECT_LT(nav["attitude_rms_deg"].get<double>(), 8.0) << seed;
      north_at_end[guidance] = {marssim::testing::LastTumLine(dir / "run/trajectories/ugv_truth.tum")[2],
                                marssim::testing::LastTumLine(dir / "run/trajectories/ugv_estimate.tum")[2]};
      if (guidance == Guidance::kEstimate) std::printf("seed %llu: %s\n", static_cast<unsigned long long>(seed), nav.dump().c_str());
      // The evaluator's NEES of every scored epoch, for a sweep's average over seeds.
      const std::string nees = marssim::testing::ReadFile(dir / "run/estimates/ugv_nees.csv");
      EXPECT_EQ(static_cast<std::size_t>(std::count(nees.begin(), nees.end(), '\n')), nav["epochs"].get<std::size_t>() + 1);
    }
    const auto [truth_e, estimate_e] = north_at_end[Guidance::kEstimate];
    const auto [truth_t, estimate_t] = north_at_end[Guidance::kTruth];
    std::printf("  north at the end, guided by the estimate: truth %.4f m, estimate %.4f m; by truth: %.4f m, %.4f m\n",
                truth_e, estimate_e, truth_t, estimate_t);
    EXPECT_NEAR(estimate_e, 30.0, 0.05) << seed;  // the pilot's tracking of what it follows
    EXPECT_NEAR(truth_t, 30.0, 0.05) << seed;
    largest_path_difference = std::max(largest_path_difference, std::abs(truth_e - truth_t));
  }
  // The run is deterministic: had the pilot not read the estimate, both would end at the same place.
  EXPECT_GT(largest_path_difference, 1e-3);
}

}  // namespace marssim::app
