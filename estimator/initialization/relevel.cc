#include "estimator/initialization/relevel.h"

#include "estimator/geometry/so3.h"

namespace galio {

Eigen::Matrix3d ReLevelRotation(const Eigen::Vector2d& tilt) {
  return ExpSO3(Eigen::Vector3d(-tilt.x(), -tilt.y(), 0.0));
}

}  // namespace galio
