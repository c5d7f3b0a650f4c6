// Point-cloud preparation with CGAL's Point_set_processing_3 (see cgal_recon.h and
// recon/point_surface.h): outliers, grid simplification, normals, spacing.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/grid_simplify_point_set.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>
#include <CGAL/remove_outliers.h>

#include <utility>

#include "cgal_recon.h"

namespace geograd::recon::cgal {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using PointWithNormal = std::pair<Kernel::Point_3, Kernel::Vector_3>;
using Points = std::vector<PointWithNormal>;

constexpr unsigned kOutlierNeighbours = 24;  // CGAL's example value for remove_outliers

const auto kMaps = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<PointWithNormal>())
                       .normal_map(CGAL::Second_of_pair_property_map<PointWithNormal>());

Points to_points(const std::vector<double>& xyz, const std::vector<double>& normals) {
  Points p;
  for (size_t i = 0; i < xyz.size() / 3; ++i)
    p.emplace_back(Kernel::Point_3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]),
                   normals.empty() ? Kernel::Vector_3(0, 0, 0)
                                   : Kernel::Vector_3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]));
  return p;
}

// Back into the arrays, the points before `end` only; returns how many were dropped.
int64_t keep(const Points& p, Points::const_iterator end, std::vector<double>& xyz, std::vector<double>& normals,
             bool with_normals) {
  const int64_t before = static_cast<int64_t>(xyz.size() / 3);
  xyz.clear(), normals.clear();
  for (auto it = p.begin(); it != end; ++it) {
    xyz.insert(xyz.end(), {it->first.x(), it->first.y(), it->first.z()});
    if (with_normals) normals.insert(normals.end(), {it->second.x(), it->second.y(), it->second.z()});
  }
  return before - static_cast<int64_t>(xyz.size() / 3);
}

}  // namespace

int64_t remove_outliers(std::vector<double>& xyz, std::vector<double>& normals, double percent) {
  Points p = to_points(xyz, normals);
  const auto end = CGAL::remove_outliers<CGAL::Sequential_tag>(
      p, kOutlierNeighbours, kMaps.threshold_percent(percent).threshold_distance(0.0));
  return keep(p, end, xyz, normals, !normals.empty());
}

int64_t grid_simplify(std::vector<double>& xyz, std::vector<double>& normals, double cell) {
  Points p = to_points(xyz, normals);
  const auto end = CGAL::grid_simplify_point_set(p, cell, kMaps);
  return keep(p, end, xyz, normals, !normals.empty());
}

int64_t estimate_oriented_normals(std::vector<double>& xyz, std::vector<double>& normals, int neighbours) {
  Points p = to_points(xyz, {});
  CGAL::jet_estimate_normals<CGAL::Sequential_tag>(p, static_cast<unsigned>(neighbours), kMaps);
  const auto end = CGAL::mst_orient_normals(p, static_cast<unsigned>(neighbours), kMaps);
  return keep(p, end, xyz, normals, true);
}

double average_spacing(const std::vector<double>& xyz, int neighbours) {
  const Points p = to_points(xyz, {});
  return CGAL::compute_average_spacing<CGAL::Sequential_tag>(p, static_cast<unsigned>(neighbours), kMaps);
}

}  // namespace geograd::recon::cgal
