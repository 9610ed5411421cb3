#include "core/fabric.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dem::core {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = kFabricNaN;

// Bins over half a turn [0, pi) for bin_deg, which must divide 180 (MODELS.md f.1: 10 degrees,
// 18 bins over pi, 36 over 2 pi). At least 3 (so that 1, cos 2theta_k, sin 2theta_k are
// orthogonal over the 2 pi bins and both harmonic parts are seen), at most 18000.
int bins_per_half_turn(double bin_deg) {
  const std::string got = " (got " + std::to_string(bin_deg) + ")";
  if (!std::isfinite(bin_deg) || bin_deg < 0.01 || bin_deg > 60.0)
    throw std::invalid_argument("fabric_2d: bin_deg must be in [0.01, 60] and divide 180" + got);
  const double half = std::round(180.0 / bin_deg);
  if (std::abs(half * bin_deg - 180.0) > 1e-9 * 180.0)
    throw std::invalid_argument("fabric_2d: bin_deg must divide 180" + got);
  return static_cast<int>(half);
}

// theta = (1/2) atan2(S, C) taken modulo pi, in [0, pi) (MODELS.md f.1).
double half_angle(double s, double c) {
  double t = 0.5 * std::atan2(s, c);
  if (t < 0.0) t += kPi;
  if (t >= kPi) t -= kPi;
  return t + 0.0;  // no -0
}

// a = sqrt(C^2 + S^2), theta = half_angle(S, C); NaN in, NaN out. theta = 0 when a = 0 (-0
// parts made +0 first, so atan2 does not turn a signed zero into pi/2).
void amplitude_angle(double c, double s, double& a, double& theta) {
  if (!std::isfinite(c) || !std::isfinite(s)) {
    a = theta = kNaN;
    return;
  }
  c += 0.0;
  s += 0.0;
  a = std::hypot(c, s);
  theta = half_angle(s, c);
}

// Least squares over the selected bins: y_k ~ A cos 2theta_k + B sin 2theta_k (2x2 normal
// equations). False when the selected bins do not determine A and B.
bool fit_cos_sin(const std::vector<double>& centre, const std::vector<double>& y,
                 const std::vector<char>& use, double& a_cos, double& b_sin) {
  double scc = 0.0, scs = 0.0, sss = 0.0, syc = 0.0, sys = 0.0;
  for (std::size_t k = 0; k < centre.size(); ++k) {
    if (!use[k]) continue;
    const double c = std::cos(2.0 * centre[k]), s = std::sin(2.0 * centre[k]);
    scc += c * c;
    scs += c * s;
    sss += s * s;
    syc += y[k] * c;
    sys += y[k] * s;
  }
  const double det = scc * sss - scs * scs;
  const double scale = scc + sss;
  if (!(scale > 0.0) || !(det > 1e-12 * scale * scale)) return false;
  a_cos = (sss * syc - scs * sys) / det;
  b_sin = (scc * sys - scs * syc) / det;
  return std::isfinite(a_cos) && std::isfinite(b_sin);
}

TensorPrincipal principal(const Mat3& t) {
  TensorPrincipal p;
  if (!t.allFinite()) return p;
  p.invariant = std::sqrt(1.5 * t.squaredNorm());   // sqrt((3/2) t_ij t_ij), MODELS.md f.2
  const Eigen::SelfAdjointEigenSolver<Mat3> es(t);  // eigenvalues ascending
  if (es.info() != Eigen::Success) return p;
  p.eigenvalues = Vec3(es.eigenvalues()[2], es.eigenvalues()[1], es.eigenvalues()[0]);
  Vec3 v = es.eigenvectors().col(2);
  int big = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(v[i]) > std::abs(v[big])) big = i;
  if (v[big] < 0.0) v = -v;
  p.major = v;
  return p;
}

}  // namespace

