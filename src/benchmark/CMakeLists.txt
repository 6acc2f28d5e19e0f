# The decision benchmark (staygo bench): worlds x scenarios x registered policies.
staygo_module(benchmark SOURCES benchmark.cpp external.cpp output.cpp speed_choice.cpp
              DEPS staygo_report staygo_app staygo_sim staygo_policies staygo_world
                   staygo_mission staygo_flight staygo_core
              LIBS fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
