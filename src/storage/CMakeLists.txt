#The experience store and the onboard advisor, which wraps the simulator's learned policy.
staygo_module(storage SOURCES schema.cpp rows.cpp store.cpp advisor.cpp DEPS staygo_policies staygo_sim
                  staygo_learning staygo_mission staygo_core LIBS SQLiteCpp
                      SQLite::SQLite3 ZLIB::ZLIB fmt::fmt)
