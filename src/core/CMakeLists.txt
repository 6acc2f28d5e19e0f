staygo_module(core SOURCES settings.cpp registry.cpp text.cpp input_file.cpp output_file.cpp LIBS fmt::fmt)
