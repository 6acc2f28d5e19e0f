// The reproduction report: CSV rows against the DayRows they came from, determinism, the
// paper-setup §7 verdicts on crafted summaries, and the figures / self-contained HTML (with
// gnuplot).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/text.hpp"
#include "report/report.hpp"
#include "report/report_rows.hpp"
#include "report/summary.hpp"

namespace staygo::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kTraces = 2;
constexpr int kStableDays = 14;
constexpr int kChangingDays = 16;
constexpr int kChangeDay = 8;

// Known, distinct values per (experiment cell, trace, day), so a misplaced row shows.
sim::DayRow synthetic_row(std::size_t run, int trace, int day, int days) {
  sim::DayRow row;
  row.trace = trace;
  row.day = day;
  row.start_clock_s = 8 * 3600 + 17.25 * static_cast<double>(run % 7);
  row.oracle_time_s = 2900.0 + 7.0 * trace + 0.5 * static_cast<double>(run % 5);
  row.mission_time_s = row.oracle_time_s +
                       40.0 * static_cast<double>(run % 9 + 1) * (days - day) / days +
                       0.123456789 * day;
  row.ri_percent = 100.0 * (row.mission_time_s - row.oracle_time_s) / row.oracle_time_s;
  row.daily_penalty_s = 1.5 * day + trace;
  row.reset = trace == 1 && day == 2;
  row.go_count = static_cast<int>(run % 11) + day;
  row.event_count = 10 + trace;
  return row;
}

experiments::Reproduction synthetic(const std::set<std::string>& only = {}) {
  experiments::Reproduction r;
  r.setup = app::paper_setup();
  r.setup.traces = kTraces;
  auto defs = experiments::paper_experiments(r.setup);
  for (const auto& e : *defs) {
    if (only.empty() || only.count(e.id)) r.experiments.push_back(e);
  }
  r.scenario_names = {"out", "out-in", "in-out"};
  r.stable_days = kStableDays;
  r.changing_days = kChangingDays;
  r.change_day = kChangeDay;
  r.flight_description = "synthetic flight model";
  r.wall_s = 1.25;
  for (const auto& e : r.experiments) {
    auto& cells = r.cells.emplace_back();
    for (const auto& p : e.policies) {
      for (const auto& sc : r.scenario_names) {
        for (double proc : e.proc_times_s) {
          experiments::Run run;
          run.changing_world = e.changing_world;
          run.scenario = sc;
          run.proc_s = proc;
          run.policy = p;
          run.start_clock_s = 8 * 3600;
          const int days = e.changing_world ? kChangingDays : kStableDays;
          const std::size_t index = r.runs.size();
          for (int k = 0; k < kTraces; ++k) {
            auto& trace = run.by_trace.emplace_back();
            for (int d = 0; d < days; ++d) trace.push_back(synthetic_row(index, k, d, days));
          }
          r.missions_flown += 2 * kTraces * static_cast<std::size_t>(days);
          r.runs.push_back(std::move(run));
          cells.push_back({p.label, sc, proc, index});
        }
      }
    }
  }
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / fmt::format("staygo_report_{}_{}", getpid(), name);
  fs::remove_all(dir);
  return dir;
}

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

