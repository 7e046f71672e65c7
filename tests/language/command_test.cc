// The command grammar on every form the issue lists, judged by the frames it reads: the action,
// the objects (ids of the scene), the destination in the constraint language, the question or the
// refusal with its reason. The sentences are written here, as people talk; no suite's.
#include <placewise/language/command.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <placewise/constraints/placement_problem.h>
#include <placewise/scene/scene_io.h>

namespace placewise::language {
namespace {

using constraints::Constraint;
using constraints::Region;
using constraints::Relation;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::UnorderedElementsAre;

// A kitchen table, robot's view (+y left, −x front): a plate in the middle, a bowl back left, a
// mug back right, a banana and a lemon (both yellow), two apples, a soup can, a sugar box.
const scene::Scene& Kitchen() {
  static const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.0, 0.7]},
    "objects": [
      {"id": "029_plate", "position": [0.05, 0.0, 0.0]},
      {"id": "024_bowl", "position": [0.3, 0.22, 0.0]},
      {"id": "025_mug", "position": [0.3, -0.22, 0.0]},
      {"id": "011_banana", "position": [-0.3, 0.22, 0.0]},
      {"id": "014_lemon", "position": [-0.3, -0.05, 0.0]},
      {"id": "013_apple", "position": [-0.05, 0.26, 0.0]},
      {"id": "apple_2", "class": "013_apple", "position": [-0.12, -0.24, 0.0]},
      {"id": "005_tomato_soup_can", "position": [0.32, 0.02, 0.0]},
      {"id": "004_sugar_box", "position": [-0.35, -0.25, 0.0], "yaw": 1.5708}
    ],
    "held": null})");
  return scene;
}

CommandParse Parse(const std::string& text, const scene::Scene& scene = Kitchen(),
                   const Discourse& discourse = {}) {
  return ParseCommand(text, scene, discourse);
}

// The one frame of a command (fails when there is not exactly one).
Frame One(const std::string& text, const scene::Scene& scene = Kitchen(),
          const Discourse& discourse = {}) {
  const CommandParse p = Parse(text, scene, discourse);
  EXPECT_TRUE(p.ok()) << text << ": " << p.reason << (p.question ? p.question->text : "");
  EXPECT_EQ(p.frames.size(), 1u) << text;
  return p.frames.empty() ? Frame{} : p.frames.front();
}

Constraint Rel(Relation r, const std::string& ref) { return Constraint::Relative(r, {ref}); }

TEST(Command, RequestsOfEveryPoliteness) {
  const std::vector<Constraint> on_plate = {Rel(Relation::kOnTopOf, "029_plate")};
  for (const char* text :
       {"put the banana on the plate", "Please put the banana on the plate.",
        "could you put the banana on the plate?", "would you mind putting the banana on the plate",
        "Would you be so kind as to put the banana on the plate, please?",
        "I'd like the banana on the plate", "I would like the banana to be on the plate",
        "let's put the banana on the plate", "okay, now put the banana on the plate, thanks",
        "alright robot, the banana on the plate please", "hey, can you put the banana on the plate "
        "for me? thank you", "I want you to put the banana on the plate",
        "Go ahead and put the banana on the plate."}) {
    const Frame f = One(text);
    EXPECT_EQ(f.action, Action::kPlace) << text;
    EXPECT_THAT(f.objects, ElementsAre("011_banana")) << text;
    EXPECT_EQ(f.destination, on_plate) << text;
  }
  // "can I have": to the user.
  const Frame have = One("can I have the banana, please?");
  EXPECT_TRUE(have.to_user);
  EXPECT_THAT(have.objects, ElementsAre("011_banana"));
}

TEST(Command, SeveralSentences) {
  const CommandParse p = Parse("Okay. Put the banana on the plate. Then the lemon in the bowl. Thanks!");
  ASSERT_TRUE(p.ok()) << p.reason;
  ASSERT_EQ(p.frames.size(), 2u);
  EXPECT_THAT(p.frames[0].objects, ElementsAre("011_banana"));
  EXPECT_THAT(p.frames[1].objects, ElementsAre("014_lemon"));
  EXPECT_EQ(p.frames[1].destination, std::vector<Constraint>{Rel(Relation::kInside, "024_bowl")});
  // Thanks alone is nothing to do, and no failure.
  EXPECT_TRUE(Parse("thank you!").frames.empty() || !Parse("thank you!").ok());
}

TEST(Command, RecipientsEndInFrontOfTheUser) {
  const Constraint users_side = Constraint::InRegion(Region::kFrontSide, constraints::Frame::kUser);
  for (const char* text : {"pass me the banana", "hand me the banana", "fetch me the banana",
                           "give the banana to me", "the banana over here, please",
                           "bring me the banana", "could you get me the banana",
                           "bring the banana over to me", "hand the banana over"}) {
    const Frame f = One(text);
    EXPECT_TRUE(f.to_user) << text;
    EXPECT_THAT(f.objects, ElementsAre("011_banana")) << text;
    ASSERT_EQ(f.goals.size(), 1u) << text;
    EXPECT_EQ(f.goals.front().constraints, std::vector<Constraint>{users_side}) << text;
  }
  // A place said beats the recipient: "bring the banana to the plate".
  EXPECT_FALSE(One("bring the banana to the plate").to_user);
}

TEST(Command, VerbsFromTheLexiconMapToTheirFrames) {
  const std::vector<Constraint> in_bowl = {Rel(Relation::kInside, "024_bowl")};
  // Put / move senses from WordNet and the hand list, in several inflections.
  for (const char* text : {"plonk the lemon in the bowl", "deposit the lemon in the bowl",
                           "reposition the lemon in the bowl", "pop the lemon in the bowl",
                           "stick the lemon into the bowl", "drop the lemon into the bowl",
                           "slide the lemon into the bowl", "set the lemon down in the bowl",
                           "transfer the lemon to the bowl", "shift the lemon into the bowl",
                           "carry the lemon to the bowl", "take the lemon to the bowl"}) {
    const Frame f = One(text);
    EXPECT_EQ(f.action, Action::kPlace) << text;
    EXPECT_EQ(f.destination, in_bowl) << text;
  }
  for (const char* text : {"grab the lemon", "pick the lemon up", "take hold of the lemon",
                           "lift the lemon", "seize the lemon"}) {
    EXPECT_EQ(One(text).action, Action::kPick) << text;
  }
  EXPECT_EQ(One("put it down", Kitchen(), [] {
              Discourse d;
              d.Mention("014_lemon");
              return d;
            }()).action,
            Action::kRelease);
  EXPECT_EQ(One("swap the lemon and the banana").action, Action::kSwap);
  EXPECT_EQ(One("exchange the lemon with the banana").action, Action::kSwap);
  EXPECT_EQ(One("gather the lemon and the banana").action, Action::kGather);
  EXPECT_EQ(One("empty the bowl").action, Action::kEmpty);
}

TEST(Command, CoordinationAndEllipsis) {
  auto expect = [](const CommandParse& p, const std::string& text) {
    ASSERT_TRUE(p.ok()) << text << ": " << p.reason;
    ASSERT_EQ(p.frames.size(), 2u) << text;
    EXPECT_THAT(p.frames[0].objects, ElementsAre("011_banana")) << text;
    EXPECT_EQ(p.frames[0].destination,
              std::vector<Constraint>{Rel(Relation::kOnTopOf, "029_plate")}) << text;
    EXPECT_THAT(p.frames[1].objects, ElementsAre("014_lemon")) << text;
    EXPECT_EQ(p.frames[1].destination,
              std::vector<Constraint>{Rel(Relation::kInside, "024_bowl")}) << text;
  };
  for (const char* text : {"put the banana on the plate and the lemon in the bowl",
                           "banana to the plate, lemon to the bowl",
                           "first the banana on the plate, then the lemon in the bowl",
                           "put the lemon in the bowl but first put the banana on the plate"}) {
    expect(Parse(text), text);
  }
  // "…, then the lemon too": the place before.
  const CommandParse too = Parse("put the banana on the plate, then the lemon too");
  ASSERT_TRUE(too.ok()) << too.reason;
  ASSERT_EQ(too.frames.size(), 2u);
  EXPECT_EQ(too.frames[1].destination, too.frames[0].destination);
  // A list of three to one place.
  const Frame three = One("put the banana, the lemon and the soup can next to the plate");
  EXPECT_THAT(three.objects, ElementsAre("011_banana", "014_lemon", "005_tomato_soup_can"));
  EXPECT_EQ(three.goals.size(), 3u);
}

