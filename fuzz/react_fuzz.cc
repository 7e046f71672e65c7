// The ReAct parser: whatever a model writes becomes an action, a final answer or a format error
// for the next Observation; it never throws.
#include <placewise/agent/react_parser.h>
#include "fuzz/fuzz_support.h"

PLACEWISE_FUZZ_WARM_UP("Thought: look.\nAction: get_object_list\nAction Input: ")

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const placewise::agent::ReActReply reply =
      placewise::agent::ParseReActReply(placewise::fuzz::Text(data, size));
  // An action or a final answer, never both; neither only with a message saying why.
  if (reply.is_action() && reply.is_final()) __builtin_trap();
  if (!reply.is_action() && !reply.is_final() && reply.format_error.empty()) __builtin_trap();
  return 0;
}
