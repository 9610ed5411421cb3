// read_checkpoint and describe_checkpoint (io/checkpoint.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

#include "io/checkpoint.hpp"
#include "io/checkpoint_file.hpp"
#include "io/checkpoint_records.hpp"
#include "parallel/body_record.hpp"

namespace dem::io {

namespace fs = std::filesystem;
using core::InputError;
using core::str;
using core::Vec3;

namespace {

std::string list(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t k = 0; k < names.size(); ++k) text += (k ? ", " : "") + names[k];
  return "[" + text + "]";
}

template <typename T>
bool strictly_increasing(const std::vector<T>& v) {
  return std::adjacent_find(v.begin(), v.end(), [](const T& a, const T& b) { return !(a < b); }) ==
         v.end();
}

// Every column of a group has the row count of its first one.
struct Group {
  const CheckpointFile& f;
  std::string name;
  std::int64_t n;
  Group(const CheckpointFile& file, const std::string& group, const std::string& first, int width)
      : f(file), name(group), n(file.rows(group + "/" + first, width)) {}
  std::vector<double> d(const char* c, int w) const { return f.doubles(name + "/" + c, w, n); }
  std::vector<std::int64_t> i64(const char* c) const { return f.int64s(name + "/" + c, 1, n); }
  std::vector<std::int32_t> i32(const char* c) const { return f.int32s(name + "/" + c, 1, n); }
  std::vector<std::uint8_t> u8(const char* c, int w = 1) const {
    return f.uint8s(name + "/" + c, w, n);
  }
};

// what: the message, or a callable that makes it (inside loops: only made when it fails).
template <typename Message>
void fail_if(bool bad, const CheckpointFile& f, Message&& what) {
  if (!bad) return;
  if constexpr (std::is_invocable_v<Message>)
    throw InputError(str(f.where(), ": ", what()));
  else
    throw InputError(str(f.where(), ": ", what));
}

bool contains(const std::vector<std::int64_t>& sorted, std::int64_t v) {
  return std::binary_search(sorted.begin(), sorted.end(), v);
}

std::vector<par::BodyRecord> read_bodies(const CheckpointFile& f, std::size_t templates,
                                         std::size_t materials) {
  const Group g(f, "bodies", "gid", 1);
  const auto gid = g.i64("gid");
  const auto x = g.d("x", 3), q = g.d("q", 4), v = g.d("v", 3), w = g.d("w", 3);
  const auto angmom = g.d("angmom", 3), inertia = g.d("inertia", 3);
  const auto fa = g.d("f_applied", 3), ta = g.d("t_applied", 3);
  const auto mass = g.d("mass", 1), scale = g.d("scale", 1);
  const auto tmpl = g.i32("template"), material = g.i32("material");
  const auto dof = g.u8("dof");
  fail_if(!strictly_increasing(gid), f, "/bodies/gid is not sorted without duplicates");
  std::vector<par::BodyRecord> bodies(g.n);
  for (std::int64_t b = 0; b < g.n; ++b) {
    par::BodyRecord& r = bodies[b];
    r.gid = gid[b];
    for (int c = 0; c < 3; ++c) {
      r.x[c] = x[3 * b + c], r.v[c] = v[3 * b + c], r.w[c] = w[3 * b + c];
      r.angmom[c] = angmom[3 * b + c], r.inertia[c] = inertia[3 * b + c];
      r.f_applied[c] = fa[3 * b + c], r.t_applied[c] = ta[3 * b + c];
    }
    for (int c = 0; c < 4; ++c) r.q[c] = q[4 * b + c];
    r.mass = mass[b], r.scale = scale[b], r.tmpl = tmpl[b], r.material = material[b];
    r.dof = dof[b];
    const double qn =
        std::sqrt(r.q[0] * r.q[0] + r.q[1] * r.q[1] + r.q[2] * r.q[2] + r.q[3] * r.q[3]);
    const auto body = [&] { return str("body ", r.gid, " (row ", b, ")"); };
    fail_if(r.gid < 0 || r.gid >= (std::int64_t{1} << 47), f,
            [&] { return body() + ": global id out of range"; });
    fail_if(r.tmpl < 0 || static_cast<std::size_t>(r.tmpl) >= templates, f,
            [&] { return str(body(), ": template ", r.tmpl, " of ", templates); });
    fail_if(r.material < 0 || static_cast<std::size_t>(r.material) >= materials, f, [&] {
      return str(body(), ": material ", r.material, " of ", materials, " in the config");
    });
    fail_if(!(r.mass > 0.0) || !(r.scale > 0.0) || !(std::fabs(qn - 1.0) < 1e-6) ||
                !std::isfinite(r.x[0] + r.x[1] + r.x[2]) || r.dof > core::kFixAll,
            f, [&] {
              return body() +
                     ": mass, scale, orientation, position or fixed-dof flags are not valid";
            });
  }
  return bodies;
}

core::RebuildReference read_reference(const CheckpointFile& f,
                                      const std::vector<std::int64_t>& gids,
                                      const std::vector<par::BodyRecord>& bodies,
                                      const std::vector<core::ClumpTemplate>& templates) {
  const Group g(f, "pebble_reference", "key", 1);
  core::RebuildReference ref;
  ref.key = g.i64("key");
  const auto x = g.d("x", 3);
  std::int64_t pebbles = 0;
  for (const par::BodyRecord& b : bodies) pebbles += templates[b.tmpl].size();
  fail_if(g.n != pebbles, f,
          str("/pebble_reference has ", g.n, " pebbles, the bodies have ", pebbles));
  fail_if(!strictly_increasing(ref.key), f, "/pebble_reference/key is not sorted");
  ref.x.reserve(ref.key.size());
  for (std::int64_t i = 0; i < g.n; ++i) {
    fail_if(!contains(gids, ref.key[i] >> 16), f,
            [&] { return str("/pebble_reference: pebble key ", ref.key[i], " of no body"); });
    ref.x.push_back(Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]));
  }
  return ref;
}