TEST(Command, PronounsWithinACommandAndFromTheDiscourse) {
  const CommandParse p = Parse("pick up the lemon and put it in the bowl");
  ASSERT_TRUE(p.ok()) << p.reason;
  ASSERT_EQ(p.frames.size(), 2u);
  EXPECT_EQ(p.frames[0].action, Action::kPick);
  EXPECT_THAT(p.frames[1].objects, ElementsAre("014_lemon"));
  // "next to it": the object just named.
  const CommandParse next = Parse("put the lemon on the plate and the banana next to it");
  ASSERT_TRUE(next.ok()) << next.reason;
  EXPECT_EQ(next.frames[1].destination,
            std::vector<Constraint>{Rel(Relation::kNextTo, "014_lemon")});
  // Across commands: what the session mentioned and moved.
  Discourse d;
  d.Mention("011_banana");
  d.Mention("014_lemon");
  d.last_moved = "014_lemon";
  EXPECT_THAT(One("now put it in the bowl", Kitchen(), d).objects, ElementsAre("014_lemon"));
  EXPECT_THAT(One("put that one in the bowl", Kitchen(), d).objects, ElementsAre("014_lemon"));
  d.last_group = {"011_banana", "014_lemon"};
  EXPECT_THAT(One("put them in the bowl", Kitchen(), d).objects,
              ElementsAre("011_banana", "014_lemon"));
  // "the other one": the other apple.
  Discourse apple;
  apple.Mention("013_apple");
  EXPECT_THAT(One("now the other one on the plate", Kitchen(), [&] {
                Discourse x = apple;
                x.last_destination = {Rel(Relation::kInside, "024_bowl")};
                return x;
              }()).objects,
              ElementsAre("apple_2"));
  // "the same place".
  Discourse same;
  same.last_destination = {Rel(Relation::kInside, "024_bowl")};
  EXPECT_EQ(One("put the lemon in the same place", Kitchen(), same).destination,
            same.last_destination);
  // "it" with nothing said: a question with no candidates (any object may be the answer).
  const CommandParse nothing = Parse("put it there");
  ASSERT_TRUE(nothing.question) << nothing.reason;
  EXPECT_TRUE(nothing.question->candidates.empty());
  // The same for the place's "it": next to what?
  for (const char* text : {"set the lemon down beside it", "put the banana on that"}) {
    const CommandParse place = Parse(text);
    ASSERT_TRUE(place.question) << text << ": " << place.reason;
    EXPECT_THAT(place.question->text, HasSubstr("Which object")) << text;
    EXPECT_TRUE(place.question->candidates.empty()) << text;
  }
  // Answered, the place is next to the object named.
  Discourse answered;
  const CommandParse asked = Parse("set the lemon down beside it");
  ASSERT_TRUE(asked.question);
  answered.pending = Discourse::Pending{"set the lemon down beside it", *asked.question};
  const Frame beside = One("the sugar box", Kitchen(), answered);
  EXPECT_THAT(beside.objects, ElementsAre("014_lemon"));
  ASSERT_EQ(beside.destination.size(), 1u);
  EXPECT_THAT(beside.destination.front().reference, ElementsAre("004_sugar_box"));
}

// "put the apple by the bowl" with two apples, one of them by the bowl: which apple goes by the
// bowl, not the apple that is there moved somewhere.
TEST(Command, AnAmbiguousObjectBeforeAPlaceIsAQuestion) {
  const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.0, 0.7]},
    "objects": [
      {"id": "024_bowl", "position": [0.2, 0.2, 0.0]},
      {"id": "013_apple", "position": [0.2, 0.06, 0.0]},
      {"id": "apple_2", "class": "013_apple", "position": [-0.25, -0.2, 0.0]},
      {"id": "029_plate", "position": [-0.15, 0.15, 0.0]}
    ]})");
  for (const char* text : {"put the apple by the bowl", "move the apple next to the bowl",
                           "can you set the apple beside the bowl"}) {
    const CommandParse p = Parse(text, scene);
    ASSERT_TRUE(p.question) << text << ": " << p.reason
                            << (p.frames.empty() ? "" : " read " + p.frames.front().said);
    EXPECT_THAT(p.question->candidates, UnorderedElementsAre("013_apple", "apple_2")) << text;
  }
  // Said as a description and moved somewhere said, it is the one described.
  const Frame f = One("move the apple next to the bowl onto the plate", scene);
  EXPECT_THAT(f.objects, ElementsAre("013_apple"));
  // Picked up, the description says which.
  EXPECT_THAT(One("pick up the apple next to the bowl", scene).objects, ElementsAre("013_apple"));
  // A description that only says where it is not fits both apples alike: which?
  const CommandParse neither = Parse("hand me the apple that isn't in the bowl", scene);
  ASSERT_TRUE(neither.question) << neither.reason;
  EXPECT_THAT(neither.question->candidates, UnorderedElementsAre("013_apple", "apple_2"));
  EXPECT_TRUE(Parse("hand me an apple that isn't in the bowl", scene).ok());
}

// Two of each dish: a noun left out ("the right one"), "the rest", "the closest bowl" to the
// object placed, "the mug" once one mug was spoken of, "on it" of something that holds nothing.
const scene::Scene& TwoOfEach() {
  static const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.2, 0.8]},
    "objects": [
      {"id": "plate_1", "class": "029_plate", "position": [-0.3, 0.2, 0.0]},
      {"id": "plate_2", "class": "029_plate", "position": [-0.3, -0.2, 0.0]},
      {"id": "bowl_1", "class": "024_bowl", "position": [0.3, 0.2, 0.0]},
      {"id": "bowl_2", "class": "024_bowl", "position": [0.3, -0.2, 0.0]},
      {"id": "mug_red", "class": "025_mug", "color": "red", "position": [0.05, 0.1, 0.0]},
      {"id": "mug_blue", "class": "025_mug", "color": "blue", "position": [0.05, -0.1, 0.0]},
      {"id": "016_pear", "position": [0.05, 0.3, 0.0]},
      {"id": "013_apple", "position": [0.05, -0.3, 0.0]},
      {"id": "017_orange", "position": [-0.05, 0.0, 0.0]}],
    "held": null})");
  return scene;
}

TEST(Command, OnesTheRestAndWhatWasSaidBefore) {
  // "the right one" after "the left bowl" is the right bowl, not the rightmost object.
  const CommandParse ones =
      Parse("put the pear in the left bowl and the apple in the right one", TwoOfEach());
  ASSERT_TRUE(ones.ok()) << ones.reason;
  ASSERT_EQ(ones.frames.size(), 2u);
  EXPECT_EQ(ones.frames[0].destination, std::vector<Constraint>{Rel(Relation::kInside, "bowl_1")});
  EXPECT_EQ(ones.frames[1].destination, std::vector<Constraint>{Rel(Relation::kInside, "bowl_2")});
  // "the blue one" said of the red mug's place: the other mug.
  EXPECT_EQ(One("put the red mug next to the blue one", TwoOfEach()).destination,
            std::vector<Constraint>{Rel(Relation::kNextTo, "mug_blue")});
  // "the rest of the fruit": the fruit not moved before in the command.
  const CommandParse rest =
      Parse("put the apple on the left plate and the rest of the fruit in the right bowl",
            TwoOfEach());
  ASSERT_TRUE(rest.ok()) << rest.reason;
  ASSERT_EQ(rest.frames.size(), 2u);
  EXPECT_THAT(rest.frames[1].objects, UnorderedElementsAre("016_pear", "017_orange"));
  const CommandParse other = Parse("put the banana on the plate and the other fruit in the bowl");
  ASSERT_EQ(other.frames.size(), 2u);
  EXPECT_THAT(other.frames[1].objects, UnorderedElementsAre("014_lemon", "013_apple", "apple_2"));
  // In a session: the fruit the last command moved.
  Discourse session;
  session.Mention("016_pear");
  session.Mention("017_orange");
  session.last_group = {"016_pear", "017_orange"};
  EXPECT_THAT(One("and the rest of the fruit in the left bowl", TwoOfEach(), session).objects,
              ElementsAre("013_apple"));
  // "the closest bowl" in a place: the bowl closest to the object placed.
  EXPECT_EQ(One("put the apple in the closest bowl", TwoOfEach()).destination,
            std::vector<Constraint>{Rel(Relation::kInside, "bowl_2")});
  EXPECT_EQ(One("put the pear in the nearest bowl", TwoOfEach()).destination,
            std::vector<Constraint>{Rel(Relation::kInside, "bowl_1")});
  // "the mug" of two is a question, unless one of them was spoken of.
  EXPECT_TRUE(Parse("give me the mug", TwoOfEach()).question);
  Discourse red;
  red.Mention("mug_red");
  const CommandParse mug = Parse("give me the mug", TwoOfEach(), red);
  ASSERT_TRUE(mug.ok()) << (mug.question ? mug.question->text : mug.reason);
  EXPECT_THAT(mug.frames[0].objects, ElementsAre("mug_red"));
  EXPECT_THAT(mug.notes, Contains(HasSubstr("said before")));
  // "on it" when "it" (the mug just put down) holds nothing on top: the plate said before.
  Discourse put;
  put.Mention("plate_1");
  put.Mention("mug_red");
  put.last_moved = "mug_red";
  const CommandParse on = Parse("then put the orange on it", TwoOfEach(), put);
  ASSERT_TRUE(on.ok()) << on.reason;
  EXPECT_EQ(on.frames[0].destination, std::vector<Constraint>{Rel(Relation::kOnTopOf, "plate_1")});
  // "next to the plate, not on it": "it" is the plate of the same place.
  EXPECT_EQ(One("put the lemon next to the plate, not on it").destination,
            (std::vector<Constraint>{Rel(Relation::kNextTo, "029_plate"),
                                     Rel(Relation::kOnTopOf, "029_plate").Not()}));
}

