// What a session remembers between commands: what was mentioned and moved, where things stood
// before, the last destination, and a question waiting for its answer. Pronouns ("it", "them",
// "the other one"), "the same place" and "back where it was" are read against it.
//
//   Discourse discourse;
//   discourse.Mention("016_pear");            // "it" is now the pear
//   ParseCommand("now put it in the bowl", scene, discourse);
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/language/lexicon.h>

namespace placewise::language {

// A question to ask instead of guessing.
struct Question {
  std::string text;                     // "Which one do you mean: 011_banana or 014_lemon?"
  std::vector<std::string> candidates;  // ids it offers ([] when it can offer none)
  std::string phrase;                   // the words that need it ("the yellow one")
};

// What a session remembers between commands, and what the last one did.
struct Discourse {
  std::vector<std::string> mentioned;  // ids, most recent last
  std::string last_moved;              // the object acted on last
  std::vector<std::string> last_group; // the objects of the last frame with several ("them")
  // Where objects stood before they were last moved: the centroid of the footprint (table
  // frame), and what they stood on or in ("" for the table).
  struct Place {
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    std::string on;       // a support or container, or "" for the table
    bool inside = false;  // `on` is a container it was in
  };
  std::map<std::string, Place> previous;
  std::vector<constraints::Constraint> last_destination;  // "the same place"
  // What the last command did, for the next one to leave out ("now the lemon too", "and the
  // other one", "no, the orange"): its action, and whether it went to the user (its place is
  // last_destination).
  std::optional<Action> last_action;
  bool last_to_user = false;
  // A question asked and not answered yet: the next command may answer it.
  struct Pending {
    std::string command;
    Question question;
  };
  std::optional<Pending> pending;

  void Mention(const std::string& id);
};

}  // namespace placewise::language
