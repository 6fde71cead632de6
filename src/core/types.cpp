#include "pathdeform/types.hpp"

#include <cmath>

namespace pathdeform {

Vec2 Pose2::apply(const Vec2& p_FQ) const {
  const double c = std::cos(heading), s = std::sin(heading);
  return origin + Vec2(c * p_FQ.x() - s * p_FQ.y(), s * p_FQ.x() + c * p_FQ.y());
}

Vec2 Pose2::inverseApply(const Vec2& p_WQ) const {
  const double c = std::cos(heading), s = std::sin(heading);
  const Vec2 d = p_WQ - origin;
  return Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
}

}  // namespace pathdeform
