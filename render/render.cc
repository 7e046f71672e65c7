#include <placewise/render/render.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string_view>

#include <placewise/render/png.h>
#include <placewise/scene/catalog.h>
#include <placewise/scene/error.h>
#include <placewise/scene/polygon.h>

namespace placewise::render {
namespace {

using scene::Point2;
using scene::Polygon2;

// Fractional bits of the fixed-point vertices handed to OpenCV: sub-pixel accurate outlines.
constexpr int kShift = 4;
constexpr double kFixedScale = 1 << kShift;
constexpr int kMaxImageSide = 16384;

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kLabelScale = 0.42;
constexpr double kTitleScale = 0.62;
constexpr double kCaptionScale = 0.5;
constexpr double kSmallScale = 0.4;
constexpr int kCaptionLineHeight = 20;
constexpr int kCaptionPadding = 10;

const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kTableEdge(110, 110, 110);
const cv::Scalar kGhostEdge(105, 105, 105);
const cv::Scalar kArrow(55, 55, 55);
const cv::Scalar kLabelBackground(252, 252, 252);
const cv::Scalar kLabelBorder(170, 170, 170);
const cv::Scalar kRobot(85, 85, 85);
const cv::Scalar kHalo(255, 255, 255);
const cv::Scalar kKeepoutFill(150, 150, 150);
const cv::Scalar kKeepoutEdge(80, 80, 80);

cv::Scalar Bgr(const Eigen::Vector3i& rgb) { return cv::Scalar(rgb.z(), rgb.y(), rgb.x()); }

cv::Scalar Shade(const cv::Scalar& color, double factor) {
  return cv::Scalar(color[0] * factor, color[1] * factor, color[2] * factor);
}

// The table-frame ↔ image mapping. Image columns run along −y, rows along −x; `Continuous` gives
// coordinates whose integer parts are pixel indices (pixel (i, j) covers [i, i+1) × [j, j+1)).
class Mapping {
 public:
  Mapping(const scene::Table& table, const RenderOptions& options)
      : ppm_(options.pixels_per_metre),
        half_(0.5 * table.size),
        margin_(options.margin_px),
        table_cols_(static_cast<int>(std::lround(table.size.y() * options.pixels_per_metre))),
        table_rows_(static_cast<int>(std::lround(table.size.x() * options.pixels_per_metre))) {}

  cv::Point2d Continuous(const Point2& p) const {
    return {margin_ + (half_.y() - p.y()) * ppm_, margin_ + (half_.x() - p.x()) * ppm_};
  }
  Eigen::Vector2i Pixel(const Point2& p) const {
    const cv::Point2d c = Continuous(p);
    return {static_cast<int>(std::floor(c.x)), static_cast<int>(std::floor(c.y))};
  }
  // OpenCV puts pixel centres at integer coordinates, hence the half-pixel shift.
  static cv::Point Fixed(const cv::Point2d& c) {
    return {static_cast<int>(std::lround((c.x - 0.5) * kFixedScale)),
            static_cast<int>(std::lround((c.y - 0.5) * kFixedScale))};
  }
  cv::Point Fixed(const Point2& p) const { return Fixed(Continuous(p)); }
  // Integer pixel coordinates for text and markers.
  cv::Point At(const Point2& p) const {
    const cv::Point2d c = Continuous(p);
    return {static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(c.y))};
  }

  double ppm() const { return ppm_; }
  int margin() const { return margin_; }
  int table_cols() const { return table_cols_; }
  int table_rows() const { return table_rows_; }
  int width() const { return table_cols_ + 2 * margin_; }
  int table_bottom() const { return margin_ + table_rows_; }

