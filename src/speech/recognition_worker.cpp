#include "domo/speech/recognition_worker.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "spsc_queue.hpp"

namespace domo::speech {

void WorkerParams::validate() const {
  recognizer.validate();
  auto bad = [](const char* field, const char* why) {
    throw std::invalid_argument(std::string("WorkerParams.") + field + " " + why);
  };
  const double longest = recognizer.vad.max_utterance_ms * 1e-3 + 2.0 * recognizer.padding_s + 1.0;
  if (!(ring_seconds >= longest && ring_seconds <= 600.0)) {
    bad("ring_seconds", "must hold the longest utterance plus padding and 1 s of margin (and be <= 600 s)");
  }
  if (job_capacity == 0 || job_capacity > 1024) bad("job_capacity", "must be in [1, 1024]");
  if (result_capacity == 0 || result_capacity > 1024) bad("result_capacity", "must be in [1, 1024]");
  if (lockstep_latency_ms <= 0) bad("lockstep_latency_ms", "must be > 0");
  if (idle_sleep_ms <= 0) bad("idle_sleep_ms", "must be > 0");
  if (!(stall_timeout_s > 0.0)) bad("stall_timeout_s", "must be > 0");
}

namespace {

struct Job {
  std::uint64_t seq = 0;
  std::uint64_t first = 0;  // absolute sample index (padding included)
  std::uint64_t last = 0;   // one past
  double duration = 0.0;    // of the detected speech, s
  double stamp = 0.0;       // robot time of the first sample of speech
  std::int64_t due_ns = 0;  // lockstep delivery time (0: at once)
};

struct Result {
  std::uint64_t seq = 0;
  std::int64_t due_ns = 0;
  Stamped<Recognition> recognition;
};

}  // namespace

struct RecognitionWorker::Impl {
  WorkerParams params;
  Timing timing;
  CommandRecognizer recognizer;
  VoiceActivityDetector vad;
  // audio ring (written by the tick, read by the worker)
  std::vector<std::int16_t> ring;
  std::uint64_t mask = 0;
  std::atomic<std::uint64_t> written{0};
  detail::SpscQueue<Job> jobs;
  detail::SpscQueue<Result> results;
  // tick-side state
  std::uint64_t next_seq = 1;
  double last_stamp = 0.0;             // stamp of the last chunk's first sample
  std::uint64_t last_stamp_index = 0;  // its absolute index
  std::array<Job, 64> pending{};       // lockstep: queued jobs not yet waited for (tick thread only)
  std::size_t pending_head = 0, pending_count = 0;
  std::uint64_t queued = 0, jobs_dropped = 0, stalls = 0, rejected_chunks = 0;
  // shared counters
  std::atomic<std::uint64_t> completed_seq{0};
  std::atomic<std::uint64_t> decoded{0}, results_dropped{0}, overruns{0};
  std::atomic<bool> stop{false};
  std::thread thread;

  Impl(const WorkerParams& p, Timing t)
      : params(p),
        timing(t),
        recognizer(p.recognizer),
        vad(p.recognizer.vad),
        jobs(p.job_capacity),
        results(p.result_capacity) {
    std::size_t n = 1;
    while (static_cast<double>(n) < p.ring_seconds * CommandRecognizer::kSampleRate) n <<= 1;
    ring.assign(n, 0);
    mask = n - 1;
  }

  void loop() {
    std::vector<std::int16_t> buf;
    buf.reserve(
        static_cast<std::size_t>((params.recognizer.vad.max_utterance_ms * 1e-3 + 2 * params.recognizer.padding_s) *
                                 CommandRecognizer::kSampleRate));
    Job job;
    while (!stop.load(std::memory_order_acquire)) {
      if (!jobs.pop(job)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(params.idle_sleep_ms));
        continue;
      }
      const auto n = static_cast<std::size_t>(job.last - job.first);
      buf.resize(n);
      for (std::size_t i = 0; i < n; ++i) buf[i] = ring[(job.first + i) & mask];
      Result r;
      r.seq = job.seq;
      r.due_ns = job.due_ns;
      // The tick may have lapped the ring while we copied: the oldest samples are then garbage.
      if (written.load(std::memory_order_acquire) - job.first > ring.size()) {
        overruns.fetch_add(1, std::memory_order_relaxed);
        Recognition bad;
        bad.rejection = Rejection::invalid_input;
        bad.problem = "audio overrun: the worker fell behind the microphone";
        r.recognition = stamped(bad, job.stamp);
      } else {
        try {
          r.recognition = recognizer.recognizeSegment(buf.data(), buf.size(), job.stamp);
        } catch (const std::exception&) {  // pocketsphinx failed; report, keep the thread alive
          Recognition bad;
          bad.rejection = Rejection::invalid_input;
          bad.problem = "the decoder failed";
          r.recognition = stamped(bad, job.stamp);
        }
      }
      r.recognition.value.speech_start = 0.0;  // relative to the stamp, which is the start of speech
      r.recognition.value.speech_end = job.duration;
      if (!results.push(r)) results_dropped.fetch_add(1, std::memory_order_relaxed);
      decoded.fetch_add(1, std::memory_order_relaxed);
      completed_seq.store(job.seq, std::memory_order_release);
    }
  }

