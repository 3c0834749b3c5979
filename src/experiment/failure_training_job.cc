#include "conetrack/experiment/failure_training_job.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "conetrack/body/limb_chains.h"
#include "conetrack/core/error.h"
#include "conetrack/experiment/evaluation_job.h"
#include "conetrack/experiment/output_files.h"
#include "conetrack/experiment/resources.h"
#include "conetrack/io/failure_model_io.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/results.h"

namespace conetrack::experiment {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// A JSON number, or null where it is undefined (NaN: a class without samples).
json FiniteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::vector<std::string> FeatureNames() {
  return {reinit::kChainFeatureNames.begin(), reinit::kChainFeatureNames.end()};
}

// The end joint of each of the results' chains, checked against the file's
// chain names.
std::vector<int> EndJoints(const io::Results& r, const fs::path& path) {
  const std::vector<body::LimbChain> chains = body::LimbChains(*r.body_model);
  std::vector<int> end_joints;
  for (const std::string& name : r.reinit_chains) {
    const auto at = std::find_if(chains.begin(), chains.end(),
                                 [&](const body::LimbChain& c) { return c.name == name; });
    if (at == chains.end())
      throw InputError(path.string(), 0,
                       fmt::format("reinit chain '{}' is not a chain of the "
                                   "file's body model",
                                   name));
    end_joints.push_back(at->end_joint);
  }
  return end_joints;
}

void AddRunSamples(const FailureRun& run, int index, double lost_mm, double lost_px,
                   std::vector<Eigen::VectorXd>* rows, FailureSamples* s) {
  const io::Results r = io::ReadResults(run.results);
  if (r.reinit_chains.empty())
    throw InputError(run.results.string(), 0,
                     "no /reinit group: track with --reinit detect (or auto) to record the "
                     "failure detector's features");
  if (r.reinit_features != FeatureNames())
    throw InputError(
        run.results.string(), 0,
        fmt::format("reinit features [{}], this build's are [{}]: track again",
                    fmt::join(r.reinit_features, ", "), fmt::join(FeatureNames(), ", ")));
  const io::GroundTruth gt = io::ReadGroundTruth(run.ground_truth);
  const eval::Evaluation e =
      EvaluateRead(r, gt, eval::MetricsOptions{}, run.results, run.ground_truth);
  const std::vector<int> end_joints = EndJoints(r, run.results);
  for (int i = 0; i < r.NumFrames(); ++i) {
    for (size_t c = 0; c < end_joints.size(); ++c) {
      const Eigen::VectorXd x = r.reinit_feature_rows[i].col(static_cast<int>(c));
      const double error = e.frames[i].joint_root_relative_mm[end_joints[c]];
      const double error_px = e.frames[i].joint_2d_px[end_joints[c]];
      if (!x.allFinite() || !std::isfinite(error)) continue;  // not watched, or no truth
      if (lost_px > 0 && !std::isfinite(error_px)) continue;
      rows->push_back(x);
      s->lost.push_back(lost_px > 0 ? error_px > lost_px : error > lost_mm);
      s->recorded_lost.push_back(r.reinit_lost(i, static_cast<int>(c)) > 0);
      s->chain.push_back(r.reinit_chains[c]);
      s->run.push_back(index);
      s->frame_index.push_back(r.frame_indices[i]);
      s->error_mm.push_back(error);
      s->error_px.push_back(error_px);
    }
  }
}

json OperatingPointJson(const reinit::OperatingPoint& o) {
  return {{"threshold", o.threshold},
          {"precision", FiniteOrNull(o.Precision())},
          {"recall", FiniteOrNull(o.Recall())},
          {"false_positive_rate", FiniteOrNull(o.FalsePositiveRate())},
          {"true_positives", o.true_positives},
          {"false_positives", o.false_positives},
          {"true_negatives", o.true_negatives},
          {"false_negatives", o.false_negatives}};
}

std::vector<double> Probabilities(const reinit::LogisticModel& m, const FailureSamples& s) {
  std::vector<double> p(s.NumSamples());
  for (int i = 0; i < s.NumSamples(); ++i) p[i] = m.Probability(s.features.row(i).transpose());
  return p;
}

// The ROC curve's points (false-positive rate, true-positive rate) at up to
// `points` thresholds: the scores' quantiles.
json RocCurve(const std::vector<double>& p, const std::vector<char>& lost, int points) {
  std::vector<double> sorted = p;
  std::sort(sorted.begin(), sorted.end());
  json curve = json::array();
  curve.push_back({1.0, 1.0});
  for (int k = 0; k <= points; ++k) {
    const double t = sorted[std::min(sorted.size() - 1, sorted.size() * k / points)];
    const reinit::OperatingPoint o = reinit::AtThreshold(p, lost, t);
    curve.push_back({o.FalsePositiveRate(), o.Recall()});
  }
  curve.push_back({0.0, 0.0});
  return curve;
}

// The model file a `model` option names, its features checked against this
// build's.
io::FailureModelFile ReadModel(const std::string& model) {
  const fs::path path = FailureModelPath(model);
  if (!fs::exists(path))
    throw InputError(fmt::format("failure detector model {} does not exist{}", path.string(),
                                 model == "default" ? " (train it with models/failure/recipe.sh, "
                                                      "or set reinit.detector.model: none)"
                                                    : ""));
  io::FailureModelFile file = io::ReadFailureModel(path);
  if (file.features != FeatureNames())
    throw InputError(path.string(), 0,
                     fmt::format("failure model of features [{}], this build's are [{}]: train "
                                 "it again (models/failure/recipe.sh)",
                                 fmt::join(file.features, ", "), fmt::join(FeatureNames(), ", ")));
  return file;
}

// run,frame_index,chain,<features>,error_mm,error_px,lost,probability
void WriteSamplesCsv(const FailureSamples& s, const std::vector<double>& p, const fs::path& path) {
  OutputFiles output(DirectoryOf(path));
  std::ofstream csv(output.Add(path.filename().string()));
  if (!csv) throw InputError(path.string(), 0, "cannot create the samples CSV");
  csv << "run,frame_index,chain," << fmt::format("{}", fmt::join(FeatureNames(), ","))
      << ",error_mm,error_px,lost,probability\n";
  csv.precision(17);
  for (int i = 0; i < s.NumSamples(); ++i) {
    csv << s.run[i] << ',' << s.frame_index[i] << ',' << s.chain[i];
    for (int k = 0; k < s.features.cols(); ++k) csv << ',' << s.features(i, k);
    csv << ',' << s.error_mm[i] << ',' << s.error_px[i] << ',' << int{s.lost[i]} << ',' << p[i]
        << '\n';
  }
  if (!csv) throw InputError(path.string(), 0, "cannot write the samples CSV");
  output.Commit();
}

}  // namespace

