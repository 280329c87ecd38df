#include "core/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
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

std::string read_whole_file(const fs::path& path, std::uint64_t max_bytes) {
  const std::string source = path.string();
  std::error_code error;
  if (!fs::exists(path, error)) throw InputError(source, "", "no such file");
  if (fs::is_directory(path, error)) throw InputError(source, "", "is a folder, not a file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(source, "", std::string("cannot be opened for reading: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  auto too_long = [&] {
    return InputError(source, "", "is longer than the " + std::to_string(max_bytes >> 20) +
                                      " MiB this reader accepts");
  };
  struct stat info {};
  std::string contents;
  if (::fstat(fd, &info) == 0 && S_ISREG(info.st_mode)) {
    if (static_cast<std::uint64_t>(info.st_size) > max_bytes) throw too_long();
    contents.reserve(static_cast<std::size_t>(info.st_size));
  }
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(source, "", std::string("cannot be read: ") + std::strerror(errno));
    }
    if (contents.size() + static_cast<std::size_t>(got) > max_bytes) throw too_long();
    contents.append(buffer, static_cast<std::size_t>(got));
  }
  return contents;
}

}  // namespace gesturegen
