# One GoogleTest executable per module, from every tests/<module>/**/*_test.cpp,
# with the module's name as ctest label (ctest -L dlp runs the dlp tests).
function(pqrl_add_test_suite module)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target pqrl_${module}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE pqrl::learners GTest::gtest GTest::gtest_main GTest::gmock
                                          nlohmann_json::nlohmann_json)
  pqrl_apply_build_flags(${target})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  gtest_discover_tests(${target} PROPERTIES LABELS ${module} DISCOVERY_TIMEOUT 60)
  set(pqrl_last_test_target ${target} PARENT_SCOPE)
endfunction()

pqrl_add_test_suite(dlp)
pqrl_add_test_suite(envs)
pqrl_add_test_suite(learners)

if(PQRL_BUILD_EXAMPLES)
  pqrl_add_test_suite(examples)
  if(TARGET pqrl_examples_tests)
    target_compile_definitions(pqrl_examples_tests PRIVATE
      PQRL_CLI_PATH="$<TARGET_FILE:pqrl>"
      PQRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(pqrl_examples_tests pqrl)
  endif()
endif()

# The installed package works for a downstream project: install into a scratch
# prefix, then configure, build and run tests/package/consumer against it.
if(NOT PQRL_SANITIZE)
  add_test(NAME package.find_package_consumer
    COMMAND ${CMAKE_COMMAND}
      -DPQRL_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
      -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
  set_tests_properties(package.find_package_consumer PROPERTIES LABELS package TIMEOUT 600)
endif()