Fabric2D fabric_2d(std::span<const FabricContact> contacts, double bin_deg,
                   double section_band_deg) {
  const int half = bins_per_half_turn(bin_deg);
  if (!std::isfinite(section_band_deg) || !(section_band_deg > 0.0) || section_band_deg > 90.0)
    throw std::invalid_argument("fabric_2d: section_band_deg must be in (0, 90] (got " +
                                std::to_string(section_band_deg) + ")");
  const bool section = section_band_deg < 90.0;
  const double ny_max = std::sin(section_band_deg * kPi / 180.0);
  const int nb = 2 * half;
  const double width = kPi / half;  // delta theta, exactly pi / (180 / bin_deg)

  Fabric2D r;
  FabricBins& b = r.bins;
  b.width = width;
  b.centre.resize(nb);
  for (int k = 0; k < nb; ++k) b.centre[k] = (k + 0.5) * width;
  b.count.assign(nb, 0);
  b.E.assign(nb, 0.0);
  b.fn.assign(nb, 0.0);
  b.ft.assign(nb, 0.0);

  // Per-contact pass, input order. Each contact is binned once on [0, pi); its copy at theta + pi
  // (MODELS.md f.1: the distribution is centrosymmetric) goes to bin k + half by construction, so
  // the two halves are identical (no rounding at the boundary can split a contact from its copy).
  std::vector<std::int64_t> count(half, 0);
  std::vector<double> sum_fn(half, 0.0), sum_ft(half, 0.0);
  double fn_total = 0.0, sxx = 0.0, sxz = 0.0, szz = 0.0;
  std::int64_t n = 0;
  for (const FabricContact& c : contacts) {
    // Optional section mode (MODELS.md f.1): only |n_y| < sin(band).
    if (section && !(std::abs(c.normal.y()) < ny_max)) {
      ++r.n_skipped;
      continue;
    }
    // Projection on x-z, renormalised (MODELS.md f.1). A normal along y has no direction there
    // (MODELS.md does not say; it is left out and counted in n_skipped, as is a non-finite one).
    double px = c.normal.x(), pz = c.normal.z();
    const double len = std::hypot(px, pz);
    if (!(len > 0.0) || !std::isfinite(len)) {
      ++r.n_skipped;
      continue;
    }
    px /= len;
    pz /= len;
    // Signed tangential force f_t . t_p, t_p = (-sin theta, cos theta) = (-p_z, p_x) in (x, z),
    // theta the angle of this contact's own normal; the same value goes on the theta + pi copy
    // (MODELS.md f.1: "it keeps its sign"). (-n, -ft) gives the same bits.
    const double s = -c.ft.x() * pz + c.ft.z() * px;
    // theta = atan2(n_z, n_x) (MODELS.md f.1), reduced to [0, pi] by taking the centrosymmetric
    // partner (exact sign flips, so n and -n land in the same bin).
    if (pz < 0.0 || (pz == 0.0 && px < 0.0)) {
      px = -px;
      pz = -pz;
    }
    const double theta = std::atan2(pz, px);
    const int k = std::clamp(static_cast<int>(std::floor(theta / width)), 0, half - 1);
    ++count[k];
    sum_fn[k] += c.fn;
    sum_ft[k] += s;
    fn_total += c.fn;
    sxx += px * px;
    sxz += px * pz;
    szz += pz * pz;
    ++n;
  }
  r.n = n;
  if (n == 0) return r;

  // Bins over [0, 2 pi) (MODELS.md f.1): N_tot = 2N, E_k = N_k / (N_tot dtheta), mean forces of
  // the bin; an empty bin has mean force 0 (MODELS.md does not say; the bin sums then read it as
  // a zero force, the least-squares fit leaves it out).
  const double n_tot = 2.0 * static_cast<double>(n);
  for (int k = 0; k < nb; ++k) {
    const int h = k % half;
    b.count[k] = count[h];
    b.E[k] = static_cast<double>(count[h]) / (n_tot * width);
    if (count[h] > 0) {
      b.fn[k] = sum_fn[h] / static_cast<double>(count[h]);
      b.ft[k] = sum_ft[h] / static_cast<double>(count[h]);
    }
  }
  // f0: mean normal force over all contacts (MODELS.md f.1; the paper's eq 8 also equates it to
  // the angular mean of fn(theta), which differs when E is not uniform: kept as f0_angular).
  r.f0 = fn_total / static_cast<double>(n);

  // Bin sums (MODELS.md f.1 table; paper eqs 11-12 for a_c, theta_c), c_k = cos 2theta_k,
  // s_k = sin 2theta_k, sums over the N_b bins, D = dtheta:
  //   a_c cos 2theta_c = 2 sum E_k c_k D          a_c sin 2theta_c = 2 sum E_k s_k D
  //   a_n cos 2theta_n = sum fn_k c_k D / pi f0   a_n sin 2theta_n = sum fn_k s_k D / pi f0
  //   a_t cos 2theta_t = -sum ft_k s_k D / pi f0  a_t sin 2theta_t = sum ft_k c_k D / pi f0
  double ec = 0.0, es = 0.0, nc = 0.0, ns = 0.0, tc = 0.0, ts = 0.0, fn_ang = 0.0;
  for (int k = 0; k < nb; ++k) {
    const double c = std::cos(2.0 * b.centre[k]), s = std::sin(2.0 * b.centre[k]);
    ec += b.E[k] * c * width;
    es += b.E[k] * s * width;
    nc += b.fn[k] * c * width;
    ns += b.fn[k] * s * width;
    tc += b.ft[k] * c * width;
    ts += b.ft[k] * s * width;
    fn_ang += b.fn[k] * width;
  }
  r.f0_angular = fn_ang / (2.0 * kPi);
  amplitude_angle(2.0 * ec, 2.0 * es, r.a_c, r.theta_c);
  const bool forces = r.f0 != 0.0 && std::isfinite(r.f0);
  if (forces) {
    const double norm = 1.0 / (kPi * r.f0);
    amplitude_angle(norm * nc, norm * ns, r.a_n, r.theta_n);
    amplitude_angle(-norm * ts, norm * tc, r.a_t, r.theta_t);
  }

  // Least squares over the bins (MODELS.md f.1 "also offer"), the models of eqs 7, 9, 10 with
  // their constant fixed (1/2pi, f0, none); y_k ~ A c_k + B s_k, unweighted:
  //   y_k = 2 pi E_k - 1,  A = a_c cos 2theta_c, B = a_c sin 2theta_c    (every bin)
  //   y_k = fn_k / f0 - 1, A = a_n cos 2theta_n, B = a_n sin 2theta_n    (bins with N_k > 0)
  //   y_k = ft_k / f0,     A = a_t sin 2theta_t, B = -a_t cos 2theta_t   (bins with N_k > 0)
  {
    std::vector<double> y(nb);
    const std::vector<char> all(nb, 1);
    std::vector<char> occupied(nb);
    for (int k = 0; k < nb; ++k) occupied[k] = b.count[k] > 0 ? 1 : 0;
    double A = 0.0, B = 0.0;
    for (int k = 0; k < nb; ++k) y[k] = 2.0 * kPi * b.E[k] - 1.0;
    if (fit_cos_sin(b.centre, y, all, A, B)) amplitude_angle(A, B, r.lsq.a_c, r.lsq.theta_c);
    if (forces) {
      for (int k = 0; k < nb; ++k) y[k] = b.fn[k] / r.f0 - 1.0;
      if (fit_cos_sin(b.centre, y, occupied, A, B)) amplitude_angle(A, B, r.lsq.a_n, r.lsq.theta_n);
      for (int k = 0; k < nb; ++k) y[k] = b.ft[k] / r.f0;
      if (fit_cos_sin(b.centre, y, occupied, A, B))
        amplitude_angle(-B, A, r.lsq.a_t, r.lsq.theta_t);
    }
  }

  // Fabric-tensor cross-check (MODELS.md f.1): phi_ij = (1/N) sum p_i p_j; for a 2x2 symmetric
  // tensor l1 - l2 = sqrt((phi_xx - phi_zz)^2 + (2 phi_xz)^2) and the major eigenvector is at
  // (1/2) atan2(2 phi_xz, phi_xx - phi_zz).
  const double inv_n = 1.0 / static_cast<double>(n);
  r.phi << sxx * inv_n, sxz * inv_n, sxz * inv_n, szz * inv_n;
  const double dxz = r.phi(0, 0) - r.phi(1, 1), oxz = 2.0 * r.phi(0, 1);
  r.a_c_tensor = 2.0 * std::hypot(dxz, oxz);
  r.theta_c_tensor = half_angle(oxz, dxz);
  return r;
}

