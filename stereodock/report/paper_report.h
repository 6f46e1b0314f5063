// The paper report (`stereodock report`, docs/results.md): the paper's experiments (paper
// §6, Figs. 16–31) in simulation, ours and the paper's method alone on the same starts and
// seeds, the disturbed dockings beyond the paper, the RM-GA against the full search and the
// generations per 33 ms (paper_measurements.h); its Markdown, a side-by-side table against
// the paper followed by one section per experiment, with the plots of each experiment's
// seed-1 run copied next to it. Not a suite file (docs/suites.md says why).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "stereodock/report/experiment_stats.h"
#include "stereodock/report/paper_measurements.h"
#include "stereodock/report/pooled_error.h"
#include "stereodock/report/report_jobs.h"
#include "stereodock/report/report_text.h"
#include "stereodock/report/run_summary.h"
#include "stereodock/sim/scenario.h"

namespace stereodock::report {

/// Regulation statistics are over t ≥ this (after settling), s.
constexpr double kPaperRegulationSettleS = 15.0;

/// The experiments' scenarios: the paper's three docking starts, its regulation without and
/// with pushes (one seed each), and our disturbed dockings.
std::vector<std::string> PaperStarts();
std::vector<std::string> PaperRegulation();
std::vector<std::string> PaperDisturbed();

struct PaperReportOptions {
  std::string scenarios_dir;
  std::string out_dir;        ///< the runs in out_dir/[paper-method/]<scenario>/seed_<k>/
  std::string doc_path;       ///< where the app writes the document: its plots go to its folder's results/
  int seeds = 20;             ///< seeds per docking start
  int disturbed_seeds = 5;    ///< seeds per disturbed docking (0: none run; their rows say 0/0)
  int threads = 2;
  /// Called with each seed-1 run's directory and a title (the app runs scripts/plot_run.py).
  std::function<void(const std::string& run_dir, const std::string& title)> plot;
  /// Called with progress lines (each run's end, the measurements' start).
  std::function<void(const std::string& line)> progress;

  bool IsValid(std::string* why) const;
};

/// Ours and the paper's method alone on the starts (options.seeds seeds) and the regulation
/// (seed 1), then the disturbed dockings (ours, options.disturbed_seeds seeds).
std::vector<ReportJob> PaperReportJobs(const PaperReportOptions& options);

/// What the report keeps of one run.
struct PaperRun {
  RunSummary summary;
  EstimationSamples samples;   ///< for the pooled estimation error
  RegulationStats regulation;  ///< over t ≥ kPaperRegulationSettleS
};

/// Everything the Markdown is made of.
struct PaperResults {
  /// The runs by ReportKey (scenario, under "paper-method/" for the paper's method alone), in seed order.
  std::map<std::string, std::vector<PaperRun>> runs;
  FullSearchComparison full_search;
  double generations_refined = 0.0, generations_ga = 0.0;  ///< per 33 ms, GenerationsPer33ms
  sim::Scenario dock_front;  ///< scenarios/dock-front.yaml as loaded (its sway on-level, its additions)
};

/// One plot the Markdown links: the seed-1 run's `plot`.png of the runs with key `key`,
/// copied as `file` into the document's results/ folder.
struct PaperPlot {
  std::string key, plot, file;
};

/// The document. `total_s`: the time the runs and measurements took. Appends the plots it
/// links to `plots`. Throws std::invalid_argument when `results` lacks a regulation run.
std::string FormatPaperMarkdown(const PaperResults& results, const PaperReportOptions& options, const ReportStamp& stamp,
                                double total_s, std::vector<PaperPlot>* plots);

struct PaperReport {
  std::string markdown;
  std::string figures_dir;  ///< where the plots were copied (the document's folder's results/)
  double total_s = 0.0;     ///< wall time of the runs and measurements
};

/// Runs the jobs and the measurements, formats the document and copies the plots it links
/// (those that exist) into figures_dir. Throws InputError for a missing or bad scenario
/// (before anything runs), std::invalid_argument for options that are not valid.
PaperReport RunPaperReport(const PaperReportOptions& options, const ReportStamp& stamp);

}  // namespace stereodock::report
