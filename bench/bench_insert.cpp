/// Times full cohesive insertion on a structured mesh. Prints wall time and peak resident memory.
/// Usage: bench_insert [nx ny]        1000 x 500 squares cut into 2 CPS3 (1e6 CPS3, 501501 nodes)
///        bench_insert tet [n]        n^3 cubes cut into 6 C3D4 (default n = 50: 750000 C3D4)
///        bench_insert hex [n]        n^3 C3D8 (default n = 80: 512000 C3D8)
///        bench_insert wedge [n]      n^3 cubes cut into 2 C3D6 (default n = 64: 524288 C3D6)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "../tests/support/grids.hpp"
#include "cleave/model/insert_cohesive.hpp"

using namespace cleave;
using namespace cleave::model;

namespace {
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0; // ru_maxrss is in KiB on Linux
}
} // namespace

int main(int argc, char** argv) {
  const std::string arg = argc > 1 ? argv[1] : "";
  const std::string mode = arg == "tet" || arg == "hex" || arg == "wedge" ? arg : "tri";
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  Model m;
  if (mode == "tri") {
    const int nx = argc > 2 ? std::atoi(argv[1]) : 1000, ny = argc > 2 ? std::atoi(argv[2]) : 500;
    m = test::tri_grid(nx, ny);
    std::printf("grid %d x %d of CPS3\n", nx, ny);
  } else {
    const int n = argc > 2 ? std::atoi(argv[2]) : (mode == "tet" ? 50 : mode == "hex" ? 80 : 64);
    m = mode == "tet"   ? test::tet_box(n)
        : mode == "hex" ? test::hex_box(n, n, n)
                        : test::wedge_box(n, n, n);
    std::printf("box %d^3 of %s\n", n, name(m.blocks[0].type).data());
  }
  const auto t1 = clock::now();
  const double rss_before = peak_rss_mb();
  Diagnostics diag;
  const auto rep = insert_cohesive(m, {}, diag);
  const auto t2 = clock::now();
  m.build_lookups(); // again, alone, to tell its share of the insertion time
  const double s_lookups = std::chrono::duration<double>(clock::now() - t2).count();
  const double s_build = std::chrono::duration<double>(t1 - t0).count();
  const double s_insert = std::chrono::duration<double>(t2 - t1).count();
  std::printf("%lld solids, %lld nodes before\n", static_cast<long long>(rep.n_solids),
              static_cast<long long>(m.nodes.size() - rep.n_new_nodes));
  std::string coh;
  for (int b = 0; b < rep.n_blocks; ++b) {
    const auto& blk = m.blocks[static_cast<std::size_t>(rep.block + b)];
    coh += cat(b ? " + " : "", blk.size(), " ", name(blk.type));
  }
  std::printf("inserted %lld cohesive elements (%s), %lld new nodes (%d nodes now), errors %zu\n",
              static_cast<long long>(rep.n_cohesive), coh.c_str(),
              static_cast<long long>(rep.n_new_nodes), m.nodes.size(), diag.n_errors());
  for (const auto& d : diag.all())
    std::printf("%s\n", d.message.c_str());
  std::printf(
      "build mesh %.3f s, insert_cohesive %.3f s (of which Model::build_lookups about %.3f s)\n",
      s_build, s_insert, s_lookups);
  std::printf("peak RSS %.1f MB before insertion, %.1f MB after\n", rss_before, peak_rss_mb());
  return diag.has_errors() ? 1 : 0;
}
