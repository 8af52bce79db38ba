// model/element_geometry: the element table against Abaqus's numbering (face lists of the
// solids as the Abaqus manual gives them, the bottom-top pairing of the cohesive elements), and
// the measures and normals against closed forms.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "cleave/model/element_geometry.hpp"

using namespace cleave;
using namespace cleave::model;

namespace {

/// Abaqus (1-based) node numbers of a local node list.
std::vector<int> abaqus(const LocalNodes& l) {
  std::vector<int> r;
  for (int a : l)
    r.push_back(a + 1);
  return r;
}

std::vector<std::vector<int>> abaqus_faces(ElementType t) {
  std::vector<std::vector<int>> r;
  for (const auto& f : geometry(t).face_list())
    r.push_back(abaqus(f));
  return r;
}

/// Node coordinates of one element, owned: pts[a] = (x, y, z) of local node a.
struct Points {
  std::vector<std::array<double, 3>> pts;
  std::array<const double*, max_nodes> x{};
  explicit Points(std::vector<std::array<double, 3>> p) : pts(std::move(p)) {
    for (std::size_t a = 0; a < pts.size(); ++a)
      x[a] = pts[a].data();
  }
};

const Points kUnitTriangle({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
const Points kUnitTet({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});

void check_vec(const Vec3& v, const Vec3& want) {
  for (std::size_t i = 0; i < 3; ++i)
    CHECK(v[i] == doctest::Approx(want[i]).epsilon(1e-14));
}

} // namespace

TEST_CASE("element table: node counts, dimensions, kinds and names") {
  static_assert(n_nodes(ElementType::CPS3) == 3 && n_nodes(ElementType::CPE3) == 3 &&
                n_nodes(ElementType::C3D4) == 4 && n_nodes(ElementType::COH2D4) == 4 &&
                n_nodes(ElementType::COH3D6) == 6);
  static_assert(dimension(ElementType::CPS3) == 2 && dimension(ElementType::C3D4) == 3 &&
                dimension(ElementType::COH2D4) == 2 && dimension(ElementType::COH3D6) == 3);
  static_assert(!is_cohesive(ElementType::CPE3) && is_cohesive(ElementType::COH3D6));
  static_assert(max_nodes == 8); // C3D8
  for (ElementType t : element_types) {
    CHECK(parse_element_type(name(t)) == t);
    CHECK(geometry(t).type == t);
  }
  CHECK_FALSE(parse_element_type("C3D10").has_value());
  CHECK_FALSE(parse_element_type("cps3").has_value()); // upper-case names only
  CHECK(cohesive_type_for_face(ElementType::CPS3, 0) == ElementType::COH2D4);
  CHECK(cohesive_type_for_face(ElementType::CPE3, 2) == ElementType::COH2D4);
  CHECK(cohesive_type_for_face(ElementType::C3D4, 0) == ElementType::COH3D6);
  CHECK(cohesive_type_for_face(ElementType::C3D8, 5) == ElementType::COH3D8);
  CHECK(cohesive_type_for_face(ElementType::C3D8R, 0) == ElementType::COH3D8);
  // the wedge: triangles S1, S2, quadrilaterals S3..S5
  CHECK(cohesive_type_for_face(ElementType::C3D6, 0) == ElementType::COH3D6);
  CHECK(cohesive_type_for_face(ElementType::C3D6, 1) == ElementType::COH3D6);
  for (int f = 2; f < 5; ++f)
    CHECK(cohesive_type_for_face(ElementType::C3D6, f) == ElementType::COH3D8);
  CHECK_FALSE(cohesive_type_for_face(ElementType::C3D6, 5).has_value());
  CHECK_FALSE(cohesive_type_for_face(ElementType::COH2D4, 0).has_value());
  CHECK_FALSE(cohesive_type_for_face(ElementType::COH3D8, 0).has_value());
  static_assert(n_nodes(ElementType::COH3D8) == 8 && dimension(ElementType::COH3D8) == 3 &&
                is_cohesive(ElementType::COH3D8) && n_shear(ElementType::COH3D8) == 2);
  CHECK(geometry(ElementType::COH3D8).xdmf == "Hexahedron");
  CHECK(geometry(ElementType::COH3D8).shape == Shape::Hexahedron);
}

TEST_CASE("element table: faces of CPS3, CPE3 and C3D4 in Abaqus's numbering S1..Sn") {
  // 3-node triangles: S1 = 1-2, S2 = 2-3, S3 = 3-1
  const std::vector<std::vector<int>> tri{{1, 2}, {2, 3}, {3, 1}};
  CHECK(abaqus_faces(ElementType::CPS3) == tri);
  CHECK(abaqus_faces(ElementType::CPE3) == tri);
  // C3D4: S1 = 1-2-3, S2 = 1-4-2, S3 = 2-4-3, S4 = 3-4-1
  CHECK(abaqus_faces(ElementType::C3D4) ==
        std::vector<std::vector<int>>{{1, 2, 3}, {1, 4, 2}, {2, 4, 3}, {3, 4, 1}});
  CHECK(geometry(ElementType::COH2D4).face_list().empty());
}

TEST_CASE("element table: quadrilaterals and bricks in Abaqus's numbering") {
  const std::vector<std::vector<int>> quad{{1, 2}, {2, 3}, {3, 4}, {4, 1}};
  for (ElementType t :
       {ElementType::CPS4, ElementType::CPE4, ElementType::CPS4R, ElementType::CPE4R}) {
    CHECK(abaqus_faces(t) == quad);
    CHECK(geometry(t).xdmf == "Quadrilateral");
    CHECK(cohesive_type_for_face(t, 3) == ElementType::COH2D4);
  }
  // C3D8: S1 = 1-2-3-4, S2 = 5-8-7-6, S3 = 1-5-6-2, S4 = 2-6-7-3, S5 = 3-7-8-4, S6 = 4-8-5-1
  CHECK(abaqus_faces(ElementType::C3D8) ==
        std::vector<std::vector<int>>{
            {1, 2, 3, 4}, {5, 8, 7, 6}, {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 8, 4}, {4, 8, 5, 1}});
  CHECK(geometry(ElementType::C3D8R).xdmf == "Hexahedron");
  CHECK(geometry(ElementType::CPS4R).integration == Integration::Reduced);
  CHECK(geometry(ElementType::C3D8).integration == Integration::Full);
  CHECK(geometry(ElementType::CPE4).stress_state == StressState::PlaneStrain);
  CHECK(geometry(ElementType::CPS3).stress_state == StressState::PlaneStress);
}

TEST_CASE("element geometry: areas, volumes, face normals and corner Jacobians of quads and "
          "bricks") {
  // a general convex quadrilateral: the shoelace area
  const Points q({{0, 0, 0}, {4, 0.5, 0}, {3.5, 3, 0}, {0.5, 2.5, 0}});
  const double shoelace =
      0.5 * ((0 * 0.5 - 4 * 0) + (4 * 3 - 3.5 * 0.5) + (3.5 * 2.5 - 0.5 * 3) + (0.5 * 0 - 0 * 2.5));
  CHECK(solid_measure(ElementType::CPS4, q.x) == doctest::Approx(shoelace).epsilon(1e-14));
  CHECK(corner_jacobian_ratio(ElementType::CPS4, q.x) > 0.0);
  // its edges' outward normals sum to zero and have the edge lengths
  Vec3 sum{};
  for (int f = 0; f < 4; ++f) {
    const Vec3 n = face_normal(ElementType::CPE4R, f, q.x);
    for (std::size_t i = 0; i < 3; ++i)
      sum[i] += n[i];
  }
  check_vec(sum, {0, 0, 0});
  check_vec(face_normal(ElementType::CPS4, 0, q.x), {0.5, -4, 0});
  // non-convex: node 3 pulled inside the triangle 1-2-4, positive area, negative corner
  const Points nc({{0, 0, 0}, {1, 0, 0}, {0.2, 0.2, 0}, {0, 1, 0}});
  CHECK(solid_measure(ElementType::CPS4, nc.x) > 0.0);
  CHECK(corner_jacobian_ratio(ElementType::CPS4, nc.x) < 0.0);
  CHECK(gauss_jacobian_ratio(ElementType::CPS4, nc.x) < 0.0);
  const Points slight({{0, 0, 0}, {1, 0, 0}, {0.45, 0.45, 0}, {0, 1, 0}}); // just inside 2-4
  CHECK(corner_jacobian_ratio(ElementType::CPS4, slight.x) < 0.0);
  CHECK(gauss_jacobian_ratio(ElementType::CPS4, slight.x) > 0.0);
  CHECK(gauss_jacobian_ratio(ElementType::CPS4, q.x) > 0.0);
  // an affine brick: volume det(A) (the reference cube has volume 8, J = A / 2), ratio 1
  const double A[3][3] = {{2.0, 0.3, -0.4}, {0.1, 1.5, 0.2}, {0.5, -0.2, 0.8}};
  const double detA = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                      A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                      A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  std::vector<std::array<double, 3>> pts;
  for (const auto& c : kCorners) {
    std::array<double, 3> p{0.4, -0.3, 1.1};
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j)
        p[i] += A[i][j] * 0.5 * (c[j] + 1.0);
    pts.push_back(p);
  }
  const Points brick(pts);
  CHECK(solid_measure(ElementType::C3D8, brick.x) == doctest::Approx(detA).epsilon(1e-14));
  CHECK(corner_jacobian_ratio(ElementType::C3D8, brick.x) == doctest::Approx(1.0).epsilon(1e-13));
  Vec3 hs{};
  for (int f = 0; f < 6; ++f) {
    const Vec3 n = face_normal(ElementType::C3D8R, f, brick.x);
    for (std::size_t i = 0; i < 3; ++i)
      hs[i] += n[i];
  }
  check_vec(hs, {0, 0, 0});
  // the unit cube: face S1 (z = 0) points down with area 1, S2 (z = 1) up
  const Points cube(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}});
  check_vec(face_normal(ElementType::C3D8, 0, cube.x), {0, 0, -1});
  check_vec(face_normal(ElementType::C3D8, 1, cube.x), {0, 0, 1});
  check_vec(face_normal(ElementType::C3D8, 2, cube.x), {0, -1, 0});
  check_vec(face_normal(ElementType::C3D8, 5, cube.x), {-1, 0, 0});
  CHECK(solid_measure(ElementType::C3D8, cube.x) == doctest::Approx(1.0));
  // shape functions: partition of unity, N_a(node b) = delta_ab, derivatives sum to zero
  for (const auto& c : kCorners) {
    double N[8], dN[8][3];
    iso_shape(Shape::Hexahedron, c.data(), N, dN);
    double sn = 0.0, sd[3] = {};
    for (int a = 0; a < 8; ++a) {
      sn += N[a];
      for (int j = 0; j < 3; ++j)
        sd[j] += dN[a][j];
    }
    CHECK(sn == doctest::Approx(1.0));
    for (double x : sd)
      CHECK(std::abs(x) < 1e-15);
    int ones = 0;
    for (int a = 0; a < 8; ++a)
      ones += N[a] == 1.0 ? 1 : 0;
    CHECK(ones == 1);
  }
}

