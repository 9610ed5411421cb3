#include "core/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "core/errors.hpp"

namespace dem::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Raw moments about a reference point: volume, first moment, second moment (integral of p p^T).
struct Moments {
  double volume = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
};

// MODELS.md c.1: centroid c = first / V, C' = C - V c c^T, I = tr(C') 1 - C'.
MassProperties finish(const Moments& m, const Vec3& reference, std::string method) {
  MassProperties mp;
  mp.volume = m.volume;
  const Vec3 c = m.first / m.volume;
  mp.centroid = reference + c;
  const Mat3 cov = m.second - m.volume * (c * c.transpose());
  const Mat3 inertia = cov.trace() * Mat3::Identity() - cov;
  mp.inertia = 0.5 * (inertia + inertia.transpose());
  set_principal_frame(mp);
  mp.method = std::move(method);
  return mp;
}

// ---- sphere union: slices x = const --------------------------------------------------------

struct Sphere {
  Vec3 c;  // relative to the reference point
  double r;
};

// Area moments of a slice: integrals of 1, u, v, u^2, v^2, u v (u = y, v = z).
using SliceMoments = std::array<double, 6>;
// Volume moments: V, Sx, Sy, Sz, Sxx, Syy, Szz, Sxy, Sxz, Syz.
using VolumeMoments = std::array<double, 10>;

// Integrals of cos^p sin^q over [t0, t1] by the reduction formulas (Gradshteyn & Ryzhik 2.510).
struct ArcIntegrals {
  double j10, j20, j30, j40, j01, j02, j03, j04, j11, j21, j31;
};

ArcIntegrals arc_integrals(double t0, double t1) {
  const double c0 = std::cos(t0), s0 = std::sin(t0), c1 = std::cos(t1), s1 = std::sin(t1);
  ArcIntegrals j;
  const double dsc = s1 * c1 - s0 * c0;
  j.j10 = s1 - s0;
  j.j01 = c0 - c1;
  j.j20 = 0.5 * ((t1 - t0) + dsc);
  j.j02 = 0.5 * ((t1 - t0) - dsc);
  j.j30 = (s1 - s1 * s1 * s1 / 3.0) - (s0 - s0 * s0 * s0 / 3.0);
  j.j03 = (c0 - c0 * c0 * c0 / 3.0) - (c1 - c1 * c1 * c1 / 3.0);
  j.j40 = 0.25 * (c1 * c1 * c1 * s1 - c0 * c0 * c0 * s0) + 0.75 * j.j20;
  j.j04 = -0.25 * (s1 * s1 * s1 * c1 - s0 * s0 * s0 * c0) + 0.75 * j.j02;
  j.j11 = 0.5 * (s1 * s1 - s0 * s0);
  j.j21 = -(c1 * c1 * c1 - c0 * c0 * c0) / 3.0;
  j.j31 = -0.25 * (c1 * c1 * c1 * c1 - c0 * c0 * c0 * c0);
  return j;
}

// Green's theorem along the counter-clockwise arc [t0, t1] of the circle (a, b, rho):
// u = a + rho cos t, v = b + rho sin t; area = int u dv, Su = int u^2/2 dv, Sv = -int v^2/2 du,
// Suu = int u^3/3 dv, Svv = -int v^3/3 du, Suv = int u^2 v/2 dv.
void add_arc(double a, double b, double rho, double t0, double t1, SliceMoments& s) {
  const ArcIntegrals j = arc_integrals(t0, t1);
  const double r2 = rho * rho, r3 = r2 * rho;
  s[0] += a * rho * j.j10 + r2 * j.j20;
  s[1] += 0.5 * rho * (a * a * j.j10 + 2.0 * a * rho * j.j20 + r2 * j.j30);
  s[2] += 0.5 * rho * (b * b * j.j01 + 2.0 * b * rho * j.j02 + r2 * j.j03);
  s[3] += rho / 3.0 *
          (a * a * a * j.j10 + 3.0 * a * a * rho * j.j20 + 3.0 * a * r2 * j.j30 + r3 * j.j40);
  s[4] += rho / 3.0 *
          (b * b * b * j.j01 + 3.0 * b * b * rho * j.j02 + 3.0 * b * r2 * j.j03 + r3 * j.j04);
  s[5] += 0.5 * rho *
          (a * a * b * j.j10 + a * a * rho * j.j11 + 2.0 * a * b * rho * j.j20 +
           2.0 * a * r2 * j.j21 + b * r2 * j.j30 + r3 * j.j31);
}

