// Every CGAL type of the engine, in one place.
//
// Contact detection uses the 3D regular (weighted Delaunay) triangulation of the grain centres with weight r²
// (the power diagram's dual). Each vertex carries the grain index as info so pairs map back to particles.
// Kernel: EPICK (exact predicates, inexact constructions) — exact predicates keep the triangulation valid for
// any input, and we construct nothing from it, so inexact constructions cost nothing in correctness.
#pragma once

#include <cstdint>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

namespace vtap::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using FT = Kernel::FT;
using Point3 = Kernel::Point_3;
using WeightedPoint3 = Kernel::Weighted_point_3;  // weight = radius²

using VertexBase = CGAL::Regular_triangulation_vertex_base_3<Kernel>;
using VertexBaseWithInfo = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, Kernel, VertexBase>;
// Hidden points are discarded rather than kept in per-cell lists (cheaper builds); the detector finds hidden grains
// by marking the vertices that exist instead.
using CellBase = CGAL::Regular_triangulation_cell_base_3<Kernel, CGAL::Triangulation_cell_base_3<Kernel>,
                                                         CGAL::Discard_hidden_points>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBaseWithInfo, CellBase>;
using RegularTriangulation = CGAL::Regular_triangulation_3<Kernel, Tds>;

using VertexHandle = RegularTriangulation::Vertex_handle;

}  // namespace vtap::cgal
