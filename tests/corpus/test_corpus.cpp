// The public Abaqus decks of the corpus (env CLEAVE_CORPUS, default CLEAVE_DEFAULT_CORPUS);
// skipped where absent (support/skip.hpp).
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <set>

#include "../support/skip.hpp"
#include "cleave/deck/deck.hpp"

using namespace cleave;
namespace fs = std::filesystem;

namespace {

std::string corpus() {
  const char* env = std::getenv("CLEAVE_CORPUS");
  return env && *env ? env : CLEAVE_DEFAULT_CORPUS;
}

struct Result {
  Diagnostics diag{nullptr, 100000};
  model::Model m;
  std::set<std::string> error_keywords() const {
    std::set<std::string> r;
    for (const auto& d : diag.all())
      if (d.severity == Severity::Error) r.insert(d.keyword.substr(0, d.keyword.find(',')));
    return r;
  }
  std::size_t count(const std::string& needle) const {
    std::size_t n = 0;
    for (const auto& d : diag.all())
      if (d.severity == Severity::Error && d.message.find(needle) != std::string::npos) ++n;
    return n;
  }
};

std::unique_ptr<Result> check(const std::string& rel) {
  auto r = std::make_unique<Result>();
  r->m = deck::read_deck(corpus() + "/" + rel, r->diag);
  r->diag.set_files(&r->m.files);
  return r;
}

#define NEED_CORPUS()                                                                              \
  if (!fs::exists(corpus() + "/README.md")) CLEAVE_SKIP("corpus not found at " + corpus())

} // namespace

TEST_CASE("corpus: every deck is read without a crash") {
  NEED_CORPUS();
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(corpus()))
    if (e.path().extension() == ".inp") {
      Diagnostics d(nullptr, 100);
      CHECK_NOTHROW(deck::read_deck(e.path().string(), d));
      ++n;
    }
  CHECK(n >= 15);
}

TEST_CASE("corpus: 04 and 19 check cleanly") {
  NEED_CORPUS();
  auto a = check("04_diffcohesive_dcb_cpe3_coh2d4_static.inp");
  CHECK(a->diag.n_errors() == 0);
  CHECK(a->m.nodes.size() == 310);
  CHECK(a->m.n_elements() == 500);
  REQUIRE(a->m.steps.size() == 1);
  CHECK(a->m.steps[0].boundaries.size() == 3);
  const auto* coh = a->m.find_material("COH_MAT");
  REQUIRE(coh);
  CHECK(coh->evolution->mixed_mode == model::DamageEvolution::MixedMode::BK);
  auto b = check("19_synodriver_fdem_c3d4_coh3d6_mesh.inp");
  CHECK(b->diag.n_errors() == 0);
  CHECK(b->m.nodes.size() == 1728);
  CHECK(b->m.n_elements() == 432 + 710);
}

TEST_CASE("corpus: 18 reports exactly its degenerate cohesive elements") {
  NEED_CORPUS();
  auto r = check("18_synodriver_fdem_cps3_coh2d4_mesh.inp");
  CHECK(r->count("the top face is listed in the wrong order") == 20); // then one summary line
  CHECK(r->count("1248 of the 1248 COH2D4 elements of this card are degenerate") == 1);
  CHECK(r->diag.n_errors() == 21);
}

TEST_CASE("corpus: the others stop only on named unsupported features") {
  NEED_CORPUS();
  struct Case {
    const char* deck;
    std::set<std::string> keywords;
  };
  const std::vector<Case> cases = {
      {"02_wjin33_rock_cpe4_coh2d4_maxps_static.inp",
       {"*ELEMENT", "*DAMAGE INITIATION", "*MATERIAL"}},
      {"06_mcmb_3elem_cpe4_coh2d4_maxs_static.inp",
       {"*ELEMENT", "*DEPVAR", "*USER MATERIAL", "*MATERIAL"}},
      // C3D8 + COH3D8 (zero thickness, Abaqus's order): only its bulk's user material stops it
      {"07_mcmb_cuboid_c3d8_coh3d8_static.inp", {"*DEPVAR", "*USER MATERIAL", "*MATERIAL"}},
      {"12_harsh_single_coh3d8_umat_2step.inp",
       {"*ELEMENT", "*DEPVAR", "*USER MATERIAL", "*EQUATION", "*MATERIAL"}},
      {"15_compdam_dcb3d_sc8r_coh3d8_explicit/test_DCB_3D_compdam.inp",
       {"*ELEMENT", "*NGEN", "*NFILL", "*NCOPY", "*ELGEN", "*SHELL SECTION", "*DEPVAR",
        "*USER MATERIAL", "*EQUATION", "*INITIAL CONDITIONS", "*ORIENTATION", "*NSET", "*ELSET",
        "*COHESIVE SECTION", "*BOUNDARY", "*MATERIAL"}},
  };
  for (const auto& c : cases) {
    CAPTURE(c.deck);
    auto r = check(c.deck);
    CHECK(r->diag.has_errors());
    for (const auto& k : r->error_keywords()) {
      CAPTURE(k);
      CHECK(c.keywords.count(k) == 1);
    }
  }
  auto r07 = check("07_mcmb_cuboid_c3d8_coh3d8_static.inp");
  REQUIRE(r07->m.blocks.size() == 2);
  CHECK(r07->m.blocks[1].type == model::ElementType::COH3D8);
  CHECK(r07->count("COH3D8") == 0); // no message about its cohesive element
  // 01 (CPS4R + COH2D4) reads cleanly since CPS4R runs (test_corpus_runs.cpp runs it)
  auto r = check("01_chenyizhou_cps4r_coh2d4_static.inp");
  CHECK(r->diag.n_errors() == 0);
  CHECK(r->m.find_material("COHESIVE") != nullptr);
  CHECK(r->m.find_node_set("STEEL-1.SET-5") != nullptr);
}

TEST_CASE("corpus: 21 gives clear errors") {
  NEED_CORPUS();
  auto r = check("21_wjin33_c3d8r_coh3d8_static_MALFORMED.inp");
  bool glued = false;
  for (const auto& d : r->diag.all())
    glued = glued ||
            (d.loc.line == 250 && d.message.find("glued to the keyword line") != std::string::npos);
  CHECK(glued);
  // its 18 COH3D8 are read, have no section, and list their top face reversed (zero thickness:
  // node 6 on node 4, 8 on 2)
  CHECK(r->count("element type COH3D8 is not supported yet") == 0);
  CHECK(r->count("has no section") == 18);
  CHECK(r->count("degenerate: zero-area mid-surface; the top face is listed in the wrong order "
                 "(node 6 lies on node 4; Abaqus expects node 8 over node 4)") == 18);
  CHECK(r->count("*MATERIAL inside *ASSEMBLY (missing *END ASSEMBLY?)") == 1);
  CHECK(r->count("undefined element set ELEMENT6") == 1);
}
