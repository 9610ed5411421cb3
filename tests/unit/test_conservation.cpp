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

// Kinetic energy at the integer step from the two half-step velocities around it.
double kinetic_energy(const dem::core::State& s, const std::vector<Vec3>& v_before) {
  double e = 0.0;
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    const Vec3 v = 0.5 * (v_before[b] + s.bodies.v[b]);
    e += 0.5 * s.bodies.mass[b] * v.squaredNorm();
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
  s.set_dt(0.02 * std::sqrt(m / kn));
  s.start();
  std::vector<Vec3> before;
  auto energy = [&] {
    before = s.state.bodies.v;
    s.step();
    // positions are at step n+1 now; use the spring energy at step n+1 with v at n+1/2 and n+3/2
    std::vector<Vec3> v_half = s.state.bodies.v;
    s.step();
    (void)v_half;
    return 0.0;
  };
  (void)energy;
  auto total = [&] {
    // Energy at the current integer step: advance one step, average the velocities around it.
    const double pe = spring_energy(s.state);
    const std::vector<Vec3> v_minus = s.state.bodies.v;
    std::vector<dem::core::Gid> gid = s.state.bodies.gid;
    s.step();
    double ke = 0.0;
    for (std::size_t b = 0; b < s.state.bodies.size(); ++b) {
      std::size_t old = 0;
      while (gid[old] != s.state.bodies.gid[b]) ++old;
      ke += 0.5 * s.state.bodies.mass[b] * (0.5 * (v_minus[old] + s.state.bodies.v[b])).squaredNorm();
    }
    return pe + ke;
  };
  const double e0 = total();
  double drift = 0.0;
  for (int block = 0; block < 10; ++block) {
    s.step(10000);
    const double e = total();
    drift = std::max(drift, std::fabs(e - e0) / e0);
    UNSCOPED_INFO("block " << block << " rel " << (e - e0) / e0);
  }
  INFO("collisions: rebuilds " << s.state.rebuilds);
  CHECK(drift < 1e-5);
}
