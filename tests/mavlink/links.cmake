# Extra links for test_mavlink, the node-mavlink cross-check helper and its ctest.
set(TEST_EXTRA_LIBS nlohmann_json::nlohmann_json fmt::fmt)

add_executable(mavlink_vectors ${CMAKE_CURRENT_LIST_DIR}/helpers/mavlink_vectors.cpp)
target_include_directories(mavlink_vectors PRIVATE ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(mavlink_vectors PRIVATE staygo_mavlink nlohmann_json::nlohmann_json)
staygo_warnings(mavlink_vectors)

# Always registered, and checked when it runs: a machine without node or node-mavlink fails
# this test with the fix in its output, rather than passing with one check fewer.
add_test(NAME mavlink_node_crosscheck
         COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/node/run-crosscheck.sh $<TARGET_FILE:mavlink_vectors>)
set_tests_properties(mavlink_node_crosscheck PROPERTIES TIMEOUT 120)

# messages.cpp's static_assert that members() agree with kFields can fail (a planted mismatch).
add_test(NAME mavlink_fields_check_can_fail
         COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/fields_check_fails.sh ${CMAKE_CXX_COMPILER}
                 ${PROJECT_SOURCE_DIR}/src)