TEST(Report, CsvRowsMatchTheDayRows) {
  const auto r = synthetic();
  const auto dir = temp_dir("csv");
  auto written = write_report(r, summarize(r), {dir.string(), false});
  ASSERT_TRUE(written) << written.error().message;
  for (std::size_t e = 0; e < r.experiments.size(); ++e) {
    std::istringstream in(slurp(dir / (r.experiments[e].id + ".csv")));
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line.rfind("experiment,config,world,scenario,proc_time_s,trace,day,start_clock_s,"
                         "mission_time_s,oracle_time_s,ri_percent,reset,daily_penalty_s",
                         0),
              0u);
    std::size_t rows = 0;
    for (const auto& c : r.cells[e]) {
      const experiments::Run& run = r.runs[c.run];
      for (const auto& trace : run.by_trace) {
        for (const auto& expect : trace) {
          ASSERT_TRUE(std::getline(in, line)) << "missing rows in " << r.experiments[e].id;
          ++rows;
          const auto f = split_csv(line);
          ASSERT_EQ(f.size(), 15u) << line;
          EXPECT_EQ(f[0], r.experiments[e].id);
          EXPECT_EQ(f[1], c.policy);
          EXPECT_EQ(f[2], run.changing_world ? "changing" : "stable");
          EXPECT_EQ(f[3], c.scenario);
          EXPECT_NEAR(*parse_double(f[4]), c.proc_s, 1e-6);
          EXPECT_EQ(*parse_int(f[5]), expect.trace);
          EXPECT_EQ(*parse_int(f[6]), expect.day);
          EXPECT_NEAR(*parse_double(f[7]), expect.start_clock_s, 1e-6);
          EXPECT_NEAR(*parse_double(f[8]), expect.mission_time_s, 1e-6);
          EXPECT_NEAR(*parse_double(f[9]), expect.oracle_time_s, 1e-6);
          EXPECT_NEAR(*parse_double(f[10]), expect.ri_percent, 1e-6);
          EXPECT_EQ(*parse_int(f[11]), expect.reset ? 1 : 0);
          EXPECT_NEAR(*parse_double(f[12]), expect.daily_penalty_s, 1e-6);
          EXPECT_EQ(*parse_int(f[13]), expect.go_count);
          EXPECT_EQ(*parse_int(f[14]), expect.event_count);
        }
      }
    }
    EXPECT_FALSE(std::getline(in, line)) << "extra row: " << line;
    const std::size_t days = r.experiments[e].changing_world ? kChangingDays : kStableDays;
    EXPECT_EQ(rows, r.cells[e].size() * kTraces * days);
  }
  // summary.json is the summary, parsed back.
  EXPECT_EQ(json::parse(slurp(dir / "summary.json")), summarize(r));
  // No figures, no report without them.
  EXPECT_FALSE(fs::exists(dir / "figures"));
  EXPECT_FALSE(fs::exists(dir / "report.md"));
  fs::remove_all(dir);
}

