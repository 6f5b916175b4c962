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
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "domo/core/data_path.hpp"
#include "domo/sim/robot_script.hpp"
#include "domo/sim/sim_robot.hpp"

namespace fs = std::filesystem;
using namespace domo;

namespace {

struct Options {
  std::string scenario;
  std::string out = "out/sim_view";
  double duration = -1.0;
  int width = 320, height = 240;
  int png_every = 10;       // write every n-th eye frame as PNG (3 Hz; the MP4 has every other frame)
  double video_fps = 15.0;  // MP4 frame rate (frames are taken from the 30 Hz eye stream)
  bool video = true, png = true, speech = false, quiet = false;
  std::string stills;                    // directory for still images ("" = none)
  std::vector<double> stills_at = {1.0, 4.5, 6.0, 9.0};
};

[[noreturn]] void usage(const std::string& error) {
  std::cerr << "domo_sim_view: " << error << "\n"
            << "usage: domo_sim_view [scenario.json] --out DIR [--duration S] [--size 320x240|160x120]\n"
            << "                     [--png-every N] [--video-fps F] [--no-video] [--no-png] [--speech] [--quiet]\n"
            << "                     [--stills DIR] [--stills-at T1,T2,...]\n";
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--out") o.out = value();
      else if (a == "--duration") o.duration = std::stod(value());
      else if (a == "--size") {
        const std::string v = value();
        if (v == "320x240") { o.width = 320; o.height = 240; }
        else if (v == "160x120") { o.width = 160; o.height = 120; }
        else usage("--size must be 320x240 or 160x120");
      }
      else if (a == "--png-every") o.png_every = std::max(1, std::stoi(value()));
      else if (a == "--video-fps") o.video_fps = std::stod(value());
      else if (a == "--no-video") o.video = false;
      else if (a == "--no-png") o.png = false;
      else if (a == "--speech") o.speech = true;
      else if (a == "--quiet") o.quiet = true;
      else if (a == "--stills") o.stills = value();
      else if (a == "--stills-at") {
        o.stills_at.clear();
        std::stringstream ss(value());
        std::string item;
        while (std::getline(ss, item, ',')) o.stills_at.push_back(std::stod(item));
      }
      else if (a == "-h" || a == "--help") usage("help");
      else if (!a.empty() && a[0] == '-') usage("unknown option " + a);
      else if (o.scenario.empty()) o.scenario = a;
      else usage("more than one scenario given");
    } catch (const std::invalid_argument&) {
      usage("bad number for " + a);
    }
  }
  if (!(o.video_fps > 0.0 && o.video_fps <= 30.0)) usage("--video-fps must be in (0, 30]");
  return o;
}