void add_disk(double a, double b, double rho, SliceMoments& s) {
  const double area = kPi * rho * rho, q = 0.25 * rho * rho;
  s[0] += area;
  s[1] += area * a;
  s[2] += area * b;
  s[3] += area * (a * a + q);
  s[4] += area * (b * b + q);
  s[5] += area * a * b;
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, as in Numerical Recipes 4.6).
struct GaussRule {
  static constexpr int kN = 8;
  std::array<double, kN> x, w;
};

GaussRule make_gauss_rule() {
  GaussRule g;
  constexpr int n = GaussRule::kN;
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = 0.0;
      for (int k = 1; k <= n; ++k) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
      }
      dp = n * (z * p0 - p1) / (z * z - 1.0);
      const double step = p0 / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    g.x[i] = z;
    g.w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
  return g;
}

// One interval between consecutive breakpoints, with the spheres that cut it.
struct Piece {
  double xa, xb;
  std::vector<int> active;
};

class UnionIntegrator {
 public:
  explicit UnionIntegrator(std::vector<Sphere> spheres);
  VolumeMoments integrate(double relative_tolerance, double& volume_error);

 private:
  void find_neighbours();
  std::vector<double> breakpoints() const;
  SliceMoments slice(double x, const std::vector<int>& active);
  VolumeMoments rule(const Piece& piece, double t0, double t1);
  void refine(const Piece& piece, double t0, double t1, const VolumeMoments& whole, int depth,
              VolumeMoments& total, double& volume_error);

  std::vector<Sphere> spheres_;
  std::vector<int> neighbour_offsets_, neighbours_;  // CSR, properly intersecting pairs
  std::vector<double> rho_;
  std::vector<char> in_slice_;
  std::vector<std::pair<double, double>> covered_;
  GaussRule gauss_ = make_gauss_rule();
  double tolerance_volume_ = 0.0, tolerance_trace_ = 0.0, length_ = 1.0;
  long evaluations_ = 0;
};

constexpr int kMaxDepth = 30;
constexpr long kMaxSlices = 4'000'000;

UnionIntegrator::UnionIntegrator(std::vector<Sphere> spheres)
    : spheres_(std::move(spheres)), rho_(spheres_.size()), in_slice_(spheres_.size(), 0) {
  find_neighbours();
}

void UnionIntegrator::find_neighbours() {
  const int n = static_cast<int>(spheres_.size());
  neighbour_offsets_.assign(1, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double d = (spheres_[j].c - spheres_[i].c).norm();
      if (j != i && d < spheres_[i].r + spheres_[j].r) neighbours_.push_back(j);
    }
    neighbour_offsets_.push_back(static_cast<int>(neighbours_.size()));
  }
}

// Pebble tips, x extremes of the pairwise intersection circles, x of the triple points.
std::vector<double> UnionIntegrator::breakpoints() const {
  std::vector<double> xs;
  const int n = static_cast<int>(spheres_.size());
  auto is_neighbour = [&](int i, int k) {
    return std::binary_search(neighbours_.begin() + neighbour_offsets_[i],
                              neighbours_.begin() + neighbour_offsets_[i + 1], k);
  };
  for (int i = 0; i < n; ++i) {
    const Sphere& si = spheres_[i];
    xs.push_back(si.c.x() - si.r);
    xs.push_back(si.c.x() + si.r);
    for (int e = neighbour_offsets_[i]; e < neighbour_offsets_[i + 1]; ++e) {
      const int j = neighbours_[e];
      if (j < i) continue;
      const Sphere& sj = spheres_[j];
      const Vec3 axis = sj.c - si.c;
      const double d = axis.norm();
      const Vec3 ex = axis / d;
      const double h = (d * d + si.r * si.r - sj.r * sj.r) / (2.0 * d);
      const double rc = std::sqrt(std::max(0.0, si.r * si.r - h * h));
      const double reach = rc * std::sqrt(std::max(0.0, 1.0 - ex.x() * ex.x()));
      xs.push_back(si.c.x() + h * ex.x() - reach);
      xs.push_back(si.c.x() + h * ex.x() + reach);
      // Triple points by trilateration in the frame (ex, ey, ez) at c_i.
      for (int f = e + 1; f < neighbour_offsets_[i + 1]; ++f) {
        const int k = neighbours_[f];
        if (!is_neighbour(j, k)) continue;
        const Vec3 dk = spheres_[k].c - si.c;
        const double ii = ex.dot(dk);
        const Vec3 ey_raw = dk - ii * ex;
        const double jj = ey_raw.norm();
        if (jj <= 1e-12 * d) continue;  // collinear centres: no isolated triple point
        const Vec3 ey = ey_raw / jj, ez = ex.cross(ey);
        const double rk = spheres_[k].r;
        const double px = h;
        const double py = (si.r * si.r - rk * rk + ii * ii + jj * jj) / (2.0 * jj) - ii * px / jj;
        const double pz2 = si.r * si.r - px * px - py * py;
        if (pz2 < 0.0) continue;
        const double pz = std::sqrt(pz2);
        xs.push_back(si.c.x() + px * ex.x() + py * ey.x() + pz * ez.x());
        xs.push_back(si.c.x() + px * ex.x() + py * ey.x() - pz * ez.x());
      }
    }
  }
  std::sort(xs.begin(), xs.end());
  return xs;
}

