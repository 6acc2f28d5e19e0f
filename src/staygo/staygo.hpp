#pragma once
// <staygo/staygo.hpp>: the one header an application on the companion computer includes to run
// the onboard advisor (libstaygo, CMake package `staygo`: find_package(staygo) and
// target_link_libraries(app PRIVATE staygo::staygo); src/staygo/README.md).
//
// The public surface is what these declarations offer, nothing more:
//
//   staygo::mission::load_plan(path)            a plan: QGC .plan, QGC WPL 110, CSV, or "paper"
//   staygo::flight::load_param_file(path)       the vehicle's parameters (ArduPilot .parm) ...
//   staygo::flight::make_kinematic_model(...)   ... and the flight model that times its legs
//   staygo::sim::MissionSetup::make(...)        the plan priced with that model and task times
//   staygo::advisor::Advisor                    the advisor over an experience store:
//     Advisor::open(path)                       open (or create) the SQLite store, replay it
//     begin_mission(setup, start_clock_s)       p̂ and the decision for every POI and hour
//     decide(poi, clock_s)                      stay or go at a POI (no I/O, no allocation)
//     record_visit(poi, clock_s, decision, ev)  what happened there
//     end_mission(end_clock_s)                  learn from it and store it (one transaction)
//     abandon_mission(error, clock_s)           a mission that did not complete (not learned)
//
// Every call that can fail returns staygo::Expected<T> or staygo::Status (core/expected.hpp):
// nothing throws across this API. The other headers installed under include/staygo/ are what
// these need to compile; they are not a promise: use them through the calls above.
//
// An example, built against an installed package: examples/embed/ (installed under
// share/doc/staygo/examples/embed).

#include "advisor/advisor.hpp"
#include "core/expected.hpp"
#include "flight/flight_model.hpp"
#include "flight/params.hpp"
#include "mission/plan.hpp"
#include "mission/plan_io.hpp"
#include "policies/policy.hpp"
#include "sim/mission_setup.hpp"
#include "storage/store.hpp"
