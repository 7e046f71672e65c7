// The test every execution::Executor passes: on a 0.9 x 0.6 m table with an apple and a plate
// within reach, a pick puts the apple in the hand and takes it off the table; a place puts it
// down where it was asked (within `tolerance`), yaw included, and empties the hand; and the
// moves that cannot be are refused with a reason, leaving the scene as it was.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <placewise/execution/executor.h>
#include <placewise/scene/scene.h>
#include <placewise/scene/scene_io.h>

namespace placewise::execution::testing {

inline scene::Scene ContractScene() {
  return scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "013_apple", "position": [0.0, 0.15, 0.0]},
                  {"id": "029_plate", "position": [0.1, -0.12, 0.0]}]})");
}

inline void ExpectExecutorContract(Executor& executor, double tolerance) {
  SCOPED_TRACE(executor.name());
  EXPECT_FALSE(executor.name().empty());
  scene::Scene scene = ContractScene();

  // Nothing in the hand: nothing to place.
  const Outcome empty = executor.Place(scene, {0.0, 0.0, 0.0}, 0.0);
  EXPECT_FALSE(empty.ok());
  EXPECT_FALSE(empty.reason.empty());
  // What is not on the table cannot be picked.
  const Outcome missing = executor.Pick(scene, "025_mug");
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.reason.find("025_mug"), std::string::npos) << missing.reason;
  EXPECT_EQ(scene.objects.size(), 2u);

  const Outcome picked = executor.Pick(scene, "013_apple");
  ASSERT_TRUE(picked.ok()) << picked.reason;
  ASSERT_TRUE(scene.held.has_value());
  EXPECT_EQ(scene.held->id, "013_apple");
  EXPECT_EQ(scene.Find("013_apple"), nullptr);
  // One hand: a second pick is refused and the apple stays held.
  const Outcome second = executor.Pick(scene, "029_plate");
  EXPECT_FALSE(second.ok());
  EXPECT_EQ(scene.held->id, "013_apple");
  ASSERT_NE(scene.Find("029_plate"), nullptr);

  const Eigen::Vector3d target(-0.1, 0.05, 0.0);
  EXPECT_TRUE(executor.CanPlace(scene, target, 0.4));
  const Outcome placed = executor.Place(scene, target, 0.4);
  ASSERT_TRUE(placed.ok()) << placed.reason;
  EXPECT_FALSE(scene.held.has_value());
  const scene::Object* apple = scene.Find("013_apple");
  ASSERT_NE(apple, nullptr);
  EXPECT_LT((apple->position - target).norm(), tolerance) << apple->position.transpose();
  EXPECT_LT(std::abs(std::remainder(apple->yaw - 0.4, 2.0 * M_PI)), 1e-6);
}

}  // namespace placewise::execution::testing
