#include "marssim/estimation/prior_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "marssim/core/error.hpp"

namespace marssim::estimation {

void ElevationPrior::Validate() const {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) throw core::InputError("prior: post spacing must be positive");
  if (columns < 2 || rows < 2) throw core::InputError("prior: needs at least 2 x 2 posts");
  if (height_m.size() != static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows)) {
    throw core::InputError("prior: " + std::to_string(height_m.size()) + " heights for " + std::to_string(columns) + " x " +
                           std::to_string(rows) + " posts");
  }
  if (!(vertical_sigma_m >= 0.0) || !std::isfinite(vertical_sigma_m)) throw core::InputError("prior: vertical_sigma_m must not be negative");
  for (float h : height_m) {
    if (h == h) return;
  }
  throw core::InputError("prior: no valid post");
}

PriorSurface::PriorSurface(const ElevationPrior& prior) : prior_(prior) { prior_.Validate(); }

std::optional<PriorSurface::Triangle> PriorSurface::TriangleAt(double north_m, double east_m) const {
  const double s = prior_.spacing_m;
  const double fi = (east_m - prior_.east0_m) / s, fj = (north_m - prior_.north0_m) / s;
  if (!(fi >= 0.0 && fj >= 0.0 && fi <= prior_.columns - 1 && fj <= prior_.rows - 1)) return std::nullopt;  // also NaN
  // The last posts' line belongs to the cells before it.
  const int i = std::min(static_cast<int>(fi), prior_.columns - 2), j = std::min(static_cast<int>(fj), prior_.rows - 2);
  const double u = fi - i, v = fj - j;
  // The cell's two triangles, split along the diagonal from (i+1, j) to (i, j+1).
  Triangle t;
  if (u + v <= 1.0) {
    const double h00 = prior_.at(i, j), h10 = prior_.at(i + 1, j), h01 = prior_.at(i, j + 1);
    t.dh_deast = (h10 - h00) / s;
    t.dh_dnorth = (h01 - h00) / s;
    t.height = h00 + u * (h10 - h00) + v * (h01 - h00);
  } else {
    const double h11 = prior_.at(i + 1, j + 1), h10 = prior_.at(i + 1, j), h01 = prior_.at(i, j + 1);
    t.dh_deast = (h11 - h01) / s;
    t.dh_dnorth = (h11 - h10) / s;
    t.height = h11 - (1.0 - u) * (h11 - h01) - (1.0 - v) * (h11 - h10);
  }
  if (!(t.height == t.height && t.dh_deast == t.dh_deast && t.dh_dnorth == t.dh_dnorth)) return std::nullopt;  // a hole
  return t;
}

std::optional<double> PriorSurface::HeightAt(double north_m, double east_m) const {
  const std::optional<Triangle> t = TriangleAt(north_m, east_m);
  if (!t) return std::nullopt;
  return t->height;
}

std::optional<SurfacePatch> PriorSurface::PatchNear(const Eigen::Vector3d& q) const {
  const std::optional<Triangle> t = TriangleAt(q.x(), q.y());
  if (!t) return std::nullopt;
  // z_N = −h(x, y): the plane's normal is ∝ (∂h/∂x, ∂h/∂y, 1) in N's axes.
  SurfacePatch p;
  p.point = Eigen::Vector3d(q.x(), q.y(), -t->height);
  p.normal = Eigen::Vector3d(t->dh_dnorth, t->dh_deast, 1.0).normalized();
  // The posts' noise is vertical: along the normal it is σ_v·n_z.
  p.thickness_m = prior_.vertical_sigma_m * p.normal.z();
  return p;
}

}  // namespace marssim::estimation
