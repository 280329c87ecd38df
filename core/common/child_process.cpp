#include "core/common/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>

extern char** environ;

namespace gesturegen {

namespace fs = std::filesystem;

namespace {

// A file descriptor closed when it goes out of scope.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd(Fd&& other) noexcept : fd_(other.release()) {}
  Fd& operator=(Fd&& other) noexcept {
    reset(other.release());
    return *this;
  }
  ~Fd() { reset(); }
  int get() const { return fd_; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  void reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

// posix_spawn's file actions, released when the spawn is done.
class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  posix_spawn_file_actions_t* get() { return &actions_; }
  void dup2(int from, int to) { check(posix_spawn_file_actions_adddup2(&actions_, from, to)); }
  void chdir(const fs::path& folder) { check(posix_spawn_file_actions_addchdir_np(&actions_, folder.c_str())); }

 private:
  static void check(int error) {
    if (error != 0) throw std::system_error(error, std::generic_category(), "posix_spawn file action");
  }
  posix_spawn_file_actions_t actions_;
};

std::string path_variable(const ChildProcessOptions* options) {
  if (options) {
    const auto it = options->environment.find("PATH");
    if (it != options->environment.end()) return it->second;
  }
  if (const char* path = std::getenv("PATH")) return path;
  return "/usr/local/bin:/usr/bin:/bin";
}

bool is_executable_file(const fs::path& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::optional<fs::path> search_path(const std::string& name, const std::string& path_list) {
  if (name.empty()) return std::nullopt;
  if (name.find('/') != std::string::npos) {
    if (fs::exists(name)) return fs::path(name);
    return std::nullopt;
  }
  std::size_t begin = 0;
  while (begin <= path_list.size()) {
    std::size_t end = path_list.find(':', begin);
    if (end == std::string::npos) end = path_list.size();
    // An empty entry means the current folder (POSIX).
    const std::string folder = end > begin ? path_list.substr(begin, end - begin) : ".";
    const fs::path candidate = fs::path(folder) / name;
    if (is_executable_file(candidate)) return candidate;
    begin = end + 1;
  }
  return std::nullopt;
}

// Our environment with the options' variables set on top: "NAME=value" strings.
std::vector<std::string> child_environment(const std::map<std::string, std::string>& overrides) {
  std::vector<std::string> entries;
  for (char** entry = environ; entry && *entry; ++entry) {
    const char* equals = std::strchr(*entry, '=');
    const std::string name = equals ? std::string(*entry, static_cast<std::size_t>(equals - *entry)) : std::string(*entry);
    if (overrides.count(name) == 0) entries.emplace_back(*entry);
  }
  for (const auto& [name, value] : overrides) {
    if (name.empty() || name.find('=') != std::string::npos || name.find('\0') != std::string::npos ||
        value.find('\0') != std::string::npos)
      throw std::invalid_argument("child process: invalid environment variable '" + name + "'");
    entries.push_back(name + "=" + value);
  }
  return entries;
}

std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> pointers;
  pointers.reserve(strings.size() + 1);
  for (std::string& s : strings) pointers.push_back(s.data());
  pointers.push_back(nullptr);
  return pointers;
}

Fd open_or_throw(const fs::path& path, int flags, const std::string& program) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
  if (fd < 0)
    throw ChildProcessError("cannot start '" + program + "': cannot open '" + path.string() +
                            "': " + std::strerror(errno));
  return Fd(fd);
}

struct Pipe {
  Fd read_end, write_end;
};

Pipe make_pipe() {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "pipe2");
  return {Fd(fds[0]), Fd(fds[1])};
}

// Reads both captured streams to their ends, without letting a full pipe block the child.
void drain(Fd& out, std::string& out_text, Fd& err, std::string& err_text) {
  char buffer[65536];
  while (out.get() >= 0 || err.get() >= 0) {
    pollfd fds[2];
    nfds_t count = 0;
    Fd* owners[2];
    std::string* texts[2];
    if (out.get() >= 0) { fds[count] = {out.get(), POLLIN, 0}; owners[count] = &out; texts[count++] = &out_text; }
    if (err.get() >= 0) { fds[count] = {err.get(), POLLIN, 0}; owners[count] = &err; texts[count++] = &err_text; }
    if (::poll(fds, count, -1) < 0) {
      if (errno == EINTR) continue;
      throw std::system_error(errno, std::generic_category(), "poll");
    }
    for (nfds_t i = 0; i < count; ++i) {
      if (fds[i].revents == 0) continue;
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        texts[i]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        owners[i]->reset();
      }
    }
  }
}

}  // namespace

std::string ChildResult::describe() const {
  if (signal != 0) {
    const char* name = ::strsignal(signal);
    return "was ended by signal " + std::to_string(signal) + (name ? std::string(" (") + name + ")" : "");
  }
  return "exited with status " + std::to_string(exit_code);
}

std::optional<fs::path> find_program(const std::string& name) { return search_path(name, path_variable(nullptr)); }

