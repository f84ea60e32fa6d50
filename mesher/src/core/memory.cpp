#include "hymesh/memory.hpp"

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <new>
#include <sstream>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace hymesh {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  // 1 GiB: arrays below it come from the heap and are reused; the heap is not trimmed below it.
  constexpr std::size_t kLarge = std::size_t{1} << 30;
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kLarge));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(kLarge));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // The heap grows by kLarge at once (address space only: pages are touched as used), and the
  // growth is marked for transparent huge pages: one fault per 2 MiB instead of 512. Where the
  // kernel refuses, the pages are ordinary ones.
  mallopt(M_TOP_PAD, static_cast<int>(kLarge));
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  // Larger than what is left at the top of the heap, so that the heap grows now. volatile:
  // without it GCC -O3 deletes the unused malloc/free pair, the heap never grew before the
  // madvise and the hint never applied (THPeligible 0; ~10.7k faults per 1e5-cell run, 1.8k with).
  void* volatile probe = std::malloc(std::size_t{8} << 20);
  const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::uintptr_t lo = (before + kHuge - 1) / kHuge * kHuge;
  if (after > lo + kHuge) madvise(reinterpret_cast<void*>(lo), after - lo, MADV_HUGEPAGE);
  std::free(probe);
#endif
#endif
}

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
// Blocks from this size on get a mapping of their own (at most 2 MiB of address space wasted).
constexpr std::size_t kOwnMapping = kHugePage / 8;
}  // namespace

void* map_own_pages([[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= kOwnMapping) {
    // A mapping of its own, so that a block outgrown and freed goes back to the system at once.
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = mmap(nullptr, rounded, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // a hint: if refused, the pages are ordinary ones
    return p;
  }
#endif
  return nullptr;
}

bool unmap_own_pages([[maybe_unused]] void* p, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= kOwnMapping) {
    munmap(p, (bytes + kHugePage - 1) / kHugePage * kHugePage);
    return true;
  }
#endif
  return false;
}

std::size_t peak_resident_bytes() {
#if defined(__linux__)
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) == 0) return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // KiB on Linux
#endif
  return 0;
}

std::optional<std::size_t> available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line))
    if (line.starts_with("MemAvailable:")) {
      std::istringstream fields(line.substr(13));
      std::size_t kib = 0;
      if (fields >> kib) return kib * 1024;  // "MemAvailable:   123456 kB"
    }
  return std::nullopt;
}

}  // namespace hymesh
