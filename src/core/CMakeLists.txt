staygo_module(core SOURCES settings.cpp text.cpp LIBS fmt::fmt)
