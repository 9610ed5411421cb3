#include "parallel/body_record.hpp"

namespace dem::par {

using core::Vec3;

BodyRecord pack_body(const core::BodyStore& b, std::size_t i) {
  BodyRecord r{};
  r.gid = b.gid[i];
  for (int c = 0; c < 3; ++c) {
    r.x[c] = b.x[i][c];
    r.v[c] = b.v[i][c];
    r.w[c] = b.w[i][c];
    r.angmom[c] = b.angmom[i][c];
    r.inertia[c] = b.inertia[i][c];
    r.f_applied[c] = b.f_applied[i][c];
    r.t_applied[c] = b.t_applied[i][c];
  }
  r.q[0] = b.q[i].w(), r.q[1] = b.q[i].x(), r.q[2] = b.q[i].y(), r.q[3] = b.q[i].z();
  r.mass = b.mass[i];
  r.scale = b.scale[i];
  r.tmpl = b.tmpl[i];
  r.material = b.material[i];
  r.dof = b.dof[i];
  return r;
}

void unpack_body(core::BodyStore& b, std::size_t i, const BodyRecord& r) {
  b.gid[i] = r.gid;
  b.x[i] = Vec3(r.x[0], r.x[1], r.x[2]);
  b.v[i] = Vec3(r.v[0], r.v[1], r.v[2]);
  b.w[i] = Vec3(r.w[0], r.w[1], r.w[2]);
  b.angmom[i] = Vec3(r.angmom[0], r.angmom[1], r.angmom[2]);
  b.inertia[i] = Vec3(r.inertia[0], r.inertia[1], r.inertia[2]);
  b.f_applied[i] = Vec3(r.f_applied[0], r.f_applied[1], r.f_applied[2]);
  b.t_applied[i] = Vec3(r.t_applied[0], r.t_applied[1], r.t_applied[2]);
  b.q[i] = core::Quat(r.q[0], r.q[1], r.q[2], r.q[3]);
  b.f[i] = Vec3::Zero();
  b.t[i] = Vec3::Zero();
  b.mass[i] = r.mass;
  b.scale[i] = r.scale;
  b.tmpl[i] = r.tmpl;
  b.material[i] = r.material;
  b.dof[i] = r.dof;
}

}  // namespace dem::par
