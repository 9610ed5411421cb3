// Linear parallel bonds (MODELS.md b; paper eqs 11a-14) against beam theory and their own
// invariants: the axial stiffness E A / L of one bond; a straight bonded chain clamped at one end
// under a tip load (P L^3 / 3EI), its self weight (q L^4 / 8EI) and a twisting moment (T L / GJ),
// each relaxed to equilibrium and compared with the exact statics of the discrete chain (1e-3)
// and with beam theory (2%); a bond breaks at the step its stress reaches the strength, in tension
// and in shear (with the Mohr-Coulomb gain of a compressed bond); an undamped vibrating beam keeps
// its energy; a bond turned about its partner carries kn A times its true stretch; a quenched bond follows its pebbles' moves (a steady pull comes to rest at the
// stretch F / (kn A)).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/pebble_store.hpp"
#include "support/scenario.hpp"

namespace {

using dem::core::BondModel;
using dem::core::BondState;
using dem::core::Vec3;
using dem::testing::Scenario;
using dem::testing::test_material;

constexpr double kR = 0.002;     // pebble radius
constexpr double kRho = 1000.0;  // density

BondModel stiff_bond(double kratio) {
  BondModel m;
  m.name = "test";
  m.emod = 1e9;
  m.kratio = kratio;
  m.tensile_strength = 1e12;  // unbreakable unless a test says otherwise
  m.cohesion = 1e12;
  return m;
}

// A scenario whose linear contacts are negligible (bonded pebbles are set a little apart).
Scenario bonded_scenario(const BondModel& model, double local_damping) {
  auto mat = test_material(1e3, 1.5, 0.0, kRho);
  mat.local_damping = local_damping;
  Scenario s(mat);
  s.state.bond_models = {model};
  return s;
}

void bond(Scenario& s, std::size_t a, std::size_t b) {
  using dem::core::pebble_key;
  s.state.bonds.bonds.push_back(
      dem::core::make_bond(pebble_key(s.state.bodies.gid[a], 0), pebble_key(s.state.bodies.gid[b], 0), 0));
}

// A chain of n pebbles along x at spacing sp, each bonded to the next; body 0 clamped.
Scenario chain(const BondModel& model, int n, double sp, double local_damping) {
  Scenario s = bonded_scenario(model, local_damping);
  for (int k = 0; k < n; ++k) s.add_sphere(Vec3(k * sp, 0, 0), kR);
  for (int k = 0; k + 1 < n; ++k) bond(s, k, k + 1);
  s.state.bodies.dof[0] = dem::core::kFixAll;
  dem::core::sort_unique_bonds(s.state.bonds.bonds);
  return s;
}

// Steps until every body is at rest (|v| < v_tol and |w| < w_tol) or the cap is reached.
void relax(Scenario& s, double v_tol, double w_tol, int cap) {
  for (int done = 0; done < cap; done += 1000) {
    s.step(1000);
    double v = 0.0, w = 0.0;
    for (std::size_t b = 0; b < s.state.bodies.size(); ++b) {
      v = std::max(v, s.state.bodies.v[b].norm());
      w = std::max(w, s.state.bodies.w[b].norm());
    }
    if (v < v_tol && w < w_tol) return;
  }
  FAIL("the chain did not come to rest within " << cap << " steps");
}

// Exact small-deflection statics of the discrete clamped chain (pebble 0 fixed) under transverse
// loads p[k] (z) on the pebbles: bond m carries the shear V_m = sum_{k>m} p_k and the moment
// B_m = sum_{k>m} (x_k - x_c,m) p_k, so theta_{m+1} = theta_m - B_m / k_bend and
// z_{m+1} = z_m - sp/2 (theta_m + theta_{m+1}) + V_m / (ks A) (theta about y). Returns z.
std::vector<double> chain_statics(const std::vector<double>& p, double sp, double k_bend,
                                  double ks_area) {
  const int n = static_cast<int>(p.size());
  std::vector<double> z(n, 0.0), th(n, 0.0);
  for (int m = 0; m + 1 < n; ++m) {
    double v = 0.0, moment = 0.0;
    for (int k = m + 1; k < n; ++k) {
      v += p[k];
      moment += (k * sp - (m + 0.5) * sp) * p[k];
    }
    th[m + 1] = th[m] - moment / k_bend;
    z[m + 1] = z[m] - 0.5 * sp * (th[m] + th[m + 1]) + v / ks_area;
  }
  return z;
}

}  // namespace

