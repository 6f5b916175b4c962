// SupportVectorRegressor: training through OpenCV's cv::ml::SVM (EPS_SVR, RBF; LIBSVM's solver),
// evaluation of the kept support vectors in Eigen, JSON model files (thesis §7.2.1, §7.3).
#include "domo/learning/support_vector_regressor.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "model_file.hpp"

namespace domo::learning {

namespace {

using json = nlohmann::json;

std::string joinMessage(const std::string& file, const std::string& key, const std::string& problem) {
  return file + ": " + key + ": " + problem;
}

bool allFinite(const MatX& m) { return m.size() == 0 || m.allFinite(); }

}  // namespace

ModelError::ModelError(std::string file, std::string key, std::string problem)
    : std::runtime_error(joinMessage(file, key, problem)),
      file_(std::move(file)),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

void SvrParams::validate() const {
  auto bad = [](const char* field, const std::string& why) {
    throw std::invalid_argument(std::string("SvrParams.") + field + ": " + why);
  };
  if (!(C > 0.0) || !std::isfinite(C)) bad("C", "must be finite and > 0");
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon)) bad("epsilon", "must be finite and >= 0");
  if (!(gamma > 0.0) || !std::isfinite(gamma)) bad("gamma", "must be finite and > 0");
  if (max_iterations <= 0) bad("max_iterations", "must be > 0");
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) bad("tolerance", "must be finite and > 0");
}

SupportVectorRegressor SupportVectorRegressor::train(const MatX& X, const VecX& y, const SvrParams& params) {
  params.validate();
  if (X.rows() == 0 || X.cols() == 0) throw std::invalid_argument("SupportVectorRegressor::train: no samples");
  if (X.rows() != y.size()) {
    throw std::invalid_argument("SupportVectorRegressor::train: " + std::to_string(X.rows()) + " samples but " +
                                std::to_string(y.size()) + " targets");
  }
  if (!allFinite(X) || !y.allFinite()) throw std::invalid_argument("SupportVectorRegressor::train: non-finite data");

  const Eigen::Index n = X.rows(), d = X.cols();
  VecX mean = VecX::Zero(d), scale = VecX::Ones(d);
  if (params.standardize) {
    mean = X.colwise().mean().transpose();
    for (Eigen::Index j = 0; j < d; ++j) {
      const double var = (X.col(j).array() - mean[j]).square().mean();
      scale[j] = var > 1e-24 ? std::sqrt(var) : 1.0;  // a constant input keeps unit scale
    }
  }
  cv::Mat samples(static_cast<int>(n), static_cast<int>(d), CV_32F);
  cv::Mat responses(static_cast<int>(n), 1, CV_32F);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) {
      samples.at<float>(static_cast<int>(i), static_cast<int>(j)) = static_cast<float>((X(i, j) - mean[j]) / scale[j]);
    }
    responses.at<float>(static_cast<int>(i), 0) = static_cast<float>(y[i]);
  }

  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::EPS_SVR);
  svm->setKernel(cv::ml::SVM::RBF);
  svm->setC(params.C);
  svm->setP(params.epsilon);
  svm->setGamma(params.gamma);
  svm->setTermCriteria(
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, params.max_iterations, params.tolerance));
  if (!svm->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses))) {
    throw std::runtime_error("SupportVectorRegressor::train: cv::ml::SVM::train failed");
  }
  const cv::Mat sv = svm->getSupportVectors();
  cv::Mat alpha, svidx;
  const double rho = svm->getDecisionFunction(0, alpha, svidx);
  if (sv.empty() || alpha.empty())
    throw std::runtime_error("SupportVectorRegressor::train: the machine has no support vectors");

  // The decision function's support vectors are sv.row(svidx[k]) with coefficient alpha[k].
  const int m = static_cast<int>(alpha.total());
  cv::Mat alpha64;
  alpha.convertTo(alpha64, CV_64F);
  MatX S(m, d);
  VecX a(m);
  for (int k = 0; k < m; ++k) {
    const int row = svidx.empty() ? k : svidx.at<int>(k);
    for (Eigen::Index j = 0; j < d; ++j) S(k, j) = sv.at<float>(row, static_cast<int>(j));
    a[k] = alpha64.at<double>(k);
  }
  SupportVectorRegressor r = fromParts(std::move(S), std::move(a), rho, params.gamma, mean, scale, "<trained>");
  r.provenance.samples = static_cast<std::size_t>(n);
  r.provenance.train_rmse = r.rmse(X, y);
  return r;
}

