// The energy endpointer (voice_activity.hpp): utterance boundaries on synthetic signals, noise,
// chunking invariance, the length limits, bad parameters, no allocation.
#include "domo/speech/voice_activity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"
#include "speech_test_util.hpp"

namespace domo::speech {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Background noise of RMS 100 with tone bursts (1 kHz, RMS 3000) at [start, end) seconds.
std::vector<std::int16_t> bursts(double total_s, const std::vector<std::pair<double, double>>& on,
                                 std::uint64_t seed = 3) {
  auto x = testutil::whiteNoise(static_cast<std::size_t>(total_s * 16000), 100.0, seed);
  for (const auto& [a, b] : on) {
    for (auto i = static_cast<std::size_t>(a * 16000); i < static_cast<std::size_t>(b * 16000) && i < x.size(); ++i) {
      x[i] = static_cast<std::int16_t>(x[i] + 3000.0 * std::sqrt(2.0) * std::sin(2 * kPi * 1000.0 * i / 16000.0));
    }
  }
  return x;
}

std::vector<SpeechSegment> run(const std::vector<std::int16_t>& x, std::size_t chunk, const VadParams& p = {}) {
  VoiceActivityDetector vad(p);
  std::vector<SpeechSegment> out;
  SpeechSegment buf[8];
  for (std::size_t i = 0; i < x.size(); i += chunk) {
    const std::size_t n = std::min(chunk, x.size() - i);
    const std::size_t k = vad.process(x.data() + i, n, buf, 8);
    out.insert(out.end(), buf, buf + k);
  }
  SpeechSegment tail;
  if (vad.flush(tail)) out.push_back(tail);
  return out;
}

TEST(VoiceActivity, SilenceAndStationaryNoiseAreNotSpeech) {
  EXPECT_TRUE(run(std::vector<std::int16_t>(48000, 0), 160).empty());
  EXPECT_TRUE(run(testutil::whiteNoise(48000, 2.0, 1), 160).empty());     // dither level
  EXPECT_TRUE(run(testutil::whiteNoise(48000, 1000.0, 2), 160).empty());  // loud white noise
  EXPECT_TRUE(run(testutil::whiteNoise(48000, 8000.0, 4), 160).empty());
}

TEST(VoiceActivity, FindsABurstAndItsBoundaries) {
  const auto x = bursts(3.0, {{1.0, 1.6}});
  const auto segs = run(x, 160);
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_NEAR(segs[0].start / 16000.0, 1.0, 0.011);  // frame resolution
  EXPECT_NEAR(segs[0].end / 16000.0, 1.6, 0.011);
  EXPECT_FALSE(segs[0].cut);
  // It is reported one hangover (400 ms) after the end.
  VoiceActivityDetector vad;
  SpeechSegment s;
  std::size_t reported_at = 0;
  for (std::size_t i = 0; i < x.size() && reported_at == 0; ++i) {
    if (vad.process(&x[i], 1, &s, 1) == 1) reported_at = i + 1;
  }
  EXPECT_NEAR(reported_at / 16000.0, 1.6 + 0.4, 0.011);
}

TEST(VoiceActivity, PausesShorterThanTheHangoverStayInOneUtterance) {
  EXPECT_EQ(run(bursts(4.0, {{1.0, 1.5}, {1.7, 2.2}}), 160).size(), 1u);  // 200 ms pause (a comma)
  EXPECT_EQ(run(bursts(4.0, {{1.0, 1.5}, {2.1, 2.6}}), 160).size(), 2u);  // 600 ms pause
}

TEST(VoiceActivity, ClicksAreIgnoredAndLongSoundsAreCut) {
  EXPECT_TRUE(run(bursts(2.0, {{1.0, 1.05}}), 160).empty());  // 50 ms < min_speech_ms
  VadParams no_creep;
  no_creep.floor_rise_db_per_s = 0.0;
  const auto tone = bursts(12.0, {{1.0, 11.0}});
  const auto segs = run(tone, 160, no_creep);
  ASSERT_GE(segs.size(), 1u);
  EXPECT_TRUE(segs[0].cut);
  EXPECT_NEAR((segs[0].end - segs[0].start) / 16000.0, 8.0, 0.011);  // max_utterance_ms
  // With the floor creeping up 3 dB/s, a steady 29.5 dB tone is absorbed as noise after
  // (29.5 - 9) / 3 = 6.8 s, before the cut.
  const auto absorbed = run(tone, 160);
  ASSERT_EQ(absorbed.size(), 1u);
  EXPECT_FALSE(absorbed[0].cut);
  EXPECT_NEAR((absorbed[0].end - absorbed[0].start) / 16000.0, 6.8, 0.5);
}

TEST(VoiceActivity, SegmentsDoNotDependOnTheChunking) {
  const auto x = bursts(6.0, {{0.5, 1.2}, {2.0, 2.3}, {3.0, 4.1}}, 9);
  const auto ref = run(x, 160);
  ASSERT_EQ(ref.size(), 3u);
  for (std::size_t chunk : {1u, 37u, 441u, 4096u}) {
    const auto segs = run(x, chunk);
    ASSERT_EQ(segs.size(), ref.size()) << chunk;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      EXPECT_EQ(segs[i].start, ref[i].start) << chunk;
      EXPECT_EQ(segs[i].end, ref[i].end) << chunk;
    }
  }
}

