#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>
#include <set>

#include "../../support/grids.hpp"
#include "cleave/model/insert_cohesive.hpp"

using namespace cleave;
using namespace cleave::model;

namespace {

NodeIndex add_node(Model& m, double x, double y, double z) {
  const auto i = m.nodes.size();
  m.nodes.labels.push_back(NodeLabel{7 + 2 * static_cast<std::int64_t>(i)}); // gaps on purpose
  m.nodes.coords.insert(m.nodes.coords.end(), {x, y, z});
  return i;
}

void add_elset(Model& m, const std::string& name, std::vector<ElementIndex> e) {
  ElementSet s;
  s.name = s.display = name;
  std::sort(e.begin(), e.end());
  s.elements = std::move(e);
  m.element_sets.push_back(std::move(s));
}

/// nx x ny unit squares, each cut into two counter-clockwise triangles; sets LEFT (i < nx/2),
/// RIGHT, node set BOTTOM (y = 0) and a boundary, a load and an initial velocity on them.
Model grid2d(int nx, int ny, ElementType t = ElementType::CPS3) {
  Model m;
  m.nodes.dim = 2;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      add_node(m, i, j, 0.0);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  ElementBlock b;
  b.type = t;
  b.elset = "PLATE";
  std::vector<ElementIndex> left, right;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const NodeIndex a = id(i, j), bb = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      for (auto tri : {std::array<NodeIndex, 3>{a, bb, c}, std::array<NodeIndex, 3>{a, c, d}}) {
        const auto e = b.size();
        b.labels.push_back(ElementLabel{5 + 3 * static_cast<std::int64_t>(e)});
        b.connectivity.insert(b.connectivity.end(), tri.begin(), tri.end());
        (2 * i < nx ? left : right).push_back(e);
      }
    }
  std::vector<ElementIndex> all(static_cast<std::size_t>(b.size()));
  std::iota(all.begin(), all.end(), 0);
  m.blocks.push_back(std::move(b));
  add_elset(m, "PLATE", all);
  add_elset(m, "LEFT", left);
  add_elset(m, "RIGHT", right);
  NodeSet bottom;
  bottom.name = bottom.display = "BOTTOM";
  for (int i = 0; i <= nx; ++i)
    bottom.nodes.push_back(id(i, 0));
  m.node_sets.push_back(bottom);
  Boundary fix;
  fix.target = "BOTTOM";
  fix.nodes = bottom.nodes;
  fix.first_dof = 1, fix.last_dof = 2;
  m.initial_boundaries.push_back(fix);
  Step st;
  st.name = "Pull";
  st.boundaries.push_back(fix);
  ConcentratedLoad load;
  load.nodes = {id(nx / 2, ny / 2)};
  load.dof = 2, load.value = 1.5;
  st.loads.push_back(load);
  m.steps.push_back(st);
  InitialVelocity v;
  v.nodes = {id(nx / 2, ny / 2)};
  v.value = 3.0;
  m.initial_velocities.push_back(v);
  m.build_lookups();
  return m;
}

double tet_volume(const Model& m, const NodeIndex* c) {
  const double* x[4];
  for (int a = 0; a < 4; ++a)
    x[a] = &m.nodes.coords[3 * static_cast<std::size_t>(c[a])];
  double u[3], v[3], w[3];
  for (int d = 0; d < 3; ++d)
    u[d] = x[1][d] - x[0][d], v[d] = x[2][d] - x[0][d], w[d] = x[3][d] - x[0][d];
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
          u[2] * (v[0] * w[1] - v[1] * w[0])) /
         6.0;
}

/// n^3 unit cubes, each cut into the 6 tetrahedra of the Kuhn split (conforming across
/// cubes), positive volume; element set LOW (cubes with k < n/2) and HIGH.
Model cube3d(int n) {
  Model m;
  m.nodes.dim = 3;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        add_node(m, i, j, k);
  auto id = [&](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  ElementBlock b;
  b.type = ElementType::C3D4;
  std::vector<ElementIndex> low, high;
  std::array<int, 3> perm{0, 1, 2};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        std::sort(perm.begin(), perm.end());
        do {
          std::array<int, 3> p{i, j, k};
          std::array<NodeIndex, 4> tet{};
          tet[0] = id(p[0], p[1], p[2]);
          for (int s = 0; s < 3; ++s) {
            ++p[static_cast<std::size_t>(perm[static_cast<std::size_t>(s)])];
            tet[static_cast<std::size_t>(s) + 1] = id(p[0], p[1], p[2]);
          }
          if (tet_volume(m, tet.data()) < 0) std::swap(tet[2], tet[3]);
          const auto e = b.size();
          b.labels.push_back(ElementLabel{100 + static_cast<std::int64_t>(e)});
          b.connectivity.insert(b.connectivity.end(), tet.begin(), tet.end());
          (2 * k < n ? low : high).push_back(e);
        } while (std::next_permutation(perm.begin(), perm.end()));
      }
  m.blocks.push_back(std::move(b));
  add_elset(m, "LOW", low);
  add_elset(m, "HIGH", high);
  m.build_lookups();
  return m;
}

