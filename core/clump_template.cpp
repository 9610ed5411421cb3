#include "core/clump_template.hpp"

#include <Eigen/SVD>
#include <numbers>

#include "core/errors.hpp"

namespace dem::core {

ClumpTemplate sphere_template() {
  ClumpTemplate t;
  t.name = "sphere";
  t.pebble_pos = {Vec3::Zero()};
  t.pebble_radius = {1.0};
  t.volume = 4.0 / 3.0 * std::numbers::pi;
  const double i = 0.4 * t.volume;  // 2/5 m r^2 with m = V for unit density
  t.inertia = Vec3(i, i, i);
  t.bounding_radius = 1.0;
  return t;
}

BodyMass body_mass(const ClumpTemplate& t, double density, double scale) {
  const double s3 = scale * scale * scale;
  return {density * s3 * t.volume, density * s3 * scale * scale * t.inertia};
}

RigidFit fit_rigid(const ClumpTemplate& t, double scale, const std::vector<Vec3>& points) {
  DEM_CHECK(points.size() == t.pebble_pos.size() && !points.empty(), "fit_rigid: ", points.size(),
            " points for ", t.pebble_pos.size(), " pebbles");
  const double n = static_cast<double>(points.size());
  Vec3 p_mean = Vec3::Zero(), q_mean = Vec3::Zero();
  for (std::size_t k = 0; k < points.size(); ++k) {
    p_mean += scale * t.pebble_pos[k] / n;
    q_mean += points[k] / n;
  }
  Mat3 h = Mat3::Zero();  // sum (p - p_mean)(q - q_mean)^T
  for (std::size_t k = 0; k < points.size(); ++k)
    h += (scale * t.pebble_pos[k] - p_mean) * (points[k] - q_mean).transpose();
  const Eigen::JacobiSVD<Mat3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Mat3 rot = svd.matrixV() * d * svd.matrixU().transpose();
  RigidFit fit;
  fit.q = Quat(rot).normalized();
  fit.x = q_mean - fit.q * p_mean;
  for (std::size_t k = 0; k < points.size(); ++k)
    fit.residual = std::max(fit.residual, (fit.x + fit.q * (scale * t.pebble_pos[k]) - points[k]).norm());
  return fit;
}

}  // namespace dem::core
