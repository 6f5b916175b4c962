// domo_sim_view: runs a scenario on the simulated Domo and writes what happened — the two eye
// camera streams and the external view as PNG frames, an MP4 (external view with the eye images
// inset), a JSON-lines state log and a summary (docs/sim.md "domo_sim_view").
//
//   domo_sim_view [scenario.json] --out DIR [--duration S] [--size 320x240|160x120]
//                 [--png-every N] [--video-fps F] [--no-video] [--no-png] [--speech] [--quiet]
//                 [--stills DIR] [--stills-at T1,T2,...]
//
// --stills writes sim_<scenario>_{external,right,left}_t<T>.png at the given times (the images of
// docs/sim.md are made this way). --speech synthesises what the person says into the microphone
// (espeak-ng) and writes the microphone stream to microphone.wav.
//
// Without a scenario it runs data/sim/scenarios/handover.json (the person hands Domo a bottle).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "domo/core/data_path.hpp"
#include "domo/sim/robot_script.hpp"
#include "domo/sim/sim_robot.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/text.hpp"

using namespace domo;

namespace {

struct Options {
  std::string scenario;
  std::string out = "out/sim_view";
  double duration = -1.0;
  examples::EyeSize size;
  int png_every = 10;       // write every n-th eye frame as PNG (3 Hz; the MP4 has every other frame)
  double video_fps = 15.0;  // MP4 frame rate (frames are taken from the 30 Hz eye stream)
  bool video = true, png = true, speech = false, quiet = false;
  std::string stills;  // directory for still images ("" = none)
  std::vector<double> stills_at = {1.0, 4.5, 6.0, 9.0};
};

/// 16-bit mono PCM WAV.
void writeWav(const std::string& path, const std::vector<std::int16_t>& samples, int rate) {
  std::ofstream f = examples::openForWriting(path);
  auto u32 = [&](std::uint32_t v) { f.write(reinterpret_cast<const char*>(&v), 4); };
  auto u16 = [&](std::uint16_t v) { f.write(reinterpret_cast<const char*>(&v), 2); };
  const std::uint32_t bytes = static_cast<std::uint32_t>(samples.size() * 2);
  f.write("RIFF", 4);
  u32(36 + bytes);
  f.write("WAVEfmt ", 8);
  u32(16);
  u16(1);  // PCM
  u16(1);  // mono
  u32(static_cast<std::uint32_t>(rate));
  u32(static_cast<std::uint32_t>(rate * 2));
  u16(2);
  u16(16);
  f.write("data", 4);
  u32(bytes);
  f.write(reinterpret_cast<const char*>(samples.data()), static_cast<std::streamsize>(bytes));
}

std::string caption(double t, const std::string& what) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "t = %5.2f s   person: %s", t, what.c_str());
  return buf;
}

}  // namespace

int run(const Options& opt);

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Runs a scenario on the simulated Domo with its robot script and writes what happened.",
               "domo_sim_view"};
  app.add_option("scenario", opt.scenario, "scenario file (default: data/sim/scenarios/handover.json)");
  app.add_option("--out", opt.out, "output folder")->capture_default_str();
  app.add_option("--duration", opt.duration, "simulated seconds (default: the scenario's)")
      ->check(examples::positive());
  examples::addEyeSize(app, opt.size);
  app.add_option("--png-every", opt.png_every, "write every N-th eye frame as PNG")
      ->check(examples::wholeWithin(1, 1000000))
      ->capture_default_str();
  app.add_option("--video-fps", opt.video_fps, "MP4 frame rate, in (0, 30]")
      ->check(examples::positiveUpTo(30.0))
      ->capture_default_str();
  app.add_flag("!--no-video", opt.video, "write no run.mp4");
  app.add_flag("!--no-png", opt.png, "write no PNG frames");
  app.add_flag("--speech", opt.speech, "synthesise what the person says into the microphone (microphone.wav)");
  app.add_flag("--quiet", opt.quiet, "no progress line");
  app.add_option("--stills", opt.stills, "folder for the stills sim_<scenario>_{external,right,left}_t<T>.png");
  app.add_option("--stills-at", opt.stills_at, "times of the stills, s")
      ->delimiter(',')
      ->check(examples::nonNegative())
      ->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_sim_view", [&] { return run(opt); });
}

