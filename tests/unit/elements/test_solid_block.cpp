#include <doctest/doctest.h>

#include <random>

#include "../../support/models.hpp"
#include "cleave/builder/discretization.hpp"

using namespace cleave;
using model::ElementType;

namespace {

/// Two elements sharing a face/edge, slightly irregular.
model::Model two_elements(ElementType t) {
  model::Model m;
  if (t == ElementType::C3D4) {
    m.nodes.dim = 3;
    test::add_node(m, 0, 0, 0);
    test::add_node(m, 1.1, 0.1, 0);
    test::add_node(m, 0.2, 0.9, 0.1);
    test::add_node(m, 0.1, 0.2, 1.2);
    test::add_node(m, 1.0, 1.0, 0.9);
    test::add_block(m, t, "ALL", {0, 1, 2, 3, 1, 4, 2, 3});
  } else {
    m.nodes.dim = 2;
    test::add_node(m, 0, 0);
    test::add_node(m, 1.2, 0.1);
    test::add_node(m, 0.1, 0.9);
    test::add_node(m, 1.1, 1.3);
    test::add_block(m, t, "ALL", {0, 1, 2, 1, 3, 2});
  }
  test::add_elastic(m, "STEEL", 200.0, 0.3);
  test::add_section(m, model::Section::Kind::Solid, "ALL", "STEEL", 0.7);
  test::finish(m);
  return m;
}

/// Dense global tangent of a block at u.
std::vector<double> global_tangent(const elements::SolidBlock& b, const std::vector<double>& u,
                                   bool nlgeom, int n) {
  const int d = b.dim(), nd = b.n_nodes_per_element() * d;
  std::vector<double> ke(static_cast<std::size_t>(b.size() * nd * nd)),
      K(static_cast<std::size_t>(n * n), 0.0);
  b.tangent(u, nlgeom, ke);
  for (int e = 0; e < b.size(); ++e)
    for (int r = 0; r < nd; ++r)
      for (int c = 0; c < nd; ++c) {
        const int gr = b.node(e, r / d) * d + r % d, gc = b.node(e, c / d) * d + c % d;
        K[static_cast<std::size_t>(gr * n + gc)] +=
            ke[static_cast<std::size_t>((e * nd + r) * nd + c)];
      }
  return K;
}

} // namespace

TEST_CASE("SolidBlock::tangent equals finite differences of add_internal_force") {
  for (const auto type : {ElementType::CPS3, ElementType::CPE3, ElementType::C3D4})
    for (const bool nlgeom : {false, true}) {
      CAPTURE(model::name(type));
      CAPTURE(nlgeom);
      auto m = two_elements(type);
      Diagnostics diag;
      auto disc = builder::discretize(m, false, diag);
      REQUIRE_FALSE(diag.has_errors());
      REQUIRE(disc.solids.size() == 1);
      auto& b = disc.solids[0];
      const int n = disc.n_dofs();
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> dist(-0.15, 0.15); // large enough for NLGEOM to matter
      std::vector<double> u(static_cast<std::size_t>(n)), v(static_cast<std::size_t>(n), 0.0);
      for (auto& x : u)
        x = dist(rng);
      const auto K = global_tangent(b, u, nlgeom, n);
      const double h = 1e-6;
      double kmax = 0.0, err = 0.0, sym = 0.0;
      for (int j = 0; j < n; ++j) {
        std::vector<double> up = u, um = u, fp(static_cast<std::size_t>(n), 0.0), fm(fp);
        up[static_cast<std::size_t>(j)] += h;
        um[static_cast<std::size_t>(j)] -= h;
        b.add_internal_force(up, v, nlgeom, 0.0, 0.0, fp);
        b.add_internal_force(um, v, nlgeom, 0.0, 0.0, fm);
        for (int i = 0; i < n; ++i) {
          const double fd = -(fp[static_cast<std::size_t>(i)] - fm[static_cast<std::size_t>(i)]) /
                            (2 * h); // f holds -f_int
          const double k = K[static_cast<std::size_t>(i * n + j)];
          kmax = std::max(kmax, std::abs(k));
          err = std::max(err, std::abs(k - fd));
          sym = std::max(sym, std::abs(k - K[static_cast<std::size_t>(j * n + i)]));
        }
      }
      CHECK(kmax > 10.0);
      CHECK(err / kmax < 1e-7);
      CHECK(sym / kmax < 1e-12); // hyperelastic: the tangent is symmetric
      // one element on its own (the static solver assembles in chunks) is that slice
      const auto per = static_cast<std::size_t>(b.n_nodes_per_element() * b.dim()) *
                       static_cast<std::size_t>(b.n_nodes_per_element() * b.dim());
      std::vector<double> all(per * 2), second(per, -1.0);
      b.tangent(u, nlgeom, all);
      b.tangent(u, nlgeom, second, 1, 1);
      CHECK(second ==
            std::vector<double>(all.begin() + static_cast<std::ptrdiff_t>(per), all.end()));
    }
}