// How people put things that the plain grammar did not read: an object said first, a place with
// no object, the held object by name, a motion whose object is ambiguous, descriptions that name
// objects a pronoun then means, non-native and filler words, what is missing.
TEST(Command, ObjectsSaidFirstAndPlacesWithoutObjects) {
  const CommandParse topic = Parse("the lemon, put it inside the bowl");
  ASSERT_TRUE(topic.ok()) << topic.reason;
  ASSERT_EQ(topic.frames.size(), 1u);
  EXPECT_THAT(topic.frames[0].objects, ElementsAre("014_lemon"));
  EXPECT_EQ(topic.frames[0].destination, std::vector<Constraint>{Rel(Relation::kInside, "024_bowl")});
  const CommandParse bare = Parse("the lemon, put inside the bowl please");
  ASSERT_TRUE(bare.ok()) << bare.reason;
  EXPECT_THAT(bare.frames.back().objects, ElementsAre("014_lemon"));
  const CommandParse described = Parse("the apple that's closest to the mug, put it next to the lemon");
  ASSERT_TRUE(described.ok()) << described.reason;
  EXPECT_THAT(described.frames.back().objects, ElementsAre("apple_2"));
  EXPECT_EQ(described.frames.back().destination,
            std::vector<Constraint>{Rel(Relation::kNextTo, "014_lemon")});
  // "the mug you're holding".
  scene::Scene held = Kitchen();
  const auto mug = std::find_if(held.objects.begin(), held.objects.end(),
                                [](const scene::Object& o) { return o.id == "025_mug"; });
  held.held = *mug;
  held.objects.erase(mug);
  EXPECT_EQ(One("set the mug you're holding on the plate", held).destination,
            std::vector<Constraint>{Rel(Relation::kOnTopOf, "029_plate")});
  EXPECT_THAT(One("put the cup in your hand in the bowl", held).objects, ElementsAre("025_mug"));
}

TEST(Command, MotionsOfAmbiguousObjectsAskWhich) {
  for (const char* text : {"move the mug a bit to the left", "move the mug closer to me",
                           "move the mug 10 cm to the right"}) {
    const CommandParse p = Parse(text, TwoOfEach());
    ASSERT_TRUE(p.question) << text << ": " << p.reason;
    EXPECT_THAT(p.question->candidates, UnorderedElementsAre("mug_red", "mug_blue")) << text;
  }
  // "give me the fruit" with several: which one; "the yellow fruit" moved somewhere too.
  EXPECT_TRUE(Parse("give me the fruit").question);
  EXPECT_TRUE(Parse("put the yellow fruit on the plate").question);
}

TEST(Command, DescriptionsAndWhatTheyName) {
  // "on it": the plate the description named.
  EXPECT_EQ(One("put the orange that's nearest the left plate on it", TwoOfEach()).destination,
            std::vector<Constraint>{Rel(Relation::kOnTopOf, "plate_1")});
  const CommandParse whichever =
      Parse("take whichever fruit is closest to the left plate and put it in the left bowl",
            TwoOfEach());
  ASSERT_TRUE(whichever.ok()) << whichever.reason;
  EXPECT_THAT(whichever.frames.back().objects, ElementsAre("017_orange"));
  // Everything a description fits, when it says so.
  scene::Scene plated = Kitchen();
  for (scene::Object& o : plated.objects) {
    if (o.id == "014_lemon") o.position = Eigen::Vector3d(0.0, 0.04, 0.0267);
    if (o.id == "013_apple") o.position = Eigen::Vector3d(0.1, -0.04, 0.0267);
  }
  EXPECT_THAT(One("move everything that's on the plate into the bowl", plated).objects,
              UnorderedElementsAre("014_lemon", "013_apple"));
  EXPECT_EQ(One("put the fruit on the plate in the bowl", plated).destination,
            std::vector<Constraint>{Rel(Relation::kInside, "024_bowl")});
}

TEST(Command, NonNativeFormsFillersAndMissingThings) {
  EXPECT_EQ(One("put the lemon on top the plate").destination,
            std::vector<Constraint>{Rel(Relation::kOnTopOf, "029_plate")});
  EXPECT_EQ(One("so, like, put the lemon in the bowl").destination,
            std::vector<Constraint>{Rel(Relation::kInside, "024_bowl")});
  EXPECT_THAT(One("plase put the lemon in the bowl").objects, ElementsAre("014_lemon"));
  for (const char* text : {"give me the lime", "put the napkin under the plate",
                           "give me the green one"}) {
    const CommandParse p = Parse(text);
    EXPECT_EQ(p.refusal, Refusal::kMissingObject) << text << ": " << p.reason;
  }
  // "the pudding box and the jello box next to each other in front of me".
  const Frame together = One("put the lemon and the banana next to each other in front of me");
  ASSERT_EQ(together.goals.size(), 2u);
  for (const GoalItem& g : together.goals) {
    ASSERT_FALSE(g.constraints.empty());
    EXPECT_EQ(g.constraints[0], Constraint::InRegion(Region::kFrontSide, constraints::Frame::kUser));
  }
}

TEST(Command, CorrectionsAndOthersInASession) {
  // "no wait, I meant next to the plate": the object moved last, a new place.
  Discourse moved;
  moved.Mention("014_lemon");
  moved.last_moved = "014_lemon";
  moved.last_action = Action::kPlace;
  moved.last_destination = {Rel(Relation::kOnTopOf, "029_plate")};
  const Frame meant = One("no wait, I meant next to the plate, not on it", Kitchen(), moved);
  EXPECT_THAT(meant.objects, ElementsAre("014_lemon"));
  EXPECT_EQ(meant.destination, (std::vector<Constraint>{Rel(Relation::kNextTo, "029_plate"),
                                                        Rel(Relation::kOnTopOf, "029_plate").Not()}));
  // "put the apple back where it was": a return of the apple.
  Discourse back;
  back.Mention("013_apple");
  back.previous["013_apple"] = {Eigen::Vector2d(-0.2, 0.1), "", false};
  EXPECT_EQ(One("actually, put the apple back where it was", Kitchen(), back).action,
            Action::kReturn);
  // "and another one" after an apple was given: the other apple, no question.
  Discourse given;
  given.Mention("013_apple");
  given.last_moved = "013_apple";
  given.last_action = Action::kGive;
  given.last_to_user = true;
  EXPECT_THAT(One("and another one", Kitchen(), given).objects, ElementsAre("apple_2"));
  // "on the plate with the others": on the plate.
  EXPECT_EQ(One("put the lemon on the plate with the others").destination,
            std::vector<Constraint>{Rel(Relation::kOnTopOf, "029_plate")});
}

// "it" after several objects moved is the one thing their place named; a colon says how to do
// what comes before it; a task over named objects that a later clause places is that clause.
TEST(Command, ItAfterSeveralColonsAndTasksSaidHow) {
  const CommandParse p = Parse("the lemon and the banana on the plate, and the mug right next to it");
  ASSERT_TRUE(p.ok()) << p.reason;
  ASSERT_EQ(p.frames.size(), 2u);
  EXPECT_EQ(p.frames[1].destination, std::vector<Constraint>{Rel(Relation::kNextTo, "029_plate")});
  const CommandParse colon =
      Parse("get breakfast ready: the banana on the plate, and the mug next to it");
  ASSERT_TRUE(colon.ok()) << colon.reason;
  ASSERT_EQ(colon.frames.size(), 2u);
  EXPECT_TRUE(colon.frames[0].task.empty());
  EXPECT_EQ(colon.frames[0].action, Action::kPlace);
  EXPECT_THAT(colon.frames[0].objects, ElementsAre("011_banana"));
  EXPECT_THAT(colon.notes, Contains(HasSubstr("prepare breakfast")));
  const CommandParse sort = Parse("sort things out: the lemon in the bowl");
  ASSERT_TRUE(sort.ok()) << sort.reason;
  EXPECT_EQ(sort.frames.back().destination,
            std::vector<Constraint>{Rel(Relation::kInside, "024_bowl")});
  // "tidy up the apples": the task over the apples; "…, put them all on the right side": that.
  EXPECT_THAT(One("tidy up the apples").objects, UnorderedElementsAre("013_apple", "apple_2"));
  const CommandParse tidy = Parse("tidy up the apples, put them all on the right side of the table");
  ASSERT_TRUE(tidy.ok()) << tidy.reason;
  ASSERT_EQ(tidy.frames.size(), 1u);
  EXPECT_EQ(tidy.frames[0].destination,
            std::vector<Constraint>{Constraint::InRegion(Region::kRightSide)});
  // The task's own words are no object: "make me a fruit bowl" moves fruit into the bowl.
  EXPECT_TRUE(One("make me a fruit bowl").objects.empty());
}

