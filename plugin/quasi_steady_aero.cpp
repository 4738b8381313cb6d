#include "plugin/quasi_steady_aero.h"

#include <cmath>

namespace flapbody {

QuasiSteadyAeroImpl::QuasiSteadyAeroImpl(const SimTK::SimbodyMatterSubsystem& matter,
                                         std::vector<AeroWing> wings, double air_density,
                                         SimTK::Vec3 wind_in_ground)
    : matter_(matter), wings_(std::move(wings)), rho_(air_density), wind_(wind_in_ground) {}

void QuasiSteadyAeroImpl::realizeTopology(SimTK::State& s) const {
  speed_ix_ = matter_.allocateDiscreteVariable(s, SimTK::Stage::Dynamics,
                                               new SimTK::Value<AeroSpeedSettings>());
}

const AeroSpeedSettings& QuasiSteadyAeroImpl::getSpeedSettings(const SimTK::State& s) const {
  return SimTK::Value<AeroSpeedSettings>::downcast(matter_.getDiscreteVariable(s, speed_ix_));
}

AeroSpeedSettings& QuasiSteadyAeroImpl::updSpeedSettings(SimTK::State& s) const {
  return SimTK::Value<AeroSpeedSettings>::updDowncast(matter_.updDiscreteVariable(s, speed_ix_));
}

int QuasiSteadyAeroImpl::getSpeedSign(const AeroSpeedSettings& settings, int i) const {
  if (settings.model != AeroSpeedModel::Branch || i >= static_cast<int>(settings.sigma.size()))
    return 0;
  return settings.sigma[i];
}

void QuasiSteadyAeroImpl::calcWingFrameLoads(const SimTK::State& s, const AeroWing& w, int sigma,
                                             double& fz, double& mx, double& my, double* r_abs,
                                             double* abs_sum) const {
  const SimTK::MobilizedBody& body = matter_.getMobilizedBody(w.wing_body);
  const SimTK::Rotation& R_GW = body.getBodyRotation(s);
  const SimTK::SpatialVec& V_GW = body.getBodyVelocity(s);
  // Velocity of the W origin relative to the air, and the angular velocity, in W.
  const SimTK::Vec3 a = ~R_GW * (V_GW[1] - wind_);
  const SimTK::Vec3 b = ~R_GW * V_GW[0];
  // Branch speed sigma (v_p . e_s), e_s = unit(flap axis x y_W) = (-a_z, 0, a_x) / norm in W.
  double ex = 0, ez = 0;
  if (sigma != 0) {
    const SimTK::Rotation& R_GF = matter_.getMobilizedBody(w.flap_body).getBodyRotation(s);
    const SimTK::Vec3 axis = ~R_GW * (R_GF * SimTK::Vec3(w.flap_axis_in_flap_body));
    const double norm = std::sqrt(axis[0] * axis[0] + axis[2] * axis[2]);
    if (norm > 0) {
      ex = -sigma * axis[2] / norm;
      ez = sigma * axis[0] / norm;
    }
  }
  fz = mx = my = 0;
  double ra = 0, as = 0;
  const size_t n = w.r.size();
  for (size_t i = 0; i < n; ++i) {
    const double r = w.r[i];
    // Point (px, r, 0): v = a + b x p. The spanwise (y) part is dropped, so only x and z.
    const double vx = a[0] - b[2] * r;
    const double vz = a[2] + b[0] * r - b[1] * w.velocity_x[i];
    const double speed = sigma == 0 ? std::sqrt(vx * vx + vz * vz) : vx * ex + vz * ez;
    const double f = -rho_ * w.coefficient[i] * speed * vz;  // along z_W
    fz += f;
    mx += r * f;               // (px, r, 0) x (0, 0, f) = (r f, -px f, 0)
    my -= w.force_x[i] * f;
    if (r_abs) {
      ra += r * std::abs(f);
      as += std::abs(f);
    }
  }
  if (r_abs) *r_abs = ra;
  if (abs_sum) *abs_sum = as;
}

void QuasiSteadyAeroImpl::calcForce(const SimTK::State& s,
                                    SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                                    SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  const AeroSpeedSettings& speed = getSpeedSettings(s);
  for (int i = 0; i < getNumWings(); ++i) {
    const AeroWing& w = wings_[i];
    double fz, mx, my;
    calcWingFrameLoads(s, w, getSpeedSign(speed, i), fz, mx, my);
    const SimTK::Rotation& R_GW = matter_.getMobilizedBody(w.wing_body).getBodyRotation(s);
    body_forces[w.wing_body] +=
        SimTK::SpatialVec(R_GW * SimTK::Vec3(mx, my, 0), R_GW * SimTK::Vec3(0, 0, fz));
  }
}

WingLoads QuasiSteadyAeroImpl::calcWingLoads(const SimTK::State& s, int i) const {
  const AeroWing& w = wings_.at(i);
  double fz, mx, my, r_abs, abs_sum;
  calcWingFrameLoads(s, w, getSpeedSign(getSpeedSettings(s), i), fz, mx, my, &r_abs, &abs_sum);
  const SimTK::MobilizedBody& body = matter_.getMobilizedBody(w.wing_body);
  const SimTK::Transform& X_GW = body.getBodyTransform(s);
  WingLoads out;
  out.force_in_ground = X_GW.R() * SimTK::Vec3(0, 0, fz);
  out.moment_about_wing_origin = X_GW.R() * SimTK::Vec3(mx, my, 0);
  out.lift = out.force_in_ground[2];
  out.normal = fz;
  out.center_of_pressure = abs_sum > 0 ? r_abs / abs_sum : 0;

  const SimTK::MobilizedBody& flap = matter_.getMobilizedBody(w.flap_body);
  const SimTK::Transform& X_GF = flap.getBodyTransform(s);
  const SimTK::Vec3 axis = X_GF.R() * SimTK::Vec3(w.flap_axis_in_flap_body);
  const SimTK::Vec3 hinge = X_GF * w.hinge_in_flap_body;
  const SimTK::Vec3 moment_about_hinge =
      out.moment_about_wing_origin + SimTK::cross(X_GW.p() - hinge, out.force_in_ground);
  out.flap_moment = SimTK::dot(moment_about_hinge, axis);

  const SimTK::Vec3 span = X_GW.R().y();
  const SimTK::Vec3 e_f = SimTK::cross(axis, span);
  const double e_norm = e_f.norm();
  const double phidot = matter_.getMobilizedBody(w.flap_mobilizer).getOneU(s, 0);
  const double dir = phidot > 0 ? 1.0 : (phidot < 0 ? -1.0 : 0.0);
  out.drag = e_norm > 0 ? -SimTK::dot(out.force_in_ground, e_f / e_norm) * dir : 0;
  return out;
}

}  // namespace flapbody
