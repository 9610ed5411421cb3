// Basic value types shared by every module: 3-vectors, quaternions, global ids. Units: SI.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace dem::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Gid = std::int64_t;  // global body id, unique over the whole run and every rank

}  // namespace dem::core