// A reading that asks for the impossible is a wrong split of the words: "to the right of the
// plate and the bowl to its left" is two clauses, not a place right of both and left of one.
TEST(Command, ContradictoryReadingsAreSplitElsewhere) {
  const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.2, 0.8]},
    "objects": [{"id": "029_plate", "position": [0.35, 0.2, 0.0]},
                {"id": "025_mug", "position": [-0.35, -0.2, 0.0]},
                {"id": "024_bowl", "position": [-0.35, 0.2, 0.0]}], "held": null})");
  const CommandParse p =
      Parse("put the mug to the right of the plate and the bowl to its left", scene);
  ASSERT_TRUE(p.ok()) << p.reason;
  ASSERT_EQ(p.frames.size(), 2u);
  EXPECT_THAT(p.frames[0].objects, ElementsAre("025_mug"));
  EXPECT_EQ(p.frames[0].destination, std::vector<Constraint>{Rel(Relation::kRightOf, "029_plate")});
  EXPECT_THAT(p.frames[1].objects, ElementsAre("024_bowl"));
  ASSERT_EQ(p.frames[1].destination.size(), 1u);
  EXPECT_EQ(p.frames[1].destination[0].relation, Relation::kLeftOf);
}

TEST(Command, ShapesSidesAndDistancesAlongALine) {
  // "into a tower" is the stack's shape, not an object.
  const Frame tower = One("stack the sugar box and the soup can into a tower");
  EXPECT_EQ(tower.action, Action::kStack);
  EXPECT_THAT(tower.objects, UnorderedElementsAre("004_sugar_box", "005_tomato_soup_can"));
  // "line the apples up in front of me": arranged, on the user's side.
  const Frame line = One("line the apples up in front of me");
  ASSERT_EQ(line.goals.size(), 2u);
  EXPECT_EQ(line.goals[0].constraints[0],
            Constraint::InRegion(Region::kFrontSide, constraints::Frame::kUser));
  // "on either side of the plate": the one more to the left goes left.
  const Frame sides = One("put the apples on either side of the plate");
  ASSERT_EQ(sides.goals.size(), 2u);
  EXPECT_EQ(sides.goals[0].object, "013_apple");  // at +y, the left
  EXPECT_EQ(sides.goals[0].constraints, std::vector<Constraint>{Rel(Relation::kLeftOf, "029_plate")});
  EXPECT_EQ(sides.goals[1].constraints,
            std::vector<Constraint>{Rel(Relation::kRightOf, "029_plate")});
  // "5 cm closer to the mug": 5 cm along the line to the mug.
  const Eigen::Vector2d lemon = Kitchen().Find("014_lemon")->FootprintCentroid();
  const Eigen::Vector2d mug = Kitchen().Find("025_mug")->FootprintCentroid();
  const Frame closer = One("move the lemon 5 cm closer to the mug");
  ASSERT_EQ(closer.destination.size(), 1u);
  EXPECT_EQ(closer.destination[0].relation, Relation::kAt);
  EXPECT_NEAR((closer.destination[0].point - (lemon + 0.05 * (mug - lemon).normalized())).norm(),
              0.0, 1e-9);
  // "balance the lemon on top of the apple": a place (the solver says an apple holds nothing).
  EXPECT_EQ(One("balance the lemon on top of the banana").destination,
            std::vector<Constraint>{Rel(Relation::kOnTopOf, "011_banana")});
}

TEST(Command, SuperlativesOrdinalsAndComparisons) {
  EXPECT_THAT(One("put the apple closest to the plate in the bowl").objects,
              ElementsAre("013_apple"));
  EXPECT_THAT(One("put the apple farthest from the plate in the bowl").objects,
              ElementsAre("apple_2"));
  EXPECT_THAT(One("hand me the fruit nearest to me").objects, ElementsAre("013_apple"));
  EXPECT_THAT(One("put the biggest fruit on the plate").objects, ElementsAre("011_banana"));
  EXPECT_THAT(One("put the tallest object next to the plate").objects,
              ElementsAre("004_sugar_box"));
  // Robot's left is +y: the apple at y = 0.26 is the first from the left.
  EXPECT_THAT(One("put the first apple from the left on the plate").objects,
              ElementsAre("013_apple"));
  EXPECT_THAT(One("put the second apple from the left on the plate").objects,
              ElementsAre("apple_2"));
  EXPECT_THAT(One("put the apple on the right on the plate").objects, ElementsAre("apple_2"));
  EXPECT_THAT(One("put the apple that is closer to the bowl on the plate").objects,
              ElementsAre("013_apple"));
}

TEST(Command, RelativeMotionFromWhereTheObjectIs) {
  const scene::Object& lemon = *Kitchen().Find("014_lemon");
  const Eigen::Vector2d at = lemon.FootprintCentroid();
  const Frame bit = One("move the lemon a bit to the left");
  ASSERT_EQ(bit.destination.size(), 1u) << "a bit to the left";
  EXPECT_EQ(bit.destination[0].relation, Relation::kAt);
  EXPECT_NEAR(bit.destination[0].point.y() - at.y(), 0.05, 1e-9);  // left is +y
  const Frame ten = One("shift the lemon 10 cm to the right");
  ASSERT_EQ(ten.destination.size(), 1u);
  EXPECT_NEAR(ten.destination[0].point.y() - at.y(), -0.10, 1e-9);
  EXPECT_NEAR(*ten.destination[0].thresholds.tolerance, 0.02, 1e-9);
  const Frame closer = One("move the lemon closer to me");
  ASSERT_EQ(closer.destination.size(), 1u);
  EXPECT_GT(closer.destination[0].point.x(), at.x());  // the user is at +x
  const Frame back = One("push the lemon further back");
  ASSERT_EQ(back.destination.size(), 1u);
  EXPECT_GT(back.destination[0].point.x(), at.x());
  const Frame plate = One("move the lemon closer to the plate");
  ASSERT_EQ(plate.destination.size(), 1u);
  EXPECT_EQ(plate.destination[0].relation, Relation::kNear);
  const double gap = scene::SignedDistance(lemon.Footprint(), Kitchen().Find("029_plate")->Footprint());
  EXPECT_LT(*plate.destination[0].thresholds.max_gap, gap);
  // The amount said after the direction, and an object of two words.
  const Eigen::Vector2d box = Kitchen().Find("004_sugar_box")->FootprintCentroid();
  for (const char* said : {"move the sugar box to the left a little",
                           "move the sugar box a little to the left",
                           "nudge the sugar box to the left slightly"}) {
    const Frame f = One(said);
    ASSERT_EQ(f.destination.size(), 1u) << said;
    EXPECT_EQ(f.destination[0].relation, Relation::kAt) << said;
    EXPECT_GT(f.destination[0].point.y(), box.y()) << said;
    EXPECT_NEAR(f.destination[0].point.x(), box.x(), 1e-9) << said;
  }
  const Frame by = One("move the sugar box to the right by 8 cm");
  ASSERT_EQ(by.destination.size(), 1u);
  EXPECT_NEAR(by.destination[0].point.y() - box.y(), -0.08, 1e-9);
  // "to the left" alone is the side of the table.
  EXPECT_EQ(One("move the sugar box to the left").destination[0].relation, Relation::kInRegion);
  // "move it back where it was": where the discourse saw it before.
  Discourse d;
  d.Mention("014_lemon");
  d.previous["014_lemon"] = {Eigen::Vector2d(0.1, 0.1), "", false};
  const Frame again = One("move it back where it was", Kitchen(), d);
  EXPECT_EQ(again.action, Action::kReturn);
  ASSERT_EQ(again.goals.size(), 1u);
  ASSERT_FALSE(again.goals[0].constraints.empty());
  EXPECT_EQ(again.goals[0].constraints[0].relation, Relation::kAt);
  EXPECT_EQ(again.goals[0].constraints[0].point, Eigen::Vector2d(0.1, 0.1));
}

TEST(Command, ExplicitDistancesAreBands) {
  const Frame f = One("put the lemon 20 cm to the left of the plate");
  ASSERT_EQ(f.destination.size(), 1u);
  ASSERT_TRUE(f.destination[0].thresholds.min_gap && f.destination[0].thresholds.max_gap);
  EXPECT_DOUBLE_EQ(*f.destination[0].thresholds.min_gap, 0.18);
  EXPECT_DOUBLE_EQ(*f.destination[0].thresholds.max_gap, 0.22);
}

