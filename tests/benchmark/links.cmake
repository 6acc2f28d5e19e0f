set(TEST_EXTRA_LIBS nlohmann_json::nlohmann_json)