TEST_CASE("bond section and spring constants follow eqs 11a-12a", "[unit][bond]") {
  BondModel m = stiff_bond(2.5);
  m.radius_multiplier = 0.8;
  const auto s = dem::core::bond_section(m, 0.002, 0.003);
  const double rb = 0.8 * 0.002;
  CHECK(s.radius == Approx(rb));
  CHECK(s.area == Approx(std::numbers::pi * rb * rb));
  CHECK(s.inertia == Approx(std::numbers::pi * std::pow(rb, 4) / 4));
  CHECK(s.polar == Approx(2 * s.inertia));
  CHECK(s.kn_area == Approx(1e9 / 0.005 * s.area));
  CHECK(s.ks_area == Approx(s.kn_area / 2.5));
  CHECK(s.k_bend == Approx(1e9 / 0.005 * s.inertia));
  CHECK(s.k_twist == Approx(1e9 / 0.005 / 2.5 * s.polar));
}

TEST_CASE("one bond pulled apart has the axial stiffness E A / L", "[unit][bond]") {
  BondModel m = stiff_bond(3.0);
  Scenario s = bonded_scenario(m, 0.0);
  const double r2 = 0.003;
  s.add_sphere(Vec3::Zero(), kR);
  s.add_sphere(Vec3(kR + r2 + 1e-4, 0, 0), r2, Vec3(1e-3, 0, 0));
  s.state.bodies.dof[0] = dem::core::kFixAll;
  s.state.bodies.dof[1] = dem::core::kFixAll;  // moves at its prescribed velocity
  bond(s, 0, 1);
  s.set_dt(1e-6);
  s.start();
  s.step(200);
  const double stretch = (s.state.bodies.x[s.index_of(2)] - s.state.bodies.x[s.index_of(1)]).norm() -
                         (kR + r2 + 1e-4);
  const double area = std::numbers::pi * kR * kR;
  const double expected = 1e9 * area / (kR + r2) * stretch;  // E A / L, L = R1 + R2
  // Force on the fixed body: the bond pulls it towards the other (+x).
  CHECK(s.state.bodies.f[s.index_of(1)].x() == Approx(expected).epsilon(1e-9));
  CHECK(s.state.bodies.f[s.index_of(2)].x() == Approx(-expected).epsilon(1e-9));
}

TEST_CASE("a clamped bonded chain deflects as beam theory under a tip load", "[unit][bond]") {
  const BondModel m = stiff_bond(1.0);
  const int n = 21;
  const double sp = 2.0 * kR * 1.01;
  Scenario s = chain(m, n, sp, 0.7);
  const double p_tip = -2e-2;  // N
  s.state.bodies.f_applied[n - 1] = Vec3(0, 0, p_tip);
  s.start();
  relax(s, 1e-7, 1e-5, 400000);
  const auto sec = dem::core::bond_section(m, kR, kR);
  std::vector<double> p(n, 0.0);
  p[n - 1] = p_tip;
  const double z_exact = chain_statics(p, sp, sec.k_bend, sec.ks_area)[n - 1];
  const double z_tip = s.state.bodies.x[s.index_of(n)].z();
  CHECK(z_tip == Approx(z_exact).epsilon(1e-3));
  // Beam: EI = k_bend * sp (one bond's rotation per spacing), clamped at the fixed pebble's
  // centre, L = (n - 1) sp.
  const double ei = sec.k_bend * sp, arm = (n - 1) * sp;
  const double z_beam = p_tip * arm * arm * arm / (3.0 * ei);
  CHECK(z_tip == Approx(z_beam).epsilon(0.005));  // measured 0.02%
  CHECK(std::fabs(z_tip) < 0.01 * arm);  // small-deflection range
}