/// 16-bit mono PCM WAV.
void writeWav(const std::string& path, const std::vector<std::int16_t>& samples, int rate) {
  std::ofstream f(path, std::ios::binary);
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

cv::Mat composite(const cv::Mat& external, const cv::Mat& right, const cv::Mat& left, double t, const std::string& what) {
  cv::Mat out = external.clone();
  const int w = out.cols / 4, h = w * right.rows / right.cols;
  cv::Mat r, l;
  cv::resize(right, r, cv::Size(w, h));
  cv::resize(left, l, cv::Size(w, h));
  // Left eye on the left, right eye on the right (as the robot sees them).
  l.copyTo(out(cv::Rect(8, 8, w, h)));
  r.copyTo(out(cv::Rect(16 + w, 8, w, h)));
  cv::rectangle(out, cv::Rect(8, 8, w, h), cv::Scalar(255, 255, 255), 1);
  cv::rectangle(out, cv::Rect(16 + w, 8, w, h), cv::Scalar(255, 255, 255), 1);
  char buf[160];
  std::snprintf(buf, sizeof(buf), "t = %5.2f s   person: %s", t, what.c_str());
  cv::putText(out, buf, cv::Point(10, out.rows - 12), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(out, buf, cv::Point(10, out.rows - 12), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  sim::Scenario scenario;
  try {
    scenario = sim::loadScenario(opt.scenario.empty() ? dataPath("sim/scenarios/handover.json") : opt.scenario);
  } catch (const std::exception& e) {
    std::cerr << "domo_sim_view: " << e.what() << "\n";
    return 1;
  }
  const double duration = opt.duration > 0 ? opt.duration : scenario.duration;

  sim::SimParams params;
  params.image_width = opt.width;
  params.image_height = opt.height;
  params.speech_audio = opt.speech;
  fs::create_directories(opt.out);
  if (opt.png) {
    for (const char* d : {"right", "left", "external"}) fs::create_directories(fs::path(opt.out) / d);
  }
  if (!opt.stills.empty()) fs::create_directories(opt.stills);
  std::size_t next_still = 0;

  sim::SimRobot robot(scenario, params);
  sim::RobotScript script(robot, scenario.robot.script);
  std::ofstream log(fs::path(opt.out) / "log.jsonl");
  cv::VideoWriter video;
  const fs::path video_path = fs::path(opt.out) / "run.mp4";
  if (opt.video) {
    video.open(video_path.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), opt.video_fps,
               cv::Size(params.external_width, params.external_height));
    if (!video.isOpened()) std::cerr << "domo_sim_view: cannot open " << video_path << " for writing; no video\n";
  }

  const auto wall0 = std::chrono::steady_clock::now();
  std::int64_t last_frame = -1;
  int png_count = 0, video_frames = 0, log_lines = 0;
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
      const bool want_video = opt.video && video.isOpened() && t + 1e-9 >= next_video;
      if (want_png || want_video) {
        const sim::CameraFrame right = robot.latestFrame(sim::Eye::right);
        const sim::CameraFrame left = robot.latestFrame(sim::Eye::left);
        const cv::Mat external = robot.renderExternal();
        if (want_png) {
          char name[32];
          std::snprintf(name, sizeof(name), "%05lld.png", static_cast<long long>(frame));
          cv::imwrite((fs::path(opt.out) / "right" / name).string(), right.image);
          cv::imwrite((fs::path(opt.out) / "left" / name).string(), left.image);
          cv::imwrite((fs::path(opt.out) / "external" / name).string(), external);
          png_count += 3;
        }
        if (want_video) {
          video.write(composite(external, right.image, left.image, t, robot.person().currentAction()));
          ++video_frames;
          next_video += 1.0 / opt.video_fps;
        }
      }
    }
    while (!opt.stills.empty() && next_still < opt.stills_at.size() && t + 1e-9 >= opt.stills_at[next_still]) {
      char tag[32];
      std::snprintf(tag, sizeof(tag), "t%g", opt.stills_at[next_still]);
      const std::string stem = (fs::path(opt.stills) / ("sim_" + scenario.name + "_")).string();
      cv::imwrite(stem + "external_" + tag + ".png", robot.renderExternal());
      cv::imwrite(stem + "right_" + tag + ".png", robot.latestFrame(sim::Eye::right).image);
      cv::imwrite(stem + "left_" + tag + ".png", robot.latestFrame(sim::Eye::left).image);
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

  if (opt.speech && !recording.empty()) writeWav((fs::path(opt.out) / "microphone.wav").string(), recording, 16000);

  // Summary: what each object ended up doing.
  std::ofstream summary(fs::path(opt.out) / "summary.json");
  summary << "{\n  \"scenario\": \"" << scenario.name << "\",\n  \"simulated_seconds\": " << robot.time()
          << ",\n  \"wall_seconds\": " << wall << ",\n  \"real_time_factor\": " << robot.time() / wall
          << ",\n  \"person_actions_finished\": " << robot.person().finishedCount()
          << ",\n  \"person_actions_failed\": " << robot.person().failedCount()
          << ",\n  \"robot_script_timeouts\": " << script.timeouts() << ",\n  \"objects_in_right_hand\": [";
  bool first = true;
  for (const sim::ObjectSpec& o : scenario.objects) {
    if (robot.objectInHand(o.name, body::Side::right)) {
      summary << (first ? "" : ", ") << "\"" << o.name << "\"";
      first = false;
    }
  }
  summary << "],\n  \"utterances\": [";
  for (std::size_t i = 0; i < heard.size(); ++i) {
    summary << (i ? ", " : "") << "{\"t\": " << heard[i].time << ", \"text\": \"" << heard[i].text << "\"}";
  }
  summary << "],\n  \"microphone_samples\": " << mic_samples << ",\n  \"png_files\": " << png_count
          << ",\n  \"video_frames\": " << video_frames << ",\n  \"log_lines\": " << log_lines << "\n}\n";
  std::cout << "domo_sim_view: " << scenario.name << ": " << robot.time() << " s simulated in " << wall << " s ("
            << robot.time() / wall << "x real time); wrote " << png_count << " PNGs, " << video_frames
            << " video frames (" << video_path.string() << "), " << log_lines << " log lines to " << opt.out << "\n";
  return 0;
}
