// TipPriors: the task prior's x_q on a wire (tip_priors.hpp).
#include "domo/skills/tip_priors.hpp"

#include <stdexcept>

#include "domo/core/data_path.hpp"

namespace domo::skills {

void TipPriorsParams::validate() const {
  if (period_ms <= 0) throw std::invalid_argument("TipPriorsParams.period_ms: must be > 0");
}

TipPriors::TipPriors(slate::Process& p, body::Side side, const tip::TaskPriorLibrary& library,
                     const TipPriorsParams& params)
    : Module(p, "TipPriors." + std::string(body::sideName(side))), library_(library), params_(params) {
  params_.validate();
  output_wire_ = &p.wire<ObjectTip>(name() + ".Prior");
  output_ = writes(*output_wire_);
  prediction_.tip_H = Stamped<Vec3>{0.0, Status::no_estimate, Vec3::Zero()};
  if (!params_.category.empty()) setCategory(params_.category);
  addThread("predict", params_.period_ms, [this] {
    prediction_.tip_H.stamp = now();
    output_.write(prediction_);
  });
}

bool TipPriors::setCategory(const std::string& category) {
  category_ = category;
  const tip::TaskPrior* prior = library_.find(category);
  const bool known = prior && prior->expectedTip().has_value();
  // x_q = argmax p(x_t | q) (Eq. 9.12, §9.5.2)
  prediction_.tip_H =
      Stamped<Vec3>{now(), known ? Status::ok : Status::no_estimate, known ? *prior->expectedTip() : Vec3::Zero()};
  ++prediction_.sequence;
  return known;
}

tip::TaskPriorLibrary shippedTipPriors() { return tip::TaskPriorLibrary::load(dataPath("tip_priors")); }

}  // namespace domo::skills
