#pragma once
// TipPriors (thesis §9.4, §9.5.2; Appendix A: "Predicts the tip location of a grasped object from the
// task's prior"): the task prior p(x_t | q) learned per task category (tip::TaskPrior, Eq. 9.11,
// Eq. 9.12; shipped in data/tip_priors/, learned by domo_learn_tip_priors from wiggles of the
// simulated Domo) turned into the prediction x_q = argmax p(x_t | q) on "TipPriors.<side>.Prior",
// the start point of TipEstimate (§9.5.2) and the prediction WristWiggle limits the tip speed with
// (§9.5.3). The category is chosen between cycles (the task that uses the tool knows it); an unknown
// category publishes no prediction. The tick never allocates.
#include <string>

#include "domo/body/joints.hpp"
#include "domo/skills/tip_percepts.hpp"
#include "domo/slate/module.hpp"
#include "domo/tip/task_prior.hpp"

namespace domo::skills {

struct TipPriorsParams {
  std::string category;  // the task category to predict for ("" : none yet)
  int period_ms = 10;
  void validate() const;
};

class TipPriors final : public slate::Module {
 public:
  /// `library` must outlive the module.
  TipPriors(slate::Process& p, body::Side side, const tip::TaskPriorLibrary& library,
            const TipPriorsParams& params = {});
  TipPriors(slate::Process&, body::Side, const tip::TaskPriorLibrary&&, const TipPriorsParams& = {}) = delete;

  /// x_q ("TipPriors.<side>.Prior"): ok while the category has a prior.
  slate::Wire<ObjectTip>& output() noexcept { return *output_wire_; }
  /// Between cycles: the task category. False (and no prediction) if the library has no such prior.
  bool setCategory(const std::string& category);
  const std::string& category() const noexcept { return category_; }

 private:
  const tip::TaskPriorLibrary& library_;
  TipPriorsParams params_;
  std::string category_;
  ObjectTip prediction_;
  slate::Wire<ObjectTip>* output_wire_ = nullptr;
  slate::Writer<ObjectTip> output_;
};

/// The shipped priors (data/tip_priors/ in the source or installed data directory).
tip::TaskPriorLibrary shippedTipPriors();

}  // namespace domo::skills
