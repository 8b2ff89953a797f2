#pragma once
#include <array>
#include <bitset>
#include <string>

namespace marssim::render {

/// What a frame can show; each is a switchable branch of the scene graph.
enum class Layer { kTerrain, kMeshes, kVehicles, kBeams, kClouds, kOctomap, kTrajectories, kHud };
constexpr std::size_t kLayerCount = 8;
constexpr std::array<const char*, kLayerCount> kLayerNames{"terrain", "meshes",       "vehicles", "beams",
                                                           "clouds",  "octomap",      "trajectories", "hud"};

class LayerSet {
 public:
  static LayerSet All();
  static LayerSet None() { return LayerSet(); }
  /// "terrain,clouds,hud"; an InputError naming an unknown layer and the known ones.
  static LayerSet Parse(const std::string& list);

  bool has(Layer l) const { return bits_.test(static_cast<std::size_t>(l)); }
  LayerSet& set(Layer l, bool on) {
    bits_.set(static_cast<std::size_t>(l), on);
    return *this;
  }
  LayerSet& toggle(Layer l) { return set(l, !has(l)); }
  std::string ToString() const;  // the Parse syntax

 private:
  std::bitset<kLayerCount> bits_;
};

const char* LayerName(Layer l);

}  // namespace marssim::render
