#include <placewise/render/render.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include <placewise/scene/catalog.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene.h>
#include <placewise/scene/scene_io.h>

namespace placewise::render {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

constexpr const char* kPlateAndBanana = R"({"version": 1, "table": {"size": [0.9, 0.6]},
  "objects": [{"id": "029_plate", "position": [0.05, 0, 0]},
              {"id": "011_banana", "position": [-0.2, -0.15, 0], "yaw": 0.3}],
  "held": null})";

Rgb CatalogRgb(const std::string& color) {
  const Eigen::Vector3i c = scene::Catalog::Builtin().ColorRgb(color);
  return {static_cast<std::uint8_t>(c.x()), static_cast<std::uint8_t>(c.y()),
          static_cast<std::uint8_t>(c.z())};
}

Rgb ToRgb(const Eigen::Vector3i& c) {
  return {static_cast<std::uint8_t>(c.x()), static_cast<std::uint8_t>(c.y()),
          static_cast<std::uint8_t>(c.z())};
}

Rgb PixelAt(const Image& image, const scene::Scene& scene, const Eigen::Vector2d& point,
            const RenderOptions& options = {}) {
  const Eigen::Vector2i p = PixelOf(scene, point, options);
  return image.At(p.x(), p.y());
}

// Pixels of exactly `color` inside the image rectangle spanned by the polygon's bounds, grown by
// `grow` metres.
int CountColor(const Image& image, const scene::Scene& scene, const scene::Polygon2& polygon,
               const Rgb& color, double grow = 0.01, const RenderOptions& options = {}) {
  const scene::Box2 box = scene::BoundingBox(polygon).Expanded(grow);
  const Eigen::Vector2i a = PixelOf(scene, box.max, options);
  const Eigen::Vector2i b = PixelOf(scene, box.min, options);
  int count = 0;
  for (int y = std::max(a.y(), 0); y <= std::min(b.y(), image.height - 1); ++y) {
    for (int x = std::max(a.x(), 0); x <= std::min(b.x(), image.width - 1); ++x) {
      if (image.At(x, y) == color) ++count;
    }
  }
  return count;
}

int CountColorEverywhere(const Image& image, const Rgb& color) {
  int count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.At(x, y) == color) ++count;
    }
  }
  return count;
}

bool SameImage(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.rgb == b.rgb;
}

TEST(RenderScene, ImageSizeFollowsTableSizeAndMargins) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const Image image = RenderScene(scene);
  EXPECT_EQ(image.width, 540 + 2 * 60);   // y extent 0.6 m × 900 px/m
  EXPECT_EQ(image.height, 810 + 2 * 60);  // x extent 0.9 m
  EXPECT_EQ(image.rgb.size(), static_cast<std::size_t>(image.width) * image.height * 3);

  RenderOptions small;
  small.pixels_per_metre = 400.0;
  small.margin_px = 25;
  const Image smaller = RenderScene(scene, std::nullopt, small);
  EXPECT_EQ(smaller.width, 240 + 50);
  EXPECT_EQ(smaller.height, 360 + 50);
}

TEST(RenderScene, FootprintsAreFilledWithTheirCatalogColour) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const Image image = RenderScene(scene);
  const scene::Object& plate = *scene.Find("029_plate");
  const scene::Object& banana = *scene.Find("011_banana");
  ASSERT_EQ(plate.color, "red");
  ASSERT_EQ(banana.color, "yellow");
  EXPECT_EQ(PixelAt(image, scene, plate.FootprintCentroid()), CatalogRgb("red"));
  EXPECT_EQ(PixelAt(image, scene, banana.FootprintCentroid()), CatalogRgb("yellow"));
  // Well inside the plate, not only at its centre.
  EXPECT_EQ(PixelAt(image, scene, plate.FootprintCentroid() + Eigen::Vector2d(0.06, -0.04)),
            CatalogRgb("red"));
}

TEST(RenderScene, FreeTableAndBackgroundHaveTheirColours) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const RenderOptions options;
  const Image image = RenderScene(scene, std::nullopt, options);
  // Between grid lines (they run through multiples of 10 cm) and away from every object.
  EXPECT_EQ(PixelAt(image, scene, {0.35, 0.25}), ToRgb(options.table_rgb));
  EXPECT_EQ(PixelAt(image, scene, {-0.35, 0.15}), ToRgb(options.table_rgb));
  EXPECT_EQ(image.At(3, 3), ToRgb(options.background_rgb));
}

TEST(RenderScene, GridLinesCanBeTurnedOff) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  RenderOptions options;
  const Eigen::Vector2d on_grid_line(0.3, 0.25);  // x = 0.3 is a grid line
  const Rgb table = ToRgb(options.table_rgb);
  EXPECT_NE(PixelAt(RenderScene(scene, std::nullopt, options), scene, on_grid_line), table);
  options.grid = false;
  EXPECT_EQ(PixelAt(RenderScene(scene, std::nullopt, options), scene, on_grid_line), table);
}

