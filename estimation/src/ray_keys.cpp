#include "ray_keys.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include "marssim/estimation/occupancy_mapper.hpp"

namespace marssim::estimation {
namespace {

/// x's 8 bits spread to every third bit.
constexpr std::array<std::uint32_t, 256> SpreadTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t v = 0; v < 256; ++v) {
    std::uint32_t s = 0;
    for (int b = 0; b < 8; ++b) s |= ((v >> b) & 1u) << (3 * b);
    t[v] = s;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kSpread = SpreadTable();

inline std::uint64_t Spread16(unsigned k) {
  return kSpread[k & 0xff] | (static_cast<std::uint64_t>(kSpread[(k >> 8) & 0xff]) << 24);
}

/// One beam's free voxels (computeRayKeys), Morton-coded, into `ray`.
/// Returns false where OctoMap's would (an end outside the tree).
bool RayVoxels(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end,
               std::vector<std::uint64_t>* ray) {
  ray->clear();
  octomap::OcTreeKey key_origin, key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end)) return false;
  if (key_origin == key_end) return true;
  unsigned key[3] = {key_origin[0], key_origin[1], key_origin[2]};
  const unsigned goal[3] = {key_end[0], key_end[1], key_end[2]};
  // The Morton code kept per axis, so that a step re-spreads one key only.
  std::uint64_t spread[3] = {Spread16(key[0]), Spread16(key[1]) << 1, Spread16(key[2]) << 2};
  ray->push_back(spread[0] | spread[1] | spread[2]);
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      double border = tree.keyToCoord(static_cast<octomap::key_type>(key[i]));
      border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  for (;;) {
    // OctoMap's choice of axis (ties go to the later axis), written without branches.
    const bool first_01 = t_max[0] < t_max[1];
    const double low_01 = first_01 ? t_max[0] : t_max[1];
    const int dim = low_01 < t_max[2] ? (first_01 ? 0 : 1) : 2;
    key[dim] = static_cast<std::uint16_t>(key[dim] + step[dim]);
    t_max[dim] += t_delta[dim];
    if (key[0] == goal[0] && key[1] == goal[1] && key[2] == goal[2]) return true;
    // Past the beam's length without meeting the end voxel: rounding; stop (as OctoMap does).
    if (std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length) return true;
    spread[dim] = Spread16(key[dim]) << dim;
    ray->push_back(spread[0] | spread[1] | spread[2]);
  }
}

/// LSD radix sort with kBits-bit digits, skipping the digits every code shares.
template <int kRadixBits>
void RadixSort(std::vector<std::uint64_t>* codes) {
  constexpr int kRadixBuckets = 1 << kRadixBits;
  thread_local std::vector<std::uint64_t> scratch;
  scratch.resize(codes->size());
  std::uint64_t all_or = 0, all_and = ~0ull;
  for (const std::uint64_t c : *codes) {
    all_or |= c;
    all_and &= c;
  }
  for (int shift = 0; shift < 64; shift += kRadixBits) {
    if ((((all_or ^ all_and) >> shift) & (kRadixBuckets - 1)) == 0) continue;
    std::array<std::size_t, kRadixBuckets + 1> start{};
    for (const std::uint64_t c : *codes) ++start[((c >> shift) & (kRadixBuckets - 1)) + 1];
    for (int b = 0; b < kRadixBuckets; ++b) start[b + 1] += start[b];
    for (const std::uint64_t c : *codes) scratch[start[(c >> shift) & (kRadixBuckets - 1)]++] = c;
    codes->swap(scratch);
  }
}

}  // namespace

void CastRays(const octomap::OcTree& tree, const octomap::point3d& origin, const std::vector<octomap::point3d>& points,
              std::size_t begin, std::size_t end, double max_range, std::vector<std::uint64_t>* out) {
  std::vector<std::uint64_t> ray, previous;
  auto add_ray = [&] {
    for (std::size_t i = 0; i < ray.size(); ++i) {
      if (i < previous.size() && previous[i] == ray[i]) continue;
      out->push_back(ray[i] << 1);
    }
    ray.swap(previous);
  };
  for (std::size_t i = begin; i < end; ++i) {
    const octomap::point3d& p = points[i];
    if ((p - origin).norm() <= max_range) {
      if (RayVoxels(tree, origin, p, &ray)) add_ray();
      octomap::OcTreeKey k;
      if (tree.coordToKeyChecked(p, k)) out->push_back((MortonCode(k[0], k[1], k[2]) << 1) | 1u);
    } else {
      const octomap::point3d direction = (p - origin).normalized();
      const octomap::point3d new_end = origin + direction * static_cast<float>(max_range);
      if (RayVoxels(tree, origin, new_end, &ray)) add_ray();
    }
  }
}

void SortUnique(std::vector<std::uint64_t>* codes) {
  // Small digits for short lists, whose histograms would otherwise cost more than the sort.
  if (codes->size() < 16384) {
    RadixSort<8>(codes);
  } else {
    RadixSort<11>(codes);
  }
  std::size_t n = 0;
  for (const std::uint64_t c : *codes) {
    if (n > 0 && ((*codes)[n - 1] >> 1) == (c >> 1)) {
      (*codes)[n - 1] |= c;
    } else {
      (*codes)[n++] = c;
    }
  }
  codes->resize(n);
}

}  // namespace marssim::estimation