std::vector<core::KeyedHistory> read_contacts(const CheckpointFile& f,
                                              const std::vector<std::int64_t>& gids) {
  const Group g(f, "contacts", "key1", 1);
  const auto key1 = g.i64("key1"), key2 = g.i64("key2");
  const auto fs_ = g.d("fs", 3), fn = g.d("fn", 1);
  const auto flags = g.u8("flags");
  std::vector<core::KeyedHistory> out;
  out.reserve(g.n);
  for (std::int64_t k = 0; k < g.n; ++k) {
    fail_if(!(key1[k] < key2[k]) || !contains(gids, key1[k] >> 16) ||
                !contains(gids, key2[k] >> 16) ||
                (k > 0 && !(std::pair(key1[k - 1], key2[k - 1]) < std::pair(key1[k], key2[k]))),
            f, [&] { return str("/contacts row ", k, ": keys out of order or of no body"); });
    ContactRecord r{
        key1[k], key2[k], {fs_[3 * k], fs_[3 * k + 1], fs_[3 * k + 2]}, fn[k], flags[k]};
    out.push_back(from_record(r));
  }
  return out;
}

std::vector<core::KeyedWallHistory> read_wall_contacts(const CheckpointFile& f,
                                                       const std::vector<std::int64_t>& gids,
                                                       std::size_t walls) {
  constexpr int kT = core::kMaxWallTouches;
  const Group g(f, "wall_contacts", "pebble_key", 1);
  const auto key = g.i64("pebble_key");
  const auto wall = g.i32("wall");
  const auto n_touch = g.u8("n_touch");
  const auto fs_ = g.d("fs", 3 * kT), fn = g.d("fn", kT), normal = g.d("normal", 3 * kT);
  const auto flags = g.u8("flags", kT);
  std::vector<core::KeyedWallHistory> out;
  out.reserve(g.n);
  for (std::int64_t k = 0; k < g.n; ++k) {
    fail_if(!contains(gids, key[k] >> 16) || wall[k] < 0 ||
                static_cast<std::size_t>(wall[k]) >= walls || n_touch[k] > kT,
            f, [&] {
              return str("/wall_contacts row ", k, ": pebble of no body, wall ", wall[k], " of ",
                         walls, " or ", int(n_touch[k]), " touches");
            });
    WallContactRecord r{};
    r.pebble_key = key[k], r.wall = wall[k], r.n_touch = n_touch[k];
    for (int t = 0; t < kT; ++t) {
      for (int c = 0; c < 3; ++c) {
        r.fs[t][c] = fs_[3 * kT * k + 3 * t + c];
        r.normal[t][c] = normal[3 * kT * k + 3 * t + c];
      }
      r.fn[t] = fn[kT * k + t];
      r.flags[t] = flags[kT * k + t];
    }
    out.push_back(from_record(r));
  }
  return out;
}