TEST(RenderScene, ToolPathIsDrawnInItsColour) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  RenderOptions options;
  options.labels = false;
  const Image plain = RenderScene(scene, std::nullopt, options);
  EXPECT_EQ(CountColorEverywhere(plain, ToRgb(options.tool_path_rgb)), 0);
  options.tool_path = {{-0.4, 0.25}, {-0.3, 0.25}, {-0.3, 0.2}};
  const Image drawn = RenderScene(scene, std::nullopt, options);
  EXPECT_GT(CountColorEverywhere(drawn, ToRgb(options.tool_path_rgb)), 50);
  EXPECT_EQ(PixelAt(drawn, scene, {-0.35, 0.25}, options), ToRgb(options.tool_path_rgb));
  options.tool_path.push_back({std::nan(""), 0.0});
  EXPECT_THROW((void)RenderScene(scene, std::nullopt, options), scene::InputError);
}


TEST(PixelOf, PlusYIsImageLeftAndPlusXIsImageUp) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const Eigen::Vector2i centre = PixelOf(scene, {0.0, 0.0});
  const Eigen::Vector2i left = PixelOf(scene, {0.0, 0.1});
  const Eigen::Vector2i behind = PixelOf(scene, {0.1, 0.0});
  // 10 cm is 90 px; a pixel either way for rounding at pixel boundaries.
  EXPECT_NEAR(left.x(), centre.x() - 90, 1);
  EXPECT_EQ(left.y(), centre.y());
  EXPECT_NEAR(behind.y(), centre.y() - 90, 1);
  EXPECT_EQ(behind.x(), centre.x());
  // The table's +x, +y corner is the top-left corner of the table rectangle, inside the margin.
  EXPECT_EQ(PixelOf(scene, {0.45 - 1e-6, 0.3 - 1e-6}), Eigen::Vector2i(60, 60));
  EXPECT_EQ(centre, Eigen::Vector2i(60 + 270, 60 + 405));
}

TEST(RenderScene, ObjectsOnTheLeftOfTheRobotAppearOnTheImageLeft) {
  const scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "011_banana", "position": [0.2, 0.2, 0]}], "held": null})");
  RenderOptions options;
  options.labels = false;
  const Image image = RenderScene(scene, std::nullopt, options);
  const Rgb yellow = CatalogRgb("yellow");
  // The banana is behind (+x) and left (+y): the image's upper-left quadrant.
  int upper_left = 0;
  int elsewhere = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.At(x, y) != yellow) continue;
      (x < image.width / 2 && y < image.height / 2 ? upper_left : elsewhere)++;
    }
  }
  EXPECT_GT(upper_left, 500);
  EXPECT_EQ(elsewhere, 0);
}

TEST(RenderScene, ObjectsOnASupportAreDrawnOverIt) {
  const double plate_top = scene::MakeObject("029_plate", "029_plate").top();
  // The banana is listed first: drawn in file order the plate would cover it.
  const std::string json = R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [
      {"id": "011_banana", "position": [0.0, 0.0, )" +
                           std::to_string(plate_top) + R"(]},
      {"id": "029_plate", "position": [0.0, 0.0, 0.0]}], "held": null})";
  const scene::Scene scene = scene::ParseScene(json);
  ASSERT_EQ(scene.RestingOn(*scene.Find("011_banana")).id, "029_plate");
  const Image image = RenderScene(scene);
  EXPECT_EQ(PixelAt(image, scene, scene.Find("011_banana")->FootprintCentroid()),
            CatalogRgb("yellow"));
}

TEST(RenderScene, CustomObjectsWithoutColourAreGrey) {
  const scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "box_a", "class": "custom", "shape": {"box": [0.1, 0.1, 0.05]},
                 "position": [0.2, -0.1, 0]}], "held": null})");
  const Image image = RenderScene(scene);
  EXPECT_EQ(PixelAt(image, scene, {0.2, -0.1}), CatalogRgb("grey"));
}

TEST(RenderScene, LabelsAreDrawnAndKeepCentroidsVisible) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  RenderOptions without;
  without.labels = false;
  const Image plain = RenderScene(scene, std::nullopt, without);
  const Image labelled = RenderScene(scene);
  EXPECT_FALSE(SameImage(plain, labelled));
  // The labels sit beside the footprints, not over them.
  EXPECT_EQ(PixelAt(labelled, scene, scene.Find("029_plate")->FootprintCentroid()),
            CatalogRgb("red"));
  EXPECT_EQ(PixelAt(labelled, scene, scene.Find("011_banana")->FootprintCentroid()),
            CatalogRgb("yellow"));
}