// Moments of the slice x of the union: arcs of each circle outside all other disks.
SliceMoments UnionIntegrator::slice(double x, const std::vector<int>& active) {
  ++evaluations_;
  for (int i : active) {
    const double dx = x - spheres_[i].c.x();
    rho_[i] = std::sqrt(std::max(0.0, (spheres_[i].r - dx) * (spheres_[i].r + dx)));
    in_slice_[i] = 1;
  }
  SliceMoments s{};
  for (int i : active) {
    const double ai = spheres_[i].c.y(), bi = spheres_[i].c.z(), ri = rho_[i];
    if (!(ri > 0.0)) continue;
    covered_.clear();
    bool hidden = false;
    for (int e = neighbour_offsets_[i]; e < neighbour_offsets_[i + 1] && !hidden; ++e) {
      const int j = neighbours_[e];
      if (!in_slice_[j]) continue;
      const double du = spheres_[j].c.y() - ai, dv = spheres_[j].c.z() - bi, rj = rho_[j];
      const double d = std::hypot(du, dv);
      if (d >= ri + rj) continue;
      // Disk i inside disk j (equal disks: the lower index survives).
      if (d + ri < rj || (d + ri == rj && (ri != rj || j < i))) hidden = true;
      if (hidden || d + rj <= ri) continue;
      const double phi = std::atan2(dv, du);
      const double alpha =
          std::acos(std::clamp((d * d + ri * ri - rj * rj) / (2.0 * d * ri), -1.0, 1.0));
      double start = phi - alpha;
      if (start < 0.0) start += kTwoPi;
      const double end = start + 2.0 * alpha;
      if (end > kTwoPi) {
        covered_.emplace_back(start, kTwoPi);
        covered_.emplace_back(0.0, end - kTwoPi);
      } else {
        covered_.emplace_back(start, end);
      }
    }
    if (hidden) continue;
    if (covered_.empty()) {
      add_disk(ai, bi, ri, s);
      continue;
    }
    std::sort(covered_.begin(), covered_.end());
    double free_from = 0.0;
    for (const auto& [start, end] : covered_) {
      if (start > free_from) add_arc(ai, bi, ri, free_from, start, s);
      free_from = std::max(free_from, end);
    }
    if (free_from < kTwoPi) add_arc(ai, bi, ri, free_from, kTwoPi, s);
  }
  for (int i : active) in_slice_[i] = 0;
  return s;
}

// 8-point Gauss-Legendre over t in [t0, t1], x = xa + L sin^2(pi t / 2), dx/dt = L pi sin(pi t)/2.
VolumeMoments UnionIntegrator::rule(const Piece& piece, double t0, double t1) {
  VolumeMoments m{};
  const double length = piece.xb - piece.xa;
  for (int k = 0; k < GaussRule::kN; ++k) {
    const double t = t0 + 0.5 * (t1 - t0) * (1.0 + gauss_.x[k]);
    const double sh = std::sin(0.5 * kPi * t), ch = std::cos(0.5 * kPi * t);
    const double x = t < 0.5 ? piece.xa + length * sh * sh : piece.xb - length * ch * ch;
    const double w = 0.5 * (t1 - t0) * gauss_.w[k] * length * kPi * sh * ch;
    const SliceMoments s = slice(x, piece.active);
    const double v[10] = {s[0], x * s[0], s[1],     s[2],     x * x * s[0],
                          s[3], s[4],     x * s[1], x * s[2], s[5]};
    for (int q = 0; q < 10; ++q) m[q] += w * v[q];
  }
  return m;
}

