// The input limits (include/placewise/scene/limits.h, docs/limits.md): UTF-8 checked to the
// byte, echoes made safe, and every JSON reader refusing what is past a limit before it works
// on it, naming the limit and the field.
#include <placewise/scene/limits.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>

namespace placewise::scene {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

// The message of the InputError `parse` throws ("" when it throws none).
template <typename F>
std::string ErrorOf(F parse) {
  try {
    parse();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string SceneError(const std::string& text) {
  return ErrorOf([&] { (void)ParseScene(text); });
}

TEST(Utf8, FindsTheFirstBadByte) {
  EXPECT_EQ(InvalidUtf8At("plain ascii"), std::string::npos);
  EXPECT_EQ(InvalidUtf8At("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8d\x8c"), std::string::npos);
  EXPECT_EQ(InvalidUtf8At("ab\xff"), 2u);
  EXPECT_EQ(InvalidUtf8At("a\x80"), 1u) << "a lone continuation byte";
  EXPECT_EQ(InvalidUtf8At("\xc0\xaf"), 0u) << "an overlong '/'";
  EXPECT_EQ(InvalidUtf8At("\xe0\x80\xaf"), 0u) << "an overlong three-byte form";
  EXPECT_EQ(InvalidUtf8At("x\xed\xa0\x80"), 1u) << "a UTF-16 surrogate";
  EXPECT_EQ(InvalidUtf8At("\xf4\x90\x80\x80"), 0u) << "past U+10FFFF";
  EXPECT_EQ(InvalidUtf8At("ok\xe2\x82"), 2u) << "cut short at the end";
  EXPECT_THAT(ErrorOf([] { CheckUtf8("abc\xfe", "the command", "command"); }),
              HasSubstr("command: invalid UTF-8 at byte 3 (0xfe) in the command"));
}

TEST(Utf8, PrintableEscapesAndCuts) {
  EXPECT_EQ(Printable("a\xff" "b\n\x01"), "a\\xffb\\n\\u0001");
  EXPECT_EQ(Printable(std::string(1, '\0')), "\\u0000");
  EXPECT_EQ(InvalidUtf8At(Printable("\xc3(\xed\xa0\x80")), std::string::npos);
  const std::string cut = Printable(std::string(500, 'x'), 80);
  EXPECT_THAT(cut, HasSubstr("(420 more bytes)"));
  EXPECT_LT(cut.size(), 120u);
  // Truncated never splits a character.
  EXPECT_EQ(Truncated("\xc3\xa9\xc3\xa9", 3), "\xc3\xa9…");
  EXPECT_EQ(Truncated("short", 10), "short");
}

TEST(CommandLimits, BytesWordsAndEncodingAreCheckedInThatOrder) {
  EXPECT_EQ(CountWords("  put the\tapple\n in  the bowl "), 6u);
  EXPECT_EQ(CountWords(""), 0u);
  EXPECT_EQ(CommandProblem("put the apple in the bowl"), "");
  EXPECT_THAT(CommandProblem("put \xff"), HasSubstr("not UTF-8 text (byte 4)"));
  EXPECT_THAT(CommandProblem(std::string(2001, 'a')), HasSubstr("2001 bytes"));
  std::string words;
  for (int i = 0; i < 101; ++i) words += "w ";
  EXPECT_THAT(CommandProblem(words), HasSubstr("101 words, more than the limit of 100"));
}

TEST(JsonLimits, BadBytesNestingNulsAndDuplicateKeysAreRefusedByName) {
  EXPECT_THAT(SceneError("{\"version\": 1, \"x\": \"\xff\"}"),
              HasSubstr("invalid UTF-8 at byte 21 (0xff) in the scene JSON"));
  const std::string deep = std::string(65, '[') + std::string(65, ']');
  EXPECT_THAT(SceneError(deep), HasSubstr("more than 64 levels deep"));
  EXPECT_THAT(SceneError(std::string(64, '[') + std::string(64, ']')),
              HasSubstr("a scene is a JSON object")) << "64 levels are allowed";
  // Brackets inside strings are not nesting.
  EXPECT_THAT(SceneError("{\"version\": 1, \"t\": \"" + std::string(100, '[') + "\"}"),
              Not(HasSubstr("levels deep")));
  EXPECT_THAT(SceneError(R"({"version": 1, "a\u0000b": 1})"), HasSubstr("a\\u0000b: a NUL"));
  EXPECT_THAT(SceneError(R"({"version": 1, "version": 1, "table": {"size": [1, 1]}})"),
              HasSubstr("version: the key is given twice"));
  EXPECT_THAT(SceneError(R"({"version": 1, "table": {"size": [1, 1], "size": [2, 2]}})"),
              HasSubstr("size: the key is given twice"));
  // The same key in two objects is fine.
  EXPECT_EQ(SceneError(R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [
                {"id": "013_apple", "position": [0, 0, 0]},
                {"id": "017_orange", "position": [0.2, 0, 0]}]})"),
            "");
}

TEST(JsonLimits, SizesOfTheWorldAreBounded) {
  EXPECT_THAT(SceneError(R"({"version": 1, "table": {"size": [1e9, 0.6]}, "objects": []})"),
              HasSubstr("table.size[0]: a table side must be positive and at most 20 m"));
  EXPECT_THAT(SceneError(R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [
                {"id": "013_apple", "position": [1.797e308, 0, 0]}]})"),
              HasSubstr("objects[0].position[0]: a position is within 100 m"));
  json crowded = {{"version", 1}, {"table", {{"size", {0.9, 0.6}}}}, {"objects", json::array()}};
  for (int i = 0; i < 501; ++i)
    crowded["objects"].push_back({{"id", "o" + std::to_string(i)}, {"position", {0, 0, 0}}});
  EXPECT_THAT(SceneError(crowded.dump()), HasSubstr("at most 500 objects, got 501"));
  // Found by the fuzzer (bench/fuzz scene): a custom box of 3e98 m, once undefined behaviour
  // when its surface was sampled.
  EXPECT_THAT(SceneError(R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [
                {"id": "box_a", "class": "custom", "shape": {"box": [3.3e98, 0.1, 0.05]},
                 "position": [0, 0, 0]}]})"),
              HasSubstr("objects[0].shape.box[0]: a size must be positive and at most 2 m, got "
                        "3.3e+98"));
  EXPECT_THAT(SceneError(R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [
                {"id": "a\tb", "position": [0, 0, 0]}]})"),
              HasSubstr("objects[0].id: an id may not hold control characters"));
}

TEST(JsonLimits, AFileTooLargeIsRefusedBeforeItIsRead) {
  const std::string path = ::testing::TempDir() + "placewise_too_large.json";
  {
    std::ofstream out(path);
    out << std::string(limits::kFileBytes + 1, ' ');
  }
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(ErrorOf([&] { (void)ReadSceneFile(path); }),
              HasSubstr("more than the limit of 16777216"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  std::filesystem::remove(path);
  EXPECT_THAT(ErrorOf([] { (void)ReadSceneFile("/tmp"); }), HasSubstr("is a folder"));
}

}  // namespace
}  // namespace placewise::scene
