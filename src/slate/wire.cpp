#include "domo/slate/wire.hpp"

#include <cstdlib>
#include <limits>
#include <memory>

#if defined(__GNUG__)
#include <cxxabi.h>
#endif

namespace domo::slate {

namespace detail {
std::string demangle(const char* mangled) {
#if defined(__GNUG__)
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> s(abi::__cxa_demangle(mangled, nullptr, nullptr, &status), std::free);
  if (status == 0 && s) return s.get();
#endif
  return mangled;
}
}  // namespace detail

std::size_t WireBase::addWriter(ModuleId m) {
  if (writers_.size() >= static_cast<std::size_t>(std::numeric_limits<std::int16_t>::max())) {
    throw DeclarationError("wire '" + name_ + "': too many writers");
  }
  if (slot_of_module_.size() <= m) slot_of_module_.resize(static_cast<std::size_t>(m) + 1, -1);
  slot_of_module_[m] = static_cast<std::int16_t>(writers_.size());
  writers_.push_back(m);
  allocateSlots(writers_.size());
  return writers_.size() - 1;
}

void WireBase::addReader(ModuleId m) { readers_.push_back(m); }

void WireBase::finalize(std::size_t module_count) {
  if (slot_of_module_.size() < module_count) slot_of_module_.resize(module_count, -1);
}

}  // namespace domo::slate
