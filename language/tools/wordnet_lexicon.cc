// Build-time tool: reads WordNet (Debian's wordnet-base, through libwordnet from wordnet-dev) and
// writes the part of placewise's lexicon that comes from it, as JSON:
//   {"verbs": {"put": {"action": "place", "sense": "put.v.01"}, ...},
//    "verb_forms": {"threw": "throw", ...},
//    "nouns": ["knife", ...],
//    "noun_synonyms": {"block": ["cube"], "cube": ["block"], ...},
//    "compound_heads": {"toolbox": "box", "teacup": "cup", ...}}
// The seeds are the "wordnet" section of language/data/lexicon.json: verb senses (a synset by its
// offset in WordNet 3.0's data.verb) with the action their lemmas take, how deep to follow their
// troponyms, which lexicographer files to keep and which lemmas to leave out (also "exclude" for
// every seed: words whose verb senses here are too rare to read a command by); and noun synsets
// whose hyponyms are things one could ask for on a table ("knife", "pineapple").
//
//   wordnet_lexicon language/data/lexicon.json out.json
#include <wn.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

// WordNet writes multi-word lemmas with '_' ("put_down").
std::string Lemma(const char* word) {
  std::string out(word);
  for (char& c : out) {
    if (c == '_') c = ' ';
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

struct VerbSeed {
  long offset = 0;
  std::string sense;
  std::string action;
  int depth = 0;
  std::set<int> lexfiles;  // empty: any
  std::set<std::string> exclude;
};

void CollectVerbs(long offset, int depth, const VerbSeed& seed, std::set<long>& visited,
                  std::map<std::string, json>& out) {
  if (!visited.insert(offset).second) return;
  SynsetPtr synset = read_synset(VERB, offset, const_cast<char*>(""));
  if (!synset) {
    std::cerr << "wordnet_lexicon: no verb synset at offset " << offset << " (seed " << seed.sense
              << ")\n";
    std::exit(1);
  }
  const bool keep = seed.lexfiles.empty() || seed.lexfiles.count(synset->fnum) > 0 || depth == 0;
  if (keep) {
    for (int i = 0; i < synset->wcount; ++i) {
      const std::string lemma = Lemma(synset->words[i]);
      if (seed.exclude.count(lemma) || out.count(lemma)) continue;
      out[lemma] = {{"action", seed.action}, {"sense", seed.sense}};
    }
  }
  if (keep && depth < seed.depth) {
    for (int p = 0; p < synset->ptrcount; ++p) {
      if (synset->ptrtyp[p] == HYPOPTR && synset->ppos[p] == VERB)
        CollectVerbs(synset->ptroff[p], depth + 1, seed, visited, out);
    }
  }
  free_synset(synset);
}

// Nouns of one word that share a synset with another ("block, cube"), for what people call a
// custom object named by its id.
using Synonyms = std::map<std::string, std::set<std::string>>;
// Closed compounds whose last part is a noun they are a kind of ("toolbox" → "box": a toolbox is a
// chest, a chest a box), so that "the box" names a custom object called toolbox.
using CompoundHeads = std::map<std::string, std::string>;

void CollectNouns(long offset, std::set<long>& visited, std::set<std::string>& out,
                  Synonyms& synonyms, CompoundHeads& heads, std::vector<std::string>& ancestors) {
  if (!visited.insert(offset).second) return;
  SynsetPtr synset = read_synset(NOUN, offset, const_cast<char*>(""));
  if (!synset) {
    std::cerr << "wordnet_lexicon: no noun synset at offset " << offset << "\n";
    std::exit(1);
  }
  std::vector<std::string> single;
  for (int i = 0; i < synset->wcount; ++i) {
    const std::string lemma = Lemma(synset->words[i]);
    // Proper names and abbreviations carry capitals or digits in WordNet; table things do not.
    bool plain = !lemma.empty();
    for (const char* c = synset->words[i]; *c; ++c) {
      if (std::isupper(static_cast<unsigned char>(*c)) || std::isdigit(static_cast<unsigned char>(*c)))
        plain = false;
    }
    if (plain && std::count(lemma.begin(), lemma.end(), ' ') <= 1) out.insert(lemma);
    if (plain && lemma.find(' ') == std::string::npos) single.push_back(lemma);
  }
  for (const std::string& a : single) {
    for (const std::string& b : single) {
      if (a != b) synonyms[a].insert(b);
    }
    for (const std::string& h : ancestors) {
      const bool suffix = h.size() >= 3 && a.size() >= h.size() + 3 &&
                          a.compare(a.size() - h.size(), h.size(), h) == 0;
      if (suffix && h.size() > heads[a].size()) heads[a] = h;
    }
    if (heads.count(a) && heads[a].empty()) heads.erase(a);
  }
  const std::size_t depth = ancestors.size();
  ancestors.insert(ancestors.end(), single.begin(), single.end());
  for (int p = 0; p < synset->ptrcount; ++p) {
    if (synset->ptrtyp[p] == HYPOPTR && synset->ppos[p] == NOUN)
      CollectNouns(synset->ptroff[p], visited, out, synonyms, heads, ancestors);
  }
  ancestors.resize(depth);
  free_synset(synset);
}

// The irregular forms WordNet lists (verb.exc: "threw throw"), for the verbs kept.
std::map<std::string, std::string> VerbForms(const std::map<std::string, json>& verbs) {
  std::map<std::string, std::string> out;
  const char* dir = std::getenv("WNSEARCHDIR");
  const std::string path = std::string(dir ? dir : "/usr/share/wordnet") + "/verb.exc";
  std::ifstream in(path);
  if (!in) {
    std::cerr << "wordnet_lexicon: cannot read " << path << "\n";
    std::exit(1);
  }
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string form, base;
    words >> form >> base;
    for (char& c : base) {
      if (c == '_') c = ' ';
    }
    if (!form.empty() && verbs.count(base)) out[form] = base;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: wordnet_lexicon LEXICON.json OUT.json\n";
    return 2;
  }
  std::ifstream seeds_file(argv[1]);
  if (!seeds_file) {
    std::cerr << "wordnet_lexicon: cannot read " << argv[1] << "\n";
    return 1;
  }
  const json lexicon = json::parse(seeds_file);
  if (wninit() != 0) {
    std::cerr << "wordnet_lexicon: cannot open WordNet (install wordnet-base; WNSEARCHDIR)\n";
    return 1;
  }
  const json& seeds = lexicon.at("wordnet");
  std::map<std::string, json> verbs;
  // A synset belongs to the first seed that reaches it: "put" is a troponym of "move", but the
  // seed of "put" says what its words mean.
  std::set<long> claimed;
  for (const json& s : seeds.at("verbs")) {
    VerbSeed seed;
    seed.offset = s.at("offset").get<long>();
    seed.sense = s.at("sense").get<std::string>();
    seed.action = s.at("action").get<std::string>();
    seed.depth = s.value("depth", 0);
    for (const json& f : s.value("lexfiles", json::array())) seed.lexfiles.insert(f.get<int>());
    for (const json& w : s.value("exclude", json::array())) seed.exclude.insert(w.get<std::string>());
    for (const json& w : seeds.value("exclude", json::array())) seed.exclude.insert(w.get<std::string>());
    CollectVerbs(seed.offset, 0, seed, claimed, verbs);
  }
  std::set<std::string> nouns;
  std::set<long> visited;
  Synonyms synonyms;
  CompoundHeads heads;
  for (const json& s : seeds.at("nouns")) {
    std::vector<std::string> ancestors;
    CollectNouns(s.at("offset").get<long>(), visited, nouns, synonyms, heads, ancestors);
  }
  json out;
  out["source"] = "WordNet 3.0 via libwordnet, seeds from language/data/lexicon.json";
  out["verbs"] = verbs;
  out["verb_forms"] = VerbForms(verbs);
  out["nouns"] = nouns;
  out["noun_synonyms"] = synonyms;
  out["compound_heads"] = heads;
  std::ofstream file(argv[2]);
  file << out.dump() << "\n";
  std::cerr << "wordnet_lexicon: " << verbs.size() << " verbs, " << nouns.size() << " nouns\n";
  return file ? 0 : 1;
}
