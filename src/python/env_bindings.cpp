// Bindings of the RL environment's core (env_core.hpp): one environment, and many stepped in
// one call (RL code is step-bound: one call for n environments pays Python's overhead once).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "python/env_core.hpp"
#include "python/options.hpp"
#include "sim/campaign.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace staygo::python {
namespace {

std::unique_ptr<EnvCore> make_core(const py::dict& options, int trace, int day, int days,
                                   int history, double neighbourhood_m) {
  CLI::App app;
  cli::SetupOptions setup;
  setup.add_to(app);
  apply_options(app, options, "StayGoEnv");
  auto resolved = value_or_raise(cli::resolve(setup));
  // The benchmark's way: every world flown for `days` days, a shorter one holding its last.
  if (days < 0) throw py::value_error("days: a number of days >= 1 (0: the world's)");
  if (days > 0) resolved.world = resolved.world->extended(days);
  if (trace < 0) throw py::value_error("trace: trace indices start at 0");
  if (day < 0 || day >= resolved.world->day_count())
    throw py::value_error(fmt::format("day {} is outside the world's days 0..{}", day,
                                      resolved.world->day_count() - 1));
  if (history < 1) throw py::value_error("history: at least 1 outcome per (POI, hour)");
  if (!(neighbourhood_m >= 0)) throw py::value_error("neighbourhood_m: a distance >= 0");
  return std::make_unique<EnvCore>(std::move(resolved), trace, day,
                                   EnvConfig{history, neighbourhood_m});
}

py::array_t<double> observation(const EnvCore& env) {
  const auto& o = env.observation();
  return py::array_t<double>(static_cast<py::ssize_t>(o.size()), o.data());
}

py::dict info(const EnvCore& env) {
  py::dict d("p"_a = env.p(), "oracle_action"_a = env.oracle_action(), "day"_a = env.day(),
             "trace"_a = env.trace());
  if (env.done()) {
    d["mission_time_s"] = env.mission_time_s();
    d["oracle_time_s"] = env.oracle_time_s();
    d["ri"] = sim::relative_increase_percent(env.mission_time_s(), env.oracle_time_s());
  }
  return d;
}

void check_action(int action) {
  if (action != 0 && action != 1)
    throw py::value_error(fmt::format("action {}: 0 (stay) or 1 (go)", action));
}

class VecCore {
 public:
  std::vector<std::unique_ptr<EnvCore>> envs;

  py::array_t<double> observations() const {
    py::array_t<double> out(
        {static_cast<py::ssize_t>(envs.size()), static_cast<py::ssize_t>(kObservationSize)});
    auto a = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < envs.size(); ++i) {
      const auto& o = envs[i]->observation();
      for (std::size_t j = 0; j < o.size(); ++j)
        a(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = o[j];
    }
    return out;
  }
};

}  // namespace

