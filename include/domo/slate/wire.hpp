#pragma once
// Wire: typed communication between threads and FSAs, declared in the process's global namespace
// (thesis §5.2.1). "Data written to a wire is not available for read until the next scheduler
// cycle, ensuring that two threads do not have inconsistent views of the same data": a value
// written in cycle k is what readers see from cycle k+1 on (double buffered; the cycle-end commit
// publishes it). A wire has one writer module, or an Arbitrator that decides, at the end of every
// cycle, whose value is published. Modules reach wires through Reader/Writer handles obtained by
// declaring them (Module::reads/writes), so the wiring can be printed and checked.
//
// The value type must be a fixed-size, copyable type (numbers, std::array, Eigen fixed-size
// matrices, plain structs): copies happen in the tick and must not allocate.
#include <array>
#include <cstdint>
#include <ostream>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include "domo/slate/arbitrator.hpp"
#include "domo/slate/common.hpp"

namespace domo::slate {

namespace detail {
template <typename T, typename = void>
struct IsStreamable : std::false_type {};
template <typename T>
struct IsStreamable<T, std::void_t<decltype(std::declval<std::ostream&>() << std::declval<const T&>())>>
    : std::true_type {};
std::string demangle(const char* mangled);
}  // namespace detail

/// How the inspection dump prints a wire value. Streamable types use operator<<, std::array of
/// streamable elements prints as [a, b, ...], anything else prints its size. Specialise for your
/// own types.
template <typename T>
struct WireFormat {
  static void print(std::ostream& os, const T& v) {
    if constexpr (IsStreamableOrArray<T>::value) {
      printImpl(os, v);
    } else {
      os << "<" << sizeof(T) << " bytes>";
    }
  }

 private:
  template <typename U>
  struct IsStreamableOrArray : detail::IsStreamable<U> {};
  template <typename E, std::size_t N>
  struct IsStreamableOrArray<std::array<E, N>> : detail::IsStreamable<E> {};
  template <typename U>
  static void printImpl(std::ostream& os, const U& v) {
    os << v;
  }
  template <typename E, std::size_t N>
  static void printImpl(std::ostream& os, const std::array<E, N>& v) {
    os << "[";
    for (std::size_t i = 0; i < N; ++i) os << (i ? ", " : "") << v[i];
    os << "]";
  }
};

/// The type-independent part of a wire (what the process and inspection see).
class WireBase {
 public:
  virtual ~WireBase() = default;
  WireBase(const WireBase&) = delete;
  WireBase& operator=(const WireBase&) = delete;

  const std::string& name() const noexcept { return name_; }
  std::uint16_t index() const noexcept { return index_; }
  const std::string& typeName() const noexcept { return type_name_; }
  /// The arbitrator governing the wire, or nullptr for a single-writer wire.
  Arbitrator* arbitrator() const noexcept { return arbitrator_; }
  const std::vector<ModuleId>& writers() const noexcept { return writers_; }
  const std::vector<ModuleId>& readers() const noexcept { return readers_; }
  /// Module whose value is published (kNoModule before the first publication).
  ModuleId publishedWriter() const noexcept { return published_writer_; }
  /// Cycle in which the published value was written (-1: the initial value).
  std::int64_t writtenCycle() const noexcept { return published_cycle_; }
  /// Inspection: print the published value.
  virtual void printValue(std::ostream& os) const = 0;

 protected:
  friend class Process;
  friend class Module;
  WireBase(std::string name, std::uint16_t index, std::string type_name, Arbitrator* arbitrator)
      : name_(std::move(name)), index_(index), type_name_(std::move(type_name)), arbitrator_(arbitrator) {}

  /// Declaration of a writer; returns its slot.
  std::size_t addWriter(ModuleId m);
  void addReader(ModuleId m);
  void finalize(std::size_t module_count);
  /// End of cycle (after arbitration): publish this cycle's value.
  virtual void commit(const CycleInfo& cycle) noexcept = 0;
  virtual void allocateSlots(std::size_t n) = 0;

  int slotOf(ModuleId m) const noexcept { return m < slot_of_module_.size() ? slot_of_module_[m] : -1; }