TEST_CASE("a clamped bonded chain sags as beam theory under its own weight", "[unit][bond]") {
  const BondModel m = stiff_bond(1.0);
  const int n = 21;
  const double sp = 2.0 * kR * 1.01;
  Scenario s = chain(m, n, sp, 0.7);
  const double g = 9.81 * 20.0;  // a strong field, still small deflection
  s.state.gravity = Vec3(0, 0, -g);
  // The free end pebble stands for half a spacing of beam (its tributary length): half mass, so
  // the chain is a consistent lumped-mass model of a uniform beam.
  const double mass = s.state.bodies.mass[0];
  s.state.bodies.mass[n - 1] = 0.5 * mass;
  s.start();
  relax(s, 1e-7, 1e-5, 400000);
  const auto sec = dem::core::bond_section(m, kR, kR);
  std::vector<double> p(n, -mass * g);
  p[n - 1] = -0.5 * mass * g;
  const double z_exact = chain_statics(p, sp, sec.k_bend, sec.ks_area)[n - 1];
  const double z_tip = s.state.bodies.x[s.index_of(n)].z();
  CHECK(z_tip == Approx(z_exact).epsilon(1e-3));
  // Beam of length L = (n - 1) sp clamped at the fixed pebble's centre, q = m g / sp.
  const double ei = sec.k_bend * sp, len = (n - 1) * sp, q = -mass * g / sp;
  CHECK(z_tip == Approx(q * std::pow(len, 4) / (8.0 * ei)).epsilon(0.005));  // measured 0.06%
  CHECK(std::fabs(z_tip) < 0.01 * len);
}

TEST_CASE("a clamped bonded chain twists by T L / GJ under a twisting moment", "[unit][bond]") {
  const BondModel m = stiff_bond(2.0);
  const int n = 11;
  const double sp = 2.0 * kR * 1.01;
  Scenario s = chain(m, n, sp, 0.7);
  const double torque = 1e-3;
  s.state.bodies.t_applied[n - 1] = Vec3(torque, 0, 0);
  s.start();
  relax(s, 1e-7, 1e-5, 400000);
  const auto sec = dem::core::bond_section(m, kR, kR);
  // GJ = k_twist sp over the n - 1 bonds: the tip turns (n - 1) T / k_twist about x.
  const auto& bd = s.state.bodies;
  const Eigen::AngleAxisd turn(bd.q[s.index_of(n)]);
  const double angle = turn.angle() * turn.axis().x();
  CHECK(angle == Approx((n - 1) * torque / sec.k_twist).epsilon(1e-3));
  CHECK(angle == Approx(torque * (n - 1) * sp / (sec.k_twist * sp)).epsilon(0.02));
}

TEST_CASE("a bond breaks in tension at the step its stress reaches the strength", "[unit][bond]") {
  BondModel m = stiff_bond(1.0);
  const double v = 1e-3, dt = 1e-6;
  const double kn = m.emod / (2 * kR);
  m.tensile_strength = 100.5 * kn * v * dt;  // sigma = kn * stretch: reached at step 101
  Scenario s = bonded_scenario(m, 0.0);
  s.add_sphere(Vec3::Zero(), kR);
  s.add_sphere(Vec3(2 * kR + 1e-5, 0, 0), kR, Vec3(v, 0, 0));
  s.state.bodies.dof[0] = s.state.bodies.dof[1] = dem::core::kFixAll;
  bond(s, 0, 1);
  s.set_dt(dt);
  s.start();
  s.step(100);
  REQUIRE(s.state.bond_breaks.empty());
  CHECK(s.state.bonds.bonds[0].state == BondState::kBonded);
  CHECK(s.state.bodies.f[s.index_of(1)].x() > 0.0);  // still pulled
  s.step(1);
  REQUIRE(s.state.bond_breaks.size() == 1);
  const auto& br = s.state.bond_breaks[0];
  CHECK(br.mode == BondState::kBrokenTension);
  CHECK(br.sigma >= m.tensile_strength);
  CHECK(br.sigma < m.tensile_strength + kn * v * dt);
  CHECK(s.state.bonds.bonds[0].state == BondState::kBrokenTension);
  s.step(1);
  CHECK(s.state.bodies.f[s.index_of(1)].norm() == 0.0);  // carries nothing, no contact either
}

