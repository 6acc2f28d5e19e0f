file(GLOB experiment_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
staygo_module(experiments
  SOURCES ${experiment_sources}
  DEPS staygo_app staygo_sim staygo_policies staygo_flight staygo_world staygo_mission staygo_core
  LIBS fmt::fmt Threads::Threads)
