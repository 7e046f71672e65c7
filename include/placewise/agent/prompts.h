// The prompts and the JSON schema the model policies use: compiled in from prompts/, each
// replaceable by a file of the same name in a folder given at run time (--prompt-dir).
//
//   Prompts prompts = LoadPrompts("");          // the built-in ones
//   Prompts mine = LoadPrompts("my_prompts");   // my_prompts/planner.txt etc. where present
#pragma once

#include <string>

namespace placewise::agent {

struct Prompts {
  std::string planner;  // planner.txt: {tools}, {tool_names}, {input}, {agent_scratchpad}
  std::string placer;   // placer.txt: {scene}, {object}, {where}
  std::string schema;   // constraints.schema.json
};

// Throws scene::InputError when `dir` is given but is not a folder, or a file in it cannot be
// read, or a prompt lacks one of its placeholders.
Prompts LoadPrompts(const std::string& dir);

}  // namespace placewise::agent