TEST(VoiceActivity, AbsorbsAStepInTheNoise) {
  // Noise RMS 100 for 2 s, then RMS 1000 (20 dB up) for 14 s: at most one (cut) utterance, then quiet.
  auto x = testutil::whiteNoise(16 * 16000, 100.0, 5);
  const auto loud = testutil::whiteNoise(14 * 16000, 1000.0, 6);
  std::copy(loud.begin(), loud.end(), x.begin() + 2 * 16000);
  VoiceActivityDetector vad;
  SpeechSegment buf[8];
  std::size_t found = vad.process(x.data(), 12 * 16000, buf, 8);
  EXPECT_LE(found, 1u);
  EXPECT_FALSE(vad.inSpeech());
  found = vad.process(x.data() + 12 * 16000, 4 * 16000, buf, 8);
  EXPECT_EQ(found, 0u);
  EXPECT_NEAR(vad.noiseFloorRms(), 1000.0, 150.0);
}

TEST(VoiceActivity, InterruptDropsTheUtteranceInProgress) {
  const auto x = bursts(3.0, {{1.0, 1.6}});
  VoiceActivityDetector vad;
  SpeechSegment buf[4];
  const std::size_t cut = 20800;  // 1.3 s
  EXPECT_EQ(vad.process(x.data(), cut, buf, 4), 0u);
  EXPECT_TRUE(vad.inSpeech());
  vad.interrupt();
  EXPECT_FALSE(vad.inSpeech());
  // The rest of the burst (1.3-1.6 s) is a new, shorter utterance.
  EXPECT_EQ(vad.process(x.data() + cut, x.size() - cut, buf, 4), 1u);
  EXPECT_NEAR(buf[0].start / 16000.0, 1.3, 0.011);
  EXPECT_EQ(vad.samplesProcessed(), x.size());
  vad.reset();
  EXPECT_EQ(vad.samplesProcessed(), 0u);
}

TEST(VoiceActivity, BadParametersThrowNamingTheField) {
  auto message = [](VadParams p) -> std::string {
    try {
      VoiceActivityDetector v(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  VadParams p;
  p.threshold_db = std::nan("");
  EXPECT_NE(message(p).find("VadParams.threshold_db"), std::string::npos);
  p = {};
  p.frame_ms = 0;
  EXPECT_NE(message(p).find("VadParams.frame_ms"), std::string::npos);
  p = {};
  p.hangover_ms = 0;
  EXPECT_NE(message(p).find("VadParams.hangover_ms"), std::string::npos);
  p = {};
  p.max_utterance_ms = 10;
  EXPECT_NE(message(p).find("VadParams.max_utterance_ms"), std::string::npos);
}

TEST(VoiceActivity, DoesNotAllocate) {
  const auto x = bursts(4.0, {{1.0, 1.6}, {2.5, 3.0}});
  VoiceActivityDetector vad;
  SpeechSegment buf[4];
  std::size_t found = 0;
  test::AllocationCounter count;
  for (std::size_t i = 0; i < x.size(); i += 160) found += vad.process(x.data() + i, 160, buf, 4);
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_EQ(found, 2u);
}

}  // namespace
}  // namespace domo::speech
