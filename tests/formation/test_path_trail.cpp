// PathTrail: the points at arc lengths k * spacing behind the leader along its driven path.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "fleetform/formation/path_trail.hpp"

using fleetform::Vec2;
using fleetform::formation::PathTrail;

TEST(PathTrail, PointsOnAStraightPathAreAtTheArcLengthsBehind) {
  PathTrail trail(10.0, 0.1);
  for (int k = 0; k <= 100; ++k) trail.add(Vec2(0.1 * k, 0.0));  // (0, 0) .. (10, 0)
  const Vec2 now(10.05, 0.0);                                    // between two samples
  std::vector<Vec2> out(3);
  trail.points_behind(now, 1.0, out);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(out[k].x(), 10.05 - (k + 1), 1e-12);
    EXPECT_NEAR(out[k].y(), 0.0, 1e-12);
  }
}

TEST(PathTrail, AroundACornerTheDistanceIsAlongThePathNotTheChord) {
  // Samples 5 cm apart with a 4.9 cm step: every one is stored, the corner (2, 0) too (with a
  // 5 cm step, round-off drops some and the stored path cuts the corner by up to 3 cm).
  PathTrail trail(5.0, 0.049);
  for (int k = 0; k <= 40; ++k) trail.add(Vec2(0.05 * k, 0.0));  // to (2, 0)
  for (int k = 1; k <= 40; ++k) trail.add(Vec2(2.0, 0.05 * k));  // then up to (2, 2)
  std::vector<Vec2> out(2);
  trail.points_behind(Vec2(2.0, 2.0), 1.5, out);
  EXPECT_NEAR(out[0].x(), 2.0, 1e-9);  // 1.5 m down the vertical leg
  EXPECT_NEAR(out[0].y(), 0.5, 1e-9);
  EXPECT_NEAR(out[1].x(), 1.0, 1e-9);  // 3 m back: 1 m into the horizontal leg
  EXPECT_NEAR(out[1].y(), 0.0, 1e-9);
}

TEST(PathTrail, AShortPathGivesItsOldestPointAndANewOneNothingMoved) {
  PathTrail trail(10.0, 0.1);
  std::vector<Vec2> out(2);
  trail.points_behind(Vec2(3.0, 4.0), 1.0, out);  // nothing stored: the leader itself
  EXPECT_EQ(out[0], Vec2(3.0, 4.0));
  trail.add(Vec2(1.0, 1.0));
  trail.add(Vec2(1.02, 1.0));  // closer than a step: not stored
  EXPECT_EQ(trail.size(), 1u);
  trail.add(Vec2(1.5, 1.0));
  trail.points_behind(Vec2(1.5, 1.0), 1.0, out);
  EXPECT_EQ(out[0], Vec2(1.0, 1.0));
  EXPECT_EQ(out[1], Vec2(1.0, 1.0));
}

TEST(PathTrail, TheRingKeepsTheLengthItWasSizedForAfterWrapping) {
  PathTrail trail(2.0, 0.1);                                     // 22 points
  for (int k = 0; k <= 500; ++k) trail.add(Vec2(0.1 * k, 0.0));  // 50 m, wrapped many times
  std::vector<Vec2> out(2);
  trail.points_behind(Vec2(50.0, 0.0), 1.0, out);
  EXPECT_NEAR(out[0].x(), 49.0, 1e-9);
  EXPECT_NEAR(out[1].x(), 48.0, 1e-9);
  EXPECT_THROW(PathTrail(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(PathTrail(-1.0, 0.1), std::invalid_argument);
}
