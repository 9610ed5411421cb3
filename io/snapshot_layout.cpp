#include "io/snapshot_layout.hpp"

namespace dem::io::snapshot {
namespace {

using h5::Type;

constexpr std::array<FieldLayout, 6> kPebbleFields = {
    {{"position", 3, Type::kFloat64, false},
     {"radius", 1, Type::kFloat64, false},
     {"velocity", 3, Type::kFloat64, false},
     {"angular_velocity", 3, Type::kFloat64, false},
     {"body_gid", 1, Type::kInt64, false},
     {"rotation_angle", 1, Type::kFloat64, true}}};
constexpr std::array<FieldLayout, 6> kContactFields = {{{"ends", 3, Type::kFloat64, false},
                                                        {"normal_force", 1, Type::kFloat64, false},
                                                        {"shear_force", 1, Type::kFloat64, false},
                                                        {"force", 3, Type::kFloat64, false},
                                                        {"point", 3, Type::kFloat64, false},
                                                        {"wall", 1, Type::kInt32, false}}};
constexpr std::array<FieldLayout, 5> kBondFields = {{{"ends", 3, Type::kFloat64, false},
                                                     {"normal_force", 1, Type::kFloat64, false},
                                                     {"axial_strain", 1, Type::kFloat64, false},
                                                     {"broken", 1, Type::kUint8, false},
                                                     {"state", 1, Type::kUint8, false}}};
constexpr std::array<FieldLayout, 3> kWallFields = {{{"corners", 3, Type::kFloat64, false},
                                                     {"wall", 1, Type::kInt32, false},
                                                     {"force", 3, Type::kFloat64, false}}};

const std::array<KindLayout, kKindCount> kKinds = {{
    {"pebbles", "", "Polyvertex", 1, kPebbleFields},
    {"contacts", "contacts", "Polyline", 2, kContactFields},
    {"bonds", "bonds", "Polyline", 2, kBondFields},
    {"walls", "walls", "Triangle", 3, kWallFields},
}};

template <typename T>
Column column(std::span<const T> values) {
  return {values.data(), values.size()};
}

}  // namespace

std::string KindLayout::path(const FieldLayout& field) const {
  return *group == '\0' ? std::string(field.name) : std::string(group) + '/' + field.name;
}

const KindLayout& kind_layout(int kind) { return kKinds.at(static_cast<std::size_t>(kind)); }

std::array<Column, kMaxFields> columns(const SnapshotFrame& frame, int kind) {
  const PebbleSnapshot& p = frame.pebbles;
  const ContactSnapshot& c = frame.contacts;
  const BondSnapshot& b = frame.bonds;
  const WallSnapshot& w = frame.walls;
  switch (static_cast<SnapshotKind>(kind)) {
    case SnapshotKind::kPebbles:
      return {column(p.position),         column(p.radius),   column(p.velocity),
              column(p.angular_velocity), column(p.body_gid), column(p.rotation_angle)};
    case SnapshotKind::kContacts:
      return {column(c.ends),  column(c.normal_force), column(c.shear_force),
              column(c.force), column(c.point),        column(c.wall)};
    case SnapshotKind::kBonds:
      return {column(b.ends),   column(b.normal_force), column(b.axial_strain),
              column(b.broken), column(b.state),        Column{}};
    case SnapshotKind::kWalls:
      return {column(w.corners), column(w.wall), column(w.force), Column{}, Column{}, Column{}};
  }
  return {};
}

}  // namespace dem::io::snapshot