TEST_CASE("a bond breaks in shear at cohesion - sigma_n tan(phi)", "[unit][bond]") {
  for (const double phi_deg : {0.0, 30.0}) {
    BondModel m = stiff_bond(4.0);
    m.cohesion = 2e5;
    m.friction_angle = phi_deg * std::numbers::pi / 180.0;
    const double dt = 1e-6;
    Scenario s = bonded_scenario(m, 0.0);
    s.add_sphere(Vec3::Zero(), kR);
    s.add_sphere(Vec3(2 * kR - 1e-5, 0, 0), kR, Vec3(-1e-3, 0, 0));  // compress first
    s.state.bodies.dof[0] = s.state.bodies.dof[1] = dem::core::kFixAll;
    bond(s, 0, 1);
    s.set_dt(dt);
    s.start();
    s.step(500);
    const double sigma_n = s.state.bonds.bonds[0].h.fn / s.state.bonds.section[0].area;
    REQUIRE(sigma_n < 0.0);
    s.state.bodies.v[s.index_of(2)] = Vec3(0, 1e-3, 0);  // then slide sideways
    int steps = 0;
    while (s.state.bond_breaks.empty() && steps < 100000) s.step(1), ++steps;
    REQUIRE(s.state.bond_breaks.size() == 1);
    const auto& br = s.state.bond_breaks[0];
    const double sigma_at = s.state.bond_breaks[0].sigma;  // = Fn / A (no bending moment)
    const double strength = m.cohesion - sigma_at * std::tan(m.friction_angle);
    CHECK(br.mode == BondState::kBrokenShear);
    CHECK(br.tau >= strength);
    const double ks_step = m.emod / (2 * kR) / m.kratio * 1e-3 * dt;  // stress added per step
    CHECK(br.tau < strength + 1.01 * ks_step);
    if (phi_deg > 0.0) CHECK(br.tau > m.cohesion * 1.05);  // compression raised the strength
  }
}

TEST_CASE("an undamped vibrating bonded beam keeps its energy", "[unit][bond]") {
  const BondModel m = stiff_bond(3.0);
  const int n = 12;
  const double sp = 2.0 * kR * 1.01;
  Scenario s = chain(m, n, sp, 0.0);
  for (int k = 1; k < n; ++k)  // first-mode-like initial velocity, plus a twist and an axial part
    s.state.bodies.v[k] = Vec3(2e-4 * k, 0, 0.02 * k * k / double(n * n));
  s.state.bodies.w[n - 1] = Vec3(0.5, 0, 0);
  s.start();
  const auto& bd = s.state.bodies;
  auto energy = [&](const std::vector<Vec3>& v_prev, const std::vector<Vec3>& w_prev) {
    // Leapfrog: 1/2 m v^{n-1/2} . v^{n+1/2} + strain energy at x^n is the conserved measure.
    double e = 0.0;
    for (std::size_t b = 0; b < bd.size(); ++b) {
      const std::size_t i = s.index_of(static_cast<dem::core::Gid>(b + 1));
      e += 0.5 * bd.mass[i] * v_prev[b].dot(bd.v[i]) + 0.5 * bd.inertia[i].x() * w_prev[b].dot(bd.w[i]);
    }
    for (std::size_t k = 0; k < s.state.bonds.size(); ++k)
      e += dem::core::bond_strain_energy(s.state.bonds.section[k], s.state.bonds.bonds[k].h);
    return e;
  };
  std::vector<double> energies;
  for (int step = 0; step < 60000; ++step) {
    std::vector<Vec3> v_prev(bd.size()), w_prev(bd.size());
    for (std::size_t b = 0; b < bd.size(); ++b) {
      const std::size_t i = s.index_of(static_cast<dem::core::Gid>(b + 1));
      v_prev[b] = bd.v[i];
      w_prev[b] = bd.w[i];
    }
    s.step(1);
    if (step % 500 == 0) energies.push_back(energy(v_prev, w_prev));
  }
  const double e0 = energies.front();
  REQUIRE(e0 > 0.0);
  double worst = 0.0;
  for (double e : energies) worst = std::max(worst, std::fabs(e - e0) / e0);
  CHECK(worst < 1e-3);
  CHECK(s.state.bond_breaks.empty());
}

