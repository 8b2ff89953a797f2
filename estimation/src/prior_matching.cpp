#include "marssim/estimation/prior_matching.hpp"

#include <algorithm>
#include <cmath>

namespace marssim::estimation {

RegistrationConfig PriorMatchingConfig::DefaultRegistration() {
  RegistrationConfig r;
  r.max_residual_m = 3.0;
  r.kernel_m = 0.3;
  r.range_sigma_m = 0.05;
  r.lever_m = 20.0;
  r.min_normal_rms = 0.02;
  r.plane_bias_m = 0.005;
  r.min_partners = 30;
  return r;
}

void PriorMatchingConfig::Validate() const {
  registration.Validate();
  core::RequireInside("prior_matching", "window_s", window_s, kWindow);
  core::RequireInside("prior_matching", "min_points_per_cell", min_points_per_cell, kPoints);
  core::RequireInside("prior_matching", "min_cells", min_cells, kCells);
  core::RequireInside("prior_matching", "search_sigmas", search_sigmas, kSigmas);
  core::RequireInside("prior_matching", "max_search_m", max_search_m, kSearch);
  core::RequireInside("prior_matching", "horizontal_sigma_m", horizontal_sigma_m, kHorizontal);
  core::RequireInside("prior_matching", "datum_sigma_m", datum_sigma_m, kDatum);
  core::RequireInside("prior_matching", "gate_probability", gate_probability, kGate);
}

PriorMatcher::PriorMatcher(const PriorMatchingConfig& config, std::shared_ptr<const ElevationPrior> prior)
    : config_(config),
      prior_(std::move(prior)),
      surface_(*prior_),
      cells_(prior_->north0_m, prior_->east0_m, prior_->spacing_m) {
  config_.Validate();
}

std::optional<PriorFix> PriorMatcher::AddScan(const PlacedScan& scan, const std::function<double()>& position_sigma_m) {
  if (!scan.placed) return std::nullopt;
  if (window_start_ && scan.stamp - *window_start_ >= core::FromSeconds(config_.window_s)) {
    PriorFix fix = Match(position_sigma_m());
    cells_.clear();
    middles_.clear();
    window_start_.reset();
    return fix;
  }
  if (!window_start_) window_start_ = scan.stamp;
  middles_.emplace_back(scan.mid_stamp, scan.X_NB_mid);
  // The local elevation model: the points' mean in each cell about a prior post.
  cells_.Add(scan.placed->points_A, core::ToSeconds(scan.mid_stamp - *window_start_));
  return std::nullopt;
}

Eigen::Vector3d PriorMatcher::CoarseSearch(const std::vector<Eigen::Vector3d>& heights, double radius_m) const {
  const double s = prior_->spacing_m;
  const int steps = static_cast<int>(std::floor(radius_m / s));
  Eigen::Vector3d best = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double best_cost = std::numeric_limits<double>::infinity();
  // The heights' spread about their mean offset from the prior (the prior's
  // datum and the vehicle's height error are one unknown shift), over the
  // candidates that keep at least half of them on the prior.
  for (int a = -steps; a <= steps; ++a) {
    for (int b = -steps; b <= steps; ++b) {
      double sum = 0.0, sum2 = 0.0;
      int n = 0;
      for (const Eigen::Vector3d& q : heights) {
        const std::optional<double> h = surface_.HeightAt(q.x() + a * s, q.y() + b * s);
        if (!h) continue;
        const double r = -q.z() - *h;
        sum += r;
        sum2 += r * r;
        ++n;
      }
      if (2 * n < static_cast<int>(heights.size())) continue;
      const double mean = sum / n, cost = sum2 / n - mean * mean;
      if (cost < best_cost) {
        best_cost = cost;
        best = Eigen::Vector3d(a * s, b * s, mean);
      }
    }
  }
  return best;
}

PriorFix PriorMatcher::Match(double position_sigma_m) const {
  PriorFix fix;
  const auto& [stamp, X_NB] = middles_[middles_.size() / 2];
  fix.stamp = stamp;
  fix.X_NB_placed = X_NB;
  fix.basis.resize(6, 0);
  std::vector<Eigen::Vector3d> heights;
  std::vector<double> ages_s;  // when each was seen, from the fix's stamp
  const double stamp_s = core::ToSeconds(stamp - *window_start_);
  double mean_variance = 0.0;  // of the cells' mean heights: their points' spread over their count
  for (const auto& [index, c] : cells_.Sorted(config_.min_points_per_cell)) {
    heights.push_back(c->mean());
    ages_s.push_back(c->mean_time_s() - stamp_s);
    mean_variance += c->variance_z() / c->count;
  }
  fix.cells = static_cast<int>(heights.size());
  if (fix.cells < config_.min_cells) {
    fix.status = "too few heights (" + std::to_string(fix.cells) + ")";
    return fix;
  }
  const double s = prior_->spacing_m;
  const double radius = std::clamp(config_.search_sigmas * position_sigma_m, s, std::max(s, config_.max_search_m));
  const Eigen::Vector3d shift = CoarseSearch(heights, radius);  // whole posts north and east, and a height
  if (!std::isfinite(shift.z())) {
    fix.status = "no prior under the window";
    return fix;
  }
  fix.coarse_m = shift.head<2>();
  const ElevationPrior local = LocalModel(heights, shift, std::sqrt(mean_variance / heights.size()));
  // The prior's posts are registered onto the local model, not the local
  // heights onto the prior's triangles: the prior's noise, interpolated
  // between posts, is smallest at the triangles' centroids, which would pull
  // heights sitting on the posts a third of a post aside.
  std::vector<Eigen::Vector3d> posts;
  const PriorSurface local_surface(local);
  for (int j = 0; j < local.rows; ++j) {
    for (int i = 0; i < local.columns; ++i) {
      const double n = local.north0_m + j * s, e = local.east0_m + i * s;
      const std::optional<double> h = surface_.HeightAt(n, e);
      if (local.at(i, j) == local.at(i, j) && h) posts.emplace_back(n, e, -*h);
    }
  }
  RegistrationConfig registration = config_.registration;
  registration.range_sigma_m = std::hypot(registration.range_sigma_m, prior_->vertical_sigma_m);
  // The local heights' own noise tilts the model's triangles at random: a
  // triangle's two slopes are differences of three heights, two sharing one.
  registration.target_tilt_covariance << 2.0, 1.0, 1.0, 2.0;
  registration.target_tilt_covariance *= local.vertical_sigma_m * local.vertical_sigma_m / (s * s);
  fix.center = X_NB.translation() + shift;
  fix.registration = RegisterSweep(local_surface, posts, fix.center, registration);
  fix.status = fix.registration.Status();
  if (fix.registration.constrained() == 0) return fix;
  // The posts moved onto the local model by C: the local model onto the prior
  // by C⁻¹, whose δ about the centre is −δ to first order (the same basis and covariance).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = shift;
  fix.X_NB_measured = fix.registration.correction.inverse() * T * X_NB;
  // Every direction the terrain constrains is fused: the local model is the
  // window's points placed on the filter's poses, so its offset and tilt
  // against the prior are the pose's errors, the tilt among them (which an
  // accelerometer bias otherwise hides until the vehicle turns: b/g).
  fix.basis = fix.registration.basis;
  fix.covariance = fix.registration.covariance;
  fix.velocity_sensitivity =
      VelocitySensitivity(heights, ages_s, shift, local, local_surface, posts, fix.center, registration, fix.registration);
  // The product's own georeferencing, which no match removes: σ_h² on north
  // and east, σ_d² on down, along the fused combinations.
  Eigen::Matrix<double, 6, 6> product = Eigen::Matrix<double, 6, 6>::Zero();
  product.diagonal().head<3>() << std::pow(config_.horizontal_sigma_m, 2), std::pow(config_.horizontal_sigma_m, 2),
      std::pow(config_.datum_sigma_m, 2);
  fix.covariance += fix.basis.transpose() * product * fix.basis;
  return fix;
}

Eigen::Matrix<double, 6, 3> PriorMatcher::VelocitySensitivity(
    const std::vector<Eigen::Vector3d>& heights, const std::vector<double>& ages_s, const Eigen::Vector3d& shift,
    const ElevationPrior& local, const PriorSurface& surface, const std::vector<Eigen::Vector3d>& posts,
    const Eigen::Vector3d& center,
    const RegistrationConfig& registration, const Registration& registered) const {
  Eigen::Matrix<double, 6, 3> sensitivity = Eigen::Matrix<double, 6, 3>::Zero();
  double oldest_s = 0.0;
  for (double a : ages_s) oldest_s = std::max(oldest_s, std::abs(a));
  if (oldest_s <= 0.0) return sensitivity;
  // The probe drifts the model by kProbeM at the window's ends: well above the
  // registration's convergence (1e-4 m), well inside its linear range.
  constexpr double kProbeM = 0.05;
  const double probe_mps = kProbeM / oldest_s;
  // The response is one Gauss–Newton step from the registered posts, the
  // linearisation the fix's covariance comes from: a full registration of a
  // weakly constrained model may settle elsewhere and give no derivative.
  std::vector<Eigen::Vector3d> registered_posts;
  registered_posts.reserve(posts.size());
  for (const Eigen::Vector3d& p : posts) registered_posts.push_back(registered.correction * p);
  RegistrationConfig one_step = registration;
  one_step.max_iterations = 1;
  const Registration::Vector6 rest = RegisterSweep(surface, registered_posts, center, one_step).delta;
  const double s = prior_->spacing_m;
  // The local model's upward slope along north (axis 0) or east (1) at q: a
  // surface moved by d along it is lower there by slope·d, deeper in z (down).
  auto slope = [&](const Eigen::Vector3d& q, int axis) {
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
    step[axis] = s;
    const Eigen::Vector2d at = (q + shift).head<2>();
    const std::optional<double> ahead = surface.HeightAt(at.x() + step.x(), at.y() + step.y());
    const std::optional<double> behind = surface.HeightAt(at.x() - step.x(), at.y() - step.y());
    if (ahead && behind) return (*ahead - *behind) / (2.0 * s);
    if (!ahead && !behind) return 0.0;
    const std::optional<double> here = surface.HeightAt(at.x(), at.y());
    if (!here) return 0.0;
    return ahead ? (*ahead - *here) / s : (*here - *behind) / s;
  };
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<Eigen::Vector3d> drifted = heights;
    for (std::size_t i = 0; i < heights.size(); ++i) {
      const double d = probe_mps * ages_s[i];  // the drift of what was seen then, along the axis
      drifted[i].z() += axis == 2 ? d : slope(heights[i], axis) * d;
    }
    const ElevationPrior moved = LocalModel(drifted, shift, local.vertical_sigma_m);
    const Registration r = RegisterSweep(PriorSurface(moved), registered_posts, center, one_step);
    sensitivity.col(axis) = (r.delta - rest) / probe_mps;
  }
  return sensitivity;
}