SupportVectorRegressor SupportVectorRegressor::fromParts(MatX support_vectors, VecX coefficients, double rho,
                                                         double gamma, VecX input_mean, VecX input_scale,
                                                         const std::string& source) {
  const Eigen::Index d = input_mean.size();
  if (d == 0) throw ModelError(source, "input_mean", "must have at least one input");
  if (input_scale.size() != d)
    throw ModelError(source, "input_scale",
                     "has " + std::to_string(input_scale.size()) + " entries, expected " + std::to_string(d));
  if (support_vectors.rows() == 0) throw ModelError(source, "support_vectors", "is empty");
  if (support_vectors.cols() != d)
    throw ModelError(source, "support_vectors",
                     "rows have " + std::to_string(support_vectors.cols()) + " entries, expected " + std::to_string(d));
  if (coefficients.size() != support_vectors.rows())
    throw ModelError(source, "coefficients",
                     "has " + std::to_string(coefficients.size()) + " entries for " +
                         std::to_string(support_vectors.rows()) + " support vectors");
  if (!allFinite(support_vectors)) throw ModelError(source, "support_vectors", "contains a non-finite number");
  if (!coefficients.allFinite()) throw ModelError(source, "coefficients", "contains a non-finite number");
  if (!input_mean.allFinite()) throw ModelError(source, "input_mean", "contains a non-finite number");
  if (!input_scale.allFinite() || !(input_scale.minCoeff() > 0.0))
    throw ModelError(source, "input_scale", "must be finite and > 0");
  if (!std::isfinite(rho)) throw ModelError(source, "rho", "must be finite");
  if (!(gamma > 0.0) || !std::isfinite(gamma)) throw ModelError(source, "gamma", "must be finite and > 0");
  SupportVectorRegressor r;
  r.support_vectors_ = std::move(support_vectors);
  r.coefficients_ = std::move(coefficients);
  r.rho_ = rho;
  r.gamma_ = gamma;
  r.input_mean_ = std::move(input_mean);
  r.input_scale_ = std::move(input_scale);
  return r;
}

Status SupportVectorRegressor::predict(const Eigen::Ref<const VecX>& x, double& y) const noexcept {
  if (!trained()) return Status::no_estimate;
  const Eigen::Index d = input_mean_.size();
  if (x.size() != d || !x.allFinite()) return Status::invalid_input;
  constexpr Eigen::Index kStack = 16;  // standardised input on the stack for the usual small models
  double s_stack[kStack];
  const bool on_stack = d <= kStack;
  double sum = 0.0;
  if (on_stack) {
    for (Eigen::Index j = 0; j < d; ++j) s_stack[j] = (x[j] - input_mean_[j]) / input_scale_[j];
  }
  for (Eigen::Index i = 0; i < support_vectors_.rows(); ++i) {
    double dist2 = 0.0;
    for (Eigen::Index j = 0; j < d; ++j) {
      const double sj = on_stack ? s_stack[j] : (x[j] - input_mean_[j]) / input_scale_[j];
      const double e = sj - support_vectors_(i, j);
      dist2 += e * e;
    }
    sum += coefficients_[i] * std::exp(-gamma_ * dist2);
  }
  y = sum - rho_;  // f(x) = Σ α_i K(s_i, s(x)) − ρ (LIBSVM's decision function)
  return Status::ok;
}

double SupportVectorRegressor::operator()(const Eigen::Ref<const VecX>& x) const {
  double y = 0.0;
  const Status s = predict(x, y);
  if (s != Status::ok) {
    throw std::invalid_argument(std::string("SupportVectorRegressor: cannot predict (") + std::string(toString(s)) +
                                ")");
  }
  return y;
}

double SupportVectorRegressor::rmse(const MatX& X, const VecX& y) const {
  if (X.rows() != y.size() || X.rows() == 0) throw std::invalid_argument("SupportVectorRegressor::rmse: size mismatch");
  double s = 0.0;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const VecX xi = X.row(i).transpose();
    const double e = (*this)(xi)-y[i];
    s += e * e;
  }
  return std::sqrt(s / static_cast<double>(X.rows()));
}