TEST_CASE("element geometry: the wedge C3D6") {
  // Abaqus: S1 = 1-2-3, S2 = 4-6-5, S3 = 1-4-5-2, S4 = 2-5-6-3, S5 = 3-6-4-1
  CHECK(abaqus_faces(ElementType::C3D6) ==
        std::vector<std::vector<int>>{
            {1, 2, 3}, {4, 6, 5}, {1, 4, 5, 2}, {2, 5, 6, 3}, {3, 6, 4, 1}});
  CHECK(geometry(ElementType::C3D6).xdmf == "Wedge");
  CHECK(geometry(ElementType::C3D6).integration == Integration::Gauss);
  // a right prism over the triangle (0,0) (2,0) (0,1), height 3: volume 3, outward faces
  const Points w({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, 3}, {2, 0, 3}, {0, 1, 3}});
  CHECK(solid_measure(ElementType::C3D6, w.x) == doctest::Approx(3.0).epsilon(1e-14));
  CHECK(corner_jacobian_ratio(ElementType::C3D6, w.x) == doctest::Approx(1.0).epsilon(1e-13));
  CHECK(gauss_jacobian_ratio(ElementType::C3D6, w.x) == doctest::Approx(1.0).epsilon(1e-13));
  check_vec(face_normal(ElementType::C3D6, 0, w.x), {0, 0, -1});
  check_vec(face_normal(ElementType::C3D6, 1, w.x), {0, 0, 1});
  check_vec(face_normal(ElementType::C3D6, 2, w.x), {0, -6, 0});
  check_vec(face_normal(ElementType::C3D6, 3, w.x), {3, 6, 0});
  check_vec(face_normal(ElementType::C3D6, 4, w.x), {-3, 0, 0});
  // a sheared, tapered wedge: the five outward normals close, the volume is the exact
  // integral (the divergence theorem: V = sum over faces of centroid . n / 3 for planar faces)
  const Points t(
      {{0, 0, 0}, {2, 0.2, 0}, {0.3, 1, 0}, {0.5, 0.1, 2}, {2.1, 0.4, 2.2}, {0.6, 1.3, 2}});
  Vec3 sum{};
  for (int f = 0; f < 5; ++f) {
    const Vec3 n = face_normal(ElementType::C3D6, f, t.x);
    for (std::size_t i = 0; i < 3; ++i)
      sum[i] += n[i];
  }
  check_vec(sum, {0, 0, 0});
  CHECK(solid_measure(ElementType::C3D6, t.x) > 0.0);
  // nodes 4-6 below the bottom: negative volume
  const Points inv({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, -3}, {2, 0, -3}, {0, 1, -3}});
  CHECK(solid_measure(ElementType::C3D6, inv.x) == doctest::Approx(-3.0));
  // shape functions: N_a(node b) = delta_ab, partition of unity, derivatives sum to zero, and
  // the 6 mass points integrate each N_a to 1/6 of the reference volume on the prism
  for (int b = 0; b < 6; ++b) {
    double N[8], dN[8][3];
    iso_shape(Shape::Wedge, kWedgeNodes[static_cast<std::size_t>(b)].data(), N, dN);
    double sd[3] = {};
    for (int a = 0; a < 6; ++a) {
      CHECK(N[a] == doctest::Approx(a == b ? 1.0 : 0.0));
      for (int j = 0; j < 3; ++j)
        sd[j] += dN[a][j];
    }
    for (double x : sd)
      CHECK(std::abs(x) < 1e-15);
  }
  std::array<std::array<double, 3>, 8> xi;
  std::array<double, 8> wq;
  CHECK(gauss_points(Shape::Wedge, xi, wq) == 2);
  CHECK(wq[0] + wq[1] == doctest::Approx(reference_measure(Shape::Wedge)));
  const int nm = mass_points(Shape::Wedge, xi, wq);
  REQUIRE(nm == 6);
  double share[6] = {};
  for (int q = 0; q < nm; ++q) {
    double N[8];
    iso_shape(Shape::Wedge, xi[static_cast<std::size_t>(q)].data(), N, nullptr);
    for (int a = 0; a < 6; ++a)
      share[a] += wq[static_cast<std::size_t>(q)] * N[a];
  }
  for (double x : share)
    CHECK(x == doctest::Approx(1.0 / 6.0).epsilon(1e-14));
}

