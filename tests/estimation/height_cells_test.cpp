#include "marssim/estimation/height_cells.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace marssim::estimation {

TEST(HeightCells, APointBelongsToItsNearestPost) {
  HeightCells cells(0.3, -0.1, 0.5);  // posts at north 0.3 + 0.5 j, east −0.1 + 0.5 i
  // z_N is down: heights 1 and 3 m above O in the cell of post (i, j) = (1, −2).
  cells.Add({{-0.7 + 0.24, 0.4 - 0.24, -1.0}, {-0.7 - 0.24, 0.4 + 0.24, -3.0}});
  cells.Add({{-0.7 + 0.26, 0.4, -9.0}});  // past the half-post: the next row
  const auto sorted = cells.Sorted(2);
  ASSERT_EQ(sorted.size(), 1u);
  EXPECT_EQ(sorted[0].first, CellIndex(1, -2));
  EXPECT_EQ(sorted[0].second->count, 2);
  EXPECT_NEAR(-sorted[0].second->mean().z(), 2.0, 1e-12);
  EXPECT_NEAR(sorted[0].second->variance_z(), 1.0, 1e-12);
  EXPECT_EQ(cells.Sorted(1).size(), 2u);
}

TEST(HeightCells, SortedGoesRowByRowWhateverTheInsertionOrder) {
  HeightCells a(0.0, 0.0, 1.0), b(0.0, 0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int j = -3; j <= 3; ++j) {
    for (int i = -3; i <= 3; ++i) points.emplace_back(j, i, 0.1 * i - j);
  }
  a.Add(points);
  for (auto it = points.rbegin(); it != points.rend(); ++it) b.Add({*it});
  const auto sa = a.Sorted(1), sb = b.Sorted(1);
  ASSERT_EQ(sa.size(), 49u);
  ASSERT_EQ(sb.size(), 49u);
  for (std::size_t k = 0; k < sa.size(); ++k) {
    EXPECT_EQ(sa[k].first, sb[k].first);
    if (k > 0) {
      EXPECT_LE(sa[k - 1].first.y(), sa[k].first.y());
    }
  }
}

TEST(HeightCells, RastersCoverTheKeptCellsWithTheirMeanCountAndSpread) {
  HeightCells cells(0.0, 0.0, 0.25);
  // Posts (i, j) = (2, 1) with 3 points and (4, 3) with 4; (0, 0) with 1 is dropped.
  cells.Add({{0.25, 0.5, -1.0}, {0.25, 0.5, -1.2}, {0.25, 0.5, -1.4}});
  cells.Add({{0.75, 1.0, -2.0}, {0.75, 1.0, -2.0}, {0.75, 1.0, -2.0}, {0.75, 1.0, -2.0}});
  cells.Add({{0.0, 0.0, 5.0}});
  const HeightCells::Rasters r = cells.Raster(3);
  EXPECT_DOUBLE_EQ(r.height.north0_m, 0.25);
  EXPECT_DOUBLE_EQ(r.height.east0_m, 0.5);
  EXPECT_DOUBLE_EQ(r.height.spacing_m, 0.25);
  ASSERT_EQ(r.height.columns, 3);
  ASSERT_EQ(r.height.rows, 3);
  EXPECT_NEAR(r.height.at(0, 0), 1.2, 1e-6);
  EXPECT_NEAR(r.sigma_m[0], std::sqrt(0.08 / 3.0), 1e-6);
  EXPECT_EQ(r.count[0], 3.0f);
  const std::size_t far = 2 * 3 + 2;
  EXPECT_NEAR(r.height.height_m[far], 2.0, 1e-6);
  EXPECT_EQ(r.count[far], 4.0f);
  EXPECT_NEAR(r.sigma_m[far], 0.0, 1e-6);
  EXPECT_TRUE(std::isnan(r.height.at(1, 1)));
  EXPECT_EQ(r.count[4], 0.0f);
  EXPECT_TRUE(std::isnan(r.sigma_m[4]));
  EXPECT_EQ(cells.Raster(5).height.columns, 0);
}

}  // namespace marssim::estimation
