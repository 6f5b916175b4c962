// VocalRequest (thesis §8.1.4) on the KinematicRobot test double: a command heard through the
// text channel or the microphone raises the commanded module until it owns its arm, the phrase is
// repeated through the Voice resource, "stop" and new commands end the raise, speech without the
// prefix is ignored, the run is deterministic on a stepped clock and the tick allocates nothing.
#include "domo/speech/vocal_request.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include "domo/slate/slate.hpp"
#include "speech_test_util.hpp"

namespace domo::speech {
namespace {

using robot::Resource;

// A stand-in for a task skill: competes for the right arm with a fixed priority and writes a hold
// command every cycle (a request).
class ArmHolder final : public slate::Module {
 public:
  ArmHolder(slate::Process& p, robot::RobotBridge& bridge, const std::string& name, double priority)
      : Module(p, name), arm_(bridge.claimArm(*this, body::Side::right, priority)) {
    addThread("hold", 10, [this] {
      robot::ArmCommand c;
      for (auto& j : c.joints) {
        j.mode = robot::JointMode::angle;
        j.stiffness = 0.5;
      }
      arm_.write(c);
    });
  }

 private:
  slate::Writer<robot::ArmCommand> arm_;
};

struct Rig {
  SteppedClock clock;
  robot::KinematicRobot robot;
  slate::Process p{clock};
  robot::RobotBridge bridge{p, robot};
  ArmHolder& rest;
  ArmHolder& grasp;
  ArmHolder& give;
  VocalRequest& vocal;
  std::vector<std::int16_t> microphone;  // what the microphone hears, from t = 0 (16 kHz)

  static VocalRequestParams textOnly() {
    VocalRequestParams v;
    v.listen = false;
    v.request_ms = 2000;
    return v;
  }
  explicit Rig(const VocalRequestParams& params = textOnly(), const robot::KinematicRobotParams& rp = {})
      : robot(rp),
        rest(p.add<ArmHolder>(bridge, "ArmRest", 1.0)),
        grasp(p.add<ArmHolder>(bridge, "AssistedGrasp", 0.5)),
        give(p.add<ArmHolder>(bridge, "AssistedGive", 0.6)),
        vocal(p.add<VocalRequest>(bridge, robot, params)) {
    clock.attach(robot);
    vocal.bind(Command::hold, grasp);
    vocal.bind(Command::take, grasp);
    vocal.bind(Command::give, give);
    robot.setAudioScript([this](double t, std::int16_t* s, std::size_t n) {
      const auto first = static_cast<std::size_t>(std::llround(t * 16000.0));
      for (std::size_t i = 0; i < n; ++i) s[i] = first + i < microphone.size() ? microphone[first + i] : 0;
    });
  }
  slate::ModuleId arm() const { return bridge.owner(Resource::right_arm); }
};

// A microphone recording of `seconds` with a noise floor (RMS 100, about 30 dB below espeak's voice)
// and phrases spoken at given times.
std::vector<std::int16_t> recording(double seconds, const std::vector<std::pair<double, std::string>>& speech,
                                    const char* voice = "en-us") {
  auto mic = testutil::whiteNoise(static_cast<std::size_t>(seconds * 16000), 100.0, 42);
  SynthesizerParams sp;
  sp.voice = voice;
  const SpeechSynthesizer tts(sp);
  for (const auto& [t, text] : speech) {
    const auto s = tts.synthesize(text);
    const auto at = static_cast<std::size_t>(t * 16000);
    for (std::size_t i = 0; i < s.size() && at + i < mic.size(); ++i) {
      mic[at + i] = static_cast<std::int16_t>(std::clamp(mic[at + i] + static_cast<int>(s[i]), -32768, 32767));
    }
  }
  return mic;
}

TEST(VocalRequest, TextRequestRaisesTheCommandedModuleAndRepeatsThePhrase) {
  Rig r;
  r.p.runFor(0.5);
  EXPECT_EQ(r.arm(), r.rest.id());  // the highest fixed priority
  ASSERT_TRUE(r.vocal.hear("Domo, hold this."));
  r.p.runCycles(1);  // heard, raised and arbitrated in this cycle
  EXPECT_TRUE(r.vocal.requested(Command::hold));
  EXPECT_FALSE(r.vocal.requested(Command::give));
  EXPECT_EQ(r.arm(), r.grasp.id());
  EXPECT_DOUBLE_EQ(r.bridge.arbitrator(Resource::right_arm).lastPriority(r.grasp.id()), 0.5 + 10.0);
  const VocalCommand& c = r.vocal.commandWire().value();
  EXPECT_EQ(c.sequence, 1u);
  EXPECT_EQ(c.command, Command::hold);
  EXPECT_EQ(c.phrase_text.view(), "hold this");
  EXPECT_TRUE(c.from_text);
  EXPECT_DOUBLE_EQ(c.stamp, 0.5);
  r.p.runCycles(2);
  // §8.1.4: "Domo repeats the phrase" — without the prefix, so it cannot command itself.
  const auto said = r.robot.spoken();
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0], "hold this");
  EXPECT_EQ(r.vocal.repeated(), 1u);
  EXPECT_EQ(r.bridge.owner(Resource::voice), slate::kNoModule);  // released after speaking
  // The raise lasts request_ms (2 s), then the arm goes back to ArmRest.
  r.p.runFor(1.9);
  EXPECT_EQ(r.arm(), r.grasp.id());
  r.p.runFor(0.2);
  EXPECT_FALSE(r.vocal.requested(Command::hold));
  EXPECT_EQ(r.arm(), r.rest.id());
  EXPECT_EQ(r.vocal.accepted(), 1u);
}

