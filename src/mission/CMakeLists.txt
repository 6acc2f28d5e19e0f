staygo_module(mission SOURCES plan.cpp plan_io.cpp task_settings.cpp DEPS staygo_core
              LIBS fmt::fmt nlohmann_json::nlohmann_json ${GeographicLib_LIBRARIES})
target_include_directories(staygo_mission PUBLIC ${GeographicLib_INCLUDE_DIRS})
