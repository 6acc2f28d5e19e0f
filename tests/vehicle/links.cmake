# staygo beside an independent ground station (node-mavlink) on a second link of the emulator.
add_test(NAME vehicle_ground_station_on_a_second_link
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/ground_station_test.py
                 $<TARGET_FILE:staygo> ${PROJECT_SOURCE_DIR})
set_tests_properties(vehicle_ground_station_on_a_second_link PROPERTIES TIMEOUT 300
                     LABELS no_sanitizer)
# The operator's own mission, uploaded by an independent ground station (node-mavlink), flown by
# fly without replacing it.
add_test(NAME vehicle_operator_mission_flown_as_uploaded
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/operator_mission_test.py
                 $<TARGET_FILE:staygo> ${PROJECT_SOURCE_DIR})
set_tests_properties(vehicle_operator_mission_flown_as_uploaded PROPERTIES TIMEOUT 300
                     LABELS no_sanitizer)