/// n^3 bricks (C3D8 or C3D8R) of size about 1, the interior nodes moved by up to 0.15 in each
/// direction so that the faces are warped quadrilaterals (fixed seed); element sets LOW
/// (k < n/2) and HIGH.
Model bricks3d(int n, ElementType t = ElementType::C3D8, double jiggle = 0.15) {
  Model m;
  m.nodes.dim = 3;
  std::uint32_t seed = 12345;
  auto rnd = [&seed] { // in [-1, 1)
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / static_cast<double>(1u << 23) - 1.0;
  };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const bool inner = i > 0 && i < n && j > 0 && j < n && k > 0 && k < n;
        const double dx = jiggle * rnd(), dy = jiggle * rnd(), dz = jiggle * rnd();
        add_node(m, i + (inner ? dx : 0.0), j + (inner ? dy : 0.0), k + (inner ? dz : 0.0));
      }
  auto id = [&](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  ElementBlock b;
  b.type = t;
  std::vector<ElementIndex> low, high;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const auto e = b.size();
        b.labels.push_back(ElementLabel{100 + static_cast<std::int64_t>(e)});
        for (int dk = 0; dk < 2; ++dk)
          b.connectivity.insert(b.connectivity.end(),
                                {id(i, j, k + dk), id(i + 1, j, k + dk), id(i + 1, j + 1, k + dk),
                                 id(i, j + 1, k + dk)});
        (2 * k < n ? low : high).push_back(e);
      }
  m.blocks.push_back(std::move(b));
  add_elset(m, "LOW", low);
  add_elset(m, "HIGH", high);
  m.build_lookups();
  return m;
}

std::array<double, 3> coord(const Model& m, NodeIndex n) {
  const auto i = 3 * static_cast<std::size_t>(n);
  return {m.nodes.coords[i], m.nodes.coords[i + 1], m.nodes.coords[i + 2]};
}

/// The solids of a model's solid blocks (those before `stop`), flattened: type and corners.
struct Solids {
  std::vector<ElementType> type;
  std::vector<std::vector<NodeIndex>> corners;
  Solids(const Model& m, std::size_t stop) {
    for (std::size_t b = 0; b < stop; ++b) {
      const auto& blk = m.blocks[b];
      const int npe = n_nodes(blk.type);
      for (std::int32_t e = 0; e < blk.size(); ++e) {
        type.push_back(blk.type);
        corners.emplace_back(blk.connectivity.begin() + static_cast<long>(e) * npe,
                             blk.connectivity.begin() + static_cast<long>(e + 1) * npe);
      }
    }
  }
  std::size_t size() const { return type.size(); }
  /// Whether the node set `nodes` is exactly a face of solid s.
  bool is_face(std::size_t s, const std::set<NodeIndex>& nodes) const {
    for (const auto& f : geometry(type[s]).face_list()) {
      std::set<NodeIndex> fs;
      for (int a : f)
        fs.insert(corners[s][static_cast<std::size_t>(a)]);
      if (fs == nodes) return true;
    }
    return false;
  }
};

/// Independent (quadratic) oracle for the node split: solids around each old node are grouped
/// through shared faces that are not inserted; after insertion, two corners of the same old
/// node hold the same node exactly when they are in one group, the first group keeps the old
/// index, and every cohesive element joins the two solids of an inserted face. Any number of
/// solid blocks, of any types.
void check_split(const Model& before, const Model& after, const InsertReport& rep,
                 const std::function<bool(ElementIndex, ElementIndex)>& inserted) {
  const Solids s0(before, before.blocks.size()), s1(after, before.blocks.size());
  const auto ns = s0.size();
  REQUIRE(s1.size() == ns);
  std::vector<std::set<NodeIndex>> cs(ns);
  for (std::size_t s = 0; s < ns; ++s)
    cs[s] = std::set<NodeIndex>(s0.corners[s].begin(), s0.corners[s].end());
  std::vector<std::array<std::size_t, 2>> shared_ins, shared_kept;
  std::set<NodeIndex> on_ins;
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t t = s + 1; t < ns; ++t) {
      std::set<NodeIndex> common;
      std::set_intersection(cs[s].begin(), cs[s].end(), cs[t].begin(), cs[t].end(),
                            std::inserter(common, common.end()));
      if (common.size() < 2 || !s0.is_face(s, common) || !s0.is_face(t, common)) continue;
      if (inserted(static_cast<ElementIndex>(s), static_cast<ElementIndex>(t))) {
        shared_ins.push_back({s, t});
        on_ins.insert(common.begin(), common.end());
      } else {
        shared_kept.push_back({s, t});
      }
    }
  CHECK(rep.n_cohesive == static_cast<std::int64_t>(shared_ins.size()));
  // groups per old node: union-find over solids, per node
  std::int64_t expect_new = 0;
  int bad = 0;
  for (NodeIndex n = 0; n < before.nodes.size(); ++n) {
    std::vector<std::size_t> around;
    for (std::size_t s = 0; s < ns; ++s)
      if (cs[s].count(n)) around.push_back(s);
    std::vector<std::size_t> grp(around.size());
    std::iota(grp.begin(), grp.end(), 0);
    std::function<std::size_t(std::size_t)> find = [&](std::size_t x) {
      return grp[x] == x ? x : grp[x] = find(grp[x]);
    };
    if (on_ins.count(n))
      for (auto [s, t] : shared_kept) {
        auto is = std::find(around.begin(), around.end(), s),
             it = std::find(around.begin(), around.end(), t);
        if (is != around.end() && it != around.end())
          grp[find(static_cast<std::size_t>(is - around.begin()))] =
              find(static_cast<std::size_t>(it - around.begin()));
      }
    else
      for (auto& g : grp)
        g = 0;
    std::set<std::size_t> roots;
    for (std::size_t a = 0; a < around.size(); ++a)
      roots.insert(find(a));
    if (!around.empty()) expect_new += static_cast<std::int64_t>(roots.size()) - 1;
    auto new_of = [&](std::size_t s) {
      for (std::size_t a = 0; a < s0.corners[s].size(); ++a)
        if (s0.corners[s][a] == n) return s1.corners[s][a];
      return NodeIndex{-1};
    };
    for (std::size_t a = 0; a < around.size(); ++a)
      for (std::size_t c = a + 1; c < around.size(); ++c)
        if ((find(a) == find(c)) != (new_of(around[a]) == new_of(around[c]))) ++bad;
    if (!around.empty() && new_of(around[0]) != n) ++bad; // first group keeps the old node
  }
  CHECK(bad == 0);
  CHECK(rep.n_new_nodes == expect_new);
  CHECK(after.nodes.size() == before.nodes.size() + expect_new);
  // the solids keep their geometry
  int moved = 0;
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t a = 0; a < s0.corners[s].size(); ++a)
      if (coord(before, s0.corners[s][a]) != coord(after, s1.corners[s][a])) ++moved;
  CHECK(moved == 0);
}

