#include "cases/snapshots.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace dem::cases {

void write_snapshot(RunContext& run) {
  if (!run.snapshots) return;
  const core::State& s = run.state;
  const core::PebbleStore& pb = s.pebbles;
  const std::size_t n = pb.n_owned;
  std::vector<std::int64_t> gid(n);
  std::vector<double> x(3 * n), r(n), v(3 * n), w(3 * n), angle(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int b = pb.body[i];
    gid[i] = s.bodies.gid[b];
    r[i] = pb.r[i];
    const core::Quat& q = s.bodies.q[b];
    angle[i] = 2.0 * std::acos(std::min(1.0, std::fabs(q.w()))) * 180.0 / M_PI;
    for (int c = 0; c < 3; ++c) {
      x[3 * i + c] = pb.x[i][c];
      v[3 * i + c] = s.bodies.v[b][c];
      w[3 * i + c] = s.bodies.w[b][c];
    }
  }
  run.snapshots->write({gid, x, r, v, w, angle}, s.step, s.time);
}

}  // namespace dem::cases
