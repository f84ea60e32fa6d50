// Runs a harness without libFuzzer: every file named on the command line, and every regular file
// in the folders named there (sorted, recursively), goes through LLVMFuzzerTestOneInput once. A
// finding aborts, so the test fails naming the input it was on. A folder that does not exist
// counts as empty (git keeps no empty folders: tests/fuzz/regressions/<reader>/ appears with its
// first finding); no input at all is a failure, as a test that runs nothing proves nothing.
//
// One allocation above kAllocationLimit is a finding too, as libFuzzer's -malloc_limit_mb makes
// it in scripts/fuzz: an input of a few kB that makes a reader ask for a gigabyte (a count in a
// header, trusted) would otherwise pass here, as memory the reader never touches costs nothing.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <iterator>
#include <new>
#include <vector>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

constexpr std::size_t kAllocationLimit = std::size_t{1024} << 20;  // scripts/fuzz: -malloc_limit_mb=1024

// Not inlined, so that the compiler does not pair the malloc inside with the operator delete of
// the caller (which frees it, as below).
[[gnu::noinline]] void* allocate(std::size_t size) {
  if (size > kAllocationLimit) {
    std::fprintf(stderr, "finding: one allocation of %zu bytes (the limit is %zu)\n", size, kAllocationLimit);
    std::abort();
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

std::vector<std::filesystem::path> inputs_of(const std::filesystem::path& arg) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  if (std::filesystem::is_directory(arg, ec)) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(arg))
      if (e.is_regular_file()) out.push_back(e.path());
    std::sort(out.begin(), out.end());
  } else if (std::filesystem::exists(arg, ec)) {
    out.push_back(arg);
  }
  return out;
}

}  // namespace

// The global allocation functions of this program.
void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

int main(int argc, char** argv) {
  hymesh::fuzz::report_outcomes = true;
  std::size_t count = 0;
  for (int i = 1; i < argc; ++i) {
    for (const std::filesystem::path& p : inputs_of(argv[i])) {
      std::ifstream in(p, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "replay: cannot open %s\n", p.c_str());
        return 1;
      }
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::fprintf(stderr, "replay: %s (%zu bytes)\n", p.c_str(), bytes.size());
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++count;
    }
  }
  std::printf("replay: %zu inputs, no finding\n", count);
  return count == 0 ? 1 : 0;
}
