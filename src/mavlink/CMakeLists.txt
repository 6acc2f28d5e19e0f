# The MAVLink 2 codec (messages, frames, CRC, signing) and the links (TCP, UDP, serial).
staygo_module(mavlink SOURCES messages.cpp codec.cpp transport.cpp routing.cpp DEPS staygo_core LIBS fmt::fmt)
