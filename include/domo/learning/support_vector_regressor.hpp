#pragma once
// SupportVectorRegressor: ε-insensitive support vector regression with a Gaussian RBF kernel, the
// learner the thesis uses for g_v(Kps) (§7.2.1) and g_a(Θ) (§7.3) ("We used the LIBSVM package ...
// for support vector regression (SVR) ... using a Gaussian RBF kernel"). Training is done by
// OpenCV's cv::ml::SVM (EPS_SVR, RBF), which is LIBSVM's solver; the trained machine is then kept
// as its own support vectors, coefficients and offset, so that
//
//     f(x) = Σ_i α_i exp(−γ ‖s(x) − s_i‖²) − ρ,      s(x) = (x − mean) / scale  (per input)
//
// is evaluated here without OpenCV: predict() is noexcept and allocation-free, usable in a 100 Hz
// Slate tick. Models are saved to and loaded from a JSON file (format "domo-svr", version 1) with
// their provenance; loading validates every field and throws ModelError naming the file, the key
// and the problem.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "domo/core/random.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"

namespace domo::learning {

/// A bad model file or model data: what() is "<file>: <key>: <problem>".
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string file, std::string key, std::string problem);
  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_, key_, problem_;
};

struct SvrParams {
  double C = 10.0;              // penalty on errors outside the ε tube (LIBSVM's C), [-]
  double epsilon = 0.01;        // half-width of the insensitive tube (LIBSVM's p), in output units
  double gamma = 1.0;           // RBF kernel exp(−γ‖s − s'‖²) on standardised inputs, [-]
  bool standardize = true;      // scale every input to zero mean and unit deviation before the kernel
  int max_iterations = 200000;  // solver iteration limit
  double tolerance = 1e-5;      // solver stopping tolerance

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// What a model file records about how it was made (free text and numbers, kept verbatim).
struct ModelProvenance {
  std::string program;      // the program that trained it, e.g. "domo_train_contact"
  std::uint64_t seed = 0;   // its seed
  std::string description;  // what the data were
  double train_rmse = 0.0;  // root mean square training error, output units
  std::size_t samples = 0;  // training samples
};

class SupportVectorRegressor {
 public:
  /// An untrained regressor: predict() returns Status::no_estimate.
  SupportVectorRegressor() = default;

  /// Trains on rows of X (samples × inputs) with targets y. Throws std::invalid_argument for empty,
  /// mismatched or non-finite data and bad params, std::runtime_error if the solver fails.
  static SupportVectorRegressor train(const MatX& X, const VecX& y, const SvrParams& params = {});

  /// Builds a regressor from its parts (e.g. read from a file); validates them and throws
  /// ModelError(source, key, problem).
  static SupportVectorRegressor fromParts(MatX support_vectors, VecX coefficients, double rho, double gamma,
                                          VecX input_mean, VecX input_scale, const std::string& source = "<parts>");

  /// f(x). Status::ok; no_estimate if untrained; invalid_input (y unchanged) for a wrong input
  /// size or a non-finite input. Never allocates or throws.
  Status predict(const Eigen::Ref<const VecX>& x, double& y) const noexcept;
  /// f(x) for trained models and valid inputs; throws std::invalid_argument otherwise (set-up code).
  double operator()(const Eigen::Ref<const VecX>& x) const;

  bool trained() const noexcept { return support_vectors_.rows() > 0; }
  int inputDimension() const noexcept { return static_cast<int>(input_mean_.size()); }
  int supportVectorCount() const noexcept { return static_cast<int>(support_vectors_.rows()); }
  const MatX& supportVectors() const noexcept { return support_vectors_; }  ///< standardised, one per row
  const VecX& coefficients() const noexcept { return coefficients_; }       ///< α_i
  double rho() const noexcept { return rho_; }
  double gamma() const noexcept { return gamma_; }
  const VecX& inputMean() const noexcept { return input_mean_; }
  const VecX& inputScale() const noexcept { return input_scale_; }

  /// Root mean square error on (X, y); throws std::invalid_argument for mismatched sizes.
  double rmse(const MatX& X, const VecX& y) const;

  // --- files -------------------------------------------------------------------------------
  /// Names recorded in the file (documentation of the inputs and the output).
  std::vector<std::string> input_names;
  std::string output_name;
  ModelProvenance provenance;

  /// Writes the model as JSON (format "domo-svr" version 1); throws std::runtime_error on I/O failure.
  void save(const std::string& path) const;
  /// Reads a model written by save(). Throws ModelError("<path>", key, problem) for a missing or
  /// unreadable file, malformed JSON, a wrong format or version, missing keys, wrong types,
  /// inconsistent sizes, non-finite numbers, a non-positive γ or scale, or an input count other
  /// than expected_inputs (when > 0).
  static SupportVectorRegressor load(const std::string& path, int expected_inputs = 0);

 private:
  MatX support_vectors_;  // standardised support vectors s_i (rows)
  VecX coefficients_;     // α_i
  double rho_ = 0.0;
  double gamma_ = 1.0;
  VecX input_mean_;
  VecX input_scale_;
};

/// k-fold cross-validated choice of C and γ over a grid (the rest of `base` kept). The folds are a
/// seeded shuffle of the samples. Returns the params with the smallest mean validation RMSE.
struct SvrSelection {
  SvrParams params;
  double validation_rmse = 0.0;  // mean RMSE over the folds at the chosen params
};
SvrSelection selectSvrParams(const MatX& X, const VecX& y, const SvrParams& base, const std::vector<double>& C_grid,
                             const std::vector<double>& gamma_grid, int folds, Rng& rng);

}  // namespace domo::learning
