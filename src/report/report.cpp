#include "report/report.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <optional>
#include <sstream>

#include "core/output_file.hpp"
#include "report/report_rows.hpp"

namespace staygo::report {

// Declared in report.hpp: the benchmark's output uses it too. Every output goes through core's
// write_output_file: a failure names the file, and nothing half-written is left under its name.
Status write_file(const std::filesystem::path& path, const std::string& text,
                  std::vector<std::string>* written) {
  if (auto status = write_output_file(path, text); !status) return status.error();
  written->push_back(path.string());
  return Ok{};
}

namespace {

namespace fs = std::filesystem;

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Whether gnuplot finished the image: a full disk leaves a truncated file, and gnuplot may still
// exit 0.
bool image_complete(const std::string& bytes, const std::string& ext) {
  if (ext == ".png") {
    static const std::string iend("IEND\xAE\x42\x60\x82", 8);
    return bytes.size() >= iend.size() &&
           bytes.compare(bytes.size() - iend.size(), iend.size(), iend) == 0;
  }
  return bytes.rfind("</svg>") != std::string::npos;
}

}  // namespace

namespace {

// A gnuplot string literal: single quotes, a quote inside doubled.
std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// What gnuplot printed for figure `index` of a batch: the text after its marker line.
constexpr const char* kFigureMarker = "staygo figure ";
std::string output_of_figure(const std::string& log, std::size_t* index) {
  const auto at = log.rfind(kFigureMarker);
  if (at == std::string::npos) {
    *index = 0;
    return log;
  }
  *index =
      std::strtoul(log.c_str() + at + std::char_traits<char>::length(kFigureMarker), nullptr, 10);
  const auto line_end = log.find('\n', at);
  return line_end == std::string::npos ? std::string() : log.substr(line_end + 1);
}

}  // namespace

GnuplotSession::GnuplotSession(fs::path dir, bool png)
    : dir_(std::move(dir)), extensions_(image_extensions(png)) {}

GnuplotSession::~GnuplotSession() {
  if (input_fd_ >= 0) ::close(input_fd_);
  if (pid_ > 0) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  if (!staging_.empty()) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
  }
}

// gnuplot reads its commands from one end of a socket pair: a gnuplot that died makes the
// write fail with EPIPE (MSG_NOSIGNAL: no SIGPIPE), reported by finish() from its status.
Status GnuplotSession::add(const std::string& name) {
  if (failure_) return *failure_;
  if (pid_ < 0) {
    staging_ = dir_ / fmt::format(".gnuplot-{}-{}", name, ::getpid());
    std::error_code ec;
    fs::create_directories(staging_, ec);
    if (ec) {
      failure_ = Error{ErrorCode::io_error, fmt::format("{}: cannot create the folder: {}",
                                                        staging_.string(), ec.message())};
      return *failure_;
    }
    int pair[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0) {
      failure_ =
          Error{ErrorCode::invalid_input, fmt::format("figure {}: cannot start gnuplot", name)};
      return *failure_;
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addchdir_np(&actions, staging_.c_str());
    posix_spawn_file_actions_adddup2(&actions, pair[1], STDIN_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "gnuplot.log",
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    char program[] = "gnuplot";
    char* argv[] = {program, nullptr};
    pid_t pid = 0;
    const int spawned = ::posix_spawnp(&pid, program, &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(pair[1]);
    if (spawned != 0) {
      ::close(pair[0]);
      failure_ = Error{
          ErrorCode::invalid_input,
          spawned == ENOENT
              ? fmt::format("figure {}: gnuplot is not on PATH (install gnuplot-nox, or skip the "
                            "figures and the report)",
                            name)
              : fmt::format("figure {}: cannot start gnuplot: {}", name,
                            std::error_code(spawned, std::generic_category()).message())};
      return *failure_;
    }
    pid_ = pid;
    input_fd_ = pair[0];
  }
  // Each script from a fresh session. A script names its data file relative to its own
  // folder: loadpath finds it there. The marker line tells which figure an error message
  // belongs to; gnuplot reading a pipe goes on after an error, so the driver stops it.
  std::string driver;
  if (!names_.empty()) {
    // gnuplot's svg terminal keeps its colour mode from one plot to the next (svg.trm,
    // SVG_color_mode): a second SVG would open its first group with stroke="black" where a
    // fresh gnuplot writes "currentColor". The svg test page ends on a linetype, which resets
    // it, so every SVG has the bytes a gnuplot of its own draws (tested).
    driver += "reset session\nset terminal svg\nset output '/dev/null'\ntest\nunset output\n";
    driver += "reset session\n";
  }
  driver += fmt::format("set loadpath '..'\nprint \"{}{}\"\nload {}\n", kFigureMarker,
                        names_.size(), gnuplot_quote("../" + name + ".gp"));
  driver += "if (GPVAL_ERRNO != 0) exit status 1\n";
  names_.push_back(name);
  for (std::size_t sent = 0; sent < driver.size();) {
    const ssize_t n = ::send(input_fd_, driver.data() + sent, driver.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // gnuplot has stopped: finish() tells why
    sent += static_cast<std::size_t>(n);
  }
  return Ok{};
}

Status GnuplotSession::finish(std::vector<std::map<std::string, std::string>>* images,
                              std::vector<std::string>* written) {
  images->assign(names_.size(), {});
  if (failure_) return *failure_;
  if (names_.empty()) return Ok{};
  ::close(input_fd_);  // end of input: gnuplot exits when it has drawn everything
  input_fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const auto log = read_file(staging_ / "gnuplot.log").value_or("");
    std::size_t failed = 0;
    const std::string output = output_of_figure(log, &failed);
    const std::string first =
        output.substr(0, output.find_first_of('\n', output.find_first_not_of('\n')));
    return Error{ErrorCode::invalid_input,
                 fmt::format("figure {}: gnuplot failed (status {}){}",
                             names_[std::min(failed, names_.size() - 1)],
                             WIFEXITED(status) ? WEXITSTATUS(status) : status,
                             first.empty() ? "" : ": " + first)};
  }
  // Every image is checked, then moved (synced and renamed, not copied) under its name, all
  // at once: their syncs overlap.
  std::vector<fs::path> paths;
  std::vector<std::future<Status>> moved;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    for (const std::string& ext : extensions_) {
      const fs::path staged = staging_ / (names_[i] + ext);
      const auto image = read_file(staged);
      paths.push_back(dir_ / (names_[i] + ext));
      if (!image || !image_complete(*image, ext))
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}: gnuplot could not write it (is the disk full?)",
                                 paths.back().string())};
      (*images)[i][ext] = *image;
      moved.push_back(std::async(std::launch::async, [staged, path = paths.back()] {
        return move_output_file(staged, path);
      }));
    }
  }
  for (std::size_t k = 0; k < moved.size(); ++k) {
    if (auto ok = moved[k].get(); !ok) return ok;
    written->push_back(paths[k].string());
  }
  return Ok{};
}

