#include <placewise/agent/react_parser.h>

#include <gtest/gtest.h>

#include <cstddef>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace placewise::agent {
namespace {

constexpr std::string_view kMissingAction = "Invalid Format: Missing 'Action:' after 'Thought:'";
constexpr std::string_view kMissingInput =
    "Invalid Format: Missing 'Action Input:' after 'Action:'";

// Exactly one of: an action, a final answer, a format error.
void ExpectOneOutcome(const ReActReply& r) {
  int outcomes =
      (r.is_action() ? 1 : 0) + (r.is_final() ? 1 : 0) + (r.format_error.empty() ? 0 : 1);
  EXPECT_EQ(outcomes, 1);
}

void ExpectAction(const ReActReply& r, std::string_view tool, std::string_view input) {
  ASSERT_TRUE(r.is_action()) << "format_error: " << r.format_error;
  EXPECT_EQ(*r.action, tool);
  EXPECT_EQ(r.action_input, input);
  EXPECT_FALSE(r.is_final());
  EXPECT_EQ(r.format_error, "");
}

TEST(ParseReActReply, PlainLangChainFormat) {
  ReActReply r = ParseReActReply(
      "Thought: I need to know which objects are on the table before I can pick the banana.\n"
      "Action: get_object_list\n"
      "Action Input: \n");
  ExpectAction(r, "get_object_list", "");
  EXPECT_EQ(r.thought,
            "I need to know which objects are on the table before I can pick the banana.");
  EXPECT_FALSE(r.truncated_observation);

  r = ParseReActReply(
      "Thought: The banana is 011_banana. I will pick it up.\n"
      "Action: pick_object\n"
      "Action Input: 011_banana");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_EQ(r.thought, "The banana is 011_banana. I will pick it up.");
}

TEST(ParseReActReply, OneLineLangChainFormat) {
  ReActReply r = ParseReActReply(
      "Thought: I should pick the apple. Action: pick_object Action Input: 013_apple");
  ExpectAction(r, "pick_object", "013_apple");
  EXPECT_EQ(r.thought, "I should pick the apple.");

  r = ParseReActReply("Action: pick_object, Action Input: \"013_apple\"");
  ExpectAction(r, "pick_object", "013_apple");
}

TEST(ParseReActReply, ReplyStartsWithTheThoughtText) {
  // The prompt ends with "Thought:", so Llama 3 continues with the thought itself.
  ReActReply r = ParseReActReply(
      " The user wants the banana on the plate. First I have to pick up the banana.\n"
      "Action: pick_object\n"
      "Action Input: 011_banana\n");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_EQ(r.thought,
            "The user wants the banana on the plate. First I have to pick up the banana.");
}

TEST(ParseReActReply, MarkdownBoldAndItalicLabels) {
  // GPT-4o style.
  ReActReply r = ParseReActReply(
      "**Thought:** I am holding the banana, so now I can place it on the plate.\n"
      "**Action:** place_object\n"
      "**Action Input:** on the plate\n");
  ExpectAction(r, "place_object", "on the plate");
  EXPECT_EQ(r.thought, "I am holding the banana, so now I can place it on the plate.");

  r = ParseReActReply(
      "**Thought**: I need the object list.\n"
      "**Action**: get_object_list\n"
      "**Action Input**: None needed\n");
  ExpectAction(r, "get_object_list", "None needed");
  EXPECT_EQ(r.thought, "I need the object list.");

  r = ParseReActReply(
      "*Thought*: the mug is 025_mug.\n"
      "*Action*: *pick_object*\n"
      "*Action Input*: *025_mug*\n");
  ExpectAction(r, "pick_object", "025_mug");
  EXPECT_EQ(r.thought, "the mug is 025_mug.");

  r = ParseReActReply("- **Action:** `release_object`\n- **Action Input:** \"\"\n");
  ExpectAction(r, "release_object", "");
}

TEST(ParseReActReply, MarkdownHeaders) {
  // Qwen sometimes formats every label as a header, with or without a colon.
  ReActReply r = ParseReActReply(
      "### Thought\n"
      "The orange has to go into the bowl, and my hand is empty.\n"
      "\n"
      "### Action\n"
      "pick_object\n"
      "\n"
      "### Action Input\n"
      "017_orange\n");
  ExpectAction(r, "pick_object", "017_orange");
  EXPECT_EQ(r.thought, "The orange has to go into the bowl, and my hand is empty.");

  r = ParseReActReply(
      "## Thought: I hold the orange.\n"
      "## Action: place_object\n"
      "## Action Input: in the bowl\n");
  ExpectAction(r, "place_object", "in the bowl");
  EXPECT_EQ(r.thought, "I hold the orange.");
}

TEST(ParseReActReply, CaseVariations) {
  ReActReply r = ParseReActReply(
      "thought: i need the banana\n"
      "action: pick_object\n"
      "action input: 011_banana\n");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_EQ(r.thought, "i need the banana");

  r = ParseReActReply("THOUGHT: Pick it.\nACTION: pick_object\nACTION INPUT: 011_banana\n");
  ExpectAction(r, "pick_object", "011_banana");

  r = ParseReActReply(
      "Thoughts: Pick it.\nAction_Input: x\nAction 1: pick_object\n"
      "Action Input 1: 011_banana\n");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_EQ(r.thought, "Pick it.");
}

TEST(ParseReActReply, LowercaseLabelInsideAThoughtIsText) {
  ReActReply r = ParseReActReply(
      "Thought: My next action: pick the banana. The action input: its id.\n"
      "Action: pick_object\n"
      "Action Input: 011_banana\n");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_EQ(r.thought, "My next action: pick the banana. The action input: its id.");
}

TEST(ParseReActReply, QuotedInputs) {
  ExpectAction(ParseReActReply("Action: pick_object\nAction Input: \"011_banana\"\n"),
               "pick_object", "011_banana");
  ExpectAction(ParseReActReply("Action: pick_object\nAction Input: '011_banana'\n"), "pick_object",
               "011_banana");
  ExpectAction(ParseReActReply("Action: pick_object\nAction Input: `011_banana`\n"), "pick_object",
               "011_banana");
  ExpectAction(ParseReActReply("Action: place_object\nAction Input: \xE2\x80\x9Con the "
                               "plate\xE2\x80\x9D\n"),
               "place_object", "on the plate");
  ExpectAction(ParseReActReply("Action: `pick_object`\nAction Input: `\"011_banana\"`.\n"),
               "pick_object", "011_banana");
  // A quote that does not enclose the whole input stays.
  ExpectAction(ParseReActReply("Action: place_object\nAction Input: to the mug's left\n"),
               "place_object", "to the mug's left");
}

TEST(ParseReActReply, FencedInputs) {
  ReActReply r = ParseReActReply(
      "Thought: Now I place the apple.\n"
      "Action: place_object\n"
      "Action Input:\n"
      "```\n"
      "to the right of the plate\n"
      "```\n");
  ExpectAction(r, "place_object", "to the right of the plate");

  r = ParseReActReply("Action: pick_object\nAction Input: ```011_banana```\n");
  ExpectAction(r, "pick_object", "011_banana");

  r = ParseReActReply(
      "Action: pick_object\n"
      "Action Input:\n"
      "```text\n"
      "011_banana\n"
      "```\n"
      "I will wait for the result.\n");
  ExpectAction(r, "pick_object", "011_banana");
}

TEST(ParseReActReply, WholeReplyInACodeFence) {
  ReActReply r = ParseReActReply(
      "```\n"
      "Thought: I should look at the table first.\n"
      "Action: get_object_list\n"
      "Action Input:\n"
      "```\n");
  ExpectAction(r, "get_object_list", "");
  EXPECT_EQ(r.thought, "I should look at the table first.");

  r = ParseReActReply(
      "```\n"
      "Thought: Pick the banana.\n"
      "Action: pick_object\n"
      "Action Input: 011_banana\n"
      "```");
  ExpectAction(r, "pick_object", "011_banana");
}

TEST(ParseReActReply, ActionInputOnTheNextLine) {
  ReActReply r = ParseReActReply(
      "Thought: I will pick up the lemon.\n"
      "Action: pick_object\n"
      "Action Input:\n"
      "014_lemon\n");
  ExpectAction(r, "pick_object", "014_lemon");

  r = ParseReActReply(
      "**Action:**\n"
      "pick_object\n"
      "\n"
      "**Action Input:**\n"
      "\n"
      "014_lemon\n");
  ExpectAction(r, "pick_object", "014_lemon");
}

TEST(ParseReActReply, MultiLineActionInputRunsToTheNextLabel) {
  ReActReply r = ParseReActReply(
      "Thought: The user wants it beside the plate.\n"
      "Action: place_object\n"
      "Action Input: to the left of the plate,\n"
      "  close to the bowl\n"
      "Thought: this should work\n");
  ExpectAction(r, "place_object", "to the left of the plate,\n  close to the bowl");
  EXPECT_EQ(r.thought, "The user wants it beside the plate.");
}

TEST(ParseReActReply, TrailingWhitespaceAndPeriods) {
  ExpectAction(ParseReActReply("Action: pick_object.  \nAction Input: 011_banana.   \n\n\n"),
               "pick_object", "011_banana");
  ExpectAction(ParseReActReply("Action: place_object\t\nAction Input: to the left of the plate."),
               "place_object", "to the left of the plate");
  ExpectAction(ParseReActReply("Action: get_object_list.\n"), "get_object_list", "");
}

TEST(ParseReActReply, ToolCallFormInTheActionLine) {
  ExpectAction(ParseReActReply("Thought: Pick the banana.\nAction: pick_object(011_banana)\n"),
               "pick_object", "011_banana");
  ExpectAction(ParseReActReply("Action: pick_object[011_banana]\n"), "pick_object", "011_banana");
  ExpectAction(ParseReActReply("Action: pick_object \"banana\"\n"), "pick_object", "banana");
  ExpectAction(ParseReActReply("Action: pick_object(\"011_banana\")\n"), "pick_object",
               "011_banana");
  ExpectAction(ParseReActReply("Action: pick_object(object=\"011_banana\")\n"), "pick_object",
               "011_banana");
  ExpectAction(ParseReActReply("Action: `place_object(to the left of the plate)`.\n"),
               "place_object", "to the left of the plate");
  ExpectAction(ParseReActReply("Action: pick_object: 011_banana\n"), "pick_object", "011_banana");
  ExpectAction(ParseReActReply("Action: pick_object 011_banana\n"), "pick_object", "011_banana");
  ExpectAction(ParseReActReply("Action: get_object_list()\n"), "get_object_list", "");
  // An Action Input line wins over the call form; the tool name stays clean.
  ExpectAction(ParseReActReply("Action: pick_object(banana)\nAction Input: 011_banana\n"),
               "pick_object", "011_banana");
  ExpectAction(ParseReActReply("Action: pick_object(011_banana)\nAction Input:\n"), "pick_object",
               "011_banana");
}

TEST(ParseReActReply, ProseInTheActionLineIsTheToolName) {
  // So that the unknown-tool Observation shows the model what it wrote.
  ExpectAction(ParseReActReply("Action: pick up the banana\n"), "pick up the banana", "");
  ExpectAction(ParseReActReply("Action: Pick\nAction Input: banana\n"), "Pick", "banana");
}

TEST(ParseReActReply, JsonInput) {
  ExpectAction(ParseReActReply("Action: pick_object\nAction Input: {\"object\": \"banana\"}\n"),
               "pick_object", "banana");
  ExpectAction(
      ParseReActReply("Action: place_object\nAction Input: {\"where\": \"on the plate\"}\n"),
      "place_object", "on the plate");
  ExpectAction(ParseReActReply("Action: place_object\nAction Input: {'where': 'in the bowl'}\n"),
               "place_object", "in the bowl");
  ExpectAction(ParseReActReply("Action: pick_object\nAction Input: [\"011_banana\"]\n"),
               "pick_object", "011_banana");
  ExpectAction(ParseReActReply("Action: pick_object\n"
                               "Action Input:\n"
                               "```json\n"
                               "{\n"
                               "  \"object_id\": \"011_banana\"\n"
                               "}\n"
                               "```\n"),
               "pick_object", "011_banana");
  ExpectAction(ParseReActReply("Action: pick_object {\"object\": \"011_banana\"}\n"), "pick_object",
               "011_banana");
  ExpectAction(
      ParseReActReply("Action: place_object\nAction Input: {\"where\": \"next to the \\\"big\\\" "
                      "mug \\u00e9\"}\n"),
      "place_object", "next to the \"big\" mug \xC3\xA9");
  // Two strings: not a single value, kept as written for the tool to reject.
  ExpectAction(ParseReActReply("Action: place_object\n"
                               "Action Input: {\"object\": \"banana\", \"where\": \"plate\"}\n"),
               "place_object", "{\"object\": \"banana\", \"where\": \"plate\"}");
  ExpectAction(ParseReActReply("Action: pick_object\nAction Input: {\"object\": \"banana\"\n"),
               "pick_object", "{\"object\": \"banana\"");
}

TEST(ParseReActReply, HallucinatedObservationIsCut) {
  // Without the stop sequence Llama 3 writes the whole episode.
  ReActReply r = ParseReActReply(
      "Thought: I need to pick up the banana first.\n"
      "Action: pick_object\n"
      "Action Input: 011_banana\n"
      "Observation: You have picked up 011_banana\n"
      "Thought: Now I place it on the plate.\n"
      "Action: place_object\n"
      "Action Input: on the plate\n"
      "Observation: You have placed 011_banana on the plate\n"
      "Thought: I now know the final answer\n"
      "Final Answer: The banana is on the plate.\n");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_EQ(r.thought, "I need to pick up the banana first.");
  EXPECT_TRUE(r.truncated_observation);

  r = ParseReActReply(
      "**Thought:** The plate is free.\n"
      "**Action:** place_object\n"
      "**Action Input:** on the plate\n"
      "**Observation:** Done.\n"
      "**Final Answer:** I put the banana on the plate.");
  ExpectAction(r, "place_object", "on the plate");
  EXPECT_TRUE(r.truncated_observation);
}

TEST(ParseReActReply, ObservationBeforeAnyActionLeavesAFormatError) {
  ReActReply r = ParseReActReply(
      "Thought: Let me look.\nObservation: 011_banana, 029_plate\nFinal Answer: Nothing to do.");
  EXPECT_EQ(r.format_error, kMissingAction);
  EXPECT_FALSE(r.is_final());
  EXPECT_TRUE(r.truncated_observation);
  EXPECT_EQ(r.thought, "Let me look.");
}

TEST(ParseReActReply, ObservationInsideALineIsNotCut) {
  ReActReply r = ParseReActReply(
      "Thought: The last Observation: says the hand is empty.\n"
      "Action: pick_object\n"
      "Action Input: 011_banana\n");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_FALSE(r.truncated_observation);
}

TEST(ParseReActReply, ActionAndFinalAnswerTheActionWins) {
  ReActReply r = ParseReActReply(
      "Thought: I will release the banana and then I am done.\n"
      "Action: release_object\n"
      "Action Input: \n"
      "Final Answer: The banana has been released.\n");
  ExpectAction(r, "release_object", "");
  EXPECT_EQ(r.final_answer, std::nullopt);

  r = ParseReActReply(
      "Final Answer: I placed the banana on the plate.\n"
      "Action: place_object\n"
      "Action Input: on the plate\n");
  ExpectAction(r, "place_object", "on the plate");
}

TEST(ParseReActReply, PlaceholderActionBeforeAFinalAnswer) {
  ReActReply r = ParseReActReply(
      "Thought: Everything is done.\n"
      "Action: None\n"
      "Action Input: None\n"
      "Final Answer: The table is set.\n");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer, "The table is set.");
  EXPECT_FALSE(r.is_action());
}

