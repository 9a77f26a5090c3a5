// PCL's usual obstacle pipeline as a reference: VoxelGrid 5 cm, then EuclideanClusterExtraction
// 10 cm (compiled only when PCL is found).
#pragma once

#include <cstddef>
#include <memory>

#include "perception/sensor_frame.hpp"

namespace rb5::bench {

class PclReference {
 public:
  explicit PclReference(const PointCloudView& cloud);  ///< copies the cloud into PCL's type
  ~PclReference();
  /// One run on the cloud; returns the number of clusters.
  std::size_t run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rb5::bench
