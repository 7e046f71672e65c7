# WordNet (Debian's wordnet-dev and wordnet-base) is read at build time only: a small tool turns
# the seeds of data/lexicon.json into the verbs and nouns compiled into the library.
find_path(WORDNET_INCLUDE_DIR wn.h REQUIRED)
find_library(WORDNET_LIBRARY NAMES wordnet WN REQUIRED)
set(PLACEWISE_WORDNET_DIR "/usr/share/wordnet" CACHE PATH "WordNet's database (wordnet-base)")

add_executable(placewise_wordnet_lexicon tools/wordnet_lexicon.cc)
target_include_directories(placewise_wordnet_lexicon SYSTEM PRIVATE ${WORDNET_INCLUDE_DIR})
target_link_libraries(placewise_wordnet_lexicon PRIVATE ${WORDNET_LIBRARY}
                      nlohmann_json::nlohmann_json)
set(wordnet_json "${CMAKE_CURRENT_BINARY_DIR}/wordnet_lexicon.json")
add_custom_command(
  OUTPUT "${wordnet_json}"
  COMMAND "${CMAKE_COMMAND}" -E env "WNSEARCHDIR=${PLACEWISE_WORDNET_DIR}"
          $<TARGET_FILE:placewise_wordnet_lexicon> "${CMAKE_CURRENT_SOURCE_DIR}/data/lexicon.json"
          "${wordnet_json}"
  DEPENDS placewise_wordnet_lexicon "${CMAKE_CURRENT_SOURCE_DIR}/data/lexicon.json"
  COMMENT "Reading the lexicon's verbs and nouns from WordNet"
  VERBATIM)

placewise_module(language
  SOURCES command.cc lexicon.cc location.cc location_lowering.cc reference.cc referents.cc tasks.cc
          text.cc
          location_ast.h
  HEADERS command.h discourse.h lexicon.h location.h reference.h tasks.h text.h
  DEPENDS placewise::constraints placewise::scene
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
placewise_embed(TARGET placewise_language NAMESPACE placewise::language SYMBOL kLexiconJson
                FILE data/lexicon.json)
placewise_embed(TARGET placewise_language NAMESPACE placewise::language SYMBOL kWordnetLexiconJson
                FILE "${wordnet_json}")
placewise_embed(TARGET placewise_language NAMESPACE placewise::language SYMBOL kTasksJson
                FILE data/tasks.json)
