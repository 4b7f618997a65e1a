// Small vector types shared by every module: Eigen's fixed-size vectors and quaternions.
// Frame (DESIGN.md): x along the quay edge, y across the canal toward the water, z up; SI units.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sl {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
}  // namespace sl
