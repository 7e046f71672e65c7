// Imported scenes are imperfect: pose noise makes neighbouring footprints overlap by a few
// centimetres, puts an object slightly below or above the table plane, or leaves one partly on
// another. Settle keeps every such object, snaps it onto the table or onto the object beneath,
// and says what it did; the solver then treats the objects as the obstacles they are. Only
// hand-written scene files stay strict (scene::ValidateScene).
//
//   std::vector<std::string> warnings = Settle(scene);   // "013_apple overlaps 017_orange by 2.1
//   cm"
#pragma once

#include <string>
#include <vector>

#include <placewise/scene/scene.h>

namespace placewise::perception {

struct SettleOptions {
  // Farther from the table plane or the top beneath than this (metres), an object is not snapped:
  // Settle throws scene::InputError naming it (a detection floating 20 cm up is not noise).
  double max_snap = 0.05;
};

// Snaps every object of `scene` onto its support and returns one warning per object moved or
// overlapping another, each naming the objects and the distance.
std::vector<std::string> Settle(scene::Scene& scene, const SettleOptions& options = {});

}  // namespace placewise::perception
