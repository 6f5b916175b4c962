#pragma once
// An N-dimensional histogram of weighted detections whose weights decay linearly with time.
// It is the estimator of Eq. 6.5 (thesis §6.3.2): p(x|f) ≈ Σ w(x_i) δ(bin(x_i) = bin(x)) / Σ w(x_i),
// each detection starting at weight w0 (1.0 in the thesis), decremented by Δw per second and
// removed once below min_weight (0.01). With Δw = 0 it is a plain weighted histogram (the tip
// priors of §9.4, Eq. 9.12).
//
// Each bin keeps n (count), Σw0 and Σt_i of its live detections, so its weight at time t is
// Σw0 − Δw (n t − Σt_i): exact linear decay at O(1) per bin. Live detections sit in a min-heap on
// their expiry time, preallocated at construction, so add() and advance() never allocate.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "domo/core/random.hpp"
#include "domo/core/types.hpp"

namespace domo {

template <int N>
class DecayingHistogram {
  static_assert(N >= 1 && N <= 4, "DecayingHistogram supports 1 to 4 dimensions");

 public:
  using Point = Eigen::Matrix<double, N, 1>;
  using Index = std::array<int, N>;

  struct Axis {
    double min = 0.0;  // lower edge of the first bin
    double max = 1.0;  // upper edge of the last bin
    int bins = 1;      // number of bins along this axis
  };

  struct Params {
    std::array<Axis, N> axes{};       // range and bin count per dimension
    double decay_per_second = 0.0;    // Δw_f: weight lost per second by each detection (§6.3.2)
    double min_weight = 0.01;         // detections below this weight are removed (§6.3.2)
    std::size_t capacity = 1u << 16;  // live detections kept when decaying; when full the one
                                      // closest to expiry is dropped
  };

  /// Bounds checked before anything is allocated (the bins take 24 bytes each, the live
  /// detections 40 bytes each), so a bad Params or file fails with a clear error, not bad_alloc.
  static constexpr std::size_t kMaxBins = std::size_t{1} << 22;      // all bins together (4 194 304)
  static constexpr std::size_t kMaxCapacity = std::size_t{1} << 22;  // live detections
  static constexpr double kMaxWeight = 1e6;                          // w0 of one detection (1 in §6.3.2)

  explicit DecayingHistogram(const Params& p) : p_(p) {
    std::size_t total = 1;
    for (int d = 0; d < N; ++d) {
      const Axis& a = p_.axes[d];
      if (!(a.bins > 0) || !(a.max > a.min) || !std::isfinite(a.min) || !std::isfinite(a.max)) {
        throw std::invalid_argument("DecayingHistogram: axis " + std::to_string(d) +
                                    " needs bins > 0 and a finite range with max > min");
      }
      if (static_cast<std::size_t>(a.bins) > kMaxBins / total) {
        throw std::invalid_argument("DecayingHistogram: more than " + std::to_string(kMaxBins) + " bins in all (axis " +
                                    std::to_string(d) + " has " + std::to_string(a.bins) + ")");
      }
      stride_[d] = total;
      total *= static_cast<std::size_t>(a.bins);
    }
    if (!(p_.decay_per_second >= 0.0) || !std::isfinite(p_.decay_per_second)) {
      throw std::invalid_argument("DecayingHistogram: decay_per_second must be finite and >= 0");
    }
    if (!(p_.min_weight >= 0.0) || !std::isfinite(p_.min_weight)) {
      throw std::invalid_argument("DecayingHistogram: min_weight must be finite and >= 0");
    }
    if (p_.capacity > kMaxCapacity) {
      throw std::invalid_argument("DecayingHistogram: capacity " + std::to_string(p_.capacity) + " is more than " +
                                  std::to_string(kMaxCapacity));
    }
    bins_.assign(total, Bin{});
    if (decaying()) heap_.reserve(p_.capacity);
  }

  const Params& params() const noexcept { return p_; }
  std::size_t binCount() const noexcept { return bins_.size(); }
  bool decaying() const noexcept { return p_.decay_per_second > 0.0; }
  double now() const noexcept { return now_; }
  /// Number of detections that contribute (live ones when decaying, all ever added otherwise).
  std::size_t detections() const noexcept { return count_; }

