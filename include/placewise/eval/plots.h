// The evaluation's figures (PNG): bar charts of rates and top-down scatters of placements.
//
//   WriteBarCharts("summary.png", "success", {{"by category", {{"simple", 1.0}, ...}}});
//   WriteScatter("left_of.png", "left_of", {{"ours", {0, 200, 70}, offsets}, ...}, 0.4);
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace placewise::eval {

struct Bar {
  std::string label;
  double value = 0.0;  // a rate in [0, 1]
};

struct BarPanel {
  std::string title;
  std::vector<Bar> bars;
};

// Panels side by side, bars from 0 to 100 %, each labelled with its value. Throws
// scene::InputError when the file cannot be written.
void WriteBarCharts(const std::string& path, const std::string& title,
                    const std::vector<BarPanel>& panels);

struct ScatterSeries {
  std::string label;
  Eigen::Vector3i rgb{0, 0, 0};
  std::vector<Eigen::Vector2d> points;  // table-frame offsets from the target (x, y), metres
};

// A top-down view centred on the target (a cross at the origin), `half_extent` metres each way,
// robot's view: +x up, +y to the left; a 5 cm grid and a legend.
void WriteScatter(const std::string& path, const std::string& title,
                  const std::vector<ScatterSeries>& series, double half_extent);

}  // namespace placewise::eval