double trace_of(const VolumeMoments& m) { return m[4] + m[5] + m[6]; }

void UnionIntegrator::refine(const Piece& piece, double t0, double t1, const VolumeMoments& whole,
                             int depth, VolumeMoments& total, double& volume_error) {
  const double tm = 0.5 * (t0 + t1);
  const VolumeMoments left = rule(piece, t0, tm), right = rule(piece, tm, t1);
  VolumeMoments fine;
  for (int q = 0; q < 10; ++q) fine[q] = left[q] + right[q];
  const double dv = std::abs(fine[0] - whole[0]);
  const double dt = std::abs(trace_of(fine) - trace_of(whole));
  auto x_of = [&](double t) {
    const double sh = std::sin(0.5 * kPi * t);
    return piece.xa + (piece.xb - piece.xa) * sh * sh;
  };
  const double share = (x_of(t1) - x_of(t0)) / length_;
  const bool converged = dv <= tolerance_volume_ * share && dt <= tolerance_trace_ * share;
  if (converged || depth >= kMaxDepth || evaluations_ >= kMaxSlices) {
    for (int q = 0; q < 10; ++q) total[q] += fine[q];
    volume_error += dv;
    return;
  }
  refine(piece, t0, tm, left, depth + 1, total, volume_error);
  refine(piece, tm, t1, right, depth + 1, total, volume_error);
}

VolumeMoments UnionIntegrator::integrate(double relative_tolerance, double& volume_error) {
  const std::vector<double> xs = breakpoints();
  length_ = xs.back() - xs.front();
  // Breakpoints closer than 1e-12 of the extent are merged (their interval adds nothing).
  std::vector<Piece> pieces;
  double xa = xs.front();
  for (double xb : xs) {
    if (xb - xa <= 1e-12 * length_) continue;
    Piece piece{xa, xb, {}};
    const double mid = 0.5 * (xa + xb);
    for (int i = 0; i < static_cast<int>(spheres_.size()); ++i)
      if (std::abs(mid - spheres_[i].c.x()) < spheres_[i].r) piece.active.push_back(i);
    if (!piece.active.empty()) pieces.push_back(std::move(piece));
    xa = xb;
  }
  std::vector<VolumeMoments> coarse;
  VolumeMoments estimate{};
  for (const Piece& piece : pieces) {
    coarse.push_back(rule(piece, 0.0, 1.0));
    for (int q = 0; q < 10; ++q) estimate[q] += coarse.back()[q];
  }
  tolerance_volume_ = relative_tolerance * estimate[0];
  tolerance_trace_ = relative_tolerance * trace_of(estimate);
  VolumeMoments total{};
  volume_error = 0.0;
  for (std::size_t p = 0; p < pieces.size(); ++p)
    refine(pieces[p], 0.0, 1.0, coarse[p], 0, total, volume_error);
  return total;
}

// Drops spheres inside another one (as in slice(): of equal spheres the first is kept).
std::vector<Sphere> visible_spheres(std::span<const Vec3> centres, std::span<const double> radii,
                                    const Vec3& reference) {
  std::vector<Sphere> kept;
  const std::size_t n = centres.size();
  for (std::size_t i = 0; i < n; ++i) {
    bool inside = false;
    for (std::size_t j = 0; j < n && !inside; ++j) {
      if (j == i) continue;
      const double d = (centres[j] - centres[i]).norm();
      inside =
          d + radii[i] < radii[j] || (d + radii[i] == radii[j] && (radii[i] != radii[j] || j < i));
    }
    if (!inside) kept.push_back({centres[i] - reference, radii[i]});
  }
  return kept;
}

}  // namespace