TEST_CASE(
    "SolidBlock::tangent small strain: rigid motions carry no force, volume share sums to volume") {
  auto m = two_elements(ElementType::C3D4);
  Diagnostics diag;
  auto disc = builder::discretize(m, false, diag);
  const auto& b = disc.solids[0];
  const int n = disc.n_dofs();
  const auto K = global_tangent(b, std::vector<double>(static_cast<std::size_t>(n), 0.0), false, n);
  // a rigid rotation about z: u = (-y, x, 0)
  std::vector<double> rot(static_cast<std::size_t>(n));
  for (int i = 0; i < disc.n_nodes; ++i) {
    rot[static_cast<std::size_t>(3 * i)] = -m.nodes.coords[static_cast<std::size_t>(3 * i + 1)];
    rot[static_cast<std::size_t>(3 * i + 1)] = m.nodes.coords[static_cast<std::size_t>(3 * i)];
  }
  double fmax = 0.0;
  for (int i = 0; i < n; ++i) {
    double f = 0.0;
    for (int j = 0; j < n; ++j)
      f += K[static_cast<std::size_t>(i * n + j)] * rot[static_cast<std::size_t>(j)];
    fmax = std::max(fmax, std::abs(f));
  }
  CHECK(fmax < 1e-11);
  std::vector<double> mv(static_cast<std::size_t>(disc.n_nodes), 0.0), ms(mv);
  b.add_volume_share(mv);
  b.add_lumped_mass(ms); // density 1
  for (std::size_t i = 0; i < mv.size(); ++i)
    CHECK(test::rel_close(mv[i], ms[i], 1e-14));
}

TEST_CASE("SolidBlock, incompatible modes at small strain: the force is K u whatever the internal "
          "dofs left by the last call") {
  // the small-strain force solves the internal dofs with each element's cached Kaa^-1 from
  // the last value (one force evaluation); the tangent condenses a dual-number Kaa of its own:
  // K(0) u = f_int(u) to rounding, and the same force after any earlier displacement
  for (const auto type : {ElementType::CPS4I, ElementType::C3D8I}) {
    CAPTURE(model::name(type));
    const bool three = type == ElementType::C3D8I;
    model::Model m;
    m.nodes.dim = three ? 3 : 2;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jitter(-0.15, 0.15);
    for (int k = 0; k < (three ? 2 : 1); ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 3; ++i)
          test::add_node(m, 1.3 * i + jitter(rng), 0.8 * j + jitter(rng), k + jitter(rng));
    auto id = [](int i, int j, int k) { return k * 6 + j * 3 + i; };
    std::vector<int> conn;
    for (int e = 0; e < 2; ++e)
      for (int k = 0; k < (three ? 2 : 1); ++k)
        for (const auto& [i, j] : {std::pair{e, 0}, {e + 1, 0}, {e + 1, 1}, {e, 1}})
          conn.push_back(id(i, j, k));
    test::add_block(m, type, "ALL", conn);
    test::add_elastic(m, "STEEL", 200.0, 0.3);
    test::add_section(m, model::Section::Kind::Solid, "ALL", "STEEL", 0.7);
    test::finish(m);
    Diagnostics diag;
    auto disc = builder::discretize(m, false, diag);
    REQUIRE_FALSE(diag.has_errors());
    auto& b = disc.solids[0];
    const int n = disc.n_dofs();
    std::uniform_real_distribution<double> dist(-0.05, 0.05);
    std::vector<double> u1(static_cast<std::size_t>(n)), u2(u1), v(u1.size(), 0.0);
    for (std::size_t i = 0; i < u1.size(); ++i) {
      u1[i] = dist(rng);
      u2[i] = dist(rng);
    }
    const auto K = global_tangent(b, std::vector<double>(u1.size(), 0.0), false, n);
    std::vector<double> f1(u1.size(), 0.0), f2(f1), f2again(f1);
    b.add_internal_force(u2, v, false, 0.0, 0.0, f2); // internal dofs from zero
    b.add_internal_force(u1, v, false, 0.0, 0.0, f1); // ... now from those of u2
    b.add_internal_force(u2, v, false, 0.0, 0.0, f2again);
    double fmax = 0.0, err_k = 0.0, err_warm = 0.0;
    for (int i = 0; i < n; ++i) {
      double ku = 0.0;
      for (int j = 0; j < n; ++j)
        ku += K[static_cast<std::size_t>(i * n + j)] * u2[static_cast<std::size_t>(j)];
      const auto ii = static_cast<std::size_t>(i);
      fmax = std::max(fmax, std::abs(f2[ii]));
      err_k = std::max(err_k, std::abs(ku + f2[ii])); // f holds -f_int
      err_warm = std::max(err_warm, std::abs(f2again[ii] - f2[ii]));
    }
    CHECK(fmax > 1.0);
    CHECK(err_k / fmax < 1e-12);
    CHECK(err_warm / fmax < 1e-13);
  }
}
