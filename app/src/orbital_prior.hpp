#pragma once
// The scene's orbital prior map (scene key `prior`): read with GDAL or derived
// from the truth terrain, checked against the vehicles' area, and handed to
// the on-board stacks as a plain grid in N.
#include <memory>

#include "marssim/app/scene_config.hpp"
#include "marssim/core/frames.hpp"
#include "marssim/estimation/prior_map.hpp"
#include "marssim/terrain/height_grid.hpp"

namespace marssim::app {

/// The product in map coordinates, over the vehicles' waypoints with the
/// lasers' reach around them. InputErrors, one line each: a DEM in another
/// CRS than the terrain's (naming both), one that does not cover a waypoint
/// (naming its extent and the waypoint), one with no valid post there, or with
/// posts that are not square.
terrain::HeightGrid BuildPrior(const SceneConfig& scene, const terrain::HeightGrid& truth);

/// The product as the vehicles hold it: heights above O on posts in N.
estimation::ElevationPrior PriorInNav(const terrain::HeightGrid& prior_M, const core::MapFrame& frame, double vertical_sigma_m);

}  // namespace marssim::app
