find_package(CURL REQUIRED)

placewise_module(agent
  SOURCES agent.cc deadline.cc http.cc language_model.cc offline_planner.cc ollama_model.cc
          openai_model.cc placing_reasoner.cc prompts.cc react_parser.cc recorded_model.cc session.cc tools.cc
          transcript.cc
  HEADERS agent.h deadline.h language_model.h offline_planner.h ollama_model.h openai_model.h
          placing_reasoner.h prompts.h react_parser.h recorded_model.h session.h tools.h transcript.h
  DEPENDS placewise::language placewise::solver placewise::constraints placewise::scene
          placewise::execution
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json CURL::libcurl)
# http.h is internal (libcurl stays in http.cc), hence not installed.
target_sources(placewise_agent PRIVATE http.h)
placewise_embed(TARGET placewise_agent NAMESPACE placewise::agent SYMBOL kPlannerPrompt
                FILE ${PROJECT_SOURCE_DIR}/prompts/planner.txt)
placewise_embed(TARGET placewise_agent NAMESPACE placewise::agent SYMBOL kPlacerPrompt
                FILE ${PROJECT_SOURCE_DIR}/prompts/placer.txt)
placewise_embed(TARGET placewise_agent NAMESPACE placewise::agent SYMBOL kConstraintsSchema
                FILE ${PROJECT_SOURCE_DIR}/prompts/constraints.schema.json)
# GCC 12 reports a false -Wrestrict inside std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(placewise_agent PRIVATE -Wno-restrict)
endif()
