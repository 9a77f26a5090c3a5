#include "baselines/gap/gap_finder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/geometry.hpp"

namespace rb5::baselines {

void validate(const GapConfig& c) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("gap planner: " + what);
  };
  if (!(c.max_forward_m > 0.0 && c.max_forward_m <= 10.0))
    bad("max_forward_m must be in (0, 10] m");
  if (!(c.sentinel_lateral_m > 0.0 && c.sentinel_lateral_m <= 5.0))
    bad("sentinel_lateral_m must be in (0, 5] m");
  if (!(c.sentinel_forward_m > 0.0 && c.sentinel_forward_m <= 10.0))
    bad("sentinel_forward_m must be in (0, 10] m");
  if (!(c.warn_gap_m >= 0.0 && c.warn_gap_m < 10.0)) bad("warn_gap_m must be in [0, 10) m");
  if (!(c.k_e > 0.0 && c.k_e < 100.0)) bad("k_e must be in (0, 100) 1/m");
  if (!(c.straight_deg > 0.0 && c.straight_deg < 90.0)) bad("straight_deg must be in (0, 90) deg");
  if (!(c.turn_only_deg >= c.straight_deg && c.turn_only_deg < 180.0))
    bad("turn_only_deg must be in [straight_deg, 180) deg");
  if (c.turn_percent <= 0 || c.turn_percent > 100) bad("turn_percent must be in (0, 100]");
  if (c.forward_percent <= 0 || c.forward_percent > 100) bad("forward_percent must be in (0, 100]");
  if (!(c.blocked_to_stuck_s > 0.0 && c.blocked_to_stuck_s <= 600.0))
    bad("blocked_to_stuck_s must be in (0, 600] s");
}

std::vector<GapPoint> gap_points(const Scan& scan, const GapConfig& config) {
  std::vector<GapPoint> out;
  out.reserve(scan.points.size() + 2);
  const Vec2 o = scan.free_space.origin_base;
  for (const ScanPoint& p : scan.points) {
    const Vec2 d = p.point_base - o;
    if (d.x() == 0.0 && d.y() == 0.0) continue;  // the authors drop points at the origin
    if (d.x() > config.max_forward_m) continue;
    out.push_back({-d.y(), d.x()});  // base_link y is to the left; their x is to the right
  }
  return out;
}

Gap find_gap(std::vector<GapPoint> points, const GapConfig& config) {
  points.push_back({-config.sentinel_lateral_m, config.sentinel_forward_m});
  points.push_back({config.sentinel_lateral_m, config.sentinel_forward_m});
  std::stable_sort(points.begin(), points.end(),
                   [](const GapPoint& a, const GapPoint& b) { return a.lateral_m < b.lateral_m; });
  Gap gap;
  gap.width_m = -1.0;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const double w = points[k + 1].lateral_m - points[k].lateral_m;
    if (w > gap.width_m) {
      gap.width_m = w;
      gap.left_end = points[k];
      gap.right_end = points[k + 1];
    }
  }
  gap.middle = {0.5 * (gap.left_end.lateral_m + gap.right_end.lateral_m),
                0.5 * (gap.left_end.forward_m + gap.right_end.forward_m)};
  gap.warning = gap.width_m < config.warn_gap_m;
  return gap;
}

JoystickPercent bang_bang(double heading_error_rad, const GapConfig& config) {
  const double e = std::abs(rad_to_deg(heading_error_rad));
  const int turn = heading_error_rad > 0.0 ? config.turn_percent : -config.turn_percent;
  if (e < config.straight_deg) return {0, config.forward_percent};
  if (e <= config.turn_only_deg) return {turn, config.forward_percent};
  return {turn, 0};
}

}  // namespace rb5::baselines
