#include "core/rm/compensator.hpp"

namespace rimu {

void Correction::apply(const BufferedSample& s, Eigen::Vector3d& acc, Eigen::Vector3d& gyr) const {
  acc = s.acc;
  gyr = s.gyr;
  if (valid) {
    acc.head<2>() -= acc_correction(s.rate);  // item 5: bias + coupling
    // The tilt c leans x/y into the axis: they read c·f_z. The bias holds its share at the
    // windows' axial force; on a moving vehicle f_z changes (a horizontal axis's braking or
    // cornering, 0.5 g: 2 mg for 0.25°), constant in S and so turning in the body frame.
    // f_z is the z reading with its own lean (−c·f_S,xy, below) put back: left in, gravity
    // in the plane would come back as c·c·f_S (0.014 mg along it for 0.3°). Its window
    // intercept is the raw one's: the lean turns with the platform.
    acc.head<2>() -= gyr_c * (s.acc.z() + gyr_c.dot(s.acc.head<2>()) - acc_axial_ref);
    gyr.head<2>() -= gyr_correction(s.rate);
  }
  gyr.head<2>() -= gyr_g * acc.head<2>();  // the same instants' force (a mean's mean)
  // A mean sample's sinc (BufferedSample), and the common scale the rotation leaves (InPlaneScale).
  acc.head<2>() *= s.inplane_gain / (1.0 + in_plane_scale);
  gyr.head<2>() *= s.inplane_gain;
  gyr.z() = (s.gyr.z() - axial_bias) / (1.0 + axial_scale);  // item 7
  acc.z() -= axial_acc;  // issue 19 item 4: against normal gravity at standstills
  // The sensor's z axis tilted on the platform by the angle the gyro coupling measures
  // (x/y read c·ω_z: they lean c into the axis, so z leans −c into the plane): the axial
  // accelerometer reads f_z − c·f_S,xy. On a moving vehicle that is the horizontal
  // acceleration × tilt, modulated by the platform (0.3 mg rms per quarter turn at 0.25°).
  if (valid) acc.z() += gyr_c.dot(acc.head<2>());
  // The same tilt for the axial gyro: it reads ω_z − c·ω_S,xy. Standing, ω_S,xy is the
  // Earth's rate turning with the platform, which averages out; on a moving vehicle it is
  // the body's roll, pitch (and on a horizontal axis yaw) rate, modulated by the platform:
  // c·|ω_xy|, 0.04 °/s for 0.5° of tilt on a road rolling at 5 °/s.
  if (valid) gyr.z() += gyr_c.dot(gyr.head<2>());
}

Output make_output(double dt, const Vector6d& integral, double axial_turn, RmMode mode,
                   bool rm, std::uint64_t rev, int cp) {
  Output o;
  o.dt = dt;
  o.dv = integral.head<3>();
  o.dth = integral.tail<3>();
  o.dth.z() -= axial_turn;  // item 6: ∫ω_z dt − known angle
  if (dt > 0.0) {
    o.acc = o.dv / dt;
    o.gyr = o.dth / dt;
  }
  o.mode = mode;
  o.rm = rm;
  o.rev = rev;
  o.cp = cp;
  return o;
}

}  // namespace rimu