  void queueSegment(const SpeechSegment& s, std::int64_t now_ns) noexcept {
    const auto pad = static_cast<std::uint64_t>(params.recognizer.padding_s * CommandRecognizer::kSampleRate);
    const std::uint64_t w = written.load(std::memory_order_relaxed);
    const std::uint64_t oldest = w > ring.size() ? w - ring.size() : 0;
    Job j;
    j.seq = next_seq;
    j.first = std::max(oldest, s.start > pad ? s.start - pad : 0);
    j.last = std::min(w, s.end + pad);
    j.duration = static_cast<double>(s.end - s.start) / CommandRecognizer::kSampleRate;
    j.stamp = last_stamp +
              (static_cast<double>(s.start) - static_cast<double>(last_stamp_index)) / CommandRecognizer::kSampleRate;
    j.due_ns = timing == Timing::lockstep ? now_ns + msToNs(params.lockstep_latency_ms) : 0;
    if (j.last <= j.first) return;
    if (timing == Timing::lockstep && pending_count == pending.size()) {
      ++jobs_dropped;
      return;
    }
    if (!jobs.push(j)) {
      ++jobs_dropped;
      return;
    }
    ++next_seq;
    ++queued;
    if (timing == Timing::lockstep) {
      pending[(pending_head + pending_count) % pending.size()] = j;
      ++pending_count;
    }
  }
};

RecognitionWorker::RecognitionWorker(const WorkerParams& params, Timing timing) {
  params.validate();
  impl_ = std::make_unique<Impl>(params, timing);
  impl_->thread = std::thread([this] { impl_->loop(); });
}

RecognitionWorker::~RecognitionWorker() {
  impl_->stop.store(true, std::memory_order_release);
  if (impl_->thread.joinable()) impl_->thread.join();
}

Status RecognitionWorker::pushAudio(const std::int16_t* samples, std::size_t n, int sample_rate, double stamp,
                                    std::int64_t now_ns, bool suppress) noexcept {
  Impl& I = *impl_;
  if (sample_rate != CommandRecognizer::kSampleRate) {
    ++I.rejected_chunks;
    return Status::invalid_input;
  }
  if (samples == nullptr || n == 0) return Status::ok;
  const std::uint64_t w0 = I.written.load(std::memory_order_relaxed);
  I.last_stamp = stamp;
  I.last_stamp_index = w0;
  // Write in pieces of at most one endpointer batch so that segments are queued as soon as they end.
  std::array<SpeechSegment, 4> segs{};
  std::size_t done = 0;
  while (done < n) {
    const std::size_t k = std::min<std::size_t>(n - done, 160);
    const std::uint64_t w = w0 + done;
    for (std::size_t i = 0; i < k; ++i) I.ring[(w + i) & I.mask] = samples[done + i];
    I.written.store(w + k, std::memory_order_release);
    const std::size_t found = I.vad.process(samples + done, k, segs.data(), segs.size());
    if (suppress) {
      I.vad.interrupt();
    } else {
      for (std::size_t i = 0; i < found; ++i) I.queueSegment(segs[i], now_ns);
    }
    done += k;
  }
  return Status::ok;
}

void RecognitionWorker::interrupt() noexcept { impl_->vad.interrupt(); }

bool RecognitionWorker::popResult(Stamped<Recognition>& out, std::int64_t now_ns) noexcept {
  Impl& I = *impl_;
  const Result* r = I.results.front();
  if (r == nullptr) return false;
  if (I.timing == Timing::lockstep && r->due_ns > now_ns) return false;
  out = r->recognition;
  I.results.drop();
  return true;
}

void RecognitionWorker::advance(std::int64_t t_ns, std::int64_t dt_ns) noexcept {
  Impl& I = *impl_;
  if (I.timing != Timing::lockstep) return;
  const std::int64_t until = t_ns + dt_ns;
  while (I.pending_count > 0) {
    const Job& j = I.pending[I.pending_head];
    if (j.due_ns > until) break;
    const auto t0 = std::chrono::steady_clock::now();
    while (I.completed_seq.load(std::memory_order_acquire) < j.seq) {
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > I.params.stall_timeout_s) {
        ++I.stalls;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    I.pending_head = (I.pending_head + 1) % I.pending.size();
    --I.pending_count;
  }
}

RecognitionWorker::Timing RecognitionWorker::timing() const noexcept { return impl_->timing; }
const Vocabulary& RecognitionWorker::vocabulary() const noexcept { return impl_->recognizer.vocabulary(); }
const WorkerParams& RecognitionWorker::params() const noexcept { return impl_->params; }
std::uint64_t RecognitionWorker::utterancesQueued() const noexcept { return impl_->queued; }
std::uint64_t RecognitionWorker::utterancesDecoded() const noexcept { return impl_->decoded.load(); }
std::uint64_t RecognitionWorker::jobsDropped() const noexcept { return impl_->jobs_dropped; }
std::uint64_t RecognitionWorker::resultsDropped() const noexcept { return impl_->results_dropped.load(); }
std::uint64_t RecognitionWorker::overruns() const noexcept { return impl_->overruns.load(); }
std::uint64_t RecognitionWorker::stalls() const noexcept { return impl_->stalls; }
std::uint64_t RecognitionWorker::rejectedChunks() const noexcept { return impl_->rejected_chunks; }
bool RecognitionWorker::inSpeech() const noexcept { return impl_->vad.inSpeech(); }

}  // namespace domo::speech