TEST(ParseReActReply, InlineActionWithoutInputInAThoughtIsText) {
  ReActReply r = ParseReActReply(
      "Thought: The banana is on the plate, no further Action: needed.\n"
      "Final Answer: The banana is on the plate.");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer, "The banana is on the plate.");
  EXPECT_EQ(r.thought, "The banana is on the plate, no further Action: needed.");
}

TEST(ParseReActReply, NeitherActionNorFinalAnswer) {
  ReActReply r = ParseReActReply(
      "I think the banana should go on the plate, but I am not sure which object is the plate.");
  EXPECT_EQ(r.format_error, kMissingAction);
  EXPECT_EQ(r.thought,
            "I think the banana should go on the plate, but I am not sure which object is the "
            "plate.");
  EXPECT_FALSE(r.is_action());
  EXPECT_FALSE(r.is_final());

  r = ParseReActReply("Thought: I should pick the banana.\nAction Input: 011_banana\n");
  EXPECT_EQ(r.format_error, kMissingAction);
  EXPECT_EQ(r.thought, "I should pick the banana.");

  r = ParseReActReply("Thought: I should pick the banana.\nAction:\n");
  EXPECT_EQ(r.format_error, kMissingInput);
  EXPECT_FALSE(r.is_action());

  r = ParseReActReply("Thought: I should pick the banana.\n**Action:** \n\n");
  EXPECT_EQ(r.format_error, kMissingInput);
}

