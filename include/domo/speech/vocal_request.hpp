#pragma once
// VocalRequest (thesis §8.1.4, Appendix A 37: "Detects a person's vocal commands to perform a
// task"): "Sphinx is configured to recognize a small vocabulary of commands ... The prefix 'Domo'
// is required, allowing VocalRequest to ignore speech that is not directed at it. In response to a
// command, Domo repeats the phrase ..., allowing the person to confirm that they were heard
// correctly. VocalRequest then increases the dynamic priority of the command's module."
//
// A Slate module (docs/speech.md, "VocalRequest"):
//  * listen thread (10 ms): reads the microphone through the robot interface and hands the samples
//    to a RecognitionWorker (endpointing in the tick, decoding on a worker thread); takes the text
//    channel (hear()); takes finished recognitions.
//  * A recognised command (§10.5: "allowing a person to vocally request them at any time"):
//      - triggers the command's monostable "<name>.<command>" for request_ms (a new command ends
//        the previous one's; "stop" ends them all and is itself active for stop_ms);
//      - is written to the wire "<name>.Command" (VocalCommand: sequence, command, phrase, stamp);
//      - is repeated through the Voice resource (the robot says the phrase, without "Domo" so that
//        it can never command itself).
//  * request thread (10 ms): while a command's monostable is active, raises every module bound to
//    the command (bind) by priority_increment on each arbitrator it competes on — the dynamic
//    priority of §5.2.1, which reverts every cycle, so the raise lasts exactly as long as the
//    monostable. Skills read requested(c) / stopRequested() (e.g. in ManualSkill::activated()) and
//    call complete(c) when done.
//
// The tick never allocates, locks, blocks or throws (tests/speech/vocal_request_test.cpp).
#include <array>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "domo/robot/robot.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/slate/module.hpp"
#include "domo/speech/command.hpp"
#include "domo/speech/recognition_worker.hpp"

namespace domo::speech {

struct VocalRequestParams {
  std::string name = "VocalRequest";  // module name; also prefixes its wire and monostables
  bool listen = true;                 // decode the microphone (false: text channel only, no decoder is loaded)
  WorkerParams worker{};              // recogniser and worker (used when listen)
  int period_ms = 10;                 // period of the listen and request threads, ms (the quantum)
  int request_ms = 30000;  // how long a command keeps its modules raised, ms (ours: a hand-over takes 10-30 s)
  int stop_ms = 1000;      // how long "stop" is signalled, ms (ours)
  double priority_increment = 10.0;  // default raise of a bound module on each of its arbitrators, per cycle (ours)
  bool exclusive = true;  // a new command ends the raise of the previous one (ours: the person redirects the robot)
  double min_confidence = 0.0;      // audio recognitions below this confidence are ignored, [0, 1]
  bool repeat = true;               // repeat the phrase through the Voice resource (§8.1.4)
  bool repeat_prefix = false;       // say "Domo ..." too (false: the robot cannot trigger itself)
  double voice_priority = 5.0;      // fixed priority on the Voice arbitrator (ours)
  int repeat_timeout_ms = 2000;     // give up repeating if the voice is not granted within this, ms
  bool mute_while_speaking = true;  // ignore the microphone while the robot speaks (half duplex)
  std::size_t text_capacity = 16;   // text utterances queued between cycles

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// What VocalRequest heard last (the wire "<name>.Command").
struct VocalCommand {
  std::uint32_t sequence = 0;       // increments with every accepted command (0: none yet)
  Command command = Command::none;  // the command
  int phrase = -1;                  // index of the phrase in the vocabulary
  double stamp = 0.0;               // when it was said: robot clock for audio, process time for text, s
  double confidence = 0.0;          // recognition confidence, [0, 1]
  bool from_text = false;           // came through the text channel
  FixedText<96> phrase_text;        // the phrase after the prefix, e.g. "put this on the shelf"
};

/// For the Slate dump: "#3 shelf 'put this on the shelf' (text)".
std::ostream& operator<<(std::ostream& os, const VocalCommand& c);

class VocalRequest final : public slate::Module {
 public:
  /// Declares the threads, the wire, one monostable per command, and a claim on the Voice resource
  /// (through the bridge). With params.listen, loads the recogniser (throws std::runtime_error
  /// naming the file if the model, dictionary or vocabulary is missing) and starts its worker; on a
  /// SteppedClock the worker runs in lockstep and is attached to the clock (detached on destruction).
  VocalRequest(slate::Process& process, robot::RobotBridge& bridge, robot::Robot& robot,
               const VocalRequestParams& params = {});
  ~VocalRequest() override;

