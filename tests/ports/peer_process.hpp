#pragma once
// A child process running domo_ports_peer (tests/ports/ports_peer.cpp), started with fork and exec
// and killed with SIGKILL, as a crashed process would die.
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace domo::ports::test {

class PeerProcess {
 public:
  explicit PeerProcess(const std::vector<std::string>& args) {
    std::vector<std::string> all{DOMO_PORTS_PEER};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~PeerProcess() { kill(); }
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

  /// SIGKILL without waiting for the process to be reaped (that can take long, e.g. under ASan).
  void signalKill() {
    if (pid_ > 0) ::kill(pid_, SIGKILL);
  }
  /// SIGKILL and reap; returns at once if it already ended.
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  /// Wait for a normal exit; its exit code (-1 if killed by a signal).
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  pid_t pid() const noexcept { return pid_; }

 private:
  pid_t pid_ = -1;
};

}  // namespace domo::ports::test
