#include "domo/attention/gaze_arbiter.hpp"

#include <cmath>
#include <stdexcept>

namespace domo::attention {

GazeArbiter::GazeArbiter(const GazeArbiterParams& params) : params_(params) {
  if (!(params_.hysteresis >= 0.0) || !std::isfinite(params_.hysteresis)) {
    throw std::invalid_argument("GazeArbiterParams: hysteresis must be finite and >= 0");
  }
  if (params_.max_writers < 1) throw std::invalid_argument("GazeArbiterParams: max_writers must be >= 1");
  writers_.reserve(std::size_t(params_.max_writers));
}

GazeWriterId GazeArbiter::addWriter(const std::string& name, double fixed_priority) {
  if (name.empty()) throw std::invalid_argument("GazeArbiter::addWriter: empty writer name");
  if (!std::isfinite(fixed_priority)) {
    throw std::invalid_argument("GazeArbiter::addWriter: priority of '" + name + "' is not finite");
  }
  for (const Writer& w : writers_) {
    if (w.name == name) throw std::invalid_argument("GazeArbiter::addWriter: writer '" + name + "' exists");
  }
  if (int(writers_.size()) >= params_.max_writers) {
    throw std::invalid_argument("GazeArbiter::addWriter: more than max_writers = " +
                                std::to_string(params_.max_writers) + " writers ('" + name + "')");
  }
  Writer w;
  w.name = name;
  w.fixed = fixed_priority;
  writers_.push_back(w);
  return GazeWriterId(writers_.size() - 1);
}

const std::string& GazeArbiter::writerName(GazeWriterId id) const {
  if (id < 0 || id >= int(writers_.size())) throw std::out_of_range("GazeArbiter::writerName: unknown writer");
  return writers_[std::size_t(id)].name;
}

bool GazeArbiter::write(GazeWriterId id, const SesPoint& x_S, double increment) noexcept {
  if (id < 0 || id >= int(writers_.size()) || !x_S.finite() || !(increment >= 0.0) || !std::isfinite(increment)) {
    return false;
  }
  Writer& w = writers_[std::size_t(id)];
  w.target = x_S;
  w.increment = increment;
  w.wrote = true;
  return true;
}

Stamped<SesPoint> GazeArbiter::arbitrate(double stamp) noexcept {
  int best = -1;
  double best_p = 0.0;
  for (int i = 0; i < int(writers_.size()); ++i) {
    const Writer& w = writers_[std::size_t(i)];
    if (!w.wrote) continue;
    const double p = w.fixed + w.increment;
    // Highest priority wins; on a tie the holder keeps the gaze, then the first registered.
    if (best < 0 || p > best_p || (p == best_p && i == holder_)) {
      best = i;
      best_p = p;
    }
  }
  if (best >= 0 && holder_ >= 0 && best != holder_ && writers_[std::size_t(holder_)].wrote &&
      stamp - held_since_ < params_.hysteresis) {
    best = holder_;  // hysteresis: the holder keeps the gaze for a while after a switch
  }
  if (best != holder_) held_since_ = stamp;
  holder_ = best;
  target_ = best >= 0 ? Stamped<SesPoint>::make(stamp, writers_[std::size_t(best)].target)
                      : Stamped<SesPoint>::fail(stamp, Status::no_estimate);
  for (Writer& w : writers_) {
    w.wrote = false;
    w.increment = 0.0;  // priorities revert to their fixed values each cycle
  }
  return target_;
}

std::optional<GazeWriterId> GazeArbiter::holder() const noexcept {
  if (holder_ < 0) return std::nullopt;
  return holder_;
}

}  // namespace domo::attention
