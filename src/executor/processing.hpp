#pragma once
// On-board processing of a POI's sensed data: it starts when sensing ends and, some time
// later, says whether a detection event happened. The drone meanwhile hovers (wait) or flies
// on (go).
//  - ReplayedProcessing: the events of a trace day (or any sim::EventSource), each result
//    procT of VEHICLE time after sensing ended (tests, rehearsals at any speedup).
//  - CommandProcessing: a shell command per POI (`/bin/sh -c CMD`, environment STAYGO_POI,
//    STAYGO_HOUR, STAYGO_CLOCK), whose exit status is the result: 0 = no event, 1 = event,
//    anything else (or a signal) = processing failed. It takes as long as it takes: procT is
//    measured on the vehicle clock (with a real vehicle that is the wall clock; with an
//    emulator at --speedup X, one wall second counts X seconds). Its stdout goes to stderr.
//    It runs in its own process group: on cancel (a timeout, an abort) the whole group is
//    killed, and when the shell exits anything it left running is killed too.
#include <optional>
#include <string>

#include "core/expected.hpp"

namespace staygo::sim {
class EventSource;
}

namespace staygo::executor {

struct ProcessingResult {
  bool event = false;
  double at_s = 0;  // vehicle time of the result
};

class Processing {
 public:
  virtual ~Processing() = default;
  // Processing of POI `poi` (sensed at `hour`, clock `clock_s`) starts at vehicle time
  // start_s.
  virtual Status start(int poi, int hour, double clock_s, double start_s) = 0;
  // nullopt while running.
  virtual Expected<std::optional<ProcessingResult>> poll(double now_s) = 0;
  // When the running job's result is due, if known in advance (so it is waited for precisely).
  virtual std::optional<double> due_s() const { return std::nullopt; }
  // Stops a running job (the mission was aborted); returns once it is gone.
  virtual void cancel() {}
};

class ReplayedProcessing final : public Processing {
 public:
  ReplayedProcessing(const sim::EventSource& events, double proc_s)
      : events_(events), proc_s_(proc_s) {}
  Status start(int poi, int hour, double clock_s, double start_s) override;
  Expected<std::optional<ProcessingResult>> poll(double now_s) override;
  std::optional<double> due_s() const override { return due_s_; }

 private:
  const sim::EventSource& events_;
  double proc_s_;
  std::optional<double> due_s_;
  bool event_ = false;
};

class CommandProcessing final : public Processing {
 public:
  explicit CommandProcessing(std::string command) : command_(std::move(command)) {}
  ~CommandProcessing() override { cancel(); }
  Status start(int poi, int hour, double clock_s, double start_s) override;
  Expected<std::optional<ProcessingResult>> poll(double now_s) override;
  void cancel() override;

 private:
  std::string command_;
  int pid_ = -1;
  int poi_ = 0;
};

}  // namespace staygo::executor