void SupportVectorRegressor::save(const std::string& path) const {
  if (!trained()) throw std::runtime_error("SupportVectorRegressor::save(" + path + "): the model is not trained");
  json j;
  j["format"] = "domo-svr";
  j["version"] = 1;
  j["kernel"] = "rbf";
  j["gamma"] = gamma_;
  j["rho"] = rho_;
  j["input_names"] = input_names;
  j["output_name"] = output_name;
  j["input_mean"] = std::vector<double>(input_mean_.data(), input_mean_.data() + input_mean_.size());
  j["input_scale"] = std::vector<double>(input_scale_.data(), input_scale_.data() + input_scale_.size());
  json svs = json::array();
  for (Eigen::Index i = 0; i < support_vectors_.rows(); ++i) {
    std::vector<double> row(static_cast<std::size_t>(support_vectors_.cols()));
    for (Eigen::Index c = 0; c < support_vectors_.cols(); ++c)
      row[static_cast<std::size_t>(c)] = support_vectors_(i, c);
    svs.push_back(row);
  }
  j["support_vectors"] = svs;
  j["coefficients"] = std::vector<double>(coefficients_.data(), coefficients_.data() + coefficients_.size());
  j["provenance"] = {{"program", provenance.program},
                     {"seed", provenance.seed},
                     {"description", provenance.description},
                     {"train_rmse", provenance.train_rmse},
                     {"samples", provenance.samples}};
  std::ofstream out(path);
  if (!out) throw std::runtime_error("SupportVectorRegressor::save: cannot open " + path);
  out << j.dump(1) << "\n";
  if (!out) throw std::runtime_error("SupportVectorRegressor::save: write failed for " + path);
}

namespace {

const json& need(const json& j, const std::string& key, const std::string& file) {
  if (!j.contains(key)) throw ModelError(file, key, "is missing");
  return j.at(key);
}

double number(const json& j, const std::string& key, const std::string& file) {
  const json& v = need(j, key, file);
  if (!v.is_number()) throw ModelError(file, key, "must be a number");
  return v.get<double>();
}

VecX numberArray(const json& j, const std::string& key, const std::string& file) {
  const json& v = need(j, key, file);
  if (!v.is_array()) throw ModelError(file, key, "must be an array of numbers");
  VecX out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) throw ModelError(file, key + "[" + std::to_string(i) + "]", "must be a number");
    out[static_cast<Eigen::Index>(i)] = v[i].get<double>();
  }
  return out;
}

std::vector<std::string> stringArray(const json& j, const std::string& key, const std::string& file) {
  std::vector<std::string> out;
  if (!j.contains(key)) return out;
  const json& v = j.at(key);
  if (!v.is_array()) throw ModelError(file, key, "must be an array of strings");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) throw ModelError(file, key + "[" + std::to_string(i) + "]", "must be a string");
    out.push_back(v[i].get<std::string>());
  }
  return out;
}

}  // namespace

