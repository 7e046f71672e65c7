# placewise_embed(TARGET <target> NAMESPACE <ns> SYMBOL <name> FILE <path>)
# Compiles the bytes of FILE into TARGET as `extern const std::string_view <ns>::<name>`.
function(placewise_embed)
  cmake_parse_arguments(ARG "" "TARGET;NAMESPACE;SYMBOL;FILE" "" ${ARGN})
  get_filename_component(input "${ARG_FILE}" ABSOLUTE)
  set(output "${CMAKE_CURRENT_BINARY_DIR}/embedded_${ARG_SYMBOL}.cc")
  add_custom_command(
    OUTPUT "${output}"
    COMMAND "${CMAKE_COMMAND}" -DINPUT=${input} -DOUTPUT=${output} -DSYMBOL=${ARG_SYMBOL}
            -DNAMESPACE=${ARG_NAMESPACE} -P "${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake"
    DEPENDS "${input}" "${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake"
    COMMENT "Embedding ${ARG_FILE}"
    VERBATIM)
  target_sources(${ARG_TARGET} PRIVATE "${output}")
endfunction()

# placewise_module(<name> [FOLDER <folder>] SOURCES ... HEADERS ... DEPENDS ... PRIVATE_DEPENDS ...)
# One folder = one library `placewise_<folder>`, alias `placewise::<folder>`. Its public headers
# (HEADERS, names of files in include/placewise/<folder>/) are included as
# <placewise/<folder>/<file>.h>, in the project as in a user's code; headers private to the
# module stay beside its sources ("scene/json_util.h"). FOLDER names the folder when a folder's
# heavy part is a library of its own (perception_cloud: perception's PCL and OpenCV code).
function(placewise_module name)
  cmake_parse_arguments(ARG "" "FOLDER" "SOURCES;HEADERS;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  if(NOT ARG_FOLDER)
    set(ARG_FOLDER ${name})
  endif()
  list(TRANSFORM ARG_HEADERS PREPEND "${PROJECT_SOURCE_DIR}/include/placewise/${ARG_FOLDER}/")
  add_library(placewise_${name} ${ARG_SOURCES} ${ARG_HEADERS})
  add_library(placewise::${name} ALIAS placewise_${name})
  set_target_properties(placewise_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(placewise_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(placewise_${name} PUBLIC cxx_std_20)
  target_compile_options(placewise_${name} PRIVATE ${PLACEWISE_WARNINGS})
  target_link_libraries(placewise_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  install(FILES ${ARG_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/placewise/${ARG_FOLDER})
  placewise_install_component(${name})
endfunction()

# The library placewise_<name> as the package's component <name>: its own export set, so that
# find_package(placewise COMPONENTS <name>) loads it and what it links, nothing else.
function(placewise_install_component name)
  install(TARGETS placewise_${name} EXPORT placewise_${name}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT placewise_${name}Targets NAMESPACE placewise::
          FILE placewise_${name}Targets.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/placewise)
endfunction()
