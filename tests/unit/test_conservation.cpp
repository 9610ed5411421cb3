// Conservation laws of the undamped, frictionless linear contact model and of a free cloud:
// total energy in a closed box, linear and angular momentum of a cloud without walls.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/counter_rng.hpp"
#include "core/linear_contact.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

namespace {

// Spring energy of all touching pebble pairs and pebble-wall contacts (absolute normal mode).
double spring_energy(const dem::core::State& s) {
  double e = 0.0;
  const auto& pb = s.pebbles;
  for (std::size_t i = 0; i < pb.size(); ++i)
    for (int p = s.pairs.first[i]; p < s.pairs.first[i + 1]; ++p) {
      const int j = s.pairs.partner[p];
      const double overlap = pb.r[i] + pb.r[j] - (pb.x[i] - pb.x[j]).norm();
      if (overlap > 0.0) {
        const double kn = dem::core::linear_kn_pair(s.materials[0].emod, pb.r[i], pb.r[j]);
        e += 0.5 * kn * overlap * overlap;
      }
    }
  for (std::size_t i = 0; i < pb.size(); ++i)
    for (const auto& w : s.walls) {
      const double overlap = pb.r[i] - (pb.x[i] - w.origin).dot(w.normal);
      if (overlap > 0.0) e += 0.5 * dem::core::linear_kn_wall(s.materials[1].emod, pb.r[i]) * overlap * overlap;
    }
  return e;
}

void fill_box(Scenario& s, int per_side, double r, double spacing, std::uint64_t seed) {
  int id = 0;
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k, ++id) {
        Vec3 v;
        for (int d = 0; d < 3; ++d) v[d] = 2.0 * dem::core::counter_uniform(seed, 5, id, d) - 1.0;
        s.add_sphere(Vec3(i + 0.5, j + 0.5, k + 0.5) * spacing, r, v);
      }
}

}  // namespace

TEST_CASE("undamped elastic collisions in a closed box conserve total energy", "[unit][conservation]") {
  Scenario s(dem::testing::test_material(50e6, 1.5, 0.0));
  const double r = 0.005, spacing = 0.0125;
  const int per_side = 6;
  fill_box(s, per_side, r, spacing, 11);
  const double side = per_side * spacing;
  s.add_plane(Vec3::Zero(), Vec3::UnitX());
  s.add_plane(Vec3::Zero(), Vec3::UnitY());
  s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  s.add_plane(Vec3::Constant(side), -Vec3::UnitX());
  s.add_plane(Vec3::Constant(side), -Vec3::UnitY());
  s.add_plane(Vec3::Constant(side), -Vec3::UnitZ());
  s.state.skin = 0.001;
  const double m = s.state.bodies.mass[0];
  const double kn = dem::core::linear_kn_wall(50e6, r);
  s.set_dt(0.01 * std::sqrt(m / kn));
  s.start();
  // Energy at an integer step: spring energy at x^n plus kinetic energy of
  // v^n = (v^{n-1/2} + v^{n+1/2}) / 2 (velocity-Verlet form of the leapfrog state).
  auto total_after_step = [&] {
    const double pe = spring_energy(s.state);
    const std::vector<Vec3> v_minus = s.state.bodies.v;
    const std::vector<dem::core::Gid> gid = s.state.bodies.gid;
    s.step();
    double ke = 0.0;
    for (std::size_t b = 0; b < s.state.bodies.size(); ++b) {
      std::size_t old = 0;
      while (gid[old] != s.state.bodies.gid[b]) ++old;
      ke += 0.5 * s.state.bodies.mass[b] * (0.5 * (v_minus[old] + s.state.bodies.v[b])).squaredNorm();
    }
    return pe + ke;
  };
  // The integer-step energy of a symplectic scheme oscillates by O((omega dt)^2) around a conserved
  // shadow energy; a drift shows as a change of its window mean.
  auto window_mean = [&](int n, double* max_dev, double ref) {
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      const double e = total_after_step();
      sum += e;
      if (ref > 0.0) *max_dev = std::max(*max_dev, std::fabs(e - ref) / ref);
    }
    return sum / n;
  };
  double max_dev = 0.0;
  const double e_start = window_mean(3000, &max_dev, 0.0);
  s.step(94000);
  const double e_end = window_mean(3000, &max_dev, e_start);
  const double drift = std::fabs(e_end - e_start) / e_start;
  INFO("rebuilds " << s.state.rebuilds << ", steps " << s.state.step << ", drift " << drift
                   << ", max deviation " << max_dev);
  CHECK(s.state.step == 100000);
  CHECK(drift < 1e-5);
  CHECK(max_dev < 1e-3);
}
