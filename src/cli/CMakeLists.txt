# The staygo executable. Each command lives in its own cmd_*.cpp and registers itself with the
# command table (cli/command.hpp), so adding a command is adding a file.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(staygo ${cli_sources})
set(cli_deps)
foreach(module ${STAYGO_MODULES})
  if(TARGET staygo_${module})
    list(APPEND cli_deps staygo_${module})
  endif()
endforeach()
target_link_libraries(staygo PRIVATE ${cli_deps} CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                      Threads::Threads)
# At the top of the build tree: ./build/staygo.
set_target_properties(staygo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
staygo_warnings(staygo)
staygo_sanitize(staygo)
