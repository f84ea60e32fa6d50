#include "fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <unistd.h>

namespace hymesh::fuzz {

namespace {

std::filesystem::path process_folder() {
  std::error_code ec;
  const std::filesystem::path shm = "/dev/shm";
  const std::filesystem::path base = std::filesystem::is_directory(shm, ec) ? shm : std::filesystem::temp_directory_path();
  return base / ("hymesh-fuzz-" + std::to_string(::getpid()));
}

}  // namespace

void unexpected_exception(std::string_view reader, std::string_view what) {
  std::fprintf(stderr, "finding: the %.*s reader let through an exception other than InputError: %.*s\n",
               static_cast<int>(reader.size()), reader.data(), static_cast<int>(what.size()), what.data());
  std::abort();
}

void report_outcome(std::string_view reader, std::string_view outcome) {
  std::fprintf(stderr, "  %.*s reader: %.*s\n", static_cast<int>(reader.size()), reader.data(),
               static_cast<int>(outcome.size()), outcome.data());
}

std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return size == 0 ? std::string_view() : std::string_view(reinterpret_cast<const char*>(data), size);
}

InputFile::InputFile(const std::uint8_t* data, std::size_t size, std::string_view name) {
  const std::filesystem::path folder = process_folder();
  std::filesystem::create_directories(folder);
  path_ = folder / std::string(name);
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path_.c_str());
    std::abort();
  }
}

InputFile::~InputFile() {
  std::error_code ec;
  std::filesystem::remove(path_, ec);
  std::filesystem::remove(path_.parent_path(), ec);  // fails harmlessly while another file is there
}

}  // namespace hymesh::fuzz
