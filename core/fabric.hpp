// Contact fabric and force anisotropy (MODELS.md (f); paper eqs 7-12, after Rothenburg & Bathurst):
//  - fabric_2d: the paper's version (MODELS.md f.1). Normals projected on the x-z plane
//    (x = shear direction, z = vertical), binned at 10 degrees, each contact counted at theta and
//    theta + pi; second-order Fourier coefficients a_c, theta_c, a_n, theta_n, a_t, theta_t from
//    the bin sums and from a least-squares fit over the bins; a_c, theta_c from the 2D fabric
//    tensor as a cross-check.
//  - fabric_3d: the 3D tensors of MODELS.md f.2 (phi, a, chi, a^n, zeta, a^t) with their scalar
//    invariants and principal directions.
// Pure functions of a contact list, no MPI. Every sum runs in input order (plain loops), so the
// caller fixes the bits by fixing the order (e.g. contacts sorted by pebble keys). Which contacts
// make the set (a measurement region in the shear band away from the walls; every pebble contact
// of a clump, or one entry per body pair) is the caller's choice (MODELS.md f.1 "Contact set").
#pragma once
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/types.hpp"

namespace dem::core {

inline constexpr double kFabricNaN = std::numeric_limits<double>::quiet_NaN();

// One contact, as seen from one of its two bodies: f = fn * normal + ft is the force on that body,
// and normal (unit) points from the other body towards it, so fn >= 0 in compression. Seen from the
// other body the contact is (-normal, fn, -ft); both give identical results (centrosymmetry).
// ft is the tangential force (perpendicular to normal); it is used as given, not projected.
// fn is used as given too (a negative value, e.g. a bond in tension, is not rejected).
struct FabricContact {
  Vec3 normal = Vec3::Zero();
  double fn = 0.0;
  Vec3 ft = Vec3::Zero();
};

// The bins of the 2D projection, k = 0 .. N_b - 1 over [0, 2 pi), N_b = 360 / bin_deg.
struct FabricBins {
  double width = 0.0;               // delta theta, rad
  std::vector<double> centre;       // theta_k = (k + 1/2) delta theta, rad
  std::vector<std::int64_t> count;  // N_k in the doubled set (each contact at theta, theta + pi)
  std::vector<double> E;            // N_k / (N_tot delta theta), N_tot = 2 N: sum_k E_k dtheta = 1
  std::vector<double> fn;           // mean normal force of the bin; 0 for a bin with no contact
  std::vector<double> ft;           // mean signed tangential force f_t . t_p; 0 for an empty bin
};

// Second-order coefficients (paper eqs 7, 9, 10): E = (1/2pi)[1 + a_c cos 2(theta - theta_c)],
// fn = f0 [1 + a_n cos 2(theta - theta_n)], ft = -f0 a_t sin 2(theta - theta_t). a >= 0, theta in
// [0, pi) (rad, same origin and sense as theta = atan2(n_z, n_x)); theta = 0 when a = 0. NaN
// where undefined.
struct Fourier2D {
  double a_c = kFabricNaN, theta_c = kFabricNaN;
  double a_n = kFabricNaN, theta_n = kFabricNaN;
  double a_t = kFabricNaN, theta_t = kFabricNaN;
};

struct Fabric2D {
  FabricBins bins;
  std::int64_t n = 0;          // N: contacts used, each once (the bins hold 2N entries)
  std::int64_t n_skipped = 0;  // contacts left out: normal along y, non-finite, outside the section
  double f0 = kFabricNaN;      // mean normal force over the N contacts (MODELS.md f.1, not eq 8)
  double f0_angular = kFabricNaN;  // (1/2pi) sum_k fn_k dtheta, the first member of paper eq 8
  // From the bin sums, MODELS.md f.1 table (paper eqs 11-12 and their analogues).
  double a_c = kFabricNaN, theta_c = kFabricNaN;
  double a_n = kFabricNaN, theta_n = kFabricNaN;
  double a_t = kFabricNaN, theta_t = kFabricNaN;
  // Least-squares fit of eqs 7, 9, 10 over the bins (f0 fixed): E over every bin, the forces over
  // the bins that hold a contact. Equal to the bin sums (up to rounding) when no bin is empty.
  Fourier2D lsq;
  // Cross-check without bins: phi = (1/N) sum p p^T of the renormalised projected normals p, rows
  // and columns (x, z); a_c = 2 (l1 - l2), theta_c the direction of the major eigenvector.
  Eigen::Matrix2d phi = Eigen::Matrix2d::Constant(kFabricNaN);
  double a_c_tensor = kFabricNaN, theta_c_tensor = kFabricNaN;
};

// 2D fabric on the x-z plane (MODELS.md f.1). bin_deg must divide 180 into at least 3 bins and at
// most 18000 (0.01 <= bin_deg <= 60); otherwise std::invalid_argument. section_band_deg < 90
// selects the optional "section" mode: only contacts with |n_y| < sin(band) count (must be in
// (0, 90], else std::invalid_argument). An empty set (or one where every contact is left out)
// gives n = 0, E = fn = ft = 0 in every bin and NaN f0 and coefficients; f0 = 0 gives NaN a_n,
// theta_n, a_t, theta_t. Never throws for the contacts themselves.
Fabric2D fabric_2d(std::span<const FabricContact> contacts, double bin_deg = 10.0,
                   double section_band_deg = 90.0);

// Scalar invariant and principal axes of a symmetric tensor.
struct TensorPrincipal {
  double invariant = kFabricNaN;                  // sqrt((3/2) t_ij t_ij)
  Vec3 eigenvalues = Vec3::Constant(kFabricNaN);  // descending
  Vec3 major = Vec3::Constant(kFabricNaN);  // unit eigenvector of the largest eigenvalue, signed
                                            // so that its largest-magnitude component is positive
};

// MODELS.md f.2. Note on a^t: with a^t = (15/2) sym(zeta)/f0 (as written there, so that
// sigma ~ (N_c l f0 / 3V)[I + (2/5)(a + a^n + a^t)]), the tangential force that has this a^t is
// f_t(n) = (2/3) f0 [a^t n - (n . a^t n) n]. The other common form, f_t = f0 [A n - (n . A n) n]
// (no 2/3, and 3/2 A in the stress relation), has A = (2/3) a^t.
struct Fabric3D {
  std::int64_t n = 0;                      // N, contacts
  double fn_mean = kFabricNaN;             // plain mean normal force (the 2D f0)
  double f0 = kFabricNaN;                  // tr chi
  Mat3 phi = Mat3::Constant(kFabricNaN);   // (1/N) sum n n^T
  Mat3 a = Mat3::Constant(kFabricNaN);     // (15/2)(phi - I/3)
  Mat3 chi = Mat3::Constant(kFabricNaN);   // (1/N) sum fn n n^T / (1 + a:nn)
  Mat3 a_n = Mat3::Constant(kFabricNaN);   // (15/2) dev(chi) / f0
  Mat3 zeta = Mat3::Constant(kFabricNaN);  // (1/N) sum ft n^T / (1 + a:nn), zeta_ij = ft_i n_j
  Mat3 a_t = Mat3::Constant(kFabricNaN);   // (15/2) sym(zeta) / f0
  TensorPrincipal a_principal, a_n_principal, a_t_principal;
  // min over the contacts of 1 + a:nn, the denominator of chi and zeta. It can be <= 0 for a
  // strongly anisotropic set (the second-order E(n) is then negative there) and chi, zeta, a^n,
  // a^t mean nothing; it is reported, not corrected.
  double min_density_factor = kFabricNaN;
};

// 3D fabric and force tensors (MODELS.md f.2); normals used as given (unit). Empty: n = 0, NaN.
Fabric3D fabric_3d(std::span<const FabricContact> contacts);

}  // namespace dem::core
