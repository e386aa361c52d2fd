// Unit tests of the pile geometry (CGAL): packings and piles whose answers are known.
#include "../../lib/pile_geometry/PileGeometry.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace rolling::geometry;

namespace {
// A hexagonal packing of equal discs of radius r (nearest centres 2r apart), rows x cols.
void hexagonal(int rows, int cols, double r, std::vector<double>& x, std::vector<double>& z)
{
	for (int j = 0; j < rows; ++j)
		for (int i = 0; i < cols; ++i) {
			x.push_back(2 * r * i + (j % 2) * r);
			z.push_back(std::sqrt(3.0) * r * j);
		}
}
} // namespace

TEST(PowerCells, HexagonalPackingFraction)
{
	// each interior cell is the hexagon of area 2 sqrt(3) r^2: packing fraction pi / (2 sqrt 3) = 0.9069
	std::vector<double> x, z;
	const double        r = 0.003;
	hexagonal(12, 12, r, x, z);
	const auto area = powerCellAreas(x, z, std::vector<double>(x.size(), r));
	double     discs = 0, cells = 0;
	for (int j = 2; j < 10; ++j)
		for (int i = 2; i < 10; ++i) {   // two rows and columns in from the border: regular hexagons
			const double a = area[12 * j + i];
			EXPECT_NEAR(a / (2 * std::sqrt(3.0) * r * r), 1.0, 1e-9) << i << " " << j;
			discs += M_PI * r * r;
			cells += a;
		}
	EXPECT_NEAR(discs / cells, M_PI / (2 * std::sqrt(3.0)), 1e-9);
	EXPECT_FALSE(std::isfinite(area[0]));   // a corner disc, on the convex hull: unbounded cell
}

TEST(PowerCells, UnequalDiscsTileWithoutGaps)
{
	// a square lattice of alternating radii: the cells still tile the plane, each lattice cell's worth
	// of area (a^2) per disc on average, whatever the weights
	std::vector<double> x, z, r;
	const double        a = 0.01;
	for (int j = 0; j < 10; ++j)
		for (int i = 0; i < 10; ++i) {
			x.push_back(a * i);
			z.push_back(a * j);
			r.push_back((i + j) % 2 ? 0.003 : 0.0045);
		}
	const auto area = powerCellAreas(x, z, r);
	double     sum = 0;
	int        n   = 0;
	for (int j = 1; j < 9; ++j)
		for (int i = 1; i < 9; ++i) {
			ASSERT_TRUE(std::isfinite(area[10 * j + i]));
			sum += area[10 * j + i];
			++n;
		}
	EXPECT_NEAR(sum / (n * a * a), 1.0, 1e-9);
	// the larger discs get the larger cells
	EXPECT_GT(area[10 * 4 + 4], area[10 * 4 + 5]);
}

TEST(AlphaShape, TriangularPileSurfaceHasItsSlope)
{
	// discs filling a triangle of slope 30 deg on both flanks (hexagonal rows, each row one disc shorter
	// at each end): the alpha shape's upper edges lie on the flanks
	std::vector<double> x, z;
	const double        r = 0.004;
	for (int j = 0; j < 20; ++j)
		for (int i = 0; i < 40 - j; ++i) {   // row j: 40 - j discs, starting r further in
			x.push_back(r * j + 2 * r * i);
			z.push_back(std::sqrt(3.0) * r * j);
		}
	const auto edges = alphaShapeBoundary(x, z, std::pow(1.5 * r, 2));
	ASSERT_GT(edges.size(), 40u);
	// the flanks: the edges that are not horizontal (base and top rows); each row starts r further in
	// and ends r earlier, so both flanks rise sqrt(3) r per r: 60 deg
	int flank = 0;
	for (const auto& e : edges) {
		const double dz = e[3] - e[1], dx = e[2] - e[0];
		if (std::abs(dz) < 1e-12) continue;
		EXPECT_NEAR(std::atan(std::abs(dz / dx)) * 180 / M_PI, 60.0, 1e-6);
		++flank;
	}
	EXPECT_EQ(flank, 2 * 19);
	EXPECT_EQ(edges.size(), 2 * 19 + 39 + 20u);   // flanks, base row (40 discs), top row (21 discs)
	// a gap wider than the alpha radius is not bridged: two piles far apart make two outlines
	std::vector<double> x2 = x, z2 = z;
	for (size_t i = 0; i < x.size(); ++i) {
		x2.push_back(x[i] + 1.0);
		z2.push_back(z[i]);
	}
	const auto two = alphaShapeBoundary(x2, z2, std::pow(1.5 * r, 2));
	EXPECT_EQ(two.size(), 2 * edges.size());
}