 private:
  double ppm_;
  Eigen::Vector2d half_;
  int margin_;
  int table_cols_;
  int table_rows_;
};

std::vector<cv::Point> FixedPolygon(const Polygon2& polygon, const Mapping& mapping) {
  std::vector<cv::Point> out;
  out.reserve(polygon.size());
  for (const Point2& p : polygon) out.push_back(mapping.Fixed(p));
  return out;
}

void FillPolygon(cv::Mat& image, const Polygon2& polygon, const Mapping& mapping,
                 const cv::Scalar& color) {
  if (polygon.size() < 3) return;
  const std::vector<std::vector<cv::Point>> contours{FixedPolygon(polygon, mapping)};
  cv::fillPoly(image, contours, color, cv::LINE_AA, kShift);
}

void OutlinePolygon(cv::Mat& image, const Polygon2& polygon, const Mapping& mapping,
                    const cv::Scalar& color, int thickness) {
  if (polygon.size() < 2) return;
  const std::vector<std::vector<cv::Point>> contours{FixedPolygon(polygon, mapping)};
  cv::polylines(image, contours, true, color, thickness, cv::LINE_AA, kShift);
}

// A closed dashed outline; the dash pattern continues around corners.
void DashedPolygon(cv::Mat& image, const Polygon2& polygon, const Mapping& mapping,
                   const cv::Scalar& color, int thickness, double dash_px, double gap_px) {
  const std::size_t n = polygon.size();
  if (n < 2) return;
  const double period = dash_px + gap_px;
  double phase = 0.0;  // distance travelled along the outline, modulo the period
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point2d a = mapping.Continuous(polygon[i]);
    const cv::Point2d b = mapping.Continuous(polygon[(i + 1) % n]);
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (length <= 0.0) continue;
    double s = 0.0;
    while (s < length) {
      const bool on = phase < dash_px;
      const double step = std::min(length - s, on ? dash_px - phase : period - phase);
      if (on) {
        const cv::Point2d p = a + (b - a) * (s / length);
        const cv::Point2d q = a + (b - a) * ((s + step) / length);
        cv::line(image, Mapping::Fixed(p), Mapping::Fixed(q), color, thickness, cv::LINE_AA,
                 kShift);
      }
      s += step;
      phase = std::fmod(phase + step, period);
    }
  }
}

// The convex CCW polygon grown outwards by `distance` (its vertices pushed along the corner
// bisectors), so that a highlight ring surrounds the footprint instead of covering its edge.
Polygon2 Grown(const Polygon2& polygon, double distance) {
  const std::size_t n = polygon.size();
  if (n < 3) return polygon;
  Polygon2 out;
  out.reserve(n);
  const auto outward = [](const Point2& a, const Point2& b) {
    const Point2 e = b - a;
    const double length = e.norm();
    return length > 0.0 ? Point2(e.y() / length, -e.x() / length) : Point2::Zero();
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Point2 n1 = outward(polygon[(i + n - 1) % n], polygon[i]);
    const Point2 n2 = outward(polygon[i], polygon[(i + 1) % n]);
    Point2 bisector = n1 + n2;
    if (bisector.norm() < 1e-12) bisector = n1;
    bisector.normalize();
    const double c = std::max(bisector.dot(n1), 0.3);
    out.push_back(polygon[i] + bisector * (distance / c));
  }
  return out;
}

// Paints `color` over the polygon with opacity `alpha`.
void BlendPolygon(cv::Mat& image, const Polygon2& polygon, const Mapping& mapping,
                  const cv::Scalar& color, double alpha) {
  if (polygon.size() < 3) return;
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
  FillPolygon(mask, polygon, mapping, cv::Scalar(255));
  cv::Mat tinted;
  cv::addWeighted(image, 1.0 - alpha, cv::Mat(image.size(), image.type(), color), alpha, 0.0,
                  tinted);
  tinted.copyTo(image, mask);
}

cv::Rect PixelBounds(const Polygon2& polygon, const Mapping& mapping) {
  const scene::Box2 box = scene::BoundingBox(polygon);
  const cv::Point2d a = mapping.Continuous(box.max);  // top-left in the image
  const cv::Point2d b = mapping.Continuous(box.min);
  const int x0 = static_cast<int>(std::floor(a.x));
  const int y0 = static_cast<int>(std::floor(a.y));
  return {x0, y0, static_cast<int>(std::ceil(b.x)) - x0, static_cast<int>(std::ceil(b.y)) - y0};
}