/// Every cohesive element of every new block: shape Ok, bottom face = a face of one solid, top
/// face = the same face of another solid, normal from bottom solid to top solid; the cohesive
/// type fits the face (COH3D6 on triangles, COH3D8 on quadrilaterals, COH2D4 on edges).
void check_cohesive(const Model& m, const InsertReport& rep) {
  REQUIRE(rep.block >= 0);
  REQUIRE(rep.n_blocks >= 1);
  const Solids sol(m, static_cast<std::size_t>(rep.block));
  std::vector<std::vector<std::size_t>> solids_of(static_cast<std::size_t>(m.nodes.size()));
  for (std::size_t s = 0; s < sol.size(); ++s)
    for (NodeIndex n : sol.corners[s])
      solids_of[static_cast<std::size_t>(n)].push_back(s);
  auto holder = [&](const std::vector<NodeIndex>& face, std::ptrdiff_t not_this) {
    const std::set<NodeIndex> fs(face.begin(), face.end());
    for (std::size_t s : solids_of[static_cast<std::size_t>(face[0])])
      if (static_cast<std::ptrdiff_t>(s) != not_this && sol.is_face(s, fs))
        return static_cast<std::ptrdiff_t>(s);
    return std::ptrdiff_t{-1};
  };
  auto centroid = [&](std::size_t s) {
    std::array<double, 3> c{0, 0, 0};
    for (NodeIndex n : sol.corners[s]) {
      auto x = coord(m, n);
      for (std::size_t d = 0; d < 3; ++d)
        c[d] += x[d] / static_cast<double>(sol.corners[s].size());
    }
    return c;
  };
  int bad_shape = 0, bad_faces = 0, bad_orient = 0;
  std::int64_t total = 0;
  std::set<std::string> labels;
  for (int b = 0; b < rep.n_blocks; ++b) {
    const auto& coh = m.blocks[static_cast<std::size_t>(rep.block + b)];
    REQUIRE(is_cohesive(coh.type));
    CHECK(coh.elset == rep.elset);
    const int npc = n_nodes(coh.type), fpn = npc / 2;
    total += coh.size();
    for (std::int32_t e = 0; e < coh.size(); ++e) {
      const NodeIndex* c = &coh.connectivity[static_cast<std::size_t>(e * npc)];
      if (cohesive_shape(m, coh.type, c) != CohesiveShape::Ok) ++bad_shape;
      std::vector<NodeIndex> bot(c, c + fpn), top(c + fpn, c + npc);
      const auto sb = holder(bot, -1), st = holder(top, sb);
      if (sb < 0 || st < 0) {
        ++bad_faces;
        continue;
      }
      const auto cb = centroid(static_cast<std::size_t>(sb)),
                 ct = centroid(static_cast<std::size_t>(st));
      if (!cohesive_orientation_ok(m, coh.type, c, cb.data(), ct.data())) ++bad_orient;
    }
  }
  CHECK(total == rep.n_cohesive);
  CHECK(bad_shape == 0);
  CHECK(bad_faces == 0);
  CHECK(bad_orient == 0);
  const auto* es = m.find_element_set(rep.elset);
  REQUIRE(es != nullptr);
  CHECK(static_cast<std::int64_t>(es->elements.size()) == rep.n_cohesive);
}

} // namespace

