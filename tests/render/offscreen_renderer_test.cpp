#include "marssim/render/offscreen_renderer.hpp"

#include <gtest/gtest.h>
#include <osg/Geode>
#include <osg/ShapeDrawable>

#include <cstdlib>

#include "image_support.hpp"
#include "marssim/core/error.hpp"
#include "test_support.hpp"

namespace marssim::render {
namespace {

View Front() {
  View v;
  v.eye_W = Eigen::Vector3d(0, -6, 0);
  v.target_W = Eigen::Vector3d::Zero();
  v.up_W = Eigen::Vector3d::UnitZ();
  return v;
}

TEST(OffscreenRenderer, DrawsWithMesaAndNoDisplay) {
  unsetenv("DISPLAY");
  OffscreenRenderer r(160, 120);
  osg::ref_ptr<osg::Geode> g = new osg::Geode;
  g->addDrawable(new osg::ShapeDrawable(new osg::Sphere(osg::Vec3(), 1.0f)));
  const osg::ref_ptr<osg::Image> image = r.Render(g.get(), Front());
  EXPECT_NE(r.gl_renderer().find("llvmpipe"), std::string::npos) << r.gl_renderer();
  ASSERT_EQ(image->s(), 160);
  ASSERT_EQ(image->t(), 120);
  EXPECT_TRUE(testing::IsBackground(testing::PixelAt(*image, 2, 2)));
  EXPECT_FALSE(testing::IsBackground(testing::PixelAt(*image, 80, 60)));
}

TEST(OffscreenRenderer, TwoRenderersKeepTheirOwnSizes) {
  OffscreenRenderer a(64, 48), b(100, 30);
  osg::ref_ptr<osg::Geode> g = new osg::Geode;
  EXPECT_EQ(a.Render(g.get(), Front())->s(), 64);
  EXPECT_EQ(b.Render(g.get(), Front())->t(), 30);
  EXPECT_EQ(a.Render(g.get(), Front())->t(), 48);
}

TEST(WritePng, WritesAReadablePngOrNamesThePath) {
  OffscreenRenderer r(32, 32);
  osg::ref_ptr<osg::Geode> g = new osg::Geode;
  testing::TempDir dir;
  WritePng(*r.Render(g.get(), Front()), dir / "x.png");
  const osg::ref_ptr<osg::Image> back = testing::LoadPng(dir / "x.png");
  ASSERT_TRUE(back.valid());
  EXPECT_EQ(back->s(), 32);
  try {
    WritePng(*r.Render(g.get(), Front()), dir / "no/such/folder/x.png");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/folder/x.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace marssim::render
