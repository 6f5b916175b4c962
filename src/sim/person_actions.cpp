// The person's behaviours (PersonSpec::script, SimPerson::enqueue): one step of the running
// action, at the physics rate (docs/sim.md "The person"). No allocation.
#include <algorithm>
#include <cmath>

#include "domo/body/joints.hpp"
#include "object_geometry.hpp"
#include "person_model.hpp"
#include "person_motion.hpp"

namespace domo::sim::detail {

void PersonModel::drawPress(const PersonAction& a, bool pull, double t) noexcept {
  const std::array<double, 2>& f = pull ? a.pull_force : a.press_force;
  press_peak_ = f[1] > f[0] ? rng_.uniform(f[0], f[1]) : f[0];
  press_rise_ = a.press_time[1] > a.press_time[0] ? rng_.uniform(a.press_time[0], a.press_time[1]) : a.press_time[0];
  press_offset_ = 0.0;
  press_felt_ = 0.0;
  press_measured_max_ = 0.0;
  press_cycle_start_ = t;
}

void PersonModel::stepAction(double t, double dt,
                             const actuation::JointArray<actuation::JointMeasurement>& joints) noexcept {
  const PersonAction& a = actions_[current_];
  const int h = handIndex(a.hand);
  const std::size_t hi = static_cast<std::size_t>(h);
  const double ta = t - action_start_;
  const double tp = t - phase_start_;
  auto toPhase = [&](Phase p) {
    phase_ = p;
    phase_start_ = t;
    from_pos_[hi] = hand_pos_[hi];
    from_quat_[hi] = hand_quat_[hi];
  };
  auto moveHand = [&](double duration) {
    const double s = minimumJerk(duration > 0 ? tp / duration : 1.0);
    setHandTarget(h, from_pos_[hi] + s * (to_pos_[hi] - from_pos_[hi]), slerp(from_quat_[hi], to_quat_[hi], s));
    return tp >= duration;
  };
  auto retractTarget = [&]() {
    restPose(h, to_pos_[hi], to_quat_[hi]);
    if (held_[hi] >= 0) {
      // Keep a held object in front of the body at waist height.
      to_pos_[hi] = shoulder(h) + 0.3 * forward_ + Vec3(0, 0, -0.3);
      to_quat_[hi] = from_quat_[hi];
    }
  };
  // The end of an action that moves the hand: done (succeeded) or retract (gave up), the hand to rest.
  auto endWith = [&](Phase p) {
    toPhase(p);
    retractTarget();
  };
  auto finishRetracting = [&]() {  // in done or retract: move to rest, then finish; false in other phases
    if (phase_ != Phase::done && phase_ != Phase::retract) return false;
    const bool succeeded = phase_ == Phase::done;
    if (moveHand(kRetractTime)) finishAction(t, succeeded);
    return true;
  };
  const ObjectIds* obj = target_object_ >= 0 ? &world_.objects()[static_cast<std::size_t>(target_object_)] : nullptr;

  switch (a.type) {
    case PersonAction::Type::wait:
      if (ta >= a.duration) finishAction(t, true);
      return;
    case PersonAction::Type::wait_held:
    case PersonAction::Type::wait_released: {
      // What the person sees: a robot hand touching the object (a contact force of more than
      // kTouchForce from either hand) while neither of the person's hands holds it, for kWatchTime.
      if (!obj || ta >= a.timeout) {
        finishAction(t, false);
        return;
      }
      constexpr double kTouchForce = 0.2;  // N
      constexpr double kWatchTime = 0.5;   // s
      const bool by_person = held_[0] == target_object_ || held_[1] == target_object_;
      const bool touched = world_.handContactForceOn(0, obj->body).norm() > kTouchForce ||
                           world_.handContactForceOn(1, obj->body).norm() > kTouchForce;
      const bool wanted = a.type == PersonAction::Type::wait_held ? touched && !by_person : !touched;
      if (!wanted) {
        still_since_ = -1.0;  // the watch restarts
      } else if (still_since_ < 0.0) {
        still_since_ = t;
      } else if (t - still_since_ >= kWatchTime) {
        finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::say: {
      // Speaking takes about 0.35 s per word.
      int words = 1;
      for (char c : a.text) words += c == ' ';
      if (ta >= 0.35 * words) finishAction(t, true);
      return;
    }
    case PersonAction::Type::move_to: {
      const double s = minimumJerk(a.duration > 0 ? ta / a.duration : 1.0);
      feet_ = move_from_ + s * (move_to_ - move_from_);
      heading_offset_ = yaw_from_ + s * (yaw_to_ - yaw_from_);
      placeBody(t);
      if (ta >= a.duration) finishAction(t, true);
      return;
    }
    case PersonAction::Type::wander: {
      // Legs at 0.5 m/s to random points of the area, with pauses of 0.5-1.5 s.
      if (t >= wander_next_) {
        move_from_ = feet_;
        const Vec3 lo = a.area_min, hi2 = a.area_max;
        move_to_ = Vec3(rng_.uniform(std::min(lo.x(), hi2.x()), std::max(lo.x(), hi2.x()) + 1e-9),
                        rng_.uniform(std::min(lo.y(), hi2.y()), std::max(lo.y(), hi2.y()) + 1e-9), floor_z_);
        const double leg = (move_to_ - move_from_).norm() / 0.5 + 0.3;
        yaw_from_ = t;  // leg start time
        yaw_to_ = leg;  // leg duration
        wander_next_ = t + leg + rng_.uniform(0.5, 1.5);
      }
      const double s = minimumJerk(yaw_to_ > 0 ? (t - yaw_from_) / yaw_to_ : 1.0);
      feet_ = move_from_ + s * (move_to_ - move_from_);
      placeBody(t);
      if (ta >= a.duration) {
        heading_offset_ = spec_.yaw;
        finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::wave: {
      const Vec3 left(-forward_.y(), forward_.x(), 0.0);
      const Vec3 outward = h == 0 ? -left : left;
      const Vec3 raised = shoulder(h) + Vec3(0, 0, 0.3) + 0.12 * outward + 0.12 * forward_;
      Mat3 R;
      R.col(2) = Vec3::UnitZ();  // fingers up
      R.col(0) = forward_;       // palm toward the robot
      R.col(1) = R.col(2).cross(R.col(0));
      const Quat up(R);
      if (phase_ == Phase::start) {
        to_pos_[hi] = raised;
        to_quat_[hi] = up;
        if (moveHand(0.6)) toPhase(Phase::present);
      } else if (phase_ == Phase::present) {
        const double w = 2.0 * M_PI * a.frequency * tp;
        const double swing = std::sin(w);
        const Quat tilt(Eigen::AngleAxisd(0.35 * swing, forward_));
        setHandTarget(h, raised + 0.1 * swing * outward, tilt * up);
        if (tp >= a.duration) {
          toPhase(Phase::retract);
          restPose(h, to_pos_[hi], to_quat_[hi]);
        }
      } else {
        if (moveHand(0.6)) finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::present: {
      if (phase_ == Phase::start) {
        to_pos_[hi] = a.position;
        to_quat_[hi] = from_quat_[hi];
        if (moveHand(1.0)) toPhase(Phase::present);
      } else if (tp >= a.duration) {
        finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::retract: {
      if (phase_ == Phase::start) {
        retractTarget();
        phase_ = Phase::retract;
      }
      if (moveHand(a.duration)) finishAction(t, true);
      return;
    }
    case PersonAction::Type::pick_up:
    case PersonAction::Type::take_away: {
      if (!obj) {
        finishAction(t, false);
        return;
      }
      if (phase_ == Phase::start) {
        // Reach the object from the person's side: palm 3 cm short of the object's centre.
        const Vec3 po = world_.bodyPose(obj->body).translation();
        const Vec3 dir = (shoulder(h) - po).normalized();
        to_pos_[hi] = po + 0.03 * dir;
        Mat3 R;
        R.col(0) = -dir;  // palm toward the object
        R.col(2) = (Vec3::UnitZ() - Vec3::UnitZ().dot(R.col(0)) * R.col(0)).normalized();
        R.col(1) = R.col(2).cross(R.col(0));
        to_quat_[hi] = Quat(R);
        if (moveHand(kApproachTime)) {
          grip(h, target_object_);
          toPhase(Phase::retract);
          if (a.type == PersonAction::Type::pick_up) {
            to_pos_[hi] = shoulder(h) + 0.3 * forward_ + Vec3(0, 0, -0.3);
            to_quat_[hi] = hand_quat_[hi];
          } else {
            retractTarget();
          }
        }
      } else if (moveHand(kRetractTime)) {
        finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::hand_over: {
      if (phase_ == Phase::start) {
        if (!obj || held_[hi] != target_object_) {
          finishAction(t, false);  // nothing to hand over
          return;
        }
        // Hold it out in front while waiting for the robot's hand.
        to_pos_[hi] = shoulder(h) + 0.3 * forward_ + Vec3(0, 0, -0.25);
        to_quat_[hi] = from_quat_[hi];
        moveHand(0.8);
        if (tp >= 0.8 && robotHandReady(target_side_, t, joints)) {
          // Target: the object's axis along the palm's width (palm-link x), centred at the grasp
          // point, then rotated by the person's orientation error (§8.3.1).
          const int palm = world_.palmBody(target_side_);
          const Iso3 T_W_palm = world_.bodyPose(palm);
          double r = 0.5 * obj->spec.diameter;
          Vec3 axis = T_W_palm.rotation() * Vec3::UnitX();
          const Iso3 T_W_O = world_.bodyPose(obj->body);
          const Vec3 z_now = T_W_O.rotation() * Vec3::UnitZ();
          if (axis.dot(z_now) < 0) axis = -axis;
          Quat align = Quat::FromTwoVectors(z_now, axis) * Quat(T_W_O.rotation());
          const bool boxy = obj->spec.kind == ObjectKind::box || obj->spec.kind == ObjectKind::cracker_box;
          if (boxy) {
            // A box is laid flat on the palm: turn it about its long axis (the smallest turn) so that a
            // face lies against the palm, and seat it by that face's half-extent, not a diameter.
            const Vec3 normal = T_W_palm.rotation() * Vec3::UnitY();
            const Mat3 Ra = align.toRotationMatrix();
            const double angle_x = std::atan2(Ra.col(0).cross(normal).dot(axis), Ra.col(0).dot(normal));
            const double quarter = M_PI / 2.0;
            const double k = std::round(angle_x / quarter);
            const double turn = angle_x - k * quarter;  // in [−45°, 45°]
            align = Quat(Eigen::AngleAxisd(turn, axis)) * align;
            r = 0.5 * ((static_cast<long>(k) % 2 == 0) ? obj->spec.size.x() : obj->spec.size.y());
          }
          const Vec3 grasp = T_W_palm * world_.graspPointInPalm(target_side_, r);
          // Error: angle ~ N(0, σ) about a random axis perpendicular to the object's axis.
          Vec3 perp = rng_.unitVector();
          perp -= perp.dot(axis) * axis;
          if (perp.norm() < 1e-6) perp = axis.unitOrthogonal();
          perp.normalize();
          const double err = a.presentation_error_deg ? *a.presentation_error_deg * M_PI / 180.0
                                                      : rng_.normal(0.0, a.orientation_error_deg * M_PI / 180.0);
          last_error_ = std::abs(err);
          error_rotation_ = Quat(Eigen::AngleAxisd(err, perp));
          target_pose_ = Iso3::Identity();
          target_pose_.linear() = (error_rotation_ * align).toRotationMatrix();
          target_pose_.translation() = grasp;
          // Pre-pose: 20 cm out along the palm normal (the object turned there, clear of the fingers); the
          // press goes the other way, into the palm.
          Iso3 pre = target_pose_;
          pre.translation() += kPrePoseDistance * (T_W_palm.rotation() * Vec3::UnitY());
          press_dir_ = -(T_W_palm.rotation() * Vec3::UnitY());
          toPhase(Phase::approach);
          handForObjectPose(h, pre, to_pos_[hi], to_quat_[hi]);
        } else if (ta > a.timeout) {
          endWith(Phase::retract);
        }
      } else if (phase_ == Phase::approach) {
        if (moveHand(kApproachTime)) {
          toPhase(Phase::present);
          handForObjectPose(h, target_pose_, to_pos_[hi], to_quat_[hi]);
        }
      } else if (phase_ == Phase::present) {
        // Bring the object to the grasp point, then press it into the palm.
        if (moveHand(kInsertTime)) {
          drawPress(a, false, t);
          toPhase(Phase::press);
        } else if (ta > a.timeout) {
          endWith(Phase::retract);
        }
      } else if (phase_ == Phase::press) {
        // The person regulates the force the object presses into the palm (pressProfile: a seeded peak
        // and rise time, then a supporting force) by moving the hand along the press direction, and so
        // follows a palm that yields (docs/sim.md "The person").
        // A hand that has not closed after the press and kRepressWait of support is pressed again.
        if (t - press_cycle_start_ > 3.0 * press_rise_ + kRepressWait) press_cycle_start_ = t;
        const double wanted = pressProfile(t - press_cycle_start_, press_peak_, press_rise_, a.support_force);
        const double felt = -world_.handContactForceOn(target_side_, obj->body).dot(press_dir_);
        press_felt_ += (1.0 - std::exp(-dt / kPressFeltTime)) * (felt - press_felt_);  // contacts chatter
        press_measured_max_ = std::max(press_measured_max_, press_felt_);
        press_offset_ = std::clamp(press_offset_ + dt * kPressAdmittance * (wanted - felt), -0.005, kMaxPressTravel);
        Iso3 pressed = target_pose_;
        pressed.translation() += press_offset_ * press_dir_;
        handForObjectPose(h, pressed, to_pos_[hi], to_quat_[hi]);
        setHandTarget(h, to_pos_[hi], to_quat_[hi]);
        if (robotGrasping(target_side_, target_object_, joints)) {
          if (still_since_ < 0) still_since_ = t;
          if (t - still_since_ >= kGraspHoldTime) {
            releaseGrip(h);
            toPhase(Phase::release);
          }
        } else {
          still_since_ = -1.0;
        }
        if (phase_ == Phase::press && ta > a.timeout) {
          endWith(Phase::retract);
        }
      } else if (phase_ == Phase::release) {
        // Let go, then pull the hand back 10 cm toward the body before retracting.
        to_pos_[hi] = from_pos_[hi] + 0.1 * (shoulder(h) - from_pos_[hi]).normalized();
        to_quat_[hi] = from_quat_[hi];
        if (tp > 0.3 && moveHand(0.7)) {
          endWith(Phase::done);
        }
      } else {
        finishRetracting();
      }
      return;
    }
    case PersonAction::Type::take_back: {
      if (!obj) {
        finishAction(t, false);
        return;
      }
      if (phase_ == Phase::start) {
        const bool offered = robotGrasping(target_side_, target_object_, joints);
        Vec3 w;
        const int palm = world_.palmBody(target_side_);
        const bool still = bodyLinearVelocity(world_, palm, &w).norm() < kStillSpeed && w.norm() < kStillAngular;
        const Vec3 pp = world_.bodyPose(palm).translation();
        const bool extended = pp.x() > kExtendedForward;
        if (offered && still && extended) {
          if (still_since_ < 0) still_since_ = t;
        } else {
          still_since_ = -1.0;
        }
        if (still_since_ >= 0 && t - still_since_ >= kStillTime) {
          const Vec3 po = world_.bodyPose(obj->body) * objectFeaturePoint(obj->spec);
          const Vec3 dir = (shoulder(h) - po).normalized();
          to_pos_[hi] = po + 0.03 * dir;
          Mat3 R;
          R.col(0) = -dir;
          R.col(2) = (Vec3::UnitZ() - Vec3::UnitZ().dot(R.col(0)) * R.col(0)).normalized();
          R.col(1) = R.col(2).cross(R.col(0));
          to_quat_[hi] = Quat(R);
          toPhase(Phase::approach);
        } else if (ta > a.timeout) {
          finishAction(t, false);
        }
      } else if (phase_ == Phase::approach) {
        if (moveHand(kApproachTime)) {
          drawPress(a, true, t);
          anchor_local_ = objectFeaturePoint(obj->spec);
          toPhase(Phase::wait_robot);
        }
      } else if (phase_ == Phase::wait_robot) {
        // Take hold and pull the object toward oneself (pressProfile to the drawn peak, held) until the
        // robot's hand opens; then keep it.
        const Iso3 T_W_O = world_.bodyPose(obj->body);
        const Vec3 p = T_W_O * anchor_local_;
        if (fingersOpen(target_side_, joints)) {
          grip(h, target_object_);
          endWith(Phase::done);
        } else if (ta > a.timeout) {
          endWith(Phase::retract);
        } else {
          const Vec3 to_person = Vec3(feet_.x() - p.x(), feet_.y() - p.y(), 0.0).normalized();
          // Tugs: pull to the peak and relax, again after kRepressWait, until the hand gives.
          if (t - press_cycle_start_ > 3.0 * press_rise_ + kRepressWait) press_cycle_start_ = t;
          const double pull = pressProfile(t - press_cycle_start_, press_peak_, press_rise_, 0.0);
          press_dir_ = to_person;
          press_measured_max_ = std::max(press_measured_max_, pull);
          world_.addForce(obj->body, pull * to_person, p);
          force_body_ = obj->body;
          setHandTarget(h, p + 0.03 * (shoulder(h) - p).normalized(), hand_quat_[hi]);
        }
      } else {
        finishRetracting();
      }
      return;
    }
    case PersonAction::Type::displace_object: {
      // Grips the object (a spring-damper on its centre), moves the grip `distance` toward themselves
      // (minimum jerk over kDisplaceTime), holds it there until `duration`, then lets go (the grip
      // loosening over kDisplaceTime/2) and retracts.
      if (!obj) {
        finishAction(t, false);
        return;
      }
      const int body_id = obj->body;
      const Vec3 p = world_.bodyPose(body_id).translation();
      if (phase_ == Phase::start) {
        const Vec3 dir = (shoulder(h) - p).normalized();
        to_pos_[hi] = p + 0.05 * dir;
        to_quat_[hi] = from_quat_[hi];
        if (moveHand(0.8)) {
          toPhase(Phase::present);
          anchor_ = p;
          anchor_local_ = Vec3(feet_.x() - p.x(), feet_.y() - p.y(), 0.0).normalized();  // toward the person
        }
      } else if (phase_ == Phase::present) {
        const Vec3 goal = anchor_ + a.distance * minimumJerk(std::min(1.0, tp / kDisplaceTime)) * anchor_local_;
        const Vec3 v = bodyLinearVelocity(world_, body_id);
        // the grip loosens over kDisplaceTime/2 at the end (a hand opening, not a step)
        const double hold = std::max(a.duration, kDisplaceTime);
        const double grip = std::clamp((hold + 0.5 * kDisplaceTime - tp) / (0.5 * kDisplaceTime), 0.0, 1.0);
        Vec3 f = grip * (a.stiffness * (goal - p) - 2.0 * std::sqrt(a.stiffness) * v);
        if (f.norm() > kMaxForce) f *= kMaxForce / f.norm();
        world_.addForce(body_id, f, p);
        force_body_ = body_id;
        setHandTarget(h, p + 0.05 * (shoulder(h) - p).normalized(), hand_quat_[hi]);
        if (tp >= hold + 0.5 * kDisplaceTime) endWith(Phase::retract);
      } else if (moveHand(kRetractTime)) {
        finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::push_arm:
    case PersonAction::Type::grab_arm:
    case PersonAction::Type::pull_object: {
      const bool pull = a.type == PersonAction::Type::pull_object;
      int body_id = -1;
      if (pull) {
        if (!obj) {
          finishAction(t, false);
          return;
        }
        body_id = obj->body;
      } else {
        body_id =
            a.type == PersonAction::Type::push_arm ? world_.forearmBody(target_side_) : world_.palmBody(target_side_);
      }
      if (body_id < 0) {
        finishAction(t, false);
        return;
      }
      const Iso3 T_W_B = world_.bodyPose(body_id);
      if (phase_ == Phase::start) {
        // The contact point: forearm middle, wrist (palm origin) or the object's centre.
        anchor_local_ = a.type == PersonAction::Type::push_arm ? Vec3(0, 0, -0.135) : Vec3::Zero();
        const Vec3 p = T_W_B * anchor_local_;
        const Vec3 dir = (shoulder(h) - p).normalized();
        to_pos_[hi] = p + 0.05 * dir;
        to_quat_[hi] = from_quat_[hi];
        if (moveHand(0.8)) {
          toPhase(Phase::present);
          anchor_ = T_W_B * anchor_local_;
        }
      } else if (phase_ == Phase::present) {
        const Vec3 p = T_W_B * anchor_local_;
        const Vec3 to_person = Vec3(feet_.x() - p.x(), feet_.y() - p.y(), 0.0).normalized();
        const double ramp = std::min(1.0, tp / 0.2) * std::min(1.0, std::max(0.0, (a.duration - tp) / 0.2));
        Vec3 f = Vec3::Zero();
        if (a.type == PersonAction::Type::push_arm) {
          f = -a.force * ramp * to_person;  // push away from the person
        } else if (pull) {
          f = a.force * ramp * to_person;  // pull toward the person
        } else {
          // Grab: hold the wrist where it was grabbed (spring-damper).
          const Vec3 v = bodyLinearVelocity(world_, body_id);
          f = a.stiffness * (anchor_ - p) - 2.0 * std::sqrt(a.stiffness) * v;
        }
        if (f.norm() > kMaxForce) f *= kMaxForce / f.norm();
        world_.addForce(body_id, f, p);
        force_body_ = body_id;
        setHandTarget(h, p + 0.05 * (shoulder(h) - p).normalized(), hand_quat_[hi]);
        if (tp >= a.duration) {
          endWith(Phase::retract);
        }
      } else if (moveHand(kRetractTime)) {
        finishAction(t, true);
      }
      return;
    }
  }
}

}  // namespace domo::sim::detail