TEST_CASE("insert_cohesive: full 2-D insertion on a structured grid") {
  const int nx = 5, ny = 3;
  for (auto t : {ElementType::CPS3, ElementType::CPE3}) {
    const Model before = grid2d(nx, ny, t);
    Model m = before;
    Diagnostics diag;
    const auto rep = insert_cohesive(m, {}, diag);
    REQUIRE_FALSE(diag.has_errors());
    // interior edges: horizontal nx(ny-1), vertical (nx-1)ny, diagonals nx*ny
    CHECK(rep.n_cohesive == nx * (ny - 1) + (nx - 1) * ny + nx * ny);
    CHECK(rep.n_interior_faces == rep.n_cohesive);
    CHECK(rep.n_boundary_faces == 2 * (nx + ny));
    // every solid has its own nodes
    CHECK(m.nodes.size() == 3 * 2 * nx * ny);
    CHECK(rep.n_split_nodes == before.nodes.size() - 2); // two corners touch one triangle
    CHECK(rep.needs_section);
    REQUIRE(m.blocks.size() == 2);
    const auto& coh = m.blocks[1];
    CHECK(coh.type == ElementType::COH2D4);
    CHECK(coh.elset == "COHESIVE");
    CHECK(coh.first == 2 * nx * ny);
    CHECK(value(coh.labels.front()) == 5 + 3 * (2 * nx * ny - 1) + 1);
    check_split(before, m, rep, [](ElementIndex, ElementIndex) { return true; });
    check_cohesive(m, rep);
    // new labels above the maximum, lookups rebuilt
    CHECK(value(m.nodes.labels[static_cast<std::size_t>(before.nodes.size())]) ==
          7 + 2 * (before.nodes.size() - 1) + 1);
    CHECK(m.find_node(m.nodes.labels.back()) == m.nodes.size() - 1);
    CHECK(m.find_element(coh.labels.back()) == m.n_elements() - 1);
    const auto* es = m.find_element_set("COHESIVE");
    REQUIRE(es != nullptr);
    CHECK(es->elements.size() == static_cast<std::size_t>(rep.n_cohesive));
    CHECK(es->elements.front() == coh.first);
  }
}

