#include "cleave/model/insert_cohesive.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <span>

namespace cleave::model {

namespace {

constexpr const char* kWhat = "insert_cohesive";

/// One face of one solid: the sorted node indices packed as the key, and id = solid*nf + face.
/// Edges and triangles (2 or 3 nodes) fit 16 bytes; meshes with quadrilateral faces (bricks,
/// wedges) take QuadHalfFace, where a triangle's fourth key is kNoNode (never a quadrilateral's).
struct HalfFace {
  std::uint64_t k1; ///< (smallest << 32) | second (2-D: smallest, largest)
  std::uint32_t k2; ///< largest (triangle), 0 for an edge
  std::int32_t id;
  void set(const std::array<std::uint32_t, 4>& k, int n) {
    k1 = (std::uint64_t{k[0]} << 32) | k[1];
    k2 = n == 3 ? k[2] : 0;
  }
  bool same_nodes(const HalfFace& o) const { return k1 == o.k1 && k2 == o.k2; }
  bool operator<(const HalfFace& o) const {
    return k1 != o.k1 ? k1 < o.k1 : (k2 != o.k2 ? k2 < o.k2 : id < o.id);
  }
};
static_assert(sizeof(HalfFace) == 16);
constexpr std::uint32_t kNoNode = 0xffffffffu;
struct QuadHalfFace {
  std::uint64_t k1; ///< (smallest << 32) | second
  std::uint64_t k2; ///< (third << 32) | largest, or kNoNode for a triangle
  std::int32_t id;
  void set(const std::array<std::uint32_t, 4>& k, int n) {
    k1 = (std::uint64_t{k[0]} << 32) | k[1];
    k2 = (std::uint64_t{k[2]} << 32) | (n == 4 ? k[3] : kNoNode);
  }
  bool same_nodes(const QuadHalfFace& o) const { return k1 == o.k1 && k2 == o.k2; }
  bool operator<(const QuadHalfFace& o) const {
    return k1 != o.k1 ? k1 < o.k1 : (k2 != o.k2 ? k2 < o.k2 : id < o.id);
  }
};
static_assert(sizeof(QuadHalfFace) == 24);

/// Two half-faces on the same nodes.
struct Pair {
  std::int32_t lo, hi; ///< half-face ids, lo < hi
};

/// Union-find over solid corners, path halving; unions keep the smaller id as root.
struct Dsu {
  std::vector<std::int32_t> parent;
  explicit Dsu(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::int32_t find(std::int32_t x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      auto& p = parent[static_cast<std::size_t>(x)];
      p = parent[static_cast<std::size_t>(p)];
      x = p;
    }
    return x;
  }
  void unite(std::int32_t a, std::int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[static_cast<std::size_t>(a)] = b;
  }
};

const double* xyz(const Model& m, NodeIndex n) {
  return &m.nodes.coords[3 * static_cast<std::size_t>(n)];
}

/// facet_normal of the `count` nodes `nodes` (2 in 2-D, 3 in 3-D); a quadrilateral (4 nodes):
/// (x3 - x1) x (x4 - x2), twice its vector area, as for a triangle.
Vec3 facet_normal_of(const Model& m, int dim, const NodeIndex* nodes, int count) {
  if (count == 4) {
    const double *a = xyz(m, nodes[0]), *b = xyz(m, nodes[1]), *c = xyz(m, nodes[2]),
                 *d = xyz(m, nodes[3]);
    const double u[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double v[3] = {d[0] - b[0], d[1] - b[1], d[2] - b[2]};
    return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  }
  const std::array<const double*, 3> p{xyz(m, nodes[0]), xyz(m, nodes[1]),
                                       dim == 3 ? xyz(m, nodes[2]) : nullptr};
  return facet_normal(dim, p);
}

/// Sorts the first n (2, 3 or 4) entries of k: compare-exchange networks.
inline void sort_face_nodes(std::array<std::uint32_t, 4>& k, int n) {
  auto cx = [&k](std::size_t i, std::size_t j) {
    if (k[j] < k[i]) std::swap(k[i], k[j]);
  };
  if (n == 2) {
    cx(0, 1);
  } else if (n == 3) {
    cx(0, 1);
    cx(1, 2);
    cx(0, 1);
  } else {
    cx(0, 1);
    cx(2, 3);
    cx(0, 2);
    cx(1, 3);
    cx(1, 2);
  }
}

double dist2(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

/// Expands a node list: each node is followed by its copies (CSR `first`/`list` over the
/// original nodes).
void expand(std::vector<NodeIndex>& nodes, const std::vector<std::int32_t>& first,
            const std::vector<NodeIndex>& list, bool sort_result) {
  const auto n_old = static_cast<NodeIndex>(first.size() - 1);
  std::vector<NodeIndex> out;
  out.reserve(nodes.size());
  for (NodeIndex n : nodes) {
    out.push_back(n);
    if (n < 0 || n >= n_old) continue;
    for (auto k = first[static_cast<std::size_t>(n)]; k < first[static_cast<std::size_t>(n) + 1];
         ++k)
      out.push_back(list[static_cast<std::size_t>(k)]);
  }
  if (sort_result) std::sort(out.begin(), out.end());
  nodes = std::move(out);
}

/// One insertion, step by step (run() calls them in order). Nothing of the model changes
/// before add_nodes(); every step before it may stop the insertion with errors in `diag`.
class Insertion {
public:
  Insertion(Model& m, const InsertOptions& opt, Diagnostics& diag)
      : _m(m), _opt(opt), _diag(diag), _errors_before(diag.n_errors()) {}
  InsertReport run();

private:
  bool failed() const { return _diag.n_errors() > _errors_before; }
  void check_solids();
  void check_sets();
  void gather_solids();
  void mark_scope();
  bool inserted(std::size_t s1, std::size_t s2) const;
  void match_faces();
  /// match_faces with the face record H (HalfFace for edges and triangles, QuadHalfFace).
  template <class H> void match_faces_as();
  /// The error for a face of more than two solids (`same`: its half-faces).
  void report_shared_face(std::int32_t first_half, std::string who, std::size_t count);
  /// Corner (s*npe + a) of the solid of half-face `half` that holds old node `n`.
  std::int32_t corner_of(std::int32_t half, NodeIndex n) const;
  void split_nodes();
  void add_nodes();
  void add_cohesive_block();
  void follow_copies();

  const ElementGeometry& solid_geometry(std::int64_t s) const {
    return geometry(_types[_type_of[static_cast<std::size_t>(s)]]);
  }
  /// Corner (index into _conn) of local node i of face f of solid s.
  std::int32_t face_corner(std::int64_t s, int f, int i) const {
    return _first[static_cast<std::size_t>(s)] +
           solid_geometry(s).faces[static_cast<std::size_t>(f)][i];
  }
  /// Nodes of face f of solid s.
  int face_size(std::int64_t s, int f) const {
    return solid_geometry(s).faces[static_cast<std::size_t>(f)].size;
  }

  Model& _m;
  const InsertOptions& _opt;
  Diagnostics& _diag;
  const std::size_t _errors_before;
  const SourceLoc _nowhere{};
  InsertReport _rep;

  int _dim = 0;                    ///< of the solids
  std::vector<ElementType> _types; ///< the solid types of the model, in order of appearance
  int _nf = 0;                     ///< the most faces of any of them (face ids: s*_nf + f)
  bool _quad_faces = false;        ///< some faces are quadrilaterals

  bool _between = false;
  const ElementSet *_es_in = nullptr, *_es_a = nullptr, *_es_b = nullptr;

  std::vector<NodeIndex> _conn;       ///< old node of corner _first[s] + a of solid s
  std::vector<std::int32_t> _first;   ///< first corner of solid s (n_solids + 1 entries)
  std::vector<std::uint8_t> _type_of; ///< solid s is of type _types[_type_of[s]]
  std::vector<ElementIndex> _global;  ///< model element index of solid s
  std::vector<std::uint8_t> _in_a, _in_b;
  std::vector<Pair> _to_insert, _to_join;
  std::vector<NodeIndex> _new_conn; ///< new node of each corner
  std::vector<NodeIndex> _origin;   ///< old node of each new node n_old + k
  NodeIndex _n_old = 0;
  std::vector<std::int32_t> _cfirst; ///< copies of old node o: _clist[_cfirst[o] .. _cfirst[o+1])
  std::vector<NodeIndex> _clist;
};

InsertReport Insertion::run() {
  _rep.elset = upper(_opt.cohesive_elset);
  check_solids();
  check_sets();
  if (failed()) return _rep;
  if (_types.empty()) {
    _diag.warning(_nowhere, kWhat, "no solid elements: nothing inserted");
    return _rep;
  }
  gather_solids();
  mark_scope();
  match_faces();
  if (failed()) return _rep;
  split_nodes();
  // from here on the model changes
  add_nodes();
  add_cohesive_block();
  follow_copies();
  _m.build_lookups();
  return _rep;
}

/// Which solids, which dimension; the cohesive types that fit their faces.
void Insertion::check_solids() {
  for (const auto& b : _m.blocks) {
    if (is_cohesive(b.type)) {
      _diag.error(b.loc, kWhat,
                  cat("the model already holds ", name(b.type),
                      " elements: insertion needs a mesh of solids only"));
      continue;
    }
    if (_dim != 0 && dimension(b.type) != _dim) {
      _diag.error(b.loc, kWhat, "2-D and 3-D solids in one model: cannot insert");
      continue;
    }
    _dim = dimension(b.type);
    if (std::ranges::find(_types, b.type) != _types.end()) continue;
    const ElementGeometry& g = geometry(b.type);
    for (int f = 0; f < g.n_faces; ++f)
      if (!cohesive_type_for_face(b.type, f)) {
        _diag.error(
            b.loc, kWhat,
            cat("no cohesive element type cleave runs fits face S", f + 1, " of ", name(b.type)));
        break;
      }
    _types.push_back(b.type);
    _nf = std::max(_nf, static_cast<int>(g.n_faces));
    for (const auto& l : g.face_list()) {
      CLEAVE_ASSERT(l.size >= 2 && l.size <= 4, "faces of ", l.size,
                    " nodes: the face keys hold 2 to 4");
      _quad_faces = _quad_faces || l.size == 4;
    }
  }
}

/// The new set's name, and the sets that limit the insertion.
void Insertion::check_sets() {
  if (_rep.elset.empty())
    _diag.error(_nowhere, kWhat, "the cohesive element set needs a name");
  else if (_m.find_element_set(_rep.elset) != nullptr)
    _diag.error(_nowhere, kWhat, cat("element set ", _rep.elset, " already exists"));

  const std::string set_in = upper(_opt.elset), set_a = upper(_opt.between_a),
                    set_b = upper(_opt.between_b);
  _between = !set_a.empty() || !set_b.empty();
  if (_between && !set_in.empty())
    _diag.error(_nowhere, kWhat,
                "give either an element set or a pair of sets (between), not both");
  if (_between && (set_a.empty() || set_b.empty()))
    _diag.error(_nowhere, kWhat, "insertion between sets needs both sets");
  auto need = [&](const std::string& n, const ElementSet*& out) {
    if (n.empty()) return;
    out = _m.find_element_set(n);
    if (out == nullptr) _diag.error(_nowhere, kWhat, cat("element set ", n, " is not defined"));
  };
  need(set_in, _es_in);
  need(set_a, _es_a);
  need(set_b, _es_b);
}

/// All solids in one element-major corner array (solid s: corners _first[s] + a).
void Insertion::gather_solids() {
  _first.push_back(0);
  for (const auto& b : _m.blocks) {
    CLEAVE_ASSERT(_conn.size() + b.connectivity.size() < (std::size_t{1} << 31),
                  "too many corners for 32-bit corner ids");
    _conn.insert(_conn.end(), b.connectivity.begin(), b.connectivity.end());
    const auto t = static_cast<std::uint8_t>(std::ranges::find(_types, b.type) - _types.begin());
    const int npe = n_nodes(b.type);
    for (std::int32_t e = 0; e < b.size(); ++e) {
      _global.push_back(b.first + e);
      _type_of.push_back(t);
      _first.push_back(_first.back() + npe);
    }
  }
  const auto n_solids = static_cast<std::int64_t>(_global.size());
  _rep.n_solids = n_solids;
  CLEAVE_ASSERT(n_solids * _nf < (std::int64_t{1} << 31), "too many solids for 32-bit face ids");
  CLEAVE_ASSERT(_conn.size() == static_cast<std::size_t>(_first.back()), "connectivity size");
}

/// in_a / in_b per solid.
void Insertion::mark_scope() {
  auto mark = [&](const ElementSet* es, std::vector<std::uint8_t>& flag) {
    std::vector<std::uint8_t> by_elem(static_cast<std::size_t>(_m.n_elements()), 0);
    for (ElementIndex e : es->elements)
      if (e >= 0 && e < _m.n_elements()) by_elem[static_cast<std::size_t>(e)] = 1;
    flag.resize(_global.size());
    for (std::size_t s = 0; s < _global.size(); ++s)
      flag[s] = by_elem[static_cast<std::size_t>(_global[s])];
  };
  if (_es_in != nullptr) mark(_es_in, _in_a);
  if (_between) {
    mark(_es_a, _in_a);
    mark(_es_b, _in_b);
  }
}

bool Insertion::inserted(std::size_t s1, std::size_t s2) const {
  if (_between) return (_in_a[s1] && _in_b[s2]) || (_in_b[s1] && _in_a[s2]);
  if (_es_in != nullptr) return _in_a[s1] && _in_a[s2];
  return true;
}

/// Sort-based face matching: each face shared by two solids goes to `_to_insert` or
/// `_to_join`; a face of one solid is a boundary face; more is an error.
void Insertion::match_faces() {
  if (_quad_faces)
    match_faces_as<QuadHalfFace>();
  else
    match_faces_as<HalfFace>();
}

template <class H> void Insertion::match_faces_as() {
  const auto n_solids = static_cast<std::int64_t>(_global.size());
  std::vector<H> hf;
  hf.reserve(static_cast<std::size_t>(n_solids * _nf));
  for (std::int64_t s = 0; s < n_solids; ++s) {
    const ElementGeometry& g = solid_geometry(s);
    const NodeIndex* c = &_conn[static_cast<std::size_t>(_first[static_cast<std::size_t>(s)])];
    for (int f = 0; f < g.n_faces; ++f) {
      const LocalNodes& face = g.faces[static_cast<std::size_t>(f)];
      const int fpn = face.size;
      std::array<std::uint32_t, 4> k{0, 0, 0, 0};
      for (int i = 0; i < fpn; ++i)
        k[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(c[face[i]]);
      sort_face_nodes(k, fpn);
      H& h = hf.emplace_back();
      h.id = static_cast<std::int32_t>(s * _nf + f);
      h.set(k, fpn);
    }
  }
  std::sort(hf.begin(), hf.end());
  for (std::size_t i = 0; i < hf.size();) {
    std::size_t j = i + 1;
    while (j < hf.size() && hf[j].same_nodes(hf[i]))
      ++j;
    if (j - i == 1) {
      ++_rep.n_boundary_faces;
    } else if (j - i == 2) {
      ++_rep.n_interior_faces;
      const Pair p{hf[i].id, hf[i + 1].id};
      const auto s1 = static_cast<std::size_t>(p.lo / _nf),
                 s2 = static_cast<std::size_t>(p.hi / _nf);
      if (s1 == s2)
        _diag.error(_nowhere, kWhat,
                    cat("element ", value(_m.element_label(_global[s1])),
                        " has two faces on the same nodes"));
      else
        (inserted(s1, s2) ? _to_insert : _to_join).push_back(p);
    } else {
      std::string who;
      for (std::size_t k = i; k < j; ++k)
        who += cat(k == i ? "" : " ",
                   value(_m.element_label(_global[static_cast<std::size_t>(hf[k].id / _nf)])));
      report_shared_face(hf[i].id, who, j - i);
    }
    i = j;
  }
}

void Insertion::report_shared_face(std::int32_t first_half, std::string who, std::size_t count) {
  const std::int32_t s = first_half / _nf, f = first_half % _nf;
  std::string nodes;
  for (int a = 0; a < face_size(s, f); ++a)
    nodes += cat(a == 0 ? "" : " ", value(_m.nodes.labels[static_cast<std::size_t>(
                                        _conn[static_cast<std::size_t>(face_corner(s, f, a))])]));
  _diag.error(_nowhere, kWhat,
              cat("the face on nodes ", nodes, " is shared by ", count, " elements (", who,
                  "): the mesh is not manifold"));
}

std::int32_t Insertion::corner_of(std::int32_t half, NodeIndex n) const {
  const std::int32_t s = half / _nf, f = half % _nf;
  for (int i = 0; i < face_size(s, f); ++i) {
    const std::int32_t c = face_corner(s, f, i);
    if (_conn[static_cast<std::size_t>(c)] == n) return c;
  }
  CLEAVE_ASSERT(false, "matched faces do not share node ", n);
  return -1;
}

/// Groups the corners of each node through the faces that stay shared; each group of a node on
/// an inserted face gets its own node (the first group keeps the original one).
void Insertion::split_nodes() {
  _n_old = _m.nodes.size();
  std::vector<std::uint8_t> on_inserted(static_cast<std::size_t>(_n_old), 0);
  for (const Pair& p : _to_insert) {
    const std::int32_t s = p.lo / _nf, f = p.lo % _nf;
    for (int i = 0; i < face_size(s, f); ++i)
      on_inserted[static_cast<std::size_t>(_conn[static_cast<std::size_t>(face_corner(s, f, i))])] =
          1;
  }
  Dsu dsu(_conn.size());
  for (const Pair& p : _to_join) {
    const std::int32_t s = p.lo / _nf, f = p.lo % _nf;
    for (int i = 0; i < face_size(s, f); ++i) {
      const std::int32_t c1 = face_corner(s, f, i);
      const NodeIndex n = _conn[static_cast<std::size_t>(c1)];
      if (on_inserted[static_cast<std::size_t>(n)]) dsu.unite(c1, corner_of(p.hi, n));
    }
  }
  _new_conn.resize(_conn.size());
  std::vector<NodeIndex> root_node(_conn.size(), -1);
  std::vector<std::uint8_t> used(static_cast<std::size_t>(_n_old), 0);
  for (std::size_t c = 0; c < _conn.size(); ++c) {
    const NodeIndex n = _conn[c];
    if (!on_inserted[static_cast<std::size_t>(n)]) {
      _new_conn[c] = n;
      continue;
    }
    auto& r = root_node[static_cast<std::size_t>(dsu.find(static_cast<std::int32_t>(c)))];
    if (r < 0) {
      if (!used[static_cast<std::size_t>(n)]) {
        used[static_cast<std::size_t>(n)] = 1;
        r = n;
      } else {
        r = _n_old + static_cast<NodeIndex>(_origin.size());
        _origin.push_back(n);
      }
    }
    _new_conn[c] = r;
  }
  CLEAVE_ASSERT(static_cast<std::int64_t>(_n_old) + static_cast<std::int64_t>(_origin.size()) <
                    (std::int64_t{1} << 31),
                "too many nodes after insertion");
}

/// The node copies (labels above the former maximum), the copies of each old node (CSR), and
/// the solids' new corners.
void Insertion::add_nodes() {
  std::int64_t max_node = 0;
  for (auto l : _m.nodes.labels)
    max_node = std::max(max_node, value(l));
  _m.nodes.labels.reserve(_m.nodes.labels.size() + _origin.size());
  _m.nodes.coords.reserve(_m.nodes.coords.size() + 3 * _origin.size());
  for (std::size_t k = 0; k < _origin.size(); ++k) {
    _m.nodes.labels.push_back(NodeLabel{max_node + 1 + static_cast<std::int64_t>(k)});
    for (int d = 0; d < 3; ++d)
      _m.nodes.coords.push_back(
          _m.nodes.coords[3 * static_cast<std::size_t>(_origin[k]) + static_cast<std::size_t>(d)]);
  }
  if (_m.nodes.dim == 0) _m.nodes.dim = _dim;
  _rep.n_new_nodes = static_cast<std::int64_t>(_origin.size());

  _cfirst.assign(static_cast<std::size_t>(_n_old) + 1, 0);
  for (NodeIndex o : _origin)
    ++_cfirst[static_cast<std::size_t>(o) + 1];
  for (std::size_t i = 0; i < static_cast<std::size_t>(_n_old); ++i)
    _cfirst[i + 1] += _cfirst[i];
  _clist.resize(_origin.size());
  std::vector<std::int32_t> pos(_cfirst.begin(), _cfirst.end() - 1);
  for (std::size_t k = 0; k < _origin.size(); ++k)
    _clist[static_cast<std::size_t>(pos[static_cast<std::size_t>(_origin[k])]++)] =
        _n_old + static_cast<NodeIndex>(k);
  for (NodeIndex o = 0; o < _n_old; ++o)
    if (_cfirst[static_cast<std::size_t>(o) + 1] > _cfirst[static_cast<std::size_t>(o)])
      ++_rep.n_split_nodes;

  std::size_t c = 0;
  for (auto& b : _m.blocks)
    for (auto& n : b.connectivity)
      n = _new_conn[c++];
}

/// One cohesive element per inserted face, its bottom on the solid of the lower half-face,
/// turned so that its thickness direction points into the other solid; one block per cohesive
/// type (a mesh of wedges, or of tetrahedra and bricks, has COH3D6 and COH3D8), all in one
/// element set.
void Insertion::add_cohesive_block() {
  std::sort(_to_insert.begin(), _to_insert.end(),
            [](const Pair& a, const Pair& b) { return a.lo < b.lo; });
  std::int64_t max_elem = 0;
  for (const auto& b : _m.blocks)
    for (auto l : b.labels)
      max_elem = std::max(max_elem, value(l));
  std::int64_t n_flat = 0;
  auto centroid = [&](std::int32_t s, double* out) {
    out[0] = out[1] = out[2] = 0.0;
    const auto c0 = static_cast<std::size_t>(_first[static_cast<std::size_t>(s)]);
    const auto c1 = static_cast<std::size_t>(_first[static_cast<std::size_t>(s) + 1]);
    for (std::size_t c = c0; c < c1; ++c) {
      const double* x = xyz(_m, _conn[c]);
      for (int d = 0; d < 3; ++d)
        out[d] += x[d] / static_cast<double>(c1 - c0);
    }
  };
  auto cohesive_of = [&](const Pair& p) {
    return *cohesive_type_for_face(_types[_type_of[static_cast<std::size_t>(p.lo / _nf)]],
                                   p.lo % _nf);
  };
  std::vector<ElementType> kinds; // the cohesive types, in order of their first face
  for (const Pair& p : _to_insert)
    if (std::ranges::find(kinds, cohesive_of(p)) == kinds.end()) kinds.push_back(cohesive_of(p));
  std::vector<ElementBlock> blocks(kinds.size());
  for (std::size_t t = 0; t < kinds.size(); ++t) {
    blocks[t].type = kinds[t];
    blocks[t].elset = _rep.elset;
  }
  for (const Pair& p : _to_insert) {
    const std::int32_t s1 = p.lo / _nf, f1 = p.lo % _nf, s2 = p.hi / _nf;
    const int fpn = face_size(s1, f1);
    const auto t =
        static_cast<std::size_t>(std::ranges::find(kinds, cohesive_of(p)) - kinds.begin());
    std::array<NodeIndex, 4> bot{}, top{};
    for (int i = 0; i < fpn; ++i) {
      const std::int32_t c1 = face_corner(s1, f1, i);
      bot[static_cast<std::size_t>(i)] = _new_conn[static_cast<std::size_t>(c1)];
      top[static_cast<std::size_t>(i)] =
          _new_conn[static_cast<std::size_t>(corner_of(p.hi, _conn[static_cast<std::size_t>(c1)]))];
    }
    double cb[3], ct[3];
    centroid(s1, cb);
    centroid(s2, ct);
    const auto n = facet_normal_of(_m, _dim, bot.data(), fpn);
    const double dot = n[0] * (ct[0] - cb[0]) + n[1] * (ct[1] - cb[1]) + n[2] * (ct[2] - cb[2]);
    if (dot == 0.0) ++n_flat;
    if (dot <
        0.0) { // reverse the face: swap 1<->2 (2-D), 2<->3 (triangle) or 2<->4 (quadrilateral)
      const auto i = static_cast<std::size_t>(fpn == 4 ? 1 : fpn - 2),
                 j = static_cast<std::size_t>(fpn == 4 ? 3 : fpn - 1);
      std::swap(bot[i], bot[j]);
      std::swap(top[i], top[j]);
    }
    const ElementGeometry& g = geometry(kinds[t]);
    ElementBlock& blk = blocks[t];
    const std::size_t at = blk.connectivity.size();
    blk.connectivity.resize(at + static_cast<std::size_t>(g.n_nodes));
    NodeIndex* out = &blk.connectivity[at];
    for (int i = 0; i < fpn; ++i) {
      out[g.bottom[i]] = bot[static_cast<std::size_t>(i)];
      out[g.top[i]] = top[static_cast<std::size_t>(i)];
    }
    blk.labels.push_back(ElementLabel{0}); // numbered below, block by block
  }
  if (n_flat > 0)
    _diag.warning(
        _nowhere, kWhat,
        cat(n_flat,
            " inserted faces lie between solids of zero size: their orientation is arbitrary"));
  _rep.n_cohesive = static_cast<std::int64_t>(_to_insert.size());
  if (_rep.n_cohesive == 0) return;
  // labels above the former maximum, ascending block by block
  std::int64_t next_label = max_elem + 1;
  for (auto& blk : blocks)
    for (auto& l : blk.labels)
      l = ElementLabel{next_label++};
  ElementSet es;
  es.name = _rep.elset;
  es.display = _opt.cohesive_elset;
  es.elements.resize(static_cast<std::size_t>(_rep.n_cohesive));
  std::iota(es.elements.begin(), es.elements.end(), _m.n_elements());
  _m.element_sets.push_back(std::move(es));
  _rep.block = static_cast<std::int32_t>(_m.blocks.size());
  _rep.n_blocks = static_cast<std::int32_t>(blocks.size());
  for (auto& blk : blocks) {
    blk.first = _m.n_elements();
    if (_m.element_section.size() == static_cast<std::size_t>(blk.first))
      _m.element_section.resize(static_cast<std::size_t>(blk.first) + blk.labels.size(), -1);
    _m.blocks.push_back(std::move(blk));
  }
  _rep.needs_section = true;
}

/// Everything that names nodes follows the copies.
void Insertion::follow_copies() {
  if (_origin.empty()) return;
  for (auto& s : _m.node_sets)
    expand(s.nodes, _cfirst, _clist, true);
  for (auto& s : _m.surfaces)
    expand(s.nodes, _cfirst, _clist, false);
  for (auto& b : _m.initial_boundaries)
    expand(b.nodes, _cfirst, _clist, false);
  for (auto& v : _m.initial_velocities)
    expand(v.nodes, _cfirst, _clist, false);
  for (auto& st : _m.steps) {
    for (auto& b : st.boundaries)
      expand(b.nodes, _cfirst, _clist, false);
    for (auto& l : st.loads)
      expand(l.nodes, _cfirst, _clist, false);
  }
}

} // namespace

InsertReport insert_cohesive(Model& m, const InsertOptions& opt, Diagnostics& diag) {
  return Insertion(m, opt, diag).run();
}

CohesiveShape cohesive_shape(const Model& m, ElementType t, const NodeIndex* conn) {
  CLEAVE_ASSERT(is_cohesive(t), "cohesive_shape on ", name(t));
  const ElementGeometry& g = geometry(t);
  const int nf = g.bottom.size;
  std::array<NodeIndex, 4> bot{}, top{};
  for (int i = 0; i < nf; ++i) {
    bot[static_cast<std::size_t>(i)] = conn[g.bottom[i]];
    top[static_cast<std::size_t>(i)] = conn[g.top[i]];
  }
  const auto nb = facet_normal_of(m, g.dimension, bot.data(), nf);
  const double nb2 = nb[0] * nb[0] + nb[1] * nb[1] + nb[2] * nb[2];
  double size2 = 0.0;
  for (int i = 1; i < nf; ++i)
    size2 = std::max(size2, dist2(xyz(m, bot[0]), xyz(m, bot[static_cast<std::size_t>(i)])));
  const double scale = g.dimension == 2 ? size2 : size2 * size2;
  if (!(nb2 > 1e-24 * scale) || size2 == 0.0) return CohesiveShape::Degenerate;
  const auto nt = facet_normal_of(m, g.dimension, top.data(), nf);
  if (nb[0] * nt[0] + nb[1] * nt[1] + nb[2] * nt[2] <= 0.0) return CohesiveShape::Crossed;
  for (int i = 0; i < nf; ++i) {
    const double* xt = xyz(m, top[static_cast<std::size_t>(i)]);
    const double own = dist2(xt, xyz(m, bot[static_cast<std::size_t>(i)]));
    for (int j = 0; j < nf; ++j)
      if (j != i && dist2(xt, xyz(m, bot[static_cast<std::size_t>(j)])) <= own)
        return CohesiveShape::Crossed;
  }
  return CohesiveShape::Ok;
}

bool cohesive_orientation_ok(const Model& m, ElementType t, const NodeIndex* conn, const double* cb,
                             const double* ct) {
  CLEAVE_ASSERT(is_cohesive(t), "cohesive_orientation_ok on ", name(t));
  const auto n = bottom_normal(t, node_coords(t, m.nodes.coords.data(), conn));
  return n[0] * (ct[0] - cb[0]) + n[1] * (ct[1] - cb[1]) + n[2] * (ct[2] - cb[2]) > 0.0;
}

} // namespace cleave::model
