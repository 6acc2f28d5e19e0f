# The application layer: the whole program's setup (SetupConfig, its TOML reading) and the
# built-in paper setup, config/paper.toml compiled in.
file(READ ${PROJECT_SOURCE_DIR}/config/paper.toml PAPER_SETUP_TOML)
configure_file(paper_setup_text.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/app/paper_setup_text.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/paper.toml)
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
staygo_module(app
  SOURCES ${app_sources}
  DEPS staygo_sim staygo_policies staygo_flight staygo_mission staygo_core
  LIBS fmt::fmt tomlplusplus::tomlplusplus)
target_include_directories(staygo_app PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
