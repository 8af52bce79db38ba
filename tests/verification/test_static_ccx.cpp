/// Cross-check with CalculiX: the same C3D4 cantilever (node and element arrays written into a
/// ccx deck and built as a cleave model) solved by `ccx` and by the *STATIC driver. Linear
/// tetrahedra are the same element in both codes, so the displacements agree to round-off
/// and ccx's printing (7 digits). Skipped (support/skip.hpp) when ccx is not on PATH.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../support/ccx.hpp"
#include "../support/decks.hpp"
#include "../support/models.hpp"
#include "../support/recording_sink.hpp"
#include "../support/skip.hpp"
#include "cleave/builder/discretization.hpp"
#include "cleave/solvers/static.hpp"

using namespace cleave;

using test::have_ccx;

TEST_CASE("static C3D4 cantilever agrees with CalculiX (ccx) to 1e-6") {
  if (!have_ccx()) CLEAVE_SKIP("ccx is not on PATH: no CalculiX cross-check");
  const int nx = 12, ny = 3, nz = 2;
  const double E = 2.1e5, nu = 0.3, P = 50.0;
  model::Model m;
  const auto box = test::add_tet_box(m, nx, ny, nz, 6.0, 1.5, 1.0, "BEAM");
  std::vector<NodeIndex> root, tip;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j) {
      root.push_back(box.id(0, j, k));
      tip.push_back(box.id(nx, j, k));
    }
  const double p_node = P / static_cast<double>(tip.size());

  // ---- the ccx deck, from the same arrays
  char tmpl[] = "/tmp/cleave_ccx_XXXXXX";
  REQUIRE(mkdtemp(tmpl) != nullptr);
  const std::filesystem::path dir(tmpl);
  {
    std::ofstream d(dir / "beam.inp");
    d.precision(17);
    d << "*HEADING\ncleave cross-check: C3D4 cantilever\n*NODE, NSET=NALL\n";
    for (NodeIndex i = 0; i < m.nodes.size(); ++i)
      d << test::node_label(i) << ", " << m.nodes.coords[3 * static_cast<std::size_t>(i)] << ", "
        << m.nodes.coords[3 * static_cast<std::size_t>(i) + 1] << ", "
        << m.nodes.coords[3 * static_cast<std::size_t>(i) + 2] << "\n";
    d << "*ELEMENT, TYPE=C3D4, ELSET=BEAM\n";
    const auto& blk = m.blocks[0];
    for (std::int32_t e = 0; e < blk.size(); ++e) {
      d << value(blk.labels[static_cast<std::size_t>(e)]);
      for (int a = 0; a < 4; ++a)
        d << ", " << test::node_label(blk.connectivity[static_cast<std::size_t>(4 * e + a)]);
      d << "\n";
    }
    d << "*NSET, NSET=ROOT\n";
    for (const auto n : root)
      d << test::node_label(n) << ",\n";
    d << "*MATERIAL, NAME=MAT\n*ELASTIC\n" << E << ", " << nu << "\n";
    d << "*SOLID SECTION, ELSET=BEAM, MATERIAL=MAT\n";
    d << "*STEP\n*STATIC\n*BOUNDARY\nROOT, 1, 3\n*CLOAD\n";
    for (const auto n : tip)
      d << test::node_label(n) << ", 2, " << p_node << "\n"
        << test::node_label(n) << ", 3, " << -0.5 * p_node << "\n";
    d << "*NODE PRINT, NSET=NALL\nU\n*END STEP\n";
  }
  const std::string cmd =
      cat("cd '", dir.string(), "' && OMP_NUM_THREADS=1 ccx -i beam > ccx.log 2>&1");
  const int rc = std::system(cmd.c_str());
  REQUIRE_MESSAGE(rc == 0, "ccx failed; see ", (dir / "ccx.log").string());
  const auto ccx = test::read_ccx_displacements(dir / "beam.dat");
  REQUIRE(ccx.size() == static_cast<std::size_t>(m.nodes.size()));

  // ---- cleave on the same model
  test::add_elastic(m, "MAT", E, nu);
  test::add_section(m, model::Section::Kind::Solid, "BEAM", "MAT");
  auto step = test::static_step("BEND");
  step.boundaries.push_back(test::boundary(root, 1, 3));
  step.loads.push_back(test::cload(tip, 2, p_node));
  step.loads.push_back(test::cload(tip, 3, -0.5 * p_node));
  m.steps.push_back(step);
  test::finish(m);
  Diagnostics diag;
  const auto [disc, s, sink, rep, ok] = test::run_static(m, diag);
  REQUIRE(ok);
  CHECK(rep.increments == 1);

  double umax = 0.0, err = 0.0;
  for (NodeIndex i = 0; i < m.nodes.size(); ++i) {
    const auto it = ccx.find(static_cast<long>(test::node_label(i)));
    REQUIRE(it != ccx.end());
    for (int c = 0; c < 3; ++c) {
      const double uc = it->second[static_cast<std::size_t>(c)],
                   ul = s.u[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(c)];
      umax = std::max(umax, std::abs(uc));
      err = std::max(err, std::abs(uc - ul));
    }
  }
  MESSAGE("CalculiX vs cleave: largest |u| ", umax, ", largest difference ", err, " (", err / umax,
          " relative)");
  CHECK(umax > 1e-3);
  CHECK(err <= 1e-6 * umax);
  std::filesystem::remove_all(dir);
}

