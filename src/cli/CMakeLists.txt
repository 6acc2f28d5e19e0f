# The staygo executable. Each command lives in its own cmd_*.cpp and registers itself with the
# command table (cli/command.hpp), so adding a command is adding a file.
set(cli_deps)
foreach(module ${STAYGO_MODULES})
  if(TARGET staygo_${module})
    list(APPEND cli_deps staygo_${module})
  endif()
endforeach()
# The options of the commands that fly missions (the setup, --policy, simulate's and run's),
# their checks and what they fly: shared by the staygo command and the Python module
# (src/python), so both take the same options with the same defaults and messages.
set(cli_option_sources setup_options.cpp policy_options.cpp missions.cpp settings_options.cpp
                       settings_registry.cpp link_settings.cpp)
list(TRANSFORM cli_option_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(staygo_cli_options STATIC ${cli_option_sources})
target_include_directories(staygo_cli_options PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(staygo_cli_options PUBLIC staygo_app staygo_advisor staygo_storage staygo_sim
                      staygo_policies staygo_learning staygo_world staygo_mission staygo_core
                      CLI11::CLI11 fmt::fmt)
staygo_warnings(staygo_cli_options)
if(STAYGO_WITH_PYTHON)
  set_target_properties(staygo_cli_options PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_sources ${cli_option_sources})
add_executable(staygo ${cli_sources})
target_link_libraries(staygo PRIVATE staygo_cli_options ${cli_deps} CLI11::CLI11 fmt::fmt
                      nlohmann_json::nlohmann_json Threads::Threads)
# At the top of the build tree: ./build/staygo.
# Every cmd_*.cpp registers itself through a file-local `registration`: never batched into one
# unity file (CI builds the libraries and tests with -DCMAKE_UNITY_BUILD=ON).
set_target_properties(staygo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} UNITY_BUILD OFF)
staygo_warnings(staygo)
