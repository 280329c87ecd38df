#include "core/common/atomic_file.h"

#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include "core/common/input_error.h"

namespace gesturegen {

namespace fs = std::filesystem;

void write_file_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  const fs::path directory = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(directory))
    throw InputError(target.string(), "", "the folder " + directory.string() + " does not exist");
  // A random suffix keeps two writers of the same target from sharing a temporary file.
  std::random_device entropy;
  const fs::path temp = directory / ("." + target.filename().string() + ".tmp" +
                                     std::to_string(entropy() & 0xffffff));
  try {
    write(temp);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw;
  }
  std::error_code error;
  fs::rename(temp, target, error);
  if (error) {
    fs::remove(temp, error);
    throw InputError(target.string(), "", "could not be written: " + error.message());
  }
}

void write_text_atomically(const fs::path& target, const std::string& contents) {
  write_file_atomically(target, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) throw InputError(target.string(), "", "could not be written (disk full?)");
  });
}

std::string read_whole_file(const fs::path& path) {
  std::error_code error;
  if (!fs::exists(path, error)) throw InputError(path.string(), "", "no such file");
  if (fs::is_directory(path, error)) throw InputError(path.string(), "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot be opened for reading");
  std::ostringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

}  // namespace gesturegen
