#include "hymesh/atomic_file.hpp"

#include <fstream>
#include <random>

#include "hymesh/error.hpp"

namespace hymesh {

std::string file_line(const std::string& file, long line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

AtomicPath::AtomicPath(std::filesystem::path final_path) : final_(std::move(final_path)) {
  std::random_device rd;
  // A random suffix keeps two concurrent writers of the same name from sharing a temporary.
  temp_ = final_;
  temp_ += ".tmp" + std::to_string(rd() % 1000000u);
}

AtomicPath::~AtomicPath() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicPath::commit() {
  std::error_code ec;
  std::filesystem::rename(temp_, final_, ec);
  if (ec) throw InputError(final_.string(), "cannot rename temporary file into place: " + ec.message());
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  AtomicPath out(path);
  {
    std::ofstream os(out.temp(), std::ios::binary);
    if (!os) throw InputError(path.string(), "cannot open for writing");
    write(os);
    os.flush();
    if (!os) throw InputError(path.string(), "write failed");
  }
  out.commit();
}

}  // namespace hymesh
