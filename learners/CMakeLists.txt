# pqrl::learners: every .cpp below this folder (subfolders included) is part of the target.
file(GLOB_RECURSE pqrl_learners_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pqrl_learners STATIC ${pqrl_learners_sources})
add_library(pqrl::learners ALIAS pqrl_learners)
set_target_properties(pqrl_learners PROPERTIES EXPORT_NAME learners OUTPUT_NAME pqrl_learners)
target_include_directories(pqrl_learners PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pqrl_learners PUBLIC cxx_std_20)
target_link_libraries(pqrl_learners PUBLIC pqrl::envs Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads fmt::fmt)
pqrl_apply_build_flags(pqrl_learners)