TEST_CASE("element table: edges lie on faces, and a tetrahedron has V - E + F = 2") {
  for (ElementType t : {ElementType::CPS3, ElementType::C3D4, ElementType::CPS4, ElementType::C3D8,
                        ElementType::C3D6}) {
    const auto& g = geometry(t);
    for (const auto& e : g.edge_list()) {
      REQUIRE(e.size == 2);
      bool on_face = false;
      for (const auto& f : g.face_list()) {
        int hits = 0;
        for (int a : f)
          hits += (a == e[0] || a == e[1]) ? 1 : 0;
        on_face = on_face || hits == 2;
      }
      CHECK(on_face);
    }
  }
  const auto& tet = geometry(ElementType::C3D4);
  CHECK(tet.n_nodes - tet.n_edges + tet.n_faces == 2);
  const auto& hex = geometry(ElementType::C3D8R);
  CHECK(hex.n_nodes - hex.n_edges + hex.n_faces == 2);
  CHECK(geometry(ElementType::COH3D6).n_edges == 9);             // a wedge
  CHECK(geometry(ElementType::COH3D8).edge_list().size() == 12); // the brick's
  CHECK(std::ranges::equal(geometry(ElementType::COH3D8).edge_list(), hex.edge_list()));
}

TEST_CASE("element table: cohesive bottom and top faces and their node pairs") {
  // COH2D4: bottom 1-2, top 4-3 (4 over 1, 3 over 2)
  const auto& c2 = geometry(ElementType::COH2D4);
  CHECK(abaqus(c2.bottom) == std::vector<int>{1, 2});
  CHECK(abaqus(c2.top) == std::vector<int>{4, 3});
  // COH3D6: bottom 1-2-3, top 4-5-6 (4 over 1, 5 over 2, 6 over 3)
  const auto& c3 = geometry(ElementType::COH3D6);
  CHECK(abaqus(c3.bottom) == std::vector<int>{1, 2, 3});
  CHECK(abaqus(c3.top) == std::vector<int>{4, 5, 6});
  static_assert(partner(ElementType::COH2D4, 0) == 3 && partner(ElementType::COH2D4, 3) == 0 &&
                partner(ElementType::COH2D4, 1) == 2 && partner(ElementType::COH2D4, 2) == 1);
  for (int a = 0; a < 3; ++a) {
    CHECK(partner(ElementType::COH3D6, a) == a + 3);
    CHECK(partner(ElementType::COH3D6, a + 3) == a);
  }
  // COH3D8: bottom 1-2-3-4, top 5-6-7-8 (5 over 1, ..., 8 over 4)
  const auto& c8 = geometry(ElementType::COH3D8);
  CHECK(abaqus(c8.bottom) == std::vector<int>{1, 2, 3, 4});
  CHECK(abaqus(c8.top) == std::vector<int>{5, 6, 7, 8});
  for (int a = 0; a < 4; ++a) {
    CHECK(partner(ElementType::COH3D8, a) == a + 4);
    CHECK(partner(ElementType::COH3D8, a + 4) == a);
  }
  CHECK(partner(ElementType::C3D4, 0) == -1);
  CHECK(geometry(ElementType::CPS3).bottom.size == 0);
}

