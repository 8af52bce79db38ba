/// @file memory.hpp
/// Big blocks on transparent huge pages. On the virtual machines cleave is benchmarked on, a
/// first-touch page fault costs about 10 us, so a 4 kB page costs more to fault in than to fill;
/// a 108k-equation static run spent 0.5 s of its 4 s in the faults of its own vectors, which
/// glibc maps in 4 kB pages. Blocks of 2 MB and more are therefore allocated 2 MB aligned and
/// advised MADV_HUGEPAGE (THP in "madvise" mode, the default of most distributions); the
/// block's whole 2 MB pages then come as huge pages. Where THP is off, nothing changes.
///
/// Each big block is a mapping of its own (released to the system when freed), so no heap
/// memory is ever advised. The global operator new of every program linked with cleave_lib
/// (memory.cpp) and the allocation functions handed to SuiteSparse use these; their blocks
/// are released with big_free (operator delete, SuiteSparse's free). Sanitizer and fuzzer
/// builds keep their runtimes' operator new. CLEAVE_HUGE_PAGES=0 in the environment turns
/// all of it off (plain malloc).
#pragma once
#include <cstddef>

namespace cleave {

/// Blocks from this size on get huge pages.
inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// malloc, but blocks of kHugePageBytes and more are huge-page aligned and advised, each a
/// mapping of its own. Released with big_free. nullptr on failure (bytes = 0 allocates a
/// minimal block).
void* big_alloc(std::size_t bytes) noexcept;
/// False where CLEAVE_HUGE_PAGES=0: then big_alloc is malloc.
bool huge_pages_on() noexcept;
/// calloc in the same way.
void* big_calloc(std::size_t count, std::size_t size) noexcept;
/// realloc in the same way (a block that grows to kHugePageBytes or more moves to huge pages).
void* big_realloc(void* p, std::size_t bytes) noexcept;
/// Releases a block of big_alloc, big_calloc, big_realloc or malloc (nullptr: nothing).
void big_free(void* p) noexcept;
/// True for a block of big_alloc, big_calloc or big_realloc on its own huge-page mapping.
bool is_big_block(const void* p) noexcept;
/// True where this build replaces the global operator new (not in sanitizer builds).
bool global_new_replaced() noexcept;

} // namespace cleave
