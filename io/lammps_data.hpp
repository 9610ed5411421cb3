// Reader of LAMMPS data files with atom_style sphere (LIGGGHTS: granular), the format of the
// settled beds that the benchmarks share with the peer codes (bench/peers/data/bed_*.data.gz).
//
// Format read (LAMMPS "read_data" manual):
//   line 1            title, ignored
//   header            "N atoms", "T atom types", "xlo xhi", "ylo yhi", "zlo zhi"; other counts
//                     ("0 bonds", ...) must be zero; a tilt line "xy xz yz" must be all zero
//   Atoms [# sphere]  id type diameter density x y z [ix iy iz]   (image flags are ignored)
//   Velocities        id vx vy vz wx wy wz                          (optional; zero when absent)
//   Molecules         id molecule-id   (optional, fix property/atom mol; 0 when absent)
//   Masses is skipped; any other section is an InputError.
// '#' starts a comment anywhere. Files ending in ".gz" (or starting with the gzip magic) are
// decompressed transparently through zlib.
//
// Records keep the file order of the Atoms section (not sorted by id); ids are unique.
// Every problem throws core::InputError "path:line: what was found, what is allowed".
// Units are whatever the file uses; the beds are SI (m, kg/m^3, m/s, rad/s).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace dem::io {

struct SphereRecord {
  std::int64_t id = 0;
  int type = 1;
  double diameter = 0.0;
  double density = 0.0;
  core::Vec3 x = core::Vec3::Zero();
  core::Vec3 v = core::Vec3::Zero();
  core::Vec3 omega = core::Vec3::Zero();
  std::int64_t molecule = 0;  // 0: none
};

struct LammpsData {
  std::vector<SphereRecord> spheres;
  core::Vec3 box_lo = core::Vec3::Zero();
  core::Vec3 box_hi = core::Vec3::Zero();
};

// Reads the whole file (plain or gzip). Throws core::InputError on any malformed input.
LammpsData read_lammps_data(const std::string& path);

}  // namespace dem::io
