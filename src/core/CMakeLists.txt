staygo_module(core SOURCES text.cpp input_file.cpp LIBS fmt::fmt)
