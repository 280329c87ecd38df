#include "core/audio/espeak_process.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace gesturegen {

namespace {

bool write_all(int fd, const void* data, size_t size) {
  const auto* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd, bytes, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return false;
    bytes += written;
    size -= static_cast<size_t>(written);
  }
  return true;
}

// One espeak-ng process at a time; espeak-ng itself never runs in this process.
std::mutex g_espeak_mutex;

}  // namespace

std::string run_espeak_process(const std::function<std::string()>& work, const std::string& what) {
  std::lock_guard<std::mutex> lock(g_espeak_mutex);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(what + ": pipe failed: " + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(what + ": fork failed: " + std::strerror(error));
  }
  if (pid == 0) {
    ::close(fds[0]);
    const std::string answer = work();
    // The length first, so the parent can tell a complete answer from a cut-off one.
    const uint64_t size = answer.size();
    const bool ok = write_all(fds[1], &size, sizeof size) && write_all(fds[1], answer.data(), answer.size());
    ::close(fds[1]);
    ::_exit(ok ? 0 : 1);  // no atexit handlers or destructors of the parent's objects
  }
  ::close(fds[1]);
  std::string received;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fds[0], buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    received.append(buffer, static_cast<size_t>(got));
  }
  ::close(fds[0]);
  int wait_status = 0;
  while (::waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
  }
  uint64_t size = 0;
  if (received.size() < sizeof size) throw std::runtime_error(what + ": the espeak-ng process died without an answer");
  std::memcpy(&size, received.data(), sizeof size);
  if (received.size() != sizeof size + size) throw std::runtime_error(what + ": the espeak-ng process sent a truncated answer");
  return received.substr(sizeof size);
}

}  // namespace gesturegen
