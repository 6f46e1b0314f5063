// `stereodock report`: parses the options and calls the library's reports: the paper's
// experiments (report/paper_report.h, docs/results.md), the stress and the mismatch reports
// (report/stress_report.h, report/mismatch_report.h), a suite file (`--suite FILE`,
// report/suite_run.h, docs/suites.md), every report and suite behind a figure of docs/
// (`--all`), a suite file's shard (`--suite FILE --shard K/N`, report/suite_shard.h), or the
// merge of a sweep's or a suite's shards (`--merge DIR... --out DIR`, report/sweep_shard.h,
// docs/campaigns.md). The runs spread over threads.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <thread>

#include "apps/cli_common.h"
#include "apps/command_line.h"
#include "apps/commands.h"
#include "apps/plot_script.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/yaml_overrides.h"
#include "stereodock/report/mismatch_report.h"
#include "stereodock/report/paper_report.h"
#include "stereodock/report/report_text.h"
#include "stereodock/report/stress_report.h"
#include "stereodock/report/suite_run.h"
#include "stereodock/report/suite_shard.h"
#include "stereodock/report/sweep.h"
#include "stereodock/report/sweep_output.h"
#include "stereodock/report/sweep_shard.h"
#include "stereodock_source_dir.h"

namespace stereodock::apps {

namespace fs = std::filesystem;

namespace {

struct ReportArgs {
  std::string out = "out/report";
  std::string doc = "docs/results.md";
  std::string scenarios = STEREODOCK_SOURCE_DIR "/scenarios";
  int seeds = 20;
  int disturbed_seeds = 5;
  int threads = 2;
  std::string suite = "paper";  ///< paper (docs/results.md), stress (docs/stress.md), mismatch, or a suite file
  int stress_seeds = 20;
  std::vector<std::string> sets;  ///< --set KEY=VALUE on every run of a suite file
  bool no_plots = false;
  std::string shard;              ///< --shard K/N of a suite file ("" : the whole suite)
  std::string doc_dir = "docs";   ///< --all: where results.md and stress.md go
};

// A --suite value naming a suite file rather than one of the built-in reports.
bool IsSuiteFile(const std::string& suite) {
  return suite.find('/') != std::string::npos || fs::path(suite).extension() == ".yaml";
}

// What the built-in reports say about where and when they were made.
report::ReportStamp Stamp() {
  report::ReportStamp s;
  s.date = Today();
  s.revision = SourceRevision();
  s.cpu = CpuModel();
  s.cores = std::thread::hardware_concurrency();
  return s;
}

// The built-in reports' plots of a run: scripts/plot_run.py, a failure ignored (the
// document links the plots all the same).
void PlotRun(const std::string& dir, const std::string& title) { RunPlotScript("plot_run.py", {dir, "--title", title}); }

void PrintProgress(const std::string& line) { std::cerr << line << "\n"; }

// Writes a built-in report's document to --doc, its folder created.
void WriteDoc(const std::string& path, const std::string& markdown) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw InputError(path, "--doc", "cannot create its directory: " + ec.message());
  io::WriteFileBytes(path, markdown, "--doc");
}

std::string Minutes(double s) { return report::FixedOrDash(s / 60.0); }

// The paper report (report/paper_report.h): --doc and its results/ folder of plots.
int RunPaperReport(const ReportArgs& a) {
  report::PaperReportOptions o;
  o.scenarios_dir = a.scenarios;
  o.out_dir = a.out;
  o.doc_path = a.doc;
  o.seeds = a.seeds;
  o.disturbed_seeds = a.disturbed_seeds;
  o.threads = a.threads;
  o.plot = PlotRun;
  o.progress = PrintProgress;
  const report::PaperReport r = report::RunPaperReport(o, Stamp());
  WriteDoc(a.doc, r.markdown);
  std::cout << "wrote " << a.doc << " and " << r.figures_dir << "/ (" << Minutes(r.total_s) << " min)\n";
  return 0;
}

// The stress report (report/stress_report.h), --stress-seeds seeds per scenario.
int RunStressReport(const ReportArgs& a) {
  report::StressReportOptions o;
  o.scenarios_dir = a.scenarios;
  o.out_dir = a.out;
  o.doc_path = a.doc;
  o.seeds = a.stress_seeds;
  o.threads = a.threads;
  o.plot = PlotRun;
  o.progress = PrintProgress;
  const report::StressReport r = report::RunStressReport(o, Stamp());
  WriteDoc(a.doc, r.markdown);
  std::cout << "wrote " << a.doc << " (" << Minutes(r.total_s) << " min)\n";
  return 0;
}

// The mismatch report (report/mismatch_report.h), --seeds seeds per scenario.
int RunMismatchReport(const ReportArgs& a) {
  report::MismatchReportOptions o;
  o.scenarios_dir = a.scenarios;
  o.out_dir = a.out;
  o.doc_path = a.doc;
  o.seeds = a.seeds;
  o.threads = a.threads;
  o.plot = PlotRun;
  o.progress = PrintProgress;
  const report::MismatchReport r = report::RunMismatchReport(o, Stamp());
  WriteDoc(a.doc, r.markdown);
  std::cout << "wrote " << a.doc << " (" << Minutes(r.total_s) << " min)\n";
  return 0;
}

// One of the built-in reports: a.suite is paper, stress or mismatch.
int RunReport(const ReportArgs& a) {
  if (a.suite == "stress") return RunStressReport(a);
  if (a.suite == "mismatch") return RunMismatchReport(a);
  return RunPaperReport(a);
}

// The Markdown's info of a suite file's run: the command without the options that change
// nothing in the files (--out, --threads, --no-plots, --shard).
report::SuiteDocInfo SuiteInfo(const ReportArgs& a, bool seeds_given) {
  report::SuiteDocInfo info;
  info.suite_path = a.suite;
  info.sets = a.sets;
  info.revision = SourceRevision();
  info.command = "stereodock report --suite " + a.suite + (seeds_given ? " --seeds " + std::to_string(a.seeds) : "") +
                 SetArguments(a.sets);
  return info;
}

// Writes a suite's OUT/NAME.csv and OUT/NAME.md (and --doc when given), printing the Markdown.
void WriteSuiteFiles(const fs::path& out, const report::SuiteConfig& config, const report::SuitePlan& plan,
                     const std::vector<report::SuiteRunResult>& runs, const report::SuiteDocInfo& info,
                     const std::string& doc) {
  const std::string md = report::FormatSuiteMarkdown(config, plan, runs, info);
  io::WriteFileBytes((out / (config.name + ".csv")).string(), report::FormatSuiteCsv(config, plan, runs), "--out");
  io::WriteFileBytes((out / (config.name + ".md")).string(), md, "--out");
  if (!doc.empty()) io::WriteFileBytes(doc, md, "--doc");
  std::cout << md;
}

// A suite file (report/suite_run.h, docs/suites.md): its runs under OUT/runs/, OUT/NAME.csv
// (one row per run) and OUT/NAME.md (one row per cell, also printed; and written to --doc
// when given). `seeds_given`: --seeds was on the command line; `out_given`: --out was. With
// --shard K/N (a.shard), only that shard's runs and OUT/suite_shard.json (report/suite_shard.h).
int RunSuiteFile(const ReportArgs& a, bool seeds_given, bool out_given, bool doc_given) {
  const report::SuiteConfig config = report::LoadSuite(a.suite, a.scenarios);
  report::SuiteOptions o;
  o.seeds = seeds_given ? a.seeds : 0;
  o.overrides = io::ParseYamlOverrides(a.sets);
  o.threads = a.threads;
  if (!a.shard.empty()) {
    o.shard = report::ParseShardSpec(a.shard);
    if (!out_given) throw InputError(a.shard, "--shard", "needs --out: each shard's own directory");
    if (doc_given) throw InputError(a.shard, "--shard", "not with --doc: the merge (--merge) writes the suite's files");
  }
  const fs::path out = out_given ? fs::path(a.out) : fs::path("out/suites") / config.name;
  o.runs_dir = (out / "runs").string();
  if (!a.no_plots)
    o.plot = [](const std::string& dir, const std::string& title) {
      const std::string problem = RunPlotScript("plot_run.py", {dir, "--title", title});
      if (!problem.empty()) std::cerr << "warning: plots not written: " << problem << "\n";
    };
  o.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  const report::SuitePlan plan = report::PlanSuite(config, a.suite, o);  // every scenario checked first
  MakeOutputDir(out.string());
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<report::SuiteRunResult> runs = report::RunSuite(config, plan, o);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const report::SuiteDocInfo info = SuiteInfo(a, seeds_given);
  if (a.shard.empty()) {
    WriteSuiteFiles(out, config, plan, runs, info, doc_given ? a.doc : "");
    std::cerr << "wrote " << (out / (config.name + ".md")).string() << " and " << config.name << ".csv (" << plan.runs
              << " runs, " << Minutes(wall_s) << " min)\n";
    return 0;
  }
  report::SuiteShardManifest m;
  m.suite_path = a.suite;
  m.suite_text = io::ReadFileBytes(a.suite);
  m.suite_hash = report::Fnv1a64Hex(m.suite_text);
  m.scenarios_hash = report::ResolvedScenariosHash(plan);
  m.shard = o.shard;
  m.runs_total = plan.runs;
  m.runs = report::ShardCellIndices(o.shard, plan.runs);
  m.seeds = o.seeds;
  m.sets = a.sets;
  m.command = info.command;
  m.revision = info.revision;
  m.wall_s = wall_s;
  m.threads = a.threads;
  report::WriteSuiteShard(out.string(), m, runs);
  std::cerr << "shard " << a.shard << " of " << a.suite << ": " << runs.size() << " of " << plan.runs << " runs into "
            << (out / report::kSuiteShardFile).string() << " (" << Minutes(wall_s) << " min)\n";
  return 0;
}

// The merge of a suite's shards into `out`: the suite's files, as one process writes them.
int RunSuiteMerge(const std::vector<std::string>& dirs, const std::string& out, const std::string& scenarios) {
  const report::MergedSuite merged = report::MergeSuiteShards(dirs, scenarios);
  MakeOutputDir(out);
  report::SuiteDocInfo info;
  info.suite_path = merged.manifest.suite_path;
  info.sets = merged.manifest.sets;
  info.revision = merged.manifest.revision;
  info.command = merged.manifest.command;
  WriteSuiteFiles(out, merged.config, merged.plan, merged.runs, info, "");
  std::cerr << "merged " << dirs.size() << " shards of " << info.suite_path << " (" << merged.plan.runs << " runs) into "
            << out << "/" << merged.config.name << ".csv and " << merged.config.name << ".md\n";
  return 0;
}

// One step of `report --all`: a report, a suite, a sweep, a validation or the benchmarks that
// make figures of docs/.
struct AllStep {
  std::string name;    ///< "paper", "stress", "mismatch", "suite NAME", "sweep NAME", "validate E", "benchmarks"
  std::string writes;  ///< the document it writes
  std::string feeds;   ///< the pages of docs/ whose figures come from it
  std::function<int()> run;
};

std::string Joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

// The *.yaml files of the source's folder `dir`, sorted.
std::vector<fs::path> YamlFiles(const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(STEREODOCK_SOURCE_DIR) / dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// `run()` with the source folder as the working directory (restored after, also on an
// exception), so that the documents a step writes name its files as docs/ name them
// (sweeps/default.yaml, ../shared/validation).
int InSourceFolder(const std::function<int()>& run) {
  struct Back {
    fs::path cwd = fs::current_path();
    ~Back() { fs::current_path(cwd); }
  } back;
  fs::current_path(STEREODOCK_SOURCE_DIR);
  return run();
}

// The sweeps of sweeps/ that name the docs they feed (`docs:`; the CLI test's smoke sweep names
// none), each run as `stereodock sweep` runs it, into out/sweeps/NAME.
void AddSweepSteps(const ReportArgs& a, std::vector<AllStep>* steps) {
  for (const fs::path& f : YamlFiles("sweeps")) {
    const report::SweepConfig config = report::LoadSweepConfig(f.string());
    if (config.docs.empty()) continue;
    const std::string out = a.out + "/sweeps/" + f.stem().string();
    const std::vector<std::string> args = {"stereodock", "sweep", "sweeps/" + f.filename().string(), "--out",
                                           fs::absolute(out).string(), "--threads", std::to_string(a.threads)};
    steps->push_back({"sweep " + f.stem().string(), out + "/sweep.md", Joined(config.docs),
                      [args] { return InSourceFolder([&] { return RunCommandLine(args); }); }});
  }
}

// The independent validation set (docs/validation.md) for both estimators, as `stereodock
// validate` runs it, when the set is there (STEREODOCK_VALIDATION_DIR, else ../shared/validation
// beside the source); without it the steps say so and pass.
void AddValidationSteps(const ReportArgs& a, std::vector<AllStep>* steps) {
  // Named as docs/validation.md names it, relative to the source folder, unless the
  // environment says where.
  const char* env = std::getenv("STEREODOCK_VALIDATION_DIR");
  const std::string set = env && *env ? std::string(env) : std::string("../shared/validation");
  for (const char* estimator : {"rmga", "blob"}) {
    const std::string out = a.out + "/validation/" + estimator;
    const std::vector<std::string> args = {"stereodock", "validate", "--set", set, "--estimator", estimator,
                                           "--out", fs::absolute(out).string()};
    steps->push_back({std::string("validate ") + estimator, out + "/validation.md", "docs/validation.md", [set, args] {
                        return InSourceFolder([&] {
                          if (!fs::is_regular_file(fs::path(set) / "truth.json")) {
                            std::cerr << "no validation set at " << set << " (set STEREODOCK_VALIDATION_DIR): step skipped\n";
                            return 0;
                          }
                          return RunCommandLine(args);
                        });
                      }});
  }
}

// The benchmarks of docs/benchmarks.md's main table: stereodock_bench beside this binary (a
// build with STEREODOCK_BUILD_BENCH), its JSON and scripts/bench_table.py's table into
// out/benchmarks/. Without the benchmark binary the step says so and passes.
void AddBenchmarkStep(const ReportArgs& a, std::vector<AllStep>* steps) {
  const std::string out = a.out + "/benchmarks";
  steps->push_back({"benchmarks", out + "/benchmarks.md", "docs/benchmarks.md", [out] {
                      const fs::path bench = fs::read_symlink("/proc/self/exe").parent_path() / "stereodock_bench";
                      if (!fs::is_regular_file(bench)) {
                        std::cerr << "no " << bench.string() << " (configure with -DSTEREODOCK_BUILD_BENCH=ON): step skipped\n";
                        return 0;
                      }
                      MakeOutputDir(out);
                      const std::string json = out + "/bench.json";
                      const std::string run =
                          "'" + bench.string() + "' --benchmark_filter='BM_HueMasks|BM_CvtColor|BM_FitnessEval|"
                          "BM_RmgaGeneration/threads:1|BM_RmgaFrame|BM_Refine|BM_FullSearchYZ/threads:1|BM_FrameGuard|"
                          "BM_BlobEstimatorFrame/centre:0|BM_SceneRender/' --benchmark_format=json > '" + json + "'";
                      if (std::system(run.c_str()) != 0) return 1;
                      const std::string table = PythonInterpreter() + " '" + std::string(STEREODOCK_SOURCE_DIR) +
                                                "/scripts/bench_table.py' '" + json + "' > '" + out + "/benchmarks.md'";
                      return std::system(table.c_str()) == 0 ? 0 : 1;
                    }});
}

// Every report and suite behind a figure of docs/, in the order --all runs them; `seeds_given`:
// --seeds N replaces every step's seed counts (capping a suite's).
std::vector<AllStep> AllSteps(const ReportArgs& a, bool seeds_given) {
  std::vector<AllStep> steps;
  ReportArgs paper = a, stress = a, mismatch = a;
  paper.suite = "paper";
  paper.out = a.out + "/paper";
  paper.doc = a.doc_dir + "/results.md";
  stress.suite = "stress";
  stress.out = a.out + "/stress";
  stress.doc = a.doc_dir + "/stress.md";
  mismatch.suite = "mismatch";
  mismatch.out = a.out + "/mismatch";
  mismatch.doc = mismatch.out + "/mismatch.md";
  mismatch.seeds = 20;  // docs/mismatch.md's
  if (seeds_given) {
    paper.disturbed_seeds = std::min(a.seeds, a.disturbed_seeds);
    stress.stress_seeds = a.seeds;
    mismatch.seeds = a.seeds;
  }
  steps.push_back({"paper", paper.doc, "docs/results.md (and README)", [paper] { return RunReport(paper); }});
  steps.push_back({"stress", stress.doc, "docs/stress.md", [stress] { return RunReport(stress); }});
  steps.push_back({"mismatch", mismatch.doc, "docs/mismatch.md", [mismatch] { return RunReport(mismatch); }});
  for (const fs::path& f : YamlFiles("suites")) {
    ReportArgs s = a;
    s.suite = f.string();
    const report::SuiteConfig config = report::LoadSuite(s.suite, a.scenarios);
    s.out = a.out + "/suites/" + config.name;
    std::string feeds;
    for (const auto& d : config.docs) feeds += (feeds.empty() ? "" : ", ") + d;
    steps.push_back({"suite " + config.name, s.out + "/" + config.name + ".md", feeds,
                     [s, seeds_given] { return RunSuiteFile(s, seeds_given, true, false); }});
  }
  AddSweepSteps(a, &steps);
  AddValidationSteps(a, &steps);
  AddBenchmarkStep(a, &steps);
  return steps;
}

// `report --all`: every step of AllSteps, each one's time printed, then the total; with
// `list`, only what it would run.
int RunAll(const ReportArgs& a, bool list, bool seeds_given, const std::vector<std::string>& only) {
  std::vector<AllStep> steps = AllSteps(a, seeds_given);
  if (!only.empty()) {
    for (const std::string& name : only)
      if (std::none_of(steps.begin(), steps.end(), [&](const AllStep& s) { return s.name == name; }))
        throw InputError("--only", "--only", "'" + name + "' is not a step of --all (see --all --list)");
    std::erase_if(steps, [&](const AllStep& s) { return std::find(only.begin(), only.end(), s.name) == only.end(); });
  }
  if (list) {
    std::cout << "stereodock report --all runs, in this order (code at " << SourceRevision() << "):\n";
    for (std::size_t i = 0; i < steps.size(); ++i)
      std::cout << "  " << i + 1 << ". " << steps[i].name << ": writes " << steps[i].writes << " (figures of "
                << steps[i].feeds << ")\n";
    std::cout << "Not run by --all yet: the landscapes (stereodock landscape) and the benchmarks outside "
                 "docs/benchmarks.md's main table. The sweep, validation and benchmark steps write into --out; "
                 "the pages of docs/ quote them.\n";
    return 0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::string times;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto t = std::chrono::steady_clock::now();
    std::cerr << "=== [" << i + 1 << "/" << steps.size() << "] " << steps[i].name << "\n";
    const int rc = steps[i].run();
    const double min = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count() / 60.0;
    times += "  " + steps[i].name + ": " + report::FixedOrDash(min) + " min, " + steps[i].writes + "\n";
    if (rc != 0) return rc;
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60.0;
  std::cout << "stereodock report --all (code at " << SourceRevision() << ", " << a.threads << " runs in parallel):\n"
            << times << "  in all: " << report::FixedOrDash(total) << " min\n";
  return 0;
}

// The merge of sweep shards into `out`: the files of the whole sweep, then its plots.
int RunMerge(const std::vector<std::string>& dirs, const std::string& out, bool plots) {
  const report::MergedSweep merged = report::MergeSweepShards(dirs);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out, "--out", "cannot create the directory: " + ec.message());
  report::WriteSweepFiles(out, report::FormatSweepFiles(merged.info, merged.config, merged.results));
  std::cout << "merged " << dirs.size() << " shards of " << merged.info.config_path << " (" << merged.info.cells_total
            << " cells) into " << out << "/sweep.csv, sweep_poses.csv and sweep.md\n";
  if (plots) {
    const std::string problem = RunPlotScript("plot_sweep.py", {(fs::path(out) / "sweep.csv").string(), out});
    if (!problem.empty()) std::cerr << "warning: plots not written: " << problem << "\n";
  }
  return 0;
}

}  // namespace

Command AddReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand("report",
                                     "run the paper's experiments in simulation and write docs/results.md, a suite "
                                     "file (--suite FILE, docs/suites.md), or every report and suite behind docs/ (--all)");
  sub->add_option("--out", args->out, "directory for the runs")->capture_default_str();
  sub->add_option("--doc", args->doc, "the markdown report to write")->capture_default_str();
  sub->add_option("--scenarios", args->scenarios, "directory of the scenario files")->capture_default_str();
  sub->add_option("--seeds", args->seeds, "seeds per docking start")->check(CLI::Range(1, 1000))->capture_default_str();
  sub->add_option("--disturbed-seeds", args->disturbed_seeds, "seeds per disturbed docking")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  sub->add_option("--threads", args->threads, "runs in parallel")->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_option("--suite", args->suite,
                  "paper: the paper's experiments (docs/results.md); stress: docking at the worst severities that still "
                  "dock, scenarios/stress/ (docs/stress.md); mismatch: dock-front with and without the typical "
                  "calibration and marker mismatch, --seeds seeds each (docs/mismatch.md); or a suite file (a path, "
                  "or a name ending in .yaml: suites/*.yaml, docs/suites.md), --seeds replacing its seeds")
      ->capture_default_str();
  AddSetOption(sub, &args->sets);
  sub->add_option("--stress-seeds", args->stress_seeds, "seeds per stress scenario")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  auto all = std::make_shared<bool>(false);
  auto list = std::make_shared<bool>(false);
  sub->add_flag("--all", *all,
                "run every report and suite behind a figure of docs/ (paper, stress, mismatch, suites/*.yaml), "
                "printing the time each takes; --seeds N replaces their seed counts; runs under --out (default "
                "out/all), results.md and stress.md into --doc-dir");
  sub->add_flag("--list", *list, "with --all: only list what it runs and what it writes");
  auto only = std::make_shared<std::vector<std::string>>();
  sub->add_option("--only", *only, "with --all: run only this step, by its name in --list (repeatable), e.g. 'sweep default'")
      ->type_name("STEP");
  sub->add_option("--doc-dir", args->doc_dir, "with --all: the directory for results.md and stress.md")
      ->capture_default_str();
  auto merge = std::make_shared<std::vector<std::string>>();
  auto no_plots = std::make_shared<bool>(false);
  sub->add_option("--merge", *merge,
                  "merge the shard directories of a sweep (`stereodock sweep FILE --shard K/N --out DIR`) or of a "
                  "suite file (`report --suite FILE --shard K/N --out DIR`) into --out: the files of the whole sweep "
                  "or suite (docs/campaigns.md, docs/suites.md)")
      ->expected(1, -1);
  sub->add_option("--shard", args->shard,
                  "with a suite file: run only shard K of N of its runs (K/N, 1 <= K <= N), into --out with "
                  "suite_shard.json for --merge (docs/suites.md)");
  sub->add_flag("--no-plots", *no_plots, "with --merge or a suite file: skip the matplotlib plots");
  return {sub, [args, sub, merge, no_plots, all, list, only] {
            if (sub->count("--merge")) {
              if (!sub->count("--out")) throw InputError("--merge", "--out", "must be given: the directory for the merged files");
              if (!merge->empty() && report::IsSuiteShardDir(merge->front()))
                return RunSuiteMerge(*merge, args->out, args->scenarios);
              return RunMerge(*merge, args->out, !*no_plots);
            }
            ReportArgs a = *args;
            a.no_plots = *no_plots;
            if (*all) {
              if (!sub->count("--out")) a.out = "out/all";
              if (sub->count("--suite") || sub->count("--doc") || !a.sets.empty())
                throw InputError("--all", "--all", "runs every report and suite: not with --suite, --doc or --set");
              if (!a.shard.empty()) throw InputError("--all", "--shard", "only with a suite file (--suite FILE)");
              return RunAll(a, *list, sub->count("--seeds") > 0, *only);
            }
            if (*list) throw InputError("--list", "--list", "only with --all");
            if (!only->empty()) throw InputError("--only", "--only", "only with --all");
            if (!a.shard.empty() && !IsSuiteFile(a.suite))
              throw InputError(a.shard, "--shard", "only with a suite file (--suite FILE)");
            if (IsSuiteFile(a.suite)) return RunSuiteFile(a, sub->count("--seeds") > 0, sub->count("--out") > 0, sub->count("--doc") > 0);
            if (a.suite != "paper" && a.suite != "stress" && a.suite != "mismatch")
              throw InputError(a.suite, "--suite", "must be paper, stress, mismatch or a suite file (a path or NAME.yaml)");
            if (!a.sets.empty()) throw InputError(a.suite, "--set", "only with a suite file (--suite FILE)");
            if (a.suite == "stress" && sub->count("--doc") == 0) a.doc = "docs/stress.md";
            if (a.suite == "mismatch" && sub->count("--doc") == 0) a.doc = (fs::path(a.out) / "mismatch.md").string();
            return RunReport(a);
          }};
}

}  // namespace stereodock::apps