TEST_CASE("a rigidly turned bonded pair keeps its bond forces attached to its bodies",
          "[unit][bond]") {
  // Load the bond (a bend about z, a shear along y, a stretch), then turn the pair as a rigid body
  // by 90 degrees, first about the bond axis x (the pair's mean spin about n), then about z
  // through its middle (the normal turns): the stored moment and shear force must turn with it,
  // at their magnitude, and the normal force stay.
  const BondModel m = stiff_bond(2.0);
  const double dt = 1e-6, gap = 1e-5, d = 2 * kR + gap;
  Scenario s = bonded_scenario(m, 0.0);
  s.add_sphere(Vec3::Zero(), kR);
  s.add_sphere(Vec3(d, 0, 0), kR);
  auto& bd = s.state.bodies;
  bd.dof[0] = bd.dof[1] = dem::core::kFixAll;
  bond(s, 0, 1);
  s.set_dt(dt);
  s.start();
  auto set = [&](dem::core::Gid g, const Vec3& v, const Vec3& w) {
    bd.v[s.index_of(g)] = v;
    bd.w[s.index_of(g)] = w;
  };
  set(2, Vec3(1e-3, 2e-3, 0), Vec3(0, 0, 0.5));  // stretch, shear and bend
  s.step(100);
  const dem::core::BondHistory loaded = s.state.bonds.bonds[0].h;
  REQUIRE(loaded.mb.norm() > 0.0);
  REQUIRE(loaded.fs.norm() > 0.0);
  // A rigid turn by 90 degrees about `axis` through `centre` in n_turn steps. Each step is set
  // up as the leapfrog has it for free bodies: the positions on the turn, the velocity the chord
  // of the move that brought them there (v^{n-1/2}), the spin the turn's.
  const int n_turn = 20000;
  const double w = 0.5 * std::numbers::pi / (n_turn * dt);
  auto turn = [&](const Vec3& axis, const Vec3& centre) {
    const Vec3 start[2] = {bd.x[s.index_of(1)] - centre, bd.x[s.index_of(2)] - centre};
    for (int k = 1; k <= n_turn; ++k) {
      const Eigen::AngleAxisd now(k * w * dt, axis), last((k - 1) * w * dt, axis);
      for (int b = 0; b < 2; ++b) {
        bd.x[s.index_of(b + 1)] = centre + now * start[b];
        set(b + 1, (now * start[b] - last * start[b]) / dt, w * axis);
      }
      s.step(1);
    }
  };
  // Turn about x through both centres: the pair (now slightly off the x axis) spins as one body.
  turn(Vec3::UnitX(), Vec3::Zero());
  const Eigen::AngleAxisd turn_x(0.5 * std::numbers::pi, Vec3::UnitX());
  const auto& h1 = s.state.bonds.bonds[0].h;
  CHECK((h1.mb - turn_x * loaded.mb).norm() < 1e-3 * loaded.mb.norm());
  CHECK((h1.fs - turn_x * loaded.fs).norm() < 1e-3 * loaded.fs.norm());
  CHECK(h1.fn == Approx(loaded.fn).epsilon(1e-6));
  // Turn about z through the pair's middle: the normal turns by 90 degrees.
  const dem::core::BondHistory before = h1;
  turn(Vec3::UnitZ(), 0.5 * (bd.x[s.index_of(1)] + bd.x[s.index_of(2)]));
  const Eigen::AngleAxisd turn_z(0.5 * std::numbers::pi, Vec3::UnitZ());
  const auto& h2 = s.state.bonds.bonds[0].h;
  CHECK((h2.mb - turn_z * before.mb).norm() < 1e-3 * before.mb.norm());
  CHECK((h2.fs - turn_z * before.fs).norm() < 1e-3 * before.fs.norm());
  CHECK(h2.fn == Approx(before.fn).epsilon(1e-3));
}