ElevationPrior PriorMatcher::LocalModel(const std::vector<Eigen::Vector3d>& heights, const Eigen::Vector3d& shift,
                                        double height_sigma_m) const {
  const ElevationPrior& p = *prior_;
  const double s = p.spacing_m;
  auto post = [&](const Eigen::Vector3d& q) {
    return Eigen::Vector2i(static_cast<int>(std::lround((q.y() + shift.y() - p.east0_m) / s)),
                           static_cast<int>(std::lround((q.x() + shift.x() - p.north0_m) / s)));
  };
  Eigen::Vector2i lo = Eigen::Vector2i::Constant(std::numeric_limits<int>::max()), hi = -lo;
  for (const Eigen::Vector3d& q : heights) {
    lo = lo.cwiseMin(post(q));
    hi = hi.cwiseMax(post(q));
  }
  ElevationPrior local;
  local.spacing_m = s;
  local.vertical_sigma_m = height_sigma_m;
  local.east0_m = p.east0_m + lo.x() * s;
  local.north0_m = p.north0_m + lo.y() * s;
  local.columns = std::max(2, hi.x() - lo.x() + 1);
  local.rows = std::max(2, hi.y() - lo.y() + 1);
  local.height_m.assign(static_cast<std::size_t>(local.columns) * local.rows, std::numeric_limits<float>::quiet_NaN());
  // Each cell's mean height, shifted, at its post: the cell's points are spread about it.
  for (const Eigen::Vector3d& q : heights) {
    const Eigen::Vector2i k = post(q) - lo;
    local.height_m[static_cast<std::size_t>(k.y()) * local.columns + k.x()] = static_cast<float>(-(q.z() + shift.z()));
  }
  return local;
}

}  // namespace marssim::estimation