TEST_CASE("insert_cohesive: sets, boundaries, loads and velocities follow the copies") {
  const Model before = grid2d(4, 2);
  Model m = before;
  Diagnostics diag;
  insert_cohesive(m, {}, diag);
  REQUIRE_FALSE(diag.has_errors());
  // copies of a node sit at its coordinates (no two original nodes coincide here)
  auto copies = [&](NodeIndex n) {
    std::vector<NodeIndex> out;
    for (NodeIndex k = 0; k < m.nodes.size(); ++k)
      if (coord(m, k) == coord(before, n)) out.push_back(k);
    return out;
  };
  std::vector<NodeIndex> expect;
  for (NodeIndex n : before.find_node_set("BOTTOM")->nodes)
    for (NodeIndex k : copies(n))
      expect.push_back(k);
  std::sort(expect.begin(), expect.end());
  CHECK(m.find_node_set("BOTTOM")->nodes == expect);
  auto sorted = [](std::vector<NodeIndex> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  CHECK(sorted(m.initial_boundaries[0].nodes) == expect);
  CHECK(sorted(m.steps[0].boundaries[0].nodes) == expect);
  const NodeIndex mid = before.steps[0].loads[0].nodes[0];
  CHECK(copies(mid).size() == 6); // an interior node of this grid touches 6 triangles
  CHECK(sorted(m.steps[0].loads[0].nodes) == copies(mid));
  CHECK(sorted(m.initial_velocities[0].nodes) == copies(mid));
  // element sets are unchanged
  for (const auto& name : {"PLATE", "LEFT", "RIGHT"})
    CHECK(m.find_element_set(name)->elements == before.find_element_set(name)->elements);
}

TEST_CASE("insert_cohesive: between two sets only the interface nodes are split") {
  const int nx = 4, ny = 3;
  const Model before = grid2d(nx, ny);
  Model m = before;
  InsertOptions opt;
  opt.between_a = "left"; // names are matched upper-case
  opt.between_b = "RIGHT";
  opt.cohesive_elset = "Interface";
  Diagnostics diag;
  const auto rep = insert_cohesive(m, opt, diag);
  REQUIRE_FALSE(diag.has_errors());
  CHECK(rep.n_cohesive == ny);      // the vertical edges on x = nx/2
  CHECK(rep.n_new_nodes == ny + 1); // each interface node becomes two
  CHECK(rep.n_split_nodes == ny + 1);
  CHECK(m.blocks[1].elset == "INTERFACE");
  CHECK(m.find_element_set("INTERFACE") != nullptr);
  const auto* left = before.find_element_set("LEFT");
  auto is_left = [&](ElementIndex e) {
    return std::binary_search(left->elements.begin(), left->elements.end(), e);
  };
  check_split(before, m, rep,
              [&](ElementIndex a, ElementIndex b) { return is_left(a) != is_left(b); });
  check_cohesive(m, rep);
  // the split nodes are all on x = nx/2; the other nodes keep their corners
  for (NodeIndex k = before.nodes.size(); k < m.nodes.size(); ++k)
    CHECK(coord(m, k)[0] == nx / 2);
}

TEST_CASE("insert_cohesive: inside one element set") {
  const Model before = grid2d(4, 3);
  Model m = before;
  InsertOptions opt;
  opt.elset = "LEFT";
  Diagnostics diag;
  const auto rep = insert_cohesive(m, opt, diag);
  REQUIRE_FALSE(diag.has_errors());
  // LEFT is a 2 x 3 grid: interior edges 2*2 + 1*3 + 6
  CHECK(rep.n_cohesive == 2 * 2 + 1 * 3 + 2 * 3);
  const auto* left = before.find_element_set("LEFT");
  auto is_left = [&](ElementIndex e) {
    return std::binary_search(left->elements.begin(), left->elements.end(), e);
  };
  check_split(before, m, rep,
              [&](ElementIndex a, ElementIndex b) { return is_left(a) && is_left(b); });
  check_cohesive(m, rep);
}

TEST_CASE("insert_cohesive: full 3-D insertion in a cube of Kuhn tetrahedra") {
  const int n = 3;
  const Model before = cube3d(n);
  Model m = before;
  Diagnostics diag;
  const auto rep = insert_cohesive(m, {}, diag);
  REQUIRE_FALSE(diag.has_errors());
  const int cubes = n * n * n, walls = 3 * (n - 1) * n * n; // square walls between cubes
  CHECK(rep.n_cohesive == 6 * cubes + 2 * walls);
  CHECK(rep.n_boundary_faces == 6 * 2 * n * n);
  CHECK(m.nodes.size() == 4 * 6 * cubes);
  REQUIRE(m.blocks.size() == 2);
  CHECK(m.blocks[1].type == ElementType::COH3D6);
  check_split(before, m, rep, [](ElementIndex, ElementIndex) { return true; });
  check_cohesive(m, rep);
  // the solids keep a positive volume
  int negative = 0;
  for (std::int32_t e = 0; e < m.blocks[0].size(); ++e)
    negative += tet_volume(m, &m.blocks[0].connectivity[static_cast<std::size_t>(4 * e)]) <= 0;
  CHECK(negative == 0);
}

TEST_CASE("insert_cohesive: 3-D between two sets splits the mid-plane only") {
  const int n = 4;
  const Model before = cube3d(n);
  Model m = before;
  InsertOptions opt;
  opt.between_a = "LOW", opt.between_b = "HIGH";
  Diagnostics diag;
  const auto rep = insert_cohesive(m, opt, diag);
  REQUIRE_FALSE(diag.has_errors());
  CHECK(rep.n_cohesive == 2 * n * n);          // the z = n/2 plane, 2 triangles per square
  CHECK(rep.n_new_nodes == (n + 1) * (n + 1)); // every node of the plane doubles
  const auto* low = before.find_element_set("LOW");
  auto is_low = [&](ElementIndex e) {
    return std::binary_search(low->elements.begin(), low->elements.end(), e);
  };
  check_split(before, m, rep,
              [&](ElementIndex a, ElementIndex b) { return is_low(a) != is_low(b); });
  check_cohesive(m, rep);
}

TEST_CASE("insert_cohesive: full insertion in a block of bricks gives COH3D8") {
  const int n = 3;
  for (const auto t : {ElementType::C3D8, ElementType::C3D8R}) {
    CAPTURE(name(t));
    const Model before = bricks3d(n, t);
    Model m = before;
    Diagnostics diag;
    const auto rep = insert_cohesive(m, {}, diag);
    REQUIRE_FALSE(diag.has_errors());
    const int walls = 3 * (n - 1) * n * n; // faces between two bricks
    CHECK(rep.n_cohesive == walls);
    CHECK(rep.n_interior_faces == walls);
    CHECK(rep.n_boundary_faces == 6 * n * n);
    CHECK(m.nodes.size() == 8 * n * n * n); // every brick has its own nodes
    REQUIRE(m.blocks.size() == 2);
    CHECK(m.blocks[1].type == ElementType::COH3D8);
    check_split(before, m, rep, [](ElementIndex, ElementIndex) { return true; });
    check_cohesive(m, rep);
    // the bricks keep a positive volume, every cohesive element a positive mid-surface area
    // whose corner normals agree with its bottom normal
    int negative = 0, bad_mid = 0;
    for (std::int32_t e = 0; e < m.blocks[0].size(); ++e)
      negative += solid_measure(t, node_coords(t, m.nodes.coords.data(),
                                               &m.blocks[0].connectivity[8 * e])) <= 0;
    for (std::int32_t e = 0; e < m.blocks[1].size(); ++e) {
      const auto x =
          node_coords(ElementType::COH3D8, m.nodes.coords.data(), &m.blocks[1].connectivity[8 * e]);
      const auto nb = bottom_normal(ElementType::COH3D8, x);
      const auto qn = quad_normals(mid_surface(ElementType::COH3D8, x));
      for (const auto& c : qn.corner)
        bad_mid += c[0] * nb[0] + c[1] * nb[1] + c[2] * nb[2] <= 0.0;
      bad_mid += !(mid_surface_measure(ElementType::COH3D8, x) > 0.5);
    }
    CHECK(negative == 0);
    CHECK(bad_mid == 0);
  }
}

TEST_CASE("insert_cohesive: quadrilaterals get COH2D4, and mixed meshes: triangles with "
          "quadrilaterals, wedges, tetrahedra with wedges and bricks") {
  { // 4 x 3 CPS4
    Model m;
    m.nodes.dim = 2;
    for (int j = 0; j <= 3; ++j)
      for (int i = 0; i <= 4; ++i)
        add_node(m, i, j, 0.0);
    ElementBlock b;
    b.type = ElementType::CPS4;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        const NodeIndex a = j * 5 + i;
        b.labels.push_back(ElementLabel{1 + b.size()});
        b.connectivity.insert(b.connectivity.end(), {a, a + 1, a + 6, a + 5});
      }
    m.blocks.push_back(std::move(b));
    m.build_lookups();
    const Model before = m;
    Diagnostics diag;
    const auto rep = insert_cohesive(m, {}, diag);
    REQUIRE_FALSE(diag.has_errors());
    CHECK(rep.n_cohesive == 4 * 2 + 3 * 3);
    CHECK(m.blocks[1].type == ElementType::COH2D4);
    CHECK(m.nodes.size() == 4 * 12);
    check_split(before, m, rep, [](ElementIndex, ElementIndex) { return true; });
    check_cohesive(m, rep);
  }
  { // 2-D: quadrilateral | two triangles | quadrilateral, one strip of three unit squares
    Model m;
    m.nodes.dim = 2;
    for (int j = 0; j <= 1; ++j)
      for (int i = 0; i <= 3; ++i)
        add_node(m, i, j, 0.0);
    ElementBlock q, t;
    q.type = ElementType::CPS4;
    q.labels = {ElementLabel{1}, ElementLabel{3}};
    q.connectivity = {0, 1, 5, 4, 2, 3, 7, 6};
    t.type = ElementType::CPS3;
    t.first = 2;
    t.labels = {ElementLabel{10}, ElementLabel{11}};
    t.connectivity = {1, 2, 6, 1, 6, 5};
    m.blocks.push_back(q);
    m.blocks.push_back(t);
    m.build_lookups();
    const Model before = m;
    Diagnostics diag;
    const auto rep = insert_cohesive(m, {}, diag);
    REQUIRE_FALSE(diag.has_errors());
    CHECK(rep.n_cohesive == 3); // quad | triangle, the diagonal, triangle | quad
    CHECK(rep.n_blocks == 1);
    check_split(before, m, rep, [](ElementIndex, ElementIndex) { return true; });
    check_cohesive(m, rep);
  }
  { // wedges: n^3 cubes, each cut into two C3D6 along a vertical diagonal plane, interior
    // nodes moved: COH3D6 on the triangles between layers, COH3D8 on the sides
    const int n = 3;
    Model m = bricks3d(n, ElementType::C3D8, 0.1);
    test::split_into_wedges(m.blocks[0], 100);
    m.element_sets.clear(); // LOW and HIGH listed the bricks
    m.build_lookups();
    const Model before = m;
    Diagnostics diag;
    const auto rep = insert_cohesive(m, {}, diag);
    REQUIRE_FALSE(diag.has_errors());
    REQUIRE(rep.n_blocks == 2);
    std::int64_t n6 = 0, n8 = 0;
    for (int k = 0; k < 2; ++k) {
      const auto& c = m.blocks[static_cast<std::size_t>(rep.block + k)];
      (c.type == ElementType::COH3D6 ? n6 : n8) += c.size();
    }
    CHECK(n6 == 2 * n * n * (n - 1));             // the layers' triangles
    CHECK(n8 == n * n * n + 2 * n * n * (n - 1)); // the diagonals, the x and y walls
    // labels above the former maximum, each once
    std::set<std::int64_t> labels;
    for (int k = 0; k < 2; ++k)
      for (auto l : m.blocks[static_cast<std::size_t>(rep.block + k)].labels)
        labels.insert(value(l));
    CHECK(static_cast<std::int64_t>(labels.size()) == rep.n_cohesive);
    CHECK(*labels.begin() == 100 + 2 * n * n * n);
    check_split(before, m, rep, [](ElementIndex, ElementIndex) { return true; });
    check_cohesive(m, rep);
  }
  { // a brick, a wedge on its face x = 1 (a quadrilateral side), a tetrahedron on the
    // wedge's triangle y = 1: one COH3D8 and one COH3D6
    Model m;
    m.nodes.dim = 3;
    for (int k = 0; k <= 1; ++k)
      for (int j = 0; j <= 1; ++j)
        for (int i = 0; i <= 1; ++i)
          add_node(m, i, j, k); // brick nodes 0..7: i + 2j + 4k
    const NodeIndex w2 = add_node(m, 2, 0, 0), w5 = add_node(m, 2, 1, 0);
    const NodeIndex apex = add_node(m, 1.3, 2, 0.3);
    ElementBlock br, we, te;
    br.type = ElementType::C3D8;
    br.labels = {ElementLabel{1}};
    br.connectivity = {0, 1, 3, 2, 4, 5, 7, 6};
    we.type = ElementType::C3D6; // triangle (1,0,0) (1,0,1) (2,0,0) at y = 0, extruded to y = 1
    we.first = 1;
    we.labels = {ElementLabel{2}};
    we.connectivity = {1, 5, w2, 3, 7, w5};
    te.type = ElementType::C3D4; // on the wedge's face 4-6-5 at y = 1
    te.first = 2;
    te.labels = {ElementLabel{3}};
    te.connectivity = {3, 7, w5, apex};
    for (auto* b : {&br, &we, &te})
      m.blocks.push_back(*b);
    m.build_lookups();
    for (const auto& b : m.blocks)
      REQUIRE(solid_measure(
                  b.type, node_coords(b.type, m.nodes.coords.data(), b.connectivity.data())) > 0.0);
    const Model before = m;
    Diagnostics diag;
    const auto rep = insert_cohesive(m, {}, diag);
    REQUIRE_FALSE(diag.has_errors());
    REQUIRE(rep.n_blocks == 2);
    CHECK(m.blocks[static_cast<std::size_t>(rep.block)].type == ElementType::COH3D8);
    CHECK(m.blocks[static_cast<std::size_t>(rep.block) + 1].type == ElementType::COH3D6);
    CHECK(rep.n_cohesive == 2);
    check_split(before, m, rep, [](ElementIndex, ElementIndex) { return true; });
    check_cohesive(m, rep);
  }
  { // 2-D and 3-D solids together are refused, and nothing changes
    Model t = grid2d(2, 1);
    ElementBlock brick;
    brick.type = ElementType::C3D8;
    brick.first = t.n_elements();
    brick.labels = {ElementLabel{5000}};
    brick.connectivity = {0, 1, 4, 3, 0, 1, 4, 3};
    t.blocks.push_back(brick);
    t.build_lookups();
    const auto n_nodes = t.nodes.size();
    Diagnostics diag;
    insert_cohesive(t, {}, diag);
    REQUIRE(diag.n_errors() == 1);
    CHECK(diag.all()[0].message.find("2-D and 3-D solids in one model") != std::string::npos);
    CHECK(t.nodes.size() == n_nodes);
  }
}

