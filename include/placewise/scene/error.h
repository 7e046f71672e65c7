// Errors for bad input from a user, a file or a model: the message names the field and the fix.
//
//   try { scene = ParseScene(text); }
//   catch (const placewise::scene::InputError& e) { std::cerr << e.what(); }  //
//   "objects[1].position: ..."
#pragma once

#include <stdexcept>
#include <string>

namespace placewise::scene {

class InputError : public std::runtime_error {
 public:
  // `field` is a path into the input ("objects[2].position", "constraints[0].relation"); it may be
  // empty when the problem is the document as a whole.
  InputError(std::string field, const std::string& message)
      : std::runtime_error(field.empty() ? message : field + ": " + message),
        field_(std::move(field)),
        message_(message) {}

  const std::string& field() const { return field_; }
  // The message without the field prefix.
  const std::string& message() const { return message_; }

 private:
  std::string field_;
  std::string message_;
};

}  // namespace placewise::scene
