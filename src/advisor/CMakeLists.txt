# The onboard advisor: the simulator's learned policy with its experience in a store.
staygo_module(advisor SOURCES advisor.cpp
              DEPS staygo_storage staygo_sim staygo_policies staygo_learning staygo_mission
                   staygo_core
              LIBS fmt::fmt)
