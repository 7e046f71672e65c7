// The facade from a user's project: load, place, plan, check, each a status and a message.
#include <cstdio>

#include <placewise/placewise.h>

int main(int argc, char** argv) {
  const char* scene_path = argc > 1 ? argv[1] : nullptr;
  placewise::SceneResult loaded =
      scene_path ? placewise::LoadScene(scene_path)
                 : placewise::SceneFromJson(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
                  {"id": "011_banana", "position": [-0.25, 0.2, 0.0]}], "held": null})");
  if (!loaded.ok()) {
    std::printf("%s: %s\n", placewise::StatusName(loaded.status), loaded.message.c_str());
    return 1;
  }
  const placewise::PlaceResult mug =
      placewise::Place(loaded.scene, "025_mug", "to the left of the plate");
  std::printf("place: %s (%.3f, %.3f)\n", placewise::StatusName(mug.status), mug.position.x(),
              mug.position.y());
  const placewise::PlanResult plan = placewise::Plan(loaded.scene, "put the banana on the plate");
  std::printf("plan: %s: %s\n", placewise::StatusName(plan.status), plan.message.c_str());
  const placewise::HoldsResult on =
      placewise::Holds(plan.outcome.scene, "011_banana", "on the plate");
  std::printf("banana on the plate: %s\n", on.holds ? "yes" : "no");
  return mug.ok() && plan.ok() && on.holds ? 0 : 1;
}