TEST_CASE("element geometry: outward face normals of the unit triangle and tetrahedron") {
  // length = edge length / face area; the sum over a closed boundary vanishes
  check_vec(face_normal(ElementType::CPS3, 0, kUnitTriangle.x), {0, -1, 0});
  check_vec(face_normal(ElementType::CPS3, 1, kUnitTriangle.x), {1, 1, 0});
  check_vec(face_normal(ElementType::CPE3, 2, kUnitTriangle.x), {-1, 0, 0});
  check_vec(face_normal(ElementType::C3D4, 0, kUnitTet.x), {0, 0, -0.5});    // z = 0
  check_vec(face_normal(ElementType::C3D4, 1, kUnitTet.x), {0, -0.5, 0});    // y = 0
  check_vec(face_normal(ElementType::C3D4, 2, kUnitTet.x), {0.5, 0.5, 0.5}); // x + y + z = 1
  check_vec(face_normal(ElementType::C3D4, 3, kUnitTet.x), {-0.5, 0, 0});    // x = 0
  // a general tetrahedron: outward (away from the centroid), areas sum to zero
  const Points tet({{0.3, -0.2, 0.1}, {2.1, 0.4, -0.3}, {0.5, 1.7, 0.2}, {0.6, 0.3, 1.9}});
  REQUIRE(solid_measure(ElementType::C3D4, tet.x) > 0);
  Vec3 sum{};
  for (int f = 0; f < 4; ++f) {
    const Vec3 n = face_normal(ElementType::C3D4, f, tet.x);
    const auto& face = geometry(ElementType::C3D4).faces[static_cast<std::size_t>(f)];
    double out = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      double fc = 0.0, ec = 0.0;
      for (int a : face)
        fc += tet.pts[static_cast<std::size_t>(a)][i] / 3.0;
      for (const auto& p : tet.pts)
        ec += p[i] / 4.0;
      out += n[i] * (fc - ec);
      sum[i] += n[i];
    }
    CHECK(out > 0.0);
    // Abaqus's own order: the right-hand normal points in
    const auto fn = facet_normal(
        3, std::array<const double*, 3>{tet.x[face[0]], tet.x[face[1]], tet.x[face[2]]});
    check_vec(fn, {-2 * n[0], -2 * n[1], -2 * n[2]});
  }
  for (double s : sum)
    CHECK(std::abs(s) < 1e-14);
}

