#include "reloc/common/point_index.h"

#include <algorithm>
#include <nanoflann.hpp>

namespace reloc {
namespace {

// nanoflann's dataset adaptor over a vector of points.
struct PointCloudAdaptor {
  const std::vector<Eigen::Vector2d>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t index, std::size_t dim) const { return (*points)[index][dim]; }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox& /*bb*/) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloudAdaptor>,
                                        PointCloudAdaptor,
                                        2,
                                        std::size_t>;

}  // namespace

struct PointIndex2d::Tree {
  explicit Tree(const std::vector<Eigen::Vector2d>* points)
      : adaptor{points}, index(2, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
  PointCloudAdaptor adaptor;
  KdTree index;
};

PointIndex2d::PointIndex2d(std::vector<Eigen::Vector2d> points)
    : points_(std::move(points)), tree_(std::make_unique<Tree>(&points_)) {}

PointIndex2d::~PointIndex2d() = default;

void PointIndex2d::RadiusSearch(const Eigen::Vector2d& center,
                                double radius_m,
                                std::vector<std::size_t>* indices) const {
  indices->clear();
  if (points_.empty()) return;
  std::vector<std::pair<std::size_t, double>> matches;
  const double query[2] = {center.x(), center.y()};
  nanoflann::SearchParams params;
  params.sorted = false;
  tree_->index.radiusSearch(query, radius_m * radius_m, matches, params);
  indices->reserve(matches.size());
  for (const auto& match : matches) indices->push_back(match.first);
}

bool PointIndex2d::Nearest(const Eigen::Vector2d& center,
                           std::size_t* index,
                           double* squared_distance) const {
  if (points_.empty()) return false;
  const double query[2] = {center.x(), center.y()};
  std::size_t found = 0;
  double distance = 0.0;
  tree_->index.knnSearch(query, 1, &found, &distance);
  *index = found;
  *squared_distance = distance;
  return true;
}

void PointIndex2d::KNearest(const Eigen::Vector2d& center,
                            std::size_t k,
                            std::vector<std::size_t>* indices) const {
  indices->assign(std::min(k, points_.size()), 0);
  if (indices->empty()) return;
  std::vector<double> distances(indices->size());
  const double query[2] = {center.x(), center.y()};
  const std::size_t found =
      tree_->index.knnSearch(query, indices->size(), indices->data(), distances.data());
  indices->resize(found);
}

}  // namespace reloc
