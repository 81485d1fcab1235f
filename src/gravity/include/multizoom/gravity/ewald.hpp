#pragma once
/// Ewald summation for a periodic cube (Ewald 1921; Hernquist, Bouchet & Suto 1991). Everything is
/// for a unit mass, G = 1 and a unit box; callers scale by G m / L (potential), G m / L^2 (force)
/// and G m / L^3 (force gradient). The potential is that of a point mass plus a uniform negative
/// background of the same total mass (mean density removed, as GADGET does).
#include <array>
#include <filesystem>
#include <vector>

namespace multizoom::gravity {

/// Potential, force and force gradient at one displacement.
struct EwaldValue {
  double pot = 0;             ///< potential (negative near the mass)
  std::array<double, 3> f{};  ///< force per unit mass on a target at displacement r
  std::array<double, 6> J{};  ///< d f_a / d r_b: xx, xy, xz, yy, yz, zz
};

/// The full periodic field of a unit mass at the origin, at displacement r (unit box), by Ewald
/// summation with alpha = 2, real-space images |n_i| <= 2 and wave vectors |h|^2 <= 10 (terms left
/// out are below 1e-11 for r in [-1/2, 1/2]^3, the domain it is meant for). Diverges at r = 0 like
/// the Newtonian field.
EwaldValue ewald_exact(const std::array<double, 3>& r);

/// The correction: ewald_exact(r) minus the Newtonian field -1/|r| of the image at r itself,
/// smooth for r in [-1/2, 1/2]^3 and finite at r = 0.
EwaldValue ewald_correction_exact(const std::array<double, 3>& r);

/// lim_{r->0} (periodic potential + 1/r): the self-potential of a particle due to its own images
/// and the uniform background: +2.8372975 in a unit box (G = m = 1).
double ewald_self_potential();

/// Tabulated Ewald correction on the octant [0, 1/2]^3 with n intervals per axis, interpolated
/// trilinearly and extended to all octants by symmetry. Computed once and cached on disk.
class EwaldTable {
 public:
  /// Computes the table (OpenMP), or loads it from `cache_dir` when a matching file exists there
  /// (an empty path disables caching). Cache files are written atomically.
  explicit EwaldTable(int n = 64, const std::filesystem::path& cache_dir = default_cache_dir());
  /// Interpolated correction at displacement r (unit box; components in [-1/2, 1/2]).
  EwaldValue correction(const std::array<double, 3>& r) const;
  /// Intervals per axis.
  int size() const { return n_; }
  /// $MULTIZOOM_CACHE, else $XDG_CACHE_HOME/multizoom, else $HOME/.cache/multizoom, else none.
  static std::filesystem::path default_cache_dir();

 private:
  bool load(const std::filesystem::path& file);
  void save(const std::filesystem::path& file) const;
  int n_;
  std::vector<float> data_;  // 10 values per node: pot, f[3], J[6]
};

}  // namespace multizoom::gravity
