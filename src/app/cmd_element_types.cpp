// `cleave element-types [--json]`: the element types cleave runs and their local numbering, from
// the one table of model/element_geometry.hpp (node numbers 1-based, as in a deck). The Python
// tools test their own list against it (tests/python/test_element_table.py).
#include <cstdio>
#include <string>

#include "cleave/deck/summary.hpp"
#include "cleave/model/element_geometry.hpp"
#include "commands.hpp"

namespace cleave::app {

namespace {

std::string json_nodes(const model::LocalNodes& l) {
  std::string s = "[";
  for (int i = 0; i < l.size; ++i)
    s += cat(i ? "," : "", l[i] + 1);
  return s + "]";
}

std::string json_lists(std::span<const model::LocalNodes> ls) {
  std::string s = "[";
  for (std::size_t i = 0; i < ls.size(); ++i) {
    if (i) s += ",";
    s += json_nodes(ls[i]);
  }
  return s + "]";
}

std::string text_nodes(const model::LocalNodes& l) {
  std::string s;
  for (int i = 0; i < l.size; ++i)
    s += cat(i ? "-" : "", l[i] + 1);
  return s;
}

const char* integration_name(model::Integration i) {
  switch (i) {
  case model::Integration::ConstantStrain: return "constant strain";
  case model::Integration::Full: return "full, averaged dilatation";
  case model::Integration::Reduced: return "reduced, hourglass stiffness";
  case model::Integration::Incompatible: return "full, incompatible modes";
  case model::Integration::Gauss: return "full Gauss, no averaging";
  case model::Integration::None: break;
  }
  return "";
}

const char* stress_state_name(model::StressState s) {
  switch (s) {
  case model::StressState::PlaneStress: return "plane stress";
  case model::StressState::PlaneStrain: return "plane strain";
  case model::StressState::ThreeD: return "3-D";
  case model::StressState::None: break;
  }
  return "";
}

std::string json_table() {
  std::string o = "{\"element_types\":[";
  for (std::size_t i = 0; i < model::element_table.size(); ++i) {
    const auto& g = model::element_table[i];
    const bool coh = g.kind == model::ElementKind::Cohesive;
    o += cat(i ? "," : "", "{\"name\":", deck::json_string(g.name), ",\"nodes\":", g.n_nodes,
             ",\"dimension\":", g.dimension, ",\"kind\":\"", coh ? "cohesive" : "solid",
             "\",\"faces\":", json_lists(g.face_list()), ",\"edges\":", json_lists(g.edge_list()),
             ",\"bottom\":", json_nodes(g.bottom), ",\"top\":", json_nodes(g.top),
             ",\"topology\":", deck::json_string(g.xdmf),
             ",\"integration\":", deck::json_string(integration_name(g.integration)),
             ",\"stress_state\":", deck::json_string(stress_state_name(g.stress_state)), "}");
  }
  return o + "]}\n";
}

std::string text_table() {
  std::string o;
  for (const auto& g : model::element_table) {
    const bool coh = g.kind == model::ElementKind::Cohesive;
    o += cat(g.name, std::string(8 - g.name.size(), ' '), coh ? "cohesive" : "solid   ", "  ",
             g.dimension, "-D  ", g.n_nodes, " nodes  ");
    if (coh)
      o += cat("bottom ", text_nodes(g.bottom), ", top ", text_nodes(g.top));
    else {
      for (std::size_t f = 0; f < g.face_list().size(); ++f)
        o += cat(f ? ", " : "faces ", "S", f + 1, " ", text_nodes(g.faces[f]));
      o += cat("; ", integration_name(g.integration), ", ", stress_state_name(g.stress_state));
    }
    o += "\n";
  }
  return o;
}

} // namespace

int cmd_element_types(const std::vector<std::string>& args) {
  bool json = false;
  for (const auto& a : args) {
    if (a != "--json") {
      std::fprintf(stderr,
                   "cleave element-types: unknown argument %s\n"
                   "usage: cleave element-types [--json]\n",
                   a.c_str());
      return 2;
    }
    json = true;
  }
  const std::string out = json ? json_table() : text_table();
  std::fwrite(out.data(), 1, out.size(), stdout);
  return 0;
}

} // namespace cleave::app
