#include <placewise/eval/plots.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include <placewise/render/png.h>
#include <placewise/scene/error.h>

namespace placewise::eval {
namespace {

const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kBar(200, 140, 40);  // BGR
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar Bgr(const Eigen::Vector3i& rgb) { return cv::Scalar(rgb.z(), rgb.y(), rgb.x()); }

void Text(cv::Mat& image, const std::string& text, cv::Point at, double scale, bool centred = false,
          const cv::Scalar& color = kInk) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  if (centred) at.x -= size.width / 2;
  cv::putText(image, text, at, kFont, scale, color, 1, cv::LINE_AA);
}

void Write(const std::string& path, const cv::Mat& image) {
  const cv::Mat packed = image.isContinuous() ? image : image.clone();
  render::WritePngFile(path, packed.cols, packed.rows, render::PngFormat::kBgr8, packed.data);
}

}  // namespace

void WriteBarCharts(const std::string& path, const std::string& title,
                    const std::vector<BarPanel>& panels) {
  constexpr int kBarWidth = 56, kGap = 22, kPlotHeight = 260, kTop = 95, kBottom = 110;
  std::vector<int> widths;
  int width = 40;
  for (const BarPanel& p : panels) {
    widths.push_back(std::max<int>(220, 60 + static_cast<int>(p.bars.size()) * (kBarWidth + kGap)));
    width += widths.back() + 30;
  }
  cv::Mat image(kTop + kPlotHeight + kBottom, width, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(image, title, {width / 2, 30}, 0.75, true);
  int left = 40;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const int x0 = left + 40, y0 = kTop + kPlotHeight;
    Text(image, panels[p].title, {left + widths[p] / 2, kTop - 32}, 0.5, true);
    for (int pct = 0; pct <= 100; pct += 25) {
      const int y = y0 - kPlotHeight * pct / 100;
      cv::line(image, {x0, y}, {left + widths[p], y}, kGrid, 1);
      Text(image, std::to_string(pct), {x0 - 34, y + 4}, 0.4);
    }
    cv::line(image, {x0, y0}, {left + widths[p], y0}, kInk, 1);
    for (std::size_t b = 0; b < panels[p].bars.size(); ++b) {
      const Bar& bar = panels[p].bars[b];
      const double v = std::clamp(bar.value, 0.0, 1.0);
      const int bx = x0 + kGap + static_cast<int>(b) * (kBarWidth + kGap);
      const int top = y0 - static_cast<int>(std::lround(kPlotHeight * v));
      cv::rectangle(image, {bx, top}, {bx + kBarWidth, y0}, kBar, cv::FILLED);
      char value[16];
      std::snprintf(value, sizeof value, "%.0f%%", 100.0 * bar.value);
      Text(image, value, {bx + kBarWidth / 2, top - 6}, 0.42, true);
      // Labels turned by writing them on a strip and rotating it.
      int baseline = 0;
      const cv::Size size = cv::getTextSize(bar.label, kFont, 0.42, 1, &baseline);
      cv::Mat strip(size.height + baseline + 4, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
      cv::putText(strip, bar.label, {2, size.height + 1}, kFont, 0.42, kInk, 1, cv::LINE_AA);
      cv::Mat turned;
      cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
      const int h = std::min(turned.rows, kBottom - 10);
      const int w = std::min(turned.cols, kBarWidth);
      const int tx = bx + kBarWidth / 2 - w / 2;
      turned(cv::Rect(0, turned.rows - h, w, h)).copyTo(image(cv::Rect(tx, y0 + 6, w, h)));
    }
    left += widths[p] + 30;
  }
  Write(path, image);
}

void WriteScatter(const std::string& path, const std::string& title,
                  const std::vector<ScatterSeries>& series, double half_extent) {
  constexpr int kSide = 520, kMargin = 50, kLegend = 28;
  const int rows = kSide + 2 * kMargin + kLegend * static_cast<int>(series.size());
  cv::Mat image(rows, kSide + 2 * kMargin, CV_8UC3, cv::Scalar(255, 255, 255));
  const double ppm = kSide / (2.0 * half_extent);
  const cv::Point centre(kMargin + kSide / 2, kMargin + kSide / 2);
  // Robot's view from above: +x up the image, +y to the left.
  const auto pixel = [&](const Eigen::Vector2d& p) {
    return cv::Point(centre.x - static_cast<int>(std::lround(p.y() * ppm)),
                     centre.y - static_cast<int>(std::lround(p.x() * ppm)));
  };
  for (double g = -std::floor(half_extent / 0.05) * 0.05; g <= half_extent + 1e-9; g += 0.05) {
    cv::line(image, pixel({g, -half_extent}), pixel({g, half_extent}), kGrid, 1);
    cv::line(image, pixel({-half_extent, g}), pixel({half_extent, g}), kGrid, 1);
  }
  cv::rectangle(image, {kMargin, kMargin}, {kMargin + kSide, kMargin + kSide}, kInk, 1);
  cv::drawMarker(image, centre, kInk, cv::MARKER_CROSS, 18, 2);
  Text(image, title, {image.cols / 2, 30}, 0.65, true);
  Text(image, "behind (+x)", {centre.x, kMargin - 6}, 0.4, true);
  Text(image, "in front (-x), robot side", {centre.x, kMargin + kSide + 18}, 0.4, true);
  Text(image, "left (+y)", {4, centre.y - 6}, 0.4);
  Text(image, "right", {kMargin + kSide + 4, centre.y - 6}, 0.4);
  Text(image, "grid 5 cm", {kMargin + kSide - 70, kMargin + kSide + 34}, 0.38);
  for (std::size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar color = Bgr(series[s].rgb);
    for (const Eigen::Vector2d& p : series[s].points) {
      if (!p.allFinite()) continue;
      cv::circle(image, pixel(p), 4, color, cv::FILLED, cv::LINE_AA);
    }
    const int y = kMargin + kSide + 40 + kLegend * static_cast<int>(s);
    cv::circle(image, {kMargin + 8, y - 4}, 5, color, cv::FILLED, cv::LINE_AA);
    Text(image, series[s].label + " (" + std::to_string(series[s].points.size()) + ")",
         {kMargin + 22, y}, 0.45);
  }
  Write(path, image);
}

}  // namespace placewise::eval
