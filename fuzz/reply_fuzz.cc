// The model reply decoders (an OpenAI chat completion, an Ollama chat reply) and the placing
// reasoner's reading of the constraint JSON a model writes: a result, or ModelError / InputError.
#include <placewise/agent/language_model.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/scene/error.h>
#include "agent/http.h"
#include "fuzz/fuzz_support.h"

PLACEWISE_FUZZ_WARM_UP(R"({"choices": [{"message": {"content": "Final Answer: done"}}]})")

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace placewise;
  agent::internal::HttpResponse response;
  response.status = 200;
  response.body = std::string(fuzz::Text(data, size));
  try {
    (void)agent::internal::DecodeOpenAIChat(response, "http://fuzz", {"sk-secret"});
  } catch (const agent::ModelError&) {
  }
  try {
    (void)agent::internal::DecodeOllamaChat(response, "http://fuzz");
  } catch (const agent::ModelError&) {
  }
  try {
    (void)agent::ParseModelConstraints(response.body, fuzz::FruitScene(), "014_lemon");
  } catch (const scene::InputError&) {
  }
  return 0;
}