// Hershey fonts are ASCII only: the symbols placewise messages use get ASCII spellings, anything
// else becomes '?'.
std::string AsciiText(std::string_view text) {
  static const std::pair<std::string_view, std::string_view> kSpellings[] = {
      {"\u2192", "->"}, {"\u2190", "<-"},   {"\u2264", "<="}, {"\u2265", ">="}, {"\u2248", "~"},
      {"\u00d7", "x"},  {"\u00b0", " deg"}, {"\u2014", "-"},  {"\u2013", "-"},  {"\u2212", "-"},
      {"\u2018", "'"},  {"\u2019", "'"},    {"\u201c", "\""}, {"\u201d", "\""}, {"\u00b2", "^2"},
      {"\u03c0", "pi"}, {"\u2026", "..."}};
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x80) {
      out.push_back(byte >= 0x20 ? static_cast<char>(byte) : ' ');
      ++i;
      continue;
    }
    bool spelled = false;
    for (const auto& [symbol, spelling] : kSpellings) {
      if (text.substr(i, symbol.size()) == symbol) {
        out += spelling;
        i += symbol.size();
        spelled = true;
        break;
      }
    }
    if (spelled) continue;
    std::size_t length = 1;
    if ((byte & 0xE0) == 0xC0) length = 2;
    if ((byte & 0xF0) == 0xE0) length = 3;
    if ((byte & 0xF8) == 0xF0) length = 4;
    out.push_back('?');
    i += length;
  }
  return out;
}

int TextWidth(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline).width;
}

// Greedy word wrap to `max_width` pixels; a single overlong word is cut by characters.
std::vector<std::string> WrapText(const std::string& text, int max_width, double scale) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    if (i >= text.size()) break;
    std::size_t end = text.find(' ', i);
    if (end == std::string::npos) end = text.size();
    std::string word = text.substr(i, end - i);
    i = end;
    std::string joined = line;
    if (!joined.empty()) joined += ' ';
    joined += word;
    if (TextWidth(joined, scale) <= max_width) {
      line = joined;
      continue;
    }
    if (!line.empty()) lines.push_back(line);
    line.clear();
    while (TextWidth(word, scale) > max_width && word.size() > 1) {
      std::size_t fit = word.size() - 1;
      while (fit > 1 && TextWidth(word.substr(0, fit), scale) > max_width) --fit;
      lines.push_back(word.substr(0, fit));
      word = word.substr(fit);
    }
    line = word;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

void DrawText(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
              const cv::Scalar& color, int thickness = 1) {
  cv::putText(image, text, origin, kFont, scale, color, thickness, cv::LINE_AA);
}

int OverlapArea(const cv::Rect& a, const cv::Rect& b) { return (a & b).area(); }

// Places id labels next to their footprints: below, above, right or left of the footprint's
// bounding box, whichever overlaps the fewest labels already placed, other footprints and the
// image border; over the footprint only as a last resort.
class LabelPlacer {
 public:
  LabelPlacer(cv::Size image_size, std::vector<cv::Rect> obstacles)
      : bounds_(0, 0, image_size.width, image_size.height), obstacles_(std::move(obstacles)) {}

  cv::Rect Place(const cv::Rect& footprint, cv::Size box) {
    constexpr int kGap = 3;
    const int cx = footprint.x + footprint.width / 2 - box.width / 2;
    const int cy = footprint.y + footprint.height / 2 - box.height / 2;
    const cv::Rect candidates[] = {
        {cx, footprint.br().y + kGap, box.width, box.height},
        {cx, footprint.y - kGap - box.height, box.width, box.height},
        {footprint.br().x + kGap, cy, box.width, box.height},
        {footprint.x - kGap - box.width, cy, box.width, box.height},
        {cx, cy, box.width, box.height},
    };
    const cv::Rect* best = nullptr;
    double best_cost = 0.0;
    for (std::size_t i = 0; i < std::size(candidates); ++i) {
      const cv::Rect& c = candidates[i];
      double cost = 0.1 * static_cast<double>(i) + 50.0 * (c.area() - OverlapArea(c, bounds_));
      for (const cv::Rect& label : placed_) cost += 20.0 * OverlapArea(c, label);
      for (const cv::Rect& obstacle : obstacles_) cost += OverlapArea(c, obstacle);
      if (i + 1 == std::size(candidates)) cost += 4.0 * c.area();
      if (!best || cost < best_cost) {
        best = &c;
        best_cost = cost;
      }
    }
    placed_.push_back(*best);
    return *best;
  }

 private:
  cv::Rect bounds_;
  std::vector<cv::Rect> obstacles_;
  std::vector<cv::Rect> placed_;
};

struct Label {
  std::string text;
  cv::Rect footprint;  // image bounds of what it names
  std::optional<cv::Scalar> border;
};

