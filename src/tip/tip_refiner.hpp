#pragma once
// The local refinement of TipEstimator's protocol (step 3, docs/tip.md): one interface, one
// implementation per TipRefiner. Private to src/tip/: the implementations hold Ceres and NLopt state.
#include <memory>

#include "domo/core/types.hpp"
#include "domo/tip/tip_estimator.hpp"
#include "domo/tip/tip_objective.hpp"

namespace domo::tip {

class LocalRefiner {
 public:
  struct Result {
    int evaluations = 0;           // Eq. 9.5 evaluations over all detections
    int iterations = 0;            // optimiser iterations
    bool has_derivatives = false;  // `at_x` holds the derivatives at the refined x
  };

  virtual ~LocalRefiner() = default;
  /// Maximises Eq. 9.5 (minimises objective.cost) from x, in place.
  virtual Result refine(const TipObjective& objective, Vec3& x, TipObjective::Derivatives& at_x) = 0;
};

/// The refiner p.refiner names, configured from p. Throws std::runtime_error if NLopt cannot create
/// its optimiser.
std::unique_ptr<LocalRefiner> makeLocalRefiner(const TipEstimatorParams& p);

}  // namespace domo::tip
