/// @file fields.hpp
/// Output variables at a snapshot, read from the registered sources (output/sources.hpp):
/// nodal vectors, and element values per grid (all solid blocks of one type form a grid, all
/// cohesive blocks of one type another).
#pragma once
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cleave/model/model.hpp"
#include "cleave/output/sources.hpp"

namespace cleave::output {

struct Grid {
  std::string name; ///< "solid", "cohesive", or "solid_CPS3", ...
  model::ElementType type;
  bool cohesive = false;
  std::vector<std::pair<std::int32_t, std::int32_t>> rows; ///< (source, position) per row
  std::vector<std::int64_t> connectivity;                  ///< rows x npe, dense node indices
  std::vector<std::int64_t> labels;                        ///< element labels per row
};

/// The grids of the registered element sources, and where each model element sits in them.
/// The rows of one source are contiguous in its grid.
struct Layout {
  std::vector<Grid> grids;
  std::vector<std::pair<std::int32_t, std::int32_t>>
      grid_row; ///< per model element: (grid, row), (-1,-1) if none
  static Layout make(const model::Model& m, const Sources& sources);
};

/// One evaluated variable: values row-major (n x components), with component names.
struct Field {
  std::vector<double> values;
  std::vector<std::string> components; ///< empty = scalar
  int n_components() const { return components.empty() ? 1 : static_cast<int>(components.size()); }
};

/// Evaluates variables at a snapshot, caching per snapshot.
class Sampler {
public:
  Sampler(const Layout& layout, const Sources& sources) : _layout(layout), _src(sources) {}
  void reset(const Snapshot& s);
  /// A registered nodal variable (3 components per node, z = 0 in 2-D); nullptr if unknown.
  const Field* nodal(const std::string& var);
  /// Element variable of a grid (S, MISES, E, LE, EVOL, STATUS, SDEG, MAXSCRT, ..., and the
  /// whole-element energies ELSE, ELDMD, ELCD); nullptr if the grid's sources do not give it.
  const Field* element(std::size_t grid, const std::string& var);

  bool is_nodal(const std::string& var) const { return _src.find_nodal(var) != nullptr; }

private:
  void evaluate(std::size_t grid);
  const Layout& _layout;
  const Sources& _src;
  const Snapshot* _s = nullptr;
  std::map<std::string, Field> _nodal;
  std::map<std::pair<std::size_t, std::string>, Field> _elem;
  std::set<std::size_t> _done; ///< grids evaluated at this snapshot
  /// on-demand variables some request has asked for (kept from snapshot to snapshot)
  std::set<std::string> _wanted;
};

} // namespace cleave::output
