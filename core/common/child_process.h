#pragma once
// The one way gesturegen starts another program (Blender, ffmpeg, itself): with an argument
// vector, never through a shell. A path with spaces, quotes, `$`, `;` or non-ASCII characters
// reaches the child exactly as it is, and no file name can run commands.
//
//   ChildProcessOptions options;
//   options.environment["GESTUREGEN_CLI"] = self.string();
//   options.stdout_to = ChildOutput::to_file(log); options.stderr_to = ChildOutput::same_as_stdout();
//   const ChildResult result = run_child_process({"blender", "-b", "--python", script}, options);
//   if (!result.succeeded()) throw std::runtime_error("Blender " + result.describe());
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gesturegen {

// Where one of the child's output streams goes.
struct ChildOutput {
  enum class Kind {
    Inherit,       // our own stdout / stderr (the default)
    Capture,       // collected into ChildResult::stdout_text / stderr_text
    Discard,       // /dev/null
    File,          // a file, created or truncated
    SameAsStdout,  // stderr only: wherever stdout goes (2>&1)
  };
  Kind kind = Kind::Inherit;
  std::filesystem::path file;  // Kind::File

  static ChildOutput inherit() { return {}; }
  static ChildOutput capture() { return {Kind::Capture, {}}; }
  static ChildOutput discard() { return {Kind::Discard, {}}; }
  static ChildOutput to_file(std::filesystem::path path) { return {Kind::File, std::move(path)}; }
  static ChildOutput same_as_stdout() { return {Kind::SameAsStdout, {}}; }
};

struct ChildProcessOptions {
  ChildOutput stdout_to, stderr_to;
  // Variables set (or replaced) on top of our own environment, which the child inherits.
  std::map<std::string, std::string> environment;
  // The child's working directory (default: ours). It must exist.
  std::optional<std::filesystem::path> working_directory;
  // The child's standard input reads /dev/null instead of ours, so a child that asks a question
  // (ffmpeg "Overwrite? [y/N]") can never wait forever on a terminal.
  bool stdin_from_null = true;
};

struct ChildResult {
  int exit_code = -1;  // the child's exit status, or -1 when a signal ended it
  int signal = 0;      // the signal that ended it, or 0
  std::string stdout_text, stderr_text;  // only for ChildOutput::capture()

  bool succeeded() const { return signal == 0 && exit_code == 0; }
  // "exited with status 3" / "was ended by signal 9 (Killed)", for error messages.
  std::string describe() const;
};

// The program could not be started at all: not on PATH, not executable, a missing working
// directory. The message names the program (and the folders searched).
class ChildProcessError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Starts argv[0] (searched on PATH when it has no '/', as a shell would) with argv[1..] as its
// arguments, waits for it and returns how it ended. Throws ChildProcessError when it cannot be
// started, std::invalid_argument for an empty argv or an argument holding a NUL byte.
ChildResult run_child_process(const std::vector<std::string>& argv, const ChildProcessOptions& options = {});

// Starts argv[0] as run_child_process does and returns its pid at once, for a caller that
// supervises several children (train --nproc). Its output may go anywhere but Capture
// (std::invalid_argument). The caller reaps it with poll_child_process.
int start_child_process(const std::vector<std::string>& argv, const ChildProcessOptions& options = {});
// How the started child `pid` ended, reaping it; nullopt while it still runs.
std::optional<ChildResult> poll_child_process(int pid);

// The executable argv[0] would run: the name itself when it holds a '/', else the first
// executable regular file of that name on PATH; nullopt when there is none.
std::optional<std::filesystem::path> find_program(const std::string& name);

}  // namespace gesturegen
