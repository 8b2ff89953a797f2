// Morton-ordered OctoMap updates with the result of plain, non-lazy
// OccupancyOcTreeBase::updateNode (octomap 1.9, OccupancyOcTreeBase.hxx):
//  - the early abort: the node `search(key)` finds is already clamped in the
//    update's direction, so nothing changes;
//  - the descent: a missing child is created, or a pruned leaf is expanded into
//    eight copies of itself, down to depth 16, where the log-odds are updated;
//  - after each update OctoMap prunes every node on the path whose eight
//    children are equal leaves, and sets the others to their children's maximum.
// Here the last step runs once per node, when the sorted walk leaves its
// subtree. Within one scan every voxel is updated once, so a node's subtree
// holds its final values then, and pruning then or after each update leaves
// the same tree (an expanded node is eight copies of the pruned one).
#include <octomap/OcTree.h>

#include <algorithm>
#include <limits>

#include "marssim/estimation/occupancy_mapper.hpp"

namespace marssim::estimation {
namespace {

constexpr int kDepth = 16;

std::uint64_t Spread(std::uint64_t x) {
  x &= 0xffff;
  x = (x | (x << 16)) & 0x0000ff0000ffull;
  x = (x | (x << 8)) & 0x00f00f00f00full;
  x = (x | (x << 4)) & 0x0c30c30c30c3ull;
  x = (x | (x << 2)) & 0x249249249249ull;
  return x;
}

std::uint64_t Compact(std::uint64_t x) {
  x &= 0x249249249249ull;
  x = (x | (x >> 2)) & 0x0c30c30c30c3ull;
  x = (x | (x >> 4)) & 0x00f00f00f00full;
  x = (x | (x >> 8)) & 0x0000ff0000ffull;
  x = (x | (x >> 16)) & 0xffff;
  return x;
}

unsigned ChildIndex(std::uint64_t morton, int depth) { return (morton >> (3 * (kDepth - 1 - depth))) & 7u; }

/// Depth of the deepest node shared by two different keys' paths.
int SharedDepth(std::uint64_t a, std::uint64_t b) {
  const int top_bit = 63 - __builtin_clzll(a ^ b);
  return kDepth - 1 - top_bit / 3;
}

}  // namespace

std::uint64_t MortonCode(std::uint16_t k0, std::uint16_t k1, std::uint16_t k2) {
  return Spread(k0) | (Spread(k1) << 1) | (Spread(k2) << 2);
}

std::array<std::uint16_t, 3> MortonKey(std::uint64_t code) {
  return {static_cast<std::uint16_t>(Compact(code)), static_cast<std::uint16_t>(Compact(code >> 1)),
          static_cast<std::uint16_t>(Compact(code >> 2))};
}

void ApplySortedUpdates(octomap::OcTree& tree, const std::vector<std::uint64_t>& codes) {
  using Node = octomap::OcTreeNode;
  const float hit = tree.getProbHitLog(), miss = tree.getProbMissLog();
  const float clamp_min = tree.getClampingThresMinLog(), clamp_max = tree.getClampingThresMaxLog();
  Node* path[kDepth + 1] = {};
  bool dirty[kDepth + 1] = {};
  int path_depth = -1;  // deepest valid entry of path[] for the previous key
  std::uint64_t previous = 0;

  // Prunes, or sets to their children's maximum, the changed nodes below depth `keep`.
  auto finish_below = [&](int keep) {
    for (int d = std::min(path_depth, kDepth - 1); d > keep; --d) {
      if (!dirty[d]) continue;
      dirty[d] = false;
      // OcTreeBaseImpl::isNodeCollapsible and OcTreeNode::getMaxChildLogOdds in one pass over the children.
      Node* node = path[d];
      bool collapsible = true;
      float first = 0.0f, max = -std::numeric_limits<float>::max();
      for (unsigned i = 0; i < 8; ++i) {
        if (!tree.nodeChildExists(node, i)) {
          collapsible = false;
          continue;
        }
        const Node* child = tree.getNodeChild(node, i);
        const float v = child->getLogOdds();
        if (i == 0) first = v;
        collapsible = collapsible && !tree.nodeHasChildren(child) && v == first;
        max = std::max(max, v);
      }
      if (!(collapsible && tree.pruneNode(node))) node->setLogOdds(max);
    }
  };

  for (const std::uint64_t code : codes) {
    const std::uint64_t morton = code >> 1;
    const float update = (code & 1u) ? hit : miss;
    if (!tree.getRoot()) {
      // OctoMap's own updateNode creates the root; lazily, so its path is ours to finish.
      const auto k = MortonKey(morton);
      tree.updateNode(octomap::OcTreeKey(k[0], k[1], k[2]), update, /*lazy_eval=*/true);
      path[0] = tree.getRoot();
      for (int d = 0; d < kDepth; ++d) path[d + 1] = tree.getNodeChild(path[d], ChildIndex(morton, d));
      std::fill(dirty, dirty + kDepth, true);
      path_depth = kDepth;
      previous = morton;
      continue;
    }
    int d = 0;
    if (path_depth >= 0) {
      const int shared = std::min(SharedDepth(previous, morton), path_depth);
      finish_below(shared);
      d = shared;
    } else {
      path[0] = tree.getRoot();
    }
    previous = morton;
    // search(key): follow the children that exist.
    Node* node = path[d];
    while (d < kDepth && tree.nodeChildExists(node, ChildIndex(morton, d))) {
      node = tree.getNodeChild(node, ChildIndex(morton, d));
      path[++d] = node;
    }
    if (d == kDepth || !tree.nodeHasChildren(node)) {
      const float v = node->getLogOdds();
      if ((update >= 0 && v >= clamp_max) || (update <= 0 && v <= clamp_min)) {
        path_depth = d;  // early abort: nothing changes
        continue;
      }
    }
    // Descend, creating children or expanding a pruned leaf.
    bool just_created = false;
    while (d < kDepth) {
      const unsigned pos = ChildIndex(morton, d);
      if (!tree.nodeChildExists(node, pos)) {
        if (!tree.nodeHasChildren(node) && !just_created) {
          tree.expandNode(node);
          just_created = false;
        } else {
          tree.createNodeChild(node, pos);
          just_created = true;
        }
      } else {
        just_created = false;
      }
      node = tree.getNodeChild(node, pos);
      path[++d] = node;
    }
    tree.updateNodeLogOdds(node, update);
    std::fill(dirty, dirty + kDepth, true);
    path_depth = kDepth;
  }
  finish_below(-1);
}

}  // namespace marssim::estimation
