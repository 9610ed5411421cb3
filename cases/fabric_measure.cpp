#include "cases/fabric_measure.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/fabric.hpp"

namespace dem::cases {

using nlohmann::json;

namespace {

constexpr int kValues = 9;  // key1, key2, normal (3), fn, ft (3)

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json principal(const core::TensorPrincipal& p) {
  return {{"invariant", number_or_null(p.invariant)},
          {"major", {number_or_null(p.major.x()), number_or_null(p.major.y()), number_or_null(p.major.z())}}};
}

}  // namespace

json measure_fabric(const core::State& s, const core::BoxRegion& region, core::Collectives& col) {
  const core::PebbleStore& pb = s.pebbles;
  const core::PairList& pl = s.pairs;
  std::vector<double> mine;
  const std::size_t n_csr = pl.first.empty() ? 0 : pl.first.size() - 1;
  for (std::size_t i = 0; i < n_csr; ++i) {
    if (static_cast<std::size_t>(pb.body[i]) >= s.bodies.n_owned) continue;  // counted once
    for (int p = pl.first[i]; p < pl.first[i + 1]; ++p) {
      if (!pl.touching[p]) continue;
      const int j = pl.partner[p];
      const core::Vec3 x = core::pair_contact(pb.x[i], pb.r[i], pb.x[j], pb.r[j]).point;
      if ((x.array() < region.lo.array()).any() || (x.array() > region.hi.array()).any()) continue;
      // Seen from pebble i (side 1): the normal from j to i, the force on i (the pair's force is
      // the one on j).
      const core::Vec3 n = (pb.x[i] - pb.x[j]).normalized();
      const core::Vec3 f = -pl.force[p];
      const double fn = f.dot(n);
      const core::Vec3 ft = f - fn * n;
      const double row[kValues] = {static_cast<double>(pb.key[i]), static_cast<double>(pb.key[j]),
                                   n.x(), n.y(), n.z(), fn, ft.x(), ft.y(), ft.z()};
      mine.insert(mine.end(), row, row + kValues);
    }
  }
  const std::vector<double> all = col.gather_all(mine);
  const std::size_t n = all.size() / kValues;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Keys are below 2^53 (gid << 16 | pebble), exact in a double.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::make_pair(all[a * kValues], all[a * kValues + 1]) <
           std::make_pair(all[b * kValues], all[b * kValues + 1]);
  });
  std::vector<core::FabricContact> contacts;
  double max_fn = 0.0;
  for (const std::size_t k : order) {
    const double* v = &all[k * kValues];
    contacts.push_back({core::Vec3(v[2], v[3], v[4]), v[5], core::Vec3(v[6], v[7], v[8])});
    max_fn = std::max(max_fn, v[5]);
  }
  const core::Fabric2D f = core::fabric_2d(contacts);
  const core::Fabric3D t = core::fabric_3d(contacts);
  json j;
  j["contacts"] = f.n;
  j["contacts_skipped"] = f.n_skipped;
  j["max_contact_force_N"] = max_fn;
  j["bin_centres_rad"] = f.bins.centre;
  j["E"] = f.bins.E;
  j["fn"] = f.bins.fn;
  j["ft"] = f.bins.ft;
  j["f0"] = number_or_null(f.f0);
  j["a_c"] = number_or_null(f.a_c), j["theta_c"] = number_or_null(f.theta_c);
  j["a_n"] = number_or_null(f.a_n), j["theta_n"] = number_or_null(f.theta_n);
  j["a_t"] = number_or_null(f.a_t), j["theta_t"] = number_or_null(f.theta_t);
  j["lsq"] = {{"a_c", number_or_null(f.lsq.a_c)}, {"theta_c", number_or_null(f.lsq.theta_c)},
              {"a_n", number_or_null(f.lsq.a_n)}, {"theta_n", number_or_null(f.lsq.theta_n)},
              {"a_t", number_or_null(f.lsq.a_t)}, {"theta_t", number_or_null(f.lsq.theta_t)}};
  j["a_c_tensor"] = number_or_null(f.a_c_tensor);
  j["theta_c_tensor"] = number_or_null(f.theta_c_tensor);
  j["fabric_3d"] = {{"fabric", principal(t.a_principal)},
                    {"normal_force", principal(t.a_n_principal)},
                    {"tangential_force", principal(t.a_t_principal)},
                    {"min_density_factor", number_or_null(t.min_density_factor)}};
  return j;
}

}  // namespace dem::cases
