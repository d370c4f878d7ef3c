#include "contact/rrlinear.hpp"
#include "contact/contact_group.hpp"

namespace talus {

namespace {
double rolling_radius(const InitContext& c) {
  return c.type == ContactType::BallFacet ? c.r1 : c.r1 * c.r2 / (c.r1 + c.r2);
}
}  // namespace

const std::vector<Field<RRLinearShared>>& RRLinearModel::shared_fields() {
  using P = RRLinearShared;
  static const std::vector<Field<P>> f = [] {
    auto v = inherited_fields<P>(linear_shared_fields());
    v.push_back(prop(&P::rr_fric, "rr_fric", "-", 0, 0, kInf,
                     "rolling friction coefficient mu_r", Inherit::Min));
    return v;
  }();
  return f;
}

const std::vector<Field<RRLinearState>>& RRLinearModel::fields() {
  using S = RRLinearState;
  static const std::vector<Field<S>> f = [] {
    auto v = inherited_fields<S>(linear_fields());
    v.push_back(state(&S::rr_kr, "rr_kr", "N m/rad", "rolling stiffness ks Rbar^2"));
    v.push_back(state_vec(&S::rr_moment, "rr_moment", "N m", "rolling moment on piece 2"));
    v.push_back(state_int(&S::rr_slip, "rr_slip", "1 while the rolling moment is at its limit"));
    return v;
  }();
  return f;
}

void RRLinearModel::init(State& s, const Shared& p, const InitContext& c) {
  linear_init(s, p, c);
  const double rbar = rolling_radius(c);
  s.rr_kr = s.ks * rbar * rbar;
}

void RRLinearModel::force(State& s, const Shared& p, const Kinematics& k, ForceResult& out) {
  linear_force(s, p, k, out);
  if (s.fn <= 0 && k.gap - p.rgap >= 0) {
    s.rr_moment.setZero();
    s.rr_slip = 0;
    return;
  }
  // Rbar from the current radii (identical to the one used at creation).
  const double rbar = k.type == ContactType::BallFacet ? k.r1 : k.r1 * k.r2 / (k.r1 + k.r2);
  const Vec3 wb = k.wrel - k.wrel.dot(k.n) * k.n;  // relative bend rate
  const Vec3 dtheta = wb * k.dt;
  const Vec3 m_rot = rotate_into_plane(s.rr_moment, k);
  Vec3 m = m_rot - s.rr_kr * dtheta;
  const double limit = p.rr_fric * rbar * s.fn;
  const double mag = m.norm();
  s.rr_slip = 0;
  if (mag > limit) {
    s.rr_slip = 1;
    m = mag > 0 ? Vec3(m * (limit / mag)) : Vec3::Zero();
    // Plastic rolling: the rotation not stored in the spring dissipates energy.
    const Vec3 elastic = s.rr_kr > 0 ? Vec3((m_rot - m) / s.rr_kr) : Vec3::Zero();
    out.de_slip += -0.5 * (m_rot + m).dot(dtheta - elastic);
  }
  s.rr_moment = m;
  out.moment = m;
  out.k_rot = s.rr_kr;
}

double RRLinearModel::strain_energy(const State& s, const Shared&, const ContactGeometry&) {
  return linear_energy(s) + (s.rr_kr > 0 ? 0.5 * s.rr_moment.squaredNorm() / s.rr_kr : 0);
}

// The contact loop is compiled here, beside the force law, so that the law inlines into it.
template class ContactGroup<RRLinearModel>;

}  // namespace talus