std::vector<core::Bond> read_bonds(const CheckpointFile& f, const std::vector<std::int64_t>& gids,
                                   std::size_t models) {
  const Group g(f, "bonds", "key1", 1);
  const auto key1 = g.i64("key1"), key2 = g.i64("key2");
  const auto model = g.i32("model");
  const auto state = g.u8("state");
  const auto fs_ = g.d("fs", 3), mb = g.d("mb", 3), normal = g.d("normal", 3);
  const auto fn = g.d("fn", 1), mt = g.d("mt", 1);
  std::vector<core::Bond> out;
  out.reserve(g.n);
  for (std::int64_t k = 0; k < g.n; ++k) {
    fail_if(!(key1[k] < key2[k]) || !contains(gids, key1[k] >> 16) ||
                !contains(gids, key2[k] >> 16) || model[k] < 0 ||
                static_cast<std::size_t>(model[k]) >= models || state[k] < 1 || state[k] > 3,
            f, [&] {
              return str("/bonds row ", k, ": keys of no body, model ", model[k], " of ", models,
                         " or state ", int(state[k]));
            });
    BondRecord r{key1[k], key2[k], model[k], state[k], {}, {}, {}, fn[k], mt[k]};
    for (int c = 0; c < 3; ++c)
      r.fs[c] = fs_[3 * k + c], r.mb[c] = mb[3 * k + c], r.normal[c] = normal[3 * k + c];
    out.push_back(from_record(r));
  }
  return out;
}

std::vector<core::BondBreak> read_breaks(const CheckpointFile& f) {
  const Group g(f, "bond_breaks", "time", 1);
  const auto time = g.d("time", 1), sigma = g.d("sigma", 1), tau = g.d("tau", 1);
  const auto point = g.d("point", 3);
  const auto key1 = g.i64("key1"), key2 = g.i64("key2");
  const auto mode = g.u8("mode");
  std::vector<core::BondBreak> out;
  for (std::int64_t k = 0; k < g.n; ++k)
    out.push_back(from_record(BondBreakRecord{time[k],
                                              key1[k],
                                              key2[k],
                                              mode[k],
                                              sigma[k],
                                              tau[k],
                                              {point[3 * k], point[3 * k + 1], point[3 * k + 2]}}));
  return out;
}

std::vector<core::ClumpTemplate> read_templates(const CheckpointFile& f,
                                                const std::vector<core::ClumpTemplate>& built) {
  const std::vector<std::string> names = f.lines_attribute("/templates", "names");
  std::vector<std::string> built_names;
  for (const core::ClumpTemplate& t : built) built_names.push_back(t.name);
  fail_if(names != built_names, f,
          str("holds templates ", list(names), ", the config makes ", list(built_names)));
  const auto n = static_cast<std::int64_t>(names.size());
  const auto first = f.int64s("templates/pebble_first", 1, n + 1);
  fail_if(first.front() != 0 || !std::is_sorted(first.begin(), first.end()), f,
          "/templates/pebble_first is not increasing from 0");
  const auto pos = f.doubles("templates/pebble_pos", 3, first.back());
  const auto radius = f.doubles("templates/pebble_radius", 1, first.back());
  const auto volume = f.doubles("templates/volume", 1, n);
  const auto inertia = f.doubles("templates/inertia", 3, n);
  const auto bounding = f.doubles("templates/bounding_radius", 1, n);
  std::vector<core::ClumpTemplate> out;
  for (std::int64_t t = 0; t < n; ++t) {
    core::ClumpTemplate c;
    c.name = names[t];
    for (std::int64_t k = first[t]; k < first[t + 1]; ++k) {
      c.pebble_pos.push_back(Vec3(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]));
      c.pebble_radius.push_back(radius[k]);
    }
    fail_if(c.pebble_pos.empty() || first[t + 1] - first[t] > (1 << 16), f,
            str("template ", c.name, " has ", first[t + 1] - first[t], " pebbles"));
    c.volume = volume[t];
    c.inertia = Vec3(inertia[3 * t], inertia[3 * t + 1], inertia[3 * t + 2]);
    c.bounding_radius = bounding[t];
    out.push_back(std::move(c));
  }
  return out;
}