FailureSamples CollectFailureSamples(const std::vector<FailureRun>& runs, double lost_mm,
                                     double lost_px) {
  if (runs.empty()) throw InputError("failure samples: no runs given");
  FailureSamples s;
  std::vector<Eigen::VectorXd> rows;
  for (size_t k = 0; k < runs.size(); ++k)
    AddRunSamples(runs[k], static_cast<int>(k), lost_mm, lost_px, &rows, &s);
  const auto f = static_cast<int>(reinit::kChainFeatureNames.size());
  s.features.resize(static_cast<int>(rows.size()), f);
  for (size_t i = 0; i < rows.size(); ++i) s.features.row(static_cast<int>(i)) = rows[i];
  return s;
}

void FailureTrainingJob::VisitFields(OptionVisitor& v) {
  v.Number("lost_mm", &lost_mm, Range::Above(0),
           "A chain is labelled lost beyond this root-relative end-joint error (mm)");
  v.Section("fit", "The logistic fit", FieldsOf(fit));
}

void FailureTrainingJob::Check() const {
  CheckFieldsOf(*this, "train-failure");
  if (runs.empty()) throw InputError("train-failure: no runs (--results with --truth)");
  if (out.empty()) throw InputError("train-failure: no --out model file");
}

json RunFailureTraining(const FailureTrainingJob& job) {
  job.Check();
  OutputFiles output(DirectoryOf(job.out));
  const fs::path model_path = output.Add(job.out.filename().string());
  const FailureSamples s = CollectFailureSamples(job.runs, job.lost_mm);
  const reinit::LogisticModel model = reinit::FitLogistic(s.features, s.lost, job.fit);
  const std::vector<double> p = Probabilities(model, s);
  json weights = json::object();
  for (size_t k = 0; k < reinit::kChainFeatureNames.size(); ++k)
    weights[reinit::kChainFeatureNames[k]] = model.weights[static_cast<int>(k)];
  // Each feature alone as the score (below 0.5: lost samples have lower values).
  json feature_auc = json::object();
  for (size_t k = 0; k < reinit::kChainFeatureNames.size(); ++k) {
    const Eigen::VectorXd column = s.features.col(static_cast<int>(k));
    feature_auc[reinit::kChainFeatureNames[k]] =
        reinit::RocAuc(std::vector<double>(column.begin(), column.end()), s.lost);
  }
  json runs = json::array();
  for (const FailureRun& r : job.runs)
    runs.push_back({{"results", r.results.string()}, {"ground_truth", r.ground_truth.string()}});
  const auto lost = std::count(s.lost.begin(), s.lost.end(), 1);
  json summary = {{"model", job.out.string()},
                  {"samples", s.NumSamples()},
                  {"lost", lost},
                  {"lost_mm", job.lost_mm},
                  {"bias", model.bias},
                  {"weights", weights},
                  {"newton_iterations", model.iterations},
                  {"training_auc", reinit::RocAuc(p, s.lost)},
                  {"feature_auc", feature_auc},
                  {"training_at_0.5", OperatingPointJson(reinit::AtThreshold(p, s.lost, 0.5))},
                  {"fit", {{"l2", job.fit.l2}, {"balance_classes", job.fit.balance_classes}}},
                  {"runs", runs}};
  io::WriteFailureModel(model_path, {model, FeatureNames(), job.lost_mm, summary.dump()});
  output.Commit();
  return summary;
}