void bind_env(py::module_& m) {
  py::class_<EnvCore>(m, "_EnvCore")
      .def(py::init(&make_core), py::arg("options"), py::arg("trace"), py::arg("day"),
           py::arg("days"), py::arg("history"), py::arg("neighbourhood_m"))
      .def(
          "reset",
          [](EnvCore& env, std::optional<int> trace, std::optional<int> day) {
            if (trace && *trace < 0) throw py::value_error("trace: trace indices start at 0");
            if (day && (*day < 0 || *day >= env.day_count()))
              throw py::value_error(fmt::format("day {} is outside the world's days 0..{}", *day,
                                                env.day_count() - 1));
            env.reset(trace, day);
            return py::make_tuple(observation(env), info(env));
          },
          py::arg("trace") = py::none(), py::arg("day") = py::none())
      .def("step",
           [](EnvCore& env, int action) {
             check_action(action);
             if (env.done()) throw py::value_error("step() after the episode ended: reset()");
             const double reward = env.step(action);
             auto d = info(env);
             d["event"] = env.last_event();
             return py::make_tuple(observation(env), reward, env.done(), false, d);
           })
      .def("_time_cpp_steps",
           [](EnvCore& env, int n, int action) {
             // The median of n steps timed one by one in C++ (resets untimed), for the
             // Python-vs-C++ ratio of python/examples/speed.py.
             std::vector<double> s;
             s.reserve(static_cast<std::size_t>(n));
             py::gil_scoped_release release;
             for (int i = 0; i < n; ++i) {
               if (env.done()) env.reset(std::nullopt, std::nullopt);
               const auto t0 = std::chrono::steady_clock::now();
               env.step(action);
               s.push_back(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
             }
             std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2),
                              s.end());
             return s[s.size() / 2];
           })
      .def_property_readonly("poi_count", &EnvCore::poi_count)
      .def_property_readonly("day_count", &EnvCore::day_count)
      .def_property_readonly("start_clock_s", &EnvCore::start_clock_s)
      .def_property_readonly("observation_size", [](const EnvCore&) { return kObservationSize; })
      .def_property_readonly("world_name", [](const EnvCore& e) { return e.world().name(); });

  py::class_<VecCore>(m, "_VecCore")
      .def(py::init([](const py::dict& options, const std::vector<int>& traces, int day, int days,
                       int history, double neighbourhood_m) {
             if (traces.empty()) throw py::value_error("traces: at least one environment");
             VecCore v;
             for (int t : traces)
               v.envs.push_back(make_core(options, t, day, days, history, neighbourhood_m));
             return v;
           }),
           py::arg("options"), py::arg("traces"), py::arg("day"), py::arg("days"),
           py::arg("history"), py::arg("neighbourhood_m"))
      .def("reset",
           [](VecCore& v) {
             for (auto& e : v.envs) e->reset(std::nullopt, std::nullopt);
             return v.observations();
           })
      .def("step",
           [](VecCore& v,
              const py::array_t<int, py::array::c_style | py::array::forcecast>& actions) {
             const auto n = static_cast<py::ssize_t>(v.envs.size());
             if (actions.ndim() != 1 || actions.shape(0) != n)
               throw py::value_error(fmt::format("actions: one per environment ({})", n));
             auto act = actions.unchecked<1>();
             for (py::ssize_t i = 0; i < n; ++i) check_action(act(i));
             py::array_t<double> rewards(n), mission(n), oracle(n), p(n);
             py::array_t<bool> done(n);
             py::array_t<int> oracle_action(n);
             auto r = rewards.mutable_unchecked<1>();
             auto d = done.mutable_unchecked<1>();
             auto mt = mission.mutable_unchecked<1>();
             auto ot = oracle.mutable_unchecked<1>();
             for (py::ssize_t i = 0; i < n; ++i) {
               auto& env = *v.envs[static_cast<std::size_t>(i)];
               r(i) = env.step(act(i));
               d(i) = env.done();
               mt(i) = d(i) ? env.mission_time_s() : std::nan("");
               ot(i) = d(i) ? env.oracle_time_s() : std::nan("");
               if (d(i)) env.reset(std::nullopt, std::nullopt);  // the next day's mission
             }
             auto pp = p.mutable_unchecked<1>();
             auto oa = oracle_action.mutable_unchecked<1>();
             for (py::ssize_t i = 0; i < n; ++i) {
               pp(i) = v.envs[static_cast<std::size_t>(i)]->p();
               oa(i) = v.envs[static_cast<std::size_t>(i)]->oracle_action();
             }
             return py::make_tuple(
                 v.observations(), rewards, done,
                 py::dict("p"_a = p, "oracle_action"_a = oracle_action,
                          "mission_time_s"_a = mission, "oracle_time_s"_a = oracle));
           })
      .def_property_readonly("size", [](const VecCore& v) { return v.envs.size(); })
      .def_property_readonly("poi_count", [](const VecCore& v) { return v.envs[0]->poi_count(); })
      .def_property_readonly("day_count", [](const VecCore& v) { return v.envs[0]->day_count(); });
}

}  // namespace staygo::python