TEST_CASE("element geometry: signed areas and volumes against closed forms") {
  CHECK(solid_measure(ElementType::CPS3, kUnitTriangle.x) == 0.5);
  CHECK(solid_measure(ElementType::C3D4, kUnitTet.x) == doctest::Approx(1.0 / 6.0));
  // legs 4 and 3: area 6; clockwise: -6 (z is ignored in 2-D)
  const Points tri({{1, 1, 5}, {5, 1, -2}, {1, 4, 0}});
  CHECK(solid_measure(ElementType::CPE3, tri.x) == doctest::Approx(6.0));
  const Points cw({{1, 1, 0}, {1, 4, 0}, {5, 1, 0}});
  CHECK(solid_measure(ElementType::CPS3, cw.x) == doctest::Approx(-6.0));
  // edges 2, 3, 4 along the axes: volume 4; two nodes swapped: -4
  const Points box({{1, 1, 1}, {3, 1, 1}, {1, 4, 1}, {1, 1, 5}});
  CHECK(solid_measure(ElementType::C3D4, box.x) == doctest::Approx(4.0));
  const Points swapped({{1, 1, 1}, {1, 4, 1}, {3, 1, 1}, {1, 1, 5}});
  CHECK(solid_measure(ElementType::C3D4, swapped.x) == doctest::Approx(-4.0));
  // an affine image of the unit tetrahedron: det(A) / 6
  const double A[3][3] = {{2.0, 0.3, -0.4}, {0.1, 1.5, 0.2}, {0.5, -0.2, 0.8}};
  const double detA = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                      A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                      A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  std::vector<std::array<double, 3>> img{{0.7, -0.1, 0.4}};
  for (int j = 0; j < 3; ++j)
    img.push_back({img[0][0] + A[0][j], img[0][1] + A[1][j], img[0][2] + A[2][j]});
  const Points aff(img);
  CHECK(solid_measure(ElementType::C3D4, aff.x) == doctest::Approx(detA / 6.0));
  std::array<double, 9> J;
  CHECK(simplex_jacobian(ElementType::C3D4, aff.x, J) == doctest::Approx(detA));
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      CHECK(J[i * 3 + j] == doctest::Approx(A[i][j]));
  CHECK(measure_from_jacobian(ElementType::CPS3, 3.0) == 1.5);
  CHECK(measure_from_jacobian(ElementType::C3D4, 3.0) == 0.5);
}