TEST(ParseReActReply, ErrorConstantsAreLangChainsMessages) {
  EXPECT_EQ(kMissingActionObservation, kMissingAction);
  EXPECT_EQ(kMissingActionInputObservation, kMissingInput);
}

TEST(ParseReActReply, NoInputToolsNeedNoActionInput) {
  ExpectAction(ParseReActReply("Thought: What is on the table?\nAction: get_object_list"),
               "get_object_list", "");
  ExpectAction(ParseReActReply("Thought: I can put it anywhere.\nAction: release_object\n\n"),
               "release_object", "");
  ExpectAction(ParseReActReply("Action: get_object_list\nAction Input: none\n"), "get_object_list",
               "none");
}

TEST(ParseReActReply, MultipleActionsTakeTheFirst) {
  ReActReply r = ParseReActReply(
      "Thought: I will move both fruits.\n"
      "Action: pick_object\n"
      "Action Input: 011_banana\n"
      "Thought: then the apple\n"
      "Action: pick_object\n"
      "Action Input: 013_apple\n");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_EQ(r.thought, "I will move both fruits.");

  r = ParseReActReply(
      "Action 1: pick_object\nAction Input 1: 011_banana\n"
      "Action 2: place_object\nAction Input 2: on the plate\n");
  ExpectAction(r, "pick_object", "011_banana");

  // An empty first action does not hide the next one.
  r = ParseReActReply("Action:\nAction: pick_object\nAction Input: 011_banana\n");
  ExpectAction(r, "pick_object", "011_banana");
}

