#include "marssim/app/outputs.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "test_support.hpp"

namespace marssim::app {

// A streamed cloud is a complete PLY once closed: its count patched in, then
// 27 bytes per point (three doubles in map coordinates, three colour bytes).
TEST(PlyStream, StreamedCloudIsACompletePly) {
  marssim::testing::TempDir dir;
  const core::MapFrame frame(Eigen::Vector3d(4.6e6, 1.09e6, -2600.0));
  std::vector<Eigen::Vector3d> a = {{1, 2, 3}, {4, 5, 6}}, b = {{-1, 0.5, 2}};
  PlyStream s(dir / "streamed.ply", frame);
  s.Append(a, {255, 0, 0});
  s.Append(b, {0, 0, 255});
  EXPECT_EQ(s.count(), 3u);
  s.Close();
  const std::string whole = marssim::testing::ReadFile(dir / "streamed.ply");
  EXPECT_NE(whole.find("element vertex 00000000000000000003\n"), std::string::npos);
  EXPECT_EQ(whole.size() - (whole.find("end_header\n") + 11), 3u * 27u);
  EXPECT_EQ(static_cast<unsigned char>(whole.back()), 255u);  // b's blue
  // The first point, in map coordinates.
  const std::size_t body = whole.find("end_header\n") + 11;
  double p[3];
  std::memcpy(p, whole.data() + body, 24);
  const Eigen::Vector3d expected = frame.ToMap(a[0]);
  EXPECT_DOUBLE_EQ(p[0], expected.x());
  EXPECT_DOUBLE_EQ(p[2], expected.z());
}

}  // namespace marssim::app
