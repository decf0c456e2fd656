#include "tests/support/process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/support/test_support.h"

extern char** environ;

namespace mogra::test {
namespace {

// fork + exec, so that the child can set resource limits and signal dispositions first.
int Spawn(const std::vector<std::string>& args, const std::vector<std::string>& env,
          const std::string& out_file, std::optional<long> file_size_limit) {
  std::vector<std::string> environment;
  for (char** e = environ; *e; ++e) environment.emplace_back(*e);
  environment.insert(environment.end(), env.begin(), env.end());
  std::vector<char*> argv, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : environment) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  const int fd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd >= 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
  }
  if (file_size_limit) {
    ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead
    const rlimit limit{static_cast<rlim_t>(*file_size_limit),
                       static_cast<rlim_t>(*file_size_limit)};
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  ::execve(argv[0], argv.data(), envp.data());
  ::_exit(127);
}

Outcome Collect(int status, const std::string& out_file) {
  Outcome outcome;
  outcome.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
  outcome.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  outcome.out = ReadTextFile(out_file);
  std::filesystem::remove(out_file);
  return outcome;
}

std::string OutputFile() {
  static std::atomic<int> counter{0};
  return (std::filesystem::temp_directory_path() /
          ("mogra-process-" + std::to_string(::getpid()) + "-" + std::to_string(++counter)))
      .string();
}

}  // namespace

Outcome RunProcess(const std::vector<std::string>& args, const ProcessOptions& options) {
  const std::string out_file = OutputFile();
  const int pid = Spawn(args, options.env, out_file, options.file_size_limit);
  if (options.kill_after) {
    std::this_thread::sleep_for(*options.kill_after);
    ::kill(pid, options.kill_signal);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return Collect(status, out_file);
}

BackgroundProcess::BackgroundProcess(const std::vector<std::string>& args,
                                     const std::string& output_file,
                                     const std::vector<std::string>& env)
    : output_file_(output_file) {
  pid_ = Spawn(args, env, output_file, std::nullopt);
}

BackgroundProcess::~BackgroundProcess() {
  if (!reaped_) (void)Kill();
}

bool BackgroundProcess::running() {
  if (reaped_) return false;
  if (::waitpid(pid_, &status_, WNOHANG) != pid_) return true;
  reaped_ = true;
  return false;
}

Outcome BackgroundProcess::Kill() {
  if (!reaped_) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status_, 0);
    reaped_ = true;
  }
  Outcome outcome;
  outcome.killed = WIFSIGNALED(status_) && WTERMSIG(status_) == SIGKILL;
  outcome.exit_code = WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  outcome.out = ReadTextFile(output_file_);
  return outcome;
}

long BackgroundProcess::ResidentKilobytes() const {
  std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

}  // namespace mogra::test
