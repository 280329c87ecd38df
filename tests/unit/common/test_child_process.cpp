// Child processes start from an argument vector: every byte of every argument reaches the child
// unchanged, nothing is interpreted by a shell, and failures name the program.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/common/child_process.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

ChildProcessOptions capturing() {
  ChildProcessOptions options;
  options.stdout_to = ChildOutput::capture();
  options.stderr_to = ChildOutput::capture();
  return options;
}

TEST(ChildProcess, ArgumentsReachTheChildByteForByte) {
  // printf repeats its format for every argument and never interprets what %s prints.
  const std::vector<std::string> hostile = {"with space", "it's \"quoted\"", "$(touch pwned) `id` ${HOME}",
                                            "a;b|c&d>e<f", "ünïcödé → 日本語", "", "new\nline", "*", "-n"};
  std::vector<std::string> argv = {"printf", "[%s]"};
  argv.insert(argv.end(), hostile.begin(), hostile.end());
  const ChildResult result = run_child_process(argv, capturing());
  ASSERT_TRUE(result.succeeded()) << result.describe() << result.stderr_text;
  std::string expected;
  for (const std::string& argument : hostile) expected += "[" + argument + "]";
  EXPECT_EQ(result.stdout_text, expected);
}

TEST(ChildProcess, NoShellRunsWhatAnArgumentSays) {
  const fs::path dir = test::scratch_dir("child_process_injection");
  const fs::path marker = dir / "pwned";
  ChildProcessOptions options = capturing();
  options.working_directory = dir;
  // Through std::system these would each create the marker file.
  for (const std::string& attack : {std::string("x; touch pwned"), std::string("$(touch pwned)"),
                                    std::string("`touch pwned`"), std::string("x' && touch pwned && echo '")}) {
    const ChildResult result = run_child_process({"echo", attack}, options);
    ASSERT_TRUE(result.succeeded());
    EXPECT_EQ(result.stdout_text, attack + "\n");
  }
  EXPECT_FALSE(fs::exists(marker));
}

TEST(ChildProcess, ReportsTheExitStatusAndTheEndingSignal) {
  const ChildResult exited = run_child_process({"sh", "-c", "exit 7"});
  EXPECT_FALSE(exited.succeeded());
  EXPECT_EQ(exited.exit_code, 7);
  EXPECT_EQ(exited.signal, 0);
  EXPECT_EQ(exited.describe(), "exited with status 7");

  const ChildResult killed = run_child_process({"sh", "-c", "kill -9 $$"});
  EXPECT_FALSE(killed.succeeded());
  EXPECT_EQ(killed.signal, 9);
  EXPECT_EQ(killed.exit_code, -1);
  EXPECT_NE(killed.describe().find("signal 9"), std::string::npos) << killed.describe();

  EXPECT_TRUE(run_child_process({"true"}).succeeded());
}

TEST(ChildProcess, AMissingProgramIsAnErrorNamingIt) {
  try {
    run_child_process({"gesturegen-no-such-program", "--version"});
    FAIL() << "a missing program must throw";
  } catch (const ChildProcessError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'gesturegen-no-such-program'"), std::string::npos) << message;
    EXPECT_NE(message.find("not found on PATH"), std::string::npos) << message;
  }
  const fs::path dir = test::scratch_dir("child_process_missing");
  try {
    run_child_process({(dir / "no such blender").string()});
    FAIL() << "a missing program must throw";
  } catch (const ChildProcessError& error) {
    EXPECT_NE(std::string(error.what()).find("no such blender"), std::string::npos) << error.what();
  }
  const fs::path not_executable = dir / "script.sh";
  std::ofstream(not_executable) << "#!/bin/sh\necho hi\n";
  fs::permissions(not_executable, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_THROW(run_child_process({not_executable.string()}), ChildProcessError);
  EXPECT_FALSE(find_program("gesturegen-no-such-program"));
  EXPECT_TRUE(find_program("sh"));
  EXPECT_THROW(run_child_process({}), std::invalid_argument);
  EXPECT_THROW(run_child_process({"echo", std::string("a\0b", 3)}), std::invalid_argument);
}

TEST(ChildProcess, SetsEnvironmentOnTopOfOursAndTheWorkingDirectory) {
  ::setenv("GESTUREGEN_TEST_INHERITED", "from the parent", 1);
  const fs::path dir = test::scratch_dir("child_process_cwd") / "a folder with 'quotes' and ü";
  fs::create_directories(dir);
  ChildProcessOptions options = capturing();
  options.environment["GESTUREGEN_TEST_SET"] = "value with spaces; and $(no expansion)";
  options.working_directory = dir;
  const ChildResult result = run_child_process(
      {"sh", "-c", "printf '%s|%s|' \"$GESTUREGEN_TEST_SET\" \"$GESTUREGEN_TEST_INHERITED\"; pwd -P"}, options);
  ASSERT_TRUE(result.succeeded()) << result.stderr_text;
  EXPECT_EQ(result.stdout_text, "value with spaces; and $(no expansion)|from the parent|" +
                                    fs::canonical(dir).string() + "\n");

  options.working_directory = dir / "missing";
  EXPECT_THROW(run_child_process({"true"}, options), ChildProcessError);
}

TEST(ChildProcess, WritesBothStreamsToOneFileOrDiscardsThem) {
  const fs::path log = test::scratch_dir("child_process_log") / "render log ü.txt";
  ChildProcessOptions options;
  options.stdout_to = ChildOutput::to_file(log);
  options.stderr_to = ChildOutput::same_as_stdout();
  ASSERT_TRUE(run_child_process({"sh", "-c", "echo out; echo err >&2"}, options).succeeded());
  EXPECT_EQ(read_text(log), "out\nerr\n");

  options.stdout_to = ChildOutput::discard();
  options.stderr_to = ChildOutput::capture();
  const ChildResult result = run_child_process({"sh", "-c", "echo out; echo err >&2"}, options);
  EXPECT_EQ(result.stdout_text, "");
  EXPECT_EQ(result.stderr_text, "err\n");
}

TEST(ChildProcess, CapturesLargeOutputOnBothStreamsWithoutDeadlock) {
  // More than a pipe holds (64 KiB) on stderr before stdout is written: reading one stream to its
  // end before the other would block both processes forever.
  const ChildResult result =
      run_child_process({"sh", "-c", "head -c 300000 /dev/zero >&2; head -c 200000 /dev/zero"}, capturing());
  ASSERT_TRUE(result.succeeded());
  EXPECT_EQ(result.stderr_text.size(), 300000u);
  EXPECT_EQ(result.stdout_text.size(), 200000u);
}

TEST(ChildProcess, StandardInputIsEmptyByDefault) {
  const ChildResult result = run_child_process({"cat"}, capturing());
  ASSERT_TRUE(result.succeeded());
  EXPECT_EQ(result.stdout_text, "");
}

}  // namespace
}  // namespace gesturegen
