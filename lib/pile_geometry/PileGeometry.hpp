// Geometry of a 2D pile of discs, measured rather than binned (CGAL 5, no YADE types): the boundary
// of the alpha shape of the disc centres, from which the free surface is taken, and the areas of the
// discs' power (weighted Voronoi) cells, from which the packing fraction is taken.
#pragma once

#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace rolling { namespace geometry {

	using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

	// Edges (x1, z1, x2, z2) of the regular alpha shape of the points (x_i, z_i): those Delaunay edges
	// on the boundary of the union of the triangles whose circumradius is at most sqrt(alpha) [m^2].
	// With sqrt(alpha) about a disc diameter, the boundary follows the pile's outline through the
	// centres of its outer discs and does not bridge gaps wider than that.
	inline std::vector<std::array<double, 4>> alphaShapeBoundary(const std::vector<double>& x, const std::vector<double>& z, double alpha)
	{
		using Vb      = CGAL::Alpha_shape_vertex_base_2<Kernel>;
		using Fb      = CGAL::Alpha_shape_face_base_2<Kernel>;
		using Tds     = CGAL::Triangulation_data_structure_2<Vb, Fb>;
		using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
		using Shape   = CGAL::Alpha_shape_2<Delaunay>;
		std::vector<Kernel::Point_2> pts;
		pts.reserve(x.size());
		for (size_t i = 0; i < x.size(); ++i)
			pts.emplace_back(x[i], z[i]);
		Shape                              shape(pts.begin(), pts.end(), Kernel::FT(alpha), Shape::REGULARIZED);
		std::vector<std::array<double, 4>> edges;
		for (auto it = shape.alpha_shape_edges_begin(); it != shape.alpha_shape_edges_end(); ++it) {
			const auto s = shape.segment(*it);
			edges.push_back({ CGAL::to_double(s.source().x()), CGAL::to_double(s.source().y()), CGAL::to_double(s.target().x()),
			                  CGAL::to_double(s.target().y()) });
		}
		return edges;
	}

	// Area of each disc's cell in the power diagram of the discs (x_i, z_i, r_i), weights r_i^2 [m^2];
	// NaN where the cell is unbounded (a disc on the convex hull) or the disc is hidden (its cell empty).
	// Power cells tile the plane without gaps or overlaps, whatever the sizes, so that a packing
	// fraction is sum(pi r^2) / sum(cell) over the discs of a region.
	inline std::vector<double> powerCellAreas(const std::vector<double>& x, const std::vector<double>& z, const std::vector<double>& r)
	{
		using Vb      = CGAL::Regular_triangulation_vertex_base_2<Kernel>;
		using VbInfo  = CGAL::Triangulation_vertex_base_with_info_2<size_t, Kernel, Vb>;
		using Fb      = CGAL::Regular_triangulation_face_base_2<Kernel>;
		using Tds     = CGAL::Triangulation_data_structure_2<VbInfo, Fb>;
		using Regular = CGAL::Regular_triangulation_2<Kernel, Tds>;
		using WPoint  = Kernel::Weighted_point_2;
		std::vector<std::pair<WPoint, size_t>> pts;
		pts.reserve(x.size());
		for (size_t i = 0; i < x.size(); ++i)
			pts.emplace_back(WPoint(Kernel::Point_2(x[i], z[i]), r[i] * r[i]), i);
		Regular             rt(pts.begin(), pts.end());
		std::vector<double> area(x.size(), std::numeric_limits<double>::quiet_NaN());
		for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
			auto face = rt.incident_faces(v), done = face;
			if (face == nullptr) continue;
			std::vector<Kernel::Point_2> corners;
			bool                         bounded = true;
			do {
				if (rt.is_infinite(face)) {
					bounded = false;
					break;
				}
				corners.push_back(rt.dual(face)); // the face's power centre: a corner of the cell
			} while (++face != done);
			if (!bounded || corners.size() < 3) continue;
			double twice = 0; // shoelace; the circulator turns counter-clockwise
			for (size_t k = 0; k < corners.size(); ++k) {
				const auto& a = corners[k];
				const auto& b = corners[(k + 1) % corners.size()];
				twice += CGAL::to_double(a.x() * b.y() - b.x() * a.y());
			}
			area[v->info()] = 0.5 * std::abs(twice);
		}
		return area;
	}

}} // namespace rolling::geometry
