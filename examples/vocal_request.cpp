// domo_vocal_request: VocalRequest (thesis §8.1.4) in a HelpWithChores-like session (§10.5) on the
// KinematicRobot test double. A simulated person speaks (espeak-ng into the robot's microphone,
// with a noise floor); Domo ignores what is not addressed to it, repeats each command and raises the
// commanded skill, which takes the arms from RetractArm until the request ends or "stop".
//
//   domo_vocal_request [--text] [--voice en-us] [--snr 30] [--rate 140]
//
// --text sends the same sentences through the text channel instead of the microphone.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#if defined(DOMO_HAVE_SPEECH)
#include "domo/robot/kinematic_robot.hpp"
#include "domo/slate/slate.hpp"
#include "domo/speech/speech_synthesizer.hpp"
#include "domo/speech/vocal_request.hpp"
#include "support/cli.hpp"

namespace {

using namespace domo;

// A stand-in for a task skill: requests both arms with a fixed priority while it exists.
class Skill final : public slate::Module {
 public:
  Skill(slate::Process& p, robot::RobotBridge& bridge, const std::string& name, double priority)
      : Module(p, name),
        right_(bridge.claimArm(*this, body::Side::right, priority)),
        left_(bridge.claimArm(*this, body::Side::left, priority)) {
    addThread("hold", 10, [this] {
      robot::ArmCommand c;
      for (auto& j : c.joints) j.mode = robot::JointMode::angle;
      right_.write(c);
      left_.write(c);
    });
  }

 private:
  slate::Writer<robot::ArmCommand> right_, left_;
};

struct Line {
  double t;
  const char* text;
};

// §10.5: "A person asks for help in preparing a drink ... hands Domo a spoon ... putting away
// groceries ... clearing off the table ... Domo lowers the box onto the table."
const Line kScript[] = {
    {0.5, "domo help me make a drink"}, {4.0, "what time is it"},      {6.5, "domo hold this"},
    {9.5, "domo give it back"},         {12.5, "put it on the shelf"}, {15.0, "domo put this on the shelf"},
    {18.5, "domo hold the box"},        {22.0, "domo lower the box"},  {25.5, "domo stop"},
};

}  // namespace

int main(int argc, char** argv) {
  bool text = false;
  std::string voice = "en-us";
  double snr_db = 30.0;
  int rate = 140;
  CLI::App app{"VocalRequest (thesis §8.1.4) in a HelpWithChores-like session on the KinematicRobot test double.",
               "domo_vocal_request"};
  app.add_flag("--text", text, "send the sentences through the text channel instead of the microphone");
  app.add_option("--voice", voice, "espeak-ng voice of the person")->capture_default_str();
  app.add_option("--snr", snr_db, "voice over the microphone's noise floor, dB")
      ->check(examples::within(-20.0, 120.0))
      ->capture_default_str();
  app.add_option("--rate", rate, "speaking rate, words per minute")
      ->check(examples::wholeWithin(80, 450))
      ->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  const double seconds = 29.0;

  // The microphone recording: a noise floor snr_db below the voice, and the script.
  std::vector<std::int16_t> mic(static_cast<std::size_t>(seconds * 16000), 0);
  if (!text) {
    speech::SynthesizerParams sp;
    sp.voice = voice;
    sp.rate_wpm = rate;
    const speech::SpeechSynthesizer tts(sp);
    std::mt19937_64 gen(7);
    std::normal_distribution<double> noise(0.0, 3000.0 / std::pow(10.0, snr_db / 20.0));
    for (auto& s : mic) s = static_cast<std::int16_t>(std::lround(noise(gen)));
    for (const Line& l : kScript) {
      const auto s = tts.synthesize(l.text);
      const auto at = static_cast<std::size_t>(l.t * 16000);
      for (std::size_t i = 0; i < s.size() && at + i < mic.size(); ++i) {
        mic[at + i] = static_cast<std::int16_t>(std::max(-32768, std::min(32767, mic[at + i] + s[i])));
      }
    }
  }

  SteppedClock clock;
  robot::KinematicRobot robot;
  robot.setAudioScript([&](double t, std::int16_t* s, std::size_t n) {
    const auto first = static_cast<std::size_t>(std::llround(t * 16000.0));
    for (std::size_t i = 0; i < n; ++i) s[i] = first + i < mic.size() ? mic[first + i] : 0;
  });
  slate::Process p(clock);
  robot::RobotBridge bridge(p, robot);
  // RetractArm holds the arms by default; the task skills have lower fixed priorities and win only
  // while VocalRequest raises them (Appendix A names, so bindDefaults finds them).
  p.add<Skill>(bridge, "RetractArm", 1.0);
  for (const char* name :
       {"AssistedGrasp", "AssistedGive", "PuttingStuffAway", "BimanualFixture", "BimanualPlace", "ContainerInsert"}) {
    p.add<Skill>(bridge, name, 0.5);
  }
  speech::VocalRequestParams params;
  params.listen = !text;
  params.request_ms = 3000;  // short, so the session shows the raise ending
  auto& vocal = p.add<speech::VocalRequest>(bridge, robot, params);
  clock.attach(robot);
  vocal.bindDefaults();

  std::printf("VocalRequest (thesis §8.1.4) on the KinematicRobot: %s\n",
              text ? "text channel"
                   : ("microphone, voice " + voice + ", " + std::to_string(rate) + " wpm, " +
                      std::to_string(static_cast<int>(snr_db)) + " dB SNR")
                         .c_str());
  std::size_t next_line = 0;
  std::uint64_t heard = 0;
  slate::ModuleId owner = slate::kNoModule;
  std::size_t said = 0;
  for (int k = 0; k < static_cast<int>(seconds * 100); ++k) {
    const double t = 0.01 * k;
    while (next_line < std::size(kScript) && kScript[next_line].t <= t) {
      std::printf("%6.2f s  person: \"%s\"\n", t, kScript[next_line].text);
      if (text) vocal.hear(kScript[next_line].text);
      ++next_line;
    }
    p.runCycles(1);
    if (vocal.heard() != heard) {
      heard = vocal.heard();
      const auto& r = vocal.lastRecognition();
      if (r.ok()) {
        std::printf("%6.2f s  heard '%s' -> %s (confidence %.2f)\n", t, std::string(r.value.words.view()).c_str(),
                    std::string(speech::name(r.value.command)).c_str(), r.value.confidence);
      } else {
        std::printf("%6.2f s  heard '%s' -> ignored (%s)\n", t, std::string(r.value.words.view()).c_str(),
                    std::string(speech::name(r.value.rejection)).c_str());
      }
    }
    const auto spoken = robot.spoken();
    for (; said < spoken.size(); ++said) std::printf("%6.2f s  Domo says: \"%s\"\n", t, spoken[said].c_str());
    if (bridge.owner(robot::Resource::right_arm) != owner) {
      owner = bridge.owner(robot::Resource::right_arm);
      std::printf("%6.2f s  arms: %s\n", t, owner == slate::kNoModule ? "-" : p.moduleName(owner).c_str());
    }
  }
  std::printf("heard %llu utterances, acted on %llu\n", static_cast<unsigned long long>(vocal.heard()),
              static_cast<unsigned long long>(vocal.accepted()));
  return 0;
}

#else
int main() {
  std::printf("domo_vocal_request: libdomo was built without the speech layer (DOMO_WITH_SPEECH=OFF)\n");
  return 0;
}
#endif
