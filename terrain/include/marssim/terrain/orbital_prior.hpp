#pragma once
// Orbital prior maps: the DEM products an orbiter gives a rover before it
// drives (HiRISE DTMs at about 1 m per post, CTX at about 6 m), read from a
// file or derived from the simulator's terrain as such a product would show it.
#include <Eigen/Core>

#include <string>

#include "marssim/core/random.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "marssim/terrain/height_grid.hpp"

namespace marssim::terrain {

/// The rectangle a DEM file's post centres span, from its header.
MapRect PostExtent(const DemHeader& header);
/// The rectangle a grid's post centres span.
MapRect PostExtent(const HeightGrid& grid);

/// Whether two CRSs (WKT) are the same one; an empty WKT (no CRS) is taken to
/// be the other's.
bool SameCrs(const std::string& a_wkt, const std::string& b_wkt);

/// A prior derived from `truth` over `area` (clamped to where the truth
/// reaches): each post is the mean of the truth's posts within its
/// post_m × post_m cell, as an orbital stereo DTM averages its footprint, plus
/// white noise of σ vertical_sigma_m from `noise`. The product is misregistered
/// by `misregistration_m` (east, north): its post at p shows the truth at p − m.
/// Its CRS is the truth's.
HeightGrid DeriveOrbitalPrior(const HeightGrid& truth, const MapRect& area, double post_m, double vertical_sigma_m,
                              const Eigen::Vector2d& misregistration_m, core::RandomStream& noise);

}  // namespace marssim::terrain