TEST_CASE("element geometry: cohesive mid-surfaces, their measures and the bottom normal") {
  // COH2D4 opened by 0.4 and sheared by 0.2: the mid-line joins the midpoints of 1-4 and 2-3
  const Points q({{0, 0, 0}, {3, 4, 0}, {3.2 - 0.32, 4 + 0.24, 0}, {0.2 - 0.32, 0.24, 0}});
  const auto m2 = mid_surface(ElementType::COH2D4, q.x);
  check_vec(m2[0], {0.5 * (0.2 - 0.32), 0.12, 0});
  check_vec(m2[1], {0.5 * (6.2 - 0.32), 0.5 * 8.24, 0});
  CHECK(mid_surface_measure(ElementType::COH2D4, q.x) ==
        doctest::Approx(std::hypot(m2[1][0] - m2[0][0], m2[1][1] - m2[0][1])));
  const Points flat({{0, 0, 0}, {2, 0, 0}, {2, 0, 0}, {0, 0, 0}}); // zero thickness
  CHECK(mid_surface_measure(ElementType::COH2D4, flat.x) == 2.0);
  const Vec3 nb2 = bottom_normal(ElementType::COH2D4, q.x); // e_z x (x2 - x1)
  check_vec(nb2, {-4, 3, 0});
  // COH3D6: bottom on z = 0, top lifted by 0.5: the mid-surface at z = 0.25, area 1/2 * 2 * 3
  const Points w({{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 0.5}, {2, 0, 0.5}, {0, 3, 0.5}});
  const auto m3 = mid_surface(ElementType::COH3D6, w.x);
  check_vec(m3[2], {0, 3, 0.25});
  CHECK(mid_surface_measure(ElementType::COH3D6, w.x) == doctest::Approx(3.0));
  check_vec(bottom_normal(ElementType::COH3D6, w.x), {0, 0, 6}); // towards the top face
  // a tilted wedge: the area of the triangle of the midpoints
  const Points t({{0, 0, 0}, {1, 0, 1}, {0, 1, 1}, {0, 0, 0.2}, {1, 0, 1.2}, {0, 1, 1.2}});
  CHECK(mid_surface_measure(ElementType::COH3D6, t.x) == doctest::Approx(0.5 * std::sqrt(3.0)));
}

