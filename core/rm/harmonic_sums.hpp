#pragma once
// Sufficient statistics of the per-revolution least-squares bias fit (METHOD.md item 5),
// kept per segment so a sliding revolution costs O(segments), not O(samples).
#include <Eigen/Core>

namespace rimu {

/// Sums over samples of φφᵀ and s·φ with the regressor φ = [1, cosθ, sinθ, q], where
/// q = u − ref is the axial-rate regressor relative to a reference: u = w (the axial rate)
/// for the gyros, u = w² for the accelerometers. Moving the reference (to centre q on
/// the window mean, as METHOD.md writes it: ω_z − mean) is an exact linear map of the
/// sums (`shift_to`), so segments with different references merge exactly.
struct HarmonicSums {
  double n = 0.0;
  double ref_g = 0.0, ref_a = 0.0;
  Eigen::Matrix4d gram_g = Eigen::Matrix4d::Zero();  ///< Σ φ_g φ_gᵀ
  Eigen::Matrix4d gram_a = Eigen::Matrix4d::Zero();  ///< Σ φ_a φ_aᵀ
  Eigen::Vector4d m_gx = Eigen::Vector4d::Zero();    ///< Σ ω_x φ_g
  Eigen::Vector4d m_gy = Eigen::Vector4d::Zero();
  Eigen::Vector4d m_ax = Eigen::Vector4d::Zero();    ///< Σ f_x φ_a
  Eigen::Vector4d m_ay = Eigen::Vector4d::Zero();
  /// Σ f_z φ_a: the axial force, whose share c·f_z a tilted sensor's in-plane accelerometers
  /// read (the window's intercept of it is in their bias; Correction::acc_axial_ref).
  Eigen::Vector4d m_az = Eigen::Vector4d::Zero();

  /// The first sample sets the references (good conditioning of the sums).
  void add(double theta, double w, const Eigen::Vector3d& acc, const Eigen::Vector2d& gyr_xy);
  /// The same with cos θ and sin θ already at hand.
  void add_cs(double c, double s, double w, const Eigen::Vector3d& acc, const Eigen::Vector2d& gyr_xy);
  /// Re-expresses the sums for new references.
  void shift_to(double new_ref_g, double new_ref_a);
  /// Adds another segment's sums (shifted to this one's references).
  void merge(const HarmonicSums& other);
  /// Shifts so that q has zero mean over the samples summed (q = u − mean u).
  void centre();
  double mean_g() const { return n > 0 ? ref_g + gram_g(0, 3) / n : ref_g; }
  double mean_a() const { return n > 0 ? ref_a + gram_a(0, 3) / n : ref_a; }
};

}  // namespace rimu
