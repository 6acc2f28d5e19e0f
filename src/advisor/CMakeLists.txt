# The onboard advisor: the simulator's learned policy with its experience in a store.
staygo_module(advisor SOURCES advisor.cpp
              DEPS staygo_storage staygo_sim staygo_policies staygo_learning staygo_mission
                   staygo_core
              LIBS fmt::fmt)
# Its Impl holds a type of the file's anonymous namespace, which a unity batch would make a
# warning (-Wsubobject-linkage): compiled alone in unity builds (CI's -DCMAKE_UNITY_BUILD=ON).
set_source_files_properties(advisor.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