TEST(ParseReActReply, FinalAnswerOnly) {
  ReActReply r = ParseReActReply(
      "Thought: I now know the final answer\n"
      "Final Answer: I placed the banana on the plate and the apple in the bowl.");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer, "I placed the banana on the plate and the apple in the bowl.");
  EXPECT_EQ(r.thought, "I now know the final answer");
  EXPECT_FALSE(r.is_action());
  EXPECT_EQ(r.format_error, "");

  r = ParseReActReply(
      " There is no bowl in the scene.\n"
      "Final Answer: I am not able to perform this action. There is no bowl on the table.\n");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer,
            "I am not able to perform this action. There is no bowl on the table.");
  EXPECT_EQ(r.thought, "There is no bowl in the scene.");
}

TEST(ParseReActReply, FinalAnswerWithMarkdown) {
  ReActReply r = ParseReActReply(
      "**Thought:** All fruits are in the bowl.\n\n"
      "**Final Answer:** I made a bowl of fruits:\n"
      "- 011_banana\n"
      "- 013_apple\n");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer, "I made a bowl of fruits:\n- 011_banana\n- 013_apple");
  EXPECT_EQ(r.thought, "All fruits are in the bowl.");

  r = ParseReActReply("### Final Answer\nThe mug is to the left of the plate.\n");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer, "The mug is to the left of the plate.");

  r = ParseReActReply("Thought: done. I know the Final Answer: the mug is held.");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer, "the mug is held.");

  r = ParseReActReply("final_answer: done");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer, "done");
}

