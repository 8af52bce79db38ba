/// @file sparse.hpp
/// Sparse direct solution for the implicit procedures: a square matrix in compressed columns
/// (CSC) whose pattern is built once per step from the elements' equation numbers, and a
/// direct solver that factorises it with CHOLMOD (symmetric positive definite) or UMFPACK
/// (general). Large matrices are assembled through a GroupPattern and an ElementScatter (one
/// entry per pair of nodes, not per pair of dofs). The symbolic analysis is done once per
/// pattern; each call of factorize() only refills the numeric factor. SuiteSparse stays
/// inside sparse.cpp.
#pragma once
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cleave::solvers {

enum class LinearSolver : std::uint8_t { Auto, Cholmod, Umfpack };
std::string_view name(LinearSolver s); ///< "AUTO", "CHOLMOD", "UMFPACK"

/// Fill-reducing ordering of the CHOLMOD factorisation, computed on the graph of equation
/// groups (DirectSolver::set_groups; one vertex per node, 2-3 times smaller than the equation
/// graph) and expanded to the equations. Auto: AMD, and METIS as well when AMD's fill is high
/// (nnz(L) >= 5 nnz(tril A) and flops >= 500 nnz(L), CHOLMOD's own rule), keeping the one with
/// fewer flops. Cholmod: CHOLMOD's default strategy on the equation graph.
enum class Ordering : std::uint8_t { Auto, Amd, Metis, Nesdis, Cholmod };
std::string_view name(Ordering o); ///< "AUTO", "AMD", "METIS", "NESDIS", "CHOLMOD"

/// n x n matrix, CSC with sorted row indices per column. The pattern is structurally
/// symmetric (element matrices are square), so every slot has a transpose slot.
struct SparseMatrix {
  std::int32_t n = 0;
  std::vector<std::int32_t> col_ptr;   ///< n + 1 entries
  std::vector<std::int32_t> row;       ///< row index of each slot
  std::vector<double> val;             ///< value of each slot
  std::vector<std::int32_t> transpose; ///< slot of (j, i) for the slot of (i, j)
  std::vector<std::int32_t> diag;      ///< slot of (i, i)

  std::int64_t nnz() const { return static_cast<std::int64_t>(row.size()); }
  /// Slot of (r, c), -1 if it is not in the pattern (binary search in column c).
  std::int32_t slot(std::int32_t r, std::int32_t c) const;
  /// max |a_ij - a_ji| / max |a_ij| (0 for a zero matrix).
  double asymmetry() const;
  void zero() { std::fill(val.begin(), val.end(), 0.0); }
};

/// Collects the (row, column) couples of element matrices, then builds the pattern.
class PatternBuilder {
public:
  explicit PatternBuilder(std::int32_t n) : _n(n) {}
  /// One element: its `eq` equation numbers (-1 = eliminated dof); all couples are added.
  void add_element(std::span<const std::int32_t> eq);
  /// The pattern (with the full diagonal) and values set to zero.
  SparseMatrix build();

private:
  std::int32_t _n;
  std::vector<std::int64_t> _keys; ///< col * n + row
};

/// Pattern of a matrix whose equations come in groups that couple as wholes (the free dofs
/// of one node, numbered consecutively): group g owns equations first[g] .. first[g+1]-1
/// (none when equal). Built on the group graph, so its cost scales with node pairs, not dof
/// pairs; in every column of group b the rows of a coupled group a are consecutive.
class GroupPattern {
public:
  /// `first`: n_groups + 1 non-decreasing equation numbers, first[0] = 0.
  explicit GroupPattern(std::vector<std::int32_t> first);
  /// One element: the groups of its nodes; empty groups and -1 are skipped.
  void add_element(std::span<const std::int32_t> groups);
  /// Ends the adding: sorts the group graph. Every non-empty group couples with itself, so
  /// a node in no element keeps its diagonal block.
  void finish();
  /// The matrix pattern (full diagonal, transposes), values zero. After finish().
  SparseMatrix matrix() const;
  /// Position of group a's first row within every column of group b, relative to the
  /// column's start; -1 if a and b do not couple. After finish().
  std::int32_t offset(std::int32_t a, std::int32_t b) const;
  std::int32_t n_groups() const { return static_cast<std::int32_t>(_first.size()) - 1; }
  std::span<const std::int32_t> first() const { return _first; }
  std::int64_t graph_nnz() const { return static_cast<std::int64_t>(_adj.size()); }

private:
  std::vector<std::int32_t> _first;
  std::vector<std::int64_t> _keys;            ///< col group * n_groups + row group, until finish()
  std::vector<std::int32_t> _ptr, _adj, _pos; ///< group graph (CSC, sorted) and row offsets
};

/// Where the dense element matrices of one block go in a matrix built by a GroupPattern,
/// computed once per pattern: per element the equation of each of its nd dofs (-1 =
/// eliminated) and per pair of its nodes (a, b) one offset, so that the entry (r, c) of
/// element e lands in slot col_ptr[eq_c] + off[e, node(r), node(c)] + eq_r. No search per
/// entry; 4 (nd + npe^2) bytes per element.
class ElementScatter {
public:
  ElementScatter() = default;
  /// `eq`: n_elements x (npe * dim) equations; `groups`: n_elements x npe node groups.
  ElementScatter(const GroupPattern& p, std::span<const std::int32_t> eq,
                 std::span<const std::int32_t> groups, int npe, int dim);
  /// K.val += the element matrices of elements [e0, e0 + count), row-major nd x nd each,
  /// in `ke` (count * nd * nd values).
  void add(std::span<const double> ke, std::int32_t e0, std::int32_t count, SparseMatrix& k) const;
  std::int32_t size() const { return _ne; }
  int dofs_per_element() const { return _nd; }
  std::size_t bytes() const { return 4 * (_eq.size() + _off.size()); }

private:
  std::int32_t _ne = 0;
  int _npe = 0, _dim = 0, _nd = 0;
  std::vector<std::int32_t> _eq, _off;
};

/// Factorises and solves K x = b. Not copyable; owns the SuiteSparse objects.
class DirectSolver {
public:
  explicit DirectSolver(LinearSolver choice = LinearSolver::Auto,
                        Ordering ordering = Ordering::Auto);
  ~DirectSolver();
  DirectSolver(const DirectSolver&) = delete;
  DirectSolver& operator=(const DirectSolver&) = delete;

  /// Equation groups for the ordering (GroupPattern::first); without them every equation is
  /// its own group. Before the first factorize().
  void set_groups(std::span<const std::int32_t> first);
  /// Numeric factorisation of `a` (same pattern as at the first call). Auto: CHOLMOD when
  /// `symmetric`, UMFPACK when not or when CHOLMOD finds the matrix not positive definite.
  /// Returns false if the matrix is singular (or not positive definite with CHOLMOD forced);
  /// `error()` says why.
  bool factorize(const SparseMatrix& a, bool symmetric);
  /// x = K^-1 b with the last factor. Returns false on a numerical failure.
  bool solve(std::span<const double> b, std::span<double> x);
  /// Solver of the last successful factorisation.
  LinearSolver used() const { return _used; }
  const std::string& error() const { return _error; }
  /// Why the last factorisation chose its solver ("symmetric", "not symmetric",
  /// "not positive definite"), for the message file.
  const std::string& reason() const { return _reason; }
  /// The CHOLMOD analysis, for the message file: ordering, nnz(L), flops; empty before it.
  const std::string& analysis() const { return _analysis; }
  double factor_nnz() const { return _lnz; } ///< nnz(L) of the CHOLMOD analysis (0 before)

private:
  struct Impl;
  std::unique_ptr<Impl> _impl;
  LinearSolver _choice, _used = LinearSolver::Auto;
  Ordering _ordering;
  std::string _error, _reason, _analysis;
  double _lnz = 0.0;
};

} // namespace cleave::solvers
