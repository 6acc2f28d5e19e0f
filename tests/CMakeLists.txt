# One GoogleTest executable per module: tests/<module>/*.cpp -> test_<module>, linked with
# staygo_<module> (and what it depends on). Extra links: tests/<module>/links.cmake may set
# TEST_EXTRA_LIBS.
include(GoogleTest)
file(GLOB module_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${module_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(module ${dir} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources OR NOT TARGET staygo_${module})
    continue()
  endif()
  set(TEST_EXTRA_LIBS "")
  if(EXISTS ${dir}/links.cmake)
    include(${dir}/links.cmake)
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE staygo_${module} ${TEST_EXTRA_LIBS}
                        rapidcheck rapidcheck_gtest GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(test_${module} PRIVATE
    STAYGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STAYGO_CALIBRATION_DIR="${PROJECT_SOURCE_DIR}/config/calibration"
    STAYGO_BINARY="$<TARGET_FILE:staygo>")
  staygo_warnings(test_${module})
  add_dependencies(test_${module} staygo)
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()

# The adversarial sweep: several hundred malformed files and options, each refused with exit
# status 2 and one line naming the file or option (tests/cli/adversarial_inputs.py).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME cli.adversarial_inputs
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/adversarial_inputs.py
                 $<TARGET_FILE:staygo> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.adversarial_inputs PROPERTIES TIMEOUT 3000)

# The Python module's pytest suites (tests/python), when the module is built.
if(STAYGO_WITH_PYTHON)
  include(${CMAKE_CURRENT_SOURCE_DIR}/python/tests.cmake)
endif()
