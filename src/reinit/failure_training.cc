#include "conetrack/reinit/failure_training.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "conetrack/core/error.h"

namespace conetrack::reinit {

void LogisticFitOptions::VisitFields(OptionVisitor& v) {
  v.Number("l2", &l2, Range::AtLeast(0), "L2 penalty on the standardised weights");
  v.Integer("max_iterations", &max_iterations, Range::Closed(1, 10000), "Newton steps at most");
  v.Number("tolerance", &tolerance, Range::Above(0), "Stop when no coefficient moves more");
  BoolField(v, "balance_classes", &balance_classes,
            "Weight lost and good samples so that both classes weigh the same");
}

void LogisticFitOptions::Check() const { CheckFieldsOf(*this, "logistic fit"); }

double LogisticModel::Probability(const Eigen::VectorXd& x) const {
  return 1.0 / (1.0 + std::exp(-(bias + weights.dot(x))));
}

namespace {

void CheckSamples(const Eigen::MatrixXd& x, const std::vector<char>& lost) {
  CONETRACK_CHECK(static_cast<size_t>(x.rows()) == lost.size(), "{} samples, {} labels", x.rows(),
                  lost.size());
  if (x.rows() == 0) throw InputError("logistic fit: no samples");
  const auto positives = std::count(lost.begin(), lost.end(), 1);
  if (positives == 0 || positives == x.rows())
    throw InputError(
        fmt::format("logistic fit: {} of {} samples are lost: both classes are "
                    "needed (track sequences where chains are lost and kept)",
                    positives, x.rows()));
  if (!x.allFinite()) throw InputError("logistic fit: a feature is not finite");
}

}  // namespace

LogisticModel FitLogistic(const Eigen::MatrixXd& x, const std::vector<char>& lost,
                          const LogisticFitOptions& options) {
  options.Check();
  CheckSamples(x, lost);
  const int n = static_cast<int>(x.rows()), f = static_cast<int>(x.cols());
  // Standardised design with an intercept column (column 0).
  const Eigen::RowVectorXd mean = x.colwise().mean();
  Eigen::RowVectorXd scale = ((x.rowwise() - mean).colwise().squaredNorm() / n).cwiseSqrt();
  for (int j = 0; j < f; ++j)
    if (!(scale[j] > 0)) scale[j] = 1.0;  // a constant feature: its weight stays 0 (penalty)
  Eigen::MatrixXd z(n, f + 1);
  z.col(0).setOnes();
  z.rightCols(f) = (x.rowwise() - mean).array().rowwise() / scale.array();
  Eigen::VectorXd y(n), sample_weight(n);
  const double positives = static_cast<double>(std::count(lost.begin(), lost.end(), 1));
  for (int i = 0; i < n; ++i) {
    y[i] = lost[i] ? 1.0 : 0.0;
    sample_weight[i] = !options.balance_classes ? 1.0
                       : lost[i]                ? 0.5 * n / positives
                                                : 0.5 * n / (n - positives);
  }
  Eigen::VectorXd penalty = Eigen::VectorXd::Constant(f + 1, options.l2 * n);
  penalty[0] = 0.0;
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(f + 1);
  LogisticModel model;
  for (model.iterations = 1; model.iterations <= options.max_iterations; ++model.iterations) {
    const Eigen::VectorXd p = (1.0 + (-(z * beta)).array().exp()).inverse().matrix();
    const Eigen::VectorXd h =
        sample_weight.cwiseProduct(p.cwiseProduct((1.0 - p.array()).matrix()));
    const Eigen::VectorXd gradient =
        z.transpose() * sample_weight.cwiseProduct(y - p) - penalty.cwiseProduct(beta);
    Eigen::MatrixXd hessian = z.transpose() * h.asDiagonal() * z;
    hessian.diagonal() += penalty;
    hessian.diagonal().array() += 1e-12 * n;  // separable data: keep the step finite
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    beta += step;
    if (step.cwiseAbs().maxCoeff() < options.tolerance) break;
  }
  model.iterations = std::min(model.iterations, options.max_iterations);
  model.weights = (beta.tail(f).transpose().array() / scale.array()).matrix().transpose();
  model.bias = beta[0] - mean.dot(model.weights);
  return model;
}

double RocAuc(const std::vector<double>& scores, const std::vector<char>& lost) {
  CONETRACK_CHECK(scores.size() == lost.size(), "{} scores, {} labels", scores.size(), lost.size());
  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] < scores[b]; });
  // Mid-ranks (1-based) of tied runs; U of the lost class from its rank sum.
  double rank_sum = 0.0, positives = 0.0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    const double mid_rank = 0.5 * static_cast<double>(i + 1 + j);
    for (size_t k = i; k < j; ++k)
      if (lost[order[k]]) {
        rank_sum += mid_rank;
        positives += 1.0;
      }
    i = j;
  }
  const double negatives = static_cast<double>(scores.size()) - positives;
  if (positives == 0 || negatives == 0) return std::numeric_limits<double>::quiet_NaN();
  return (rank_sum - positives * (positives + 1) / 2) / (positives * negatives);
}

double OperatingPoint::Precision() const {
  const int64_t called = true_positives + false_positives;
  return called > 0 ? static_cast<double>(true_positives) / called
                    : std::numeric_limits<double>::quiet_NaN();
}

double OperatingPoint::Recall() const {
  const int64_t positives = true_positives + false_negatives;
  return positives > 0 ? static_cast<double>(true_positives) / positives
                       : std::numeric_limits<double>::quiet_NaN();
}

double OperatingPoint::FalsePositiveRate() const {
  const int64_t negatives = false_positives + true_negatives;
  return negatives > 0 ? static_cast<double>(false_positives) / negatives
                       : std::numeric_limits<double>::quiet_NaN();
}

OperatingPoint AtThreshold(const std::vector<double>& scores, const std::vector<char>& lost,
                           double threshold) {
  CONETRACK_CHECK(scores.size() == lost.size(), "{} scores, {} labels", scores.size(), lost.size());
  OperatingPoint o;
  o.threshold = threshold;
  for (size_t i = 0; i < scores.size(); ++i) {
    const bool called = scores[i] > threshold;
    if (lost[i])
      (called ? o.true_positives : o.false_negatives) += 1;
    else
      (called ? o.false_positives : o.true_negatives) += 1;
  }
  return o;
}

}  // namespace conetrack::reinit
