#include "perception/depth_to_cloud.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rb5 {

PointCloudView depth_to_cloud(const DepthImageView& depth, std::vector<float>& xyz) {
  const CameraIntrinsics& in = depth.intrinsics;
  if (depth.width_px < 0 || depth.height_px < 0 || depth.width_px != in.width_px ||
      depth.height_px != in.height_px) {
    throw std::invalid_argument("depth_to_cloud: image is " + std::to_string(depth.width_px) +
                                " x " + std::to_string(depth.height_px) +
                                " px but its intrinsics say " + std::to_string(in.width_px) +
                                " x " + std::to_string(in.height_px));
  }
  const auto w = static_cast<std::size_t>(depth.width_px);
  const auto h = static_cast<std::size_t>(depth.height_px);
  const std::size_t stride = depth.row_stride_px == 0 ? w : depth.row_stride_px;
  if (w * h > 0 && depth.data == nullptr) throw std::invalid_argument("depth_to_cloud: null data");
  if (stride < w) throw std::invalid_argument("depth_to_cloud: row stride less than width");
  if (!std::isfinite(depth.depth_scale_m) || !(depth.depth_scale_m > 0.0)) {
    throw std::invalid_argument("depth_to_cloud: depth_scale_m must be finite and > 0");
  }
  if (!std::isfinite(in.fx_px) || !std::isfinite(in.fy_px) || !std::isfinite(in.cx_px) ||
      !std::isfinite(in.cy_px) || !(in.fx_px > 0.0) || !(in.fy_px > 0.0)) {
    throw std::invalid_argument("depth_to_cloud: intrinsics must be finite with fx, fy > 0");
  }
  xyz.resize(3 * w * h);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto scale = static_cast<float>(depth.depth_scale_m);
  for (std::size_t v = 0; v < h; ++v) {
    const auto yn = static_cast<float>((static_cast<double>(v) - in.cy_px) / in.fy_px);
    for (std::size_t u = 0; u < w; ++u) {
      float* p = &xyz[3 * (v * w + u)];
      const std::uint16_t d = depth.data[v * stride + u];
      if (d == 0) {
        p[0] = p[1] = p[2] = nan;
        continue;
      }
      const float z = static_cast<float>(d) * scale;
      p[0] = z * static_cast<float>((static_cast<double>(u) - in.cx_px) / in.fx_px);
      p[1] = z * yn;
      p[2] = z;
    }
  }
  PointCloudView view;
  view.data = xyz.data();
  view.point_count = w * h;
  view.stride_floats = 3;
  return view;
}

}  // namespace rb5
