#pragma once
// What every reader harness shares (tests/fuzz/fuzz_<reader>.cpp). A harness defines
// LLVMFuzzerTestOneInput; libFuzzer drives it in the clang build (HYMESH_FUZZ), replay_main.cpp in
// every build, so that each saved finding stays a test.
//
// The outcome a reader promises for bad input is an InputError (file:line and what is wrong).
// Anything else escaping a reader (std::bad_alloc from a count the file made up, std::out_of_range,
// a foreign exception) is a finding: the harness prints it and aborts, which libFuzzer records as a
// crash with its input. Crashes, sanitizer reports, leaks and hangs are findings without help.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace hymesh::fuzz {

[[noreturn]] void unexpected_exception(std::string_view reader, std::string_view what);

// When set (the replay driver sets it), run_reader prints what each reader said of each input:
// "accepted" or its InputError message. libFuzzer runs stay silent.
inline bool report_outcomes = false;
void report_outcome(std::string_view reader, std::string_view outcome);

// Runs `read`; true when it accepted the input, false when it refused it with an InputError.
template <class Read>
bool run_reader(std::string_view reader, Read&& read);

std::string_view as_text(const std::uint8_t* data, std::size_t size);

// The input written to a file named `name` in a folder of this process's own (readers that open
// a path: the mesh formats, HDF5 above all). The folder lies in /dev/shm when there is one, so
// that a run costs no disk; the file is removed with the object.
class InputFile {
public:
  InputFile(const std::uint8_t* data, std::size_t size, std::string_view name);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

}  // namespace hymesh::fuzz

// The template's body needs InputError; kept below so that the declarations read first.
#include "hymesh/error.hpp"

template <class Read>
bool hymesh::fuzz::run_reader(std::string_view reader, Read&& read) {
  try {
    read();
    if (report_outcomes) report_outcome(reader, "accepted");
    return true;
  } catch (const InputError& e) {
    if (report_outcomes) report_outcome(reader, e.what());
    return false;
  } catch (const std::exception& e) {
    unexpected_exception(reader, e.what());
  } catch (...) {
    unexpected_exception(reader, "an exception not derived from std::exception");
  }
}
