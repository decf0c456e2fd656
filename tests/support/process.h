// Child processes for the crash, load and full-disk tests: run `mogra` (or anything), optionally
// signal it (SIGKILL unless told) after a delay, and collect its exit and output.
#pragma once

#include <chrono>
#include <csignal>
#include <optional>
#include <string>
#include <vector>

namespace mogra::test {

struct Outcome {
  bool killed = false;  // ended by SIGKILL
  int exit_code = -1;   // when it exited
  int signal = 0;       // when a signal ended it
  std::string out;      // stdout and stderr, interleaved
};

struct ProcessOptions {
  std::vector<std::string> env;                         // extra NAME=value entries
  std::optional<std::chrono::microseconds> kill_after;  // `kill_signal` after this long
  std::optional<long> file_size_limit;                  // RLIMIT_FSIZE in bytes (SIGXFSZ ignored)
  int kill_signal = SIGKILL;                            // SIGINT or SIGTERM: a clean stop
};

Outcome RunProcess(const std::vector<std::string>& args, const ProcessOptions& options = {});

// Starts a process in the background; Stop() kills it (SIGKILL) and reaps it.
class BackgroundProcess {
 public:
  explicit BackgroundProcess(const std::vector<std::string>& args, const std::string& output_file,
                             const std::vector<std::string>& env = {});
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;
  ~BackgroundProcess();
  int pid() const { return pid_; }
  bool running();  // reaps it when it has ended
  // SIGKILL and wait; returns the outcome (killed unless it had ended already).
  Outcome Kill();
  // Resident set size in kB from /proc (0 when the process is gone).
  long ResidentKilobytes() const;

 private:
  int pid_ = -1;
  std::string output_file_;
  bool reaped_ = false;
  int status_ = 0;
};

}  // namespace mogra::test