TEST_CASE("insert_cohesive: bricks between two sets, and inside one set") {
  const int n = 4;
  const Model before = bricks3d(n);
  const auto* low = before.find_element_set("LOW");
  auto is_low = [&](ElementIndex e) {
    return std::binary_search(low->elements.begin(), low->elements.end(), e);
  };
  {
    Model m = before;
    InsertOptions opt;
    opt.between_a = "LOW", opt.between_b = "HIGH";
    Diagnostics diag;
    const auto rep = insert_cohesive(m, opt, diag);
    REQUIRE_FALSE(diag.has_errors());
    CHECK(rep.n_cohesive == n * n);              // the k = n/2 plane, one face per brick
    CHECK(rep.n_new_nodes == (n + 1) * (n + 1)); // every node of the plane doubles
    check_split(before, m, rep,
                [&](ElementIndex a, ElementIndex b) { return is_low(a) != is_low(b); });
    check_cohesive(m, rep);
  }
  {
    Model m = before;
    InsertOptions opt;
    opt.elset = "LOW"; // 4 x 4 x 2 bricks: interior walls 3*4*2 + 4*3*2 + 4*4*1
    Diagnostics diag;
    const auto rep = insert_cohesive(m, opt, diag);
    REQUIRE_FALSE(diag.has_errors());
    CHECK(rep.n_cohesive == 3 * 4 * 2 + 4 * 3 * 2 + 4 * 4 * 1);
    check_split(before, m, rep,
                [&](ElementIndex a, ElementIndex b) { return is_low(a) && is_low(b); });
    check_cohesive(m, rep);
  }
}

