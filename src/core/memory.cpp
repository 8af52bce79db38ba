#include "cleave/core/memory.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>

namespace cleave {

bool huge_pages_on() noexcept {
  static const bool on = [] {
    const char* v = std::getenv("CLEAVE_HUGE_PAGES");
    const bool yes = !(v && v[0] == '0' && v[1] == '\0');
    // Big blocks always get their own mapping, returned to the system when freed. glibc's
    // default raises this threshold as big blocks are freed and then serves them from the
    // heap, where the advice would outlive the block and put small blocks on 2 MB pages
    // (measured: 177 -> 193 bytes per element of a million-element explicit C3D4 model).
    // Fixing that threshold also fixes glibc's heap trim threshold at its 128 kB default,
    // and a Newton loop that frees and allocates a few MB per iteration would then give the
    // heap back and fault it in again at every iteration (the static DCB of
    // bench/run-static-benchmark: 121k -> 16k page faults, 6.4 -> 5.1 s).
    if (yes) {
      mallopt(M_MMAP_THRESHOLD, static_cast<int>(kHugePageBytes));
      mallopt(M_TRIM_THRESHOLD, 64 << 20);
      mallopt(M_TOP_PAD, 16 << 20);
    }
    return yes;
  }();
  return on;
}

void* big_alloc(std::size_t bytes) noexcept {
  if (bytes < kHugePageBytes || !huge_pages_on()) return std::malloc(bytes ? bytes : 1);
  // Not rounded up to whole huge pages: the advice covers the block's own 4 kB pages, so the
  // tail beyond the last whole huge page stays on 4 kB pages instead of wasting up to 2 MB
  // per block (about 60 MB over the arrays of a million-element explicit model).
  void* p = nullptr;
  if (posix_memalign(&p, kHugePageBytes, bytes) != 0) return nullptr;
  madvise(p, (bytes + 4095) / 4096 * 4096, MADV_HUGEPAGE);
  return p;
}

void* big_calloc(std::size_t count, std::size_t size) noexcept {
  if (size && count > static_cast<std::size_t>(-1) / size) return nullptr;
  const std::size_t bytes = count * size;
  if (bytes < kHugePageBytes || !huge_pages_on()) return std::calloc(count ? count : 1, size ? size : 1);
  void* p = big_alloc(bytes);
  if (p) std::memset(p, 0, bytes); // the first touch, which the caller would do anyway
  return p;
}

void* big_realloc(void* q, std::size_t bytes) noexcept {
  if (!q) return big_alloc(bytes);
  const std::size_t have = malloc_usable_size(q);
  if (bytes < kHugePageBytes || bytes <= have || !huge_pages_on())
    return std::realloc(q, bytes ? bytes : 1);
  void* p = big_alloc(bytes);
  if (!p) return nullptr;
  std::memcpy(p, q, std::min(have, bytes));
  std::free(q);
  return p;
}

} // namespace cleave

// The replaceable global allocation functions ([new.delete]), all on big_alloc and std::free.
// The aligned (std::align_val_t) forms keep libstdc++'s, which also release with std::free.
#if !defined(__SANITIZE_ADDRESS__)
namespace {
void* new_or_throw(std::size_t bytes) {
  for (;;) {
    if (void* p = cleave::big_alloc(bytes)) return p;
    const std::new_handler h = std::get_new_handler();
    if (!h) throw std::bad_alloc();
    h();
  }
}
void* new_or_null(std::size_t bytes) noexcept {
  try {
    return new_or_throw(bytes);
  } catch (...) {
    return nullptr;
  }
}
} // namespace

void* operator new(std::size_t bytes) { return new_or_throw(bytes); }
void* operator new[](std::size_t bytes) { return new_or_throw(bytes); }
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept { return new_or_null(bytes); }
void* operator new[](std::size_t bytes, const std::nothrow_t&) noexcept { return new_or_null(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#endif
