#include <placewise/perception/detector_service.h>

#include <curl/curl.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>

#include <placewise/scene/error.h>
#include "scene/json_util.h"

namespace placewise::perception {
namespace {

using scene::FormatNumber;

// A detections document is small; anything larger is not one.
constexpr std::size_t kMaxResponseBytes = std::size_t{16} << 20;
constexpr std::size_t kMaxQuotedChars = 200;

struct Response {
  long status = 0;
  std::string body;
  bool too_large = false;
};

std::size_t Collect(char* data, std::size_t size, std::size_t count, void* user) {
  auto* response = static_cast<Response*>(user);
  const std::size_t n = size * count;
  if (response->body.size() + n > kMaxResponseBytes) {
    response->too_large = true;
    return 0;
  }
  response->body.append(data, n);
  return n;
}

// The server's own words for an error status, cut to one short line.
std::string ServerMessage(const std::string& body) {
  std::string text = body;
  const nlohmann::json json = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (json.is_object() && json.contains("error")) {
    const nlohmann::json& error = json.at("error");
    if (error.is_string()) text = error.get<std::string>();
    if (error.is_object() && error.contains("message") && error.at("message").is_string())
      text = error.at("message").get<std::string>();
  } else if (json.is_object() && json.contains("detail") && json.at("detail").is_string()) {
    text = json.at("detail").get<std::string>();  // FastAPI's form
  }
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (text.size() > kMaxQuotedChars) text = text.substr(0, kMaxQuotedChars) + "...";
  return text;
}

Response Post(const std::string& url, const std::string& body,
              const DetectorServiceOptions& options) {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
  const std::unique_ptr<CURL, decltype(&curl_easy_cleanup)> curl(curl_easy_init(),
                                                                 &curl_easy_cleanup);
  if (!curl) throw DetectorServiceError(DetectorServiceError::Kind::kConnection, "libcurl failed");
  const std::unique_ptr<curl_slist, decltype(&curl_slist_free_all)> headers(
      curl_slist_append(curl_slist_append(nullptr, "Content-Type: application/json"),
                        "Accept: application/json"),
      &curl_slist_free_all);
  Response response;
  char error[CURL_ERROR_SIZE] = {};
  CURL* c = curl.get();
  curl_easy_setopt(c, CURLOPT_URL, url.c_str());
  curl_easy_setopt(c, CURLOPT_POST, 1L);
  curl_easy_setopt(c, CURLOPT_POSTFIELDS, body.data());
  curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
  curl_easy_setopt(c, CURLOPT_HTTPHEADER, headers.get());
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, &Collect);
  curl_easy_setopt(c, CURLOPT_WRITEDATA, &response);
  curl_easy_setopt(c, CURLOPT_ERRORBUFFER, error);
  curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT_MS,
                   static_cast<long>(std::ceil(options.connect_timeout_s * 1000.0)));
  curl_easy_setopt(c, CURLOPT_TIMEOUT_MS, static_cast<long>(std::ceil(options.timeout_s * 1000.0)));
  const CURLcode code = curl_easy_perform(c);
  const std::string where = "detector service " + url;
  if (code == CURLE_OPERATION_TIMEDOUT) {
    throw DetectorServiceError(
        DetectorServiceError::Kind::kTimeout,
        where + " did not answer within " + FormatNumber(options.timeout_s) + " s (timeout)");
  }
  if (code == CURLE_WRITE_ERROR && response.too_large) {
    throw DetectorServiceError(DetectorServiceError::Kind::kMalformed,
                               where + " sent more than 16 MB: not a detections document");
  }
  if (code != CURLE_OK) {
    const std::string detail = error[0] ? error : curl_easy_strerror(code);
    const std::string problem = code == CURLE_COULDNT_CONNECT ? "connection refused or unreachable"
                                : code == CURLE_COULDNT_RESOLVE_HOST ? "unknown host"
                                                                     : "request failed";
    throw DetectorServiceError(DetectorServiceError::Kind::kConnection,
                               "cannot reach " + where + ": " + problem + " (" + detail + ")");
  }
  curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &response.status);
  return response;
}

}  // namespace

bool DetectorServiceOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!url.starts_with("http://") && !url.starts_with("https://"))
    return fail("url must start with http:// or https://, got '" + url + "'");
  if (!(connect_timeout_s > 0.0 && std::isfinite(connect_timeout_s)))
    return fail("connect_timeout_s must be positive, got " + FormatNumber(connect_timeout_s));
  if (!(timeout_s > 0.0 && std::isfinite(timeout_s)))
    return fail("timeout_s must be positive, got " + FormatNumber(timeout_s));
  return true;
}

std::string Base64Encode(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int shift = 18; shift >= 0; shift -= 6) out.push_back(kAlphabet[(v >> shift) & 63]);
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(rest == 2 ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

std::string DetectorRequestJson(const DetectorRequest& request) {
  const CameraIntrinsics& k = request.intrinsics;
  if (request.rgb_png.empty()) throw scene::InputError("rgb", "no RGB image to send");
  if (!(k.fx > 0.0 && k.fy > 0.0 && std::isfinite(k.fx) && std::isfinite(k.fy)))
    throw scene::InputError("intrinsics", "fx and fy must be positive focal lengths (pixels)");
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy))
    throw scene::InputError("intrinsics", "cx and cy must be finite (pixels)");
  if (k.width <= 0 || k.height <= 0)
    throw scene::InputError("intrinsics", "width and height must be positive (pixels)");
  nlohmann::ordered_json body;
  body["rgb_png"] = Base64Encode(request.rgb_png);
  body["intrinsics"] = {{"fx", k.fx}, {"fy", k.fy},       {"cx", k.cx},
                        {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
  if (!request.depth_png.empty()) {
    if (!(request.depth_scale > 0.0 && std::isfinite(request.depth_scale)))
      throw scene::InputError("depth_scale", "must be positive (metres per depth unit)");
    body["depth_png"] = Base64Encode(request.depth_png);
    body["depth_scale"] = request.depth_scale;
  }
  return body.dump();
}

DetectionFrame RequestDetections(const DetectorRequest& request,
                                 const DetectorServiceOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw scene::InputError("detector", error);
  const Response response = Post(options.url, DetectorRequestJson(request), options);
  const std::string where = "detector service " + options.url;
  if (response.status >= 400 || response.status < 200) {
    throw DetectorServiceError(DetectorServiceError::Kind::kStatus,
                               where + " answered HTTP " + std::to_string(response.status) + ": " +
                                   ServerMessage(response.body));
  }
  try {
    return ParseDetections(response.body, "detector response");
  } catch (const scene::InputError& e) {
    throw DetectorServiceError(DetectorServiceError::Kind::kMalformed,
                               where + " sent an invalid detections document: " + e.what());
  }
}

DetectorServiceSource::DetectorServiceSource(DetectorRequest request,
                                             DetectorServiceOptions options,
                                             DetectionOptions detection)
    : request_(std::move(request)),
      options_(std::move(options)),
      detection_(std::move(detection)) {}

std::string DetectorServiceSource::Describe() const { return "detector service " + options_.url; }

ImportedScene DetectorServiceSource::DoLoad() const {
  const DetectionFrame frame = RequestDetections(request_, options_);
  return SceneFromDetections({&frame, 1}, detection_, Describe());
}

}  // namespace placewise::perception
