// staygo export: the experience memory of a store as it stands (after H and resets), oldest
// first, in staygo estimate's format.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "advisor/advisor.hpp"
#include "cli/command.hpp"
#include "learning/experience_csv.hpp"
#include "learning/experience_memory.hpp"

namespace staygo::cli {
namespace {

struct ExportOptions {
  std::string db;
  std::string out;
};

int run_export(const ExportOptions& o) {
  storage::OpenOptions options;
  options.mode = storage::OpenMode::read_only;
  auto advisor = advisor::Advisor::open(o.db, options);
  if (!advisor) return store_error(advisor.error());
  for (const auto& w : advisor->warnings()) fmt::print(stderr, "staygo: warning: {}\n", w);
  const auto entries = advisor->experience();
  std::ostringstream csv;
  learning::write_experience_csv(csv, entries, /*with_mission=*/false);
  if (int status = write_output(o.out, csv.str())) return status;
  if (o.out == "-") return 0;
  fmt::print(stderr, "staygo: {} entries from {} missions written to {}\n", entries.size(),
             advisor->mission_count(), o.out);
  return 0;
}

const Registration registration{
    "export", "Export a store's experience memory as CSV (poi,hour,event), oldest first",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<ExportOptions>();
      app.add_option("--db", o->db, "Experience store (SQLite)")->required();
      app.add_option("--out", o->out, "Output CSV file ('-' for standard output)")->required();
      return [o] { return run_export(*o); };
    },
    73};

}  // namespace
}  // namespace staygo::cli
