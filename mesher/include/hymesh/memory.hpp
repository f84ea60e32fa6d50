#pragma once
// How the mesher asks the system for memory, in one place: the process-wide heap settings of the
// programs, and the pages of the split-tree's node pool.
#include <cstddef>
#include <memory>
#include <optional>

namespace hymesh {

// For programs that mesh or check large meshes (call once, first): freed memory stays in the
// process's heap for the next stage instead of going back to the system. Each stage allocates
// and frees arrays of tens of megabytes; with glibc's defaults each of them is a fresh mapping
// whose first touch page-faults every page again (on a virtual machine about a third of the
// checks' time at 10^6 cells). On Linux the heap's next 1 GiB is also marked for transparent
// huge pages (a hint). Does nothing where the C library has no such settings.
void keep_freed_memory_for_reuse();

// A block of `bytes` in a mapping of its own, rounded up to 2 MiB and marked for transparent
// huge pages (a hint: where refused, ordinary pages), for blocks of 256 KiB and more on Linux;
// nullptr for smaller blocks and elsewhere (the caller then uses the heap). Throws
// std::bad_alloc when the mapping fails.
void* map_own_pages(std::size_t bytes);
// Returns a block of map_own_pages to the system at once; false (nothing done) for a block that
// map_own_pages would not have mapped.
bool unmap_own_pages(void* p, std::size_t bytes);

// The process's peak resident memory so far (getrusage), in bytes; 0 where unknown.
std::size_t peak_resident_bytes();
// The memory the system can give without swapping (Linux: MemAvailable of /proc/meminfo);
// std::nullopt where unknown.
std::optional<std::size_t> available_memory_bytes();

// The split-tree node pool's allocator. Building a tree touches tens of bytes of fresh memory
// per leaf as the pool doubles; with 4 KiB pages the first touches (page faults) took a quarter
// of the build time. Large pools therefore get a mapping of their own (map_own_pages) and go
// back to the system when the pool outgrows them; small pools, and every pool where that is not
// available, std::allocator.
template <class T>
struct NodePoolAllocator {
  using value_type = T;
  NodePoolAllocator() = default;
  template <class U>
  NodePoolAllocator(const NodePoolAllocator<U>&) {}
  T* allocate(std::size_t n) {
    if (void* p = map_own_pages(n * sizeof(T))) return static_cast<T*>(p);
    return std::allocator<T>{}.allocate(n);
  }
  void deallocate(T* p, std::size_t n) {
    if (!unmap_own_pages(p, n * sizeof(T))) std::allocator<T>{}.deallocate(p, n);
  }
  friend bool operator==(const NodePoolAllocator&, const NodePoolAllocator&) { return true; }
};

}  // namespace hymesh