namespace {
/// |dm/dxi x dm/deta| of the bilinear surface through m, integrated over the parameter box
/// [x0, x1] x [y0, y1] with n x n Gauss-Legendre points (n = 20: a reference far more accurate
/// than the rules under test).
double bilinear_area(const std::array<Vec3, 4>& m, double x0, double x1, double y0, double y1) {
  constexpr int n = 20;
  // Gauss-Legendre nodes and weights on [-1, 1] by Newton on P_n
  double xs[n], ws[n];
  for (int i = 0; i < n; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      x -= p1 / dp;
    }
    xs[i] = x;
    ws[i] = 2.0 / ((1 - x * x) * dp * dp);
  }
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double xi = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * xs[i];
      const double eta = 0.5 * (y0 + y1) + 0.5 * (y1 - y0) * xs[j];
      Vec3 mx{}, me{};
      for (std::size_t a = 0; a < 4; ++a)
        for (std::size_t k = 0; k < 3; ++k) {
          mx[k] += 0.25 * kCorners[a][0] * (1 + kCorners[a][1] * eta) * m[a][k];
          me[k] += 0.25 * kCorners[a][1] * (1 + kCorners[a][0] * xi) * m[a][k];
        }
      const double c0 = mx[1] * me[2] - mx[2] * me[1], c1 = mx[2] * me[0] - mx[0] * me[2],
                   c2 = mx[0] * me[1] - mx[1] * me[0];
      sum += ws[i] * ws[j] * std::sqrt(c0 * c0 + c1 * c1 + c2 * c2) * 0.25 * (x1 - x0) * (y1 - y0);
    }
  return sum;
}
} // namespace

