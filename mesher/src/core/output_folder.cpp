#include "hymesh/output_folder.hpp"

#include <fmt/format.h>
#include <system_error>
#include <unistd.h>

#include "hymesh/error.hpp"

namespace hymesh {

namespace fs = std::filesystem;

namespace {

// access() rather than the permission bits: it answers for this process (root writes anywhere
// except on a read-only file system, which access() reports).
bool writable_folder(const fs::path& dir) { return access(dir.c_str(), W_OK | X_OK) == 0; }

}  // namespace

void check_output_folder(const fs::path& dir) {
  const std::string where = fmt::format("output folder '{}'", dir.string());
  if (dir.empty()) throw InputError(where, "the path is empty");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw InputError(where, "it exists and is not a folder");
    if (!writable_folder(dir)) throw InputError(where, "the folder is not writable");
    return;
  }
  // The folder is made later, with its missing parents: the nearest existing one decides.
  fs::path parent = dir.parent_path();
  while (!parent.empty() && parent != parent.parent_path() && !fs::exists(fs::status(parent, ec)))
    parent = parent.parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::is_directory(fs::status(parent, ec)))
    throw InputError(where, fmt::format("it cannot be made: '{}' is not a folder", parent.string()));
  if (!writable_folder(parent))
    throw InputError(where, fmt::format("it cannot be made: '{}' is not writable", parent.string()));
}

}  // namespace hymesh
