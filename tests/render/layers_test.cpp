#include "marssim/render/layers.hpp"

#include <gtest/gtest.h>

#include "marssim/core/error.hpp"

namespace marssim::render {
namespace {

TEST(LayerSet, ParsesAListAndWritesItBack) {
  const LayerSet s = LayerSet::Parse("clouds,terrain,hud");
  EXPECT_TRUE(s.has(Layer::kTerrain));
  EXPECT_TRUE(s.has(Layer::kClouds));
  EXPECT_TRUE(s.has(Layer::kHud));
  EXPECT_FALSE(s.has(Layer::kOctomap));
  EXPECT_EQ(s.ToString(), "terrain,clouds,hud");
  EXPECT_EQ(LayerSet::All().ToString(), "terrain,meshes,vehicles,beams,clouds,octomap,trajectories,hud");
}

TEST(LayerSet, TogglesOneLayer) {
  LayerSet s = LayerSet::All();
  s.toggle(Layer::kBeams);
  EXPECT_FALSE(s.has(Layer::kBeams));
  s.toggle(Layer::kBeams);
  EXPECT_TRUE(s.has(Layer::kBeams));
}

TEST(LayerSet, RefusesAnUnknownLayerNamingItAndTheKnownOnes) {
  try {
    LayerSet::Parse("terrain,cloud");
    FAIL() << "accepted 'cloud'";
  } catch (const core::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown layer 'cloud'"), std::string::npos) << m;
    EXPECT_NE(m.find("trajectories"), std::string::npos) << m;
  }
  EXPECT_THROW(LayerSet::Parse(""), core::InputError);
  EXPECT_THROW(LayerSet::Parse("terrain,"), core::InputError);
}

}  // namespace
}  // namespace marssim::render