  // --- setup (before Process::start; throws slate::DeclarationError) -----------------------------
  /// When `command` is heard, raise `module` on every arbitrator it competes on (by increment;
  /// NaN: params.priority_increment). The module must compete on at least one arbitrator.
  void bind(Command command, const slate::Module& module, double increment = std::numeric_limits<double>::quiet_NaN());
  /// The same on one arbitrator only.
  void bind(Command command, slate::Arbitrator& arbitrator, const slate::Module& module,
            double increment = std::numeric_limits<double>::quiet_NaN());

  /// Bind every command to its default module (defaultModules: the first name for which the process
  /// has a module called exactly that or "<name>.<anything>", e.g. "AssistedGrasp.right"); commands
  /// already bound (bind) keep their binding only. Returns the number of modules bound.
  std::size_t bindDefaults();

  // --- the text channel (the simulator's, or a test's) ---------------------------------------------
  /// Queue a text utterance, parsed at the next cycle with the vocabulary's rules. From one thread
  /// at a time (e.g. between cycles); never allocates. False if the queue is full or the text
  /// longer than 255 characters.
  bool hear(std::string_view text) noexcept;

  // --- run time (tick; never allocate) -----------------------------------------------------------
  /// True while the command's monostable is active (it was heard within request_ms, not completed,
  /// not superseded, not stopped).
  bool requested(Command c) const noexcept;
  /// True for stop_ms after "stop".
  bool stopRequested() const noexcept { return requested(Command::stop); }
  /// End a command's raise early (the skill finished or gave up).
  void complete(Command c) noexcept;
  /// The last accepted command (also on commandWire()).
  const VocalCommand& last() const noexcept { return last_; }

  // --- declarations and inspection -----------------------------------------------------------------
  slate::Wire<VocalCommand>& commandWire() noexcept { return *wire_; }
  slate::Monostable& monostable(Command c) noexcept { return *monostables_[index(c)]; }
  const Vocabulary& vocabulary() const noexcept { return *vocabulary_; }
  /// The worker (nullptr without params.listen).
  RecognitionWorker* worker() noexcept { return worker_.get(); }
  const VocalRequestParams& params() const noexcept { return params_; }
  std::uint64_t heard() const noexcept { return heard_; }        // utterances recognised or rejected (audio + text)
  std::uint64_t accepted() const noexcept { return accepted_; }  // commands acted on
  std::uint64_t rejected(Rejection r) const noexcept { return rejections_[static_cast<std::size_t>(r)]; }
  std::uint64_t lowConfidence() const noexcept { return low_confidence_; }
  std::uint64_t repeated() const noexcept { return repeated_; }  // phrases the voice was granted for
  std::uint64_t repeatsAbandoned() const noexcept { return repeats_abandoned_; }
  std::uint64_t textDropped() const noexcept { return text_dropped_; }
  /// The most recent recognition, accepted or not (for inspection).
  const Stamped<Recognition>& lastRecognition() const noexcept { return last_recognition_; }

 private:
  struct TextQueue;

  void listen() noexcept;
  void request() noexcept;
  void handle(const Stamped<Recognition>& r) noexcept;

  VocalRequestParams params_;
  robot::RobotBridge& bridge_;
  robot::Robot& robot_;
  std::unique_ptr<Vocabulary> own_vocabulary_;  // without a worker
  const Vocabulary* vocabulary_ = nullptr;
  std::unique_ptr<RecognitionWorker> worker_;
  SteppedClock* attached_clock_ = nullptr;
  std::unique_ptr<TextQueue> text_;
  slate::Wire<VocalCommand>* wire_ = nullptr;
  slate::Writer<VocalCommand> writer_;
  slate::Writer<robot::Utterance> voice_;
  slate::Arbitrator* voice_arbitrator_ = nullptr;
  std::array<slate::Monostable*, kCommandCount> monostables_{};
  std::array<std::vector<slate::Raise>, kCommandCount> targets_{};  // the raises each command makes
  robot::AudioChunk chunk_{};
  VocalCommand last_{};
  Stamped<Recognition> last_recognition_{};
  robot::Utterance utterance_{};
  bool repeat_pending_ = false;
  bool wrote_voice_ = false;
  std::int64_t repeat_deadline_ns_ = 0;
  std::uint64_t heard_ = 0, accepted_ = 0, low_confidence_ = 0, repeated_ = 0, repeats_abandoned_ = 0,
                text_dropped_ = 0;
  std::array<std::uint64_t, 5> rejections_{};
};

}  // namespace domo::speech