TEST(VocalRequest, StopAndNewCommandsEndTheRaise) {
  Rig r;
  r.vocal.hear("domo hold this");
  r.p.runCycles(5);
  EXPECT_EQ(r.arm(), r.grasp.id());
  // A new request redirects the robot (exclusive): the previous one ends.
  r.vocal.hear("domo give it");
  r.p.runCycles(1);
  EXPECT_FALSE(r.vocal.requested(Command::hold));
  EXPECT_TRUE(r.vocal.requested(Command::give));
  EXPECT_EQ(r.arm(), r.give.id());
  // §10.5: "asking it to stop (VocalRequest)".
  r.vocal.hear("Domo, stop!");
  r.p.runCycles(1);
  EXPECT_FALSE(r.vocal.requested(Command::give));
  EXPECT_TRUE(r.vocal.stopRequested());
  EXPECT_EQ(r.arm(), r.rest.id());
  EXPECT_EQ(r.vocal.last().command, Command::stop);
  r.p.runFor(1.0);  // stop_ms
  EXPECT_FALSE(r.vocal.stopRequested());
  // complete() ends a request early (the skill finished).
  r.vocal.hear("domo take it");
  r.p.runCycles(1);
  EXPECT_EQ(r.arm(), r.grasp.id());
  r.vocal.complete(Command::take);
  r.p.runCycles(1);
  EXPECT_EQ(r.arm(), r.rest.id());
  r.p.runFor(0.5);
  const auto said = r.robot.spoken();
  const std::vector<std::string> expected = {"hold this", "give it", "stop", "take it"};
  EXPECT_EQ(said, expected);
}

TEST(VocalRequest, SpeechNotAddressedToDomoIsIgnored) {
  Rig r;
  for (const char* s : {"take the cup", "put it on the shelf", "domo do the dishes", ""}) r.vocal.hear(s);
  r.p.runFor(1.0);
  EXPECT_EQ(r.vocal.heard(), 4u);
  EXPECT_EQ(r.vocal.accepted(), 0u);
  EXPECT_EQ(r.vocal.rejected(Rejection::not_addressed), 2u);
  EXPECT_EQ(r.vocal.rejected(Rejection::not_in_vocabulary), 1u);
  EXPECT_EQ(r.vocal.rejected(Rejection::no_speech), 1u);
  for (Command c : kCommands) EXPECT_FALSE(r.vocal.requested(c));
  EXPECT_EQ(r.arm(), r.rest.id());
  EXPECT_TRUE(r.robot.spoken().empty());
  EXPECT_EQ(r.vocal.commandWire().value().sequence, 0u);
  EXPECT_FALSE(r.vocal.hear(std::string(300, 'x')));  // too long for the text channel
  EXPECT_EQ(r.vocal.textDropped(), 1u);
}

