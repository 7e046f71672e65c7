// The detector-service client against a loopback fake server: a good answer, an error status, a
// server that hangs past the timeout, a malformed body, a port nobody listens on.
#include <placewise/perception/detector_service.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include <placewise/perception/simulated_detector.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "tests/agent/fake_model_server.h"
#include "tests/perception/source_contract.h"

namespace placewise::perception {
namespace {

using agent::fakes::FakeModelServer;
using agent::fakes::FakeReply;
using ::testing::AllOf;
using ::testing::HasSubstr;

scene::Scene Truth() {
  return scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
                {"id": "011_banana", "position": [-0.25, -0.15, 0.0], "yaw": 0.3}], "held": null})");
}

// What a detector would answer for the truth, seen by the simulated head camera.
std::string Answer() {
  const SimulatedDetections simulated = SimulateDetections(Truth(), SimulatedDetectorOptions{});
  return WriteDetections(simulated.frames.at(0));
}

DetectorRequest Request() {
  DetectorRequest request;
  request.rgb_png = std::string("\x89PNG\r\n\x1a\n", 8) + "rgb";
  request.depth_png = std::string("\x89PNG\r\n\x1a\n", 8) + "depth";
  request.depth_scale = 0.001;
  request.intrinsics = {615.0, 616.0, 320.5, 240.5, 640, 480};
  return request;
}

DetectorServiceOptions Options(const FakeModelServer& server) {
  DetectorServiceOptions options;
  options.url = server.url() + "/detect";
  options.connect_timeout_s = 2.0;
  options.timeout_s = 5.0;
  return options;
}

DetectorServiceError::Kind KindOf(const DetectorRequest& request,
                                  const DetectorServiceOptions& options, std::string* message) {
  try {
    (void)RequestDetections(request, options);
  } catch (const DetectorServiceError& e) {
    *message = e.what();
    return e.kind();
  }
  ADD_FAILURE() << "no error";
  return DetectorServiceError::Kind::kConnection;
}

TEST(DetectorService, SendsTheImagesAndIntrinsicsAndReadsTheDetections) {
  FakeModelServer server;
  server.Script({{.status = 200, .body = Answer()}});
  const DetectionFrame frame = RequestDetections(Request(), Options(server));
  EXPECT_EQ(frame.detections.size(), 2u);
  ASSERT_EQ(server.request_count(), 1u);
  const auto received = server.requests()[0];
  EXPECT_EQ(received.path, "/detect");
  const nlohmann::json& body = received.json;
  EXPECT_EQ(body.at("rgb_png"), Base64Encode(Request().rgb_png));
  EXPECT_EQ(body.at("depth_png"), Base64Encode(Request().depth_png));
  EXPECT_EQ(body.at("depth_scale"), 0.001);
  EXPECT_EQ(body.at("intrinsics").at("fx"), 615.0);
  EXPECT_EQ(body.at("intrinsics").at("cy"), 240.5);
  EXPECT_EQ(body.at("intrinsics").at("width"), 640);
  EXPECT_EQ(body.at("intrinsics").at("height"), 480);
}

TEST(DetectorService, WithoutDepthSendsNoDepth) {
  FakeModelServer server;
  server.Script({{.status = 200, .body = Answer()}});
  DetectorRequest request = Request();
  request.depth_png.clear();
  (void)RequestDetections(request, Options(server));
  EXPECT_FALSE(server.requests()[0].json.contains("depth_png"));
  EXPECT_FALSE(server.requests()[0].json.contains("depth_scale"));
}

TEST(DetectorService, TheSourceRecoversTheScene) {
  FakeModelServer server;
  server.Script({{.status = 200, .body = Answer()}});
  const DetectorServiceSource source(Request(), Options(server));
  EXPECT_THAT(source.Describe(), HasSubstr(server.url()));
  testing::ExpectSourceRecovers(source, Truth(), 0.001);
}

TEST(DetectorService, AnErrorStatusGivesTheServersMessage) {
  FakeModelServer server;
  server.Script({{.status = 500, .body = R"({"error": {"message": "CUDA out of memory"}})"}});
  std::string message;
  EXPECT_EQ(KindOf(Request(), Options(server), &message), DetectorServiceError::Kind::kStatus);
  EXPECT_THAT(message, AllOf(HasSubstr(server.url() + "/detect"), HasSubstr("HTTP 500"),
                             HasSubstr("CUDA out of memory")));
}

TEST(DetectorService, AServerThatHangsTimesOut) {
  FakeModelServer server;
  server.Script({{.status = 200, .body = Answer(), .delay_s = 10.0}});
  DetectorServiceOptions options = Options(server);
  options.timeout_s = 0.3;
  std::string message;
  EXPECT_EQ(KindOf(Request(), options, &message), DetectorServiceError::Kind::kTimeout);
  EXPECT_THAT(message, AllOf(HasSubstr(options.url), HasSubstr("0.3 s"), HasSubstr("timeout")));
}

TEST(DetectorService, AMalformedBodyIsNamed) {
  FakeModelServer server;
  server.Script({{.status = 200, .body = R"({"frame": "camera", "detections": [)"},
                 {.status = 200, .body = R"({"frame": "camera", "model_set": "ycbv"})"}});
  std::string message;
  EXPECT_EQ(KindOf(Request(), Options(server), &message), DetectorServiceError::Kind::kMalformed);
  EXPECT_THAT(message, AllOf(HasSubstr(server.url()), HasSubstr("malformed")));
  EXPECT_EQ(KindOf(Request(), Options(server), &message), DetectorServiceError::Kind::kMalformed);
  EXPECT_THAT(message, AllOf(HasSubstr(server.url()), HasSubstr("table_corners")));
}

TEST(DetectorService, ARefusedPortIsNamed) {
  // A port that was free a moment ago: bound, then closed without listening.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  const int port = ntohs(address.sin_port);
  ::close(fd);
  DetectorServiceOptions options;
  options.url = "http://127.0.0.1:" + std::to_string(port) + "/detect";
  std::string message;
  EXPECT_EQ(KindOf(Request(), options, &message), DetectorServiceError::Kind::kConnection);
  EXPECT_THAT(message, AllOf(HasSubstr(options.url), HasSubstr("connection refused")));
}

TEST(DetectorService, BadRequestsAndOptionsAreInputErrors) {
  DetectorServiceOptions options;
  options.url = "localhost:8000";
  EXPECT_THROW((void)RequestDetections(Request(), options), scene::InputError);
  options.url = "http://localhost:1/detect";
  options.timeout_s = 0;
  EXPECT_THROW((void)RequestDetections(Request(), options), scene::InputError);
  DetectorRequest request = Request();
  request.rgb_png.clear();
  EXPECT_THROW((void)DetectorRequestJson(request), scene::InputError);
  request = Request();
  request.intrinsics.fx = 0;
  EXPECT_THROW((void)DetectorRequestJson(request), scene::InputError);
  request = Request();
  request.intrinsics.width = 0;
  EXPECT_THROW((void)DetectorRequestJson(request), scene::InputError);
}

TEST(DetectorService, Base64) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode(std::string("\xff\x00\x10", 3)), "/wAQ");
}

}  // namespace
}  // namespace placewise::perception
