/// @file decks.hpp
/// Deck text for tests: structured meshes with named node sets, written as Abaqus input so
/// that the tests go through the same reader as users' decks.
#pragma once
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cleave/core/format.hpp"

namespace cleave::test {

/// A rectangle [0,L]x[0,H] of nx*ny cells, two triangles per cell (CPS3 or CPE3) or one
/// quadrilateral (a 4-node `type`: CPS4, CPE4R, ...), node labels 1.. row by row, element set
/// ALL, node sets LEFT, RIGHT, BOTTOM, TOP. `jitter(i, j, x, y)` may move interior nodes
/// (distorted meshes).
struct RectMesh {
  int nx = 10, ny = 1;
  double L = 10, H = 1;
  std::string type = "CPS3";
  std::function<void(int, int, double&, double&)> jitter;
  int node(int i, int j) const { return 1 + j * (nx + 1) + i; }
  std::string text() const {
    std::ostringstream o;
    o.precision(17);
    o << "*NODE\n";
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        double x = L * i / nx, y = H * j / ny;
        if (jitter && i > 0 && i < nx && j > 0 && j < ny) jitter(i, j, x, y);
        o << node(i, j) << ", " << x << ", " << y << "\n";
      }
    o << "*ELEMENT, TYPE=" << type << ", ELSET=ALL\n";
    int e = 1;
    const bool quads = type.size() >= 4 && type[3] == '4'; // CPS4, CPE4R, ...
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (quads) {
          o << e++ << ", " << node(i, j) << ", " << node(i + 1, j) << ", " << node(i + 1, j + 1)
            << ", " << node(i, j + 1) << "\n";
          continue;
        }
        o << e++ << ", " << node(i, j) << ", " << node(i + 1, j) << ", " << node(i + 1, j + 1)
          << "\n";
        o << e++ << ", " << node(i, j) << ", " << node(i + 1, j + 1) << ", " << node(i, j + 1)
          << "\n";
      }
    auto nset = [&](const char* name, auto pred) {
      o << "*NSET, NSET=" << name << "\n";
      int k = 0;
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
          if (pred(i, j)) o << node(i, j) << (++k % 16 ? ", " : ",\n");
      o << "\n";
    };
    nset("LEFT", [&](int i, int) { return i == 0; });
    nset("RIGHT", [&](int i, int) { return i == nx; });
    nset("BOTTOM", [&](int, int j) { return j == 0; });
    nset("TOP", [&](int, int j) { return j == ny; });
    return o.str();
  }
};