TEST_CASE("insert_cohesive: orientation does not depend on the solids' node order") {
  // clockwise triangles and negative tets still give cohesive normals from bottom to top
  Model m2 = grid2d(3, 2);
  for (std::int32_t e = 0; e < m2.blocks[0].size(); ++e)
    std::swap(m2.blocks[0].connectivity[static_cast<std::size_t>(3 * e + 1)],
              m2.blocks[0].connectivity[static_cast<std::size_t>(3 * e + 2)]);
  Model m3 = cube3d(2);
  for (std::int32_t e = 0; e < m3.blocks[0].size(); ++e)
    std::swap(m3.blocks[0].connectivity[static_cast<std::size_t>(4 * e + 1)],
              m3.blocks[0].connectivity[static_cast<std::size_t>(4 * e + 2)]);
  // bricks listed from the other face (5-8 first, then 1-4: inverted bricks), and rotated
  // (2-3-4-1, 6-7-8-5)
  Model mb = bricks3d(2), mr = bricks3d(2);
  for (std::int32_t e = 0; e < mb.blocks[0].size(); ++e) {
    auto* c = &mb.blocks[0].connectivity[static_cast<std::size_t>(8 * e)];
    std::rotate(c, c + 4, c + 8);
    auto* r = &mr.blocks[0].connectivity[static_cast<std::size_t>(8 * e)];
    std::rotate(r, r + 1, r + 4);
    std::rotate(r + 4, r + 5, r + 8);
  }
  for (Model* m : {&m2, &m3, &mb, &mr}) {
    Diagnostics diag;
    const auto rep = insert_cohesive(*m, {}, diag);
    REQUIRE_FALSE(diag.has_errors());
    check_cohesive(*m, rep);
  }
}