  /// The bin containing x, or nullopt if x is outside the histogram's range or not finite.
  std::optional<Index> binOf(const Point& x) const noexcept {
    Index idx{};
    for (int d = 0; d < N; ++d) {
      const Axis& a = p_.axes[d];
      if (!std::isfinite(x[d]) || x[d] < a.min || x[d] > a.max) return std::nullopt;
      int i = static_cast<int>(std::floor((x[d] - a.min) / (a.max - a.min) * a.bins));
      idx[d] = std::min(i, a.bins - 1);
    }
    return idx;
  }

  /// The centre of a bin.
  Point binCentre(const Index& idx) const noexcept {
    Point c;
    for (int d = 0; d < N; ++d) {
      const Axis& a = p_.axes[d];
      c[d] = a.min + (idx[d] + 0.5) * (a.max - a.min) / a.bins;
    }
    return c;
  }

  /// Adds a detection at x seen at time t with initial weight w0 (1.0 in §6.3.2). Advances the
  /// clock to t first. Returns false (and adds nothing) if x is outside the range, or w0 is not a
  /// positive number of at most kMaxWeight. Never allocates.
  bool add(const Point& x, double t, double w0 = 1.0) noexcept {
    if (!std::isfinite(t) || !(w0 > 0.0) || !(w0 <= kMaxWeight)) return false;
    const auto idx = binOf(x);
    if (!idx) return false;
    advance(t);
    const std::size_t b = linear(*idx);
    if (decaying()) {
      if (w0 < p_.min_weight) return false;
      if (heap_.size() >= p_.capacity) popExpiring();
      heap_.push_back(Live{now_ + (w0 - p_.min_weight) / p_.decay_per_second, b, w0, now_});
      std::push_heap(heap_.begin(), heap_.end(), Later{});
    }
    insert(b, w0, now_);
    return true;
  }

  /// Moves the clock to t, removing detections whose weight has fallen below min_weight. Times
  /// earlier than now() are ignored.
  void advance(double t) noexcept {
    if (!std::isfinite(t) || t < now_) return;
    now_ = t;
    while (!heap_.empty() && heap_.front().expiry < now_) popExpiring();
  }

  /// Weight of a bin at the current time.
  double binWeight(const Index& idx) const noexcept { return weightOf(bins_[linear(idx)]); }

  /// Sum of all weights at the current time (the denominator of Eq. 6.5).
  double totalWeight() const noexcept { return std::max(0.0, weightOf(total_)); }

  /// p(x|f) of Eq. 6.5: the weight of x's bin over the total weight; 0 outside or when empty.
  double probability(const Point& x) const noexcept {
    const double total = totalWeight();
    const auto idx = binOf(x);
    if (!idx || total <= 0.0) return 0.0;
    return binWeight(*idx) / total;
  }

  /// The heaviest bin, or nullopt if the histogram is empty.
  std::optional<Index> argmax() const noexcept {
    double best = 0.0;
    std::size_t bi = bins_.size();
    for (std::size_t i = 0; i < bins_.size(); ++i) {
      if (bins_[i].n == 0) continue;
      const double w = weightOf(bins_[i]);
      if (w > best) {
        best = w;
        bi = i;
      }
    }
    if (bi == bins_.size()) return std::nullopt;
    return unlinear(bi);
  }

  /// A point drawn from the distribution: a bin with probability ∝ weight, then uniform within it.
  std::optional<Point> sample(Rng& rng) const {
    const double total = totalWeight();
    if (total <= 0.0) return std::nullopt;
    double r = rng.uniform(0.0, total);
    std::size_t chosen = bins_.size();
    for (std::size_t i = 0; i < bins_.size(); ++i) {
      if (bins_[i].n == 0) continue;
      chosen = i;
      r -= weightOf(bins_[i]);
      if (r <= 0.0) break;
    }
    if (chosen == bins_.size()) return std::nullopt;
    const Index idx = unlinear(chosen);
    Point x;
    for (int d = 0; d < N; ++d) {
      const Axis& a = p_.axes[d];
      const double w = (a.max - a.min) / a.bins;
      x[d] = a.min + (idx[d] + rng.uniform()) * w;
    }
    return x;
  }