void FailureEvaluationJob::VisitFields(OptionVisitor& v) {
  TextField(v, "model", &model, "The detector: default (the shipped one) or an .h5 path");
  v.Number("lost_mm", &lost_mm, Range::AtLeast(0),
           "Label threshold of the root-relative end-joint error (mm); 0: the model's own");
  v.Number("lost_px", &lost_px, Range::AtLeast(0),
           "Label by the end joint's 2D error instead, lost beyond this (px); 0: the 3D label");
  v.Number("threshold", &threshold, Range::Open(0, 1), "Operating point: P(lost) above it");
}

void FailureEvaluationJob::Check() const {
  CheckFieldsOf(*this, "evaluate-failure");
  if (runs.empty()) throw InputError("evaluate-failure: no runs (--results with --truth)");
}

json RunFailureEvaluation(const FailureEvaluationJob& job) {
  job.Check();
  const io::FailureModelFile file = ReadModel(job.model);
  const reinit::LogisticModel& model = file.model;
  const double lost_mm = job.lost_mm > 0 ? job.lost_mm : file.lost_mm;
  const FailureSamples s = CollectFailureSamples(job.runs, lost_mm, job.lost_px);
  const std::vector<double> p = Probabilities(model, s);
  std::vector<double> true_2d = s.error_px;  // not projected: as far off as can be
  for (double& v : true_2d)
    if (!std::isfinite(v)) v = std::numeric_limits<double>::max();
  json per_chain = json::object();
  std::map<std::string, std::pair<std::vector<double>, std::vector<char>>> by_chain;
  for (int i = 0; i < s.NumSamples(); ++i) {
    by_chain[s.chain[i]].first.push_back(p[i]);
    by_chain[s.chain[i]].second.push_back(s.lost[i]);
  }
  for (const auto& [name, v] : by_chain) {
    per_chain[name] = {{"samples", v.first.size()},
                       {"lost", std::count(v.second.begin(), v.second.end(), 1)},
                       {"auc", FiniteOrNull(reinit::RocAuc(v.first, v.second))}};
  }
  std::vector<double> recorded(s.recorded_lost.begin(), s.recorded_lost.end());
  json out = {{"model", FailureModelPath(job.model).string()},
              {"runs", job.runs.size()},
              {"samples", s.NumSamples()},
              {"lost", std::count(s.lost.begin(), s.lost.end(), 1)},
              {"lost_mm", lost_mm},
              {"lost_px", job.lost_px},
              {"auc", FiniteOrNull(reinit::RocAuc(p, s.lost))},
              {"true_2d_error_auc", FiniteOrNull(reinit::RocAuc(true_2d, s.lost))},
              {"at_threshold", OperatingPointJson(reinit::AtThreshold(p, s.lost, job.threshold))},
              {"recorded_verdicts", OperatingPointJson(reinit::AtThreshold(recorded, s.lost, 0.5))},
              {"per_chain", per_chain},
              {"roc", RocCurve(p, s.lost, 50)}};
  if (!job.samples_csv.empty()) WriteSamplesCsv(s, p, job.samples_csv);
  if (!job.roc_plot.empty()) {
    OutputFiles plot(DirectoryOf(job.roc_plot));
    const fs::path png = plot.Add(job.roc_plot.filename().string());
    const fs::path data = Beside(job.roc_plot, "_roc.json");
    std::ofstream(data) << out.dump();
    RunPlotScript("plot_roc.py", {data, png}, png);
    fs::remove(data);
    if (!fs::exists(png)) throw InputError(png.string(), 0, "plot_roc.py wrote no plot");
    plot.Commit();
  }
  return out;
}