void read_walls(const CheckpointFile& f, std::vector<core::Wall>& walls) {
  const std::vector<std::string> names = f.lines_attribute("/walls", "names");
  std::vector<std::string> built;
  for (const core::Wall& w : walls) built.push_back(w.name);
  fail_if(names != built, f, str("holds walls ", list(names), ", the config has ", list(built)));
  const auto n = static_cast<std::int64_t>(names.size());
  const auto origin = f.doubles("walls/origin", 3, n), velocity = f.doubles("walls/velocity", 3, n);
  const auto origin_rb = f.doubles("walls/origin_at_rebuild", 3, n);
  const auto force = f.doubles("walls/force", 3, n), torque = f.doubles("walls/torque", 3, n);
  const auto radius = f.doubles("walls/radius", 1, n);
  const auto radial = f.doubles("walls/radial_velocity", 1, n);
  const auto radius_rb = f.doubles("walls/radius_at_rebuild", 1, n);
  const auto stiffness = f.doubles("walls/contact_stiffness", 1, n);
  const auto normal_force = f.doubles("walls/normal_force", 1, n);
  auto v3 = [](const std::vector<double>& v, std::int64_t k) {
    return Vec3(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
  };
  for (std::int64_t k = 0; k < n; ++k) {
    core::Wall& w = walls[k];
    w.origin = v3(origin, k), w.velocity = v3(velocity, k);
    w.origin_at_rebuild = v3(origin_rb, k);
    w.force = v3(force, k), w.torque = v3(torque, k);
    w.radius = radius[k], w.radial_velocity = radial[k], w.radius_at_rebuild = radius_rb[k];
    w.contact_stiffness = stiffness[k];
    w.normal_force = normal_force[k];
  }
}

core::Measures measures_from_row(const double* m) {
  core::Measures r;
  r.bodies = static_cast<std::int64_t>(m[0]), r.contacts = static_cast<std::int64_t>(m[1]);
  r.wall_contacts = static_cast<std::int64_t>(m[2]);
  r.candidate_pairs = static_cast<std::int64_t>(m[3]);
  r.kinetic_energy = m[4], r.mean_unbalanced_force = m[5], r.mean_contact_force = m[6];
  r.max_contact_force = m[7], r.unbalanced_ratio = m[8], r.coordination = m[9];
  r.max_speed = m[10], r.imbalance = m[11];
  return r;
}

CaseProgress read_progress(const CheckpointFile& f) {
  CaseProgress p;
  p.case_name = f.string_attribute("/", "case_name");
  p.config_hash = f.string_attribute("/", "config_hash");
  p.stage = f.int_attribute("/case", "stage");
  p.stage_name = f.string_attribute("/case", "stage_name");
  p.stage_steps = f.int_attribute("/case", "stage_steps");
  p.stage_time = f.double_attribute("/case", "stage_time");
  p.stage_wall_seconds = f.double_attribute("/case", "stage_wall_seconds");
  if (f.has("case/stage_rest_mark")) p.stage_rest_mark = f.doubles("case/stage_rest_mark", 4, 1);
  p.wall_seconds = f.double_attribute("/case", "wall_seconds");
  p.jobs = f.int_attribute("/case", "jobs");
  const auto names = f.lines_attribute("/case", "completed_names");
  const auto reasons = f.lines_attribute("/case", "completed_end_reasons");
  const auto s = static_cast<std::int64_t>(names.size());
  fail_if(reasons.size() != names.size(), f, "/case: completed stage names and reasons differ");
  const auto steps = f.int64s("case/completed_steps", 1, s);
  const auto time = f.doubles("case/completed_time", 1, s);
  const auto wall = f.doubles("case/completed_wall_seconds", 1, s);
  const auto measures = f.doubles("case/completed_measures", 12, s);
  // Written since 2026-12-17; an older checkpoint's stages have no recorded rms speed.
  const auto rms_speed = f.has("case/completed_rms_speed")
                             ? f.doubles("case/completed_rms_speed", 1, s)
                             : std::vector<double>(s, std::numeric_limits<double>::quiet_NaN());
  for (std::int64_t k = 0; k < s; ++k) {
    p.completed.push_back(
        {names[k], reasons[k], steps[k], time[k], wall[k], measures_from_row(&measures[12 * k])});
    p.completed.back().final.rms_speed = rms_speed[k];
  }
  p.selection_names = f.lines_attribute("/case", "selection_names");
  const auto nsel = static_cast<std::int64_t>(p.selection_names.size());
  const auto first = f.int64s("case/selection_first", 1, nsel + 1);
  fail_if(first.front() != 0 || !std::is_sorted(first.begin(), first.end()), f,
          "/case/selection_first is not increasing from 0");
  const auto gids = f.int64s("case/selection_gid", 1, first.back());
  for (std::int64_t k = 0; k < nsel; ++k)
    p.selection_gids.emplace_back(gids.begin() + first[k], gids.begin() + first[k + 1]);
  p.report_events = f.string_attribute("/case", "report_events");
  const std::int64_t cols = f.int_attribute("/case", "report_columns");
  fail_if(cols < 0, f, "/case attribute report_columns is negative");
  const auto values = f.doubles("case/report_rows", std::max<std::int64_t>(cols, 1), -1);
  fail_if(cols == 0 && !values.empty(), f, "/case/report_rows holds rows of 0 columns");
  for (std::size_t k = 0; cols > 0 && k < values.size(); k += cols)
    p.report_rows.emplace_back(values.begin() + k, values.begin() + k + cols);
  if (f.has("case/report_reference")) p.report_reference = f.doubles("case/report_reference", 8, -1);
  if (f.has("case/travel_from")) p.travel_from = f.doubles("case/travel_from", 4, -1);
  const auto files = f.lines_attribute("/case", "snapshot_files");
  const auto n_snap = static_cast<std::int64_t>(files.size());
  const auto snap_step = f.int64s("case/snapshot_step", 1, n_snap);
  const auto snap_time = f.doubles("case/snapshot_time", 1, n_snap);
  for (std::int64_t k = 0; k < n_snap; ++k)
    p.snapshots.push_back({static_cast<long>(snap_step[k]), snap_time[k], files[k]});
  return p;
}

}  // namespace

