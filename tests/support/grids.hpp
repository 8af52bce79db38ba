/// @file grids.hpp
/// Structured meshes built in memory, for the tests and the benchmarks (bench/ includes this
/// file too): no test framework here.
#pragma once
#include <cstdint>
#include <utility>

#include "cleave/model/model.hpp"

namespace cleave::test {

/// nx x ny squares of hx x hy, two CPS3 each ({a, a+1, c} and {a, c, c-1}); node and element
/// labels row by row from 1.
inline model::Model tri_grid(int nx, int ny, double hx = 1.0, double hy = 1.0) {
  model::Model m;
  m.nodes.dim = 2;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m.nodes.labels.push_back(NodeLabel{j * (nx + 1) + i + 1});
      m.nodes.coords.insert(m.nodes.coords.end(), {hx * i, hy * j, 0.0});
    }
  model::ElementBlock b;
  b.type = model::ElementType::CPS3;
  b.labels.reserve(2 * static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  b.connectivity.reserve(6 * static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const NodeIndex a = j * (nx + 1) + i, c = a + nx + 2;
      b.connectivity.insert(b.connectivity.end(), {a, a + 1, c, a, c, c - 1});
      b.labels.push_back(ElementLabel{b.size() + 1});
      b.labels.push_back(ElementLabel{b.size() + 1});
    }
  m.blocks.push_back(std::move(b));
  m.build_lookups();
  return m;
}

/// n^3 cubes of hx x hy x hz, six positive C3D4 each around the cube's diagonal 0-7 (Kuhn
/// subdivision; vertex bits x, y, z); labels from 1.
inline model::Model tet_box(int n, double hx = 1.0, double hy = 1.0, double hz = 1.0) {
  model::Model m;
  m.nodes.dim = 3;
  auto id = [&](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        m.nodes.labels.push_back(NodeLabel{id(i, j, k) + 1});
        m.nodes.coords.insert(m.nodes.coords.end(), {hx * i, hy * j, hz * k});
      }
  static const int tets[6][4] = {{0, 1, 3, 7}, {0, 5, 1, 7}, {0, 3, 2, 7},
                                 {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 6, 4, 7}};
  model::ElementBlock b;
  b.type = model::ElementType::C3D4;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& t : tets) {
          for (int v : t)
            b.connectivity.push_back(id(i + (v & 1), j + ((v >> 1) & 1), k + ((v >> 2) & 1)));
          b.labels.push_back(ElementLabel{b.size() + 1});
        }
  m.blocks.push_back(std::move(b));
  m.build_lookups();
  return m;
}

/// nx x ny squares of hx x hy as 4-node quadrilaterals of `type` (CPS4R, CPE4, ...), counter-
/// clockwise; labels row by row from 1.
inline model::Model quad_grid(int nx, int ny, model::ElementType type, double hx = 1.0,
                              double hy = 1.0) {
  model::Model m = tri_grid(nx, ny, hx, hy);
  model::ElementBlock b;
  b.type = type;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const NodeIndex a = j * (nx + 1) + i, c = a + nx + 2;
      b.connectivity.insert(b.connectivity.end(), {a, a + 1, c, c - 1});
      b.labels.push_back(ElementLabel{b.size() + 1});
    }
  m.blocks = {std::move(b)};
  m.build_lookups();
  return m;
}

/// nx x ny x nz bricks of hx x hy x hz (`type` C3D8 or C3D8R), Abaqus's order: nodes 1-4 the
/// face at the lower z counter-clockwise seen from above, 5-8 over them; labels from 1.
/// `jiggle` > 0 moves each interior node by up to jiggle x (hx, hy, hz) in each direction
/// (fixed pseudo-random sequence): the faces are then warped quadrilaterals.
inline model::Model hex_box(int nx, int ny, int nz, double hx = 1.0, double hy = 1.0,
                            double hz = 1.0, model::ElementType type = model::ElementType::C3D8,
                            double jiggle = 0.0) {
  model::Model m;
  m.nodes.dim = 3;
  auto id = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
  std::uint32_t seed = 2463534242u;
  auto rnd = [&seed] { // in [-1, 1)
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / static_cast<double>(1u << 23) - 1.0;
  };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const bool inner = i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz;
        const double f = inner ? jiggle : 0.0;
        const double dx = f * rnd(), dy = f * rnd(), dz = f * rnd();
        m.nodes.labels.push_back(NodeLabel{id(i, j, k) + 1});
        m.nodes.coords.insert(m.nodes.coords.end(), {hx * (i + dx), hy * (j + dy), hz * (k + dz)});
      }
  model::ElementBlock b;
  b.type = type;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        for (int dk = 0; dk < 2; ++dk)
          b.connectivity.insert(b.connectivity.end(),
                                {id(i, j, k + dk), id(i + 1, j, k + dk), id(i + 1, j + 1, k + dk),
                                 id(i, j + 1, k + dk)});
        b.labels.push_back(ElementLabel{b.size() + 1});
      }
  m.blocks.push_back(std::move(b));
  m.build_lookups();
  return m;
}

/// Cuts each brick of `b` (8 nodes, Abaqus's order) into two C3D6 by the plane through its
/// edges 1-5 and 3-7: the wedges 1-2-3 / 5-6-7 and 1-3-4 / 5-7-8; labels from `first_label`.
inline void split_into_wedges(model::ElementBlock& b, std::int64_t first_label = 1) {
  std::vector<NodeIndex> w;
  w.reserve(b.connectivity.size() / 8 * 12);
  for (std::size_t e = 0; e < b.connectivity.size() / 8; ++e) {
    const NodeIndex* c = &b.connectivity[8 * e];
    w.insert(w.end(), {c[0], c[1], c[2], c[4], c[5], c[6], c[0], c[2], c[3], c[4], c[6], c[7]});
  }
  b.type = model::ElementType::C3D6;
  b.connectivity = std::move(w);
  b.labels.clear();
  for (std::size_t e = 0; e < b.connectivity.size() / 6; ++e)
    b.labels.push_back(ElementLabel{first_label + static_cast<std::int64_t>(e)});
}

/// hex_box's bricks each cut into two C3D6 (split_into_wedges); labels from 1.
inline model::Model wedge_box(int nx, int ny, int nz, double hx = 1.0, double hy = 1.0,
                              double hz = 1.0) {
  model::Model m = hex_box(nx, ny, nz, hx, hy, hz);
  split_into_wedges(m.blocks[0]);
  m.build_lookups();
  return m;
}

/// n^3 cubes as bricks of `type` (C3D8R, C3D8, ...): hex_box(n, n, n, ...).
inline model::Model brick_box(int n, model::ElementType type, double hx = 1.0, double hy = 1.0,
                              double hz = 1.0) {
  return hex_box(n, n, n, hx, hy, hz, type);
}

} // namespace cleave::test
