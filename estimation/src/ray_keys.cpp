#include "ray_keys.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <limits>

#include "marssim/estimation/occupancy_mapper.hpp"

namespace marssim::estimation {
namespace {

constexpr std::uint64_t kAxisBits = 0x249249249249ull;  // the Morton bits of axis 0

/// One voxel along axis a, in the sign of `step`, applied to a Morton code:
/// the axis's bits are a dilated integer, so the carry (or borrow) is made to
/// run through the other axes' bits by filling them with ones (or zeros).
/// (An axis the beam does not move along is never stepped.)
struct AxisMove {
  std::uint64_t mask = 0, fill = 0, delta = 0;
  AxisMove(int a, int step) : mask(kAxisBits << a) {
    fill = step > 0 ? ~mask : 0;
    delta = step > 0 ? (1ull << a) : ~(1ull << a) + 1;  // +1 or −1 in the axis's lowest bit
  }
  std::uint64_t operator()(std::uint64_t code) const {
    return (code & ~mask) | ((((code & mask) | fill) + delta) & mask);
  }
};

/// Amanatides & Woo's t_max per axis, advanced one voxel at a time along the
/// axis of the least (ties to the later axis), with OctoMap's own arithmetic.
class Walk {
 public:
  Walk(const double t_max[3], const double t_delta[3])
      : t_{t_max[0], t_max[1], t_max[2]}, d_{t_delta[0], t_delta[1], t_delta[2]} {}
  int Advance() {
    const int axis = t_[0] < t_[1] ? (t_[0] < t_[2] ? 0 : 2) : (t_[1] < t_[2] ? 1 : 2);
    t_[axis] += d_[axis];
    return axis;
  }
  bool Beyond(double length) const { return std::min(std::min(t_[0], t_[1]), t_[2]) > length; }

 private:
  double t_[3], d_[3];
};

/// One beam's free voxels (computeRayKeys), Morton-coded, into `ray`.
/// Returns false where OctoMap's would (an end outside the tree).
bool RayVoxels(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end,
               std::vector<std::uint64_t>* ray) {
  ray->clear();
  octomap::OcTreeKey key_origin, key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end)) return false;
  if (key_origin == key_end) return true;
  std::uint64_t code = MortonCode(key_origin[0], key_origin[1], key_origin[2]);
  const std::uint64_t goal = MortonCode(key_end[0], key_end[1], key_end[2]);
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      double border = tree.keyToCoord(key_origin[i]);
      border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  // The walk is OctoMap's, step for step: the axis of the least t_max (ties
  // to the later axis), until the end voxel or past the beam's length (which
  // rounding can cause; OctoMap stops there too). Every voxel but the last is
  // free. Room for one step per key difference on each axis, plus the origin.
  std::size_t size = 1 + std::abs(key_end[0] - key_origin[0]) + std::abs(key_end[1] - key_origin[1]) +
                     std::abs(key_end[2] - key_origin[2]);
  ray->resize(size);
  std::uint64_t* out = ray->data();
  *out++ = code;
  Walk walk(t_max, t_delta);
  const AxisMove move0(0, step[0]), move1(1, step[1]), move2(2, step[2]);
  const double length_d = length;
  for (;;) {
    const int axis = walk.Advance();
    code = axis == 2 ? move2(code) : (axis == 0 ? move0(code) : move1(code));
    if (code == goal) break;
    if (walk.Beyond(length_d)) break;
    if (out == ray->data() + size) {  // rounding carried a key past the end's: room for more
      size *= 2;
      ray->resize(size);
      out = ray->data() + size / 2;
    }
    *out++ = code;
  }
  ray->resize(static_cast<std::size_t>(out - ray->data()));
  return true;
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
