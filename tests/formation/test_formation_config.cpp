#include <gtest/gtest.h>

#include <cmath>

#include "fleetform/common/types.hpp"
#include "fleetform/formation/formation_config.hpp"

namespace fleetform::formation {
namespace {

bool has_key(const ConfigErrors& errors, const std::string& key) {
  for (const auto& e : errors) {
    if (e.key == key) return true;
  }
  return false;
}

TEST(FormationConfig, DefaultsAreValid) {
  ConfigErrors errors;
  FormationConfig{}.validate(errors);
  EXPECT_TRUE(errors.empty());
  const FormationConfig c;
  EXPECT_EQ(c.spacing, 2.0);
  EXPECT_EQ(c.sensing_range, 4.0);
  EXPECT_EQ(c.max_speed, 0.6);
  EXPECT_EQ(c.reference_mode, ReferenceMode::direct);
}

TEST(FormationConfig, SpacingBeyondSensingRangeNamesBothValues) {
  FormationConfig c;
  c.spacing = 5.5;
  c.sensing_range = 4.25;
  ConfigErrors errors;
  c.validate(errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "spacing");
  EXPECT_NE(errors[0].message.find("5.5"), std::string::npos) << errors[0].message;
  EXPECT_NE(errors[0].message.find("4.25"), std::string::npos) << errors[0].message;
}

TEST(FormationConfig, EveryImpossibleValueIsReportedWithItsKey) {
  FormationConfig c;
  c.attraction_gain = 0.0;
  c.repulsion_gain = -1.0;
  c.leader_safety_fraction = 1.0;
  c.obstacle_safety_distance = -0.1;
  c.max_speed = 0.0;
  c.sensing_noise = NAN;
  c.body_margin = -1.0;
  c.body_repulsion_gain = -2.0;
  c.orientation = INFINITY;
  ConfigErrors errors;
  c.validate(errors);
  for (const char* key :
       {"attraction_gain", "repulsion_gain", "leader_safety_fraction", "obstacle_safety_distance",
        "max_speed", "sensing_noise", "body_margin", "body_repulsion_gain", "orientation"}) {
    EXPECT_TRUE(has_key(errors, key)) << key;
  }
  EXPECT_EQ(errors.size(), 9u);
}

TEST(FormationConfig, ReferenceModeRoundTrip) {
  ReferenceMode m = ReferenceMode::direct;
  EXPECT_TRUE(parse_reference_mode("virtual_point", m));
  EXPECT_EQ(m, ReferenceMode::virtual_point);
  EXPECT_EQ(fleetform::to_string(m), "virtual_point");
  EXPECT_TRUE(parse_reference_mode(fleetform::to_string(ReferenceMode::direct), m));
  EXPECT_EQ(m, ReferenceMode::direct);
  EXPECT_FALSE(parse_reference_mode("Direct", m));
  EXPECT_EQ(m, ReferenceMode::direct);
}

TEST(FormationConfig, TargetRadiusIsPaperEq13) {
  EXPECT_DOUBLE_EQ(target_radius(2.0, 1), 2.0);  // fleetform convention for one follower
  EXPECT_DOUBLE_EQ(target_radius(2.0, 2), 1.0);
  EXPECT_NEAR(target_radius(2.0, 3), 2.0 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(target_radius(2.0, 4), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(target_radius(2.0, 6), 2.0, 1e-14);
  EXPECT_NEAR(target_radius(2.0, 5), 1.7013016167, 1e-9);  // paper-fig5b: 1.701 (docs/results.md)
  EXPECT_EQ(target_radius(2.0, 0), 0.0);
}

TEST(FormationGeometry, PaperRobotsFitWithFiveFollowers) {
  ConfigErrors errors;
  validate_geometry(FormationConfig{}, 5, 0.55, 0.8, errors);
  EXPECT_TRUE(errors.empty()) << errors[0].message;
}

TEST(FormationGeometry, TooSmallSpacingIsRejected) {
  FormationConfig c;
  c.spacing = 1.15;  // < 2 * 0.55 + 0.1
  ConfigErrors errors;
  validate_geometry(c, 8, 0.55, 0.8, 0.0, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "spacing");
  EXPECT_NE(errors[0].message.find("1.15"), std::string::npos) << errors[0].message;
  EXPECT_NE(errors[0].message.find("1.2"), std::string::npos) << errors[0].message;
  // Exactly at the bound is admissible.
  c.spacing = 1.2;
  errors.clear();
  validate_geometry(c, 8, 0.55, 0.8, 0.0, errors);
  EXPECT_TRUE(errors.empty());
}

TEST(FormationGeometry, LeaderBodyNeedsRoomInsideTheRing) {
  // n = 3, L = 2: rho = 1.1547 < 0.55 + 0.55 + 0.1 -> no room for a robot leader ...
  FormationConfig c;
  ConfigErrors errors;
  validate_geometry(c, 3, 0.55, 0.8, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "spacing");
  EXPECT_NE(errors[0].message.find("1.1547"), std::string::npos) << errors[0].message;
  // ... but fine for a virtual leader, or a smaller margin.
  errors.clear();
  validate_geometry(c, 3, 0.55, 0.8, 0.0, errors);
  EXPECT_TRUE(errors.empty());
  c.body_margin = 0.05;
  validate_geometry(c, 3, 0.55, 0.8, errors);
  EXPECT_TRUE(errors.empty());
}

TEST(FormationGeometry, FollowerCountAndOneFollowerRule) {
  ConfigErrors errors;
  validate_geometry(FormationConfig{}, 0, 0.55, 0.8, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "followers");
  // One follower: no neighbour, rho = L = 2 leaves room for the leader even at L < 2 r + margin.
  FormationConfig c;
  c.spacing = 1.2;
  errors.clear();
  validate_geometry(c, 1, 0.55, 0.8, errors);
  EXPECT_TRUE(errors.empty());
  c.spacing = 1.1;
  validate_geometry(c, 1, 0.55, 0.8, errors);
  EXPECT_EQ(errors.size(), 1u);
}

TEST(FormationGeometry, BadRobotDimensions) {
  ConfigErrors errors;
  validate_geometry(FormationConfig{}, 4, -0.1, 0.8, errors);
  validate_geometry(FormationConfig{}, 4, 0.5, -0.8, errors);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].key, "body_radius");
  EXPECT_EQ(errors[1].key, "lookahead");
}

}  // namespace
}  // namespace fleetform::formation
