#pragma once
// Points sampled on rectangles, with noise along each rectangle's normal: the
// scenes the registration tests build their maps and sweeps from.
#include <Eigen/Geometry>

#include <algorithm>
#include <random>
#include <vector>

namespace marssim::estimation::testing {

/// The rectangle corner + a·u + b·v, a and b in [0, 1].
struct Rectangle {
  Eigen::Vector3d corner, u, v;
};

/// Row by row, as scan lines come, or in a random order (`shuffled`).
inline std::vector<Eigen::Vector3d> SampleRectangles(const std::vector<Rectangle>& rectangles, double spacing_m,
                                                     double noise_m, std::mt19937_64& rng, bool shuffled = false) {
  std::normal_distribution<double> noise(0.0, noise_m);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (const Rectangle& r : rectangles) {
    const Eigen::Vector3d n = r.u.cross(r.v).normalized();
    const int nu = static_cast<int>(r.u.norm() / spacing_m), nv = static_cast<int>(r.v.norm() / spacing_m);
    for (int i = 0; i < nu; ++i) {
      for (int j = 0; j < nv; ++j) {
        const double a = (i + jitter(rng)) / nu, b = (j + jitter(rng)) / nv;
        points.push_back(r.corner + a * r.u + b * r.v + noise(rng) * n);
      }
    }
  }
  if (shuffled) std::shuffle(points.begin(), points.end(), rng);
  return points;
}

/// Ground, a slope, and walls facing three ways around (10, 5, −1): a scene
/// that constrains every direction of a pose there.
inline std::vector<Rectangle> Outcrop() {
  return {{{-10, -15, 0}, {40, 0, 0}, {0, 40, 0}},
          {{0, 15, 0}, {20, 0, 0}, {0, 5, -4}},
          {{25, -10, 0}, {0, 20, 0}, {0, 0, -6}},
          {{-5, -10, 0}, {0, 6, 0}, {2, 0, -5}},
          {{0, -12, 0}, {15, 0, 0}, {0, 0, -4}}};
}

}  // namespace marssim::estimation::testing