  /// Visits every non-empty bin as f(index, weight).
  template <typename F>
  void forEachBin(F&& f) const {
    for (std::size_t i = 0; i < bins_.size(); ++i) {
      if (bins_[i].n > 0) f(unlinear(i), weightOf(bins_[i]));
    }
  }

  /// Removes every detection (the clock is kept).
  void clear() noexcept {
    std::fill(bins_.begin(), bins_.end(), Bin{});
    total_ = Bin{};
    heap_.clear();
    count_ = 0;
  }

  /// Writes the histogram (parameters, clock, bins and live detections) as text.
  void save(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw std::runtime_error("DecayingHistogram::save: cannot open " + path);
    out.precision(17);
    out << "domo-decaying-histogram 1 " << N << "\n";
    for (const Axis& a : p_.axes) out << a.min << ' ' << a.max << ' ' << a.bins << "\n";
    out << p_.decay_per_second << ' ' << p_.min_weight << ' ' << p_.capacity << ' ' << now_ << "\n";
    if (decaying()) {
      out << heap_.size() << "\n";
      for (const Live& l : heap_) out << l.bin << ' ' << l.w0 << ' ' << l.t << "\n";
    } else {
      std::size_t nonempty = 0;
      for (const Bin& b : bins_) nonempty += b.n > 0;
      out << nonempty << "\n";
      for (std::size_t i = 0; i < bins_.size(); ++i) {
        if (bins_[i].n > 0) out << i << ' ' << bins_[i].n << ' ' << bins_[i].w0 << "\n";
      }
    }
    if (!out) throw std::runtime_error("DecayingHistogram::save: write failed for " + path);
  }

  /// Reads a histogram written by save(). Throws std::runtime_error naming the file and the
  /// problem (wrong header, dimension, malformed numbers, a bin out of range, more bins or
  /// capacity than kMaxBins / kMaxCapacity, more rows than bins or capacity, a repeated bin, a
  /// weight that is not in (0, kMaxWeight], a detection later than the file's clock or already
  /// expired at it, a total weight that disagrees with the bins).
  static DecayingHistogram load(const std::string& path) {
    std::ifstream in(path);
    auto fail = [&](const std::string& what) -> void {
      throw std::runtime_error("DecayingHistogram::load(" + path + "): " + what);
    };
    if (!in) fail("cannot open file");
    std::string magic;
    int version = 0, dims = 0;
    if (!(in >> magic >> version >> dims) || magic != "domo-decaying-histogram" || version != 1) {
      fail("not a domo-decaying-histogram version 1 file");
    }
    if (dims != N) fail("has " + std::to_string(dims) + " dimensions, expected " + std::to_string(N));
    Params p;
    for (Axis& a : p.axes) {
      if (!(in >> a.min >> a.max >> a.bins)) fail("malformed axis line");
    }
    double now = 0.0;
    if (!(in >> p.decay_per_second >> p.min_weight >> p.capacity >> now)) fail("malformed parameter line");
    if (!std::isfinite(now)) fail("the clock is not finite");
    DecayingHistogram h = [&] {
      try {
        return DecayingHistogram(p);
      } catch (const std::invalid_argument& e) {
        fail(e.what());
      }
      return DecayingHistogram(Params{});
    }();
    h.now_ = now;
    std::size_t rows = 0;
    if (!(in >> rows)) fail("missing row count");
    if (h.decaying() && rows > p.capacity) {
      fail(std::to_string(rows) + " detections is more than the capacity " + std::to_string(p.capacity));
    }
    if (!h.decaying() && rows > h.bins_.size()) {
      fail(std::to_string(rows) + " bin rows is more than the " + std::to_string(h.bins_.size()) + " bins");
    }
    for (std::size_t r = 0; r < rows; ++r) {
      std::size_t bin = 0;
      const std::string row = std::to_string(r);
      if (h.decaying()) {
        double w0 = 0, t = 0;
        if (!(in >> bin >> w0 >> t)) fail("malformed detection row " + row);
        if (bin >= h.bins_.size() || !(w0 > 0) || !std::isfinite(t)) fail("bad detection row " + row);
        if (!(w0 >= p.min_weight && w0 <= kMaxWeight)) {
          fail("detection row " + row + ": weight must be in [min_weight, " + std::to_string(kMaxWeight) + "]");
        }
        if (t > now) fail("detection row " + row + " is later than the file's clock");
        const double expiry = t + (w0 - p.min_weight) / p.decay_per_second;
        if (expiry < now) fail("detection row " + row + " had expired before the file's clock");
        h.heap_.push_back(Live{expiry, bin, w0, t});
        std::push_heap(h.heap_.begin(), h.heap_.end(), Later{});
        h.insert(bin, w0, t);
      } else {
        long n = 0;
        double w0 = 0;
        if (!(in >> bin >> n >> w0)) fail("malformed bin row " + row);
        if (bin >= h.bins_.size() || n <= 0 || !(w0 > 0)) fail("bad bin row " + row);
        if (n > (1L << 40) || !(w0 <= static_cast<double>(n) * kMaxWeight)) {
          fail("bin row " + row + ": more than 2^40 detections or more than " + std::to_string(kMaxWeight) +
               " per detection");
        }
        if (h.bins_[bin].n != 0) fail("bin row " + row + " repeats bin " + std::to_string(bin));
        h.bins_[bin].n = n;
        h.bins_[bin].w0 = w0;
        h.total_.n += n;
        h.total_.w0 += w0;
        h.count_ += static_cast<std::size_t>(n);
      }
    }
    // Every row went into its bin and into the total; their sums must agree.
    double sum = 0.0, scale = 0.0;
    for (const Bin& b : h.bins_) {
      sum += h.weightOf(b);
      scale += b.w0;
    }
    if (!std::isfinite(sum) || std::abs(sum - h.totalWeight()) > 1e-9 * scale + 1e-12) {
      fail("the total weight disagrees with the bins");
    }
    return h;
  }

