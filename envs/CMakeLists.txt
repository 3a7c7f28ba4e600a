# pqrl::envs: every .cpp below this folder (subfolders included) is part of the target.
file(GLOB_RECURSE pqrl_envs_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pqrl_envs STATIC ${pqrl_envs_sources})
add_library(pqrl::envs ALIAS pqrl_envs)
set_target_properties(pqrl_envs PROPERTIES EXPORT_NAME envs OUTPUT_NAME pqrl_envs)
target_include_directories(pqrl_envs PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pqrl_envs PUBLIC cxx_std_20)
target_link_libraries(pqrl_envs PUBLIC pqrl::dlp Eigen3::Eigen fmt::fmt)
pqrl_apply_build_flags(pqrl_envs)