TEST(ParseReActReply, CrLfAndWhitespace) {
  ReActReply r = ParseReActReply(
      "Thought: I need the banana.\r\n"
      "Action: pick_object\r\n"
      "Action Input: 011_banana\r\n");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_EQ(r.thought, "I need the banana.");

  r = ParseReActReply(
      "\r\n\t  Thought:   spaced out  \r\r   Action:\tplace_object \t\r"
      "   Action Input:\t  on the plate  \t\r\n\r\n");
  ExpectAction(r, "place_object", "on the plate");
  EXPECT_EQ(r.thought, "spaced out");

  r = ParseReActReply("Thought: x\r\nFinal Answer: done\r\n");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer, "done");
}

TEST(ParseReActReply, FullWidthColonAndUnicode) {
  ReActReply r = ParseReActReply(
      "Thought\xEF\xBC\x9A \xE6\x88\x91\xE9\x9C\x80\xE8\xA6\x81\xE9\xA6\x99\xE8\x95\x89\n"
      "Action\xEF\xBC\x9A pick_object\n"
      "Action Input\xEF\xBC\x9A 011_banana\n");
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_EQ(r.thought, "\xE6\x88\x91\xE9\x9C\x80\xE8\xA6\x81\xE9\xA6\x99\xE8\x95\x89");
}

