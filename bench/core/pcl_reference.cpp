#include "pcl_reference.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <vector>

namespace rb5::bench {

struct PclReference::Impl {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ>::Ptr filtered{new pcl::PointCloud<pcl::PointXYZ>};
  std::vector<pcl::PointIndices> clusters;
};

PclReference::PclReference(const PointCloudView& view) : impl_(std::make_unique<Impl>()) {
  impl_->cloud->resize(view.point_count);
  for (std::size_t i = 0; i < view.point_count; ++i) {
    const float* p = view.data + i * view.stride_floats;
    (*impl_->cloud)[i] = pcl::PointXYZ(p[0], p[1], p[2]);
  }
  impl_->cloud->is_dense = false;  // NaN points: VoxelGrid drops them
}

PclReference::~PclReference() = default;

std::size_t PclReference::run() {
  pcl::VoxelGrid<pcl::PointXYZ> voxel;
  voxel.setInputCloud(impl_->cloud);
  voxel.setLeafSize(0.05F, 0.05F, 0.05F);
  voxel.filter(*impl_->filtered);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(impl_->filtered);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> clustering;
  clustering.setClusterTolerance(0.10);
  clustering.setMinClusterSize(1);
  clustering.setMaxClusterSize(static_cast<int>(impl_->filtered->size()) + 1);
  clustering.setSearchMethod(tree);
  clustering.setInputCloud(impl_->filtered);
  impl_->clusters.clear();
  clustering.extract(impl_->clusters);
  return impl_->clusters.size();
}

}  // namespace rb5::bench