TEST(RenderScene, TitleChangesOnlyTheTopMargin) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  RenderOptions titled;
  titled.title = "place 011_banana to the left of the plate";
  const Image a = RenderScene(scene);
  const Image b = RenderScene(scene, std::nullopt, titled);
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  int changed_in_top_margin = 0;
  int changed_below = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (a.At(x, y) == b.At(x, y)) continue;
      (y < titled.margin_px ? changed_in_top_margin : changed_below)++;
    }
  }
  EXPECT_GT(changed_in_top_margin, 100);
  EXPECT_EQ(changed_below, 0);
}

Placement BananaLeftOfPlate() {
  Placement p;
  p.object = "011_banana";
  p.position = {0.05, 0.22, 0.0};
  p.yaw = 0.0;
  p.references = {"029_plate"};
  p.caption = "011_banana to the left of 029_plate";
  return p;
}

TEST(RenderScene, PlacementMovesTheObjectAndHighlightsIt) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const RenderOptions options;
  const Placement placement = BananaLeftOfPlate();
  const Image image = RenderScene(scene, placement, options);

  scene::Object moved = *scene.Find("011_banana");
  const scene::Polygon2 old_footprint = moved.Footprint();
  const Eigen::Vector2d old_centroid = moved.FootprintCentroid();
  moved.position = placement.position;
  moved.yaw = placement.yaw;
  const scene::Polygon2 new_footprint = moved.Footprint();

  const Rgb yellow = CatalogRgb("yellow");
  EXPECT_EQ(PixelAt(image, scene, moved.FootprintCentroid()), yellow);
  // The old pose is a ghost: tinted, not filled with the banana's colour, and not the bare table.
  const Rgb ghost = PixelAt(image, scene, old_centroid);
  EXPECT_NE(ghost, yellow);
  EXPECT_NE(ghost, ToRgb(options.table_rgb));
  EXPECT_EQ(CountColor(image, scene, old_footprint, yellow, 0.0), 0);

  const Rgb green = ToRgb(options.placed_rgb);
  const Rgb blue = ToRgb(options.reference_rgb);
  EXPECT_GT(CountColor(image, scene, new_footprint, green), 150);
  EXPECT_EQ(CountColor(image, scene, old_footprint, green, 0.0), 0);
  EXPECT_EQ(CountColorEverywhere(image, ToRgb(options.failed_rgb)), 0);
  // The reference (the plate) is outlined in the reference colour, the banana's old pose is not.
  EXPECT_GT(CountColor(image, scene, scene.Find("029_plate")->Footprint(), blue), 150);
  EXPECT_EQ(CountColor(image, scene, old_footprint, blue, 0.0), 0);

  // The caption adds a band at the bottom.
  EXPECT_EQ(image.width, 660);
  EXPECT_GT(image.height, 930);
  Placement silent = placement;
  silent.caption.clear();
  EXPECT_EQ(RenderScene(scene, silent, options).height, 930);
}

TEST(RenderScene, FailedPlacementIsOutlinedInTheFailureColour) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const RenderOptions options;
  Placement placement = BananaLeftOfPlate();
  placement.placed = false;
  placement.caption = "infeasible: no free space to the left of 029_plate";
  const Image image = RenderScene(scene, placement, options);
  scene::Object moved = *scene.Find("011_banana");
  moved.position = placement.position;
  moved.yaw = placement.yaw;
  EXPECT_GT(CountColor(image, scene, moved.Footprint(), ToRgb(options.failed_rgb)), 150);
  EXPECT_EQ(CountColorEverywhere(image, ToRgb(options.placed_rgb)), 0);
}

TEST(RenderScene, HeldObjectNotInTheSceneIsBuiltFromTheCatalog) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  Placement placement;
  placement.object = "025_mug";
  placement.position = {0.05, 0.22, 0.0};
  placement.references = {"029_plate"};
  const RenderOptions options;
  const Image image = RenderScene(scene, placement, options);
  const scene::Object mug = scene::MakeObject("025_mug", "025_mug");
  // Away from the mug's (off-centre) opening outline, the footprint is the mug's colour.
  EXPECT_EQ(PixelAt(image, scene, {0.05 + 0.03, 0.22}), CatalogRgb(mug.color));
  scene::Object placed = mug;
  placed.position = placement.position;
  EXPECT_GT(CountColor(image, scene, placed.Footprint(), ToRgb(options.placed_rgb)), 100);
  // The scene's own objects are untouched.
  EXPECT_EQ(PixelAt(image, scene, scene.Find("011_banana")->FootprintCentroid()),
            CatalogRgb("yellow"));
}