TEST(ParseReActReply, DegenerateInputs) {
  for (std::string_view text :
       {std::string_view(""), std::string_view("   \n\t \r\n "), std::string_view("Thought:"),
        std::string_view("Observation:"), std::string_view("```"),
        std::string_view("Action Input:"), std::string_view("### Thought\n\n")}) {
    ReActReply r = ParseReActReply(text);
    EXPECT_EQ(r.format_error, kMissingAction) << "text: " << text;
    EXPECT_EQ(r.thought, "") << "text: " << text;
  }
  // Garbage is the thought text of a reply without an action.
  const std::string binary("\xFF\xFE\x00\x01", 4);
  ReActReply r = ParseReActReply(binary);
  EXPECT_EQ(r.format_error, kMissingAction);
  EXPECT_EQ(r.thought, binary);

  r = ParseReActReply("Final Answer:");
  ASSERT_TRUE(r.is_final());
  EXPECT_EQ(*r.final_answer, "");
}

TEST(ParseReActReply, MegabyteReply) {
  std::string text = "Thought: ";
  while (text.size() < (1u << 20)) text += "the banana is yellow and the plate is round. ";
  text += "\nAction: pick_object\nAction Input: 011_banana\n";
  ReActReply r = ParseReActReply(text);
  ExpectAction(r, "pick_object", "011_banana");
  EXPECT_GT(r.thought.size(), 1000000u);

  std::string garbage(1u << 20, '*');
  EXPECT_EQ(ParseReActReply(garbage).format_error, kMissingAction);
  std::string braces(1u << 20, '{');
  ExpectAction(ParseReActReply("Action: pick_object\nAction Input: " + braces), "pick_object",
               braces);
}

TEST(ParseReActReply, FuzzRandomBytesNeverThrow) {
  std::mt19937 rng(20240607);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 400);
  for (int i = 0; i < 3000; ++i) {
    std::string text(static_cast<std::size_t>(length(rng)), '\0');
    for (char& c : text) c = static_cast<char>(byte(rng));
    ReActReply r;
    EXPECT_NO_THROW(r = ParseReActReply(text));
    ExpectOneOutcome(r);
  }
}

TEST(ParseReActReply, FuzzLabelSoupNeverThrows) {
  // Random mixtures of the pieces real replies are made of reach far more branches than bytes.
  const std::vector<std::string> pieces = {"Thought:",
                                           "Action:",
                                           "Action Input:",
                                           "Observation:",
                                           "Final Answer:",
                                           "**",
                                           "*",
                                           "#",
                                           "### ",
                                           "```",
                                           "```json",
                                           "\n",
                                           "\r\n",
                                           " ",
                                           "\t",
                                           "pick_object",
                                           "(",
                                           ")",
                                           "[",
                                           "]",
                                           "{",
                                           "}",
                                           "\"",
                                           "'",
                                           "`",
                                           ":",
                                           "=",
                                           ",",
                                           ".",
                                           "011_banana",
                                           "on the plate",
                                           "\\u",
                                           "\\",
                                           "\xEF\xBC\x9A",
                                           "\xE2\x80\x9C",
                                           "- ",
                                           "1. ",
                                           "None",
                                           "Action 2:",
                                           "action input:",
                                           "_"};
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, pieces.size() - 1);
  std::uniform_int_distribution<int> length(0, 40);
  int actions = 0;
  int finals = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string text;
    for (int n = length(rng); n > 0; --n) text += pieces[pick(rng)];
    ReActReply r;
    EXPECT_NO_THROW(r = ParseReActReply(text));
    ExpectOneOutcome(r);
    if (r.is_action()) {
      ++actions;
      EXPECT_FALSE(r.action->empty()) << text;
    }
    if (r.is_final()) ++finals;
  }
  // The soup must exercise every outcome, or it tests nothing.
  EXPECT_GT(actions, 100);
  EXPECT_GT(finals, 100);
}

TEST(UnknownToolObservation, ListsTheTools) {
  EXPECT_EQ(UnknownToolObservation("pick", {"get_object_list", "get_object_pose", "pick_object",
                                            "place_object", "release_object"}),
            "`pick` is not a valid tool, try one of [get_object_list, get_object_pose, "
            "pick_object, place_object, release_object].");
  EXPECT_EQ(UnknownToolObservation("x", {"a"}), "`x` is not a valid tool, try one of [a].");
  EXPECT_EQ(UnknownToolObservation("x", {}), "`x` is not a valid tool, try one of [].");
}

}  // namespace
}  // namespace placewise::agent
