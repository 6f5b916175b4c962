#pragma once
// RecognitionWorker: runs the CommandRecognizer off the Slate tick (docs/speech.md, "Threading").
// Decoding an utterance takes 15-200 ms — longer than the 10 ms quantum — so the tick only
// endpoints and copies samples, and a worker thread decodes:
//
//   tick (pushAudio)      samples → audio ring (lock-free, preallocated) and the energy endpointer
//                         (voice_activity.hpp); the end of an utterance queues a job {first, last
//                         sample, stamp, due time} on a lock-free SPSC queue.
//   worker thread         pops a job, copies its samples out of the ring, decodes them, pushes the
//                         Stamped<Recognition> on a second SPSC queue.
//   tick (popResult)      takes results whose due time has come.
//
// Nothing on the tick side allocates, locks or blocks. Timing:
//  * free_running (wall clock, hardware): results are delivered as soon as the worker has them
//    (about 0.4 s endpointer hangover + the decode after the person stops speaking).
//  * lockstep (simulated clock): every result is delivered exactly lockstep_latency_ms after the end
//    of its speech, in simulated time, so runs are deterministic. The worker is a Steppable: attach
//    it to the SteppedClock and, when simulated time crosses a due time, advance() — which the run
//    loop calls between cycles, outside the tick — waits for the worker to finish that utterance.
#include <atomic>
#include <cstdint>
#include <memory>

#include "domo/core/clock.hpp"
#include "domo/core/status.hpp"
#include "domo/speech/command_recognizer.hpp"

namespace domo::speech {

struct WorkerParams {
  RecognizerParams recognizer{};    // the decoder (its vad and padding_s are used by the tick-side endpointer)
  double ring_seconds = 16.0;       // audio kept for the worker, s (must exceed the longest utterance plus padding)
  std::size_t job_capacity = 8;     // utterances waiting for the decoder; more are dropped and counted
  std::size_t result_capacity = 8;  // results waiting for the tick; more are dropped and counted
  // lockstep: a result is delivered this long after the end of its speech, ms (ours; decoding takes 15-200 ms of CPU)
  int lockstep_latency_ms = 100;
  int idle_sleep_ms = 2;          // worker sleep when it has nothing to do, ms
  double stall_timeout_s = 30.0;  // lockstep: longest wait for the worker before giving up (counted), s

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

class RecognitionWorker final : public Steppable {
 public:
  enum class Timing { free_running, lockstep };

  /// Builds the recogniser on the calling thread (so load errors throw here) and starts the worker
  /// thread.
  RecognitionWorker(const WorkerParams& params, Timing timing);
  /// Stops and joins the worker thread.
  ~RecognitionWorker() override;
  RecognitionWorker(const RecognitionWorker&) = delete;
  RecognitionWorker& operator=(const RecognitionWorker&) = delete;

  // --- the tick side: one thread; never allocates, locks or blocks -----------------------------
  /// Feed microphone samples. stamp: time of the first sample (robot clock, s); now_ns: the caller's
  /// clock time (the Slate cycle's nominal time), which sets due times in lockstep. suppress: the
  /// samples keep the stream's timing and the noise floor but start no utterance (the robot is
  /// speaking). invalid_input if sample_rate != 16000 (the samples are dropped), ok otherwise.
  Status pushAudio(const std::int16_t* samples, std::size_t n, int sample_rate, double stamp, std::int64_t now_ns,
                   bool suppress = false) noexcept;
  /// Drop the utterance in progress (e.g. while the robot itself speaks); the samples still count.
  void interrupt() noexcept;
  /// The next result due at now_ns (lockstep) or available (free running); false if none. Its stamp
  /// is the robot time at which the speech started; value.speech_start is 0 and value.speech_end
  /// the duration of the speech.
  bool popResult(Stamped<Recognition>& out, std::int64_t now_ns) noexcept;

  /// Steppable (lockstep): wait until every utterance due in (t_ns, t_ns + dt_ns] is decoded.
  /// Called by SteppedClock between cycles; does nothing in free_running.
  void advance(std::int64_t t_ns, std::int64_t dt_ns) noexcept override;

  // --- inspection (the tick thread) -------------------------------------------------------------
  Timing timing() const noexcept;
  /// The recogniser's vocabulary (immutable; safe to use from the tick, e.g. for the text channel).
  const Vocabulary& vocabulary() const noexcept;
  const WorkerParams& params() const noexcept;
  std::uint64_t utterancesQueued() const noexcept;   // endpointed utterances handed to the worker
  std::uint64_t utterancesDecoded() const noexcept;  // finished by the worker
  std::uint64_t jobsDropped() const noexcept;        // job queue full
  std::uint64_t resultsDropped() const noexcept;     // result queue full
  std::uint64_t overruns() const noexcept;           // samples overwritten before the worker copied them
  std::uint64_t stalls() const noexcept;             // lockstep waits that timed out
  std::uint64_t rejectedChunks() const noexcept;     // pushAudio calls with a wrong sample rate
  /// True while the endpointer is inside an utterance.
  bool inSpeech() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace domo::speech
