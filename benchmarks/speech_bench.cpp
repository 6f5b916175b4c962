// Speech (docs/speech.md): synthesis time per phrase (espeak-ng + resampling to 16 kHz), recognition
// time per utterance and its real-time factor (pocketsphinx with the garbage-phone grammar), the
// text channel, the endpointer per 10 ms of audio, and one VocalRequest tick.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "domo/robot/kinematic_robot.hpp"
#include "domo/slate/slate.hpp"
#include "domo/speech/command_recognizer.hpp"
#include "domo/speech/speech_synthesizer.hpp"
#include "domo/speech/vocal_request.hpp"

namespace {

using namespace domo;
using namespace domo::speech;

const char* const kPhrases[] = {"domo hold this", "domo put this on the shelf", "take the cup"};

std::vector<std::int16_t> noisy(const std::string& text, double snr_db = 30.0) {
  auto s = SpeechSynthesizer().synthesize(text);
  std::vector<std::int16_t> out(4800, 0);
  out.insert(out.end(), s.begin(), s.end());
  out.insert(out.end(), 4800, 0);
  double e = 0.0;
  std::size_t k = 0;
  for (auto v : s) {
    if (std::abs(static_cast<int>(v)) > 200) {
      e += static_cast<double>(v) * v;
      ++k;
    }
  }
  std::mt19937_64 gen(1);
  std::normal_distribution<double> noise(0.0, std::sqrt(e / static_cast<double>(k)) / std::pow(10.0, snr_db / 20.0));
  for (auto& v : out) v = static_cast<std::int16_t>(std::clamp(std::round(v + noise(gen)), -32768.0, 32767.0));
  return out;
}

void BM_Synthesize(benchmark::State& state) {
  const SpeechSynthesizer tts;
  const std::string text = kPhrases[state.range(0)];
  std::vector<std::int16_t> out;
  for (auto _ : state) {
    tts.synthesize(text, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(text);
  state.counters["audio_s"] = static_cast<double>(out.size()) / 16000.0;
}
BENCHMARK(BM_Synthesize)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

void BM_RecognizerInit(benchmark::State& state) {
  for (auto _ : state) {
    CommandRecognizer r;
    benchmark::DoNotOptimize(&r);
  }
}
BENCHMARK(BM_RecognizerInit)->Unit(benchmark::kMillisecond);

// One utterance with 0.3 s of context each side at 30 dB SNR: a command (decoded, plus the
// phone-loop decode for the confidence) or a sentence not addressed to Domo (one decode).
void BM_Recognize(benchmark::State& state) {
  CommandRecognizer rec;
  const std::string text = kPhrases[state.range(0)];
  const auto audio = noisy(text);
  Stamped<Recognition> r;
  for (auto _ : state) {
    r = rec.recognize(audio.data(), audio.size(), 16000);
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(text + " -> " + std::string(r.ok() ? name(r.value.command) : name(r.value.rejection)));
  const double seconds = static_cast<double>(audio.size()) / 16000.0;
  state.counters["audio_s"] = seconds;
  state.counters["rtf"] =
      benchmark::Counter(seconds, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Recognize)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_RecognizeNoSpeech(benchmark::State& state) {
  CommandRecognizer rec;
  std::vector<std::int16_t> noise(32000);
  std::mt19937_64 gen(2);
  std::normal_distribution<double> n(0.0, 300.0);
  for (auto& v : noise) v = static_cast<std::int16_t>(std::round(n(gen)));
  for (auto _ : state) benchmark::DoNotOptimize(rec.recognize(noise.data(), noise.size(), 16000));
}
BENCHMARK(BM_RecognizeNoSpeech)->Unit(benchmark::kMicrosecond);

void BM_RecognizeText(benchmark::State& state) {
  const Vocabulary v = Vocabulary::loadDefault();
  for (auto _ : state) benchmark::DoNotOptimize(v.parseText("Domo, put this on the shelf."));
}
BENCHMARK(BM_RecognizeText);

// The endpointer on one 10 ms chunk (what the tick does with the microphone).
void BM_VadChunk(benchmark::State& state) {
  VoiceActivityDetector vad;
  const auto audio = noisy("domo hold this");
  SpeechSegment segs[4];
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(vad.process(audio.data() + i, 160, segs, 4));
    i = (i + 160) % (audio.size() - 160);
  }
}
BENCHMARK(BM_VadChunk);

// One 10 ms cycle of a process with VocalRequest listening to the KinematicRobot's microphone
// (silence with a noise floor): audio read, endpointing, ring copy, result poll, boosts.
void BM_VocalRequestTick(benchmark::State& state) {
  SteppedClock clock;
  robot::KinematicRobot robot;
  std::vector<std::int16_t> mic(16000 * 60);
  std::mt19937_64 gen(3);
  std::normal_distribution<double> n(0.0, 100.0);
  for (auto& v : mic) v = static_cast<std::int16_t>(std::round(n(gen)));
  robot.setAudioScript([&](double t, std::int16_t* s, std::size_t k) {
    const auto first = static_cast<std::size_t>(std::llround(t * 16000.0)) % (mic.size() - 4096);
    for (std::size_t i = 0; i < k; ++i) s[i] = mic[first + i];
  });
  slate::Process p(clock);
  robot::RobotBridge bridge(p, robot);
  VocalRequestParams params;
  params.listen = state.range(0) != 0;
  auto& vocal = p.add<VocalRequest>(bridge, robot, params);
  clock.attach(robot);
  p.runCycles(10);
  for (auto _ : state) p.runCycles(1);
  state.SetLabel(params.listen ? "listening" : "text only");
  benchmark::DoNotOptimize(vocal.heard());
}
BENCHMARK(BM_VocalRequestTick)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
BENCHMARK_MAIN();
