# The emulated ArduCopter: the flight model's motion behind a MAVLink link (a socket served by
# VehicleServer, or an in-memory EmulatedLink in simulated time).
staygo_module(vehicle SOURCES emulator.cpp emulator_commands.cpp emulator_mission.cpp vehicle_server.cpp
                      emulated_link.cpp
              DEPS staygo_mavlink staygo_flight staygo_core
              LIBS fmt::fmt Eigen3::Eigen)
