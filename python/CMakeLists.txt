# The Python module `placewise` (pybind11, over the facade). Built into build/python/, importable
# from there (PYTHONPATH=build/python) and installed into the prefix's site-packages folder.
# Debian's Python (python3-dev, python3-numpy), not another one earlier on the PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PLACEWISE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "The Python of the module")
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(placewise_python module.cc)
set_target_properties(placewise_python PROPERTIES
  OUTPUT_NAME placewise
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
  INSTALL_RPATH "$ORIGIN/../../../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(placewise_python PRIVATE placewise::facade placewise::render placewise::eval)
target_compile_options(placewise_python PRIVATE ${PLACEWISE_WARNINGS})
# The type stub beside the module, for editors and help().
configure_file(placewise.pyi ${PROJECT_BINARY_DIR}/python/placewise.pyi COPYONLY)
set(PLACEWISE_PYTHON_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
    CACHE STRING "Where `cmake --install` puts the Python module, under the prefix")
install(TARGETS placewise_python LIBRARY DESTINATION ${PLACEWISE_PYTHON_DIR})
install(FILES placewise.pyi DESTINATION ${PLACEWISE_PYTHON_DIR})
