#include "marssim/render/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/error.hpp"

namespace marssim::render {
namespace {

CameraContext Box() {
  CameraContext c;
  c.focus_min_W = Eigen::Vector3d(-10, -4, 0);
  c.focus_max_W = Eigen::Vector3d(10, 4, 3);
  c.origin_M = Eigen::Vector3d(500000, 4000000, -2600);
  return c;
}

/// Whether a W point projects inside the view's frame.
bool InFrame(const View& v, const Eigen::Vector3d& p, double aspect) {
  const Eigen::Vector3d f = (v.target_W - v.eye_W).normalized();
  const Eigen::Vector3d r = f.cross(v.up_W).normalized(), u = r.cross(f);
  const Eigen::Vector3d d = p - v.eye_W;
  const double depth = d.dot(f);
  const double t = std::tan(0.5 * v.vertical_fov_deg * M_PI / 180.0);
  return depth > v.near_m && depth < v.far_m && std::abs(d.dot(u) / depth) <= t &&
         std::abs(d.dot(r) / depth) <= t * aspect;
}

TEST(CameraSpec, ParsesEveryForm) {
  EXPECT_EQ(CameraSpec::Parse("orbit").mode, CameraSpec::Mode::kOrbit);
  EXPECT_EQ(CameraSpec::Parse("top").mode, CameraSpec::Mode::kTop);
  EXPECT_EQ(CameraSpec::Parse("side").mode, CameraSpec::Mode::kSide);
  const CameraSpec f = CameraSpec::Parse("follow:ugv1");
  EXPECT_EQ(f.mode, CameraSpec::Mode::kFollow);
  EXPECT_EQ(f.vehicle, "ugv1");
  const CameraSpec x = CameraSpec::Parse("500010,4000000.5,-2590:500000,4000000,-2600");
  EXPECT_EQ(x.mode, CameraSpec::Mode::kFixed);
  EXPECT_DOUBLE_EQ(x.eye_M.y(), 4000000.5);
  EXPECT_DOUBLE_EQ(x.target_M.z(), -2600);
}

TEST(CameraSpec, RefusesWhatItCannotRead) {
  for (const char* bad : {"", "orbital", "follow:", "1,2:3,4,5", "1,2,3:4,5,x", "1,2,3:1,2,3", "1,2,3,4:5,6,7"}) {
    EXPECT_THROW(CameraSpec::Parse(bad), core::InputError) << bad;
  }
  try {
    CameraSpec::Parse("sideways");
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected orbit, top, side, follow:VEHICLE or E,N,U:E,N,U"), std::string::npos);
  }
}

TEST(ViewAt, OrbitTopAndSideSeeTheWholeFocusBox) {
  const CameraContext c = Box();
  for (const char* name : {"orbit", "top", "side"}) {
    for (const double t : {0.0, 17.0, 60.0}) {
      const View v = ViewAt(CameraSpec::Parse(name), c, t, 16.0 / 9.0);
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner((k & 1) ? 10 : -10, (k & 2) ? 4 : -4, (k & 4) ? 3 : 0);
        EXPECT_TRUE(InFrame(v, corner, 16.0 / 9.0)) << name << " t " << t << " corner " << k;
      }
    }
  }
}

TEST(ViewAt, TopLooksStraightDownWithNorthUp) {
  const View v = ViewAt(CameraSpec::Parse("top"), Box(), 0.0, 1.5);
  const Eigen::Vector3d look = (v.target_W - v.eye_W).normalized();
  EXPECT_NEAR(look.z(), -1.0, 1e-12);
  EXPECT_EQ(v.up_W, Eigen::Vector3d::UnitY());
}

TEST(ViewAt, OrbitTurnsOnceInItsPeriod) {
  const CameraSpec spec = CameraSpec::Parse("orbit");
  const View a = ViewAt(spec, Box(), 0.0, 1.0), b = ViewAt(spec, Box(), spec.orbit_period_s, 1.0);
  const View h = ViewAt(spec, Box(), 0.5 * spec.orbit_period_s, 1.0);
  EXPECT_NEAR((a.eye_W - b.eye_W).norm(), 0.0, 1e-9);
  EXPECT_NEAR((a.eye_W.head<2>() + h.eye_W.head<2>()).norm(), 0.0, 1e-9);  // opposite sides of the centre (0, 0)
}

TEST(ViewAt, FixedIsInMapCoordinatesAndFollowSitsBehind) {
  CameraContext c = Box();
  const View fixed = ViewAt(CameraSpec::Parse("500010,4000000,-2590:500000,4000000,-2600"), c, 0.0, 1.0);
  EXPECT_TRUE(fixed.eye_W.isApprox(Eigen::Vector3d(10, 0, 10)));
  EXPECT_TRUE(fixed.target_W.isApprox(Eigen::Vector3d::Zero()));
  c.vehicle_W = Eigen::Vector3d(3, 4, 1);
  c.vehicle_yaw_rad = M_PI / 2;  // heading north
  const View follow = ViewAt(CameraSpec::Parse("follow:v"), c, 0.0, 1.0);
  EXPECT_LT(follow.eye_W.y(), 4.0);
  EXPECT_GT(follow.eye_W.z(), 1.0);
  EXPECT_GT(follow.target_W.y(), 4.0);
}

}  // namespace
}  // namespace marssim::render
