// The warning guard itself: OctoMap's "out of bounds" warning fails a test
// (registered in CMake with WILL_FAIL), unless the test declares it expected.
#include "warning_guard.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

namespace marssim::testing {
namespace {

// A ray beyond the ±3.3 km that 16-bit keys reach at 0.1 m: OctoMap warns on stderr.
void InsertRayOutOfBounds() {
  octomap::OcTree tree(0.1);
  tree.insertRay(octomap::point3d(0, 0, 0), octomap::point3d(5000, 0, 0));
}

TEST(WarningGuard, UnexpectedOctomapWarningFailsTheTest) { InsertRayOutOfBounds(); }

TEST(WarningGuard, ExpectedWarningPasses) {
  ExpectWarning("out of bounds");
  InsertRayOutOfBounds();
}

}  // namespace
}  // namespace marssim::testing
