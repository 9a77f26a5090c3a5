#include "ros/depth_image_conversion.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "common/depth_image_limits.hpp"

namespace rb5::ros1 {
namespace {

std::string size_text(std::uint32_t w, std::uint32_t h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

bool close_rel(double a, double b) {
  return std::fabs(a - b) <= 1e-6 * std::max({1.0, std::fabs(a), std::fabs(b)});
}

FrameConversion fail(const sensor_msgs::Image& image, const std::string& what) {
  FrameConversion out;
  out.error = "depth image (frame_id '" + image.header.frame_id + "', stamp " +
              std::to_string(image.header.stamp.toSec()) + "): " + what;
  return out;
}

template <typename T>
T read_sample(const std::uint8_t* p, bool swap) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

bool host_big_endian() {
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

}  // namespace

IntrinsicsConversion intrinsics_from_camera_info(const sensor_msgs::CameraInfo& info) {
  IntrinsicsConversion out;
  const auto prefix = "camera_info (frame_id '" + info.header.frame_id + "'): ";
  if (info.width == 0 || info.height == 0 || info.width > kMaxDepthImageSidePx ||
      info.height > kMaxDepthImageSidePx) {
    out.error = prefix + "size " + size_text(info.width, info.height) + " is outside 1.." +
                std::to_string(kMaxDepthImageSidePx);
    return out;
  }
  CameraIntrinsics in;
  in.width_px = static_cast<int>(info.width);
  in.height_px = static_cast<int>(info.height);
  in.fx_px = info.K[0];
  in.fy_px = info.K[4];
  in.cx_px = info.K[2];
  in.cy_px = info.K[5];
  for (double v : {in.fx_px, in.fy_px, in.cx_px, in.cy_px}) {
    if (!std::isfinite(v)) {
      out.error = prefix + "K is not finite";
      return out;
    }
  }
  if (!(in.fx_px > 0.0) || !(in.fy_px > 0.0)) {
    out.error = prefix + "K has fx = " + std::to_string(in.fx_px) +
                ", fy = " + std::to_string(in.fy_px) + " (must be positive)";
    return out;
  }
  out.intrinsics = in;
  return out;
}

bool same_intrinsics(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width_px == b.width_px && a.height_px == b.height_px && close_rel(a.fx_px, b.fx_px) &&
         close_rel(a.fy_px, b.fy_px) && close_rel(a.cx_px, b.cx_px) && close_rel(a.cy_px, b.cy_px);
}

FrameConversion convert_depth_image(const sensor_msgs::Image& image,
                                    const sensor_msgs::CameraInfo& info,
                                    const CameraIntrinsics& expected, double depth_unit_m) {
  const std::string& enc = image.encoding;
  const bool is_u16 = enc == "16UC1" || enc == "mono16";
  const bool is_f32 = enc == "32FC1";
  if (!is_u16 && !is_f32) {
    return fail(image, "encoding '" + enc + "' is not 16UC1, mono16 or 32FC1");
  }
  if (image.width == 0 || image.height == 0) return fail(image, "empty image (0 pixels)");
  if (image.width > kMaxDepthImageSidePx || image.height > kMaxDepthImageSidePx) {
    return fail(image, "size " + size_text(image.width, image.height) + " is above " +
                           std::to_string(kMaxDepthImageSidePx) + " px a side");
  }
  const std::size_t bytes_per_px = is_u16 ? 2 : 4;
  const std::size_t w = image.width, h = image.height;
  if (image.step < w * bytes_per_px) {
    return fail(image, "step " + std::to_string(image.step) + " is below width x " +
                           std::to_string(bytes_per_px) + " bytes");
  }
  if (image.data.size() != static_cast<std::size_t>(image.step) * h) {
    return fail(image, "data holds " + std::to_string(image.data.size()) +
                           " bytes, step x height is " +
                           std::to_string(std::size_t{image.step} * h));
  }
  if (image.header.stamp.isZero()) {
    return fail(image, "stamp is zero");
  }
  const IntrinsicsConversion k = intrinsics_from_camera_info(info);
  if (!k.intrinsics) return fail(image, k.error);
  if (info.width != image.width || info.height != image.height) {
    return fail(image, "camera_info is " + size_text(info.width, info.height) + ", the image " +
                           size_text(image.width, image.height));
  }
  if (!same_intrinsics(*k.intrinsics, expected)) {
    return fail(image, "camera_info " + size_text(info.width, info.height) + " (fx " +
                           std::to_string(k.intrinsics->fx_px) +
                           ") differs from the camera the node started with (" +
                           size_text(static_cast<std::uint32_t>(expected.width_px),
                                     static_cast<std::uint32_t>(expected.height_px)) +
                           ", fx " + std::to_string(expected.fx_px) + ")");
  }
  if (!(depth_unit_m >= 0.0001 && depth_unit_m <= 0.01)) {
    return fail(image, "depth unit " + std::to_string(depth_unit_m) + " m is outside 0.0001..0.01");
  }

  robot::SensorFrame frame;
  frame.stamp_s = image.header.stamp.toSec();
  frame.intrinsics = *k.intrinsics;
  frame.image.width_px = static_cast<int>(w);
  frame.image.height_px = static_cast<int>(h);
  frame.image.depth.resize(w * h);
  const bool swap = (image.is_bigendian != 0) != host_big_endian();
  std::uint16_t* out = frame.image.depth.data();
  if (is_u16) {
    frame.depth_scale_m = depth_unit_m;
    for (std::size_t v = 0; v < h; ++v) {
      const std::uint8_t* row = image.data.data() + v * image.step;
      if (!swap) {
        std::memcpy(out + v * w, row, w * 2);  // the layout matches: one copy per row
        continue;
      }
      for (std::size_t u = 0; u < w; ++u)
        out[v * w + u] = read_sample<std::uint16_t>(row + 2 * u, true);
    }
  } else {
    // Metres -> depth units; what cannot be held (non-finite, <= 0, beyond 65535 units) is
    // invalid (0), as the 16-bit stream reports no return.
    frame.depth_scale_m = depth_unit_m;
    const float units_per_m = static_cast<float>(1.0 / depth_unit_m);
    for (std::size_t v = 0; v < h; ++v) {
      const std::uint8_t* row = image.data.data() + v * image.step;
      for (std::size_t u = 0; u < w; ++u) {
        const float m = read_sample<float>(row + 4 * u, swap);
        const float units = m * units_per_m;
        out[v * w + u] = (std::isfinite(units) && units >= 0.5f && units < 65535.5f)
                             ? static_cast<std::uint16_t>(units + 0.5f)
                             : std::uint16_t{0};
      }
    }
  }
  FrameConversion result;
  result.frame = std::move(frame);
  return result;
}

}  // namespace rb5::ros1
