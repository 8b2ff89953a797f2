#include "marssim/app/outputs.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "test_support.hpp"

namespace marssim::app {

// A streamed cloud is the same file as one written at once, its count patched in.
TEST(PlyStream, StreamedCloudEqualsTheOneWrittenAtOnce) {
  marssim::testing::TempDir dir;
  const core::MapFrame frame(Eigen::Vector3d(4.6e6, 1.09e6, -2600.0));
  std::vector<Eigen::Vector3d> a = {{1, 2, 3}, {4, 5, 6}}, b = {{-1, 0.5, 2}};
  WriteCloudPly(dir / "whole.ply", frame, {{&a, {255, 0, 0}}, {&b, {0, 0, 255}}});
  PlyStream s(dir / "streamed.ply", frame);
  s.Append(a, {255, 0, 0});
  s.Append(b, {0, 0, 255});
  EXPECT_EQ(s.count(), 3u);
  s.Close();
  const std::string whole = marssim::testing::ReadFile(dir / "whole.ply");
  EXPECT_EQ(marssim::testing::ReadFile(dir / "streamed.ply"), whole);
  EXPECT_NE(whole.find("element vertex 00000000000000000003\n"), std::string::npos);
  // The first point, in map coordinates.
  const std::size_t body = whole.find("end_header\n") + 11;
  double p[3];
  std::memcpy(p, whole.data() + body, 24);
  const Eigen::Vector3d expected = frame.ToMap(a[0]);
  EXPECT_DOUBLE_EQ(p[0], expected.x());
  EXPECT_DOUBLE_EQ(p[2], expected.z());
}

}  // namespace marssim::app