void DrawLabels(cv::Mat& image, const std::vector<Label>& labels) {
  constexpr int kPad = 3;
  std::vector<cv::Rect> obstacles;
  obstacles.reserve(labels.size());
  for (const Label& label : labels) obstacles.push_back(label.footprint);
  LabelPlacer placer(image.size(), obstacles);
  for (const Label& label : labels) {
    int baseline = 0;
    const cv::Size text = cv::getTextSize(label.text, kFont, kLabelScale, 1, &baseline);
    const cv::Size box(text.width + 2 * kPad, text.height + baseline + 2 * kPad);
    const cv::Rect where = placer.Place(label.footprint, box);
    const cv::Rect visible = where & cv::Rect(0, 0, image.cols, image.rows);
    if (visible.area() > 0) {
      cv::Mat roi = image(visible);
      cv::addWeighted(roi, 0.15, cv::Mat(roi.size(), roi.type(), kLabelBackground), 0.85, 0.0, roi);
    }
    cv::rectangle(image, where, label.border.value_or(kLabelBorder), label.border ? 2 : 1,
                  cv::LINE_8);
    DrawText(image, label.text, {where.x + kPad, where.y + kPad + text.height}, kLabelScale, kInk);
  }
}

cv::Scalar ObjectColor(const scene::Object& object) {
  const scene::Catalog& catalog = scene::Catalog::Builtin();
  return Bgr(catalog.ColorRgb(object.color.empty() ? "grey" : object.color));
}

void DrawObject(cv::Mat& image, const scene::Object& object, const Polygon2& footprint,
                const Polygon2& opening, const Mapping& mapping) {
  const cv::Scalar fill = ObjectColor(object);
  FillPolygon(image, footprint, mapping, fill);
  OutlinePolygon(image, footprint, mapping, Shade(fill, 0.5), 1);
  if (!opening.empty()) OutlinePolygon(image, opening, mapping, Shade(fill, 0.62), 1);
}

void DrawTable(cv::Mat& image, const scene::Table& table, const Mapping& mapping,
               const RenderOptions& options) {
  const Polygon2 rectangle = table.Polygon();
  FillPolygon(image, rectangle, mapping, Bgr(options.table_rgb));
  if (options.grid) {
    const cv::Scalar line = Shade(Bgr(options.table_rgb), 0.9);
    const Eigen::Vector2d half = 0.5 * table.size;
    constexpr double kStep = 0.1;
    for (int k = -static_cast<int>(half.x() / kStep); k * kStep <= half.x(); ++k) {
      const double x = k * kStep;
      if (std::abs(std::abs(x) - half.x()) < 1e-9) continue;
      cv::line(image, mapping.Fixed(Point2(x, half.y())), mapping.Fixed(Point2(x, -half.y())), line,
               1, cv::LINE_AA, kShift);
    }
    for (int k = -static_cast<int>(half.y() / kStep); k * kStep <= half.y(); ++k) {
      const double y = k * kStep;
      if (std::abs(std::abs(y) - half.y()) < 1e-9) continue;
      cv::line(image, mapping.Fixed(Point2(half.x(), y)), mapping.Fixed(Point2(-half.x(), y)), line,
               1, cv::LINE_AA, kShift);
    }
  }
  OutlinePolygon(image, rectangle, mapping, kTableEdge, 2);
}