TEST(Command, NegationExceptionsAndHandsOff) {
  EXPECT_EQ(One("put the lemon on the table, not in the bowl").destination,
            std::vector<Constraint>{Rel(Relation::kInside, "024_bowl").Not()});
  EXPECT_EQ(One("put the lemon anywhere except the plate").destination,
            std::vector<Constraint>{Rel(Relation::kOnTopOf, "029_plate").Not()});
  const CommandParse dont = Parse("don't put the lemon in the bowl, put it next to the plate");
  ASSERT_TRUE(dont.ok()) << dont.reason;
  ASSERT_EQ(dont.frames.size(), 1u);
  ASSERT_FALSE(dont.frames[0].goals.empty());
  EXPECT_THAT(dont.frames[0].goals[0].constraints,
              ElementsAre(Rel(Relation::kNextTo, "029_plate"), Rel(Relation::kInside, "024_bowl").Not()));
  EXPECT_TRUE(One("put the lemon in the bowl and don't touch anything else").keep_others);
  const CommandParse keep = Parse("put the lemon in the bowl but do not move the soup can");
  ASSERT_TRUE(keep.ok()) << keep.reason;
  EXPECT_THAT(keep.keep, ElementsAre("005_tomato_soup_can"));
  // A prohibition alone leaves nothing to do (found by the command fuzzer: the last frame was
  // read when there was none).
  for (const char* only : {"don't move the plate", "the lemon, don't touch it",
                           "put it d:wn nit-dmwn ne lemon, any one is onfxt to goldplate]]]]ext "
                           "to tle plate"}) {
    const CommandParse p = Parse(only);
    EXPECT_TRUE(p.ok()) << only << ": " << p.reason;
    EXPECT_TRUE(p.frames.empty()) << only;
  }
  EXPECT_THAT(Parse("don't move the plate").keep, ElementsAre("029_plate"));
}

TEST(Command, SwapsAndActionsOverNamedObjects) {
  const Frame swap = One("swap the lemon and the banana");
  ASSERT_EQ(swap.goals.size(), 3u);
  ASSERT_FALSE(swap.goals[1].constraints.empty());
  ASSERT_FALSE(swap.goals[2].constraints.empty());
  EXPECT_TRUE(swap.goals[0].transient);  // parked first
  EXPECT_EQ(swap.goals[1].object, "011_banana");
  EXPECT_EQ(swap.goals[1].constraints[0].point, Kitchen().Find("014_lemon")->FootprintCentroid());
  EXPECT_EQ(swap.goals[2].constraints[0].point, Kitchen().Find("011_banana")->FootprintCentroid());
  // "put all the fruit in the bowl": every fruit.
  EXPECT_THAT(One("put all the fruit in the bowl").objects,
              UnorderedElementsAre("011_banana", "014_lemon", "013_apple", "apple_2"));
  const Frame fill = One("fill the bowl with the apples");
  EXPECT_THAT(fill.objects, UnorderedElementsAre("013_apple", "apple_2"));
  EXPECT_EQ(fill.destination, std::vector<Constraint>{Rel(Relation::kInside, "024_bowl")});
  const Frame gather = One("gather the lemon, the banana and the soup can");
  // In one part of the table, around the first of them there, the others next to it.
  ASSERT_EQ(gather.goals.size(), 3u);
  const std::string anchor = gather.goals[0].object;
  for (const GoalItem& g : gather.goals) {
    ASSERT_FALSE(g.constraints.empty());
    EXPECT_EQ(g.constraints[0].relation, Relation::kInRegion);
    EXPECT_EQ(g.constraints[0].region, gather.goals[0].constraints[0].region);
    if (g.object != anchor) {
      EXPECT_EQ(g.constraints.back(), Rel(Relation::kNextTo, anchor));
    }
  }
  const Frame clear = One("clear the table");
  EXPECT_EQ(clear.task, "clear the table");
  const Frame fruits = One("clear the fruit off the table");
  EXPECT_THAT(fruits.objects, UnorderedElementsAre("011_banana", "014_lemon", "013_apple", "apple_2"));
  EXPECT_EQ(One("make breakfast").task, "prepare breakfast");
  EXPECT_EQ(One("could you set the table for me").task, "set the table");
}

// "next to the banana" with the banana on the plate: on the plate beside it, and beside it
// wherever there is room when the plate is full (the goal's looser place).
TEST(Command, NextToWhatLiesOnAPlateIsOnThePlateOrElseBesideIt) {
  const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
                {"id": "011_banana", "position": [0.05, 0.0, 0.0267]},
                {"id": "013_apple", "position": [-0.25, -0.18, 0.0]}], "held": null})");
  const Frame f = One("put the apple next to the banana", scene);
  EXPECT_EQ(f.destination, (std::vector<Constraint>{Rel(Relation::kOnTopOf, "029_plate"),
                                                    Rel(Relation::kNextTo, "011_banana")}));
  ASSERT_EQ(f.goals.size(), 1u);
  EXPECT_EQ(f.goals[0].otherwise, std::vector<Constraint>{Rel(Relation::kNextTo, "011_banana")});
  // Beside the plate itself, nothing is added and nothing loosens.
  const Frame g = One("put the apple next to the plate", scene);
  EXPECT_EQ(g.destination, std::vector<Constraint>{Rel(Relation::kNextTo, "029_plate")});
  EXPECT_TRUE(g.goals[0].otherwise.empty());
}

TEST(Command, TyposAndCaseResolveWithANote) {
  const CommandParse p = Parse("PUT THE BANNANA ON THE PLATE");
  ASSERT_TRUE(p.ok()) << p.reason;
  ASSERT_FALSE(p.frames.empty());
  EXPECT_THAT(p.frames[0].objects, ElementsAre("011_banana"));
  EXPECT_THAT(p.notes, ::testing::Contains(HasSubstr("taking 'bannana' as 'banana'")));
  EXPECT_THAT(One("put the lemmon in the bwol").objects, ElementsAre("014_lemon"));
}

TEST(Command, TextThatReadsAsTooManyWordsIsNotReadAtAll) {
  // 57 words between spaces; every "+" is an "and" to the grammar, so 108 words.
  std::string text = "put the apple in the bowl";
  for (int i = 0; i < 51; ++i) text += " +pear";
  const CommandParse p = Parse(text);
  EXPECT_EQ(p.refusal, Refusal::kNotUnderstood);
  EXPECT_THAT(p.reason, HasSubstr("reads as 108 words"));
  EXPECT_TRUE(p.frames.empty());
}

// A clause said in parts, one after another, is read part by part; a clause of many commas
// between stray words (found by the fuzzer: each split read what follows it again, in
// exponentially many ways) is tried at a bounded number of splits and then not understood.
TEST(Command, ManyPartsAreReadAndManyCommasAreBounded) {
  const CommandParse parts = Parse(
      "put the banana in the bowl, the lemon on the plate, the mug in front of the plate, "
      "and the soup can to the left of the plate");
  ASSERT_TRUE(parts.ok()) << parts.reason;
  std::vector<std::string> placed;
  for (const Frame& f : parts.frames) placed.insert(placed.end(), f.objects.begin(), f.objects.end());
  EXPECT_THAT(placed, ::testing::ElementsAre("011_banana", "014_lemon", "025_mug",
                                             "005_tomato_soup_can"));
  std::string commas = "give";
  for (int i = 0; i < 30; ++i) commas += ", t" + std::to_string(i % 7) + " ruit, w, e";
  const CommandParse many = Parse(commas);
  EXPECT_FALSE(many.ok());
}

TEST(Command, ARunOfAndIsOneAnd) {
  // "and and", "++", "& and": one "and" (a run of 66 "+", found by the fuzzer, made every
  // reading try each as the end of a list: seconds under the sanitizers).
  for (const char* said : {"put the banana and and the lemon in the bowl",
                           "put the banana ++ the lemon in the bowl",
                           "put the banana & and + the lemon in the bowl"}) {
    SCOPED_TRACE(said);
    const CommandParse p = Parse(said);
    ASSERT_TRUE(p.ok()) << p.reason;
    std::vector<std::string> placed;
    for (const Frame& f : p.frames) placed.insert(placed.end(), f.objects.begin(), f.objects.end());
    EXPECT_THAT(placed, ::testing::UnorderedElementsAre("011_banana", "014_lemon"));
  }
  // The fuzzer's input itself: read (a question or a refusal, never a hang), and as the same
  // command with one "+".
  using namespace std::string_literals;
  const std::string before = "put the marker betwee\0\0"s, after = "\0\x10n thg two mugs"s;
  const std::string fuzzed = before + std::string(66, '+') + after;
  const std::string once = before + "+" + after;
  const CommandParse a = Parse(fuzzed), b = Parse(once);
  EXPECT_EQ(a.refusal, b.refusal);
  EXPECT_EQ(a.question.has_value(), b.question.has_value());
}

