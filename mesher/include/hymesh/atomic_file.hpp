#pragma once
// Output files are written under a temporary name in the same folder and renamed into place only
// when complete, so a failure (bad input found late, a full disk, a crash) never leaves a partial
// file under the final name.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace hymesh {

class AtomicPath {
public:
  explicit AtomicPath(std::filesystem::path final_path);
  ~AtomicPath();  // removes the temporary file unless commit() was called
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;

  // Where to write (for libraries such as HDF5 that open files by name).
  const std::filesystem::path& temp() const { return temp_; }
  const std::filesystem::path& final_path() const { return final_; }
  // Renames the temporary file to the final name.
  void commit();

private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// Writes a text file through `write`; the stream is checked after writing, and on any failure
// (exception or stream error) nothing is left under `path`.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace hymesh