TEST_CASE("insert_cohesive: errors leave the model unchanged") {
  const Model before = grid2d(2, 2);
  SUBCASE("unknown set") {
    Model m = before;
    InsertOptions opt;
    opt.elset = "NOPE";
    Diagnostics diag;
    insert_cohesive(m, opt, diag);
    REQUIRE(diag.n_errors() == 1);
    CHECK(diag.format(diag.all()[0]) == "insert_cohesive: element set NOPE is not defined");
    CHECK(m.nodes.size() == before.nodes.size());
    CHECK(m.blocks.size() == 1);
  }
  SUBCASE("the new set exists already") {
    Model m = before;
    InsertOptions opt;
    opt.cohesive_elset = "left";
    Diagnostics diag;
    insert_cohesive(m, opt, diag);
    REQUIRE(diag.n_errors() == 1);
    CHECK(diag.all()[0].message == "element set LEFT already exists");
  }
  SUBCASE("a second insertion is refused") {
    Model m = before;
    Diagnostics diag;
    insert_cohesive(m, {}, diag);
    REQUIRE_FALSE(diag.has_errors());
    const auto n_nodes_after = m.nodes.size();
    InsertOptions opt;
    opt.cohesive_elset = "AGAIN";
    insert_cohesive(m, opt, diag);
    CHECK(diag.n_errors() == 1);
    CHECK(m.nodes.size() == n_nodes_after);
    CHECK(m.blocks.size() == 2);
  }
  SUBCASE("a face shared by three solids") {
    Model m = before;
    auto& b = m.blocks[0];
    b.labels.push_back(ElementLabel{999});
    b.connectivity.insert(b.connectivity.end(),
                          {b.connectivity[0], b.connectivity[2], 2}); // on diagonal 0-4
    Diagnostics diag;
    insert_cohesive(m, {}, diag);
    REQUIRE(diag.n_errors() == 1);
    CHECK(diag.all()[0].message.find("is shared by 3 elements") != std::string::npos);
    CHECK(m.nodes.size() == before.nodes.size());
  }
}

TEST_CASE("cohesive_shape: crossed and degenerate elements") {
  Model m;
  const NodeIndex a = add_node(m, 0, 0, 0), b = add_node(m, 1, 0, 0), c = add_node(m, 0, 1, 0);
  const NodeIndex a2 = add_node(m, 0, 0, 0), b2 = add_node(m, 1, 0, 0), c2 = add_node(m, 0, 1, 0);
  std::array<NodeIndex, 4> ok2{a, b, b2, a2}, crossed2{a, b, a2, b2}, flat2{a, a, a2, a2};
  CHECK(cohesive_shape(m, ElementType::COH2D4, ok2.data()) == CohesiveShape::Ok);
  CHECK(cohesive_shape(m, ElementType::COH2D4, crossed2.data()) == CohesiveShape::Crossed);
  CHECK(cohesive_shape(m, ElementType::COH2D4, flat2.data()) == CohesiveShape::Degenerate);
  std::array<NodeIndex, 6> ok3{a, b, c, a2, b2, c2}, mirrored3{a, b, c, a2, c2, b2},
      rotated3{a, b, c, b2, c2, a2};
  CHECK(cohesive_shape(m, ElementType::COH3D6, ok3.data()) == CohesiveShape::Ok);
  CHECK(cohesive_shape(m, ElementType::COH3D6, mirrored3.data()) == CohesiveShape::Crossed);
  CHECK(cohesive_shape(m, ElementType::COH3D6, rotated3.data()) == CohesiveShape::Crossed);
  // a finite-thickness COH2D4, top over bottom
  const NodeIndex d = add_node(m, 1, 0.2, 0), e = add_node(m, 0, 0.2, 0);
  std::array<NodeIndex, 4> thick{a, b, d, e};
  CHECK(cohesive_shape(m, ElementType::COH2D4, thick.data()) == CohesiveShape::Ok);
  const double below[3] = {0.5, -1, 0}, above[3] = {0.5, 1, 0};
  CHECK(cohesive_orientation_ok(m, ElementType::COH2D4, ok2.data(), below, above));
  CHECK_FALSE(cohesive_orientation_ok(m, ElementType::COH2D4, ok2.data(), above, below));
  const double under[3] = {0.2, 0.2, -1}, over[3] = {0.2, 0.2, 1};
  CHECK(cohesive_orientation_ok(m, ElementType::COH3D6, ok3.data(), under, over));
  CHECK_FALSE(cohesive_orientation_ok(m, ElementType::COH3D6, ok3.data(), over, under));
  // COH3D8 on the unit square a-b-q-c (q = (1, 1, 0))
  const NodeIndex q = add_node(m, 1, 1, 0), q2 = add_node(m, 1, 1, 0);
  std::array<NodeIndex, 8> ok8{a, b, q, c, a2, b2, q2, c2}, reversed8{a, b, q, c, a2, c2, q2, b2},
      rotated8{a, b, q, c, b2, q2, c2, a2}, flat8{a, a, a, a, a2, a2, a2, a2};
  CHECK(cohesive_shape(m, ElementType::COH3D8, ok8.data()) == CohesiveShape::Ok);
  CHECK(cohesive_shape(m, ElementType::COH3D8, reversed8.data()) == CohesiveShape::Crossed);
  CHECK(cohesive_shape(m, ElementType::COH3D8, rotated8.data()) == CohesiveShape::Crossed);
  CHECK(cohesive_shape(m, ElementType::COH3D8, flat8.data()) == CohesiveShape::Degenerate);
  CHECK(cohesive_orientation_ok(m, ElementType::COH3D8, ok8.data(), under, over));
  CHECK_FALSE(cohesive_orientation_ok(m, ElementType::COH3D8, ok8.data(), over, under));
}
