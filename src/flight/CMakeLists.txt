staygo_module(flight
  SOURCES motion.cpp auto_motion.cpp scurve.cpp params.cpp flight_model.cpp calibration.cpp
  DEPS staygo_core
  LIBS fmt::fmt Eigen3::Eigen)