TEST(RenderScene, UnknownPlacedObjectStillGetsItsCaption) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  Placement placement;
  placement.object = "no_such_class";
  placement.position = {0.15, 0.25, 0.0};
  placement.placed = false;
  placement.caption = "infeasible: unknown object";
  const RenderOptions options;
  Image image;
  ASSERT_NO_THROW(image = RenderScene(scene, placement, options));
  EXPECT_GT(image.height, 930);
  EXPECT_EQ(PixelAt(image, scene, {0.15, 0.25}), ToRgb(options.table_rgb));
  // The caption band holds text (dark pixels) and the status swatch.
  int dark = 0;
  for (int y = 930; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Rgb c = image.At(x, y);
      if (c[0] < 100 && c[1] < 100 && c[2] < 100) ++dark;
    }
  }
  EXPECT_GT(dark, 50);
  EXPECT_GT(CountColorEverywhere(image, ToRgb(options.failed_rgb)), 50);
}

TEST(RenderScene, ContainerOpeningIsOutlined) {
  const scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "024_bowl", "position": [0.0, 0.0, 0]}], "held": null})");
  RenderOptions options;
  options.labels = false;
  const Image image = RenderScene(scene, std::nullopt, options);
  const scene::Object& bowl = *scene.Find("024_bowl");
  const Rgb red = CatalogRgb("red");
  EXPECT_EQ(PixelAt(image, scene, bowl.FootprintCentroid()), red);
  // Walking from the centre out along +x crosses the opening's outline before the bowl's edge.
  const double rim = 0.5 * bowl.container->opening.x();
  ASSERT_LT(rim + 0.005, scene::Support(bowl.Footprint(), {1.0, 0.0}));
  bool crossed = false;
  for (int step = -5; step <= 5; ++step) {
    if (PixelAt(image, scene, {rim + 0.0005 * step, 0.0}) != red) crossed = true;
  }
  EXPECT_TRUE(crossed);
}

TEST(RenderScene, RejectsInvalidOptions) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  RenderOptions options;
  options.pixels_per_metre = 0.0;
  EXPECT_THROW(RenderScene(scene, std::nullopt, options), scene::InputError);
  options.pixels_per_metre = std::nan("");
  EXPECT_THROW(RenderScene(scene, std::nullopt, options), scene::InputError);
  options.pixels_per_metre = 1e9;
  EXPECT_THROW(RenderScene(scene, std::nullopt, options), scene::InputError);
  options = RenderOptions{};
  options.margin_px = -1;
  EXPECT_THROW(RenderScene(scene, std::nullopt, options), scene::InputError);
}

TEST(Image, AtRejectsPixelsOutsideTheImage) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const Image image = RenderScene(scene);
  EXPECT_NO_THROW(image.At(image.width - 1, image.height - 1));
  EXPECT_THROW(image.At(image.width, 0), std::out_of_range);
  EXPECT_THROW(image.At(0, -1), std::out_of_range);
}

TEST(WritePng, WritesADecodablePngOfTheSameSize) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const Image image = RenderScene(scene, BananaLeftOfPlate());
  const std::string path = testing::TempDir() + "/placewise_render_test.png";
  WritePng(image, path);
  const cv::Mat read = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(read.empty());
  EXPECT_EQ(read.cols, image.width);
  EXPECT_EQ(read.rows, image.height);
  // RGB in memory, BGR on OpenCV's side: the plate's red must come back as red.
  const Eigen::Vector2i p = PixelOf(scene, scene.Find("029_plate")->FootprintCentroid());
  const cv::Vec3b bgr = read.at<cv::Vec3b>(p.y(), p.x());
  EXPECT_EQ((Rgb{bgr[2], bgr[1], bgr[0]}), CatalogRgb("red"));
  EXPECT_EQ((Rgb{bgr[2], bgr[1], bgr[0]}), image.At(p.x(), p.y()));
  std::filesystem::remove(path);
}

TEST(WritePng, WritesPngWhateverTheExtension) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const std::string path = testing::TempDir() + "/placewise_render_test.jpg";
  WritePng(RenderScene(scene), path);
  std::ifstream file(path, std::ios::binary);
  char magic[8] = {};
  file.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::filesystem::remove(path);
}

TEST(WritePng, ThrowsForAnUnwritablePath) {
  const scene::Scene scene = scene::ParseScene(kPlateAndBanana);
  const Image image = RenderScene(scene);
  const std::string path = "/nonexistent_placewise_dir/sub/out.png";
  try {
    WritePng(image, path);
    FAIL() << "expected InputError";
  } catch (const scene::InputError& e) {
    EXPECT_EQ(e.field(), "output");
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(WritePng(Image{}, testing::TempDir() + "/empty.png"), scene::InputError);
}

}  // namespace
}  // namespace placewise::render