CaseProgress read_checkpoint(const fs::path& file, const CheckpointExpectation& expect,
                             core::State& state, core::RebuildReference& reference,
                             std::vector<std::string>& warnings) {
  const CheckpointFile f(file);
  CaseProgress progress = read_progress(f);
  fail_if(progress.case_name != expect.case_name, f,
          str("written by case '", progress.case_name, "', this config is case '", expect.case_name,
              "'"));
  if (progress.config_hash != expect.config_hash) {
    const std::string what = str("written with config hash ", progress.config_hash,
                                 ", the config and --set values now hash to ", expect.config_hash);
    fail_if(!expect.allow_config_change, f,
            what +
                "; restart with the config it was written with, or pass "
                "--allow-config-change to continue anyway (not bit for bit)");
    warnings.push_back(str(f.where(), ": ", what, " (allowed by --allow-config-change)"));
  }
  const auto stages = static_cast<std::int64_t>(expect.stage_names.size());
  fail_if(
      progress.stage < 0 || progress.stage > stages ||
          (progress.stage < stages && progress.stage_name != expect.stage_names[progress.stage]),
      f,
      str("is at stage ", progress.stage, " '", progress.stage_name, "'; the config has ", stages,
          " stages ", list(expect.stage_names)));

  // Everything is read and checked before the state changes.
  std::vector<core::ClumpTemplate> templates = read_templates(f, state.templates);
  const std::vector<par::BodyRecord> bodies =
      read_bodies(f, templates.size(), state.materials.size());
  std::vector<std::int64_t> gids;
  for (const par::BodyRecord& b : bodies) gids.push_back(b.gid);
  core::RebuildReference ref = read_reference(f, gids, bodies, templates);
  std::vector<core::KeyedHistory> contacts = read_contacts(f, gids);
  std::vector<core::KeyedWallHistory> wall_contacts =
      read_wall_contacts(f, gids, state.walls.size());
  std::vector<core::Bond> bonds = read_bonds(f, gids, state.bond_models.size());
  std::vector<core::BondBreak> breaks = read_breaks(f);
  std::vector<core::Wall> walls = state.walls;
  read_walls(f, walls);
  const std::int64_t step = f.int_attribute("/", "step");
  const double time = f.double_attribute("/", "time"), dt = f.double_attribute("/", "dt");
  const double dt_prev = f.double_attribute("/", "dt_prev");
  const double dt_critical = f.double_attribute("/", "dt_critical");
  const std::int64_t rebuilds = f.int_attribute("/", "rebuilds");
  fail_if(
      step < 0 || !(dt > 0.0) || !(dt_prev > 0.0) || !std::isfinite(time), f,
      str("step ", step, ", dt ", dt, ", dt_prev ", dt_prev, ", time ", time, " are not valid"));

  state.templates = std::move(templates);
  core::BodyStore& bd = state.bodies;
  bd.resize(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) par::unpack_body(bd, b, bodies[b]);
  bd.n_owned = bd.size();
  state.pebbles = {};
  state.pairs = {};
  state.wall_contacts = {};
  state.carried_histories = std::move(contacts);
  state.carried_wall_histories = std::move(wall_contacts);
  state.bonds = {};
  state.bonds.bonds = std::move(bonds);
  state.bond_breaks = expect.keep_bond_breaks ? std::move(breaks) : std::vector<core::BondBreak>{};
  state.walls = std::move(walls);
  state.step = step;
  state.time = time;
  state.dt = dt;
  state.dt_prev = dt_prev;
  state.dt_critical = dt_critical;
  state.rebuilds = rebuilds;
  state.force_rebuild = false;
  reference = std::move(ref);
  return progress;
}

