// The paper report's experiments and its run (paper_report.h); the Markdown is in
// paper_markdown.cc.
#include "stereodock/report/paper_report.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "stereodock/common/errors.h"
#include "stereodock/sim/scenario_io.h"

namespace stereodock::report {

namespace fs = std::filesystem;

std::vector<std::string> PaperStarts() { return {"dock-front", "dock-left", "dock-right"}; }

std::vector<std::string> PaperRegulation() {
  return {"regulate", "regulate-push-x", "regulate-push-y", "regulate-push-z", "regulate-push-yaw"};
}

std::vector<std::string> PaperDisturbed() {
  return {"dock-front-current", "dock-front-bubbles", "dock-front-occluded", "dock-front-lighting",
          "dock-front-turbid",  "dock-front-lost",    "dock-front-drops",    "dock-front-distractors"};
}

bool PaperReportOptions::IsValid(std::string* why) const {
  if (!CheckReportOptions(scenarios_dir, out_dir, seeds, threads, why)) return false;
  if (disturbed_seeds < 0) {
    if (why) *why = "disturbed_seeds must be >= 0";
    return false;
  }
  return true;
}

std::vector<ReportJob> PaperReportJobs(const PaperReportOptions& o) {
  std::vector<ReportJob> jobs;
  // Ours and the paper's method alone on the same starts and seeds.
  for (bool paper : {false, true}) {
    for (const auto& s : PaperStarts())
      for (int k = 1; k <= o.seeds; ++k) jobs.push_back(MakeReportJob(s, k, paper));
    for (const auto& s : PaperRegulation()) jobs.push_back(MakeReportJob(s, 1, paper));
  }
  for (const auto& s : PaperDisturbed())
    for (int k = 1; k <= o.disturbed_seeds; ++k) jobs.push_back(MakeReportJob(s, k));
  return jobs;
}

namespace {

// The closed-loop runs of the jobs, grouped by key.
std::map<std::string, std::vector<PaperRun>> RunPaperJobs(const std::vector<ReportJob>& jobs, const PaperReportOptions& o) {
  std::vector<PaperRun> runs(jobs.size());
  ReportRunOptions ro = RunOptionsOf(o);
  ro.keep = [&](std::size_t i, const ScenarioRun& run) {
    runs[i].samples = CollectEstimationSamples(run.rows);
    runs[i].regulation = SummarizeRegulation(run.rows, kPaperRegulationSettleS);
  };
  const std::vector<RunSummary> summaries = RunReportJobs(jobs, ro);
  std::map<std::string, std::vector<PaperRun>> by_key;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    runs[i].summary = summaries[i];
    by_key[ReportKey(jobs[i])].push_back(std::move(runs[i]));
  }
  return by_key;
}

// Copies the plots that exist from their runs' directories into `dir` (one not made, e.g.
// without matplotlib, is left out; its link in the document stays).
void CopyPaperPlots(const std::vector<PaperPlot>& plots, const std::string& out_dir, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), "--doc", "cannot create the plots' directory: " + ec.message());
  for (const PaperPlot& p : plots) {
    const fs::path src = fs::path(out_dir) / p.key / "seed_1" / (p.plot + ".png");
    if (fs::exists(src)) fs::copy_file(src, dir / p.file, fs::copy_options::overwrite_existing, ec);
  }
}

}  // namespace

PaperReport RunPaperReport(const PaperReportOptions& o, const ReportStamp& stamp) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("PaperReportOptions: " + why);
  const auto t_start = std::chrono::steady_clock::now();
  PaperResults res;
  res.runs = RunPaperJobs(PaperReportJobs(o), o);
  if (o.progress) o.progress("comparing the RM-GA with the full search...");
  res.full_search = CompareWithFullSearch(10);
  res.generations_refined = GenerationsPer33ms(true);
  res.generations_ga = GenerationsPer33ms(false);
  PaperReport report;
  report.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  res.dock_front = sim::LoadScenario(o.scenarios_dir + "/dock-front.yaml");
  std::vector<PaperPlot> plots;
  report.markdown = FormatPaperMarkdown(res, o, stamp, report.total_s, &plots);
  report.figures_dir = (fs::path(o.doc_path).parent_path() / "results").string();
  CopyPaperPlots(plots, o.out_dir, report.figures_dir);
  return report;
}

}  // namespace stereodock::report