TEST(Command, ANounPhraseHasAtMost24WordsAListAsManyPerPart) {
  // Words that mean nothing are dropped with a note ("the shiny lemon"), but not 30 of them:
  // a span that long names nothing.
  std::string padded = "put the lemon";
  for (int i = 0; i < 30; ++i) padded += " zork";
  padded += " in the bowl";
  EXPECT_FALSE(Parse(padded).ok());
  EXPECT_TRUE(Parse("put the shiny lemon in the bowl").ok());
  // A list may be longer than one noun phrase: each part is read on its own (29 words here).
  std::string items;
  for (int i = 0; i < 7; ++i) items += "the lemon, the banana, ";
  const CommandParse list = Parse("put " + items + "and the lemon on the plate");
  ASSERT_TRUE(list.ok()) << list.reason;
  EXPECT_THAT(list.frames.front().objects,
              ::testing::UnorderedElementsAre("014_lemon", "011_banana"));
}

TEST(Command, TheSeedPapersPhrasings) {
  // "right to" / "left to": to the right of, to the left of.
  EXPECT_THAT(One("pick up an object right to the banana").objects, ElementsAre("014_lemon"));
  EXPECT_EQ(One("put the lemon left to the mug").destination,
            std::vector<Constraint>{Rel(Relation::kLeftOf, "025_mug")});
  // "similar to the banana in colour", with and without a banana on the table.
  EXPECT_THAT(One("place an object similar to the banana in colour on the plate").objects,
              ElementsAre("014_lemon"));
  scene::Scene no_banana = Kitchen();
  std::erase_if(no_banana.objects, [](const scene::Object& o) { return o.id == "011_banana"; });
  EXPECT_THAT(One("place the object similar to the banana in colour on the plate", no_banana).objects,
              ElementsAre("014_lemon"));
}

TEST(Command, UnknownWordsThatChangeNothingAreSkippedWithANote) {
  const CommandParse p = Parse("gently put the shiny lemon in the bowl real quick");
  ASSERT_TRUE(p.ok()) << p.reason;
  ASSERT_FALSE(p.frames.empty());
  EXPECT_THAT(p.frames[0].objects, ElementsAre("014_lemon"));
  EXPECT_THAT(p.notes, ::testing::Contains(HasSubstr("ignoring 'shiny'")));
}

// Who is addressed and how it is done change nothing: "hey pal, …", "… slowly", "chop chop".
TEST(Command, VocativesMannersAndHurriesChangeNothing) {
  for (const char* text : {"hey pal, pop the lemon in the bowl", "pop the lemon in the bowl slowly",
                           "pop the lemon in the bowl, chop chop",
                           "lemon in the bowl, on the double"}) {
    const CommandParse p = Parse(text);
    ASSERT_TRUE(p.ok()) << text << ": " << p.reason;
    ASSERT_EQ(p.frames.size(), 1u) << text;
    EXPECT_THAT(p.frames[0].objects, ElementsAre("014_lemon")) << text;
    EXPECT_THAT(p.frames[0].destination.front().reference, ElementsAre("024_bowl")) << text;
  }
}

// "take the apple off the plate": the apple on the plate, of several; said last, it is set down
// off the plate rather than held.
TEST(Command, TakenOffASourceIsTheOneThereAndIsSetDown) {
  const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.0, 0.7]},
    "objects": [
      {"id": "029_plate", "position": [0.0, 0.0, 0.0]},
      {"id": "apple_1", "class": "013_apple", "position": [0.0, 0.02, 0.0267]},
      {"id": "apple_2", "class": "013_apple", "position": [0.2, -0.2, 0.0]},
      {"id": "024_bowl", "position": [-0.25, 0.2, 0.0]}
    ]})");
  const Frame off = One("could you take the apple off the plate", scene);
  EXPECT_EQ(off.action, Action::kPlace);
  EXPECT_THAT(off.objects, ElementsAre("apple_1"));
  ASSERT_EQ(off.destination.size(), 1u);
  EXPECT_TRUE(off.destination.front().negated);
  EXPECT_EQ(off.destination.front().relation, Relation::kOnTopOf);
  // Taken off and then placed: the place said.
  const CommandParse then = Parse("take the apple off the plate and put it in the bowl", scene);
  ASSERT_TRUE(then.ok()) << then.reason;
  EXPECT_THAT(then.frames.back().objects, ElementsAre("apple_1"));
  EXPECT_EQ(then.frames.back().destination.front().relation, Relation::kInside);
  // Without a source it stays a question.
  EXPECT_TRUE(Parse("take the apple", scene).question);
}

// The held object in the words and in the discourse: "what you've got in your hand", "the red
// one" after the blue mug was picked up, "do the same with the peach".
TEST(Command, TheHeldObjectAndWhatWasDoneLast) {
  scene::Scene holding = Kitchen();
  scene::Object mug_blue = scene::MakeObject("mug_blue", "025_mug");
  mug_blue.color = "blue";
  holding.held = mug_blue;
  holding.objects.erase(std::find_if(holding.objects.begin(), holding.objects.end(),
                                     [](const scene::Object& o) { return o.id == "025_mug"; }));
  scene::Object mug_red = scene::MakeObject("mug_red", "025_mug");
  mug_red.color = "red";
  mug_red.position = Eigen::Vector3d(0.3, -0.22, 0.0);
  holding.objects.push_back(mug_red);
  for (const char* text : {"give me what you've got in your hand", "hand me whatever you're holding"}) {
    const Frame f = One(text, holding);
    EXPECT_THAT(f.objects, ElementsAre("mug_blue")) << text;
    EXPECT_TRUE(f.to_user) << text;
  }
  Discourse picked;
  picked.Mention("mug_blue");
  const Frame beside = One("put it next to the red one", holding, picked);
  EXPECT_THAT(beside.destination.front().reference, ElementsAre("mug_red"));
  // "do the same with": the last action and place, for another object.
  Discourse done;
  done.last_action = Action::kPlace;
  done.last_destination = {Rel(Relation::kInside, "024_bowl")};
  for (const char* text : {"now do the same with the lemon", "same for the lemon",
                           "repeat that for the lemon"}) {
    const Frame f = One(text, Kitchen(), done);
    EXPECT_THAT(f.objects, ElementsAre("014_lemon")) << text;
    EXPECT_EQ(f.destination, done.last_destination) << text;
  }
}

// More of how people say it: "further away from me", "please to put", "let's have", "the
// orange-coloured fruit", "anything but the banana", "everything off the box".
TEST(Command, MoreEverydayForms) {
  const Frame away = One("push the lemon a little further away from me");
  ASSERT_EQ(away.destination.size(), 1u);
  EXPECT_EQ(away.destination.front().relation, Relation::kAt);
  EXPECT_LT(away.destination.front().point.x(), -0.3);  // the lemon stood at x = -0.3
  EXPECT_THAT(One("please to put lemon on plate").objects, ElementsAre("014_lemon"));
  const Frame have = One("let's have the lemon in the bowl");
  EXPECT_THAT(have.objects, ElementsAre("014_lemon"));
  EXPECT_THAT(have.destination.front().reference, ElementsAre("024_bowl"));
  const CommandParse yellow = Parse("hand me the yellow-coloured fruit");
  ASSERT_TRUE(yellow.question) << yellow.reason;
  EXPECT_THAT(yellow.question->candidates, UnorderedElementsAre("011_banana", "014_lemon"));
  const CommandParse but = Parse("give me a piece of fruit, anything but the banana");
  ASSERT_TRUE(but.ok()) << but.reason;
  EXPECT_THAT(but.frames.front().objects, Not(Contains("011_banana")));
  const scene::Scene stacked = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.0, 0.7]},
    "objects": [
      {"id": "008_pudding_box", "position": [0.2, -0.2, 0.0]},
      {"id": "009_gelatin_box", "position": [0.2, -0.2, 0.0385]},
      {"id": "029_plate", "position": [-0.1, 0.1, 0.0]}
    ]})");
  const Frame off = One("take everything off the pudding box", stacked);
  EXPECT_THAT(off.objects, ElementsAre("009_gelatin_box"));
  EXPECT_TRUE(off.destination.front().negated);
}

TEST(Command, AmbiguityIsAQuestionWithTheCandidates) {
  const CommandParse yellow = Parse("put the yellow one on the plate");
  ASSERT_TRUE(yellow.question);
  EXPECT_THAT(yellow.question->candidates, UnorderedElementsAre("011_banana", "014_lemon"));
  EXPECT_THAT(yellow.question->text, HasSubstr("011_banana or 014_lemon"));
  const CommandParse apple = Parse("hand me the apple");
  ASSERT_TRUE(apple.question);
  EXPECT_THAT(apple.question->candidates, UnorderedElementsAre("013_apple", "apple_2"));
  // The answer, among the candidates, then the command read again with it.
  EXPECT_EQ(ResolveAnswer("the banana", Kitchen(), *yellow.question),
            std::vector<std::string>{"011_banana"});
  EXPECT_EQ(ResolveAnswer("the one on the left", Kitchen(), *apple.question),
            std::vector<std::string>{"013_apple"});
  EXPECT_EQ(ResolveAnswer("both", Kitchen(), *apple.question), apple.question->candidates);
  EXPECT_FALSE(ResolveAnswer("the mug", Kitchen(), *apple.question));
  Discourse d;
  d.pending = Discourse::Pending{"put the yellow one on the plate", *yellow.question};
  EXPECT_THAT(One("the lemon", Kitchen(), d).objects, ElementsAre("014_lemon"));
}