// Below the table: the robot (centred on y = 0, facing +x), a 10 cm scale bar at the left and
// the x / y axes at the right.
void DrawSurroundings(cv::Mat& image, const Mapping& mapping) {
  const int margin = mapping.margin();
  if (margin <= 0) return;
  const int edge = mapping.table_bottom();
  const int centre_col = mapping.At(Point2(0.0, 0.0)).x;

  const int radius = std::clamp(margin / 5, 6, 14);
  const cv::Point base(centre_col, edge + radius + 6);
  cv::circle(image, base, radius, kRobot, cv::FILLED, cv::LINE_AA);
  const std::vector<std::vector<cv::Point>> heading{{{base.x, base.y - radius + 3},
                                                     {base.x - radius / 2, base.y + radius / 3},
                                                     {base.x + radius / 2, base.y + radius / 3}}};
  cv::fillPoly(image, heading, cv::Scalar(235, 235, 235), cv::LINE_AA);
  int baseline = 0;
  const cv::Size robot_text = cv::getTextSize("robot", kFont, kSmallScale, 1, &baseline);
  DrawText(image, "robot", {base.x + radius + 6, base.y + robot_text.height / 2}, kSmallScale,
           kInk);

  const int bar = static_cast<int>(std::lround(0.1 * mapping.ppm()));
  const int bar_left = margin;
  const int bar_row = edge + std::min(margin / 2, 24);
  if (bar >= 8 && bar_left + bar < centre_col - radius - 8) {
    cv::line(image, {bar_left, bar_row}, {bar_left + bar, bar_row}, kInk, 2, cv::LINE_AA);
    cv::line(image, {bar_left, bar_row - 4}, {bar_left, bar_row + 4}, kInk, 1, cv::LINE_AA);
    cv::line(image, {bar_left + bar, bar_row - 4}, {bar_left + bar, bar_row + 4}, kInk, 1,
             cv::LINE_AA);
    const int text_width = TextWidth("10 cm", kSmallScale);
    DrawText(image, "10 cm", {bar_left + bar / 2 - text_width / 2, bar_row + 18}, kSmallScale,
             kInk);
  }

  const int arrow = std::clamp(margin / 2, 12, 34);
  const cv::Point origin(mapping.width() - std::max(margin / 4, 6), edge + arrow + 6);
  cv::arrowedLine(image, origin, {origin.x, origin.y - arrow}, kInk, 1, cv::LINE_AA, 0,
                  8.0 / arrow);
  cv::arrowedLine(image, origin, {origin.x - arrow, origin.y}, kInk, 1, cv::LINE_AA, 0,
                  8.0 / arrow);
  const int y_width = TextWidth("y", kSmallScale);
  DrawText(image, "x", {origin.x - 14, origin.y - arrow + 8}, kSmallScale, kInk);
  DrawText(image, "y", {origin.x - arrow - y_width - 4, origin.y + 4}, kSmallScale, kInk);
}

// Where the segment from `inside` (in the polygon) to `outside` leaves the polygon.
cv::Point2d BoundaryPoint(const Polygon2& polygon, const Point2& inside, const Point2& outside,
                          const Mapping& mapping) {
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (scene::PointSignedDistance(polygon, inside + mid * (outside - inside)) <= 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return mapping.Continuous(inside + hi * (outside - inside));
}

void DrawMoveArrow(cv::Mat& image, const Polygon2& from, const Polygon2& to,
                   const Mapping& mapping) {
  const Point2 a = scene::Centroid(from);
  const Point2 b = scene::Centroid(to);
  const cv::Point2d ca = mapping.Continuous(a);
  const cv::Point2d cb = mapping.Continuous(b);
  if (std::hypot(cb.x - ca.x, cb.y - ca.y) < 6.0) return;
  cv::Point2d start = BoundaryPoint(from, a, b, mapping);
  cv::Point2d end = BoundaryPoint(to, b, a, mapping);
  // Overlapping footprints leave no room between the outlines: span the centroids instead.
  if ((end - start).dot(cb - ca) <= 0.0 || std::hypot(end.x - start.x, end.y - start.y) < 14.0) {
    start = ca;
    end = cb;
  }
  const double length = std::hypot(end.x - start.x, end.y - start.y);
  cv::arrowedLine(image, Mapping::Fixed(start), Mapping::Fixed(end), kArrow, 2, cv::LINE_AA, kShift,
                  std::min(0.5, 11.0 / length));
}

// The object a placement moves: the scene's, the held one, or a new one of the catalog class.
std::optional<scene::Object> PlacedObject(const scene::Scene& scene, const Placement& placement) {
  std::optional<scene::Object> object;
  if (const scene::Object* existing = scene.Find(placement.object)) {
    object = *existing;
  } else if (scene.held && scene.held->id == placement.object) {
    object = *scene.held;
  } else {
    try {
      object = scene.NewObject(placement.object, placement.object);
    } catch (const scene::InputError&) {
      return std::nullopt;
    }
  }
  object->position = placement.position;
  object->yaw = placement.yaw;
  return object;
}

int CaptionBandHeight(const std::optional<Placement>& placement, int width) {
  if (!placement || placement->caption.empty()) return 0;
  const int lines = static_cast<int>(
      WrapText(AsciiText(placement->caption), width - 2 * kCaptionPadding - 18, kCaptionScale)
          .size());
  return lines == 0 ? 0 : 2 * kCaptionPadding + lines * kCaptionLineHeight;
}

void DrawCaption(cv::Mat& image, const Placement& placement, int band_top,
                 const cv::Scalar& status_color) {
  const std::vector<std::string> lines =
      WrapText(AsciiText(placement.caption), image.cols - 2 * kCaptionPadding - 18, kCaptionScale);
  if (lines.empty()) return;
  cv::line(image, {kCaptionPadding, band_top}, {image.cols - kCaptionPadding, band_top},
           cv::Scalar(215, 215, 215), 1, cv::LINE_8);
  const int first_baseline = band_top + kCaptionPadding + 14;
  cv::rectangle(image, cv::Rect(kCaptionPadding, first_baseline - 11, 11, 11), status_color,
                cv::FILLED, cv::LINE_8);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    DrawText(image, lines[i],
             {kCaptionPadding + 18, first_baseline + static_cast<int>(i) * kCaptionLineHeight},
             kCaptionScale, kInk);
  }
}

