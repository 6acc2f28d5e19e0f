// The report's text: tidy CSVs, and report.md / report.html from one document model.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/text.hpp"
#include "report/report_rows.hpp"

namespace staygo::report {

std::string experiment_csv(const experiments::Reproduction& r, std::size_t experiment) {
  const auto& def = r.experiments.at(experiment);
  std::string out =
      "experiment,config,world,scenario,proc_time_s,trace,day,start_clock_s,mission_time_s,"
      "oracle_time_s,ri_percent,reset,daily_penalty_s,go_count,event_count\n";
  std::size_t rows = 0;
  for (const auto& c : r.cells.at(experiment))
    for (const auto& trace : r.runs.at(c.run).by_trace) rows += trace.size();
  out.reserve(out.size() + rows * 128);  // a row is about 100 bytes
  for (const auto& c : r.cells.at(experiment)) {
    const experiments::Run& run = r.runs.at(c.run);
    const char* world = run.changing_world ? "changing" : "stable";
    // The cell's columns once, then each row's (with fmt::format per row the CSVs were 15 % of
    // the reproduction's instructions, callgrind).
    const std::string prefix =
        fmt::format("{},{},{},{},{:.6f},", def.id, c.policy, world, c.scenario, c.proc_s);
    for (const auto& trace : run.by_trace) {
      for (const auto& row : trace) {
        out += prefix;
        sim::append_csv_fields(out, row);
      }
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += alphabet[v >> 18 & 63];
    out += alphabet[v >> 12 & 63];
    out += alphabet[v >> 6 & 63];
    out += alphabet[v & 63];
  }
  if (const std::size_t rest = bytes.size() - i; rest) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += alphabet[v >> 18 & 63];
    out += alphabet[v >> 12 & 63];
    out += rest == 2 ? alphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string reproduction_command(const experiments::Reproduction& r, const std::string& out_dir) {
  std::string cmd = "staygo reproduce --out " + out_dir;
  if (r.experiments.size() < 5) {
    std::vector<std::string> ids;
    for (const auto& e : r.experiments) ids.push_back(e.id);
    cmd += " --only " + fmt::format("{}", fmt::join(ids, ","));
  }
  const int traces =
      r.runs.empty() ? r.setup.traces : static_cast<int>(r.runs.front().by_trace.size());
  if (traces != r.setup.traces) cmd += fmt::format(" --traces {}", traces);
  if (!r.setup.source.empty() && r.setup.source.rfind("built-in", 0) != 0) {
    cmd += " --setup " + r.setup.source;
  }
  return cmd;
}

namespace {

// A small document model rendered as Markdown and as HTML, so both say the same.
struct Block {
  enum class Kind { heading, paragraph, code, list, table, figure } kind;
  int level = 0;
  std::string text;                            // heading, paragraph, code; figure caption
  std::vector<std::string> items;              // list
  std::vector<std::vector<std::string>> rows;  // table, first row = header
  std::string figure;                          // figure name
};

std::vector<Block> document(const experiments::Reproduction& r, const nlohmann::json& s,
                            const std::string& out_dir, bool with_figures) {
  std::vector<Block> doc;
  auto heading = [&](int level, std::string text) {
    doc.push_back({Block::Kind::heading, level, std::move(text), {}, {}, {}});
  };
  auto para = [&](std::string text) {
    doc.push_back({Block::Kind::paragraph, 0, std::move(text), {}, {}, {}});
  };
  std::vector<std::string> ids;
  for (const auto& e : r.experiments) ids.push_back(e.id);
  const std::size_t traces = r.runs.empty() ? 0 : r.runs.front().by_trace.size();

  heading(1, "Reproduction of \"Should I Stay or Should I Go\" (DCOSS-IoT 2024)");
  para(fmt::format(
      "Written by `staygo reproduce`: experiments {} of the paper's evaluation (paper-setup §6), "
      "flown "
      "on the same {} traces by every policy, with the oracle flown on the same events for the "
      "relative increase RI = (T − T_oracle) / T_oracle. Our geometry, flight model and choices "
      "differ from the authors' unpublished ones, so the numbers are not the paper's; the "
      "qualitative findings are what must hold.",
      ids.empty() ? std::string("(none)") : fmt::format("{}", fmt::join(ids, ", ")), traces));
  heading(2, "Command");
  doc.push_back({Block::Kind::code, 0, reproduction_command(r, out_dir), {}, {}, {}});

  heading(2, "Setup");
  const auto& setup = r.setup;
  std::vector<std::string> items;
  items.push_back(
      fmt::format("Setup: `{}`; plan `{}`; senseT = {:g} s, procT = {:g} s, actionT = {:g} s.",
                  setup.source.empty() ? "built-in" : setup.source, setup.plan, setup.tasks.sense_s,
                  setup.tasks.proc_s, setup.tasks.action_s));
  std::string flight = r.flight_description;
  if (const auto* f = s.contains("configuration") ? &s["configuration"] : nullptr;
      f && f->contains("flight") && (*f)["flight"].is_string()) {
    flight = (*f)["flight"].get<std::string>();
  }
  items.push_back(fmt::format("Flight model: {}.", flight.empty() ? "(not described)" : flight));
  std::vector<std::string> starts;
  for (const auto& sc : r.scenario_names) {
    for (const auto& run : r.runs) {
      if (run.scenario == sc && !run.changing_world && run.proc_s == setup.tasks.proc_s) {
        starts.push_back(fmt::format("{} at {}", sc, format_clock(run.start_clock_s, 0)));
        break;
      }
    }
  }
  if (!starts.empty()) {
    items.push_back(fmt::format("Scenarios (mission start clock, procT = {:g} s): {}.",
                                setup.tasks.proc_s, fmt::join(starts, ", ")));
  }
  std::string worlds =
      fmt::format("Worlds: `{}` (days 0–{})", setup.stable_world, r.stable_days - 1);
  if (r.changing_days > 0) {
    worlds += fmt::format("; `{}` (days 0–{}, probabilities change on day {})",
                          setup.changing_world, r.changing_days - 1, r.change_day);
  }
  items.push_back(worlds + ".");
  std::vector<std::string> memory_texts;
  for (const auto& m : setup.memories) memory_texts.push_back(policies::memory_text(m));
  items.push_back(fmt::format(
      "Learned policy: regressor {}, memory H = {}, {}, opT = {:g} s; memories compared: {}; "
      "procT values for E5: {} s.",
      learning::to_string(setup.learning.regressor), policies::memory_text(setup.learning.memory),
      learning::to_string(setup.learning.reset), setup.learning.op_time_s,
      fmt::join(memory_texts, ", "), fmt::join(setup.proc_times_s, ", ")));
  items.push_back(fmt::format("Traces: {} (trace k drawn from SplitMix64 seeded with k).", traces));
  items.push_back(fmt::format("Simulated: {} missions (policies and oracle) in {:.1f} s wall time.",
                              r.missions_flown, r.wall_s));
  doc.push_back({Block::Kind::list, 0, {}, items, {}, {}});

  heading(2, "Results against the paper (paper-setup §7)");
  para(verdict_rule());
  Block table{Block::Kind::table, 0, {}, {}, {}, {}};
  table.rows.push_back({"result", "ours", "paper", "holds here", "why it may differ"});
  for (const auto& row : compare_with_paper(s)) {
    table.rows.push_back({row.result, row.ours, row.paper, row.holds, row.note});
  }
  doc.push_back(table);

  // The adaptive policy flies E4 and E5 beside the paper's (the paper's rows above leave it out).
  const auto adaptive_ri = [&](std::initializer_list<const char*> path) -> std::string {
    const nlohmann::json* at = &s;
    for (const char* key : path) {
      if (!at->is_object() || !at->contains(key)) return "–";
      at = &(*at)[key];
    }
    return at->is_number() ? fmt::format("{:.2f}", at->get<double>()) : "–";
  };
  Block beyond{Block::Kind::table, 0, {}, {}, {}, {}};
  beyond.rows.push_back({"scenario", "E5 stable world, days 12 on: learned / adaptive",
                         fmt::format("E4 day {} (the change): learned / adaptive", r.change_day),
                         "E4 days from the change on: learned / adaptive"});
  bool any_adaptive = false;
  for (const auto& sc : r.scenario_names) {
    const char* c = sc.c_str();
    const auto stable = adaptive_ri({"policy_ri", c, "adaptive"});
    const auto day = adaptive_ri({"policy_ri_changing", c, "adaptive", "change_day"});
    any_adaptive = any_adaptive || stable != "–" || day != "–";
    beyond.rows.push_back(
        {sc, adaptive_ri({"policy_ri", c, "learned"}) + " / " + stable,
         adaptive_ri({"policy_ri_changing", c, "learned", "change_day"}) + " / " + day,
         adaptive_ri({"policy_ri_changing", c, "learned", "after_change"}) + " / " +
             adaptive_ri({"policy_ri_changing", c, "adaptive", "after_change"})});
  }
  if (any_adaptive) {
    heading(2, "Beyond the paper: the adaptive policy");
    para(
        "The adaptive policy (`--policy adaptive`, src/policies/README.md) learns during the "
        "mission from every result it leaves behind and detects a change of the world in "
        "flight. It flies E4 and E5 beside the paper's policies (its line in their figures); the "
        "paper's rows above do not include it. Mean RI (%) over traces, against the oracle:");
    doc.push_back(beyond);
  }

  if (with_figures) {
    heading(2, "Figures");
    for (std::size_t e = 0; e < r.experiments.size(); ++e) {
      const auto f = figure_data(r, e);
      heading(3, fmt::format("{} (paper Fig. \"{}\")", f.id, r.experiments[e].figure));
      doc.push_back({Block::Kind::figure, 0, f.caption, {}, {}, f.name});
    }
  }

  if (!r.v1.empty() || !r.v2.empty()) {
    heading(2, "Validation scenarios (paper §V)");
    para(
        "V1: back and forth between two waypoints 50 m apart, go-then-return at WP1 and wait "
        "at WP2; V2: 8 POIs, half wait and half go, half of the decisions wrong. Times from our "
        "flight model, for comparison with the paper's SITL and field timings.");
    Block runs{Block::Kind::table, 0, {}, {}, {}, {}};
    runs.rows.push_back({"run", "procT (s)", "decisions (go / wait)", "events", "mission time (s)",
                         "penaltyT (s)"});
    for (const auto* list : {&r.v1, &r.v2}) {
      for (const auto& v : *list) {
        const auto goes =
            std::count(v.decisions.begin(), v.decisions.end(), policies::Decision::go);
        const auto events = std::count(v.events.begin(), v.events.end(), true);
        runs.rows.push_back(
            {v.name, fmt::format("{:g}", v.tasks.proc_s),
             fmt::format("{} / {}", goes, static_cast<long>(v.decisions.size()) - goes),
             fmt::format("{}", events), fmt::format("{:.1f}", v.result.mission_time_s),
             v.penalty_s > 0 ? fmt::format("{:.1f}", v.penalty_s) : "–"});
      }
    }
    doc.push_back(runs);
  }

  heading(2, "Data");
  std::vector<std::string> files;
  files.reserve(ids.size());
  for (const auto& id : ids) files.push_back(fmt::format("`{}.csv`", id));
  std::vector<std::string> data_items = {
      fmt::format(
          "{}: one row per configuration, scenario, trace and day (columns experiment, "
          "config, world, scenario, proc_time_s, trace, day, start_clock_s, mission_time_s, "
          "oracle_time_s, ri_percent, reset, daily_penalty_s, go_count, event_count).",
          files.empty() ? std::string("(no experiment)")
                        : fmt::format("{}", fmt::join(files, ", "))),
      "`summary.json`: the numbers of the table above, the paper's, the configuration and timing."};
  if (with_figures) {
    data_items.push_back(
        "`figures/*.svg`: the figures (and `figures/*.png` with `--png`); `figures/*.dat` and "
        "`figures/*.gp`: their data and gnuplot scripts, to restyle a figure (`cd figures && "
        "gnuplot E1_past_fixed.gp`).");
  }
  doc.push_back({Block::Kind::list, 0, {}, data_items, {}, {}});
  return doc;
}

std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

std::string render_markdown(const std::vector<Block>& doc) {
  std::string out;
  int figure = 0;
  for (const auto& b : doc) {
    switch (b.kind) {
      case Block::Kind::heading:
        out += std::string(static_cast<std::size_t>(b.level), '#') + " " + b.text + "\n\n";
        break;
      case Block::Kind::paragraph:
        out += b.text + "\n\n";
        break;
      case Block::Kind::code:
        out += "```sh\n" + b.text + "\n```\n\n";
        break;
      case Block::Kind::list:
        for (const auto& item : b.items) out += "- " + item + "\n";
        out += "\n";
        break;
      case Block::Kind::table:
        for (std::size_t i = 0; i < b.rows.size(); ++i) {
          out += "|";
          for (const auto& cell : b.rows[i]) {
            out += ' ';
            out += md_cell(cell);
            out += " |";
          }
          out += "\n";
          if (i == 0) {
            out += "|";
            for (std::size_t k = 0; k < b.rows[i].size(); ++k) out += "---|";
            out += "\n";
          }
        }
        out += "\n";
        break;
      case Block::Kind::figure:
        ++figure;
        out += fmt::format("![{0}](figures/{0}.svg)\n\n*Figure {1}.* {2}\n\n", b.figure, figure,
                           b.text);
        break;
    }
  }
  return out;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Escapes, then turns `code` and **bold** spans into tags.
std::string html_inline(const std::string& s) {
  const std::string e = html_escape(s);
  std::string out;
  bool code = false, bold = false;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e[i] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && e.compare(i, 2, "**") == 0) {
      out += bold ? "</strong>" : "<strong>";
      bold = !bold;
      ++i;
    } else {
      out += e[i];
    }
  }
  if (code) out += "</code>";
  if (bold) out += "</strong>";
  return out;
}

std::string render_html(const std::vector<Block>& doc,
                        const std::map<std::string, std::string>& svg_base64) {
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>staygo reproduction report</title>\n<style>\n"
      "body { font-family: sans-serif; max-width: 1560px; margin: 2em auto; padding: 0 1em; "
      "line-height: 1.45; color: #222; }\n"
      "table { border-collapse: collapse; margin: 1em 0; }\n"
      "th, td { border: 1px solid #bbb; padding: 4px 8px; vertical-align: top; text-align: left; "
      "}\n"
      "th { background: #eee; }\n"
      "td.yes { background: #e3f4e3; } td.partly { background: #fff5d6; } td.no { background: "
      "#fbe0e0; }\n"
      "figure { margin: 1.5em 0; } figure img { max-width: 100%; height: auto; }\n"
      "figcaption { font-size: 0.95em; }\n"
      "pre { background: #f4f4f4; padding: 0.6em; }\n"
      "</style>\n</head>\n<body>\n";
  int figure = 0;
  for (const auto& b : doc) {
    switch (b.kind) {
      case Block::Kind::heading:
        out += fmt::format("<h{0}>{1}</h{0}>\n", b.level, html_inline(b.text));
        break;
      case Block::Kind::paragraph:
        out += "<p>" + html_inline(b.text) + "</p>\n";
        break;
      case Block::Kind::code:
        out += "<pre><code>" + html_escape(b.text) + "</code></pre>\n";
        break;
      case Block::Kind::list:
        out += "<ul>\n";
        for (const auto& item : b.items) out += "<li>" + html_inline(item) + "</li>\n";
        out += "</ul>\n";
        break;
      case Block::Kind::table:
        out += "<table>\n";
        for (std::size_t i = 0; i < b.rows.size(); ++i) {
          out += "<tr>";
          for (std::size_t k = 0; k < b.rows[i].size(); ++k) {
            const auto& cell = b.rows[i][k];
            if (i == 0) {
              out += "<th>" + html_inline(cell) + "</th>";
            } else if (k == 3 && cell.find(' ') == std::string::npos) {
              out += fmt::format("<td class=\"{}\">{}</td>", cell, html_inline(cell));
            } else {
              out += "<td>" + html_inline(cell) + "</td>";
            }
          }
          out += "</tr>\n";
        }
        out += "</table>\n";
        break;
      case Block::Kind::figure: {
        ++figure;
        out += "<figure>\n";
        if (auto it = svg_base64.find(b.figure); it != svg_base64.end()) {
          out += fmt::format("<img alt=\"{}\" src=\"data:image/svg+xml;base64,{}\">\n", b.figure,
                             it->second);
        }
        out += fmt::format("<figcaption><strong>Figure {}.</strong> {}</figcaption>\n</figure>\n",
                           figure, html_inline(b.text));
        break;
      }
    }
  }
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace

std::string report_markdown(const experiments::Reproduction& r, const nlohmann::json& summary,
                            const std::string& out_dir, bool with_figures) {
  return render_markdown(document(r, summary, out_dir, with_figures));
}

std::string report_html(const experiments::Reproduction& r, const nlohmann::json& summary,
                        const std::string& out_dir,
                        const std::map<std::string, std::string>& svg_base64) {
  return render_html(document(r, summary, out_dir, true), svg_base64);
}

}  // namespace staygo::report
