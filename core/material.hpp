// Materials and the contact law parameters of each pair of materials.
// A material gives the bulk density of the bodies made of it and the parameters of the PFC linear
// contact model (MODELS.md a.1-a.5; paper eqs 1-4): contact modulus E*, stiffness ratio kappa,
// Coulomb friction mu, dashpot critical-damping ratios, dashpot mode, normal-force mode, and the
// local-damping coefficient alpha. Walls have a material too.
// Pair rule (like PFC's contact-model assignment table): two pebbles of the same material use that
// material; a pebble and a wall use the wall's material; two different pebble materials need an
// explicit pair entry. Units: SI.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace dem::core {

enum class NormalForceMode : unsigned char { kAbsolute = 0, kIncremental = 1 };  // PFC lin_mode

struct Material {
  std::string name;
  double density = 0.0;          // kg/m^3 (unused for wall materials)
  // Density scaling (PFC, a quasi-static tool): bodies move with mass and inertia x mass_scale
  // while gravity pulls on the true mass; the critical time step grows by sqrt(mass_scale).
  double mass_scale = 1.0;
  double inertial_density() const { return density * mass_scale; }
  double emod = 0.0;             // contact effective modulus E* (Pa), eq 1
  double kratio = 1.0;           // kappa = kn/ks, eq 2
  double friction = 0.0;         // Coulomb coefficient mu
  double damp_normal = 0.0;      // normal dashpot critical-damping ratio beta_n
  double damp_shear = 0.0;       // shear dashpot critical-damping ratio beta_s
  int dashpot_mode = 0;          // PFC dp_mode 0..3 (MODELS.md a.4)
  NormalForceMode normal_mode = NormalForceMode::kAbsolute;
  double local_damping = 0.0;    // PFC local damping alpha (MODELS.md a.5)
  bool is_wall = false;
};

// The parameters the pair kernel needs, resolved once per material pair.
struct ContactLaw {
  double emod = 0.0;
  double inv_kratio = 1.0;
  double sqrt_inv_kratio = 1.0;
  double friction = 0.0;
  double damp_normal = 0.0;
  double damp_shear = 0.0;
  int dashpot_mode = 0;
  NormalForceMode normal_mode = NormalForceMode::kAbsolute;
  bool defined = false;
};

struct PairOverride {
  std::string a, b;
  Material law;  // density and local_damping unused
};

// Dense table of contact laws indexed by (material a, material b); symmetric.
class ContactLawTable {
 public:
  void build(const std::vector<Material>& materials, const std::vector<PairOverride>& pairs);
  const ContactLaw& get(int a, int b) const { return table_[a * n_ + b]; }
  int size() const { return n_; }

 private:
  int n_ = 0;
  std::vector<ContactLaw> table_;
};

int find_material(const std::vector<Material>& materials, const std::string& name);  // -1 if none

}  // namespace dem::core
