#include "core/cli/local_ranks.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <fmt/core.h>

#include "core/common/child_process.h"

namespace gesturegen::cli {

namespace {

std::atomic<int> g_forward_signal{0};
extern "C" void on_launcher_signal(int signal) { g_forward_signal = signal; }

// A TCP port nobody listens on now: the kernel's pick for a socket bound to port 0. (Another
// program may take it before rank 0 does; rank 0 then says so.)
int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "socket");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  const int error = errno;
  ::close(fd);
  if (!ok) throw std::system_error(error, std::generic_category(), "choosing a port for the ranks' rendezvous");
  return ntohs(address.sin_port);
}

struct Rank {
  int pid = -1;
  std::optional<ChildResult> ended;
};

}  // namespace

int run_local_ranks(const std::vector<std::string>& argv, int nproc, int grace_seconds) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const int port = free_loopback_port();
  auto previous_int = std::signal(SIGINT, on_launcher_signal);
  auto previous_term = std::signal(SIGTERM, on_launcher_signal);
  g_forward_signal = 0;

  std::vector<Rank> ranks(static_cast<size_t>(nproc));
  std::vector<std::string> command = argv;
  command.insert(command.begin(), self);
  auto signal_running = [&](int signal) {
    for (const Rank& rank : ranks)
      if (rank.pid > 0 && !rank.ended) ::kill(rank.pid, signal);
  };
  try {
    for (int r = 0; r < nproc; ++r) {
      ChildProcessOptions options;
      options.stdin_from_null = true;
      options.environment = {{"MASTER_ADDR", "127.0.0.1"},          {"MASTER_PORT", std::to_string(port)},
                             {"WORLD_SIZE", std::to_string(nproc)}, {"RANK", std::to_string(r)},
                             {"LOCAL_RANK", std::to_string(r)},     {"LOCAL_WORLD_SIZE", std::to_string(nproc)}};
      ranks[size_t(r)].pid = start_child_process(command, options);
      fmt::print(stderr, "gesturegen train: rank {} of {} is process {} (rendezvous 127.0.0.1:{})\n", r, nproc,
                 ranks[size_t(r)].pid, port);
    }
  } catch (...) {
    signal_running(SIGKILL);
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
    throw;
  }

  int first_failure = -1;
  std::optional<std::chrono::steady_clock::time_point> kill_at;
  for (size_t running = ranks.size(); running > 0;) {
    if (const int signal = g_forward_signal.exchange(0)) {
      // A terminal's Ctrl-C reached every rank already (one process group), a SIGTERM or a
      // kill -INT to this launcher did not: pass it on. A second SIGINT changes nothing.
      signal_running(SIGINT);
    }
    for (size_t r = 0; r < ranks.size(); ++r) {
      Rank& rank = ranks[r];
      if (rank.ended) continue;
      rank.ended = poll_child_process(rank.pid);
      if (!rank.ended) continue;
      --running;
      if (rank.ended->succeeded()) continue;
      if (first_failure < 0) {
        first_failure = int(r);
        kill_at = std::chrono::steady_clock::now() + std::chrono::seconds(grace_seconds);
        if (running > 0)
          fmt::print(stderr, "gesturegen train: rank {} (process {}) {}; the other ranks stop on their own or are killed in {} s\n",
                     r, rank.pid, rank.ended->describe(), grace_seconds);
      }
    }
    if (running > 0 && kill_at && std::chrono::steady_clock::now() >= *kill_at) {
      fmt::print(stderr, "gesturegen train: killing the ranks still running {} s after rank {} failed\n", grace_seconds,
                 first_failure);
      signal_running(SIGKILL);
      kill_at.reset();
    }
    if (running > 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  if (first_failure < 0) return 0;
  const ChildResult& failed = *ranks[size_t(first_failure)].ended;
  fmt::print(stderr, "gesturegen train: rank {} {}\n", first_failure, failed.describe());
  return failed.signal == 0 ? failed.exit_code : 1;
}

}  // namespace gesturegen::cli
