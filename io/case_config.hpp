// The parsed, validated case configuration (the TOML schema of docs/CONFIG.md), in SI units.
// Produced by read_case_config(); every value here has passed its range check, so the case
// builder only turns it into a State.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/geogrid.hpp"
#include "core/material.hpp"
#include "core/packing.hpp"
#include "core/parallel_bond.hpp"
#include "core/packing.hpp"
#include "core/servo.hpp"
#include "core/types.hpp"
#include "core/work_model.hpp"

namespace dem::io {

struct WallConfig {
  std::string name;
  std::string type;  // plane | cylinder | mesh
  std::string material;
  core::Vec3 point = core::Vec3::Zero();   // plane point / cylinder axis point / mesh translation
  core::Vec3 normal = core::Vec3::UnitZ(); // plane normal / cylinder axis
  double radius = 0.0;
  double axial_lo = -std::numeric_limits<double>::infinity();  // cylinder: open ends
  double axial_hi = std::numeric_limits<double>::infinity();
  bool inside = true;
  std::string mesh_file;  // resolved path
  double mesh_scale = 1.0;
  bool require_closed = false;
  bool one_sided = false;  // mesh: only the side the triangle normals point to
  core::Vec3 velocity = core::Vec3::Zero();
  double radial_velocity = 0.0;
  bool active = true;  // an inactive wall touches nothing (stages switch it: a temporary wall)
  std::string where;  // FILE:LINE of the [[walls]] entry, for messages of the case builder
};

// A clump template (docs/CONFIG.md [[templates]]): pebbles given, or bubble-packed into a mesh
// file or into a generated angular particle; mass properties from the mesh or the pebble union.
struct TemplateConfig {
  std::string name;
  std::string source;  // pebbles | mesh | angular
  std::vector<core::Vec3> pebble_pos;  // source = pebbles (template units)
  std::vector<double> pebble_radius;
  std::string mesh_file;  // source = mesh (resolved path)
  double mesh_scale = 1.0;
  // source = angular: generator parameters (core/particle_shape.hpp)
  double elongation = 1.4, flatness = 1.3, cut_depth = 0.25;
  int facets = 14, subdivisions = 3;
  std::uint64_t shape_seed = 1;
  // bubble pack (mesh, angular)
  double distance_deg = 150.0, ratio = 0.3;
  int max_pebbles = 0;
  std::string mass_from;  // mesh | pebbles | given
  double given_volume = 0.0;  // mass_from = given: V and principal I (unit density); the pebbles
  core::Vec3 given_inertia = core::Vec3::Zero();  // are then in the principal frame already
  bool density_scaling = false;  // mass_from = pebbles: scale to the mesh volume's mass
  std::string where;
};

// Spheres turned into clumps (MODELS.md c; the paper's replacement): each sphere becomes a clump
// of the template, centred on it, at a random orientation (counter-based: rank-independent),
// scaled to the sphere's volume or to its radius as bounding radius.
struct ClumpReplacement {
  std::string template_name;  // empty: none
  std::string match = "volume";  // volume | bounding_radius
  std::uint64_t seed = 1;
  std::vector<std::string> of;  // a stage's replacement: only the spheres of these groups (all: empty)
};

struct BodyGroupConfig {
  std::string name;  // optional; [[groups]] select bodies of named groups
  std::string type;  // lattice | random | file | geogrid
  std::string material;
  core::BoxRegion region{};
  double radius = 0.0, radius_min = 0.0, radius_max = 0.0;
  double spacing = 0.0, jitter = 0.0;
  core::CylinderBound inside;  // lattice, random: only spheres inside this cylinder wall
  std::int64_t count = -1;
  std::string file;  // LAMMPS data file (type = file)
  std::string molecules;  // type = file: template of the clumps its Molecules section defines
  std::uint64_t seed = 1;
  core::Vec3 velocity = core::Vec3::Zero();
  double velocity_spread = 0.0;  // each component + uniform(-spread, spread), m/s
  std::uint8_t fixed_dofs = 0;
  ClumpReplacement clump;  // generate clumps in place of the spheres
  core::GeogridSpec geogrid;  // type = geogrid (region and radius come from the keys above)
  // Parallel bonds: a geogrid bonds its members' neighbour pairs; any other group, when
  // bond_model is set, bonds the pebble pairs of its bodies whose gap is at most bond_gap.
  std::string bond_model;
  double bond_gap = 0.0;
  // Index of the stage at whose start the group enters the run (a layer of an undercompaction
  // fill, a geogrid sheet); < 0: present from the start.
  int insert_stage = -1;
  std::string insert_stage_name;  // as given, resolved once the stages are read
  std::string where;  // FILE:LINE of the [[bodies]] entry
};

// Bonds given explicitly: pebble pairs (body gid, pebble index) bonded with a model.
struct ExplicitBonds {
  std::string model;
  std::vector<std::array<std::int64_t, 4>> pairs;  // gid_a, pebble_a, gid_b, pebble_b
  std::string where;
};

// A named set of bodies: those of the listed [[bodies]] groups (all when empty) whose initial
// centre lies in the region (anywhere when absent). Stages fix or move them; the series reports
// their resultant force and mean position.
struct SelectionConfig {
  std::string name;
  std::vector<std::string> of;
  std::optional<core::BoxRegion> region;
  std::string where;
};

// A stage's action on a selection: prescribe velocity components (fix), or release them.
struct SelectionAction {
  std::uint8_t fixed_dofs = 0;
  core::Vec3 velocity = core::Vec3::Zero();
  core::Vec3 spin = core::Vec3::Zero();
};

// What the run reports from its selections at the end (summary.json; a curve and a plot).
struct ReportConfig {
  std::string kind;  // "" | tensile | cantilever | triaxial
  std::string direction;                  // tensile: a label, e.g. MD or XMD
  std::string clamp_lo, clamp_hi;         // tensile: the two clamp selections
  int axis = 0;                           // tensile: pulling axis
  double width = 0.0;                     // tensile: specimen width (m), for force per width
  std::string tip;                        // cantilever: the free-end selection
  // triaxial: the platens (plane walls), the confining cylinder, and the stages of loading,
  // unloading and (optional) reloading by their index in stages.
  std::string top, bottom, cylinder;
  int load_stage = -1, unload_stage = -1, reload_stage = -1;
  // direct_shear: split boxes (the sliding lower half, the fixed upper half, the servo platen)
  // sheared in one stage; L across the slide, B along it (area L (B - d), paper eqs 5-6); the
  // residual is the mean from residual_from (m) of slide on; the smoothed peak the largest mean
  // over peak_window (m) of slide; contact fabric (MODELS.md f) in a region at given slides of the
  // lower half fabric_wall.
  struct ShearBox {
    std::string lower, upper, platen;
  };
  std::vector<ShearBox> boxes;
  int shear_stage = -1;
  double length = 0.0, width_along = 0.0, residual_from = 0.0, peak_window = 1e-3;
  std::string fabric_wall;
  std::optional<core::BoxRegion> fabric_region;
  std::vector<double> fabric_at;  // m, increasing
  // footing: the footing wall loaded in load_stage over `area`, the soil selection whose
  // rotations are classed, the geogrid layer selections (top first), the pressures (Pa) at which
  // the settlement is reported.
  std::string footing, soil;
  double footing_area = 0.0;
  std::vector<std::string> geogrid_layers;
  std::vector<double> settlement_pressures{1e6, 2e6, 4e6, 5e6, 6e6};
};

struct StageConfig {
  std::string name;
  std::int64_t max_steps = -1;     // < 0: unlimited
  double max_time = -1.0;          // simulated seconds in this stage; < 0: unlimited
  double stop_ratio = -1.0;        // unbalanced-force ratio tolerance; < 0: not used
  double stop_speed = -1.0;        // m/s: rms speed of the free bodies; < 0: not used
  std::int64_t min_steps = 0;
  double min_time = 0.0;  // s of stage time before the ratio, speed and rest checks
  std::int64_t check_interval = 10;  // steps between ratio checks
  std::optional<double> local_damping;
  std::optional<core::Vec3> gravity;
  bool quench = false;  // velocities zeroed after every step (core::State::quench)
  // End reasons that end the whole run with this stage (later stages are not run): a
  // maintained-load test stops at the first load the bed cannot hold ("max_time").
  std::vector<std::string> end_run_on;
  std::map<std::string, std::map<std::string, double>> material_overrides;  // name -> key -> value
  std::map<std::string, core::Vec3> wall_velocities;
  std::map<std::string, double> wall_ramps;  // s: the velocity rises as 1/2 (1 - cos(pi t / T))
  std::map<std::string, core::WallServo> wall_servos;  // wall indices resolved
  std::map<std::string, bool> wall_active;  // switched as the stage begins; stays so after it
  // Mesh walls put down as the stage begins: their lowest point this gap (m) above the highest
  // pebble under them in plan (a footing set on the surface instead of lowered from far above).
  std::map<std::string, double> wall_place_above;
  // Ends the stage when the normal stress Fn / area on this wall reaches stress (Pa): a footing
  // loaded to a pressure. Checked every check_interval steps; wall < 0: not used.
  int stop_wall = -1;
  double stop_stress = 0.0, stop_area = 0.0;
  // Ends the stage when this wall's reference point is stop_travel (m) or more from where it was
  // as the stage began: a footing plunging under a held load. stop_travel_wall < 0: not used.
  int stop_travel_wall = -1;
  double stop_travel = 0.0;
  int stop_travel_since = -1;  // the stage as which began the travel counts (-1: this one)
  // Ends the stage when this wall's reference point moved less than rest_distance (m) over a
  // window of rest_time (s) of stage time (windows [k T, (k + 1) T)): a footing come to rest
  // under a held load, the plate load test's settlement rate. rest_wall < 0: not used.
  int rest_wall = -1;
  double rest_distance = 0.0, rest_time = 0.0;
  std::map<std::string, SelectionAction> selection_actions;
  bool timed = false;  // a benchmark segment: its steps and seconds go to summary.json
  ClumpReplacement replace;  // at the start of the stage, every sphere becomes a clump
};

struct OutputConfig {
  std::int64_t series_interval = 100;
  std::int64_t snapshot_interval = 0;  // 0: only the final snapshot
  double progress_seconds = 5.0;
  bool snapshots = true;
  // Checkpoints (docs/CONFIG.md [output]); signals and --walltime always write one.
  std::int64_t checkpoint_interval = 0;  // steps; 0: off
  double checkpoint_seconds = 0.0;       // wall seconds between checkpoints; 0: off
  bool checkpoint_at_stage_end = true;
  std::int64_t checkpoint_keep = 2;      // complete checkpoints kept
};

struct DecompositionConfig {
  std::string method = "metis";  // metis | slabs (forced, equivalence tests) | bricks (baseline)
  int slab_axis = 2;             // 0 x, 1 y, 2 z
  // What a re-partition balances: "work" (the item costs below, core/work_model.hpp) or
  // "pebbles" (owned pebbles, the model before 2026-12-24).
  std::string balance = "work";
  core::WorkModel cost = core::WorkModel::measured();
  double rebalance_threshold = 1.2;  // max/mean modelled work that triggers a re-partition; 0 off
  // max/mean work seconds per rank over a window that triggers one with shares moved half-way
  // toward the measured speeds (parallel/mpi_halo.hpp RebalancePolicy); 0 off. Off by default: it
  // suits ranks of unequal speed, not work whose cost per pebble varies in space (docs/CONFIG.md)
  double time_rebalance_threshold = 0.0;
  double time_rebalance_window = 1.0;  // work seconds (mean over ranks) a measurement spans
};

struct CaseConfig {
  std::string file;  // the config path as given
  std::string name;
  // Hash of the config with the --set values applied, [output] left out; a checkpoint records it
  // and a restart with another refuses (io/checkpoint.hpp).
  std::string config_hash;
  std::uint64_t seed = 1;
  bool dt_auto = true;
  double dt = 0.0;
  std::string dt_where;  // FILE:LINE:COL (or --set) of numerics.dt
  double dt_safety = 0.5;
  bool allow_dt_above_critical = false;
  double skin = 0.0;
  bool sphere_orientation = true;  // integrate the orientation of single spheres
  core::Vec3 gravity = core::Vec3(0, 0, -9.81);
  std::vector<core::Material> materials;
  std::vector<core::PairOverride> pairs;
  std::vector<WallConfig> walls;
  std::vector<TemplateConfig> templates;
  std::vector<core::BondModel> bond_models;
  std::vector<BodyGroupConfig> bodies;
  std::vector<ExplicitBonds> bonds;
  std::vector<SelectionConfig> selections;
  std::vector<StageConfig> stages;
  ReportConfig report;
  OutputConfig output;
  DecompositionConfig decomposition;
};

// Reads and validates a case file; overrides are "dotted.key=toml_value" from --set.
// Throws core::InputError naming file:line, the key, the value and what is allowed.
CaseConfig read_case_config(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace dem::io
