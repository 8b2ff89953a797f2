#include "marssim/app/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "marssim/core/random.hpp"

namespace marssim::app {

TEST(Evaluation, SurfaceDistanceIsSignedDistanceAlongTheNormal) {
  const terrain::HeightGrid g(21, 21, terrain::GridGeoref{0, 0, 1, 1, ""}, 0.0);
  const core::MapFrame frame(Eigen::Vector3d(10, 10, 0));
  const terrain::RayScene scene(g, frame, {});
  // N is NED: a point 3 cm above the ground has z = -0.03; the ground normal is ±z.
  const std::vector<Eigen::Vector3d> points = {{1, 1, -0.03}, {2, -1, 0.05}, {0, 0, 0}};
  const std::vector<Eigen::Vector3f> normals(3, Eigen::Vector3f(0, 0, -1));
  const std::vector<float> d = SurfaceDistances(scene, points, normals);
  EXPECT_NEAR(d[0], 0.03, 1e-5);
  EXPECT_NEAR(d[1], -0.05, 1e-5);
  EXPECT_NEAR(d[2], 0.0, 1e-5);
  const ErrorStats s = Summarise(d);
  EXPECT_EQ(s.count, 3u);
  EXPECT_NEAR(s.rms_m, std::sqrt((0.03 * 0.03 + 0.05 * 0.05) / 3), 1e-6);
}

TEST(Evaluation, CloudAgreementMeasuresNoiseAndOffsets) {
  core::RandomStream r(2);
  auto plane = [&](double offset, double sigma) {
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < 20000; ++i) p.emplace_back(r.Uniform(0, 4), r.Uniform(0, 4), offset + sigma * r.Normal());
    return p;
  };
  const auto a = plane(0.0, 0.0), b = plane(0.0, 0.0), c = plane(0.05, 0.0);
  const auto noisy1 = plane(0.0, 0.01), noisy2 = plane(0.0, 0.01);
  EXPECT_LT(CloudAgreement(a, b, 0.1, 6).rms_m, 1e-9);
  EXPECT_NEAR(CloudAgreement(a, c, 0.1, 6).rms_m, 0.05, 1e-6);
  // Two clouds with 1 cm noise each: a point's distance to the other's local
  // plane is its own noise plus the plane fit's, about 1.05 cm.
  EXPECT_NEAR(CloudAgreement(noisy1, noisy2, 0.1, 6).rms_m, 0.0105, 0.0015);
  // Clouds 1 m apart do not overlap.
  const ErrorStats far = CloudAgreement(a, plane(1.0, 0.0), 0.1, 6);
  EXPECT_EQ(far.count, 0u);
}

TEST(Evaluation, StreamingStatsMatchSummariseWithinTheirBinWidth) {
  core::RandomStream r(9);
  std::vector<float> all;
  StreamingErrorStats streaming;
  for (int batch = 0; batch < 50; ++batch) {
    std::vector<float> v;
    for (int k = 0; k < 1000; ++k) v.push_back(static_cast<float>(0.01 * r.Normal() + 0.001));
    v.push_back(std::numeric_limits<float>::quiet_NaN());
    all.insert(all.end(), v.begin(), v.end());
    streaming.Add(v);
  }
  const ErrorStats exact = Summarise(all), s = streaming.Stats();
  EXPECT_EQ(s.count, exact.count);
  EXPECT_NEAR(s.rms_m, exact.rms_m, 1e-12);
  EXPECT_NEAR(s.mean_m, exact.mean_m, 1e-12);
  EXPECT_NEAR(s.p95_m, exact.p95_m, 0.0011 * exact.p95_m);
  EXPECT_EQ(StreamingErrorStats().Stats().count, 0u);
}

TEST(Evaluation, CloudSampleCapsEachCellAndTheTotal) {
  CloudSample sample(0.1, 4, 1000000);
  std::vector<Eigen::Vector3d> same_cell(100, Eigen::Vector3d(0.05, 0.05, 0.05));
  sample.Add(same_cell);
  sample.Add(same_cell);  // a vehicle standing still: the sample does not grow
  EXPECT_EQ(sample.points().size(), 4u);
  EXPECT_EQ(sample.offered(), 200u);
  CloudSample capped(0.01, 1, 1000);
  std::vector<Eigen::Vector3d> line;
  for (int k = 0; k < 5000; ++k) line.emplace_back(0.01 * k + 0.005, 0, 0);
  capped.Add(line);
  EXPECT_EQ(capped.points().size(), 1000u);
  EXPECT_DOUBLE_EQ(capped.max().x(), 0.01 * 999 + 0.005);
}

// The overlap evaluator compares only the parts of two clouds that are near
// each other; the figures are the ones the whole clouds give.
TEST(Evaluation, OverlappingPartsGiveTheWholeCloudsFigures) {
  core::RandomStream r(4);
  std::vector<Eigen::Vector3d> a, b;
  for (int k = 0; k < 20000; ++k) a.emplace_back(r.Uniform(0, 10), r.Uniform(0, 3), 0.003 * r.Normal());
  for (int k = 0; k < 20000; ++k) b.emplace_back(r.Uniform(8, 18), r.Uniform(0, 3), 0.003 * r.Normal());
  CloudSample sa(0.05, 1000, 1000000), sb(0.05, 1000, 1000000), far(0.05, 1000, 1000000);
  sa.Add(a);
  sb.Add(b);
  far.Add({Eigen::Vector3d(100, 100, 0)});
  EXPECT_TRUE(BoundsMeet(sa, sb, 0.1));
  EXPECT_FALSE(BoundsMeet(sa, far, 0.1));
  const auto parts = OverlappingParts(a, b, 0.1);
  EXPECT_LT(parts[0].size(), a.size() / 2);
  const ErrorStats whole = CloudAgreement(a, b, 0.1, 6), part = CloudAgreement(parts[0], parts[1], 0.1, 6);
  EXPECT_GT(whole.count, 1000u);
  EXPECT_EQ(part.count, whole.count);
  EXPECT_DOUBLE_EQ(part.rms_m, whole.rms_m);
}

}  // namespace marssim::app
