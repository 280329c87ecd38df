#pragma once
// A file mapped read-only into memory: its bytes are read from the page cache on demand, never
// copied into a buffer first (datasets, checkpoints).
#include <cstddef>
#include <filesystem>
#include <string_view>

namespace gesturegen {

class MappedFile {
 public:
  // Throws InputError naming the file when it is missing, not a regular file, or unreadable.
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  const std::byte* data() const { return static_cast<const std::byte*>(data_); }
  std::size_t size() const { return size_; }
  std::string_view bytes() const { return {static_cast<const char*>(data_), size_}; }
  template <typename T>
  const T* as() const { return static_cast<const T*>(data_); }

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace gesturegen
