staygo_module(executor SOURCES vehicle_link.cpp processing.cpp mission_transfer.cpp executor_options.cpp
                               mission_items.cpp operator_mission.cpp flight_phases.cpp linked_vehicle.cpp
                               mission_executor.cpp calibrate.cpp
                               operator_report.cpp
                               recorded_flight.cpp vehicle_params.cpp
              DEPS staygo_advisor staygo_mavlink staygo_sim staygo_policies staygo_flight
                   staygo_mission staygo_core
              LIBS fmt::fmt Eigen3::Eigen)
