#include "domo/speech/vocal_request.hpp"

#include <cmath>
#include <ostream>
#include <stdexcept>

#include "spsc_queue.hpp"

namespace domo::speech {

void VocalRequestParams::validate() const {
  auto bad = [](const char* field, const char* why) {
    throw std::invalid_argument(std::string("VocalRequestParams.") + field + " " + why);
  };
  if (name.empty()) bad("name", "is empty");
  if (period_ms <= 0) bad("period_ms", "must be > 0");
  if (request_ms <= 0) bad("request_ms", "must be > 0");
  if (stop_ms <= 0) bad("stop_ms", "must be > 0");
  if (!std::isfinite(priority_increment)) bad("priority_increment", "must be finite");
  if (!(min_confidence >= 0.0 && min_confidence <= 1.0)) bad("min_confidence", "must be in [0, 1]");
  if (!std::isfinite(voice_priority)) bad("voice_priority", "must be finite");
  if (repeat_timeout_ms <= 0) bad("repeat_timeout_ms", "must be > 0");
  if (text_capacity == 0 || text_capacity > 1024) bad("text_capacity", "must be in [1, 1024]");
  if (listen) worker.validate();
}

std::ostream& operator<<(std::ostream& os, const VocalCommand& c) {
  os << "#" << c.sequence << " " << name(c.command);
  if (c.sequence != 0) os << " '" << c.phrase_text.view() << "'" << (c.from_text ? " (text)" : "");
  return os;
}

struct VocalRequest::TextQueue {
  explicit TextQueue(std::size_t n) : queue(n) {}
  detail::SpscQueue<FixedText<Vocabulary::kMaxTextLength + 1>> queue;
};

VocalRequest::VocalRequest(slate::Process& p, robot::RobotBridge& bridge, robot::Robot& robot,
                           const VocalRequestParams& params)
    : Module(p, params.name), params_(params), bridge_(bridge), robot_(robot) {
  params_.validate();
  SteppedClock* stepped = dynamic_cast<SteppedClock*>(&p.clock());
  if (params_.listen) {
    worker_ = std::make_unique<RecognitionWorker>(
        params_.worker, stepped ? RecognitionWorker::Timing::lockstep : RecognitionWorker::Timing::free_running);
    vocabulary_ = &worker_->vocabulary();
  } else {
    const std::string& path = params_.worker.recognizer.vocabulary;
    own_vocabulary_ = std::make_unique<Vocabulary>(path.empty() ? Vocabulary::loadDefault() : Vocabulary::load(path));
    vocabulary_ = own_vocabulary_.get();
  }
  text_ = std::make_unique<TextQueue>(params_.text_capacity);
  wire_ = &p.wire<VocalCommand>(params_.name + ".Command");
  writer_ = writes(*wire_);
  voice_ = bridge.claimVoice(*this, params_.voice_priority);
  voice_arbitrator_ = &bridge.arbitrator(robot::Resource::voice);
  for (Command c : kCommands) {
    const int ms = c == Command::stop ? params_.stop_ms : params_.request_ms;
    monostables_[index(c)] = &p.monostable(params_.name + "." + std::string(speech::name(c)), ms);
  }
  addThread("listen", params_.period_ms, [this] { listen(); });
  addThread("request", params_.period_ms, [this] { request(); });
  // Last, so that nothing can throw after the clock holds a pointer to the worker.
  if (worker_ && stepped) {
    stepped->attach(*worker_);
    attached_clock_ = stepped;
  }
}

VocalRequest::~VocalRequest() {
  if (attached_clock_ && worker_) attached_clock_->detach(*worker_);
}

void VocalRequest::bind(Command command, const slate::Module& module, double increment) {
  if (module.priorities().empty()) {
    throw slate::DeclarationError("VocalRequest.bind: module '" + module.name() + "' competes on no arbitrator");
  }
  for (const auto& pr : module.priorities()) {
    slate::Arbitrator* a = nullptr;
    for (const auto& owned : process().arbitrators()) {
      if (owned.get() == pr.arbitrator) a = owned.get();
    }
    if (a == nullptr)
      throw slate::DeclarationError("VocalRequest.bind: module '" + module.name() + "' is in another process");
    bind(command, *a, module, increment);
  }
}

void VocalRequest::bind(Command command, slate::Arbitrator& arbitrator, const slate::Module& module, double increment) {
  if (process().started()) throw slate::DeclarationError("VocalRequest.bind: the process has started");
  if (command == Command::none || index(command) >= kCommandCount) {
    throw slate::DeclarationError("VocalRequest.bind: no such command");
  }
  const double inc = std::isnan(increment) ? params_.priority_increment : increment;
  if (!std::isfinite(inc) || !(inc > 0.0)) {
    throw slate::DeclarationError("VocalRequest.bind: the increment must be finite and positive");
  }
  if (!arbitrator.competes(module.id())) {
    throw slate::DeclarationError("VocalRequest.bind: module '" + module.name() + "' does not compete on arbitrator '" +
                                  arbitrator.name() + "'");
  }
  targets_[index(command)].push_back(raises(arbitrator, module, inc, "\"" + std::string(speech::name(command)) + "\""));
}

std::size_t VocalRequest::bindDefaults() {
  std::size_t bound = 0;
  for (Command c : kCommands) {
    if (!targets_[index(c)].empty()) continue;  // bound by the caller: its binding stands
    for (std::string_view wanted : defaultModules(c)) {
      if (wanted.empty()) continue;
      std::size_t found = 0;
      for (slate::ModuleId id = 0; id < process().moduleCount(); ++id) {
        const slate::Module& m = process().module(id);
        const std::string& n = m.name();
        const bool match = n == wanted || (n.size() > wanted.size() && n.compare(0, wanted.size(), wanted) == 0 &&
                                           n[wanted.size()] == '.');
        if (match && !m.priorities().empty()) {
          bind(c, m);
          ++found;
        }
      }
      bound += found;
      if (found > 0) break;  // the first name present wins
    }
  }
  return bound;
}

bool VocalRequest::hear(std::string_view text) noexcept {
  FixedText<Vocabulary::kMaxTextLength + 1> t;
  if (!t.assign(text) || !text_->queue.push(t)) {
    ++text_dropped_;
    return false;
  }
  return true;
}

bool VocalRequest::requested(Command c) const noexcept {
  const slate::Monostable* m = index(c) < kCommandCount ? monostables_[index(c)] : nullptr;
  return m != nullptr && m->active();
}

void VocalRequest::complete(Command c) noexcept {
  if (index(c) < kCommandCount && monostables_[index(c)]) monostables_[index(c)]->clear();
}

void VocalRequest::listen() noexcept {
  const std::int64_t now_ns = process().cycle().time_ns;
  if (worker_) {
    if (robot_.readAudio(chunk_) == Status::ok && chunk_.count > 0) {
      const bool muted = params_.mute_while_speaking && robot_.speaking();
      worker_->pushAudio(chunk_.samples.data(), chunk_.count, chunk_.sample_rate, chunk_.stamp, now_ns, muted);
    }
    Stamped<Recognition> r;
    while (worker_->popResult(r, now_ns)) handle(r);
  }
  FixedText<Vocabulary::kMaxTextLength + 1> t;
  while (text_->queue.pop(t)) handle(stamped(vocabulary_->parseText(t.view()), now()));
}

void VocalRequest::handle(const Stamped<Recognition>& r) noexcept {
  ++heard_;
  last_recognition_ = r;
  if (!r.ok()) {
    ++rejections_[static_cast<std::size_t>(r.value.rejection)];
    return;
  }
  if (!r.value.from_text && r.value.confidence < params_.min_confidence) {
    ++low_confidence_;
    return;
  }
  ++accepted_;
  const Command c = r.value.command;
  // §10.5: "stop" interrupts the task; a new request redirects the robot (exclusive).
  if (c == Command::stop || params_.exclusive) {
    for (Command other : kCommands) {
      if (other != c) monostables_[index(other)]->clear();
    }
  }
  monostables_[index(c)]->trigger();
  ++last_.sequence;
  last_.command = c;
  last_.phrase = r.value.phrase;
  last_.stamp = r.stamp;
  last_.confidence = r.value.confidence;
  last_.from_text = r.value.from_text;
  last_.phrase_text = r.value.phrase_text;
  writer_.write(last_);
  // §8.1.4: "In response to a command, Domo repeats the phrase".
  if (params_.repeat) {
    FixedText<robot::Utterance::kCapacity> say;
    if (params_.repeat_prefix) say.assign(vocabulary_->prefix());
    say.appendWord(r.value.phrase_text.view());
    if (utterance_.say(say.view())) {
      repeat_pending_ = true;
      wrote_voice_ = false;
      repeat_deadline_ns_ = nowNs() + msToNs(params_.repeat_timeout_ms);
    }
  }
}

void VocalRequest::request() noexcept {
  // §8.1.4: "VocalRequest then increases the dynamic priority of the command's module" — every
  // cycle while the command is requested (increments revert at the end of each cycle, §5.2.1).
  for (Command c : kCommands) {
    if (!monostables_[index(c)]->active()) continue;
    for (const slate::Raise& r : targets_[index(c)]) r.raise();
  }
  if (!repeat_pending_) return;
  if (wrote_voice_ && owns(*voice_arbitrator_)) {
    // Granted at the end of the cycle we wrote in: the bridge has spoken it.
    ++repeated_;
    repeat_pending_ = false;
    wrote_voice_ = false;
    release(*voice_arbitrator_);
  } else if (nowNs() >= repeat_deadline_ns_) {
    ++repeats_abandoned_;
    repeat_pending_ = false;
    wrote_voice_ = false;
    release(*voice_arbitrator_);
  } else {
    voice_.write(utterance_);
    wrote_voice_ = true;
  }
}

}  // namespace domo::speech