void DrawTitle(cv::Mat& image, const std::string& title, int margin) {
  const std::string text = AsciiText(title);
  if (text.empty() || margin < 12) return;
  const int available = image.cols - 2 * kCaptionPadding;
  double scale = kTitleScale;
  while (scale > 0.3 && TextWidth(text, scale) > available) scale -= 0.02;
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  const int row = std::min(margin / 2 + size.height / 2, margin - 4);
  DrawText(image, text, {std::max(kCaptionPadding, (image.cols - size.width) / 2), row}, scale,
           kInk, 1);
}

void CheckChannel(const Eigen::Vector3i& rgb, const char* field) {
  if ((rgb.array() < 0).any() || (rgb.array() > 255).any()) {
    throw scene::InputError(std::string("options.") + field,
                            "colour channels must lie in [0, 255]");
  }
}

}  // namespace

void RenderOptions::Validate() const {
  if (!std::isfinite(pixels_per_metre) || pixels_per_metre <= 0.0) {
    throw scene::InputError("options.pixels_per_metre", "must be a positive number, e.g. 900");
  }
  if (margin_px < 0 || margin_px > kMaxImageSide) {
    throw scene::InputError("options.margin_px",
                            "must lie in [0, " + std::to_string(kMaxImageSide) + "]");
  }
  CheckChannel(background_rgb, "background_rgb");
  CheckChannel(table_rgb, "table_rgb");
  CheckChannel(placed_rgb, "placed_rgb");
  CheckChannel(failed_rgb, "failed_rgb");
  CheckChannel(reference_rgb, "reference_rgb");
  CheckChannel(tool_path_rgb, "tool_path_rgb");
  for (const Eigen::Vector2d& p : tool_path) {
    if (!p.allFinite())
      throw scene::InputError("options.tool_path", "has a point that is not a number");
  }
}

std::array<std::uint8_t, 3> Image::At(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) {
    throw std::out_of_range("Image::At(" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside a " + std::to_string(width) + "x" + std::to_string(height) +
                            " image");
  }
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Eigen::Vector2i PixelOf(const scene::Scene& scene, const Eigen::Vector2d& point,
                        const RenderOptions& options) {
  return Mapping(scene.table, options).Pixel(point);
}

