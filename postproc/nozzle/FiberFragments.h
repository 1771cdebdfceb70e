// Fragments and shape of one bonded-sphere fiber in a DEM frame (dem/io/FiberFile.h): the DEM keeps a
// broken fiber as one fiber id with broken bonds, so its pieces are the connected components of its
// intact bonds (union-find); their length, and the bending of the sphere chain (end-to-end distance
// over contour length, largest Menger curvature). Method: postproc/README.md, "Elastic fibers".
#pragma once

#include "FiberFile.h"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace fnz::postproc {

// One connected piece of a fiber.
struct Fragment {
    std::vector<long> spheres;                          // frame-local sphere indices, ascending
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero(); // mean sphere position, m
    // Extent of the sphere centres along their principal axis (the eigenvector of the largest
    // eigenvalue of their covariance) + the mean sphere diameter of the fragment, m. A single
    // sphere is one diameter long; a straight chain of n spheres at spacing s is (n - 1) s + d.
    double length = 0.0;
};

// Bending of a polyline (ring centroids along a fiber): contour = sum of segment lengths,
// endToEnd = |last - first|, straightness = endToEnd / contour (1: straight), maxCurvature = the
// largest Menger curvature 4 area / (|ab| |bc| |ca|) of consecutive triples (1/m; exact, 1/R, for
// points on a circle of radius R; 0 for fewer than three points).
struct ChainShape {
    std::size_t points = 0;
    double contour = 0.0, endToEnd = 0.0, straightness = 1.0, maxCurvature = 0.0;
};
ChainShape chainShape(const std::vector<Eigen::Vector3d>& points);

// Length along the principal axis of a point set plus `diameter` (see Fragment::length).
double principalLength(const std::vector<Eigen::Vector3d>& points, double diameter);

// The frame's bonds grouped by fiber (indices into bondSpheres/bondState, in file order). Throws
// InputError naming `where` (the frame file) for bond arrays of different lengths, a state other than
// 0 or 1, a sphere index outside the frame, or a bond joining two fibers; the frame must carry its
// spheres and fiber topology (reader withSpheres = true).
std::vector<std::vector<std::size_t>> bondsByFiber(const io::FiberFrame& frame, const std::string& where);

// Fragments of fiber f of the frame (index into the per-fiber arrays): the connected components of
// its spheres under its intact bonds (`bonds`: its entries of bondsByFiber), ordered by their first
// sphere. A fiber without bonds (a rigid fiber) is one fragment.
std::vector<Fragment> fiberFragments(const io::FiberFrame& frame, std::size_t f, const std::vector<std::size_t>& bonds);

// The ring centroids of the longest run of consecutive rings of fiber f that lie wholly in the
// fragment (every sphere of the ring in it): the polyline whose shape chainShape measures.
std::vector<Eigen::Vector3d> fragmentAxis(const io::FiberFrame& frame, std::size_t f, const Fragment& fragment);

} // namespace fnz::postproc
