// Training and evaluation of the failure detector's logistic model
// (reinit/reinitializer.h FailureDetector): samples are a chain's features
// on one frame with the label "lost" (its end joint more than lost_mm from
// the truth, root-relative; experiment/failure_training_job.h makes them from
// tracking runs). Knows nothing of files or bodies.
//
// FitLogistic maximises the L2-penalised log-likelihood
//   sum_i [y_i log p_i + (1 - y_i) log(1 - p_i)] - (l2 / 2) |w|^2,
//   p_i = 1 / (1 + exp(-(b + w . x_i))),
// by Newton's method (iteratively reweighted least squares; Hastie,
// Tibshirani & Friedman, The Elements of Statistical Learning, 2nd ed.,
// Sec. 4.4.1) on features standardised to zero mean and unit variance (the
// penalty is on the standardised weights; the intercept is not penalised),
// then maps the weights back to the raw features. Each class's samples are
// weighted so that both classes weigh the same (lost frames are the rarer):
// the fitted P(lost) is then that of a balanced population, and the
// threshold 0.5 is the equal-cost operating point. OpenCV's
// cv::ml::LogisticRegression was not used: it is plain gradient descent
// with a fixed learning rate and iteration count, which does not reach the
// maximum on unscaled features, and it has no class weights.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "conetrack/core/options.h"

namespace conetrack::reinit {

struct LogisticFitOptions {
  double l2 = 1e-3;          // penalty on the standardised weights
  int max_iterations = 100;  // Newton steps
  double tolerance = 1e-10;  // stop when the step's largest change is below this
  bool balance_classes = true;
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

struct LogisticModel {
  double bias = 0.0;
  Eigen::VectorXd weights;  // one per feature (column of X)
  int iterations = 0;       // Newton steps taken
  double Probability(const Eigen::VectorXd& x) const;
};

// X: n x F samples, lost: n labels. InputError when there are no samples,
// when one class is missing, or when a feature is not finite.
LogisticModel FitLogistic(const Eigen::MatrixXd& x, const std::vector<char>& lost,
                          const LogisticFitOptions& options = {});

// ROC AUC of scores against labels: P(score of a lost sample > that of a
// good one) + 0.5 P(tie), by ranks (Mann-Whitney U; Hanley & McNeil,
// Radiology 1982). NaN when a class is empty.
double RocAuc(const std::vector<double>& scores, const std::vector<char>& lost);

// The confusion counts of the decision score > threshold.
struct OperatingPoint {
  double threshold = 0.5;
  int64_t true_positives = 0, false_positives = 0, true_negatives = 0, false_negatives = 0;
  double Precision() const;  // TP / (TP + FP); NaN without positives called
  double Recall() const;     // TP / (TP + FN); NaN without lost samples
  double FalsePositiveRate() const;
};
OperatingPoint AtThreshold(const std::vector<double>& scores, const std::vector<char>& lost,
                           double threshold);

}  // namespace conetrack::reinit
