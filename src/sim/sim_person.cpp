// SimPerson: the public facade of the scripted person (person_model.hpp).
#include "domo/sim/sim_person.hpp"

#include "person_model.hpp"

namespace domo::sim {

void SimPerson::enqueue(const PersonAction& a) { impl_->enqueue(a); }
void SimPerson::clear() { impl_->clear(); }
bool SimPerson::idle() const noexcept { return impl_->idle(); }
std::string SimPerson::currentAction() const { return impl_->currentName(); }
int SimPerson::currentIndex() const noexcept { return impl_->currentIndex(); }
int SimPerson::finishedCount() const noexcept { return impl_->finished(); }
int SimPerson::failedCount() const noexcept { return impl_->failed(); }
Vec3 SimPerson::headPosition() const noexcept { return impl_->headPosition(); }
Vec3 SimPerson::faceNormal() const noexcept { return impl_->faceNormal(); }
double SimPerson::headWidth() const noexcept { return impl_->headWidth(); }
Vec3 SimPerson::handPosition(int hand) const noexcept { return impl_->handPosition(hand); }
Vec3 SimPerson::feetPosition() const noexcept { return impl_->feet(); }
std::string SimPerson::holding(int hand) const {
  const int o = impl_->holdingObject(hand);
  return o >= 0 ? impl_->objectName(o) : std::string();
}
double SimPerson::lastHandOverError() const noexcept { return impl_->lastHandOverError(); }
double SimPerson::lastPressPeak() const noexcept { return impl_->lastPressPeak(); }
double SimPerson::lastPressApplied() const noexcept { return impl_->lastPressMeasured(); }

}  // namespace domo::sim
