# Sweeps at scale (staygo sweep): grid files, cost-balanced shards, merged results.
staygo_module(sweep SOURCES grid.cpp run.cpp merge.cpp figures.cpp
              DEPS staygo_benchmark staygo_report staygo_app staygo_sim staygo_policies
                   staygo_flight staygo_world staygo_mission staygo_core
              LIBS fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                   Threads::Threads)
target_compile_definitions(staygo_sweep PRIVATE STAYGO_VERSION="${PROJECT_VERSION}")
