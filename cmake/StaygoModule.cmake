# staygo_module(NAME SOURCES a.cpp ... DEPS staygo_x ... [LIBS extern ...])
# One static library per module: staygo_NAME, headers included as "NAME/header.hpp".
function(staygo_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(STAYGO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# STAYGO_SANITIZE applies to every target from the top-level CMakeLists.txt; kept so module
# files can say which targets the sanitizer build is for.
function(staygo_sanitize target)
endfunction()

function(staygo_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;LIBS" ${ARGN})
  if(M_SOURCES)
    add_library(staygo_${name} STATIC ${M_SOURCES})
    # Linked into the Python extension (src/python) too: position-independent. Only the
    # libraries: the executables' flags (and their cached objects) stay as they are.
    if(STAYGO_WITH_PYTHON)
      set_target_properties(staygo_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    endif()
    target_include_directories(staygo_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(staygo_${name} PUBLIC ${M_DEPS} ${M_LIBS})
    staygo_warnings(staygo_${name})
    staygo_sanitize(staygo_${name})
  else()
    add_library(staygo_${name} INTERFACE)
    target_include_directories(staygo_${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(staygo_${name} INTERFACE ${M_DEPS} ${M_LIBS})
  endif()
endfunction()
