#include "support/tip_use_rig.hpp"

namespace domo::examples {

GoalWriter::GoalWriter(slate::Process& p, slate::Wire<skills::TipUseGoal>& wire) : Module(p, "GoalWriter") {
  w_ = writes(wire);
  addThread("write", 10, [this] { w_.write(goal); });
}

ToolWiggleSetup TipUseRig::wiggleSetup(const TipUseSetup& t) {
  ToolWiggleSetup s;
  s.calibration_seed = t.calibration_seed;
  s.perfect_calibration = t.perfect_calibration;
  s.image_width = t.image_width;
  s.kind = "mixing_spoon";
  s.diameter = 0.022;
  s.hold_head = false;                  // WatchHand moves the head
  s.wrist_W = Vec3(0.36, -0.20, 0.20);  // the hand starts away from the presentation posture
  s.wrist = Vec2(0.0, 0.0);
  s.gaze_H = Vec3::Zero();
  s.prior_category = t.prior_category;
  s.add_modules = [this](ToolWiggleRig& r, const skills::BodyModules& body, const skills::ArmPrimitives& arm) {
    // TipPriors' x_q with a prior category, else a wire that never has one (the free wiggle)
    prior = r.tip_priors ? &r.tip_priors->output() : &r.process->wire<skills::ObjectTip>("TipUseRig.NoPrior");
    present = &r.process->add<skills::PostureMove>(body, body::Side::right);
    skills::WatchHandParams wp;
    wp.head.reference_width = r.robot.eyeIntrinsics().width;
    watch = &r.process->add<skills::WatchHand>(*r.bridge, r.kit.arm(body::Side::right), wp);
    servo = &r.process->add<skills::TipServo>(body, body::Side::right, &r.estimate->output(), sightings,
                                              r.robot.eyeIntrinsics(), servo_params);
    skills::TipUseParams tp = params;
    tp.camera = r.robot.eyeIntrinsics();
    use = &r.process->add<skills::TipUse>(
        skills::TipUseModules{arm, *prior, *present, *watch, *r.wiggle, *r.estimate, *servo}, tp);
    grasp = &arm.grasp.output();
    request = &r.process->add<skills::TaskRequest>("TipUseRequest", arm.task, *use);
    goal = &r.process->add<GoalWriter>(use->goal());
  };
  return s;
}

TipUseRig::TipUseRig(const TipUseSetup& setup)
    : params(setup.params), servo_params(setup.servo), rig(wiggleSetup(setup)) {}

bool TipUseRig::untilControl(double seconds) {
  return runUntil(seconds, [&] { return use->stage() == slate::Stage::control; });
}

Vec3 TipUseRig::estimatedTipW() const {
  const body::ArmModel::ArmVec q = rig.bridge->state().angle.head<6>();  // the measured arm as of the last cycle
  return rig.kit.arm(body::Side::right).arm().handPose(q) * use->tip().tip_H.value;
}

void TipUseRig::setGoal(const Vec3& tip_W, bool final) {
  goal->goal.target.valid = true;
  goal->goal.target.tip_W = tip_W;
  goal->goal.final = final;
}

std::string TipUseRig::armOwner() const { return rig.bridge->ownerName(robot::Resource::right_arm); }

}  // namespace domo::examples
