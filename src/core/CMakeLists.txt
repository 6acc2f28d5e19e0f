staygo_module(core SOURCES text.cpp input_file.cpp output_file.cpp LIBS fmt::fmt)
