# One GoogleTest executable per module: tests/<module>/*.cpp -> test_<module>, linked with
# staygo_<module> (and what it depends on). Extra links: tests/<module>/links.cmake may set
# TEST_EXTRA_LIBS.
include(GoogleTest)
# The staygo command the tests start. A cross build (scripts/build-arm64.sh) starts it through the
# emulator that runs the tests (qemu-user: the build machine cannot execute it directly).
set(staygo_for_tests $<TARGET_FILE:staygo>)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator_line)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/staygo-emulated
       CONTENT "#!/bin/sh\nexec ${emulator_line} $<TARGET_FILE:staygo> \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
  set(staygo_for_tests ${CMAKE_BINARY_DIR}/staygo-emulated)
endif()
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
    STAYGO_BINARY="${staygo_for_tests}")
  staygo_warnings(test_${module})
  add_dependencies(test_${module} staygo)
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()

# The README's commands, run as a user would (tests/scripts/readme_commands.py), so the README
# and the program cannot drift apart. Not in the sanitizer builds: they test the same code.
add_test(NAME readme_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/readme_commands.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(readme_commands PROPERTIES TIMEOUT 900 LABELS no_sanitizer)

# Every output staygo computes, held to its recorded SHA-256 (tests/scripts/output_digests.txt):
# a refactoring changes none; a change of results on purpose updates the list in its commit.
add_test(NAME output_digests
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/output_digests.sh $<TARGET_FILE:staygo>)
set_tests_properties(output_digests PROPERTIES TIMEOUT 600 LABELS no_sanitizer)

# The layout rules (README "Architecture"): namespace staygo::<folder>, CLI11 only in src/cli, no
# src/cli in src/python, threads only in src/core; known exceptions listed in the script.
add_test(NAME structure
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/structure_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(structure PROPERTIES TIMEOUT 60)

# scripts/sitl/fly-sitl.sh (the real-autopilot check, not run in CI) against the emulator.
add_test(NAME sitl_script_against_the_emulator
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/sitl_script_test.sh $<TARGET_FILE:staygo>)
set_tests_properties(sitl_script_against_the_emulator PROPERTIES TIMEOUT 300 LABELS no_sanitizer)

# scripts/bench_goals.py (issue 10's goal table) against the goals computed again from bench.csv.
add_test(NAME bench_goals_script
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/bench_goals_test.py
                 $<TARGET_FILE:staygo> ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(bench_goals_script PROPERTIES TIMEOUT 300 LABELS no_sanitizer)

# The adaptive policy's no-regression claim on the held-out worlds (examples/worlds/heldout),
# cell by cell from bench.csv, and scripts/bench_safety.py reporting the same cells.
add_test(NAME bench_safety_heldout
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/bench_safety_test.py
                 $<TARGET_FILE:staygo> ${PROJECT_SOURCE_DIR}/scripts
                 ${PROJECT_SOURCE_DIR}/examples/worlds/heldout)
set_tests_properties(bench_safety_heldout PROPERTIES TIMEOUT 300 LABELS no_sanitizer)

# The CI checks can fail (a broken clang-tidy, findings, node-mavlink missing).
add_test(NAME ci_checks_can_fail
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/ci_checks_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ci_checks_can_fail PROPERTIES TIMEOUT 300 LABELS no_sanitizer)

# The adversarial sweep: several hundred malformed files and options, each refused with exit
# status 2 and one line naming the file or option (tests/cli/adversarial_inputs.py).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME cli.adversarial_inputs
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/adversarial_inputs.py
                 $<TARGET_FILE:staygo> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.adversarial_inputs PROPERTIES TIMEOUT 3000)

# The installed library, CMake package and .deb, used from outside the repository.
include(${CMAKE_CURRENT_SOURCE_DIR}/package/tests.cmake)

# The Python module's pytest suites (tests/python), when the module is built.
if(STAYGO_WITH_PYTHON)
  include(${CMAKE_CURRENT_SOURCE_DIR}/python/tests.cmake)
endif()

# staygo sweep from the command line: every grid error kind (exit 2, file:line: key), unsharded
# against 3 shard processes merged (identical bytes), a shard killed half-way then rerun.
add_test(NAME sweep.cli
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/cli_sweep_test.py
                 $<TARGET_FILE:staygo>)
set_tests_properties(sweep.cli PROPERTIES TIMEOUT 300)

# The engines, for real: GNU parallel in 3 shards, and a single-node Slurm cluster started on
# this machine (munged, slurmctld, slurmd) running a 4-task job array; both merged and compared
# with an unsharded run. The Slurm test needs root and is skipped (77) only without it. Both test
# the engines, not staygo's memory: not run again in the sanitizer build.
add_test(NAME sweep.parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/parallel_test.sh $<TARGET_FILE:staygo>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.parallel PROPERTIES TIMEOUT 120 LABELS no_sanitizer)
add_test(NAME sweep.slurm
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/cluster/test-slurm-local.sh $<TARGET_FILE:staygo>)
set_tests_properties(sweep.slurm PROPERTIES TIMEOUT 110 LABELS "slurm;no_sanitizer"
                     SKIP_RETURN_CODE 77)