TEST_CASE("static brick and wedge cantilevers against CalculiX: C3D8I and C3D6 to 1e-6, C3D8 "
          "and C3D8R measured") {
  // One deck for both codes (tests/support/decks.hpp writes Abaqus input). ccx's C3D8I adds
  // Wilson's bubble modes, which on a regular mesh of rectangular bricks are cleave's Taylor-
  // corrected modes (j0 / j = 1, J0 = J): the same element. ccx's C3D8 is plain 2x2x2 Gauss
  // (cleave averages the dilatation, as Abaqus), and its C3D8R hourglass stiffness is 0.0005 E V
  // sum |b|^2 (cleave: 0.005 G V sum |b|^2): the differences are reported, not asserted equal.
  // C3D6: both codes integrate the wedge at two points (the triangle's centroid, zeta = +-1/sqrt
  // 3) without averaging, as Abaqus/Standard: the same element.
  if (!have_ccx()) CLEAVE_SKIP("ccx is not on PATH: no CalculiX cross-check");
  for (const std::string type : {"C3D8I", "C3D6", "C3D8", "C3D8R"}) {
    CAPTURE(type);
    test::BoxMesh b;
    b.type = type;
    b.nx = 12, b.ny = 2, b.nz = 2, b.L = 6.0, b.W = 1.5, b.H = 1.0;
    std::string tip = "*NSET, NSET=TIP\n";
    for (int j = 0; j <= b.ny; ++j)
      for (int k = 0; k <= b.nz; ++k)
        tip += cat(b.node(b.nx, j, k), ",\n");
    const double P = 5.0 / 9.0; // per tip node
    const std::string deck =
        b.text() + tip +
        cat("*NSET, NSET=NALL, GENERATE\n1, ", (b.nx + 1) * (b.ny + 1) * (b.nz + 1), ", 1\n") +
        "*MATERIAL, NAME=MAT\n*ELASTIC\n210000., 0.3\n"
        "*SOLID SECTION, ELSET=ALL, MATERIAL=MAT\n\n*STEP\n*STATIC\n*BOUNDARY\nX0, 1, 3\n"
        "*CLOAD\nTIP, 2, " +
        fmt_full(P) + "\nTIP, 3, " + fmt_full(-0.5 * P) +
        "\n*NODE PRINT, NSET=NALL\nU\n*END STEP\n";
    char tmpl[] = "/tmp/cleave_ccx_XXXXXX";
    REQUIRE(mkdtemp(tmpl) != nullptr);
    const std::filesystem::path dir(tmpl);
    std::ofstream(dir / "beam.inp") << deck;
    const std::string cmd =
        cat("cd '", dir.string(), "' && OMP_NUM_THREADS=1 ccx -i beam > ccx.log 2>&1");
    REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, "ccx failed; see ", (dir / "ccx.log").string());
    const auto ccx = test::read_ccx_displacements(dir / "beam.dat");

    model::Model m = test::read_ok(deck);
    Diagnostics diag;
    auto disc = builder::discretize(m, false, diag);
    REQUIRE_FALSE(diag.has_errors());
    test::RecordingSink sink;
    test::run_steps(m, disc, sink, diag);
    REQUIRE_FALSE(diag.has_errors());
    const auto& u = sink.final_state.u;
    REQUIRE(ccx.size() == static_cast<std::size_t>(m.nodes.size()));
    double umax = 0.0, err = 0.0, tip_c = 0.0, tip_l = 0.0;
    for (NodeIndex i = 0; i < m.nodes.size(); ++i) {
      const long label = value(m.nodes.labels[static_cast<std::size_t>(i)]);
      const auto it = ccx.find(label);
      REQUIRE(it != ccx.end());
      for (int c = 0; c < 3; ++c) {
        const double uc = it->second[static_cast<std::size_t>(c)],
                     ul = u[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(c)];
        umax = std::max(umax, std::abs(uc));
        err = std::max(err, std::abs(uc - ul));
      }
      if (label == b.node(b.nx, 0, 0)) {
        tip_c = it->second[1];
        tip_l = u[3 * static_cast<std::size_t>(i) + 1];
      }
    }
    MESSAGE(type << ": largest |u| " << umax << ", largest difference " << err << " (" << err / umax
                 << " relative); tip u2 ccx " << tip_c << ", cleave " << tip_l);
    CHECK(umax > 1e-3);
    if (type == "C3D8I" || type == "C3D6")
      CHECK(err <= 1e-6 * umax);
    else
      CHECK(err > 1e-4 * umax); // a different formulation shows (and is reported above)
    std::filesystem::remove_all(dir);
  }
}
