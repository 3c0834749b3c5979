// Progress of long work: on a terminal a one-line bar with count, rate and
// ETA redrawn in place; otherwise (logs, CI) an info line every few seconds.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace conetrack {

class Progress {
 public:
  // `total` <= 0 means unknown (no percentage or ETA). `unit` names what is
  // counted ("frames", "images").
  Progress(std::string label, int64_t total, std::string unit = "items");
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Counts `n` more items done; `status` (e.g. "ESS 412") is shown after the rate.
  void Tick(int64_t n = 1, const std::string& status = "");
  // Prints the final line, with the last Tick's status (called by the
  // destructor if not called before).
  void Finish();

  int64_t done() const { return done_; }
  double Rate() const;  // items per second so far

  // The text of the line as it would be printed now (for tests and logs).
  std::string Line(const std::string& status) const;

 private:
  void Print(const std::string& status, bool final);

  std::string label_;
  int64_t total_;
  std::string unit_;
  int64_t done_ = 0;
  bool tty_;
  bool finished_ = false;
  std::string last_status_;  // of the last Tick, repeated in the final line
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace conetrack
