#include <placewise/perception/scene_file_source.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <placewise/scene/error.h>
#include "tests/perception/source_contract.h"

namespace placewise::perception {
namespace {

using ::testing::HasSubstr;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("placewise_perception_" + std::to_string(::getpid()) + "_" + name))
                               .string();
  std::ofstream(path) << text;
  return path;
}

TEST(SceneFileSource, RecoversTheFile) {
  const std::string path = std::string(PLACEWISE_SOURCE_DIR) + "/scenes/fruits.json";
  const SceneFileSource source(path);
  EXPECT_THAT(source.Describe(), HasSubstr("fruits.json"));
  testing::ExpectSourceRecovers(source, scene::ReadSceneFile(path), 1e-12);
  EXPECT_TRUE(source.Load().warnings.empty());
}

TEST(SceneFileSource, AnImportedFileKeepsItsOverlapsAsWarnings) {
  const std::string body = R"("table": {"size": [0.9, 0.6]},
    "objects": [{"id": "apple_1", "class": "013_apple", "position": [0.0, 0.0, 0]},
                {"id": "apple_2", "class": "013_apple", "position": [0.055, 0, 0]}])";
  const std::string imported = WriteTemp(
      "imported.json",
      R"({"version": 1, "source": {"imported_from": "detections D.json"}, )" + body + "}");
  const ImportedScene loaded = SceneFileSource(imported).Load();
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_THAT(loaded.warnings[0], HasSubstr("apple_1 and apple_2 overlap by 0.020 m"));
  const std::string hand = WriteTemp("hand.json", R"({"version": 1, )" + body + "}");
  try {
    (void)SceneFileSource(hand).Load();
    FAIL();
  } catch (const scene::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("interpenetrate"));
    EXPECT_THAT(e.what(), HasSubstr(hand));
  }
  std::filesystem::remove(imported);
  std::filesystem::remove(hand);
}

TEST(SceneFileSource, AMissingFileIsNamed) {
  try {
    (void)SceneFileSource("/nonexistent/scene.json").Load();
    FAIL();
  } catch (const scene::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/scene.json"));
  }
}

}  // namespace
}  // namespace placewise::perception