TEST(Report, OnlyTheExperimentsReproduced) {
  const auto r = synthetic({"E1", "E3"});
  const auto dir = temp_dir("only");
  auto written = write_report(r, summarize(r), {dir.string(), false});
  ASSERT_TRUE(written) << written.error().message;
  EXPECT_TRUE(fs::exists(dir / "E1.csv"));
  EXPECT_TRUE(fs::exists(dir / "E3.csv"));
  EXPECT_FALSE(fs::exists(dir / "E2.csv"));
  EXPECT_FALSE(fs::exists(dir / "E5.csv"));
  EXPECT_NE(reproduction_command(r, "out").find("--only E1,E3"), std::string::npos);
  const auto md = report_markdown(r, summarize(r), "out", false);
  // E5 and E2 rows have no data here.
  for (const auto& row : compare_with_paper(summarize(r))) {
    if (row.result.rfind("learned vs", 0) == 0 || row.result == "changing world") {
      EXPECT_EQ(row.holds, "not run") << row.result;
    }
  }
  EXPECT_NE(md.find("not run"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Report, FigureDataAreTheMeansOverTraces) {
  const auto r = synthetic();
  for (std::size_t e = 0; e < r.experiments.size(); ++e) {
    const auto f = figure_data(r, e);
    ASSERT_EQ(f.y.size(), 3u);
    for (std::size_t s = 0; s < 3; ++s) {
      for (std::size_t k = 0; k < r.experiments[e].policies.size(); ++k) {
        for (std::size_t i = 0; i < f.x.size(); ++i) {
          // Independent: average the DayRows of the matching cell directly.
          const auto& label = r.experiments[e].policies[k].label;
          const experiments::Reproduction::Cell* cell = nullptr;
          for (const auto& c : r.cells[e]) {
            if (c.policy == label && c.scenario == r.scenario_names[s] &&
                (e != 4 || c.proc_s == f.x[i])) {
              cell = &c;
            }
          }
          ASSERT_NE(cell, nullptr);
          const experiments::Run& run = r.runs[cell->run];
          double expect = 0;
          if (f.id == "E5") {
            for (const auto& trace : run.by_trace) {
              for (int d = 12; d <= kStableDays - 1; ++d) {
                expect += trace[static_cast<std::size_t>(d)].mission_time_s / 60.0;
              }
            }
            expect /= kTraces * (kStableDays - 12);
          } else {
            for (const auto& trace : run.by_trace) expect += trace[i].ri_percent;
            expect /= kTraces;
          }
          EXPECT_NEAR(f.y[s][i][k], expect, 1e-9) << f.name << " " << label;
        }
      }
    }
    if (f.id == "E5") {
      EXPECT_EQ(f.series.back().label, "oracle");
      EXPECT_EQ(f.x, r.setup.proc_times_s);
    } else {
      EXPECT_EQ(f.x.size(), static_cast<std::size_t>(
                                r.experiments[e].changing_world ? kChangingDays : kStableDays));
    }
    EXPECT_EQ(f.change_day, r.experiments[e].changing_world ? kChangeDay : -1);
    EXPECT_NE(f.caption.find("(a) out scenario, (b) out-in scenario, (c) in-out scenario"),
              std::string::npos);
  }
  // The chosen configuration has one colour in every figure.
  EXPECT_EQ(figure_data(r, 0).series[5].colour, figure_data(r, 3).series[0].colour);  // reset1
  EXPECT_EQ(figure_data(r, 2).series[0].colour, figure_data(r, 4).series[0].colour);  // tree
}

TEST(Report, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(Report, AgreementBand) {
  EXPECT_TRUE(agrees(0.7, 0.7, 0.5));
  EXPECT_TRUE(agrees(1.1, 0.7, 0.5));   // within 0.5 points
  EXPECT_TRUE(agrees(2.5, 1.3, 0.5));   // within a factor of 2
  EXPECT_FALSE(agrees(3.0, 1.3, 0.5));  // neither
  EXPECT_FALSE(agrees(0.5, 3.1, 0.5));
  EXPECT_TRUE(agrees(0.0, 0.1, 0.5));
  EXPECT_FALSE(agrees(std::nan(""), 0.7, 0.5));
}

// A summary with the paper's own numbers and orderings.
json paper_like() {
  return json::parse(R"({
    "ri_tree_by_memory": {"8": 2.5, "12": 1.2, "16": 1.2, "20": 1.1, "inf": 1.0},
    "ri_tree_by_memory_after_day12": {"8": 1.8, "12": 0.7, "16": 0.7, "20": 0.6, "inf": 0.6},
    "convergence_day": {"out": 10, "out-in": 12, "in-out": 8},
    "convergence_plateau_ri": {"out": 0.5, "out-in": 0.3, "in-out": 0.9},
    "convergence_ri_percent": 1.0,
    "fpr": {"reset1": 0.1, "reset2": 3.1},
    "ri_after_day12_reset": {"out": {"reset1": 0.7, "reset2": 1.3},
                             "out-in": {"reset1": 0.3, "reset2": 0.7},
                             "in-out": {"reset1": 1.0, "reset2": 1.7}},
    "ri_by_regressor": {"tree": 0.7, "bayes": 4.8, "linear": 4.4},
    "policy_ri": {"out": {"go": 3.0, "wait": 6.0, "random": 4.0, "learned": 0.5},
                  "in-out": {"go": 7.0, "wait": 2.0, "random": 4.0, "learned": 0.5}},
    "gain_vs": {"wait": {"percent": 25.8, "minutes": 5.2, "max_minutes": 5.2, "scenario": "out-in", "proc_time_s": 12},
                "go": {"percent": 14.0, "minutes": 3.5, "max_minutes": 3.5, "scenario": "in-out", "proc_time_s": 12},
                "random": {"percent": 13.6, "minutes": 2.8, "max_minutes": 2.8, "scenario": "out", "proc_time_s": 12}},
    "adaptation": {"tree-H8": {"out": 3.0, "out-in": 2.0, "in-out": 3.5},
                   "tree-H12": {"out": 4.0, "out-in": 3.0, "in-out": 4.5},
                   "tree-Hinf": {"out": 9.0, "out-in": 6.0, "in-out": 9.5},
                   "tree-H12-reset1": {"out": 1.0, "out-in": 0.8, "in-out": 1.2},
                   "tree-H12-reset2": {"out": 1.5, "out-in": 1.0, "in-out": 1.6}},
    "configuration": {"regressor": "tree", "memory": "12"}
  })");
}

std::map<std::string, std::string> verdicts(const json& s) {
  std::map<std::string, std::string> out;
  for (const auto& row : compare_with_paper(s)) out[row.result + " | " + row.paper] = row.holds;
  return out;
}

const std::string kMemory =
    "stable world, tree, RI for H = 8, 12, 16, 20 (average of the 3 scenarios) | 1.8 %, 0.7 %, "
    "0.7 %, 0.6 %";
const std::string kConvergence = "learned policies reach the oracle's performance by | day 12";
const std::string kFpr = "FPR reset1 / reset2 | 0.1 % / 3.1 %";
const std::string kAfter12 =
    "RI after day 12, H = 12 reset1 vs reset2: out, out-in, in-out | 0.7 vs 1.3, 0.3 vs 0.7, 1.0 "
    "vs 1.7 %";
const std::string kRegressor =
    "RI of tree, bayes, linear (H = 12 reset1, stable) | 0.7 %, 4.8 %, 4.4 %";
const std::string kOut = "stable world, out scenario | Go better than Wait";
const std::string kInOut =
    "stable world, in-out scenario | Wait better than Go (before the change)";
const std::string kGain =
    "learned vs Wait, Go, Random, over procT | up to 25.8 %, 14.0 %, 13.6 % better; up to 5.2, "
    "3.5, 2.8 min saved";
const std::string kChanging =
    "changing world | reset variants adapt faster than H = 8; H = ∞ fails to adapt";

TEST(Report, EverySpecRowHoldsForThePapersOwnNumbers) {
  const auto v = verdicts(paper_like());
  ASSERT_EQ(v.size(), 9u);
  for (const auto& key :
       {kMemory, kConvergence, kFpr, kAfter12, kRegressor, kOut, kInOut, kGain, kChanging}) {
    ASSERT_TRUE(v.count(key)) << key;
    EXPECT_EQ(v.at(key), "yes") << key;
  }
}

TEST(Report, EveryRowIsNotRunWithoutItsData) {
  for (const auto& row : compare_with_paper(json::object())) {
    EXPECT_EQ(row.holds, "not run") << row.result;
    EXPECT_EQ(row.ours, "not run") << row.result;
    EXPECT_FALSE(row.note.empty());
  }
}

TEST(Report, VerdictsFollowTheStatedRule) {
  auto s = paper_like();
  // The memory row compares the means after day 12 (like the paper's converged numbers).
  s["ri_tree_by_memory_after_day12"]["8"] = 0.5;  // H = 8 no longer worse than any larger
  EXPECT_EQ(verdicts(s).at(kMemory), "no");
  s["ri_tree_by_memory_after_day12"]["8"] = 5.0;  // worse, but not within 2x / 0.5 pp of 1.8
  EXPECT_EQ(verdicts(s).at(kMemory), "partly");
  s["ri_tree_by_memory_after_day12"]["8"] = 0.65;  // worse than 20 only
  EXPECT_EQ(verdicts(s).at(kMemory), "partly");
  s = paper_like();
  s["ri_tree_by_memory"]["8"] = 0.1;  // the days 1-30 means are shown, not judged
  EXPECT_EQ(verdicts(s).at(kMemory), "yes");
  s.erase("ri_tree_by_memory_after_day12");
  EXPECT_EQ(verdicts(s).at(kMemory), "not run");

  s = paper_like();
  s["convergence_day"] = {{"out", 20}, {"out-in", -1}, {"in-out", 5}};
  EXPECT_EQ(verdicts(s).at(kConvergence), "partly");
  s["convergence_day"] = {{"out", 15}, {"out-in", 16}, {"in-out", 13}};
  EXPECT_EQ(verdicts(s).at(kConvergence), "partly");
  s["convergence_day"] = {{"out", -1}, {"out-in", 14}, {"in-out", -1}};
  EXPECT_EQ(verdicts(s).at(kConvergence), "no");
  // Converged early, but to a plateau above the setup's threshold: not the oracle's level.
  s = paper_like();
  s["convergence_plateau_ri"]["in-out"] = 1.4;
  EXPECT_EQ(verdicts(s).at(kConvergence), "partly");

  s = paper_like();
  s["fpr"] = {{"reset1", 3.0}, {"reset2", 0.5}};
  EXPECT_EQ(verdicts(s).at(kFpr), "no");
  s["fpr"] = {{"reset1", 0.0}, {"reset2", 0.9}};  // ordering holds, 0.9 vs 3.1 outside the band
  EXPECT_EQ(verdicts(s).at(kFpr), "partly");

  s = paper_like();
  s["ri_after_day12_reset"]["out-in"]["reset1"] = 0.9;
  s["ri_after_day12_reset"]["in-out"]["reset1"] = 2.0;
  EXPECT_EQ(verdicts(s).at(kAfter12), "partly");

  s = paper_like();
  s["ri_by_regressor"]["tree"] = 5.0;
  EXPECT_EQ(verdicts(s).at(kRegressor), "no");

  s = paper_like();
  s["policy_ri"]["out"]["go"] = 7.0;
  s["policy_ri"]["in-out"]["wait"] = 8.0;
  EXPECT_EQ(verdicts(s).at(kOut), "no");
  EXPECT_EQ(verdicts(s).at(kInOut), "no");
  // Without E5 the stable phase of E4 answers.
  s.erase("policy_ri");
  s["policy_ri_changing"]["out"]["go"]["before_change"] = 1.0;
  s["policy_ri_changing"]["out"]["wait"]["before_change"] = 2.0;
  EXPECT_EQ(verdicts(s).at(kOut), "yes");
  EXPECT_EQ(verdicts(s).at(kInOut), "not run");

  s = paper_like();
  s["gain_vs"]["wait"]["percent"] = -1.0;
  EXPECT_EQ(verdicts(s).at(kGain), "partly");
  s["gain_vs"]["go"]["percent"] = -1.0;
  s["gain_vs"]["random"]["percent"] = -1.0;
  EXPECT_EQ(verdicts(s).at(kGain), "no");

  s = paper_like();
  s["adaptation"]["tree-H12"]["out"] = 9.5;  // H = inf is not the worst in "out"
  EXPECT_EQ(verdicts(s).at(kChanging), "partly");
  for (const std::string sc : {"out", "out-in", "in-out"})
    s["adaptation"]["tree-H12-reset2"][sc] = 5.0;
  EXPECT_EQ(verdicts(s).at(kChanging), "no");
}

TEST(Report, MarkdownHasEveryRowWithItsVerdict) {
  const auto r = synthetic();
  auto s = paper_like();
  s["policy_ri"]["out"]["go"] = 7.0;  // one crafted failure
  const auto md = report_markdown(r, s, "results", false);
  std::map<std::string, std::string> expect = {
      {"stable world, tree, RI for H = 8, 12, 16, 20", "yes"},
      {"learned policies reach the oracle's performance by", "yes"},
      {"FPR reset1 / reset2", "yes"},
      {"RI after day 12, H = 12 reset1 vs reset2", "yes"},
      {"RI of tree, bayes, linear", "yes"},
      {"stable world, out scenario", "no"},
      {"stable world, in-out scenario", "yes"},
      {"learned vs Wait, Go, Random", "yes"},
      {"changing world", "yes"}};
  std::istringstream in(md);
  std::string line;
  std::size_t found = 0;
  while (std::getline(in, line)) {
    for (const auto& [start, verdict] : expect) {
      if (line.rfind("| " + start, 0) == 0) {
        ++found;
        EXPECT_NE(line.find(" | " + verdict + " | "), std::string::npos) << line;
      }
    }
  }
  EXPECT_EQ(found, expect.size());
  EXPECT_NE(md.find("staygo reproduce --out results"), std::string::npos);
  EXPECT_NE(md.find("synthetic flight model"), std::string::npos);
  EXPECT_NE(md.find("out at 08:00:00"), std::string::npos);
  EXPECT_NE(md.find("Traces: 2"), std::string::npos);
}

TEST(Report, ValidationRunsAreTabulated) {
  auto r = synthetic({"E1"});
  EXPECT_EQ(report_markdown(r, summarize(r), "results", false).find("Validation scenarios"),
            std::string::npos);
  sim::ValidationRun v;
  v.name = "V1 procT 8 s";
  v.tasks.proc_s = 8;
  v.decisions = {policies::Decision::go, policies::Decision::wait, policies::Decision::go};
  v.events = {true, false, false};
  v.result.mission_time_s = 633.14;
  v.penalty_s = 12.04;
  r.v1.push_back(v);
  const auto md = report_markdown(r, summarize(r), "results", false);
  EXPECT_NE(md.find("| V1 procT 8 s | 8 | 2 / 1 | 1 | 633.1 | 12.0 |"), std::string::npos) << md;
}

TEST(Report, MissingGnuplotIsAnErrorNamingTheFigure) {
  const auto r = synthetic({"E1"});
  const auto dir = temp_dir("nognuplot");
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", (dir / "empty").c_str(), 1);
  auto written = write_report(r, summarize(r), {dir.string(), true});
  setenv("PATH", path.c_str(), 1);
  ASSERT_FALSE(written);
  EXPECT_NE(written.error().message.find("E1_past_fixed"), std::string::npos);
  EXPECT_NE(written.error().message.find("gnuplot"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Report, FiguresAndSelfContainedHtml) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not on PATH";
  const auto r = synthetic();
  const auto s = summarize(r);
  const auto a = temp_dir("a");
  auto first = write_report(r, s, {a.string(), true});
  ASSERT_TRUE(first) << first.error().message;
  std::map<std::string, std::string> before;
  for (const auto& file : *first) before[file] = slurp(file);
  auto second = write_report(r, s, {a.string(), true});
  ASSERT_TRUE(second) << second.error().message;
  EXPECT_EQ(*first, *second);
  // Byte-identical outputs for identical inputs (gnuplot's SVG included).
  for (const auto& file : *second) EXPECT_EQ(before[file], slurp(file)) << file;
  // With --png, a PNG beside each SVG, and the SVGs as without it (the script resets between).
  const auto b = temp_dir("b");
  auto with_png = write_report(r, s, {b.string(), true, true});
  ASSERT_TRUE(with_png) << with_png.error().message;
  EXPECT_EQ(with_png->size(), first->size() + 5);

  const std::string html = slurp(a / "report.html");
  for (const char* name : {"E1_past_fixed", "E2_past_chng", "E3_prob_prediction", "E4_policy_chng",
                           "E5_comp_policy"}) {
    EXPECT_FALSE(fs::exists(a / "figures" / (std::string(name) + ".png"))) << name;
    const std::string png = slurp(b / "figures" / (std::string(name) + ".png"));
    ASSERT_GE(png.size(), 8u) << name;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
    const std::string svg = slurp(a / "figures" / (std::string(name) + ".svg"));
    EXPECT_TRUE(svg == slurp(b / "figures" / (std::string(name) + ".svg"))) << name;
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << name;
    EXPECT_NE(svg.find("(a) out scenario"), std::string::npos) << name;
    EXPECT_TRUE(fs::exists(a / "figures" / (std::string(name) + ".dat")));
    EXPECT_TRUE(fs::exists(a / "figures" / (std::string(name) + ".gp")));
    // The HTML carries this very SVG.
    EXPECT_NE(html.find("data:image/svg+xml;base64," + base64(svg) + "\""), std::string::npos)
        << name;
  }
  // Self-contained: every src= is a data: URI, nothing linked in.
  for (std::size_t at = html.find("src="); at != std::string::npos;
       at = html.find("src=", at + 1)) {
    EXPECT_EQ(html.compare(at, 10, "src=\"data:"), 0) << html.substr(at, 40);
  }
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  const std::string md = slurp(a / "report.md");
  EXPECT_NE(md.find("![E3_prob_prediction](figures/E3_prob_prediction.svg)"), std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
}

// One gnuplot process draws every figure (run_gnuplot_batch): each PNG and SVG must have the
// bytes a gnuplot of its own draws from the same script (the svg terminal's colour state is
// reset between figures).
TEST(Report, BatchedFiguresAreThoseOfOneGnuplotEach) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not on PATH";
  const auto r = synthetic();
  const auto a = temp_dir("batch");
  auto written = write_report(r, summarize(r), {a.string(), true, true});
  ASSERT_TRUE(written) << written.error().message;
  const fs::path figures = fs::absolute(a / "figures");
  for (std::size_t e = 0; e < r.experiments.size(); ++e) {
    const std::string name = figure_data(r, e).name;
    const fs::path alone = a / ("alone-" + name);
    fs::create_directories(alone);
    const std::string cmd =
        fmt::format("cd '{}' && gnuplot -e \"set loadpath '{}'\" '{}' 2>&1", alone.string(),
                    figures.string(), (figures / (name + ".gp")).string());
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    for (const std::string& ext : image_extensions(true)) {
      const std::string own = slurp(alone / (name + ext));
      ASSERT_FALSE(own.empty()) << name << ext;
      EXPECT_TRUE(own == slurp(figures / (name + ext))) << name << ext;
    }
  }
  fs::remove_all(a);
}

// staygo reproduce hands each experiment to a ReportWriter as soon as it is flown (its figure
// and CSV start at once): in any order, the files are write_report's, byte for byte, listed
// in the same order.
TEST(Report, AWriterFedExperimentByExperimentWritesWhatWriteReportWrites) {
  const bool figures = have_gnuplot();
  const auto r = synthetic();
  const auto s = summarize(r);
  const auto whole = temp_dir("whole");
  const auto fed = temp_dir("fed");
  auto expected = write_report(r, s, {whole.string(), figures});
  ASSERT_TRUE(expected) << expected.error().message;
  std::vector<std::string> written;
  {
    ReportWriter writer({fed.string(), figures});
    for (std::size_t e : {3, 0, 4}) writer.experiment_flown(r, e);  // E2, E3 left to finish()
    auto done = writer.finish(r, s);
    ASSERT_TRUE(done) << done.error().message;
    written = *done;
  }
  ASSERT_EQ(written.size(), expected->size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    const fs::path a = (*expected)[i];
    const fs::path b = written[i];
    EXPECT_EQ(fs::relative(a, whole), fs::relative(b, fed));
    std::string want = slurp(a);
    // report.md and .html name their folder in the reproduction command.
    for (auto at = want.find(whole.string()); at != std::string::npos;
         at = want.find(whole.string(), at))
      want.replace(at, whole.string().size(), fed.string());
    EXPECT_TRUE(want == slurp(b)) << b;
  }
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fed)) files += entry.is_regular_file();
  EXPECT_EQ(files, written.size());  // nothing else left behind (no staging folder)
  fs::remove_all(whole);
  fs::remove_all(fed);
}

// A failing script is named in the error, even when it is not the batch's first.
TEST(Report, BatchNamesTheFigureGnuplotFailedOn) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not on PATH";
  const auto dir = temp_dir("batchfail");
  fs::create_directories(dir);
  std::ofstream(dir / "good.gp") << "set terminal pngcairo\nset output 'good.png'\nplot x\n"
                                    "set terminal svg\nset output 'good.svg'\nplot x\n";
  std::ofstream(dir / "bad.gp") << "plot no_such_function(x)\n";
  std::vector<std::map<std::string, std::string>> images;
  std::vector<std::string> written;
  const auto status = run_gnuplot_batch(dir, {"good", "bad"}, true, &images, &written);
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("figure bad: gnuplot failed"), std::string::npos)
      << status.error().message;
  EXPECT_NE(status.error().message.find("no_such_function"), std::string::npos)
      << status.error().message;
  EXPECT_EQ(status.error().message.find('\n'), std::string::npos) << status.error().message;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace staygo::report
