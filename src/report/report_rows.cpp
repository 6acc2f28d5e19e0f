#include "report/report_rows.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/text.hpp"
#include "report/summary.hpp"

namespace staygo::report {

bool agrees(double ours, double paper, double absolute_tolerance) {
  if (!std::isfinite(ours)) return false;
  if (std::abs(ours - paper) <= absolute_tolerance) return true;
  return paper > 0 && ours > 0 && ours <= paper * kAgreeFactor && ours >= paper / kAgreeFactor;
}

std::string verdict_rule() {
  return fmt::format(
      "A row holds (**yes**) when its qualitative claim (the ordering or comparison the paper "
      "draws) holds in every scenario and every number is within a factor of {:g} of the "
      "paper's or within {:g} percentage points ({:g} min for minutes); **partly** when the "
      "claim holds in some scenarios only, or holds but a number is outside that band; **no** "
      "when the claim holds in no scenario. For the convergence day: yes when every scenario "
      "converges by day 12, partly when some do or all converge later, no otherwise.",
      kAgreeFactor, kAgreePercentPoints, kAgreeMinutes);
}

namespace {

using nlohmann::json;

const json* find(const json& j, std::initializer_list<std::string> path) {
  const json* p = &j;
  for (const auto& k : path) {
    if (!p->is_object() || !p->contains(k)) return nullptr;
    p = &(*p)[k];
  }
  return p;
}

std::optional<double> number(const json& j, std::initializer_list<std::string> path) {
  const json* p = find(j, path);
  if (!p || !p->is_number()) return std::nullopt;
  return p->get<double>();
}

// The paper's number, from summary["paper"] when present, else the paper-setup §7 value.
double paper_number(const json& s, std::initializer_list<std::string> path, double spec) {
  const json* paper = find(s, {"paper"});
  if (!paper) return spec;
  return number(*paper, path).value_or(spec);
}

std::string pct(std::optional<double> v) {
  return v && std::isfinite(*v) ? fmt::format("{:.2f} %", *v) : std::string("n/a");
}
std::string num2(std::optional<double> v) {
  return v && std::isfinite(*v) ? fmt::format("{:.2f}", *v) : std::string("n/a");
}

std::string memory_title(const std::string& m) { return m == "inf" ? "∞" : m; }

std::string verdict(int held, int total, bool numbers_agree) {
  if (total == 0 || held == 0) return "no";
  if (held < total) return "partly";
  return numbers_agree ? "yes" : "partly";
}

// Scenario names present in an object keyed by scenario, in the paper's order first.
std::vector<std::string> scenarios_in(const json& obj) {
  std::vector<std::string> out;
  for (const std::string sc : {"out", "out-in", "in-out"}) {
    if (obj.contains(sc)) out.push_back(sc);
  }
  for (const auto& [k, v] : obj.items()) {
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  }
  return out;
}

PaperComparison not_run(std::string result, std::string paper, std::string note) {
  return {std::move(result), "not run", std::move(paper), "not run", std::move(note)};
}

PaperComparison memory_row(const json& s) {
  PaperComparison row{"stable world, tree, RI for H = 8, 12, 16, 20 (average of the 3 scenarios)",
                      "", "1.8 %, 0.7 %, 0.7 %, 0.6 %", "",
                      "Compared like with like: the paper's numbers describe the policies once "
                      "learning has converged, so ours are the mean over days 12–30 (the mean "
                      "over days 1–30, in brackets, also counts the first days' learning). Our "
                      "RI scale follows from our penaltyT/procT ratio (kinematic GUIDED model, "
                      "50 m legs) and our regions and start clocks, none published by the "
                      "authors; what must hold is that H = 8 is visibly worse than the larger "
                      "memories."};
  const json* by = find(s, {"ri_tree_by_memory_after_day12"});
  const json* all_days = find(s, {"ri_tree_by_memory"});
  if (!by || !by->is_object()) return not_run(row.result, row.paper, row.note);
  std::vector<std::string> parts;
  for (const auto& [m, v] : by->items()) parts.push_back(m);
  // Numeric memories in increasing order, then inf.
  std::sort(parts.begin(), parts.end(), [](const std::string& a, const std::string& b) {
    auto key = [](const std::string& m) {
      auto v = parse_double(m);
      return v ? *v : std::numeric_limits<double>::infinity();
    };
    return key(a) < key(b);
  });
  std::vector<std::string> shown;
  for (const auto& m : parts) {
    const auto whole = all_days ? number(*all_days, {m}) : std::nullopt;
    shown.push_back(fmt::format("{}: {}{}", memory_title(m), pct(number(*by, {m})),
                                whole ? fmt::format(" ({})", pct(whole)) : std::string()));
  }
  row.ours = fmt::format("{} (days 12–30; days 1–30 in brackets)", fmt::join(shown, ", "));
  const std::vector<std::pair<std::string, double>> paper = {
      {"8", 1.8}, {"12", 0.7}, {"16", 0.7}, {"20", 0.6}};
  const auto h8 = number(*by, {"8"});
  bool all = true;
  int larger = 0, held = 0;
  for (const auto& [m, spec] : paper) {
    const auto v = number(*by, {m});
    all = all && v &&
          agrees(*v, paper_number(s, {"ri_tree_by_memory", m}, spec), kAgreePercentPoints);
    if (m != "8" && v && h8) {
      ++larger;
      held += *h8 > *v;
    }
  }
  if (!h8 || larger == 0) {
    row.holds = "not run";
    return row;
  }
  row.holds = verdict(held, larger, all);
  return row;
}

PaperComparison convergence_row(const json& s) {
  PaperComparison row{
      "learned policies reach the oracle's performance by", "", "day 12", "",
      fmt::format(
          "H = 12, a rule robust to the noise of a 20-trace mean: a scenario has converged from "
          "the day after the last day whose mean RI lies above its plateau (the mean over the "
          "second half of the run, in brackets) by more than {:g} standard errors (a one-sided "
          "test, family-wise about 95 % over 30 days). The plain rule \"stays below 1 % from\" "
          "(second list) is moved to days 28–29 by single noisy days of scenarios whose "
          "plateau is near 1 %; the paper reads the day off its figure.",
          kConvergenceZ)};
  const json* c = find(s, {"convergence_day"});
  if (!c || !c->is_object() || c->empty()) return not_run(row.result, row.paper, row.note);
  const json* plateau = find(s, {"convergence_plateau_ri"});
  const json* plain = find(s, {"convergence_day_below_threshold"});
  std::vector<std::string> shown, plain_shown;
  int by12 = 0, converged = 0, total = 0;
  for (const auto& sc : scenarios_in(*c)) {
    const auto d = number(*c, {sc});
    const auto level = plateau ? number(*plateau, {sc}) : std::nullopt;
    ++total;
    // Converged to the oracle: a plateau below the setup's threshold.
    const bool low = !level || *level < number(s, {"convergence_ri_percent"}).value_or(1.0);
    if (d && *d >= 0 && low) {
      ++converged;
      by12 += *d <= 12;
    }
    shown.push_back(fmt::format("{}: day {}{}", sc, d ? fmt::format("{:.0f}", *d) : "?",
                                level ? fmt::format(" ({})", pct(level)) : std::string()));
    if (plain) {
      const auto p = number(*plain, {sc});
      plain_shown.push_back(p && *p >= 0 ? fmt::format("{}: day {:.0f}", sc, *p)
                                         : fmt::format("{}: never", sc));
    }
  }
  row.ours = fmt::format("{}", fmt::join(shown, ", "));
  if (!plain_shown.empty())
    row.ours += fmt::format("; below 1 % from: {}", fmt::join(plain_shown, ", "));
  row.holds = by12 == total ? "yes" : (by12 > 0 || converged == total) ? "partly" : "no";
  return row;
}

PaperComparison fpr_row(const json& s) {
  PaperComparison row{"FPR reset1 / reset2", "", "0.1 % / 3.1 %", "",
                      "False resets follow how much our daily penalty (hindsight regret, our "
                      "choice) varies between days; reset2's Isolation Forest flags about 1 % of "
                      "any window by construction (contamination = 0.01), reset1 only a new "
                      "maximum."};
  const auto r1 = number(s, {"fpr", "reset1"});
  const auto r2 = number(s, {"fpr", "reset2"});
  if (!r1 || !r2) return not_run(row.result, row.paper, row.note);
  row.ours = fmt::format("{} / {}", pct(r1), pct(r2));
  const bool numbers = agrees(*r1, paper_number(s, {"fpr", "reset1"}, 0.1), kAgreePercentPoints) &&
                       agrees(*r2, paper_number(s, {"fpr", "reset2"}, 3.1), kAgreePercentPoints);
  row.holds = verdict(*r1 < *r2 ? 1 : 0, 1, numbers);
  return row;
}

PaperComparison after12_row(const json& s) {
  PaperComparison row{"RI after day 12, H = 12 reset1 vs reset2: out, out-in, in-out", "",
                      "0.7 vs 1.3, 0.3 vs 0.7, 1.0 vs 1.7 %", "",
                      "Each false reset after day 12 costs a relearning phase, so these averages "
                      "follow the FPR row and the spread of our 20 traces."};
  const json* a = find(s, {"ri_after_day12_reset"});
  if (!a || !a->is_object() || a->empty()) return not_run(row.result, row.paper, row.note);
  const std::map<std::string, std::pair<double, double>> spec = {
      {"out", {0.7, 1.3}}, {"out-in", {0.3, 0.7}}, {"in-out", {1.0, 1.7}}};
  std::vector<std::string> shown;
  int held = 0, total = 0;
  bool numbers = true;
  for (const auto& sc : scenarios_in(*a)) {
    const auto r1 = number(*a, {sc, "reset1"});
    const auto r2 = number(*a, {sc, "reset2"});
    shown.push_back(fmt::format("{}: {} vs {}", sc, num2(r1), num2(r2)));
    if (!r1 || !r2) continue;
    ++total;
    held += *r1 < *r2;
    if (auto it = spec.find(sc); it != spec.end()) {
      numbers =
          numbers &&
          agrees(*r1, paper_number(s, {"ri_after_day12_reset", sc, "reset1"}, it->second.first),
                 kAgreePercentPoints) &&
          agrees(*r2, paper_number(s, {"ri_after_day12_reset", sc, "reset2"}, it->second.second),
                 kAgreePercentPoints);
    }
  }
  row.ours = fmt::format("{} %", fmt::join(shown, ", "));
  row.holds = total ? verdict(held, total, numbers) : "not run";
  return row;
}

PaperComparison regressor_row(const json& s) {
  PaperComparison row{"RI of tree, bayes, linear (H = 12 reset1, stable)", "",
                      "0.7 %, 4.8 %, 4.4 %", "",
                      "Linear and Bayesian ridge fit one plane in (POI number, hour), which cannot "
                      "follow our red region in the middle of the path while a tree can; how much "
                      "worse they are depends on that layout, our choice."};
  const auto tree = number(s, {"ri_by_regressor", "tree"});
  const auto bayes = number(s, {"ri_by_regressor", "bayes"});
  const auto linear = number(s, {"ri_by_regressor", "linear"});
  if (!tree || !bayes || !linear) return not_run(row.result, row.paper, row.note);
  row.ours = fmt::format("{}, {}, {}", pct(tree), pct(bayes), pct(linear));
  const bool numbers =
      agrees(*tree, paper_number(s, {"ri_by_regressor", "tree"}, 0.7), kAgreePercentPoints) &&
      agrees(*bayes, paper_number(s, {"ri_by_regressor", "bayes"}, 4.8), kAgreePercentPoints) &&
      agrees(*linear, paper_number(s, {"ri_by_regressor", "linear"}, 4.4), kAgreePercentPoints);
  row.holds = verdict((*tree < *bayes) + (*tree < *linear), 2, numbers);
  return row;
}

// RI (%) of a static policy in the stable world: E5 at the default procT over days 12–30,
// else E4 before the change.
std::optional<double> stable_policy_ri(const json& s, const std::string& sc, const std::string& p,
                                       std::string* where) {
  if (auto v = number(s, {"policy_ri", sc, p})) {
    *where = "days 12–30, E5 at the default procT";
    return v;
  }
  if (auto v = number(s, {"policy_ri_changing", sc, p, "before_change"})) {
    *where = "E4 before the change";
    return v;
  }
  return std::nullopt;
}

PaperComparison wait_go_row(const json& s, const std::string& sc, bool go_wins) {
  PaperComparison row;
  row.result = go_wins ? "stable world, out scenario" : "stable world, in-out scenario";
  row.paper = go_wins ? "Go better than Wait" : "Wait better than Go (before the change)";
  row.note = go_wins ? "Going wins when a wrong go at p = 0.6 costs less than a useless wait at "
                       "p = 0.1, which depends on our flight model's penaltyT against procT = 10 s."
                     : "Wait wins only if most in-out visits see p = 0.6, which our start-clock "
                       "rule (half the oracle's mission before 16:00) and our regions decide.";
  std::string where;
  const auto go = stable_policy_ri(s, sc, "go", &where);
  const auto wait = stable_policy_ri(s, sc, "wait", &where);
  if (!go || !wait) return not_run(row.result, row.paper, row.note);
  row.ours = fmt::format("RI Go {}, Wait {} ({})", pct(go), pct(wait), where);
  const bool holds = go_wins ? *go < *wait : *wait < *go;
  row.holds = holds ? "yes" : "no";
  return row;
}

PaperComparison gain_row(const json& s) {
  PaperComparison row{"learned vs Wait, Go, Random, over procT", "",
                      "up to 25.8 %, 14.0 %, 13.6 % better; up to 5.2, 3.5, 2.8 min saved", "",
                      "The gains grow with procT and with the cost of a wrong go, both set by our "
                      "flight model and mission geometry, so the best case (scenario, procT) and "
                      "its size need not be the paper's."};
  const json* g = find(s, {"gain_vs"});
  if (!g) return not_run(row.result, row.paper, row.note);
  const std::vector<std::tuple<std::string, double, double>> spec = {
      {"wait", 25.8, 5.2}, {"go", 14.0, 3.5}, {"random", 13.6, 2.8}};
  std::vector<std::string> percents, minutes;
  int held = 0;
  bool numbers = true;
  for (const auto& [b, p, m] : spec) {
    const auto percent = number(*g, {b, "percent"});
    auto mins = number(*g, {b, "max_minutes"});
    if (!mins) mins = number(*g, {b, "minutes"});
    if (!percent || !mins) return not_run(row.result, row.paper, row.note);
    const json* at = find(*g, {b, "scenario"});
    const auto proc = number(*g, {b, "proc_time_s"});
    percents.push_back(
        at && at->is_string() && proc
            ? fmt::format("{:.1f} % ({}, procT {:g} s)", *percent, at->get<std::string>(), *proc)
            : fmt::format("{:.1f} %", *percent));
    minutes.push_back(fmt::format("{:.1f}", *mins));
    held += *percent > 0;
    numbers =
        numbers &&
        agrees(*percent, paper_number(s, {"gain_vs", b, "percent"}, p), kAgreePercentPoints) &&
        agrees(*mins, paper_number(s, {"gain_vs", b, "minutes"}, m), kAgreeMinutes);
  }
  row.ours = fmt::format("up to {} better; up to {} min saved", fmt::join(percents, ", "),
                         fmt::join(minutes, ", "));
  row.holds = verdict(held, 3, numbers);
  return row;
}

PaperComparison adaptation_row(const json& s) {
  PaperComparison row{"changing world", "",
                      "reset variants adapt faster than H = 8; H = ∞ fails to adapt", "",
                      "Adaptation speed depends on when the detector fires after the reversal "
                      "(our daily penalty and window rule) and on how many stale entries H keeps; "
                      "with H = ∞ the old entries outnumber the new ones for 20 days."};
  const json* a = find(s, {"adaptation"});
  if (!a || !a->is_object()) return not_run(row.result, row.paper, row.note);
  const json* reg = find(s, {"configuration", "regressor"});
  const json* mem = find(s, {"configuration", "memory"});
  const std::string r = reg && reg->is_string() ? reg->get<std::string>() : "tree";
  const std::string m = mem && mem->is_string() ? mem->get<std::string>() : "12";
  const std::string h8 = r + "-H8", hinf = r + "-Hinf";
  const std::string r1 = fmt::format("{}-H{}-reset1", r, m),
                    r2 = fmt::format("{}-H{}-reset2", r, m);
  if (!a->contains(h8) || !a->contains(hinf) || !a->contains(r1) || !a->contains(r2)) {
    return not_run(row.result, row.paper, row.note);
  }
  std::vector<std::string> shown;
  int held = 0, total = 0;
  for (const auto& sc : scenarios_in((*a)[h8])) {
    const auto v8 = number(*a, {h8, sc}), vinf = number(*a, {hinf, sc});
    const auto v1 = number(*a, {r1, sc}), v2 = number(*a, {r2, sc});
    if (!v8 || !vinf || !v1 || !v2) continue;
    ++total;
    bool worst = true;
    for (const auto& [label, by_sc] : a->items()) {
      if (label == hinf) continue;
      const auto v = number(by_sc, {sc});
      if (v && *v >= *vinf) worst = false;
    }
    const bool faster = *v1 < *v8 && *v2 < *v8;
    held += faster && worst;
    shown.push_back(fmt::format("{}: H = 8 {:.2f}, reset1 {:.2f}, reset2 {:.2f}, H = ∞ {:.2f}", sc,
                                *v8, *v1, *v2, *vinf));
  }
  if (total == 0) return not_run(row.result, row.paper, row.note);
  row.ours = fmt::format("RI (%) over the days after the change: {}", fmt::join(shown, "; "));
  row.holds = verdict(held, total, true);
  return row;
}

}  // namespace

std::vector<PaperComparison> compare_with_paper(const nlohmann::json& summary) {
  return {memory_row(summary),
          convergence_row(summary),
          fpr_row(summary),
          after12_row(summary),
          regressor_row(summary),
          wait_go_row(summary, "out", true),
          wait_go_row(summary, "in-out", false),
          gain_row(summary),
          adaptation_row(summary)};
}

}  // namespace staygo::report