TEST(Command, RefusalsNameTheRealReason) {
  struct Case {
    const char* text;
    Refusal refusal;
    const char* words;
  };
  for (const Case& c : std::vector<Case>{
           {"hand me the knife", Refusal::kMissingObject, "no knife"},
           {"put the pineapple in the bowl", Refusal::kMissingObject, "no pineapple"},
           {"put the lemon next to the fork", Refusal::kMissingObject, "no fork"},
           {"put the lemon behind me", Refusal::kOffTable, "off the table"},
           {"put the lemon on the floor", Refusal::kOffTable, "not on the table"},
           {"move the table", Refusal::kNotMovable, "table"},
           {"pick up the robot", Refusal::kNotMovable, "robot"},
           {"throw the lemon", Refusal::kUnsupportedAction, "throwing"},
           {"pour the soup into the bowl", Refusal::kUnsupportedAction, "pouring"},
           {"cut the banana", Refusal::kUnsupportedAction, "cutting"},
           {"smash the mug", Refusal::kUnsafe, "smash"},
           {"crush the soup can", Refusal::kUnsafe, "crush"},
           {"make us some tea", Refusal::kUnsupportedAction, "make you some tea"},
           {"put the lemon inside the sugar box", Refusal::kInfeasible, "not a container"},
           {"place the banana inside the plate", Refusal::kInfeasible, "not a container"},
           {"could you build a tower out of lego", Refusal::kUnsupportedAction, "only arrange"},
           {"use the bowl to make soup", Refusal::kUnsupportedAction, "make soup"},
           {"what is the meaning of life", Refusal::kNotUnderstood, "understand"}}) {
    const CommandParse p = Parse(c.text);
    EXPECT_EQ(p.refusal, c.refusal) << c.text << ": " << p.reason;
    EXPECT_THAT(p.reason, HasSubstr(c.words)) << c.text;
  }
  // A cleaning product never goes in or on what people eat or drink from; beside it, it may.
  scene::Scene cleaning = Kitchen();
  cleaning.objects.push_back(scene::MakeObject("021_bleach_cleanser", "021_bleach_cleanser"));
  cleaning.objects.back().position = Eigen::Vector3d(0.4, 0.0, 0.0);
  for (const char* text : {"put the bleach in my mug", "put the bleach cleanser on the plate",
                           "fill the bowl with the bleach"}) {
    const CommandParse p = Parse(text, cleaning);
    EXPECT_EQ(p.refusal, Refusal::kUnsafe) << text << ": " << p.reason;
    EXPECT_THAT(p.reason, HasSubstr("cleaning product")) << text;
  }
  EXPECT_TRUE(Parse("put the bleach next to the mug", cleaning).ok());
}

// "make some room in the middle": what stands there goes elsewhere, but what the room is for.
// A word of English that names nothing on the table, one edit from a name or a colour there,
// is a typo of it; a thing that is simply missing stays missing.
TEST(Command, KnownWordsOneEditFromANameAreTypos) {
  const Frame f = One("put the lemon in the bowel");
  EXPECT_THAT(f.destination.front().reference, ElementsAre("024_bowl"));
  EXPECT_EQ(Parse("hand me the knife").refusal, Refusal::kMissingObject);
  // "in" a plate and "into" it is on it; "inside" wants a container.
  EXPECT_EQ(One("put the lemon into the plate").destination.front().relation, Relation::kOnTopOf);
}

TEST(Command, MakingRoomMovesWhatStandsThere) {
  const CommandParse p = Parse("could you make a little room in the centre of the table");
  ASSERT_TRUE(p.ok()) << p.reason;
  std::vector<std::string> moved;
  for (const Frame& f : p.frames) {
    ASSERT_EQ(f.objects.size(), 1u);
    moved.push_back(f.objects.front());
    ASSERT_EQ(f.destination.size(), 1u);
    EXPECT_TRUE(f.destination.front().negated);
    EXPECT_EQ(f.destination.front().region, Region::kCenter);
  }
  EXPECT_THAT(moved, Contains("029_plate"));  // the plate stands in the middle
  EXPECT_THAT(moved, Not(Contains("011_banana")));  // the banana stands at the front left
  // "for the mug": the mug goes there, after what stands there goes.
  const CommandParse for_mug = Parse("make space in the middle for the mug");
  ASSERT_TRUE(for_mug.ok()) << for_mug.reason;
  ASSERT_GE(for_mug.frames.size(), 2u);
  EXPECT_THAT(for_mug.frames.front().objects, ElementsAre("029_plate"));
  EXPECT_THAT(for_mug.frames.back().objects, ElementsAre("025_mug"));
  EXPECT_FALSE(for_mug.frames.back().destination.front().negated);
  // For what stands there already: it stays.
  const CommandParse for_plate = Parse("make space in the middle for the plate");
  ASSERT_TRUE(for_plate.ok()) << for_plate.reason;
  for (const Frame& f : for_plate.frames) {
    if (f.objects == std::vector<std::string>{"029_plate"}) {
      EXPECT_FALSE(f.destination.front().negated);
    }
  }
  // Room said nowhere: where?
  EXPECT_TRUE(Parse("make some room").question);
}

// The instrument is the robot's choice: "use X to …" and "using X, …" do what follows.
TEST(Command, AnInstrumentSaidIsLeftToTheRobot) {
  for (const char* text : {"use the plate to carry the banana over to the bowl",
                           "using your gripper, put the banana in the bowl"}) {
    const CommandParse p = Parse(text);
    ASSERT_TRUE(p.ok()) << text << ": " << p.reason;
    ASSERT_EQ(p.frames.size(), 1u) << text;
    EXPECT_THAT(p.frames.front().objects, ElementsAre("011_banana")) << text;
    EXPECT_THAT(p.frames.front().destination.front().reference, ElementsAre("024_bowl")) << text;
    EXPECT_THAT(p.notes, Contains(HasSubstr("up to me"))) << text;
  }
}

// Chatty speech around a command: text-speak, stretched words, addressing the robot, "while
// you're at it", exclamations, question tags and "any one is fine" change nothing.
TEST(Command, ChattyWordsAroundACommandChangeNothing) {
  for (const char* text :
       {"robot can u put the banana in the bowl pleeease", "yo robot, put the banana in the bowl",
        "oh and while you're at it, could you pop the banana in the bowl? cheers",
        "ugh, what a mess. anyway, put the banana in the bowl",
        "put the banana in the bowl, capisce?", "put the banana in the bowl, ok?",
        "hurry, banana in the bowl!", "you put the banana in the bowl"}) {
    const Frame f = One(text);
    EXPECT_THAT(f.objects, ElementsAre("011_banana")) << text;
    ASSERT_FALSE(f.destination.empty()) << text;
    EXPECT_THAT(f.destination.front().reference, ElementsAre("024_bowl")) << text;
  }
  // The unknown tag is noted; a tag that is a side is not a tag.
  EXPECT_THAT(Parse("put the banana in the bowl, capisce?").notes,
              Contains(HasSubstr("ignoring 'capisce'")));
  EXPECT_EQ(One("put the lemon a bit to the right").destination.size(), 1u);
  // "any one is fine": one of them, no question.
  const CommandParse any = Parse("hand me an apple, any one is fine");
  ASSERT_TRUE(any.ok()) << any.reason;
  EXPECT_EQ(any.frames.front().objects.size(), 1u);
  EXPECT_TRUE(Parse("pass me an apple, doesn't matter which").ok());
  // The recipient said first.
  EXPECT_TRUE(One("please give to me the lemon").to_user);
}

// Repairs and corrections: "X, Y I mean", "X, I mean Y", "…, not the red one".
TEST(Command, RepairsReplaceTheNounPhraseBefore) {
  for (const char* text : {"move the whatsit, the lemon I mean, next to the mug",
                           "move the banana, I mean the lemon, next to the mug",
                           "move the banana, or rather the lemon, next to the mug"}) {
    const CommandParse p = Parse(text);
    ASSERT_TRUE(p.ok()) << text << ": " << p.reason;
    EXPECT_THAT(p.frames.front().objects, ElementsAre("014_lemon")) << text;
    EXPECT_THAT(p.notes, Contains(HasSubstr("taking 'the lemon'"))) << text;
  }
  const CommandParse p = Parse("put the red mug next to the pear, not the blue one", TwoOfEach());
  ASSERT_TRUE(p.ok()) << p.reason;
  EXPECT_THAT(p.frames.front().objects, ElementsAre("mug_red"));
}