namespace {

// A started child: its pid and the files and pipes its streams were given.
struct SpawnedChild {
  pid_t pid = -1;
  Fd stdin_fd, stdout_fd, stderr_fd;
  Pipe stdout_pipe, stderr_pipe;
};

SpawnedChild spawn_child(const std::vector<std::string>& argv, const ChildProcessOptions& options) {
  if (argv.empty() || argv[0].empty()) throw std::invalid_argument("child process: no program given");
  for (const std::string& argument : argv)
    if (argument.find('\0') != std::string::npos)
      throw std::invalid_argument("child process: an argument of '" + argv[0] + "' holds a NUL byte");
  const std::string& program = argv[0];

  const std::string path_list = path_variable(&options);
  const std::optional<fs::path> executable = search_path(program, path_list);
  if (!executable) {
    if (program.find('/') != std::string::npos)
      throw ChildProcessError("cannot start '" + program + "': no such file");
    throw ChildProcessError("cannot start '" + program + "': not found on PATH (" + path_list + ")");
  }
  if (options.working_directory && !fs::is_directory(*options.working_directory))
    throw ChildProcessError("cannot start '" + program + "': its working directory '" +
                            options.working_directory->string() + "' is not a folder");

  SpawnedChild child;
  FileActions actions;
  if (options.stdin_from_null) {
    child.stdin_fd = open_or_throw("/dev/null", O_RDONLY, program);
    actions.dup2(child.stdin_fd.get(), STDIN_FILENO);
  }
  auto route = [&](const ChildOutput& to, int target, Fd& file_fd, Pipe& pipe) {
    switch (to.kind) {
      case ChildOutput::Kind::Inherit:
        break;
      case ChildOutput::Kind::Capture:
        pipe = make_pipe();
        actions.dup2(pipe.write_end.get(), target);
        break;
      case ChildOutput::Kind::Discard:
        file_fd = open_or_throw("/dev/null", O_WRONLY, program);
        actions.dup2(file_fd.get(), target);
        break;
      case ChildOutput::Kind::File:
        file_fd = open_or_throw(to.file, O_WRONLY | O_CREAT | O_TRUNC, program);
        actions.dup2(file_fd.get(), target);
        break;
      case ChildOutput::Kind::SameAsStdout:
        if (target != STDERR_FILENO) throw std::invalid_argument("child process: only stderr can follow stdout");
        actions.dup2(STDOUT_FILENO, STDERR_FILENO);
        break;
    }
  };
  route(options.stdout_to, STDOUT_FILENO, child.stdout_fd, child.stdout_pipe);
  route(options.stderr_to, STDERR_FILENO, child.stderr_fd, child.stderr_pipe);
  if (options.working_directory) actions.chdir(*options.working_directory);

  std::vector<std::string> arguments = argv;
  std::vector<char*> c_argv = c_strings(arguments);
  std::vector<std::string> environment = child_environment(options.environment);
  std::vector<char*> c_env = c_strings(environment);

  const int error = ::posix_spawn(&child.pid, executable->c_str(), actions.get(), nullptr, c_argv.data(), c_env.data());
  if (error != 0) {
    std::string why = std::strerror(error);
    if (error == EACCES) why = "'" + executable->string() + "' is not an executable file";
    if (error == ENOEXEC) why = "'" + executable->string() + "' is not a program this system can run";
    throw ChildProcessError("cannot start '" + program + "': " + why);
  }
  // Only the child writes into the pipes now: closing our write ends lets the reads see its end.
  child.stdout_pipe.write_end.reset();
  child.stderr_pipe.write_end.reset();
  return child;
}

ChildResult result_of_status(int status) {
  ChildResult result;
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
  }
  return result;
}

}  // namespace

ChildResult run_child_process(const std::vector<std::string>& argv, const ChildProcessOptions& options) {
  SpawnedChild child = spawn_child(argv, options);
  ChildResult result;
  drain(child.stdout_pipe.read_end, result.stdout_text, child.stderr_pipe.read_end, result.stderr_text);
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::system_error(errno, std::generic_category(), "waitpid");
  }
  const ChildResult ended = result_of_status(status);
  result.exit_code = ended.exit_code;
  result.signal = ended.signal;
  return result;
}

int start_child_process(const std::vector<std::string>& argv, const ChildProcessOptions& options) {
  if (options.stdout_to.kind == ChildOutput::Kind::Capture || options.stderr_to.kind == ChildOutput::Kind::Capture)
    throw std::invalid_argument("child process: a started child's output cannot be captured; send it to a file");
  return spawn_child(argv, options).pid;
}

std::optional<ChildResult> poll_child_process(int pid) {
  int status = 0;
  pid_t ended = -1;
  do {
    ended = ::waitpid(pid, &status, WNOHANG);
  } while (ended < 0 && errno == EINTR);
  if (ended < 0) throw std::system_error(errno, std::generic_category(), "waitpid");
  if (ended == 0) return std::nullopt;
  return result_of_status(status);
}

}  // namespace gesturegen
