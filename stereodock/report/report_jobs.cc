// The runs of the built-in reports (report_jobs.h).
#include "stereodock/report/report_jobs.h"

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/report/paper_method.h"
#include "stereodock/report/parallel_runs.h"
#include "stereodock/sim/scenario_io.h"

namespace stereodock::report {

namespace fs = std::filesystem;

std::string ReportKey(const std::string& scenario, bool paper_method) {
  return (paper_method ? "paper-method/" : "") + scenario;
}

std::string ReportKey(const ReportJob& job) { return ReportKey(job.scenario, job.paper_method); }

ReportJob MakeReportJob(const std::string& scenario, std::uint64_t seed, bool paper_method) {
  ReportJob j;
  j.scenario = scenario;
  j.paper_method = paper_method;
  j.seed = seed;
  j.plots = seed == 1;
  return j;
}

bool CheckReportOptions(const std::string& scenarios_dir, const std::string& out_dir, int seeds, int threads,
                        std::string* why) {
  auto fail = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (scenarios_dir.empty()) return fail("scenarios_dir is empty");
  if (out_dir.empty()) return fail("out_dir is empty");
  if (seeds < 1) return fail("seeds must be >= 1");
  if (threads < 1) return fail("threads must be >= 1");
  return true;
}

bool ReportRunOptions::IsValid(std::string* why) const {
  return CheckReportOptions(scenarios_dir, out_dir, 1, threads, why);
}

namespace {

// One job: its scenario loaded, run at its seed into its directory, kept, plotted.
RunSummary RunJob(const ReportJob& job, std::size_t index, const ReportRunOptions& o) {
  sim::Scenario s = sim::LoadScenario(o.scenarios_dir + "/" + job.scenario + ".yaml");
  if (job.paper_method) s = WithPaperEstimatorAlone(s);
  const fs::path dir = fs::path(o.out_dir) / ReportKey(job) / ("seed_" + std::to_string(job.seed));
  const ScenarioRun run = RunScenario(WithSeed(s, job.seed), geometry::StereoRig::Default(), dir.string());
  if (o.keep) o.keep(index, run);
  if (job.plots && o.plot) o.plot(dir.string(), s.name + (job.paper_method ? " (paper's method alone)" : ""));
  return run.summary;
}

}  // namespace

std::vector<RunSummary> RunReportJobs(const std::vector<ReportJob>& jobs, const ReportRunOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("ReportRunOptions: " + why);
  for (const auto& j : jobs) sim::LoadScenario(o.scenarios_dir + "/" + j.scenario + ".yaml");
  std::vector<RunSummary> summaries(jobs.size());
  RunOnThreads(
      jobs.size(), o.threads, [&](std::size_t i) { summaries[i] = RunJob(jobs[i], i, o); },
      [&](std::size_t i) {
        if (!o.progress) return;
        std::ostringstream line;  // not "[" + std::string: GCC 12's false -Wrestrict (bug 105329)
        line << "[" << i + 1 << "/" << jobs.size() << "] " << ReportKey(jobs[i]) << " seed " << jobs[i].seed << ": "
             << summaries[i].outcome;
        o.progress(line.str());
      });
  return summaries;
}

std::vector<std::size_t> JobsWithKey(const std::vector<ReportJob>& jobs, const std::string& key) {
  std::vector<std::size_t> v;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (ReportKey(jobs[i]) == key) v.push_back(i);
  return v;
}

std::vector<const RunSummary*> SummariesWithKey(const std::vector<ReportJob>& jobs, const std::vector<RunSummary>& summaries,
                                                const std::string& key) {
  std::vector<const RunSummary*> v;
  for (std::size_t i : JobsWithKey(jobs, key)) v.push_back(&summaries[i]);
  return v;
}

}  // namespace stereodock::report
