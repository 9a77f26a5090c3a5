// The largest depth image any stage accepts (configuration, Perception, the depth PNG reader,
// the simulator's camera).
#pragma once

namespace rb5 {

/// Largest depth image side [px]: far above any depth camera (the D435 streams at most
/// 1280 x 720), and it bounds what a lying configuration or file header can make a reader or the
/// simulator's camera allocate (4096^2 pixels, 32 MB of uint16).
inline constexpr int kMaxDepthImageSidePx = 4096;

}  // namespace rb5
