# The Python package pqrl: the extension module pqrl._pqrl (python/src/*.cpp, pybind11)
# beside the pure-Python package python/pqrl/. Both land in ${PROJECT_BINARY_DIR}/python/pqrl,
# so PYTHONPATH=${PROJECT_BINARY_DIR}/python imports the package straight from the build
# tree; setup.py (pip install ./python) builds this target and ships the same files.
if(NOT TARGET pybind11::module)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
endif()

set(pqrl_python_package_dir ${PROJECT_BINARY_DIR}/python/pqrl)
file(GLOB pqrl_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_pqrl NO_EXTRAS ${pqrl_python_sources})
target_link_libraries(_pqrl PRIVATE pqrl::learners fmt::fmt nlohmann_json::nlohmann_json)
pqrl_apply_build_flags(_pqrl)
set_target_properties(_pqrl PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pqrl_python_package_dir})

# The pure-Python files, copied on every build (cheap) so edits show up without a re-configure.
add_custom_target(pqrl_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/pqrl ${pqrl_python_package_dir}
  COMMENT "Copying the pure-Python files of pqrl")
add_dependencies(_pqrl pqrl_python_files)
target_compile_definitions(_pqrl PRIVATE PQRL_VERSION="${PROJECT_VERSION}")
# The static libraries inside the module are compiled with default visibility; hiding their
# symbols lets the linker bind every call inside the module directly (no PLT indirection in
# the simulator's hot loops) and keeps the module's exported symbols to PyInit__pqrl.
target_link_options(_pqrl PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic)
