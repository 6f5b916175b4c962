// Self-collision with FCL on the URDF primitives of data/domo.urdf.
#include "domo/body/self_collision.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace domo::body {

namespace {

struct Object {
  int link = -1;
  Iso3 T_link_shape = Iso3::Identity();
  std::unique_ptr<fcl::CollisionObjectd> fcl_object;
};

std::shared_ptr<fcl::CollisionGeometryd> makeGeometry(const CollisionShape& s) {
  switch (s.type) {
    case CollisionShape::Type::box: return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case CollisionShape::Type::cylinder: return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
    case CollisionShape::Type::sphere: break;
  }
  return std::make_shared<fcl::Sphered>(s.size.x());
}

// The arm of a link: 0 right, 1 left, −1 body. An arm is the subtree below its shoulder pitch joint.
int armOf(const RobotModel& model, int link, const std::array<int, 2>& arm_roots) {
  for (int s = 0; s < 2; ++s) {
    if (model.isAncestor(arm_roots[static_cast<std::size_t>(s)], link)) return s;
  }
  return -1;
}

}  // namespace

struct SelfCollision::Impl {
  const RobotModel* model;
  SelfCollisionParams params;
  RobotData data;
  std::vector<Object> objects;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // indices into objects

  Impl(const RobotModel& m, const SelfCollisionParams& p) : model(&m), params(p), data(m) {}

  LinkPair linkPair(std::size_t a, std::size_t b) const {
    LinkPair lp;
    lp.link_a = objects[a].link;
    lp.link_b = objects[b].link;
    lp.name_a = model->link(lp.link_a).name;
    lp.name_b = model->link(lp.link_b).name;
    return lp;
  }
};

SelfCollision::SelfCollision(const RobotModel& model, const SelfCollisionParams& params)
    : impl_(std::make_unique<Impl>(model, params)) {
  if (!std::isfinite(params.contact_margin) || params.contact_margin < 0.0) {
    throw std::invalid_argument("SelfCollisionParams: contact_margin must be finite and >= 0");
  }
  const std::array<int, 2> arm_roots = {model.joint(model.modelJoint(Joint::right_shoulder_pitch)).child_link,
                                        model.joint(model.modelJoint(Joint::left_shoulder_pitch)).child_link};
  std::vector<int> group;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (const CollisionShape& s : model.links()[l].collisions) {
      Object o;
      o.link = static_cast<int>(l);
      o.T_link_shape = s.origin;
      o.fcl_object = std::make_unique<fcl::CollisionObjectd>(makeGeometry(s));
      impl_->objects.push_back(std::move(o));
      group.push_back(armOf(model, static_cast<int>(l), arm_roots));
    }
  }
  const std::size_t n = impl_->objects.size();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const int ga = group[a], gb = group[b];
      const bool arm_body = (ga < 0) != (gb < 0);
      const bool arm_arm = ga >= 0 && gb >= 0 && ga != gb;
      if ((arm_body && params.arm_vs_body) || (arm_arm && params.arm_vs_arm)) impl_->pairs.emplace_back(a, b);
    }
  }
}

SelfCollision::~SelfCollision() = default;
SelfCollision::SelfCollision(SelfCollision&&) noexcept = default;
SelfCollision& SelfCollision::operator=(SelfCollision&&) noexcept = default;

const SelfCollisionParams& SelfCollision::params() const noexcept { return impl_->params; }

std::vector<LinkPair> SelfCollision::checkedPairs() const {
  std::vector<LinkPair> out;
  for (const auto& [a, b] : impl_->pairs) out.push_back(impl_->linkPair(a, b));
  return out;
}

SelfCollisionResult SelfCollision::check(const Eigen::Ref<const VecX>& q) {
  forwardKinematics(*impl_->model, impl_->data, q);
  return check(impl_->data);
}

SelfCollisionResult SelfCollision::check(const RobotData& data) {
  Impl& im = *impl_;
  for (Object& o : im.objects) {
    const Iso3 T = data.link_poses[static_cast<std::size_t>(o.link)] * o.T_link_shape;
    o.fcl_object->setTransform(T.linear(), T.translation());
    o.fcl_object->computeAABB();
  }
  SelfCollisionResult result;
  result.min_distance = std::numeric_limits<double>::infinity();
  fcl::CollisionRequestd creq;
  fcl::DistanceRequestd dreq;
  dreq.enable_signed_distance = true;
  for (const auto& [a, b] : im.pairs) {
    const fcl::CollisionObjectd* oa = im.objects[a].fcl_object.get();
    const fcl::CollisionObjectd* ob = im.objects[b].fcl_object.get();
    bool hit = false;
    double d = std::numeric_limits<double>::infinity();
    fcl::CollisionResultd cres;
    fcl::collide(oa, ob, creq, cres);
    hit = cres.isCollision();
    if (im.params.compute_distance || (!hit && im.params.contact_margin > 0.0)) {
      fcl::DistanceResultd dres;
      fcl::distance(oa, ob, dreq, dres);
      d = dres.min_distance;
      if (hit && d > 0.0) d = 0.0;  // FCL's signed distance is not defined for every primitive pair
      if (!hit && d < im.params.contact_margin) hit = true;
    } else if (hit) {
      d = 0.0;
    }
    if (hit) {
      // one entry per link pair, even if several of their shapes touch
      const int la = im.objects[a].link, lb = im.objects[b].link;
      bool seen = false;
      for (const LinkPair& p : result.colliding) seen = seen || (p.link_a == la && p.link_b == lb);
      if (!seen) result.colliding.push_back(im.linkPair(a, b));
    }
    if (d < result.min_distance) {
      result.min_distance = d;
      result.closest = im.linkPair(a, b);
    }
  }
  return result;
}

}  // namespace domo::body
