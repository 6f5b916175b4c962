#pragma once
// CommandRecognizer: "Domo ..." commands from 16 kHz audio with pocketsphinx, and the same rules on
// text (thesis §8.1.4: "Sphinx is configured to recognize a small vocabulary of commands ... The
// prefix 'Domo' is required, allowing VocalRequest to ignore speech that is not directed at it").
//
// The grammar is generated from the Vocabulary (data/speech/commands.txt) as a finite-state grammar
// with three branches from the start state (docs/speech.md, "The grammar"):
//   1. domo <phrase>                   — a command;
//   2. domo <phone> <phone> ...        — addressed, but not a command (not_in_vocabulary);
//   3. <phone> <phone> ...             — anything else (not_addressed).
// Each garbage phone costs a fixed probability, so a sentence that does not fit a phrase is
// explained more cheaply by the phone loop than by a forced command (docs/speech.md "Set-up": a
// plain closed grammar accepts most non-addressed sentences; the garbage branch rejects them).
// Before decoding, an energy endpointer (voice_activity.hpp) finds the speech — none means
// no_speech — and deterministic dither is added (the front end fails on digital silence).
//
// recognize() allocates and takes tens of ms: call it from a worker thread (recognition_worker.hpp),
// never from a Slate tick. recognizeText() is allocation-free. One instance per thread.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "domo/core/status.hpp"
#include "domo/speech/command.hpp"
#include "domo/speech/vocabulary.hpp"
#include "domo/speech/voice_activity.hpp"

namespace domo::speech {

struct RecognizerParams {
  std::string
      acoustic_model;  // pocketsphinx acoustic model directory (empty: the installed en-us model, pocketsphinx-en-us)
  std::string dictionary;                   // pronunciation dictionary (empty: data/speech/domo.dict)
  std::string vocabulary;                   // command phrases (empty: data/speech/commands.txt)
  double garbage_phone_probability = 0.03;  // per-phone probability of the not-addressed garbage loop (docs/speech.md)
  // the same for the "domo <phones>" branch; 0 removes the branch (ours, measured in docs/speech.md)
  double prefix_garbage_phone_probability = 0.003;
  // fewest phones of that branch, so short commands are not taken for garbage (ours, measured)
  int prefix_garbage_min_phones = 5;
  // probability of each word arc of the command branch (0: 1 / number of branches at that point)
  double command_word_probability = 0.0;
  double language_weight = 6.5;   // pocketsphinx -lw applied to the grammar's probabilities (its default)
  double dither_rms = 2.0;        // deterministic noise added before decoding, 16-bit units (docs/speech.md)
  std::uint64_t dither_seed = 1;  // seed of that noise (the same for every call: recognition is a pure function)
  double padding_s = 0.3;         // audio kept before and after the detected speech, s (docs/speech.md)
  double max_duration_s = 30.0;   // longer buffers are rejected (invalid_input), s
  // decode an accepted command a second time with the phone loop alone for the confidence (about doubles its cost); false: confidence 1
  bool compute_confidence = true;
  // margin per frame over the phone loop (pocketsphinx's scaled log units) at which confidence is 1 - 1/e (ours, docs/speech.md)
  double confidence_scale = 0.001;
  VadParams vad{};  // endpointer (sample_rate must be 16000)

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

class CommandRecognizer {
 public:
  static constexpr int kSampleRate = 16000;  // the acoustic model's rate, Hz

  /// Loads the model, the dictionary and the vocabulary and builds the grammar (20-40 ms). Throws
  /// std::runtime_error naming the file and the problem (missing file, a vocabulary word missing
  /// from the dictionary, pocketsphinx failing to load), std::invalid_argument for bad params.
  explicit CommandRecognizer(const RecognizerParams& params = {});
  ~CommandRecognizer();
  CommandRecognizer(CommandRecognizer&&) noexcept;
  CommandRecognizer& operator=(CommandRecognizer&&) noexcept;

  /// Recognise one utterance (a buffer holding one phrase, with or without silence around it).
  /// status ok: value.command is the command. Otherwise status no_estimate with value.rejection
  /// no_speech / not_addressed / not_in_vocabulary, or status invalid_input with value.problem
  /// (empty buffer, sample_rate != 16000, longer than max_duration_s). `stamp` is copied.
  Stamped<Recognition> recognize(const std::int16_t* samples, std::size_t n, int sample_rate, double stamp = 0.0);
  /// Float samples in [-1, 1]; NaN, infinite or out-of-range samples are invalid_input.
  Stamped<Recognition> recognize(const float* samples, std::size_t n, int sample_rate, double stamp = 0.0);
  /// Decode samples as they are: no endpointing, no padding (the caller cut the utterance, e.g.
  /// RecognitionWorker). Dither is still added.
  Stamped<Recognition> recognizeSegment(const std::int16_t* samples, std::size_t n, double stamp = 0.0);
  /// The text channel, with the same rules (Vocabulary::parseText). Never allocates.
  Stamped<Recognition> recognizeText(std::string_view text, double stamp = 0.0) const noexcept;

  const Vocabulary& vocabulary() const noexcept;
  const RecognizerParams& params() const noexcept;
  /// The generated grammar in pocketsphinx's FSG text format (for docs and inspection).
  const std::string& grammar() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Stamped result of a recognition: ok for a command, no_estimate for a rejection, invalid_input.
Stamped<Recognition> stamped(const Recognition& r, double stamp) noexcept;

}  // namespace domo::speech