  std::string name_;
  std::uint16_t index_;
  std::string type_name_;
  Arbitrator* arbitrator_;
  std::vector<ModuleId> writers_;
  std::vector<ModuleId> readers_;
  std::vector<std::int16_t> slot_of_module_;
  ModuleId published_writer_ = kNoModule;
  std::int64_t published_cycle_ = -1;
  const CycleInfo* cycle_ = nullptr;  // the process's current cycle (stamps writes)
};

template <typename T>
class Wire final : public WireBase {
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>,
                "slate::Wire<T>: T must be default-constructible and copy-assignable (and fixed-size)");

 public:
  /// The published value: what was written by the (owning) writer in an earlier cycle.
  const T& value() const noexcept { return value_; }
  void printValue(std::ostream& os) const override { WireFormat<T>::print(os, value_); }

 private:
  friend class Process;
  template <typename U>
  friend class Writer;

  struct Slot {
    T value{};
    std::int64_t written_cycle = -1;
  };

  Wire(std::string name, std::uint16_t index, Arbitrator* arbitrator, T initial)
      : WireBase(std::move(name), index, detail::demangle(typeid(T).name()), arbitrator), value_(std::move(initial)) {}

  void allocateSlots(std::size_t n) override { slots_.resize(n); }

  void write(std::size_t slot, ModuleId m, const T& v) noexcept {
    Slot& s = slots_[slot];
    s.value = v;
    s.written_cycle = cycle_ ? cycle_->index : -1;
    if (arbitrator_) arbitrator_->request(m);
  }

  void commit(const CycleInfo& cycle) noexcept override {
    if (!arbitrator_) {
      if (slots_.empty()) return;
      const Slot& s = slots_[0];
      if (s.written_cycle == cycle.index) {
        value_ = s.value;
        published_cycle_ = s.written_cycle;
        published_writer_ = writers_[0];
      }
      return;
    }
    // §5.2.1: "All data written to a wire by its controlling module will be available to a
    // reading thread during the next scheduler cycle": the value the owner (as decided at the end of
    // this cycle) wrote in this cycle is published. Values a module wrote while it was not in
    // control are never published later (a newly granted arm must not receive a stale command);
    // until the owner writes, the wire keeps its last value.
    const ModuleId owner = arbitrator_->owner();
    if (owner == kNoModule) return;
    const int slot = slotOf(owner);
    if (slot < 0) return;
    const Slot& s = slots_[static_cast<std::size_t>(slot)];
    if (s.written_cycle != cycle.index) return;
    value_ = s.value;
    published_cycle_ = s.written_cycle;
    published_writer_ = owner;
  }

  T value_;
  std::vector<Slot> slots_;
};

/// A module's read access to a wire (Module::reads).
template <typename T>
class Reader {
 public:
  Reader() = default;
  const T& get() const noexcept { return wire_->value(); }
  const T& operator*() const noexcept { return wire_->value(); }
  const T* operator->() const noexcept { return &wire_->value(); }
  /// Cycle in which the published value was written (-1: still the initial value).
  std::int64_t writtenCycle() const noexcept { return wire_->writtenCycle(); }
  /// Module that wrote the published value.
  ModuleId writer() const noexcept { return wire_->publishedWriter(); }
  bool bound() const noexcept { return wire_ != nullptr; }
  const Wire<T>& wire() const noexcept { return *wire_; }

 private:
  friend class Module;
  explicit Reader(const Wire<T>* w) : wire_(w) {}
  const Wire<T>* wire_ = nullptr;
};

/// A module's write access to a wire (Module::writes). On an arbitrated wire the value goes into
/// the module's own slot and is published only if the module owns the wire at the end of the cycle.
template <typename T>
class Writer {
 public:
  Writer() = default;
  /// Write v; readers see it from the next cycle (if this module owns the wire then).
  void write(const T& v) noexcept {
    if (wire_) wire_->write(slot_, module_, v);
  }
  /// True if this module owns the wire this cycle (always true for a single-writer wire).
  bool owns() const noexcept { return wire_ && (!wire_->arbitrator() || wire_->arbitrator()->owns(module_)); }
  bool bound() const noexcept { return wire_ != nullptr; }
  Wire<T>& wire() const noexcept { return *wire_; }
  ModuleId module() const noexcept { return module_; }

 private:
  friend class Module;
  Writer(Wire<T>* w, ModuleId m, std::size_t slot) : wire_(w), module_(m), slot_(slot) {}
  Wire<T>* wire_ = nullptr;
  ModuleId module_ = kNoModule;
  std::size_t slot_ = 0;
};

}  // namespace domo::slate