void set_principal_frame(MassProperties& mp) {
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(mp.inertia);
  DEM_CHECK(solver.info() == Eigen::Success, "inertia eigen-decomposition failed");
  mp.principal_moments = solver.eigenvalues();  // ascending
  Mat3 axes = solver.eigenvectors();
  for (int k = 0; k < 2; ++k) {
    Eigen::Index largest = 0;
    axes.col(k).cwiseAbs().maxCoeff(&largest);
    if (axes(largest, k) < 0.0) axes.col(k) = -axes.col(k);
  }
  axes.col(2) = axes.col(0).cross(axes.col(1)).normalized();
  mp.principal_axes = axes;
}

void to_principal_frame(const MassProperties& mp, std::span<Vec3> points) {
  for (Vec3& p : points) p = mp.principal_axes.transpose() * (p - mp.centroid);
}

MassProperties polyhedron_mass_properties(const TriMesh& mesh) {
  const std::string& name = mesh.source_name;
  if (!is_closed(mesh))
    throw InputError(str("mesh '", name,
                         "': not closed (every edge must join exactly two triangles",
                         " of opposite winding), so it encloses no volume"));
  const Vec3 reference = 0.5 * (mesh.box_min + mesh.box_max);
  Moments m;
  for (const auto& tri : mesh.triangles) {
    const Vec3 a = mesh.vertices[tri[0]] - reference;
    const Vec3 b = mesh.vertices[tri[1]] - reference;
    const Vec3 c = mesh.vertices[tri[2]] - reference;
    const Vec3 sum = a + b + c;
    const double vt = a.dot(b.cross(c)) / 6.0;
    m.volume += vt;
    m.first += (vt / 4.0) * sum;
    m.second += (vt / 20.0) *
                (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  if (!(m.volume > 0.0))
    throw InputError(str("mesh '", name, "': enclosed volume ", m.volume,
                         " <= 0; the triangles must be oriented with outward normals"));
  MassProperties mp = finish(m, reference, "polyhedron (divergence theorem)");
  if (!(mp.principal_moments.minCoeff() > 0.0))
    throw InputError(str("mesh '", name, "': principal moment of inertia ",
                         mp.principal_moments.minCoeff(), " <= 0 (degenerate solid)"));
  return mp;
}

MassProperties sphere_union_mass_properties(std::span<const Vec3> centres,
                                            std::span<const double> radii,
                                            double relative_tolerance,
                                            const std::string& source_name) {
  if (centres.empty() || centres.size() != radii.size())
    throw InputError(str(source_name, ": ", centres.size(), " centres and ", radii.size(),
                         " radii; expected the same number, at least one"));
  if (!(relative_tolerance >= 1e-12 && relative_tolerance <= 0.1))
    throw InputError(str(source_name, ": relative tolerance ", relative_tolerance,
                         " out of range [1e-12, 0.1]"));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  for (std::size_t i = 0; i < centres.size(); ++i) {
    if (!centres[i].allFinite() || !std::isfinite(radii[i]) || !(radii[i] > 0.0))
      throw InputError(str(source_name, ": pebble ", i + 1, " has centre (", centres[i].x(), ", ",
                           centres[i].y(), ", ", centres[i].z(), ") and radius ", radii[i],
                           "; expected finite values and a radius > 0"));
    lo = lo.cwiseMin(centres[i] - Vec3::Constant(radii[i]));
    hi = hi.cwiseMax(centres[i] + Vec3::Constant(radii[i]));
  }
  const Vec3 reference = 0.5 * (lo + hi);
  UnionIntegrator integrator(visible_spheres(centres, radii, reference));
  double volume_error = 0.0;
  const VolumeMoments v = integrator.integrate(relative_tolerance, volume_error);
  Moments m;
  m.volume = v[0];
  m.first = Vec3(v[1], v[2], v[3]);
  m.second << v[4], v[7], v[8], v[7], v[5], v[9], v[8], v[9], v[6];
  DEM_CHECK(m.volume > 0.0, source_name, ": union volume ", m.volume);
  MassProperties mp =
      finish(m, reference, "pebble union (x-slices, Green's theorem, Gauss-Legendre)");
  mp.volume_error_bound = volume_error;
  DEM_CHECK(mp.principal_moments.minCoeff() > 0.0, source_name, ": principal moments ",
            mp.principal_moments.transpose());
  return mp;
}

}  // namespace dem::core
