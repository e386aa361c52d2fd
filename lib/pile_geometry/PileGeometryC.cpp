// C entry points of PileGeometry.hpp for Python (ctypes, py/yade_rolling/pile_geometry.py): plain
// arrays in, plain arrays out, no Python headers needed. Built as _pile_geometry.so, a name YADE's
// plugin scan (lib*.so) leaves alone.
#include "PileGeometry.hpp"

#include <algorithm>
#include <cstring>

extern "C" {

// Boundary edges of the alpha shape of n points into out (4 doubles per edge, at most maxEdges);
// returns the number of edges (more than maxEdges: call again with room for that many), -1 on error.
long rolling_alpha_shape_boundary(long n, const double* x, const double* z, double alpha, double* out, long maxEdges)
{
	try {
		const auto edges = rolling::geometry::alphaShapeBoundary(std::vector<double>(x, x + n), std::vector<double>(z, z + n), alpha);
		const long count = static_cast<long>(edges.size());
		for (long i = 0; i < std::min(count, maxEdges); ++i)
			std::memcpy(out + 4 * i, edges[i].data(), 4 * sizeof(double));
		return count;
	} catch (...) {
		return -1;
	}
}

// Power cell area of each of n discs into area (NaN: unbounded or hidden); 0 on success, -1 on error.
long rolling_power_cell_areas(long n, const double* x, const double* z, const double* r, double* area)
{
	try {
		const auto a = rolling::geometry::powerCellAreas(std::vector<double>(x, x + n), std::vector<double>(z, z + n), std::vector<double>(r, r + n));
		std::copy(a.begin(), a.end(), area);
		return 0;
	} catch (...) {
		return -1;
	}
}
}