Fabric3D fabric_3d(std::span<const FabricContact> contacts) {
  Fabric3D r;
  r.n = static_cast<std::int64_t>(contacts.size());
  if (r.n == 0) return r;
  const double inv_n = 1.0 / static_cast<double>(r.n);
  const Mat3 I = Mat3::Identity();

  // Fabric (MODELS.md f.2): phi_ij = (1/N) sum n_i n_j, a_ij = (15/2)(phi_ij - delta_ij/3), so
  // that E(n) ~ (1/4pi)(1 + a_ij n_i n_j).
  Mat3 phi = Mat3::Zero();
  double fn_total = 0.0;
  for (const FabricContact& c : contacts) {
    phi += c.normal * c.normal.transpose();
    fn_total += c.fn;
  }
  r.phi = phi * inv_n;
  r.fn_mean = fn_total * inv_n;
  r.a = 7.5 * (r.phi - I / 3.0);

  // Forces (MODELS.md f.2), weighted by 1 / (1 + a_kl n_k n_l):
  //   chi_ij = (1/N) sum fn n_i n_j / (1 + a:nn), f0 = tr chi, a^n = (15/2) dev(chi) / f0
  //   zeta_ij = (1/N) sum ft_i n_j / (1 + a:nn), a^t = (15/2) sym(zeta) / f0 (not minus a^n)
  Mat3 chi = Mat3::Zero(), zeta = Mat3::Zero();
  double min_factor = std::numeric_limits<double>::infinity();
  for (const FabricContact& c : contacts) {
    const double d = 1.0 + c.normal.dot(r.a * c.normal);
    min_factor = std::min(min_factor, d);
    chi += (c.fn / d) * (c.normal * c.normal.transpose());
    zeta += (c.ft / d) * c.normal.transpose();
  }
  r.min_density_factor = min_factor;
  r.chi = chi * inv_n;
  r.zeta = zeta * inv_n;
  r.f0 = r.chi.trace();
  if (r.f0 != 0.0 && std::isfinite(r.f0)) {  // else a^n, a^t stay NaN
    r.a_n = 7.5 * (r.chi - (r.f0 / 3.0) * I) / r.f0;
    r.a_t = 7.5 * (0.5 * (r.zeta + r.zeta.transpose())) / r.f0;
  }

  // Scalar invariants sqrt((3/2) t:t) and principal directions (MODELS.md f.2 "Report").
  r.a_principal = principal(r.a);
  r.a_n_principal = principal(r.a_n);
  r.a_t_principal = principal(r.a_t);
  return r;
}

}  // namespace dem::core