TEST_CASE("a quenched bond holds a steady pull at the stretch F / (kn A)", "[unit][bond][quench]") {
  // Static relaxation moves the pulled pebble by (F - Fn) dt^2 / m a step; the bond must see
  // those moves (a quench that zeroed the velocity after the move left Fn at 0, and the pebble
  // walked away at F dt^2 / m a step with its bond intact).
  BondModel m = stiff_bond(1.5);
  Scenario s = bonded_scenario(m, 0.0);
  const double gap0 = 1e-4, pull = 50.0;
  s.add_sphere(Vec3::Zero(), kR);
  s.add_sphere(Vec3(2 * kR + gap0, 0, 0), kR);
  s.state.bodies.dof[0] = dem::core::kFixAll;
  s.state.bodies.f_applied[1] = Vec3(pull, 0, 0);
  bond(s, 0, 1);
  s.state.quench = true;
  s.start();
  s.step(3000);
  const auto& bd = s.state.bodies;
  const double stretch = (bd.x[s.index_of(2)] - bd.x[s.index_of(1)]).norm() - (2 * kR + gap0);
  const double kn_area = s.state.bonds.section[0].kn_area;
  CHECK(s.state.bonds.bonds[0].state == BondState::kBonded);
  CHECK(stretch == Approx(pull / kn_area).epsilon(1e-6));
  CHECK(s.state.bonds.bonds[0].h.fn == Approx(pull).epsilon(1e-6));
}

TEST_CASE("an orbiting bonded pebble's bond carries kn A times its true stretch", "[unit][bond]") {
  // Pebble 2 orbits the clamped pebble 1, held by the bond's normal force alone (no shear
  // stiffness, no spin), 5 mrad a step. Its distance then swings about the stretch of the
  // centripetal force, and the bond force must stay kn A (L - L0) however far it has turned. The
  // new normal alone would add L theta^2 / 2 of spurious stretch a step: 0.1 mm over this run
  // against a 1 um stretch (the bond then holds the pebble 0.1 mm inside its rest length).
  BondModel m = stiff_bond(1e12);
  Scenario s = bonded_scenario(m, 0.0);
  const double len = 2 * kR + 1e-4, theta = 0.005;
  s.add_sphere(Vec3::Zero(), kR);
  s.add_sphere(Vec3(len, 0, 0), kR);
  auto& bd = s.state.bodies;
  bd.dof[0] = dem::core::kFixAll;
  bond(s, 0, 1);
  s.set_dt(1e-6);
  bd.v[1] = Vec3(0, len * theta / 1e-6, 0);
  s.start();
  const double kn_area = s.state.bonds.section[0].kn_area;
  const double centripetal = bd.mass[1] * std::pow(theta / 1e-6, 2) * len;
  double turned = 0.0, widest = 0.0;
  for (int k = 0; k < 2000; ++k) {
    s.step();
    const Vec3 d = bd.x[s.index_of(2)] - bd.x[s.index_of(1)];
    turned = std::atan2(d.y(), d.x());
    widest = std::max(widest, d.norm() - len);
  }
  const Vec3 d = bd.x[s.index_of(2)] - bd.x[s.index_of(1)];
  CHECK(std::fabs(turned) > 0.5);                        // it went round
  CHECK(widest == Approx(2 * centripetal / kn_area).epsilon(0.1));  // swings to twice the mean stretch
  // The last step's force is of the geometry before the last move: compare with that length.
  const double before = (d - s.state.dt * bd.v[s.index_of(2)]).norm() - len;
  CHECK(s.state.bonds.bonds[0].h.fn == Approx(kn_area * before).epsilon(1e-3));
}