/// A box [0,L]x[0,W]x[0,H] of nx*ny*nz cubes, 6 tetrahedra per cube (conforming, C3D4) or
/// one brick (`type` C3D8, C3D8R, ...) or two wedges (C3D6, cut by the plane through the
/// cube's edges 1-5 and 3-7), node sets X0, X1 (faces x = 0 and x = L), element set
/// ALL.
struct BoxMesh {
  int nx = 4, ny = 1, nz = 1;
  double L = 4, W = 1, H = 1;
  std::string type = "C3D4";
  std::function<void(int, int, int, double&, double&, double&)> jitter;
  int node(int i, int j, int k) const { return 1 + (k * (ny + 1) + j) * (nx + 1) + i; }
  std::string text() const {
    std::ostringstream o;
    o.precision(17);
    o << "*NODE\n";
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
          double x = L * i / nx, y = W * j / ny, z = H * k / nz;
          if (jitter && i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz)
            jitter(i, j, k, x, y, z);
          o << node(i, j, k) << ", " << x << ", " << y << ", " << z << "\n";
        }
    o << "*ELEMENT, TYPE=" << type << ", ELSET=ALL\n";
    int e = 1;
    if (type == "C3D6") { // each brick cut into two wedges by its diagonal plane 1-3-7-5
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i) {
            const int a = node(i, j, k), b = node(i + 1, j, k), c = node(i + 1, j + 1, k),
                      dd = node(i, j + 1, k), up = node(0, 0, k + 1) - node(0, 0, k);
            o << e++ << ", " << a << ", " << b << ", " << c << ", " << a + up << ", " << b + up
              << ", " << c + up << "\n";
            o << e++ << ", " << a << ", " << c << ", " << dd << ", " << a + up << ", " << c + up
              << ", " << dd + up << "\n";
          }
    } else if (type != "C3D4") { // bricks: face 1-2-3-4 at z = k, 5-8 above it
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i)
            o << e++ << ", " << node(i, j, k) << ", " << node(i + 1, j, k) << ", "
              << node(i + 1, j + 1, k) << ", " << node(i, j + 1, k) << ", " << node(i, j, k + 1)
              << ", " << node(i + 1, j, k + 1) << ", " << node(i + 1, j + 1, k + 1) << ", "
              << node(i, j + 1, k + 1) << "\n";
    }
    // Kuhn subdivision along the main diagonal 0-7 of each cube: 6 positive tetrahedra.
    static const int paths[6][3] = {{1, 3, 7}, {1, 5, 7}, {2, 3, 7},
                                    {2, 6, 7}, {4, 5, 7}, {4, 6, 7}};
    for (int k = 0; k < nz && type == "C3D4"; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          auto c = [&](int b) { return node(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1)); };
          auto pos = [&](int b) {
            return std::array<double, 3>{double(b & 1), double((b >> 1) & 1), double((b >> 2) & 1)};
          };
          for (const auto& p : paths) {
            int v[4] = {0, p[0], p[1], p[2]};
            // orient positively
            auto a = pos(v[0]), b = pos(v[1]), cc = pos(v[2]), d = pos(v[3]);
            double u1[3], u2[3], u3[3];
            for (int q = 0; q < 3; ++q) {
              u1[q] = b[q] - a[q];
              u2[q] = cc[q] - a[q];
              u3[q] = d[q] - a[q];
            }
            const double det = u1[0] * (u2[1] * u3[2] - u2[2] * u3[1]) -
                               u1[1] * (u2[0] * u3[2] - u2[2] * u3[0]) +
                               u1[2] * (u2[0] * u3[1] - u2[1] * u3[0]);
            if (det < 0) std::swap(v[1], v[2]);
            o << e++ << ", " << c(v[0]) << ", " << c(v[1]) << ", " << c(v[2]) << ", " << c(v[3])
              << "\n";
          }
        }
    auto nset = [&](const char* name, auto pred) {
      o << "*NSET, NSET=" << name << "\n";
      int cnt = 0;
      for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
          for (int i = 0; i <= nx; ++i)
            if (pred(i, j, k)) o << node(i, j, k) << (++cnt % 16 ? ", " : ",\n");
      o << "\n";
    };
    nset("X0", [&](int i, int, int) { return i == 0; });
    nset("X1", [&](int i, int, int) { return i == nx; });
    return o.str();
  }
};

/// Two C3D8 prisms of height 1 over the tapered quadrilateral (0,0) (2,0) (1.7,1.3) (0.2,1.1)
/// (area 2.105), stacked in z and glued by one zero-thickness COH3D8 at z = 1 (bottom on the
/// lower prism, thickness direction +z): elements 1 (LOWER), 2 (UPPER), 3 (COH), node sets
/// BOTTOM (z = 0) and TOP (z = 2); the bulk BULK (E, nu = 0, density 1), the glue COH
/// (`cohesive_material`: the material's cards after *MATERIAL, NAME=COH). `step`: the rest.
inline std::string coh3d8_prisms(double E, const std::string& cohesive_material,
                                 const std::string& step) {
  std::ostringstream o;
  o.precision(17);
  const double xy[4][2] = {{0, 0}, {2, 0}, {1.7, 1.3}, {0.2, 1.1}};
  o << "*NODE\n";
  const double zs[4] = {0, 1, 1, 2}; // lower prism 1-8, upper prism 9-16
  for (int layer = 0; layer < 4; ++layer)
    for (int a = 0; a < 4; ++a)
      o << 4 * layer + a + 1 << ", " << xy[a][0] << ", " << xy[a][1] << ", " << zs[layer] << "\n";
  o << "*ELEMENT, TYPE=C3D8, ELSET=LOWER\n1, 1, 2, 3, 4, 5, 6, 7, 8\n"
    << "*ELEMENT, TYPE=C3D8, ELSET=UPPER\n2, 9, 10, 11, 12, 13, 14, 15, 16\n"
    << "*ELEMENT, TYPE=COH3D8, ELSET=COH\n3, 5, 6, 7, 8, 9, 10, 11, 12\n"
    << "*ELSET, ELSET=BULK\nLOWER, UPPER\n"
    << "*NSET, NSET=BOTTOM\n1, 2, 3, 4\n*NSET, NSET=TOP\n13, 14, 15, 16\n"
    << "*MATERIAL, NAME=BULK\n*ELASTIC\n"
    << E << ", 0.\n*DENSITY\n1.\n"
    << "*MATERIAL, NAME=COH\n"
    << cohesive_material << "\n*SOLID SECTION, ELSET=BULK, MATERIAL=BULK\n"
    << "*COHESIVE SECTION, ELSET=COH, MATERIAL=COH, RESPONSE=TRACTION SEPARATION\n1.\n"
    << step;
  return o.str();
}

} // namespace cleave::test
