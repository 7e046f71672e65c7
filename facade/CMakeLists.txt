# The facade <placewise/placewise.h>: load, place, plan, check and evaluate in one header, each
# call returning a status and a message (include/placewise/placewise.h).
add_library(placewise_facade placewise.cc ${PROJECT_SOURCE_DIR}/include/placewise/placewise.h)
add_library(placewise::facade ALIAS placewise_facade)
set_target_properties(placewise_facade PROPERTIES EXPORT_NAME facade POSITION_INDEPENDENT_CODE ON
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(placewise_facade PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(placewise_facade PUBLIC cxx_std_20)
target_compile_options(placewise_facade PRIVATE ${PLACEWISE_WARNINGS})
target_link_libraries(placewise_facade
  PUBLIC placewise::agent placewise::eval placewise::solver placewise::constraints placewise::scene
  PRIVATE placewise::language placewise::arm)
placewise_install_component(facade)
install(FILES ${PROJECT_SOURCE_DIR}/include/placewise/placewise.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/placewise)