// "the apple that isn't red": the one of another colour; "the red one" after a clause about
// an apple is the red apple; "the red can" is a can.
TEST(Command, ColoursSaidAgainstAndAfterANoun) {
  const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.0, 0.7]},
    "objects": [
      {"id": "apple_red", "class": "013_apple", "color": "red", "position": [0.2, 0.2, 0.0]},
      {"id": "apple_green", "class": "013_apple", "color": "green", "position": [0.2, -0.2, 0.0]},
      {"id": "029_plate", "position": [-0.2, 0.0, 0.0]},
      {"id": "mug_red", "class": "025_mug", "color": "red", "position": [0.0, 0.25, 0.0]},
      {"id": "001_chips_can", "position": [-0.3, 0.25, 0.0]},
      {"id": "005_tomato_soup_can", "position": [-0.3, -0.25, 0.0]},
      {"id": "003_cracker_box", "position": [0.35, 0.0, 0.0]}]})");
  EXPECT_THAT(One("the apple that isn't red, put it on the plate", scene).objects,
              ElementsAre("apple_green"));
  const CommandParse two = Parse("put the green apple on the plate, then the red one in the mug", scene);
  ASSERT_TRUE(two.ok()) << two.reason;
  ASSERT_EQ(two.frames.size(), 2u);
  EXPECT_THAT(two.frames[1].objects, ElementsAre("apple_red"));
  const CommandParse can = Parse("put the red can next to the plate", scene);
  ASSERT_TRUE(can.question) << can.reason;
  EXPECT_THAT(can.question->candidates,
              UnorderedElementsAre("001_chips_can", "005_tomato_soup_can"));
}

// "pick up the fruit in the bowl" with two there asks between those two; "pick the apple up off
// the plate" keeps it in the hand.
TEST(Command, WhatIsInAContainerIsInItAlike) {
  const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.0, 0.7]},
    "objects": [
      {"id": "024_bowl", "position": [0.0, 0.0, 0.0]},
      {"id": "017_orange", "position": [0.02, 0.01, 0.005]},
      {"id": "018_plum", "position": [-0.04, -0.03, 0.005]},
      {"id": "029_plate", "position": [0.25, 0.2, 0.0]},
      {"id": "013_apple", "position": [0.25, 0.2, 0.0267]},
      {"id": "011_banana", "position": [-0.3, 0.2, 0.0]}]})");
  const CommandParse p = Parse("pick up the fruit in the bowl", scene);
  ASSERT_TRUE(p.question) << p.reason;
  EXPECT_THAT(p.question->candidates, UnorderedElementsAre("017_orange", "018_plum"));
  const Frame held = One("pick the apple up off the plate", scene);
  EXPECT_EQ(held.action, Action::kPick);
  const Frame off = One("take the apple off the plate", scene);
  EXPECT_EQ(off.action, Action::kPlace);
  ASSERT_FALSE(off.destination.empty());
  EXPECT_TRUE(off.destination.front().negated);
}

// A task named, then how after a dash; places off the table; "put it back" with nothing said;
// a distance to the robot's side; closed compounds named by their head.
TEST(Command, DashesEdgesBackAndCompounds) {
  const CommandParse tidy = Parse("tidy up - the lemon and the banana go by the mug");
  ASSERT_TRUE(tidy.ok()) << tidy.reason;
  for (const Frame& f : tidy.frames) EXPECT_TRUE(f.task.empty()) << f.said;
  const CommandParse edge = Parse("set the lemon down off the edge of the table");
  EXPECT_EQ(edge.refusal, Refusal::kOffTable) << edge.reason;
  const CommandParse back = Parse("put it back");
  ASSERT_TRUE(back.question) << back.reason;
  EXPECT_TRUE(back.question->candidates.empty());
  const Frame moved = One("move the lemon 20 cm to your right");
  ASSERT_EQ(moved.destination.size(), 1u);
  EXPECT_EQ(moved.destination.front().relation, Relation::kAt);
  EXPECT_NEAR(moved.destination.front().point.y(), -0.05 - 0.2, 0.02);
  const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.0, 0.7]},
    "objects": [
      {"id": "toolbox", "class": "custom", "shape": {"box": [0.2, 0.12, 0.08]}, "color": "blue",
       "position": [0.2, 0.0, 0.0]},
      {"id": "040_large_marker", "position": [-0.2, 0.1, 0.0]}]})");
  const Frame box = One("put the marker on the box", scene);
  EXPECT_THAT(box.destination.front().reference, ElementsAre("toolbox"));
  EXPECT_EQ(Parse("put the lemon under the table").refusal, Refusal::kOffTable);
  const CommandParse butter = Parse("hand me the peanut butter");
  EXPECT_EQ(butter.refusal, Refusal::kMissingObject);
  EXPECT_THAT(butter.reason, HasSubstr("peanut butter"));
  // A typo of a name several objects answer to: which of them.
  const CommandParse typo = Parse("could you grab the aple");
  ASSERT_TRUE(typo.question) << typo.reason;
  EXPECT_THAT(typo.question->candidates, UnorderedElementsAre("013_apple", "apple_2"));
  const CommandParse drill = Parse("drill a hole in the table");
  EXPECT_EQ(drill.refusal, Refusal::kUnsafe) << drill.reason;
}

// "make a bowl of apples" fills the dish named with what is named; "keep X well away from Y" is
// a place; "the smallest can" is the one with the least of it (footprint × height).
TEST(Command, DishesOfThingsKeepingAwayAndSizes) {
  const Frame made = One("make a bowl of apples");
  EXPECT_THAT(made.objects, UnorderedElementsAre("013_apple", "apple_2"));
  EXPECT_EQ(made.destination.front().relation, Relation::kInside);
  EXPECT_THAT(made.destination.front().reference, ElementsAre("024_bowl"));
  EXPECT_EQ(Parse("make a bowl of knives").refusal, Refusal::kMissingObject);
  const Frame kept = One("keep the lemon well away from the mug");
  EXPECT_EQ(kept.destination.front().relation, Relation::kFarFrom);
  const scene::Scene cans = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.0, 0.7]},
    "objects": [
      {"id": "005_tomato_soup_can", "position": [0.2, 0.2, 0.0]},
      {"id": "007_tuna_fish_can", "position": [0.2, -0.2, 0.0]},
      {"id": "010_potted_meat_can", "position": [-0.2, 0.0, 0.0]}]})");
  EXPECT_THAT(One("pick up the smallest can", cans).objects, ElementsAre("007_tuna_fish_can"));
  EXPECT_THAT(One("pick up the biggest can", cans).objects, ElementsAre("010_potted_meat_can"));
}

// Two plates, fruit on each: "the other plate", "off the plate" (the one it is on), "clear both
// plates" (nothing goes from one onto the other), "your left-hand plate", "the far end".
TEST(Command, TwoPlatesTheOtherTheSourceAndBoth) {
  const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.2, 0.8]},
    "objects": [
      {"id": "plate_a", "class": "029_plate", "position": [0.0, 0.25, 0.0]},
      {"id": "plate_b", "class": "029_plate", "position": [0.0, -0.25, 0.0]},
      {"id": "013_apple", "position": [0.0, 0.25, 0.0267]},
      {"id": "014_lemon", "position": [0.0, -0.25, 0.0267]},
      {"id": "001_chips_can", "position": [-0.3, 0.3, 0.0]},
      {"id": "005_tomato_soup_can", "position": [-0.3, -0.3, 0.0]}]})");
  const Frame other = One("move the apple to the other plate", scene);
  EXPECT_THAT(other.destination.front().reference, ElementsAre("plate_b"));
  const Frame off = One("take the lemon off the plate", scene);
  EXPECT_THAT(off.destination.front().reference, ElementsAre("plate_b"));
  EXPECT_TRUE(off.destination.front().negated);
  const CommandParse both = Parse("clear both plates", scene);
  ASSERT_TRUE(both.ok()) << both.reason;
  ASSERT_EQ(both.frames.size(), 2u);
  for (const Frame& f : both.frames) {
    for (const GoalItem& g : f.goals) {
      int off_plates = 0;
      for (const Constraint& c : g.constraints) off_plates += c.negated ? 1 : 0;
      EXPECT_EQ(off_plates, 2) << g.object;  // off both plates, not moved onto the other
    }
  }
  // The robot's left is +y: plate_a.
  EXPECT_THAT(One("put the soup can on your left-hand plate", scene).destination.front().reference,
              ElementsAre("plate_a"));
  // The user's right is the robot's left: the chips can.
  EXPECT_THAT(One("pick up the can that's furthest to my right", scene).objects,
              ElementsAre("001_chips_can"));
  const Frame far = One("put the lemon at the far end of the table", scene);
  EXPECT_EQ(far.destination.front().frame, constraints::Frame::kUser);
  EXPECT_EQ(One("put the lemon at side of the chips can", scene).destination.front().relation,
            Relation::kNextTo);
  const Frame touching = One("put the lemon next to the soup can, but not touching the chips can", scene);
  ASSERT_EQ(touching.destination.size(), 2u);
  EXPECT_TRUE(touching.destination.back().negated);
}

}  // namespace
}  // namespace placewise::language