Image RenderScene(const scene::Scene& scene, const std::optional<Placement>& placement,
                  const RenderOptions& options) {
  options.Validate();
  const Mapping mapping(scene.table, options);
  const int width = mapping.width();
  const int base_height = mapping.table_rows() + 2 * options.margin_px;
  if (mapping.table_cols() > kMaxImageSide || mapping.table_rows() > kMaxImageSide ||
      width > kMaxImageSide || base_height > kMaxImageSide) {
    throw scene::InputError("options.pixels_per_metre",
                            "the image would exceed " + std::to_string(kMaxImageSide) +
                                " pixels a side; lower pixels_per_metre");
  }
  const int caption_band = CaptionBandHeight(placement, width);
  cv::Mat image(base_height + caption_band, width, CV_8UC3, Bgr(options.background_rgb));

  DrawTable(image, scene.table, mapping, options);
  // Keepouts (the robot's base on the table): hatched, so they do not read as objects.
  for (const scene::Keepout& keepout : scene.keepouts) {
    if (keepout.footprint.size() < 3) continue;
    BlendPolygon(image, keepout.footprint, mapping, kKeepoutFill, 0.55);
    const scene::Box2 box = scene::BoundingBox(keepout.footprint);
    cv::Mat hatch(image.size(), CV_8UC1, cv::Scalar(0));
    FillPolygon(hatch, keepout.footprint, mapping, cv::Scalar(255));
    cv::Mat lines = image.clone();
    const double step = 0.015;
    for (double c = box.min.x() - (box.max.y() - box.min.y()); c < box.max.x(); c += step) {
      cv::line(lines, mapping.Fixed(Point2(c, box.min.y())),
               mapping.Fixed(Point2(c + (box.max.y() - box.min.y()), box.max.y())), kKeepoutEdge, 1,
               cv::LINE_AA, kShift);
    }
    lines.copyTo(image, hatch);
    OutlinePolygon(image, keepout.footprint, mapping, kKeepoutEdge, 1);
  }

  const cv::Scalar highlight =
      Bgr(placement && !placement->placed ? options.failed_rgb : options.placed_rgb);
  const std::optional<scene::Object> placed =
      placement ? PlacedObject(scene, *placement) : std::nullopt;
  const std::string moved_id = placement ? placement->object : std::string();

  std::vector<const scene::Object*> order;
  for (const scene::Object& object : scene.objects) order.push_back(&object);
  std::stable_sort(order.begin(), order.end(), [](const scene::Object* a, const scene::Object* b) {
    return a->position.z() < b->position.z();
  });

  std::vector<Label> labels;
  Polygon2 old_footprint;
  for (const scene::Object* object : order) {
    const Polygon2 footprint = object->Footprint();
    if (placement && object->id == moved_id) {
      old_footprint = footprint;
      BlendPolygon(image, footprint, mapping, ObjectColor(*object), 0.28);
      DashedPolygon(image, footprint, mapping, kGhostEdge, 1, 6.0, 4.0);
      continue;
    }
    DrawObject(image, *object, footprint, object->Opening(), mapping);
    labels.push_back({object->id, PixelBounds(footprint, mapping), std::nullopt});
  }

  if (placement) {
    std::vector<std::string> references = placement->references;
    std::sort(references.begin(), references.end());
    references.erase(std::unique(references.begin(), references.end()), references.end());
    for (const std::string& id : references) {
      if (id == moved_id) continue;
      if (const scene::Object* reference = scene.Find(id)) {
        const Polygon2 ring = Grown(reference->Footprint(), 3.0 / mapping.ppm());
        OutlinePolygon(image, ring, mapping, kHalo, 4);
        DashedPolygon(image, ring, mapping, Bgr(options.reference_rgb), 2, 9.0, 5.0);
      }
    }
    if (placed) {
      const Polygon2 footprint = placed->Footprint();
      DrawObject(image, *placed, footprint, placed->Opening(), mapping);
      const Polygon2 ring = Grown(footprint, 2.5 / mapping.ppm());
      OutlinePolygon(image, ring, mapping, kHalo, 6);
      OutlinePolygon(image, ring, mapping, highlight, 3);
      if (!old_footprint.empty()) DrawMoveArrow(image, old_footprint, footprint, mapping);
      labels.push_back({placed->id, PixelBounds(footprint, mapping), highlight});
    }
  }

  if (options.tool_path.size() >= 2) {
    const cv::Scalar path_color = Bgr(options.tool_path_rgb);
    for (std::size_t i = 1; i < options.tool_path.size(); ++i) {
      cv::line(image, mapping.Fixed(options.tool_path[i - 1]), mapping.Fixed(options.tool_path[i]),
               path_color, 2, cv::LINE_AA, kShift);
    }
    cv::circle(image, mapping.Fixed(options.tool_path.front()), 5 << kShift, path_color, 2,
               cv::LINE_AA, kShift);
    cv::circle(image, mapping.Fixed(options.tool_path.back()), 5 << kShift, path_color, cv::FILLED,
               cv::LINE_AA, kShift);
  }
  if (options.labels) DrawLabels(image, labels);
  DrawSurroundings(image, mapping);
  DrawTitle(image, options.title, options.margin_px);
  if (placement && caption_band > 0) DrawCaption(image, *placement, base_height, highlight);

  Image out;
  out.width = image.cols;
  out.height = image.rows;
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  cv::Mat rgb(out.height, out.width, CV_8UC3, out.rgb.data());
  cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  return out;
}

void WritePng(const Image& image, const std::string& path) {
  const std::size_t expected = static_cast<std::size_t>(std::max(image.width, 0)) *
                               static_cast<std::size_t>(std::max(image.height, 0)) * 3;
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != expected) {
    throw scene::InputError("image", "cannot write PNG '" + path + "': the image is empty or its " +
                                         "pixel buffer does not match width x height x 3");
  }
  WritePngFile(path, image.width, image.height, PngFormat::kRgb8, image.rgb.data());
}

}  // namespace placewise::render