TEST_CASE("element geometry: COH3D8 mid-surface area, corner areas and normals") {
  // a planar, non-parallelogram quadrilateral (the shoelace area), opened by 0.3 along z and
  // tilted: the mid-surface is the bottom face lifted by 0.15
  const std::vector<std::array<double, 3>> base{{0, 0, 0}, {4, 0.5, 0}, {3.5, 3, 0}, {0.5, 2.5, 0}};
  const double shoelace =
      0.5 * ((0 * 0.5 - 4 * 0) + (4 * 3 - 3.5 * 0.5) + (3.5 * 2.5 - 0.5 * 3) + (0.5 * 0 - 0 * 2.5));
  std::vector<std::array<double, 3>> pts = base;
  for (const auto& p : base)
    pts.push_back({p[0], p[1], p[2] + 0.3});
  const Points h(pts);
  const auto m = mid_surface(ElementType::COH3D8, h.x);
  check_vec(m[2], {3.5, 3, 0.15});
  CHECK(mid_surface_measure(ElementType::COH3D8, h.x) == doctest::Approx(shoelace).epsilon(1e-14));
  // the quarters: exact on a planar quadrilateral, each against the reference integral
  const auto q = quad_corner_areas(m);
  for (std::size_t a = 0; a < 4; ++a) {
    const double x0 = std::min(0.0, kCorners[a][0]), x1 = std::max(0.0, kCorners[a][0]);
    const double y0 = std::min(0.0, kCorners[a][1]), y1 = std::max(0.0, kCorners[a][1]);
    CHECK(q[a] == doctest::Approx(bilinear_area(m, x0, x1, y0, y1)).epsilon(1e-13));
  }
  CHECK(q[0] + q[1] + q[2] + q[3] == doctest::Approx(shoelace).epsilon(1e-14));
  CHECK(q[0] != doctest::Approx(q[2])); // not a parallelogram: unequal shares
  // normals: the vector area along +z, every corner normal along it
  const QuadNormals qn = quad_normals(m);
  check_vec(qn.mean, {0, 0, shoelace});
  for (const auto& c : qn.corner) {
    CHECK(c[2] > 0.0);
    CHECK(std::abs(c[0]) + std::abs(c[1]) < 1e-14);
  }
  // the bottom normal: twice the vector area, towards the top face
  check_vec(bottom_normal(ElementType::COH3D8, h.x), {0, 0, 2 * shoelace});

  // warped mid-surfaces: within 1e-6 (warp 10 % of the size) and 1e-4 (25 %) of the area
  for (const double warp : {0.4, 1.0}) {
    CAPTURE(warp);
    std::vector<std::array<double, 3>> w{{0, 0, 0}, {4, 0, warp}, {3, 2, 0}, {0, 2.4, warp}};
    for (std::size_t a = 0; a < 4; ++a)
      w.push_back(w[a]); // zero thickness
    const Points wp(w);
    const auto mw = mid_surface(ElementType::COH3D8, wp.x);
    const double exact = bilinear_area(mw, -1, 1, -1, 1);
    const double tol = warp < 0.5 ? 1e-6 : 1e-4;
    CHECK(std::abs(mid_surface_measure(ElementType::COH3D8, wp.x) / exact - 1) < tol);
    const auto qw = quad_corner_areas(mw);
    CHECK(qw[0] + qw[1] + qw[2] + qw[3] ==
          doctest::Approx(mid_surface_measure(ElementType::COH3D8, wp.x)).epsilon(1e-15));
    // the corner normals of a moderate warp still point the mean normal's way
    const QuadNormals nw = quad_normals(mw);
    for (const auto& c : nw.corner)
      CHECK(c[0] * nw.mean[0] + c[1] * nw.mean[1] + c[2] * nw.mean[2] > 0.0);
  }
  // the top face listed the other way round (5 on 1, 6 on 4, 7 on 3, 8 on 2): the midpoints of
  // 2-6 and 4-8 coincide, the vector area vanishes although |dm/dxi x dm/deta| does not
  std::vector<std::array<double, 3>> crossed = base;
  for (const int a : {0, 3, 2, 1})
    crossed.push_back(base[static_cast<std::size_t>(a)]);
  const Points cr(crossed);
  const QuadNormals nc = quad_normals(mid_surface(ElementType::COH3D8, cr.x));
  check_vec(nc.mean, {0, 0, 0});
  CHECK(mid_surface_measure(ElementType::COH3D8, cr.x) > 0.1);
}
