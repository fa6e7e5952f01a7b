#include <gtest/gtest.h>

#include "geometry/polygon.h"

namespace laflector::geometry {
namespace {

using V = Eigen::Vector2d;

TEST(Polygon, ConvexAndConcaveInsideOutside) {
  const std::vector<V> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(insidePolygon(square, {1, 1}));
  EXPECT_TRUE(insidePolygon(square, {1.99, 0.01}));
  EXPECT_FALSE(insidePolygon(square, {2.01, 1}));
  EXPECT_FALSE(insidePolygon(square, {-1, 1}));
  // An L (3 x 3 with the top-right 2 x 2 cut away), clockwise: the notch is outside.
  const std::vector<V> ell = {{0, 0}, {0, 3}, {1, 3}, {1, 1}, {3, 1}, {3, 0}};
  EXPECT_TRUE(insidePolygon(ell, {0.5, 2.5}));
  EXPECT_TRUE(insidePolygon(ell, {2.5, 0.5}));
  EXPECT_FALSE(insidePolygon(ell, {2, 2}));
  EXPECT_FALSE(insidePolygon(ell, {4, 0.5}));
}

TEST(Polygon, EvenOddRuleAndDegenerateInputs) {
  // A bow tie: the two triangles are inside, the point beyond the crossing is not.
  const std::vector<V> bow = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  EXPECT_TRUE(insidePolygon(bow, {0.3, 1}));
  EXPECT_TRUE(insidePolygon(bow, {1.7, 1}));
  EXPECT_FALSE(insidePolygon(bow, {1, 0.2}));
  EXPECT_FALSE(insidePolygon({}, {0, 0}));
  EXPECT_FALSE(insidePolygon({{0, 0}}, {0, 0}));
  EXPECT_FALSE(insidePolygon({{0, -1}, {0, 1}}, {-1, 0}));
}

}  // namespace
}  // namespace laflector::geometry