namespace {

// The loss episodes of chain c: runs of frames whose end joint is more than
// lost_mm off (root-relative), each detected on its first frame judged lost
// and recovered when the run ends before the sequence does.
json EpisodesOf(const io::Results& r, const eval::Evaluation& e, int c, int end_joint,
                double lost_mm) {
  const auto off = [&](int i) { return e.frames[i].joint_root_relative_mm[end_joint] > lost_mm; };
  std::vector<double> to_recovery;
  int unrecovered = 0, missed = 0, lost_frames = 0, false_alarm_frames = 0;
  for (int i = 0; i < r.NumFrames();) {
    if (!off(i)) {
      false_alarm_frames += r.reinit_lost(i, c) > 0;
      ++i;
      continue;
    }
    int end = i, detected = -1;
    for (; end < r.NumFrames() && off(end); ++end)
      if (detected < 0 && r.reinit_lost(end, c) > 0) detected = end;
    lost_frames += end - i;
    if (detected < 0)
      ++missed;
    else if (end < r.NumFrames())
      to_recovery.push_back(end - detected);
    else
      ++unrecovered;
    i = end;
  }
  const eval::MetricSummary m = eval::Summarize(to_recovery);
  return {{"losses", to_recovery.size() + unrecovered + missed},
          {"lost_frames", lost_frames},
          {"detected", to_recovery.size() + unrecovered},
          {"recovered", to_recovery.size()},
          {"unrecovered", unrecovered},
          {"missed", missed},
          {"false_alarm_frames", false_alarm_frames},
          {"frames_to_recovery",
           {{"count", m.count},
            {"median", FiniteOrNull(m.median)},
            {"max", FiniteOrNull(m.max)},
            {"each", to_recovery}}}};
}

}  // namespace

json ReinitSummary(const io::Results& r, const eval::Evaluation& e, double lost_mm) {
  if (r.reinit_chains.empty()) return nullptr;
  CONETRACK_CHECK(e.NumFrames() == r.NumFrames(), "an evaluation of another results file");
  const std::vector<int> end_joints = EndJoints(r, "results");
  json by_chain = json::object();
  int64_t searches = 0, injected = 0, evaluations = 0;
  for (size_t c = 0; c < r.reinit_chains.size(); ++c) {
    const int k = static_cast<int>(c);
    if (!r.reinit_probability.col(k).array().isFinite().any()) continue;  // not watched
    json chain = {{"frames_judged_lost", static_cast<int>(r.reinit_lost.col(k).sum())}};
    int chain_searches = 0, chain_injected = 0;
    for (const io::ResultsReinitEvent& ev : r.reinit_events) {
      if (ev.chain != k) continue;
      ++chain_searches;
      chain_injected += ev.injected > 0;
      evaluations += ev.evaluations;
    }
    chain["searches"] = chain_searches;
    chain["searches_injected"] = chain_injected;
    chain["episodes"] = EpisodesOf(r, e, k, end_joints[c], lost_mm);
    searches += chain_searches;
    injected += chain_injected;
    by_chain[r.reinit_chains[c]] = chain;
  }
  const auto reinitialised = std::count_if(
      r.flags.begin(), r.flags.end(), [](int64_t f) { return (f & io::kFlagReinitialised) != 0; });
  return {{"lost_mm", lost_mm},
          {"searches", searches},
          {"searches_injected", injected},
          {"search_evaluations", evaluations},
          {"frames_reinitialised", reinitialised},
          {"chains", by_chain}};
}

void LoadFailureModel(reinit::FailureDetectorOptions* options) {
  if (options->model == "none") return;
  const io::FailureModelFile file = ReadModel(options->model);
  options->bias = file.model.bias;
  options->SetWeights(file.model.weights);
}

}  // namespace conetrack::experiment
