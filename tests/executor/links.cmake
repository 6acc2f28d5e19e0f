# test_executor talks to an in-process emulated vehicle (staygo_vehicle), reads the store the
# CLI writes (staygo_storage) and runs the staygo executable for the CLI tests.
set(TEST_EXTRA_LIBS staygo_vehicle staygo_storage nlohmann_json::nlohmann_json fmt::fmt
                    Threads::Threads)
