#include <placewise/perception/settle.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>
#include <placewise/scene/polygon.h>

namespace placewise::perception {
namespace {

using scene::FormatMetres;
using scene::Object;

// A move smaller than this is rounding, not worth a warning.
constexpr double kQuietSnap = 0.001;

// Where an object may come to rest: the table, a support's top, a container's inner bottom.
struct Rest {
  double z = 0.0;
  std::string what = "the table";
};

}  // namespace

std::vector<std::string> Settle(scene::Scene& scene, const SettleOptions& options) {
  std::vector<std::string> warnings;
  std::vector<Object>& objects = scene.objects;
  // Lowest first, so that what an object may rest on has settled before it.
  std::vector<std::size_t> order(objects.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return objects[a].position.z() < objects[b].position.z();
  });
  std::vector<std::size_t> settled;
  for (const std::size_t i : order) {
    Object& object = objects[i];
    const double z = object.position.z();
    const scene::Point2 centre = object.FootprintCentroid();
    std::vector<Rest> rests = {Rest{}};
    for (const std::size_t j : settled) {
      const Object& below = objects[j];
      if (below.is_container() && scene::PointSignedDistance(below.Opening(), centre) <= 0.0)
        rests.push_back({below.InnerBottom(), "the inside of " + below.id});
      if (below.is_support() &&
          scene::PointSignedDistance(below.Footprint(), centre) <= -*below.support_inset)
        rests.push_back({below.top(), "the top of " + below.id});
    }
    const Rest& nearest = *std::min_element(
        rests.begin(), rests.end(),
        [&](const Rest& a, const Rest& b) { return std::abs(a.z - z) < std::abs(b.z - z); });
    const double distance = z - nearest.z;
    if (std::abs(distance) > options.max_snap) {
      throw scene::InputError("objects[" + std::to_string(i) + "].position[2]",
                              object.id + " is " + FormatMetres(std::abs(distance)) +
                                  (distance > 0.0 ? " above " : " below ") + nearest.what +
                                  ", the nearest place it could rest on: more than the " +
                                  FormatMetres(options.max_snap) + " a pose error explains");
    }
    if (std::abs(distance) > kQuietSnap) {
      warnings.push_back(object.id + " was " + FormatMetres(std::abs(distance)) +
                         (distance > 0.0 ? " above " : " below ") + nearest.what +
                         ": snapped onto it");
    }
    object.position.z() = nearest.z;
    settled.push_back(i);
  }

  // What stays imperfect: footprints that overlap, past the table edge.
  const std::size_t n = objects.size();
  std::vector<scene::Polygon2> footprints(n);
  std::vector<scene::Resting> resting(n);
  for (std::size_t i = 0; i < n; ++i) {
    footprints[i] = objects[i].Footprint();
    resting[i] = scene.RestingOn(objects[i]);
    const double margin = scene.table.InsideMargin(footprints[i]);
    if (margin < -scene::kTableEdgeTolerance) {
      warnings.push_back(objects[i].id + " reaches " + FormatMetres(-margin) +
                         " past the edge of the table");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Object& a = objects[i];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Object& b = objects[j];
      if (resting[i].id == b.id || resting[j].id == a.id) continue;
      const bool vertical = a.position.z() < b.top() - scene::kHeightTolerance &&
                            b.position.z() < a.top() - scene::kHeightTolerance;
      if (!vertical) continue;
      const double gap = scene::SignedDistance(footprints[i], footprints[j]);
      if (gap < -scene::kPenetrationTolerance) {
        warnings.push_back(a.id + " overlaps " + b.id + " by " + FormatMetres(-gap) +
                           "; both kept as obstacles");
      }
    }
  }
  return warnings;
}

}  // namespace placewise::perception
