/// @file insert_cohesive.hpp
/// Cohesive insertion for FDEM meshes: a zero-thickness COH2D4 on every interior edge between
/// two 2-D solids (triangles or quadrilaterals, mixed or not), a COH3D6 on every interior
/// triangular face (tetrahedra, the ends of wedges) and a COH3D8 on every interior
/// quadrilateral face (bricks, the sides of wedges), in meshes of one solid type or several,
/// with the nodes split so that the solids on either side of an inserted face no longer share
/// nodes. Each cohesive type gets its own block; all of them form one element set.
///
/// Node order of the new elements (Abaqus): the bottom face holds nodes 1-2 (COH2D4), 1-2-3
/// (COH3D6) or 1-2-3-4 (COH3D8), the top face 3-4, 4-5-6 or 5-6-7-8, with 4 over 1 and 3 over 2
/// (2-D), 4 over 1, 5 over 2, 6 over 3 (COH3D6), 5 over 1 ... 8 over 4 (COH3D8). The thickness
/// direction, from bottom to top, is n = e_z x (x2 - x1) in 2-D, n = (x2 - x1) x (x3 - x1) for
/// a triangle and n = (x3 - x1) x (x4 - x2) for a quadrilateral; it points from the bottom solid
/// into the top solid. (This is the orientation for which the quad 1-2-3-4 is counter-clockwise
/// and the wedge or brick has positive volume once opened.) See docs/insert_cohesive.md.
///
/// No section is invented for the new element set: the caller adds a *COHESIVE SECTION for
/// `InsertOptions::cohesive_elset` (InsertReport::needs_section says so).
#pragma once
#include <cstdint>
#include <string>

#include "cleave/core/diagnostics.hpp"
#include "cleave/model/model.hpp"

namespace cleave::model {

struct InsertOptions {
  std::string elset; ///< only edges/faces between elements both inside this set ("" = all)
  std::string between_a, between_b;        ///< or only faces between set A and set B (both given)
  std::string cohesive_elset = "COHESIVE"; ///< the new element set (must not exist yet)
};

struct InsertReport {
  std::int64_t n_cohesive = 0;       ///< cohesive elements added
  std::int64_t n_new_nodes = 0;      ///< node copies added (labels above the former maximum)
  std::int64_t n_solids = 0;         ///< solid elements seen
  std::int64_t n_interior_faces = 0; ///< faces shared by two solids (inserted or not)
  std::int64_t n_boundary_faces = 0; ///< faces of one solid only
  std::int64_t n_split_nodes = 0;    ///< original nodes that received copies
  std::int32_t block = -1;           ///< the first new block in Model::blocks, -1 if none
  std::int32_t n_blocks = 0;         ///< new blocks (block, block + 1, ...): one per cohesive type
  std::string elset;                 ///< name of the new element set (upper-case)
  bool needs_section = false;        ///< true when cohesive elements were added: no section made
};

/// Inserts cohesive elements into `m` (see the file comment). Node sets, boundaries, loads,
/// initial velocities and node-based surfaces that held node n then hold all copies of n;
/// element sets are unchanged; the new elements form one block with ELSET = cohesive_elset
/// and labels above the maximum element label, and a new ElementSet of that name. Nodes are
/// split per connected group of solids around them (groups joined through non-inserted shared
/// faces); the first group keeps the original node. On any error (unknown set, mixed 2-D/3-D
/// solids, cohesive elements already present, a face shared by more than two solids) nothing
/// is changed and the errors are in `diag`. The sets are found through Model::find_element_set:
/// the model's lookups must be current (the reader leaves them so; see Model::build_lookups).
InsertReport insert_cohesive(Model& m, const InsertOptions& opt, Diagnostics& diag);

/// Shape of one cohesive element from its node coordinates.
enum class CohesiveShape : std::uint8_t {
  Ok,
  Degenerate, ///< the bottom face has no length/area
  Crossed,    ///< the top face is numbered against the bottom (a top node is not over its partner)
};

/// Checks a COH2D4, COH3D6 or COH3D8 of connectivity `conn` (n_nodes(t) indices into m.nodes): the
/// bottom face has a non-zero size, the top face normal agrees with the bottom one, and each
/// top node is nearer to its bottom partner than to the other bottom nodes.
CohesiveShape cohesive_shape(const Model& m, ElementType t, const NodeIndex* conn);

/// Unit-free orientation test: true when the bottom-face normal of the cohesive element `conn`
/// points from `bottom_centroid` towards `top_centroid` (the centroids of the solids on each
/// side), i.e. n . (c_top - c_bottom) > 0.
bool cohesive_orientation_ok(const Model& m, ElementType t, const NodeIndex* conn,
                             const double* bottom_centroid, const double* top_centroid);

} // namespace cleave::model
