#include "core/body_store.hpp"

namespace dem::core {

namespace {
template <typename T>
void permute_one(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) out[i] = a[order[i]];
  a.swap(out);
}
}  // namespace

void BodyStore::resize(std::size_t n) {
  gid.resize(n);
  x.resize(n);
  q.resize(n, Quat::Identity());
  v.resize(n, Vec3::Zero());
  w.resize(n, Vec3::Zero());
  angmom.resize(n, Vec3::Zero());
  f.resize(n, Vec3::Zero());
  t.resize(n, Vec3::Zero());
  f_applied.resize(n, Vec3::Zero());
  t_applied.resize(n, Vec3::Zero());
  mass.resize(n);
  inertia.resize(n);
  scale.resize(n);
  tmpl.resize(n);
  material.resize(n);
  dof.resize(n, 0);
}

std::size_t BodyStore::append(Gid id, const Vec3& pos, double mass_, const Vec3& inertia_,
                              double scale_, int tmpl_, int material_) {
  const std::size_t i = size();
  resize(i + 1);
  gid[i] = id;
  x[i] = pos;
  mass[i] = mass_;
  inertia[i] = inertia_;
  scale[i] = scale_;
  tmpl[i] = tmpl_;
  material[i] = material_;
  return i;
}

std::size_t BodyStore::append_from(const BodyStore& o, std::size_t k) {
  const std::size_t i = size();
  resize(i + 1);
  gid[i] = o.gid[k], x[i] = o.x[k], q[i] = o.q[k], v[i] = o.v[k], w[i] = o.w[k];
  angmom[i] = o.angmom[k], f[i] = o.f[k], t[i] = o.t[k];
  f_applied[i] = o.f_applied[k], t_applied[i] = o.t_applied[k];
  mass[i] = o.mass[k], inertia[i] = o.inertia[k], scale[i] = o.scale[k];
  tmpl[i] = o.tmpl[k], material[i] = o.material[k], dof[i] = o.dof[k];
  return i;
}

void BodyStore::permute(const std::vector<std::size_t>& order) {
  permute_one(gid, order);
  permute_one(x, order);
  permute_one(q, order);
  permute_one(v, order);
  permute_one(w, order);
  permute_one(angmom, order);
  permute_one(f, order);
  permute_one(t, order);
  permute_one(f_applied, order);
  permute_one(t_applied, order);
  permute_one(mass, order);
  permute_one(inertia, order);
  permute_one(scale, order);
  permute_one(tmpl, order);
  permute_one(material, order);
  permute_one(dof, order);
}

}  // namespace dem::core