// Declared in report.hpp (the benchmark and sweep draw their figures through it too).
Status run_gnuplot_batch(const fs::path& dir, const std::vector<std::string>& names, bool png,
                         std::vector<std::map<std::string, std::string>>* images,
                         std::vector<std::string>* written) {
  GnuplotSession session(dir, png);
  for (const auto& name : names) {
    if (auto ok = session.add(name); !ok) return ok;
  }
  return session.finish(images, written);
}

Status run_gnuplot(const fs::path& dir, const std::string& name, bool png,
                   std::map<std::string, std::string>* images, std::vector<std::string>* written) {
  std::vector<std::map<std::string, std::string>> drawn;
  if (auto status = run_gnuplot_batch(dir, {name}, png, &drawn, written); !status) return status;
  *images = std::move(drawn.front());
  return Ok{};
}

namespace {
fs::path out_path(const std::string& out_dir) {
  return out_dir.empty() ? fs::path("results") : fs::path(out_dir);
}
}  // namespace

FigureDrawer::FigureDrawer(const std::string& out_dir, bool png)
    : figures_(out_path(out_dir) / "figures"),
      png_(png),
      images_per_figure_(image_extensions(png).size()),
      session_(figures_, png) {}

bool FigureDrawer::drawn(std::size_t experiment) {
  std::lock_guard lock(mutex_);
  return figures_by_experiment_.count(experiment) > 0;
}

void FigureDrawer::draw(const experiments::Reproduction& partial, std::size_t experiment) {
  // The figure's text is formed outside the lock (it reads only this experiment's runs).
  const FigureData f = figure_data(partial, experiment);
  const std::string dat = figure_dat(f);
  const std::string script = figure_script(f, png_);
  std::lock_guard lock(mutex_);
  if (failure_ || figures_by_experiment_.count(experiment)) return;
  if (figures_by_experiment_.empty()) {
    std::error_code ec;
    fs::create_directories(figures_, ec);
    if (ec) {
      failure_ = Error{ErrorCode::io_error, fmt::format("{}: cannot create the folder: {}",
                                                        figures_.string(), ec.message())};
      return;
    }
  }
  Figure& figure = figures_by_experiment_[experiment];
  figure.name = f.name;
  for (const auto& [ext, text] : {std::pair{".dat", &dat}, std::pair{".gp", &script}}) {
    if (auto status = write_file(figures_ / (f.name + ext), *text, &figure.sources); !status) {
      failure_ = status.error();
      return;
    }
  }
  if (auto status = session_.add(f.name); !status) {
    failure_ = status.error();
    return;
  }
  order_.push_back(experiment);
}

Expected<std::map<std::size_t, FigureDrawer::Figure>> FigureDrawer::finish() {
  std::lock_guard lock(mutex_);
  if (failure_) return *failure_;
  std::vector<std::map<std::string, std::string>> images;
  std::vector<std::string> image_files;
  if (auto status = session_.finish(&images, &image_files); !status) return status.error();
  // finish() wrote each figure's images, in the order gnuplot drew them.
  const auto per = static_cast<std::ptrdiff_t>(images_per_figure_);
  for (std::size_t i = 0; i < order_.size(); ++i) {
    Figure& figure = figures_by_experiment_.at(order_[i]);
    figure.images = std::move(images[i]);
    const auto first = static_cast<std::ptrdiff_t>(i) * per;
    figure.image_files.assign(image_files.begin() + first, image_files.begin() + first + per);
  }
  return std::move(figures_by_experiment_);
}

