#include "python/python_policy.hpp"

#include <fmt/format.h>

#include "mission/plan.hpp"

namespace py = pybind11;

namespace staygo::python {

policies::Decision parse_decision(const py::handle& value) {
  if (py::isinstance<py::str>(value)) {
    const auto text = value.cast<std::string>();
    if (text == "wait") return policies::Decision::wait;
    if (text == "go") return policies::Decision::go;
  }
  throw py::value_error(
      fmt::format("a policy returns 'wait' or 'go', not {}", py::repr(value).cast<std::string>()));
}

namespace {
py::object method(const py::object& o, const char* name) {
  if (py::hasattr(o, name)) {
    auto m = o.attr(name);
    if (PyCallable_Check(m.ptr())) return m;
  }
  return py::none();
}
}  // namespace

PythonPolicy::PythonPolicy(py::object policy) : policy_(std::move(policy)) {
  decide_ = method(policy_, "decide");
  if (decide_.is_none()) {
    if (!PyCallable_Check(policy_.ptr()))
      throw py::type_error("policy: a name, a callable or an object with decide(visit)");
    decide_ = policy_;
  }
  observe_ = method(policy_, "observe");
  begin_ = method(policy_, "begin_mission");
  end_ = method(policy_, "end_mission");
  if (py::hasattr(policy_, "name") && py::isinstance<py::str>(policy_.attr("name"))) {
    name_ = policy_.attr("name").cast<std::string>();
  } else if (py::hasattr(policy_, "__name__")) {
    name_ = policy_.attr("__name__").cast<std::string>();
  } else {
    name_ = py::type::handle_of(policy_).attr("__name__").cast<std::string>();
  }
}

PythonPolicy::~PythonPolicy() {
  // Released with the GIL held: the simulator may drop the policy where the GIL is released.
  // Nothing may escape a destructor: a failure here (the interpreter shutting down) is ignored.
  try {
    py::gil_scoped_acquire gil;
    policy_ = py::object();
    decide_ = py::object();
    observe_ = py::object();
    begin_ = py::object();
    end_ = py::object();
    results_.release().dec_ref();
  } catch (...) {
  }
}

void PythonPolicy::begin_mission(const policies::MissionContext& context) {
  py::gil_scoped_acquire gil;
  context_ = context;
  results_ = py::list();
  if (!begin_.is_none()) {
    py::dict c;
    c["day"] = context.day;
    c["trace"] = context.stream;
    c["start_clock_s"] = context.start_clock_s;
    c["proc_s"] = context.proc_s;
    c["poi_count"] = context.plan ? context.plan->poi_count() : 0;
    begin_(c);
  }
}

policies::Decision PythonPolicy::decide(const policies::VisitContext& visit) {
  py::gil_scoped_acquire gil;
  Visit v;
  v.poi = visit.poi;
  v.hour = visit.hour;
  v.clock_s = visit.clock_s;
  v.gain_s = visit.gain_s;
  v.penalty_s = visit.penalty_s;
  v.proc_s = context_.proc_s;
  v.day = context_.day;
  if (context_.plan && visit.poi >= 1 &&
      static_cast<std::size_t>(visit.poi) <= context_.plan->poi_count()) {
    const auto& p = context_.plan->pois[static_cast<std::size_t>(visit.poi - 1)];
    v.x_m = p.x_m;
    v.y_m = p.y_m;
  }
  v.results = results_;
  return parse_decision(decide_(py::cast(std::move(v))));
}

void PythonPolicy::observe(const policies::VisitOutcome& visit) {
  py::gil_scoped_acquire gil;
  Outcome o{
      visit.poi,   visit.hour,   visit.clock_s,  std::string(policies::to_string(visit.decision)),
      visit.event, visit.gain_s, visit.penalty_s};
  auto object = py::cast(std::move(o));
  results_.append(object);
  if (!observe_.is_none()) observe_(object);
}

policies::MissionReport PythonPolicy::end_mission(const policies::MissionOutcome& outcome) {
  py::gil_scoped_acquire gil;
  if (!end_.is_none()) {
    py::dict m;
    m["day"] = outcome.day;
    m["start_clock_s"] = outcome.start_clock_s;
    m["mission_time_s"] = outcome.mission_time_s;
    m["daily_penalty_s"] = outcome.daily_penalty_s;
    m["visits"] = results_;
    end_(m);
  }
  return {};
}

}  // namespace staygo::python
