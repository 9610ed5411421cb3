#include "core/advance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "core/forces.hpp"
#include "core/integrator.hpp"
#include "core/servo.hpp"

namespace dem::core {

std::string_view stage_name(Stage s) {
  static constexpr std::array<std::string_view, static_cast<int>(Stage::kCount)> names{
      "rebuild", "ghost_update", "pebbles", "pair_forces", "bond_forces", "wall_forces", "gather",
      "wall_reduce", "fault_check", "integrate", "rebuild_check"};
  return names[static_cast<int>(s)];
}

namespace {

using Clock = std::chrono::steady_clock;

// Times one stage; a stage of the rank's own work (work != nullptr) also adds to
// State::work_seconds.
class ScopedStage {
 public:
  ScopedStage(StageTimers& t, Stage s, double* work = nullptr)
      : timers_(t), stage_(s), work_(work), start_(Clock::now()) {}
  ~ScopedStage() {
    const double dt = std::chrono::duration<double>(Clock::now() - start_).count();
    timers_.add(stage_, dt);
    if (work_ != nullptr) *work_ += dt;
  }

 private:
  StageTimers& timers_;
  Stage stage_;
  double* work_;
  Clock::time_point start_;
};

// Owned bodies in Morton (Z) order of their first pebble's position (core/pair_list.hpp,
// lattice_morton), so that neighbours in space are neighbours in memory in all three directions,
// and pass 1, which visits the bodies' rows on the same curve, reads them in array order. Array
// order never changes results (sums are canonical).
void sort_owned_bodies(State& s) {
  BodyStore& bd = s.bodies;
  if (bd.n_owned < 2) return;
  std::vector<std::tuple<std::uint64_t, Gid, std::size_t>> keyed(bd.n_owned);
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    Vec3 first = bd.x[b];  // x_p = x + A(q) s r_p (MODELS.md c.2), as update_pebble_positions
    if (bd.tmpl[b] != kSphereTemplate)
      first += bd.q[b].toRotationMatrix() * (bd.scale[b] * s.templates[bd.tmpl[b]].pebble_pos[0]);
    keyed[b] = {lattice_morton(first), bd.gid[b], b};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> order(bd.size());
  for (std::size_t b = 0; b < bd.n_owned; ++b) order[b] = std::get<2>(keyed[b]);
  for (std::size_t g = bd.n_owned; g < bd.size(); ++g) order[g] = g;
  bd.permute(order);
}

double max_pebble_displacement(const State& s) {
  double d2 = 0.0;
  for (std::size_t i = 0; i < s.pebbles.n_owned; ++i)
    d2 = std::max(d2, (s.pebbles.x[i] - s.pebble_x_rebuild[i]).squaredNorm());
  return std::sqrt(d2);
}

}  // namespace

namespace {

// Translational and rotational spring sums of one body (MODELS.md g.1).
struct SpringSums {
  double kt = 0.0, kr = 0.0;
};

// The pair springs of every body, summed in the canonical row order (as pass 1 sums forces), so
// the estimate has the same bits on any rank count. Shear springs act at lever r (pebble
// radius); every spring also at the pebble's offset from the body centre (clumps).
std::vector<SpringSums> pair_spring_sums(const State& s) {
  const BodyStore& bd = s.bodies;
  const PebbleStore& pb = s.pebbles;
  const PairList& pl = s.pairs;
  std::vector<SpringSums> sums(bd.size());
  auto add = [&](int i, double kn, double ks) {
    const int b = pb.body[i];
    const double offset2 = (pb.x[i] - bd.x[b]).squaredNorm();
    sums[b].kt += kn + ks;
    sums[b].kr += ks * pb.r[i] * pb.r[i] + (kn + ks) * offset2;
  };
  for (const int i : pl.row_order)
    for (int p = pl.first[i]; p < pl.first[i + 1]; ++p) {
      const int j = pl.partner[p];
      const ContactLaw& law = s.laws.get(pb.material[i], pb.material[j]);
      const double kn = linear_kn_pair(law.emod, pb.r[i], pb.r[j]);
      add(i, kn, kn * law.inv_kratio);
      add(j, kn, kn * law.inv_kratio);
    }
  return sums;
}

// One body's critical step (MODELS.md g.1): sqrt(m / k_tran) and sqrt(I_min / k_rot), the smaller
// of the two; `rotation` says which. `pairs` holds its pair springs; walls and bonds follow in
// their canonical orders.
double body_critical_dt(const State& s, std::size_t b, const SpringSums& pairs, bool& rotation) {
  const BodyStore& bd = s.bodies;
  const PebbleStore& pb = s.pebbles;
  double kt = pairs.kt, kr = pairs.kr;
  auto add = [&](int i, double kn, double ks) {
    const double offset2 = (pb.x[i] - bd.x[b]).squaredNorm();
    kt += kn + ks;
    kr += ks * pb.r[i] * pb.r[i] + (kn + ks) * offset2;
  };
  for (int e = s.wall_contacts.body_first[b]; e < s.wall_contacts.body_first[b + 1]; ++e) {
    const int i = s.wall_contacts.pebble[e];
    const ContactLaw& law = s.laws.get(pb.material[i], s.walls[s.wall_contacts.wall[e]].material);
    const double kn = linear_kn_wall(law.emod, pb.r[i]);
    add(i, kn, kn * law.inv_kratio);
  }
  // Bonds (MODELS.md g.1): (kn + ks) A in translation; ks J + kn I + (kn + ks) A l_c^2 in
  // rotation, with l_c the lever arm of the contact point.
  const BondList& bl = s.bonds;
  for (int e = bl.body_first[b]; e < bl.body_first[b + 1]; ++e) {
    const int k = bl.entry[e] >> 1;
    if (bl.bonds[k].state != BondState::kBonded) continue;
    const int i = bl.pebble1[k], j = bl.pebble2[k];
    const Vec3 d = pb.x[j] - pb.x[i];
    const double dist = d.norm();
    const Vec3 xc = pb.x[i] + (pb.r[i] + 0.5 * (dist - pb.r[i] - pb.r[j])) / dist * d;
    const BondSection& sec = bl.section[k];
    const double k_axial = sec.kn_area + sec.ks_area;
    kt += k_axial;
    kr += sec.k_twist + sec.k_bend + k_axial * (xc - bd.x[b]).squaredNorm();
  }
  if (kt == 0.0) {  // no neighbour yet: assume one wall-type contact of its own material
    const int i = pb.body_first[b];
    const ContactLaw& law = s.laws.get(pb.material[i], pb.material[i]);
    const double kn = linear_kn_wall(law.emod, pb.r[i]);
    kt = kn * (1.0 + law.inv_kratio);
    kr = kn * law.inv_kratio * pb.r[i] * pb.r[i];
  }
  const double dt_tran = std::sqrt(bd.mass[b] / kt);
  const double dt_rot = kr > 0.0 ? std::sqrt(bd.inertia[b].minCoeff() / kr)
                                 : std::numeric_limits<double>::infinity();
  rotation = dt_rot < dt_tran;
  return std::min(dt_tran, dt_rot);
}

}  // namespace

double estimate_critical_dt(const State& s, Collectives& collectives) {
  double dt = std::numeric_limits<double>::infinity();
  bool rotation;
  const std::vector<SpringSums> pairs = pair_spring_sums(s);
  for (std::size_t b = 0; b < s.bodies.n_owned; ++b)
    if (s.bodies.dof[b] != kFixAll) dt = std::min(dt, body_critical_dt(s, b, pairs[b], rotation));
  return collectives.min(dt);
}

CriticalBody critical_body(const State& s, Collectives& collectives) {
  double dt = std::numeric_limits<double>::infinity();
  CriticalBody mine;
  const std::vector<SpringSums> pairs = pair_spring_sums(s);
  for (std::size_t b = 0; b < s.bodies.n_owned; ++b) {
    if (s.bodies.dof[b] == kFixAll) continue;
    bool rotation;
    const double d = body_critical_dt(s, b, pairs[b], rotation);
    if (d < dt || (d == dt && s.bodies.gid[b] < mine.gid))
      dt = d, mine = {s.bodies.gid[b], rotation, s.bodies.material[b]};
  }
  const double global = collectives.min(dt);
  // The lowest gid among the bodies at the global minimum (gid < 2^53: exact as a double); its
  // owner, the one rank holding it, gives its material and kind.
  const double inf = std::numeric_limits<double>::infinity();
  const double gid = collectives.min(dt == global ? static_cast<double>(mine.gid) : inf);
  if (gid == inf || gid < 0.0) return {};
  const bool here = dt == global && static_cast<double>(mine.gid) == gid;
  const double material = collectives.min(here ? mine.material : inf);
  const double rotation = collectives.min(here ? (mine.rotation ? 1.0 : 0.0) : inf);
  return {static_cast<std::int64_t>(gid), rotation == 1.0, static_cast<int>(material)};
}

namespace {

// Migration, ghosts and every list of a rebuild, with contact histories carried over; candidate
// pairs and wall entries within `list_skin`.
void rebuild_lists(State& s, Halo& halo, double list_skin) {
  const bool had_lists = !s.pairs.first.empty();
  if (had_lists) {
    s.carried_histories = save_histories(s.pairs, s.pebbles);
    s.carried_wall_histories = save_wall_histories(s.wall_contacts, s.pebbles);
  }
  halo.migrate(s);
  // Arrived copies of a pair's history equal the local one bit for bit (both ranks computed it
  // from identical inputs): keep one.
  auto key_less = [](const KeyedHistory& a, const KeyedHistory& b) {
    return a.key1 != b.key1 ? a.key1 < b.key1 : a.key2 < b.key2;
  };
  auto key_equal = [](const KeyedHistory& a, const KeyedHistory& b) {
    return a.key1 == b.key1 && a.key2 == b.key2;
  };
  sort_unique_bonds(s.bonds.bonds);  // bonds that arrived with bodies, and copies of held ones
  std::sort(s.carried_histories.begin(), s.carried_histories.end(), key_less);
  s.carried_histories.erase(
      std::unique(s.carried_histories.begin(), s.carried_histories.end(), key_equal),
      s.carried_histories.end());
  sort_owned_bodies(s);
  halo.exchange_ghosts(s);
  layout_pebbles(s.pebbles, s.bodies, s.templates);
  build_pair_list(s.pairs, s.pebbles, list_skin, s.grid);
  build_bond_list(s.bonds, s.pebbles, s.pairs, s.bodies.n_owned, s.bond_models, s.faults);
  build_wall_contacts(s.wall_contacts, s.pebbles, s.bodies.n_owned, s.walls, list_skin);
  restore_histories(s.pairs, s.pebbles, s.carried_histories);
  update_pair_constants(s);
  restore_wall_histories(s.wall_contacts, s.pebbles, std::move(s.carried_wall_histories));
  s.carried_histories.clear();
  s.carried_wall_histories.clear();
}

}  // namespace

void rebuild(State& s, Halo& halo, Collectives& collectives) {
  rebuild_lists(s, halo, s.skin);
  order_rows(s.pairs, s.pebbles, s.pebbles.x);  // the positions at this rebuild
  s.pebble_x_rebuild.assign(s.pebbles.x.begin(), s.pebbles.x.begin() + s.pebbles.n_owned);
  for (Wall& w : s.walls) w.mark_rebuild();
  s.dt_critical = estimate_critical_dt(s, collectives);
  if (s.dt_control.automatic) {
    s.dt = s.dt_control.safety * s.dt_critical;
  } else {
    s.dt = s.dt_control.fixed_dt;
  }
  // First step, or first with bodies (a run whose bodies enter at a stage starts empty).
  if (s.dt_prev == 0.0 || !std::isfinite(s.dt_prev)) s.dt_prev = s.dt;
  s.force_rebuild = false;
  ++s.rebuilds;
}

void rebuild_for_restart(State& s, Halo& halo, Collectives& collectives,
                         const RebuildReference& reference) {
  // Since the last rebuild of the interrupted run each pebble and wall moved at most skin/2, and
  // they may move skin/2 more before the next one: lists with twice the skin hold every contact
  // until then (the halo's reach must be one skin wider for the first ghost exchange).
  rebuild_lists(s, halo, 2.0 * s.skin);
  // Every local pebble's position at the last rebuild, from the checkpoint: the owned ones are
  // the displacement reference, and all of them give the canonical row order the uninterrupted
  // run had.
  const PebbleStore& pb = s.pebbles;
  std::vector<Vec3> x_rebuild(pb.size());
  bool missing = false;
  for (std::size_t i = 0; i < pb.size(); ++i) {
    const auto it = std::lower_bound(reference.key.begin(), reference.key.end(), pb.key[i]);
    if (it == reference.key.end() || *it != pb.key[i]) {
      missing = true;
      break;
    }
    x_rebuild[i] = reference.x[it - reference.key.begin()];
  }
  if (collectives.any(missing))
    throw InvariantError("restart: a pebble has no position at the last rebuild in the checkpoint");
  order_rows(s.pairs, pb, x_rebuild);
  s.pebble_x_rebuild.assign(x_rebuild.begin(), x_rebuild.begin() + pb.n_owned);
  s.force_rebuild = false;
}

void advance(State& s, Halo& halo, Collectives& collectives, StageTimers& timers) {
  {
    ScopedStage t(timers, Stage::kPebbles, &s.work_seconds);
    update_pebble_positions(s.pebbles, s.bodies, s.templates, 0, s.bodies.n_owned);
  }
  double wall_moved = 0.0, moved = 0.0;
  {
    ScopedStage t(timers, Stage::kRebuildCheck);
    for (const Wall& w : s.walls)
      if (w.active) wall_moved = std::max(wall_moved, w.moved_since_rebuild());
    moved = collectives.max(max_pebble_displacement(s));
  }
  if (s.force_rebuild || moved > 0.5 * s.skin || wall_moved > 0.5 * s.skin) {
    ScopedStage t(timers, Stage::kRebuild);
    rebuild(s, halo, collectives);
  } else {
    ScopedStage t(timers, Stage::kGhostUpdate);
    halo.update_ghosts(s);
    update_pebble_positions(s.pebbles, s.bodies, s.templates, s.bodies.n_owned, s.bodies.size());
  }
  {
    ScopedStage t(timers, Stage::kPairForces, &s.work_seconds);
    compute_pair_forces(s);
  }
  if (!s.bonds.bonds.empty()) {
    ScopedStage t(timers, Stage::kBondForces, &s.work_seconds);
    compute_bond_forces(s);
  }
  {
    ScopedStage t(timers, Stage::kWallForces, &s.work_seconds);
    compute_wall_forces(s);
  }
  {
    ScopedStage t(timers, Stage::kGather, &s.work_seconds);
    gather_forces(s);
  }
  const bool servo = std::any_of(s.servos.begin(), s.servos.end(),
                                 [](const WallServo& v) { return v.active; });
  if (s.wall_reactions_every_step || servo) {
    ScopedStage t(timers, Stage::kWallReduce);
    if (s.wall_reactions_every_step) reduce_wall_reactions(s, collectives);
    else reduce_servo_inputs(s, collectives);
    apply_servos(s.walls, s.servos, s.dt);  // before the walls move
  }
  {
    ScopedStage t(timers, Stage::kFaultCheck);
    collectives.throw_if_any(s.faults);
  }
  {
    ScopedStage t(timers, Stage::kIntegrate, &s.work_seconds);
    integrate(s);
    for (Wall& w : s.walls) w.advance(s.dt);
  }
  s.time += s.dt;
  s.dt_prev = s.dt;
  timers.end_step(s.step);
  ++s.step;
  WorkItems& items = s.work_items;
  items.body_steps += static_cast<std::int64_t>(s.bodies.n_owned);
  items.pebble_steps += static_cast<std::int64_t>(s.pebbles.n_owned);
  items.pair_steps += static_cast<std::int64_t>(s.pairs.size());
  items.bond_steps += static_cast<std::int64_t>(s.bonds.size());
}

}  // namespace dem::core
