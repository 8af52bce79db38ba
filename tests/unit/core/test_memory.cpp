// core/memory: big blocks come 2 MB aligned (so their whole 2 MB pages can be huge pages),
// small ones from malloc; calloc zeroes, realloc keeps the contents across the threshold,
// and every block is released with std::free. The global operator new uses the same path.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "cleave/core/memory.hpp"

using namespace cleave;

namespace {
bool huge_aligned(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % kHugePageBytes == 0; }
} // namespace

TEST_CASE("big_alloc, big_calloc, big_realloc: big blocks huge-page aligned, contents kept") {
  if (!huge_pages_on()) {
    MESSAGE("CLEAVE_HUGE_PAGES=0: big blocks are plain malloc, nothing to check");
    return;
  }
  void* small = big_alloc(1000);
  REQUIRE(small);
  std::free(small);

  const std::size_t big = 3 * kHugePageBytes + 123;
  auto* a = static_cast<unsigned char*>(big_alloc(big));
  REQUIRE(a);
  CHECK(huge_aligned(a));
  std::memset(a, 7, big);
  std::free(a);

  auto* z = static_cast<unsigned char*>(big_calloc(big, 1));
  REQUIRE(z);
  CHECK(huge_aligned(z));
  bool zero = true;
  for (std::size_t i = 0; i < big; i += 4093)
    zero = zero && z[i] == 0;
  CHECK(zero);
  std::free(z);

  // grows from malloc's range into a huge-page block, then shrinks in place
  auto* r = static_cast<unsigned char*>(big_realloc(nullptr, 5000));
  REQUIRE(r);
  for (int i = 0; i < 5000; ++i)
    r[i] = static_cast<unsigned char>(i % 251);
  r = static_cast<unsigned char*>(big_realloc(r, big));
  REQUIRE(r);
  CHECK(huge_aligned(r));
  bool kept = true;
  for (int i = 0; i < 5000; ++i)
    kept = kept && r[i] == static_cast<unsigned char>(i % 251);
  CHECK(kept);
  r = static_cast<unsigned char*>(big_realloc(r, 100));
  REQUIRE(r);
  CHECK(r[99] == static_cast<unsigned char>(99 % 251));
  std::free(r);

  CHECK(big_calloc(static_cast<std::size_t>(-1) / 2, 4) == nullptr); // count * size overflows
}

TEST_CASE("operator new: a big vector is huge-page aligned (not under AddressSanitizer)") {
#if defined(__SANITIZE_ADDRESS__)
  MESSAGE("AddressSanitizer build: the global operator new is ASan's");
#else
  if (!huge_pages_on()) return;
  std::vector<double> v(kHugePageBytes / sizeof(double) + 1, 1.0);
  CHECK(huge_aligned(v.data()));
  std::vector<double> w(10, 2.0);
  CHECK(w[9] == 2.0);
#endif
}