 private:
  struct Bin {
    long n = 0;       // live detections in the bin
    double w0 = 0.0;  // Σ initial weights
    double t = 0.0;   // Σ detection times
  };
  struct Live {
    double expiry;  // time at which the weight reaches min_weight
    std::size_t bin;
    double w0;
    double t;
  };
  struct Later {
    bool operator()(const Live& a, const Live& b) const noexcept { return a.expiry > b.expiry; }
  };

  double weightOf(const Bin& b) const noexcept {
    if (b.n == 0) return 0.0;
    const double w = b.w0 - p_.decay_per_second * (static_cast<double>(b.n) * now_ - b.t);
    return std::max(0.0, w);
  }
  void insert(std::size_t b, double w0, double t) noexcept {
    bins_[b].n += 1;
    bins_[b].w0 += w0;
    bins_[b].t += t;
    total_.n += 1;
    total_.w0 += w0;
    total_.t += t;
    ++count_;
  }
  void popExpiring() noexcept {
    std::pop_heap(heap_.begin(), heap_.end(), Later{});
    const Live l = heap_.back();
    heap_.pop_back();
    Bin& b = bins_[l.bin];
    b.n -= 1;
    b.w0 -= l.w0;
    b.t -= l.t;
    total_.n -= 1;
    total_.w0 -= l.w0;
    total_.t -= l.t;
    if (b.n == 0) b = Bin{};
    if (total_.n == 0) total_ = Bin{};
    --count_;
  }
  std::size_t linear(const Index& idx) const noexcept {
    std::size_t i = 0;
    for (int d = 0; d < N; ++d) i += stride_[d] * static_cast<std::size_t>(idx[d]);
    return i;
  }
  Index unlinear(std::size_t i) const noexcept {
    Index idx{};
    for (int d = N - 1; d >= 0; --d) {
      idx[d] = static_cast<int>(i / stride_[d]);
      i -= static_cast<std::size_t>(idx[d]) * stride_[d];
    }
    return idx;
  }

  Params p_;
  std::array<std::size_t, N> stride_{};
  std::vector<Bin> bins_;
  Bin total_{};
  std::vector<Live> heap_;
  std::size_t count_ = 0;
  double now_ = 0.0;
};

}  // namespace domo