std::string describe_checkpoint(const fs::path& file) {
  const CheckpointFile f(file, /*allow_incomplete=*/true);
  std::ostringstream out;
  out << f.where() << " (" << fs::file_size(file) << " bytes)\n";
  out << "  format " << kCheckpointFormat << ", schema " << kCheckpointSchema << ", "
      << (f.complete() ? "complete" : "INCOMPLETE (cannot be restarted)") << ", written by dem "
      << f.string_attribute("/", "code_version") << " on " << f.int_attribute("/", "ranks")
      << " rank(s)\n";
  out << "  case " << f.string_attribute("/", "case_name") << ", config hash "
      << f.string_attribute("/", "config_hash") << "\n";
  out << "  step " << f.int_attribute("/", "step") << ", time " << f.double_attribute("/", "time")
      << " s, dt " << f.double_attribute("/", "dt") << " s, rebuilds "
      << f.int_attribute("/", "rebuilds") << "\n";
  if (f.has("case")) {
    const CaseProgress p = read_progress(f);
    out << "  stage " << p.stage << " '" << p.stage_name << "': " << p.stage_steps
        << " steps done (" << p.stage_time << " s simulated); " << p.completed.size()
        << " stage(s) finished; " << p.jobs << " job(s), " << p.wall_seconds << " s wall so far; "
        << p.snapshots.size() << " snapshot(s)\n";
  }
  out << "  datasets:\n";
  for (const CheckpointFile::DatasetInfo& d : f.datasets()) {
    out << "    " << d.path << "  ";
    for (std::size_t k = 0; k < d.shape.size(); ++k) out << (k ? "×" : "") << d.shape[k];
    out << "  " << d.type << "\n";
  }
  return out.str();
}

}  // namespace dem::io
