// The runs of the built-in reports (`stereodock report`: the paper's experiments, the stress
// and the mismatch reports; paper_report.h, stress_report.h, mismatch_report.h): one job per
// scenario and seed, optionally with the paper's estimator alone, each run in its own
// directory under the report's output and spread over threads. What a report keeps of each
// run besides its summary it takes from the run itself (ReportRunOptions::keep).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stereodock/report/run_summary.h"
#include "stereodock/report/scenario_run.h"

namespace stereodock::report {

/// One run of a built-in report: scenarios_dir/<scenario>.yaml at `seed`.
struct ReportJob {
  std::string scenario;       ///< the file's name without .yaml, e.g. "dock-front", "stress/bubbles-640"
  bool paper_method = false;  ///< the paper's estimator alone (report::WithPaperEstimatorAlone)
  std::uint64_t seed = 1;
  bool plots = false;         ///< plot the run (the reports plot seed 1)
};

/// The key runs are grouped by: the scenario, under "paper-method/" for the paper's method
/// alone. Also the run's directory under the report's output: <key>/seed_<k>/.
std::string ReportKey(const std::string& scenario, bool paper_method);
std::string ReportKey(const ReportJob& job);

/// A job of `scenario` at `seed`, plotted when the seed is 1, as the reports make them.
ReportJob MakeReportJob(const std::string& scenario, std::uint64_t seed, bool paper_method = false);

struct ReportRunOptions {
  std::string scenarios_dir;  ///< where the scenario files are
  std::string out_dir;        ///< each run's files in out_dir/<key>/seed_<k>/
  int threads = 1;
  /// For a job with `plots`: called after its run with its directory and a title (the app
  /// runs scripts/plot_run.py).
  std::function<void(const std::string& run_dir, const std::string& title)> plot;
  /// Called (under a lock) as each run ends, with a line such as "[3/8] dock-front seed 2: docked".
  std::function<void(const std::string& line)> progress;
  /// Called (concurrently for different jobs) with each job's index and its run, for what a
  /// report keeps besides the summary (pooled samples, regulation, bias).
  std::function<void(std::size_t job, const ScenarioRun& run)> keep;

  bool IsValid(std::string* why) const;
};

/// The checks the built-in reports' options share, in this order: scenarios_dir and out_dir
/// given, seeds >= 1, threads >= 1; false with the first failure in *why.
bool CheckReportOptions(const std::string& scenarios_dir, const std::string& out_dir, int seeds, int threads,
                        std::string* why);

/// The run options of a built-in report's options `o` (its scenarios_dir, out_dir, threads,
/// plot and progress); `keep` is left to the report.
template <typename ReportOptions>
ReportRunOptions RunOptionsOf(const ReportOptions& o) {
  ReportRunOptions ro;
  ro.scenarios_dir = o.scenarios_dir;
  ro.out_dir = o.out_dir;
  ro.threads = o.threads;
  ro.plot = o.plot;
  ro.progress = o.progress;
  return ro;
}

/// Loads every job's scenario first (an InputError names a missing or bad file before
/// anything runs), then runs the jobs on options.threads threads; returns their summaries
/// in the jobs' order. Throws std::invalid_argument for options that are not valid.
std::vector<RunSummary> RunReportJobs(const std::vector<ReportJob>& jobs, const ReportRunOptions& options);

/// The summaries of the jobs whose key is `key`, in the jobs' order (the seeds of one
/// experiment).
std::vector<const RunSummary*> SummariesWithKey(const std::vector<ReportJob>& jobs, const std::vector<RunSummary>& summaries,
                                                const std::string& key);
/// The indices of the jobs whose key is `key`, in order.
std::vector<std::size_t> JobsWithKey(const std::vector<ReportJob>& jobs, const std::string& key);

}  // namespace stereodock::report