SupportVectorRegressor SupportVectorRegressor::load(const std::string& path, int expected_inputs) {
  return detail::guardJson(path, [&]() -> SupportVectorRegressor {
    const json j = detail::readModelFile(path, "domo-svr");
    const json& kernel = need(j, "kernel", path);
    if (!kernel.is_string() || kernel.get<std::string>() != "rbf") throw ModelError(path, "kernel", "must be \"rbf\"");
    const double gamma = number(j, "gamma", path);
    const double rho = number(j, "rho", path);
    VecX mean = numberArray(j, "input_mean", path);
    VecX scale = numberArray(j, "input_scale", path);
    VecX coef = numberArray(j, "coefficients", path);
    const json& svs = need(j, "support_vectors", path);
    if (!svs.is_array()) throw ModelError(path, "support_vectors", "must be an array of arrays");
    // Every row's size is checked before the matrix is allocated: its size is then bounded by the
    // numbers actually in the file (a short file cannot ask for rows × columns of memory).
    for (std::size_t i = 0; i < svs.size(); ++i) {
      const std::string key = "support_vectors[" + std::to_string(i) + "]";
      if (!svs[i].is_array()) throw ModelError(path, key, "must be an array of numbers");
      if (static_cast<Eigen::Index>(svs[i].size()) != mean.size()) {
        throw ModelError(path, key,
                         "has " + std::to_string(svs[i].size()) + " entries, expected " + std::to_string(mean.size()));
      }
    }
    MatX S(static_cast<Eigen::Index>(svs.size()), mean.size());
    for (std::size_t i = 0; i < svs.size(); ++i) {
      const std::string key = "support_vectors[" + std::to_string(i) + "]";
      for (std::size_t c = 0; c < svs[i].size(); ++c) {
        if (!svs[i][c].is_number()) throw ModelError(path, key + "[" + std::to_string(c) + "]", "must be a number");
        S(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = svs[i][c].get<double>();
      }
    }
    if (expected_inputs > 0 && mean.size() != expected_inputs) {
      throw ModelError(
          path, "input_mean",
          "the model has " + std::to_string(mean.size()) + " inputs, expected " + std::to_string(expected_inputs));
    }
    SupportVectorRegressor r =
        fromParts(std::move(S), std::move(coef), rho, gamma, std::move(mean), std::move(scale), path);
    r.input_names = stringArray(j, "input_names", path);
    if (!r.input_names.empty() && static_cast<int>(r.input_names.size()) != r.inputDimension()) {
      throw ModelError(path, "input_names",
                       "has " + std::to_string(r.input_names.size()) + " names for " +
                           std::to_string(r.inputDimension()) + " inputs");
    }
    if (j.contains("output_name")) {
      if (!j["output_name"].is_string()) throw ModelError(path, "output_name", "must be a string");
      r.output_name = j["output_name"].get<std::string>();
    }
    if (j.contains("provenance")) {
      const json& p = j["provenance"];
      if (!p.is_object()) throw ModelError(path, "provenance", "must be an object");
      if (p.contains("program") && p["program"].is_string()) r.provenance.program = p["program"].get<std::string>();
      if (p.contains("seed") && p["seed"].is_number_unsigned()) r.provenance.seed = p["seed"].get<std::uint64_t>();
      if (p.contains("description") && p["description"].is_string())
        r.provenance.description = p["description"].get<std::string>();
      if (p.contains("train_rmse") && p["train_rmse"].is_number())
        r.provenance.train_rmse = p["train_rmse"].get<double>();
      if (p.contains("samples") && p["samples"].is_number_unsigned())
        r.provenance.samples = p["samples"].get<std::size_t>();
    }
    return r;
  });
}

SvrSelection selectSvrParams(const MatX& X, const VecX& y, const SvrParams& base, const std::vector<double>& C_grid,
                             const std::vector<double>& gamma_grid, int folds, Rng& rng) {
  if (folds < 2) throw std::invalid_argument("selectSvrParams: folds must be >= 2");
  if (X.rows() < folds) throw std::invalid_argument("selectSvrParams: fewer samples than folds");
  if (C_grid.empty() || gamma_grid.empty()) throw std::invalid_argument("selectSvrParams: empty grid");
  std::vector<int> order(static_cast<std::size_t>(X.rows()));
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = order.size(); i > 1; --i) {  // Fisher-Yates with the seeded generator
    const int k = rng.uniformInt(0, static_cast<int>(i) - 1);
    std::swap(order[i - 1], order[static_cast<std::size_t>(k)]);
  }
  SvrSelection best;
  best.validation_rmse = INFINITY;
  for (double C : C_grid) {
    for (double g : gamma_grid) {
      SvrParams p = base;
      p.C = C;
      p.gamma = g;
      double total = 0.0;
      for (int f = 0; f < folds; ++f) {
        std::vector<int> tr, va;
        for (std::size_t i = 0; i < order.size(); ++i) (static_cast<int>(i) % folds == f ? va : tr).push_back(order[i]);
        MatX Xt(static_cast<Eigen::Index>(tr.size()), X.cols());
        VecX yt(static_cast<Eigen::Index>(tr.size()));
        for (std::size_t i = 0; i < tr.size(); ++i) {
          Xt.row(static_cast<Eigen::Index>(i)) = X.row(tr[i]);
          yt[static_cast<Eigen::Index>(i)] = y[tr[i]];
        }
        MatX Xv(static_cast<Eigen::Index>(va.size()), X.cols());
        VecX yv(static_cast<Eigen::Index>(va.size()));
        for (std::size_t i = 0; i < va.size(); ++i) {
          Xv.row(static_cast<Eigen::Index>(i)) = X.row(va[i]);
          yv[static_cast<Eigen::Index>(i)] = y[va[i]];
        }
        total += SupportVectorRegressor::train(Xt, yt, p).rmse(Xv, yv);
      }
      const double mean = total / folds;
      if (mean < best.validation_rmse) {
        best.validation_rmse = mean;
        best.params = p;
      }
    }
  }
  return best;
}

}  // namespace domo::learning