TEST(VocalRequest, DeclarationsAreCheckedAndPrinted) {
  Rig r;
  class Loner final : public slate::Module {
   public:
    explicit Loner(slate::Process& p) : Module(p, "Loner") {}
  };
  auto& loner = r.p.add<Loner>();
  EXPECT_THROW(r.vocal.bind(Command::stir, loner), slate::DeclarationError);
  EXPECT_THROW(r.vocal.bind(Command::stir, r.bridge.arbitrator(Resource::head), r.grasp), slate::DeclarationError);
  EXPECT_THROW(r.vocal.bind(Command::none, r.grasp), slate::DeclarationError);
  r.vocal.hear("domo take");
  r.p.runCycles(2);
  EXPECT_THROW(r.vocal.bind(Command::stir, r.grasp), slate::DeclarationError);  // after start
  const std::string wiring = r.p.wiring();
  EXPECT_NE(wiring.find("VocalRequest.Command"), std::string::npos);
  EXPECT_NE(wiring.find("listen"), std::string::npos);
  EXPECT_NE(r.p.dump().find("#1 take 'take' (text)"), std::string::npos);
  EXPECT_EQ(&r.vocal.monostable(Command::take), &r.p.findMonostable("VocalRequest.take"));
  VocalRequestParams bad = Rig::textOnly();
  bad.request_ms = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = Rig::textOnly();
  bad.min_confidence = 2.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(VocalRequest, BindsTheDefaultSkillsByName) {
  SteppedClock clock;
  robot::KinematicRobot robot;
  slate::Process p(clock);
  robot::RobotBridge bridge(p, robot);
  auto& rest = p.add<ArmHolder>(bridge, "RetractArm", 1.0);
  auto& grasp = p.add<ArmHolder>(bridge, "AssistedGrasp.right", 0.5);
  auto& give = p.add<ArmHolder>(bridge, "AssistedGive", 0.5);
  auto& place = p.add<ArmHolder>(bridge, "SurfacePlace", 0.5);  // no PuttingStuffAway: §8.1.4's SurfacePlace
  auto& vocal = p.add<VocalRequest>(bridge, robot, Rig::textOnly());
  clock.attach(robot);
  EXPECT_EQ(vocal.bindDefaults(), 5u);  // take, hold, help -> AssistedGrasp.right; give; shelf
  const std::pair<const char*, const ArmHolder*> cases[] = {{"domo take", &grasp},
                                                            {"domo give it", &give},
                                                            {"domo put this on the shelf", &place},
                                                            {"domo help me with this", &grasp},
                                                            {"domo stop", &rest}};
  for (const auto& [text, module] : cases) {
    vocal.hear(text);
    p.runCycles(1);
    EXPECT_EQ(bridge.owner(Resource::right_arm), module->id()) << text;
  }
  EXPECT_EQ(defaultModules(Command::shelf)[0], "PuttingStuffAway");
  EXPECT_EQ(defaultModules(Command::stop)[0], "");
}

TEST(VocalRequest, BindDefaultsKeepsTheCallersBindings) {
  SteppedClock clock;
  robot::KinematicRobot robot;
  slate::Process p(clock);
  robot::RobotBridge bridge(p, robot);
  p.add<ArmHolder>(bridge, "RetractArm", 1.0);
  auto& grasp = p.add<ArmHolder>(bridge, "AssistedGrasp", 0.5);
  auto& give = p.add<ArmHolder>(bridge, "AssistedGive", 0.5);
  auto& vocal = p.add<VocalRequest>(bridge, robot, Rig::textOnly());
  clock.attach(robot);
  vocal.bind(Command::give, grasp);     // the caller's choice for "give"
  EXPECT_EQ(vocal.bindDefaults(), 3u);  // take, hold, help; "give" is left as bound
  vocal.hear("domo give it");
  p.runCycles(1);
  EXPECT_EQ(bridge.owner(Resource::right_arm), grasp.id());
  EXPECT_NE(bridge.owner(Resource::right_arm), give.id());
}

VocalRequestParams listening() {
  VocalRequestParams v;
  v.request_ms = 2000;
  return v;
}

struct Heard {
  std::vector<std::int64_t> cycle;  // cycles in which a command was accepted
  std::vector<Command> command;
  std::vector<std::string> spoken;
  std::vector<slate::ModuleId> arm;  // owner after each cycle
  std::uint64_t rejected = 0;
};

Heard listen(const std::vector<std::int16_t>& mic, double seconds) {
  Rig r(listening());
  r.microphone = mic;
  Heard h;
  std::uint32_t seq = 0;
  const auto n = static_cast<int>(std::lround(seconds * 100));
  for (int k = 0; k < n; ++k) {
    r.p.runCycles(1);
    if (r.vocal.last().sequence != seq) {
      seq = r.vocal.last().sequence;
      h.cycle.push_back(r.p.cycle().index);
      h.command.push_back(r.vocal.last().command);
    }
    h.arm.push_back(r.arm());
  }
  h.spoken = r.robot.spoken();
  h.rejected = r.vocal.heard() - r.vocal.accepted();
  EXPECT_EQ(r.vocal.worker()->timing(), RecognitionWorker::Timing::lockstep);
  EXPECT_EQ(r.vocal.worker()->stalls(), 0u);
  EXPECT_EQ(r.vocal.worker()->jobsDropped(), 0u);
  return h;
}

TEST(VocalRequest, CommandsThroughTheMicrophone) {
  const auto mic = recording(8.0, {{0.8, "domo hold this"}, {3.0, "take the cup"}, {5.0, "domo give it"}});
  const Heard h = listen(mic, 8.0);
  const std::vector<Command> expected = {Command::hold, Command::give};
  EXPECT_EQ(h.command, expected);
  EXPECT_GE(h.rejected, 1u);  // "take the cup"
  const std::vector<std::string> said = {"hold this", "give it"};
  EXPECT_EQ(h.spoken, said);
  ASSERT_EQ(h.cycle.size(), 2u);
  // Accepted in the cycle that reads the sample ending the endpointer's hangover (0.4 s after the
  // speech), plus the lockstep latency (100 ms = 10 cycles); the robot delivers 160 samples a cycle.
  VoiceActivityDetector vad;
  SpeechSegment seg;
  std::size_t reported = 0;
  for (std::size_t i = 0; i < mic.size() && reported == 0; ++i) {
    if (vad.process(&mic[i], 1, &seg, 1) == 1) reported = i + 1;
  }
  const auto detected_cycle = static_cast<std::int64_t>((reported + 159) / 160);
  EXPECT_EQ(h.cycle[0], detected_cycle + 10);
  EXPECT_NEAR(seg.start / 16000.0, 0.8, 0.05);  // the utterance starts at 0.8 s
  // From the cycle of the command on, the grasp module owns the arm (its raise lasts 2 s).
  EXPECT_EQ(h.arm[static_cast<std::size_t>(h.cycle[0])], h.arm[static_cast<std::size_t>(h.cycle[0]) + 100]);
  EXPECT_NE(h.arm[static_cast<std::size_t>(h.cycle[0]) - 1], h.arm[static_cast<std::size_t>(h.cycle[0])]);
  // The same recording gives the same run, cycle for cycle.
  const Heard again = listen(mic, 8.0);
  EXPECT_EQ(again.cycle, h.cycle);
  EXPECT_EQ(again.arm, h.arm);
}

TEST(VocalRequest, TheMicrophoneIsIgnoredWhileTheRobotSpeaks) {
  // The robot repeats "put this on the shelf" (1.75 s on the test double) from 0.5 s; a command
  // spoken at 0.6 s, during its speech, is not heard; the same command at 4 s is.
  Rig r(listening());
  r.microphone = recording(7.0, {{0.6, "domo give it"}, {4.0, "domo give it"}});
  r.p.runFor(0.5);
  r.vocal.hear("domo put this on the shelf");
  r.p.runFor(3.0);
  EXPECT_EQ(r.vocal.accepted(), 1u);
  EXPECT_EQ(r.vocal.last().command, Command::shelf);
  r.p.runFor(3.5);
  EXPECT_EQ(r.vocal.accepted(), 2u);
  EXPECT_EQ(r.vocal.last().command, Command::give);
  const std::vector<std::string> said = {"put this on the shelf", "give it"};
  EXPECT_EQ(r.robot.spoken(), said);
}

TEST(VocalRequest, TheTickDoesNotAllocate) {
  Rig r(listening());
  r.microphone = recording(7.0, {{0.5, "domo hold this"}, {3.5, "domo give it"}});
  r.p.runFor(3.0);  // warm up: the first utterance is decoded, repeated, raised
  ASSERT_EQ(r.vocal.accepted(), 1u);
  std::uint64_t accepted = 0;
  {
    test::AllocationCounter count;
    r.vocal.hear("domo take it");  // the text channel too
    r.p.runFor(3.5);               // audio in, endpointing, a decoded result, boosts, the repeat
    accepted = r.vocal.accepted();
    EXPECT_EQ(count.allocations(), 0u);
  }
  EXPECT_EQ(accepted, 3u);
}

TEST(VocalRequest, WrongMicrophoneRateIsRejectedNotDecoded) {
  robot::KinematicRobotParams rp;
  rp.audio_sample_rate = 8000;
  Rig r(listening(), rp);
  r.microphone = recording(3.0, {{0.5, "domo hold this"}});
  r.p.runFor(3.0);
  EXPECT_GT(r.vocal.worker()->rejectedChunks(), 250u);
  EXPECT_EQ(r.vocal.worker()->utterancesQueued(), 0u);
  EXPECT_EQ(r.vocal.accepted(), 0u);
  EXPECT_TRUE(r.vocal.hear("domo hold this"));  // the text channel still works
  r.p.runCycles(1);
  EXPECT_EQ(r.vocal.accepted(), 1u);
}

}  // namespace
}  // namespace domo::speech
