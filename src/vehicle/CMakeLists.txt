# The emulated ArduCopter: the flight model's motion behind a MAVLink link.
staygo_module(vehicle SOURCES emulator.cpp DEPS staygo_mavlink staygo_flight
              LIBS fmt::fmt Eigen3::Eigen)
