// What the parsers keep while one command (or one phrase) is read, and forget after it.
//
// Every reading of a command quotes its phrases again, and each phrase is read as a place, a name
// and a list: the same short texts are tokenized, and the same scene's names gathered, hundreds
// of times per command. While a ReadingScope is alive on a thread, Tokenize and the reference
// resolver keep what they worked out and give it again; when the thread's outermost scope ends,
// everything kept is freed, so nothing carries from one command to the next (a fuzzer's or a
// leak checker's count of allocations sees each command free what it took). Outside any scope
// nothing is kept. ParseCommand, ParsePlacementPhrase and LookUpReference each hold one; nested
// scopes share the outermost.
#pragma once

namespace placewise::language::internal {

class ReadingScope {
 public:
  ReadingScope();
  ~ReadingScope();
  ReadingScope(const ReadingScope&) = delete;
  ReadingScope& operator=(const ReadingScope&) = delete;

  // Whether a scope is alive on this thread.
  static bool Active();
  // Registers `forget` (once per thread for each memo: registering it again changes nothing), to
  // be called when the thread's outermost scope ends.
  static void AtEnd(void (*forget)());
};

}  // namespace placewise::language::internal