// One experiment's CSV: written on a thread of its own (its sync is a wait, not work).
struct ReportWriter::Csv {
  std::filesystem::path path;
  std::future<Status> written;
};

ReportWriter::ReportWriter(const ReportOptions& options)
    : options_(options), out_(out_path(options.out_dir)) {
  if (options_.figures) drawer_.emplace(options_.out_dir, options_.png);
}

ReportWriter::~ReportWriter() {
  for (auto& [e, csv] : csv_)
    if (csv->written.valid()) csv->written.wait();
}

Status ReportWriter::make_out_folder() {
  std::lock_guard lock(mutex_);
  if (!out_folder_) {
    std::error_code ec;
    fs::create_directories(out_, ec);
    out_folder_ =
        ec ? Status(Error{ErrorCode::io_error, fmt::format("{}: cannot create the folder: {}",
                                                           out_.string(), ec.message())})
           : Status(Ok{});
  }
  return *out_folder_;
}

void ReportWriter::start_csv(const experiments::Reproduction& r, std::size_t experiment,
                             bool format_here) {
  auto csv = std::make_unique<Csv>();
  csv->path = out_ / (r.experiments.at(experiment).id + ".csv");
  if (make_out_folder()) {
    if (format_here) {
      csv->written =
          std::async(std::launch::async, [path = csv->path, text = experiment_csv(r, experiment)] {
            return write_output_file(path, text);
          });
    } else {  // `r` outlives finish(), which waits for this
      csv->written = std::async(std::launch::async, [path = csv->path, &r, experiment] {
        return write_output_file(path, experiment_csv(r, experiment));
      });
    }
  }
  std::lock_guard lock(mutex_);
  csv_.try_emplace(experiment, std::move(csv));
}

void ReportWriter::experiment_flown(const experiments::Reproduction& partial,
                                    std::size_t experiment) {
  // The figure first: gnuplot draws it while the CSV is formed.
  if (drawer_) drawer_->draw(partial, experiment);
  start_csv(partial, experiment, true);
}

Expected<std::vector<std::string>> ReportWriter::finish(
    const experiments::Reproduction& reproduction, const nlohmann::json& summary) {
  if (auto made = make_out_folder(); !made) return made.error();
  // The figures not drawn yet go to gnuplot first; it draws beside the CSV formatting (both
  // are pure functions of the reproduction, so the files do not depend on their timing).
  if (drawer_) {
    for (std::size_t e = 0; e < reproduction.experiments.size(); ++e)
      if (!drawer_->drawn(e)) drawer_->draw(reproduction, e);
  }
  {
    std::unique_lock lock(mutex_);
    for (std::size_t e = 0; e < reproduction.experiments.size(); ++e) {
      if (csv_.count(e)) continue;
      lock.unlock();
      start_csv(reproduction, e, false);
      lock.lock();
    }
  }
  std::vector<std::string> written;
  for (std::size_t e = 0; e < reproduction.experiments.size(); ++e) {
    Csv& csv = *csv_.at(e);
    if (auto status = csv.written.get(); !status) return status.error();
    written.push_back(csv.path.string());
  }
  if (auto status = write_file(out_ / "summary.json", summary.dump(2) + "\n", &written); !status)
    return status.error();
  if (!drawer_) return written;
  // report.md needs no image: written while gnuplot may still be drawing, listed after them.
  const std::string out_dir = options_.out_dir.empty() ? "results" : options_.out_dir;
  std::vector<std::string> markdown;
  const Status markdown_written = write_file(
      out_ / "report.md", report_markdown(reproduction, summary, out_dir, true), &markdown);
  auto figures = drawer_->finish();
  if (!figures) return figures.error();
  // Listed as before: every figure's data and script, then every image, in experiment order.
  std::map<std::string, std::string> svg_base64;
  for (const auto& [e, figure] : *figures)
    written.insert(written.end(), figure.sources.begin(), figure.sources.end());
  for (const auto& [e, figure] : *figures) {
    written.insert(written.end(), figure.image_files.begin(), figure.image_files.end());
    svg_base64[figure.name] = base64(figure.images.at(".svg"));
  }
  if (!markdown_written) return markdown_written.error();
  written.insert(written.end(), markdown.begin(), markdown.end());
  if (auto status = write_file(out_ / "report.html",
                               report_html(reproduction, summary, out_dir, svg_base64), &written);
      !status) {
    return status.error();
  }
  return written;
}

Expected<std::vector<std::string>> write_report(const experiments::Reproduction& reproduction,
                                                const nlohmann::json& summary,
                                                const ReportOptions& options) {
  ReportWriter writer(options);
  return writer.finish(reproduction, summary);
}

}  // namespace staygo::report
