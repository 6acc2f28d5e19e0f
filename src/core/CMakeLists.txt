staygo_module(core SOURCES text.cpp output_file.cpp LIBS fmt::fmt)