int run(const Options& opt) {
  const sim::Scenario scenario =
      sim::loadScenario(opt.scenario.empty() ? dataPath("sim/scenarios/handover.json") : opt.scenario);
  const double duration = opt.duration > 0 ? opt.duration : scenario.duration;

  sim::SimParams params;
  params.image_width = opt.size.width;
  params.image_height = opt.size.height;
  params.speech_audio = opt.speech;
  const examples::OutputDir out(opt.out);
  if (opt.png) {  // the frames of this run only
    for (const char* d : {"right", "left", "external"}) out.subdir(d, ".png");
  }
  const std::optional<examples::OutputDir> stills =
      opt.stills.empty() ? std::nullopt : std::optional<examples::OutputDir>(std::in_place, opt.stills);
  std::size_t next_still = 0;

  sim::SimRobot robot(scenario, params);
  sim::RobotScript script(robot, scenario.robot.script);
  std::ofstream log = out.open("log.jsonl");
  examples::Mp4Writer video;
  const std::filesystem::path video_path = out.file("run.mp4");
  if (opt.video) {
    video.open(video_path, opt.video_fps, cv::Size(params.external_width, params.external_height), "domo_sim_view");
  }

  const auto wall0 = std::chrono::steady_clock::now();
  std::int64_t last_frame = -1;
  int png_count = 0, log_lines = 0;
  double next_log = 0.0, next_video = 0.0, next_progress = 1.0;
  const int steps_per_quantum = static_cast<int>(std::lround(0.01 / robot.dt()));
  std::vector<std::int16_t> mic(16000);
  std::vector<std::int16_t> recording;  // with --speech: the whole microphone stream (microphone.wav)
  std::size_t mic_samples = 0;
  std::vector<sim::HeardSpeech> heard;
  while (robot.time() < duration - 1e-9) {
    script.update(robot);  // the 100 Hz layer
    for (int i = 0; i < steps_per_quantum; ++i) robot.step();
    const double t = robot.time();
    if (t + 1e-9 >= next_log) {
      log << robot.stateJson() << "\n";
      ++log_lines;
      next_log += params.log_period;
    }
    for (const sim::HeardSpeech& u : robot.takeUtterances()) heard.push_back(u);
    const std::size_t got = robot.readMicrophone(mic.data(), mic.size());
    mic_samples += got;
    if (opt.speech) recording.insert(recording.end(), mic.begin(), mic.begin() + static_cast<std::ptrdiff_t>(got));
    const std::int64_t frame = robot.latestFrameIndex(sim::Eye::right);
    if (frame != last_frame && frame >= 0) {
      last_frame = frame;
      const bool want_png = opt.png && frame % opt.png_every == 0;
      const bool want_video = opt.video && video.isOpen() && t + 1e-9 >= next_video;
      if (want_png || want_video) {
        const sim::CameraFrame right = robot.latestFrame(sim::Eye::right);
        const sim::CameraFrame left = robot.latestFrame(sim::Eye::left);
        const cv::Mat external = robot.renderExternal();
        if (want_png) {
          char name[32];
          std::snprintf(name, sizeof(name), "%05lld.png", static_cast<long long>(frame));
          examples::writeImage(out.file("right") / name, right.image);
          examples::writeImage(out.file("left") / name, left.image);
          examples::writeImage(out.file("external") / name, external);
          png_count += 3;
        }
        if (want_video) {
          const std::string what = caption(t, robot.person().currentAction());
          video.write(examples::eyesInset(external, right.image, left.image, 4, what));
          next_video += 1.0 / opt.video_fps;
        }
      }
    }
    while (stills && next_still < opt.stills_at.size() && t + 1e-9 >= opt.stills_at[next_still]) {
      char tag[32];
      std::snprintf(tag, sizeof(tag), "t%g", opt.stills_at[next_still]);
      const std::string stem = "sim_" + scenario.name + "_";
      examples::writeImage(stills->file(stem + "external_" + tag + ".png"), robot.renderExternal());
      examples::writeImage(stills->file(stem + "right_" + tag + ".png"), robot.latestFrame(sim::Eye::right).image);
      examples::writeImage(stills->file(stem + "left_" + tag + ".png"), robot.latestFrame(sim::Eye::left).image);
      ++next_still;
    }
    if (!opt.quiet && t + 1e-9 >= next_progress) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      std::fprintf(stderr, "\r[%5.1f%%] t = %6.2f / %.2f s   %.2fx real time   person: %-12s robot: %-10s",
                   100.0 * t / duration, t, duration, t / std::max(wall, 1e-9), robot.person().currentAction().c_str(),
                   script.currentAction().c_str());
      next_progress += 1.0;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!opt.quiet) std::fprintf(stderr, "\n");

  if (opt.speech && !recording.empty()) writeWav(out.file("microphone.wav").string(), recording, 16000);

  // Summary: what each object ended up doing.
  std::ofstream summary = out.open("summary.json");
  summary << "{\n  \"scenario\": " << examples::jsonString(scenario.name)
          << ",\n  \"simulated_seconds\": " << robot.time() << ",\n  \"wall_seconds\": " << wall
          << ",\n  \"real_time_factor\": " << robot.time() / wall
          << ",\n  \"person_actions_finished\": " << robot.person().finishedCount()
          << ",\n  \"person_actions_failed\": " << robot.person().failedCount()
          << ",\n  \"robot_script_timeouts\": " << script.timeouts() << ",\n  \"objects_in_right_hand\": [";
  bool first = true;
  for (const sim::ObjectSpec& o : scenario.objects) {
    if (robot.objectInHand(o.name, body::Side::right)) {
      summary << (first ? "" : ", ") << examples::jsonString(o.name);
      first = false;
    }
  }
  summary << "],\n  \"utterances\": [";
  for (std::size_t i = 0; i < heard.size(); ++i) {
    summary << (i ? ", " : "") << "{\"t\": " << heard[i].time << ", \"text\": " << examples::jsonString(heard[i].text)
            << "}";
  }
  summary << "],\n  \"microphone_samples\": " << mic_samples << ",\n  \"png_files\": " << png_count
          << ",\n  \"video_frames\": " << video.frames() << ",\n  \"log_lines\": " << log_lines << "\n}\n";
  std::cout << "domo_sim_view: " << scenario.name << ": " << robot.time() << " s simulated in " << wall << " s ("
            << robot.time() / wall << "x real time); wrote " << png_count << " PNGs, " << video.frames()
            << " video frames (" << video_path.string() << "), " << log_lines << " log lines to " << opt.out << "\n";
  return 0;
}
