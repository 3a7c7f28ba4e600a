# pqrl::dlp: every .cpp below this folder (subfolders included) is part of the target.
file(GLOB_RECURSE pqrl_dlp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pqrl_dlp STATIC ${pqrl_dlp_sources})
add_library(pqrl::dlp ALIAS pqrl_dlp)
set_target_properties(pqrl_dlp PROPERTIES EXPORT_NAME dlp OUTPUT_NAME pqrl_dlp)
target_include_directories(pqrl_dlp PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pqrl_dlp PUBLIC cxx_std_20)
target_link_libraries(pqrl_dlp PUBLIC NTL::ntl GMP::gmp fmt::fmt Threads::Threads)
pqrl_apply_build_flags(pqrl_dlp)
