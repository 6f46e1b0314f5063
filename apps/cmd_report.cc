// `stereodock report`: runs the paper's experiments (paper §6, Figs. 16–31) in simulation and writes
// docs/results.md with a side-by-side table against the paper, plus the plots of one
// representative run of each experiment. Runs are independent and spread over threads.
// `stereodock report --suite FILE` runs a suite file (report/suite_run.h, docs/suites.md), and
// `--all` every report and suite behind a figure of docs/.
// `stereodock report --merge DIR... --out DIR` merges the shards of a sweep
// (report/sweep_shard.h, docs/campaigns.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/plot_script.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/yaml_overrides.h"
#include "stereodock/optim/full_search.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/report/experiment_stats.h"
#include "stereodock/report/order_statistics.h"
#include "stereodock/report/paper_differences.h"
#include "stereodock/report/paper_method.h"
#include "stereodock/report/pooled_error.h"
#include "stereodock/report/parallel_runs.h"
#include "stereodock/report/run_summary.h"
#include "stereodock/report/scenario_run.h"
#include "stereodock/report/suite_run.h"
#include "stereodock/report/sweep_output.h"
#include "stereodock/report/sweep_shard.h"
#include "stereodock/sim/closed_loop.h"
#include "stereodock/sim/scenario_io.h"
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
  std::string doc_dir = "docs";   ///< --all: where results.md and stress.md go
};

// A --suite value naming a suite file rather than one of the built-in reports.
bool IsSuiteFile(const std::string& suite) {
  return suite.find('/') != std::string::npos || fs::path(suite).extension() == ".yaml";
}

// Regulation statistics are over t >= this (after settling).
constexpr double kRegulationSettleS = 15.0;

// Per run of the mismatch suite: the estimation error per axis against the truth (signed,
// in the true H) while the pose drove the thrusters, and where the rod ended up.
struct MismatchRunStats {
  double bias_mm[3] = {NAN, NAN, NAN};  ///< median of est - true, x y z
  double bias_yaw_deg = NAN;
  /// Rod tip from the hole axis while docked (the hold after docking): median and max, mm.
  double docked_radial_median_mm = NAN, docked_radial_max_mm = NAN;
};

struct Job {
  std::string scenario;
  bool paper_method = false;  ///< the paper's estimator alone (report::WithPaperEstimatorAlone)
  std::uint64_t seed = 1;
  fs::path dir;
  bool plots = false;
  report::RunSummary summary;
  report::EstimationSamples samples;   ///< for the pooled estimation error
  report::RegulationStats regulation;  ///< t >= kRegulationSettleS
  MismatchRunStats mismatch;           ///< the mismatch suite's per-axis bias and rod offset
};

// The key runs are grouped by: the scenario, under "paper-method/" for the paper's method alone.
std::string KeyOf(const std::string& scenario, bool paper_method) {
  return (paper_method ? "paper-method/" : "") + scenario;
}

MismatchRunStats MismatchStats(const std::vector<sim::TelemetryRow>& rows) {
  MismatchRunStats st;
  std::vector<double> d[3], yaw;
  for (const auto& r : rows) {
    if (!r.pose_used) continue;
    const geometry::Vec3 e = r.est_H_T_M.translation() - r.true_H_T_M.translation();
    for (int k = 0; k < 3; ++k) d[k].push_back(1000 * e[k]);
    double dy = geometry::RollPitchYaw(r.est_H_T_M.rotation()).z() - geometry::RollPitchYaw(r.true_H_T_M.rotation()).z();
    yaw.push_back(std::remainder(dy, 2 * M_PI) * 180 / M_PI);
  }
  for (int k = 0; k < 3; ++k) st.bias_mm[k] = report::Median(d[k]);
  st.bias_yaw_deg = report::Median(yaw);
  std::vector<double> radial;
  for (const auto& r : rows)
    if (r.state == docking::DockingState::kDocked) radial.push_back(1000 * r.rod.radial_m);
  st.docked_radial_median_mm = report::Median(radial);
  st.docked_radial_max_mm = report::Max(radial);
  return st;
}

void RunJob(Job* job, const std::string& scenarios_dir) {
  sim::Scenario s = sim::LoadScenario(scenarios_dir + "/" + job->scenario + ".yaml");
  if (job->paper_method) s = report::WithPaperEstimatorAlone(s);
  const report::ScenarioRun run = report::RunScenario(report::WithSeed(s, job->seed), geometry::StereoRig::Default(),
                                                      job->dir.string());
  job->summary = run.summary;
  job->samples = report::CollectEstimationSamples(run.rows);
  job->regulation = report::SummarizeRegulation(run.rows, kRegulationSettleS);
  job->mismatch = MismatchStats(run.rows);
  if (job->plots) RunPlotScript("plot_run.py", {job->dir.string(), "--title", s.name + (job->paper_method ? " (paper's method alone)" : "")});
}

using report::Max;
using report::Median;

std::string F(double v, int digits = 1) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

// The source revision the binary was built from (cli_common.h), so that a results file
// names the code that made it.
std::string Revision() { return SourceRevision(); }

// RMS of the true y and z errors while in the docking state (mm).
std::pair<double, double> DockingRms(const report::RunSummary& s) {
  for (const auto& p : s.phases)
    if (p.phase == "docking") return {1000 * p.rms[1], 1000 * p.rms[2]};
  return {NAN, NAN};
}

// RM-GA against the full search (paper Fig. 31) on pool-scene frames at servoing poses.
struct FullSearchComparison {
  int poses = 0;
  double max_yz_mm = 0, max_3d_ga_mm = 0, max_3d_refined_mm = 0;
  std::vector<double> ga_truth_mm, refined_truth_mm;
};
FullSearchComparison CompareWithFullSearch(int n) {
  FullSearchComparison c;
  const auto rig = geometry::StereoRig::Default();
  const world::World w = world::DefaultWorld();
  render::SceneRenderOptions ro;
  const render::SceneRenderer renderer(rig, w, ro);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < n; ++k) {
    const geometry::Isometry3 H_T_M = geometry::MakeIsometry(
        geometry::RotationFromRollPitchYaw(0, 0, 0.08 * u(rng)),
        geometry::Vec3(0.6 + 0.15 * u(rng), 0.08 * u(rng), -0.067 + 0.05 * u(rng)));
    render::FrameEffects fx;
    fx.noise_seed = 100 + k;
    const auto im = renderer.Render(renderer.VehiclePoseFor(H_T_M), fx);
    estimation::EstimatorOptions o;
    o.space.dof = estimation::SearchDof::kFour;
    estimation::PoseEstimator est(rig, w.marker, o, 7 + k);
    estimation::FrameEstimate r;
    for (int f = 0; f < 30; ++f) r = est.ProcessFrame(im.image[0], im.image[1], estimation::FrameBudget::Generations(9));
    optim::FullSearchOptions fs;
    fs.counts = {41, 41, 21, 11};
    fs.refine_levels = 4;
    const auto full = optim::FullSearch(o.space.Box(), fs, [&](const double* p, int m, double* fit) {
      est.EvaluateCandidates(p, m, fit);
    });
    const geometry::Isometry3 F = o.space.ToPose(full.best.data());
    const geometry::Vec3 d = 1000.0 * (r.ga_H_T_M.translation() - F.translation());
    c.max_yz_mm = std::max(c.max_yz_mm, std::hypot(d.y(), d.z()));
    c.max_3d_ga_mm = std::max(c.max_3d_ga_mm, d.norm());
    c.max_3d_refined_mm = std::max(c.max_3d_refined_mm, 1000.0 * (r.H_T_M.translation() - F.translation()).norm());
    c.ga_truth_mm.push_back(1000.0 * (r.ga_H_T_M.translation() - H_T_M.translation()).norm());
    c.refined_truth_mm.push_back(1000.0 * (r.H_T_M.translation() - H_T_M.translation()).norm());
    ++c.poses;
  }
  return c;
}

// Generations of 60 that fit in one 33 ms frame (the budget includes the refinement when
// it is on), on a pool-scene frame, one core.
double GenerationsPer33ms(bool refine) {
  const auto rig = geometry::StereoRig::Default();
  const world::World w = world::DefaultWorld();
  const render::SceneRenderer renderer(rig, w, render::SceneRenderOptions{});
  const auto im = renderer.Render(renderer.VehiclePoseFor(geometry::MakeIsometry(geometry::Mat3::Identity(), geometry::Vec3(0.6, 0, -0.067))), {});
  estimation::EstimatorOptions o;
  o.refine_enabled = refine;
  estimation::PoseEstimator est(rig, w.marker, o, 1);
  std::vector<int> g;
  for (int f = 0; f < 60; ++f) g.push_back(est.ProcessFrame(im.image[0], im.image[1], estimation::FrameBudget::Seconds(0.033)).generations);
  g.erase(g.begin(), g.begin() + 10);
  std::vector<double> d(g.begin(), g.end());
  return Median(d);
}

}  // namespace

using Jobs = std::vector<std::unique_ptr<Job>>;

void AddJob(Jobs* jobs, const ReportArgs& a, const std::string& scenario, std::uint64_t seed, bool paper_method = false) {
  auto j = std::make_unique<Job>();
  j->scenario = scenario;
  j->paper_method = paper_method;
  j->seed = seed;
  j->dir = fs::path(a.out) / KeyOf(scenario, paper_method) / ("seed_" + std::to_string(seed));
  j->plots = seed == 1;
  jobs->push_back(std::move(j));
}

// Checks every scenario before anything runs, then runs the jobs on a.threads threads.
void RunJobs(const Jobs& jobs, const ReportArgs& a) {
  for (const auto& j : jobs) sim::LoadScenario(a.scenarios + "/" + j->scenario + ".yaml");
  report::RunOnThreads(
      jobs.size(), a.threads, [&](std::size_t i) { RunJob(jobs[i].get(), a.scenarios); },
      [&](std::size_t i) {
        std::cerr << "[" << i + 1 << "/" << jobs.size() << "] " << KeyOf(jobs[i]->scenario, jobs[i]->paper_method)
                  << " seed " << jobs[i]->seed << ": " << jobs[i]->summary.outcome << "\n";
      });
}

// The stress suite (issue 4): closed-loop docking at the worst severity of each disturbance
// that still docks, a.stress_seeds seeds each (scenarios/stress/, listed in
// scenarios/stress/README.md), written to a.doc.
int RunStressReport(const ReportArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(fs::path(a.scenarios) / "stress"))
    if (e.path().extension() == ".yaml") names.push_back("stress/" + e.path().stem().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) throw InputError(a.scenarios + "/stress", "--scenarios", "no stress scenarios (*.yaml) found");
  Jobs jobs;
  for (const auto& s : names)
    for (int k = 1; k <= a.stress_seeds; ++k) AddJob(&jobs, a, s, k);
  RunJobs(jobs, a);
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::map<std::string, std::vector<const Job*>> by;
  for (const auto& j : jobs) by[j->scenario].push_back(j.get());

  std::ostringstream md;
  md << "# Docking at the worst severities that still dock\n\n"
     << "Written by `stereodock report --suite stress` (`build/release/bin/stereodock report --suite stress --stress-seeds "
     << a.stress_seeds << " --doc " << a.doc << "`), " << Today() << ", code at `" << Revision() << "`, on " << CpuModel()
     << " (" << std::thread::hardware_concurrency() << " cores), " << a.threads << " runs in parallel; "
     << F(total_s / 60.0) << " min in all. Raw runs: `" << a.out << "/stress/<scenario>/seed_<n>/`. "
     << "Each scenario is `dock-front` with one disturbance at the worst severity at which it still docked in "
     << "exploratory runs; how the severities were chosen, and what happens one step further, is in docs/robustness.md "
     << "(\"Closed loop\").\n\n"
     << "| scenario | disturbance | docked | time to dock median / max [s] | docking attempts median / max | "
        "lost-marker time median / max [s] | estimation error median / p95 (worst run) [mm] | RMS e_y / e_z docking [mm] | thrust on a stale pose |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& name : names) {
    const sim::Scenario sc = sim::LoadScenario(a.scenarios + "/" + name + ".yaml");
    std::vector<double> t, att, lost, em, ep, ry, rz;
    int ok = 0, stale = 0;
    for (const Job* j : by[name]) {
      const auto& r = j->summary;
      ok += r.outcome == "docked";
      if (r.outcome == "docked") t.push_back(r.time_to_dock_s);
      att.push_back(r.docking_attempts);
      lost.push_back(r.lost_marker_s);
      em.push_back(1000 * r.est_position_error_median_m);
      ep.push_back(1000 * r.est_position_error_p95_m);
      const auto [y, z] = DockingRms(r);
      if (std::isfinite(y)) {
        ry.push_back(y);
        rz.push_back(z);
      }
      stale += r.thrust_on_stale_pose;
    }
    md << "| " << name.substr(7) << " | " << sc.description << " | " << ok << "/" << by[name].size() << " | " << F(Median(t))
       << " / " << F(Max(t)) << " | " << F(Median(att), 0) << " / " << F(Max(att), 0) << " | " << F(Median(lost)) << " / "
       << F(Max(lost)) << " | " << F(Median(em), 2) << " / " << F(Max(ep)) << " | " << F(Median(ry)) << " / " << F(Median(rz))
       << " | " << stale << " |\n";
  }
  md << "\nOutcomes other than `docked` per run are in each run's summary.json; the plots of seed 1 are in its "
        "directory.\n";
  fs::create_directories(fs::path(a.doc).parent_path().empty() ? fs::path(".") : fs::path(a.doc).parent_path());
  std::ofstream out(a.doc);
  if (!out) throw InputError(a.doc, "--doc", "cannot write");
  out << md.str();
  std::cout << "wrote " << a.doc << " (" << F(total_s / 60.0) << " min)\n";
  return 0;
}

// The mismatch suite (issue 16): dock-front and the blob baseline's dock-front, each without
// and with the typical calibration and marker mismatch (scenarios/dock-front[-blob]-mismatch.yaml),
// and the RM-GA's with the damped sway law (dock-front-mismatch-pd), a.seeds seeds each; a
// table for docs/mismatch.md, written to a.doc.
int RunMismatchReport(const ReportArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<std::string> names = {"dock-front", "dock-front-mismatch", "dock-front-mismatch-pd", "dock-front-blob",
                                           "dock-front-blob-mismatch"};
  Jobs jobs;
  for (const auto& s : names)
    for (int k = 1; k <= a.seeds; ++k) AddJob(&jobs, a, s, k);
  RunJobs(jobs, a);
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::map<std::string, std::vector<const Job*>> by;
  for (const auto& j : jobs) by[j->scenario].push_back(j.get());
  std::ostringstream md;
  md << "Written by `stereodock report --suite mismatch` (`build/release/bin/stereodock report --suite mismatch --seeds "
     << a.seeds << " --out " << a.out << " --doc " << a.doc << "`), " << Today() << ", code at `" << Revision() << "`, on "
     << CpuModel() << " (" << std::thread::hardware_concurrency() << " cores), " << a.threads << " runs in parallel; "
     << F(total_s / 60.0) << " min in all. Seeds 1–" << a.seeds << " replace the files' seeds; the directions of the marker's "
     << "sphere-centre errors follow the run's seed (no `mismatch.marker.seed`), so each run has another built marker. Errors are against the simulator's truth in the true H; "
     << "bias = median over the periods whose pose drove the thrusters of (estimate − truth), per run, then the median "
     << "(and the range) over runs. Rod offset: the rod tip's distance from the hole's axis in "
     << "the periods after docking (the 5 s hold; the hole leaves 27 mm; the paper's on/off sway law keeps cycling "
     << "there), per run median and max, then the median of the medians and the largest max over runs. RMS e_y / e_z: of the true error while docking, median over runs.\n\n"
     << "| scenario | docked | time to dock median / max [s] | rod offset from the hole axis, docked, median / max [mm] | "
        "RMS e_y / e_z docking [mm] | estimation error median / p95 (worst run) [mm] | "
        "bias x / y / z median (min…max) [mm] | bias yaw median [°] | collisions |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  auto range = [](const std::vector<double>& v) {
    if (v.empty()) return std::string("–");
    return F(Median(v)) + " (" + F(*std::min_element(v.begin(), v.end())) + "…" + F(Max(v)) + ")";
  };
  for (const auto& name : names) {
    std::vector<double> t, radial, radial_max, ry, rz, em, ep, bias[3], byaw;
    int ok = 0, collisions = 0;
    for (const Job* j : by[name]) {
      const auto& r = j->summary;
      ok += r.outcome == "docked";
      if (r.outcome == "docked") t.push_back(r.time_to_dock_s);
      collisions += r.collisions;
      em.push_back(1000 * r.est_position_error_median_m);
      ep.push_back(1000 * r.est_position_error_p95_m);
      const MismatchRunStats& st = j->mismatch;
      if (std::isfinite(st.docked_radial_median_mm)) {
        radial.push_back(st.docked_radial_median_mm);
        radial_max.push_back(st.docked_radial_max_mm);
      }
      const auto [y, z] = DockingRms(r);
      if (std::isfinite(y)) {
        ry.push_back(y);
        rz.push_back(z);
      }
      for (int k = 0; k < 3; ++k)
        if (std::isfinite(st.bias_mm[k])) bias[k].push_back(st.bias_mm[k]);
      if (std::isfinite(st.bias_yaw_deg)) byaw.push_back(st.bias_yaw_deg);
    }
    md << "| " << name << " | " << ok << "/" << by[name].size() << " | " << F(Median(t)) << " / " << F(Max(t)) << " | "
       << F(Median(radial)) << " / " << F(Max(radial_max)) << " | " << F(Median(ry)) << " / " << F(Median(rz)) << " | "
       << F(Median(em), 2) << " / " << F(Max(ep)) << " | " << range(bias[0]) << " / " << range(bias[1]) << " / "
       << range(bias[2]) << " | " << F(Median(byaw), 2) << " | " << collisions << " |\n";
  }
  // The sway loop against the yaw bias: a yaw bias turns part of the surge into a push across
  // the marker's axis, which the on/off sway law answers with its limit cycle.
  md << "\nRuns by the size of their yaw bias (the median over the periods whose pose drove the thrusters):\n\n"
     << "| scenario | \\|bias yaw\\| | runs | RMS e_y docking median / max [mm] | docking attempts max | time to dock max [s] |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& name : names) {
    for (const bool large : {false, true}) {
      std::vector<double> ry, att, t;
      for (const Job* j : by[name]) {
        const MismatchRunStats& st = j->mismatch;
        if ((std::abs(st.bias_yaw_deg) >= 0.2) != large) continue;
        const auto [y, z] = DockingRms(j->summary);
        if (std::isfinite(y)) ry.push_back(y);
        att.push_back(j->summary.docking_attempts);
        if (j->summary.outcome == "docked") t.push_back(j->summary.time_to_dock_s);
      }
      if (att.empty()) continue;
      md << "| " << name << " | " << (large ? "≥ 0.2°" : "< 0.2°") << " | " << att.size() << " | " << F(Median(ry)) << " / "
         << F(Max(ry)) << " | " << F(Max(att), 0) << " | " << F(Max(t)) << " |\n";
    }
  }
  md << "\nRaw runs: `" << a.out << "/<scenario>/seed_<n>/` (telemetry.csv, events.log, summary.json; plots for seed 1).\n";
  const fs::path doc(a.doc);
  fs::create_directories(doc.parent_path().empty() ? fs::path(".") : doc.parent_path());
  std::ofstream out(doc);
  if (!out) throw InputError(a.doc, "--doc", "cannot write");
  out << md.str();
  std::cout << "wrote " << a.doc << " (" << F(total_s / 60.0) << " min)\n";
  return 0;
}

// Text for a markdown table cell: a '|' (as in |e_x|) would end the cell.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// Runs grouped by KeyOf(scenario, paper_method).
using JobsByKey = std::map<std::string, std::vector<const Job*>>;

std::vector<const report::RunSummary*> SummariesOf(const std::vector<const Job*>& jobs) {
  std::vector<const report::RunSummary*> v;
  for (const Job* j : jobs) v.push_back(&j->summary);
  return v;
}

report::PooledEstimationError PooledOf(const std::vector<const Job*>& jobs) {
  std::vector<report::EstimationSamples> v;
  for (const Job* j : jobs) v.push_back(j->samples);
  return report::PoolEstimationError(v);
}

std::string Percent(double fraction) { return std::isfinite(fraction) ? F(100.0 * fraction, 2) + " %" : "–"; }

// "median a, p95 b, max c mm over N frames with a pose (R runs); no pose in M of T frames (x %)".
std::string ErrorCell(const report::PooledEstimationError& p) {
  return "median " + F(1000 * p.position_m.median, 2) + ", p95 " + F(1000 * p.position_m.p95, 2) + ", max " +
         F(1000 * p.position_m.max) + " mm over " + std::to_string(p.with_pose) + " frames with a pose (" +
         std::to_string(p.runs) + " runs); no pose in " + std::to_string(p.missed) + " of " + std::to_string(p.frames) +
         " frames (" + Percent(p.miss_rate) + ")";
}

// The outcomes other than docked with the abort causes, e.g. "2 timeout, 3 aborted (3:
// docking suspended 20 times)"; "" if all docked.
std::string OtherOutcomes(const report::DockingStats& d) {
  std::string out;
  for (const auto& [name, n] : d.outcomes) {
    if (name == "docked") continue;
    out += (out.empty() ? "" : ", ") + std::to_string(n) + " " + name;
    if (name != "aborted" || d.abort_causes.empty()) continue;
    std::string causes;
    for (const auto& [cause, m] : d.abort_causes) causes += (causes.empty() ? "" : "; ") + std::to_string(m) + ": " + cause;
    out += " (" + causes + ")";
  }
  return out;
}

// The regulation cell of the side-by-side table for one run.
std::string RegulationCell(const report::RegulationStats& r) {
  return "after " + F(kRegulationSettleS, 0) + " s: max abs error x " + F(1000 * r.max_abs[0]) + ", y " +
         F(1000 * r.max_abs[1]) + ", z " + F(1000 * r.max_abs[2]) + " mm, yaw " + F(r.max_abs[3] * 180 / M_PI, 2) +
         "°; fitness min " + F(r.fitness_min, 2) + ", mean " + F(r.fitness_mean, 2);
}

// The push cell of the side-by-side table: per pushed axis the worst of its pushes, every
// axis counted, then the pushed axis alone (the measure before every axis counted).
std::string PushCell(const JobsByKey& by, bool paper_method) {
  std::string all, alone;
  for (const char* s : {"regulate-push-x", "regulate-push-y", "regulate-push-z", "regulate-push-yaw"}) {
    const auto it = by.find(KeyOf(s, paper_method));
    if (it == by.end()) continue;
    const auto& ps = it->second.front()->summary.pushes;
    if (ps.empty()) continue;
    // The worst push: the latest every-axis recovery, one that never recovers counting as last.
    auto every_axis_s = [](const report::PushRecovery& p) { return p.all_recovered ? p.all_recovery_s : INFINITY; };
    const report::PushRecovery* worst = &ps.front();
    bool all_ok = true, alone_ok = true;
    double alone_s = 0.0;
    for (const auto& p : ps) {
      all_ok &= p.all_recovered;
      alone_ok &= p.recovered;
      alone_s = std::max(alone_s, p.recovery_s);
      if (every_axis_s(p) > every_axis_s(*worst)) worst = &p;
    }
    all += ps.front().axis + " push " + (all_ok ? F(worst->all_recovery_s) + " s" : std::string("NOT recovered")) +
           " (last: " + worst->last_axis + "); ";
    alone += ps.front().axis + " " + (alone_ok ? F(alone_s) + " s" : std::string("not recovered")) + ", ";
  }
  if (alone.size() >= 2) alone.resize(alone.size() - 2);
  return "every axis back within ±20 mm / ±2° for 2 s: " + all + "worst of 2 pushes each; the pushed axis alone: " + alone;
}

// One push of the regulation table.
std::string PushDetail(const report::PushRecovery& p) {
  const std::string peak = p.axis == "yaw" ? F(p.peak_error * 180 / M_PI) + "°" : F(1000 * p.peak_error) + " mm";
  return "t=" + F(p.start_s, 0) + " s: " + peak + "; every axis " +
         (p.all_recovered ? F(p.all_recovery_s) + " s" : std::string("not recovered")) + " (last: " + p.last_axis + "), " +
         p.axis + " alone " + (p.recovered ? F(p.recovery_s) + " s" : std::string("not recovered"));
}

int RunReport(const ReportArgs& a) {
  if (a.suite == "stress") return RunStressReport(a);
  if (a.suite == "mismatch") return RunMismatchReport(a);
  const auto t_start = std::chrono::steady_clock::now();
  Jobs jobs;
  const std::vector<std::string> starts = {"dock-front", "dock-left", "dock-right"};
  const std::vector<std::string> regulation = {"regulate", "regulate-push-x", "regulate-push-y", "regulate-push-z", "regulate-push-yaw"};
  const std::vector<std::string> disturbed = {"dock-front-current", "dock-front-bubbles", "dock-front-occluded",
                                              "dock-front-lighting", "dock-front-turbid", "dock-front-lost", "dock-front-drops",
                                              "dock-front-distractors"};
  // Ours and the paper's method alone on the same starts and seeds.
  for (bool paper : {false, true}) {
    for (const auto& s : starts)
      for (int k = 1; k <= a.seeds; ++k) AddJob(&jobs, a, s, k, paper);
    for (const auto& s : regulation) AddJob(&jobs, a, s, 1, paper);
  }
  for (const auto& s : disturbed)
    for (int k = 1; k <= a.disturbed_seeds; ++k) AddJob(&jobs, a, s, k);
  RunJobs(jobs, a);
  std::cerr << "comparing the RM-GA with the full search...\n";
  const FullSearchComparison fsc = CompareWithFullSearch(10);
  const double gens_refined = GenerationsPer33ms(true);
  const double gens_ga = GenerationsPer33ms(false);
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  JobsByKey by;
  for (const auto& j : jobs) by[KeyOf(j->scenario, j->paper_method)].push_back(j.get());
  auto all_starts = [&](bool paper) {
    std::vector<const Job*> v;
    for (const auto& s : starts) v.insert(v.end(), by[KeyOf(s, paper)].begin(), by[KeyOf(s, paper)].end());
    return v;
  };
  const sim::Scenario dock_front = sim::LoadScenario(a.scenarios + "/dock-front.yaml");

  // Copy the representative plots next to the document.
  const fs::path doc(a.doc);
  const fs::path fig_dir = doc.parent_path() / "results";
  fs::create_directories(fig_dir);
  auto copy_plot = [&](const std::string& scenario, const std::string& name, bool paper = false) {
    const fs::path src = fs::path(a.out) / KeyOf(scenario, paper) / "seed_1" / (name + ".png");
    const fs::path dst = fig_dir / ((paper ? "paper-method_" : "") + scenario + "_" + name + ".png");
    std::error_code ec;
    if (fs::exists(src)) fs::copy_file(src, dst, fs::copy_options::overwrite_existing, ec);
    return "results/" + dst.filename().string();
  };

  std::ostringstream md;
  md << "# Results: the paper's experiments in simulation\n\n"
     << "Written by `stereodock report` (`build/release/bin/stereodock report --seeds " << a.seeds
     << "`), " << Today() << ", code at `" << Revision() << "`, on " << CpuModel() << " (" << std::thread::hardware_concurrency()
     << " cores), " << a.threads << " runs in parallel, one core each; " << F(total_s / 60.0) << " min in all. "
     << "Every number below comes from that command; the raw runs (telemetry.csv, events.log, summary.json, plots) "
     << "are in `" << a.out << "/<scenario>/seed_<n>/`, those of the paper's method alone in `" << a.out
     << "/paper-method/<scenario>/seed_<n>/`.\n\n"
     << "The estimator sees only the rendered stereo images (render/scene_renderer.h, docs/rendering.md); "
     << "errors are against the simulator's truth. The paper's results are from a real ROV in a pool; ours are "
     << "from the simulated vehicle of docs/vehicle.md with the controller of docs/control.md. "
     << "The GA runs the paper's 9 generations of 60 per 33 ms frame in every run (`estimator.generations: 9`), "
     << "with one frame of latency.\n\n"
     << "**Ours** is the system as it ships, with every default on (the list of what that adds to the paper is at the end). "
     << "**The paper's method alone** is the same runs, same starts and seeds, with the estimator reduced to the paper's "
     << "RM-GA: no refinement (so no colour edges, no partial pose and no 0.85 rule for unconfirmed poses, which are parts of "
     << "it) and no motion prediction (`estimator.refine: false`, `estimator.motion_prediction: false`; "
     << "report/paper_method.h). Its colour masks, controller, state machine and vehicle are ours, so the two differ in the "
     << "pose estimate only.\n\n";

  // --- side-by-side table ----------------------------------------------------------------------
  const report::PooledEstimationError err_ours = PooledOf(all_starts(false));
  const report::PooledEstimationError err_paper = PooledOf(all_starts(true));
  const report::DockingStats dock_ours = report::SummarizeDocking(SummariesOf(all_starts(false)));
  const report::DockingStats dock_paper = report::SummarizeDocking(SummariesOf(all_starts(true)));
  const report::RegulationStats reg = by["regulate"].front()->regulation;
  const report::RegulationStats reg_paper = by[KeyOf("regulate", true)].front()->regulation;
  auto docked_cell = [&](bool paper) {
    const report::DockingStats d = report::SummarizeDocking(SummariesOf(all_starts(paper)));
    std::string c = std::to_string(d.docked) + "/" + std::to_string(d.runs) + " docked (";
    const char* names[] = {"front", "left", "right"};
    for (int i = 0; i < 3; ++i) {
      const report::DockingStats ds = report::SummarizeDocking(SummariesOf(by[KeyOf(starts[i], paper)]));
      c += std::string(i ? ", " : "") + names[i] + " " + std::to_string(ds.docked) + "/" + std::to_string(ds.runs);
    }
    c += ")";
    const std::string other = OtherOutcomes(d);
    if (!other.empty()) c += "; not docked: " + other;
    return c;
  };
  auto time_cell = [&](const report::DockingStats& d) {
    if (d.docked == 0) return std::string("– (none docked)");
    return "median " + F(d.time_to_dock_median_s) + " s, max " + F(d.time_to_dock_max_s) + " s from the first detection (" +
           std::to_string(d.docked) + " docked runs)";
  };
  auto docking_error_cell = [&](const report::DockingStats& d) {
    if (d.runs_reaching_docking == 0) return std::string("– (never in the docking state)");
    return "RMS e_y / e_z in the docking state " + F(1000 * d.rms_y_docking_median_m) + " / " +
           F(1000 * d.rms_z_docking_median_m) + " mm (median over the " + std::to_string(d.runs_reaching_docking) +
           " runs that reached it); " + std::to_string(d.collisions) + " collisions";
  };
  md << "## Side by side with the paper's results\n\n"
     << "| experiment | paper | ours (simulation) | the paper's method alone (simulation) |\n|---|---|---|---|\n"
     << "| RM-GA pose vs full search (Fig. 31) | max difference 5 mm (y–z) | refined estimate within "
     << F(fsc.max_3d_refined_mm) << " mm of the full search's best in 3D | GA's best within " << F(fsc.max_yz_mm)
     << " mm of the full search's in y–z, " << F(fsc.max_3d_ga_mm) << " mm in 3D (9 generations, 30 frames, " << fsc.poses
     << " pool-scene frames) |\n"
     << "| pose estimation error (Fig. 16) | < 5 mm | " << ErrorCell(err_ours) << " | " << ErrorCell(err_paper) << " |\n"
     << "| regulating without disturbance (Fig. 17) | within ±20 mm; fitness kept high | " << RegulationCell(reg) << " | "
     << RegulationCell(reg_paper) << " |\n"
     << "| regulating with pushes (Figs. 19–22) | restored within a few to several tens of seconds | " << PushCell(by, false)
     << " | " << PushCell(by, true) << " |\n"
     << "| docking from front, left, right (Figs. 23–30) | docked from all three | " << docked_cell(false) << " | "
     << docked_cell(true) << " |\n"
     << "| docking time by visual servoing | under 80 s (compared work: 99 s) | " << time_cell(dock_ours) << " | "
     << time_cell(dock_paper) << " |\n"
     << "| errors while docking (Figs. 25, 28–30) | plotted, no figure given; docking needs \\|e_y\\|, \\|e_z\\| ≤ 20 mm | "
     << docking_error_cell(dock_ours) << " | " << docking_error_cell(dock_paper) << " |\n"
     << "| real-time rate | 9 generations × 60 per 33 ms on an i7-3770 | " << F(gens_refined, 0)
     << " generations × 60 per 33 ms with the refinement in the same 33 ms, one core of this machine | " << F(gens_ga, 0)
     << " generations × 60 per 33 ms, one core (" << F(gens_ga / 9.0) << "× the paper's 9) |\n\n"
     << "**Estimation error and misses** (the pose estimation row, and the columns of the docking tables below) are pooled "
        "over frames, per experiment: the frames are the control periods of all its runs in which the vehicle was servoing, "
        "docking or docked (states entered only after the first detection, in which it acts on the poses) and whose frame "
        "reached the estimator (frame guard verdict `fresh`: a dropped or frozen frame is the camera's miss, not the "
        "estimator's). The error is |p_est − p_true| (3-D, in H) over those frames that reported a pose (detected, finite), "
        "all runs together: median, nearest-rank p95 and maximum; *no pose* is the fraction of the frames that reported none "
        "(report/pooled_error.h).\n\n";

  // --- per-axis estimation error ---------------------------------------------------------------
  md << "### Estimation error per axis (the three starts pooled)\n\n"
     << "| estimator | frames with a pose | no pose | \\|x\\| median / p95 / max [mm] | \\|y\\| median / p95 / max [mm] | "
        "\\|z\\| median / p95 / max [mm] | \\|yaw\\| median / p95 / max [deg] |\n|---|---|---|---|---|---|---|\n";
  for (bool paper : {false, true}) {
    const report::PooledEstimationError& p = paper ? err_paper : err_ours;
    md << "| " << (paper ? "the paper's method alone" : "ours") << " | " << p.with_pose << " | " << Percent(p.miss_rate);
    for (int ax = 0; ax < 4; ++ax) {
      const double k = ax == 3 ? 180.0 / M_PI : 1000.0;
      const int digits = ax == 3 ? 3 : 2;
      md << " | " << F(k * p.axis[ax].median, digits) << " / " << F(k * p.axis[ax].p95, digits) << " / "
         << F(k * p.axis[ax].max, ax == 3 ? 2 : 1);
    }
    md << " |\n";
  }
  md << "\nx is along the line of sight (depth), y across, z down, in H.\n\n";

  // --- docking ---------------------------------------------------------------------------------
  md << "## Docking from the paper's three starts (" << a.seeds << " seeds each)\n\n"
     << "| start | estimator | docked | time to dock median / max [s] | RMS e_y / e_z while docking [mm] | collisions | "
        "docking attempts (mean) | estimation error median / p95 / max [mm] | no pose |\n|---|---|---|---|---|---|---|---|---|\n";
  std::string not_docked;
  for (const auto& s : starts) {
    for (bool paper : {false, true}) {
      const auto& runs = by[KeyOf(s, paper)];
      const report::DockingStats d = report::SummarizeDocking(SummariesOf(runs));
      const report::PooledEstimationError e = PooledOf(runs);
      md << "| " << s << " | " << (paper ? "paper's alone" : "ours") << " | " << d.docked << "/" << d.runs << " | "
         << F(d.time_to_dock_median_s) << " / " << F(d.time_to_dock_max_s) << " | " << F(1000 * d.rms_y_docking_median_m)
         << " / " << F(1000 * d.rms_z_docking_median_m) << " | " << d.collisions << " | " << F(d.docking_attempts_mean)
         << " | " << F(1000 * e.position_m.median, 2) << " / " << F(1000 * e.position_m.p95, 2) << " / "
         << F(1000 * e.position_m.max) << " | " << Percent(e.miss_rate) << " |\n";
      const std::string other = OtherOutcomes(d);
      if (!other.empty())
        not_docked += "- " + s + (paper ? ", the paper's method alone" : ", ours") + ", " +
                      std::to_string(d.runs - d.docked) + " of " + std::to_string(d.runs) + ": " + other + "\n";
    }
  }
  md << "\n";
  if (!not_docked.empty())
    md << "Runs that did not dock (outcomes and abort causes as in docs/docking.md; each run's events.log has the "
          "transitions):\n\n" << not_docked << "\n";
  if (dock_paper.docked < dock_paper.runs) {
    // The paper's method alone does not dock every run: say how its estimates differ from ours.
    md << "**The paper's method alone docked " << dock_paper.docked << " of " << dock_paper.runs << " runs** (ours "
       << dock_ours.docked << " of " << dock_ours.runs << "). Over its frames with a pose while servoing, docking or docked, its "
       << "yaw error has a median of " << F(err_paper.axis[3].median * 180 / M_PI) << "° (p95 "
       << F(err_paper.axis[3].p95 * 180 / M_PI) << "°; ours " << F(err_ours.axis[3].median * 180 / M_PI, 2) << "° and "
       << F(err_ours.axis[3].p95 * 180 / M_PI, 2) << "°), its depth error a p95 of " << F(1000 * err_paper.axis[0].p95)
       << " mm (ours " << F(1000 * err_ours.axis[0].p95, 2) << " mm), and " << Percent(err_paper.miss_rate)
       << " of its frames gave no pose (ours " << Percent(err_ours.miss_rate) << "); the controller acts on every fresh pose, "
       << "and docking was started " << F(dock_paper.docking_attempts_mean) << " times per run on average (ours "
       << F(dock_ours.docking_attempts_mean) << "). Its seed-1 run from the front is plotted below.\n\n";
  }
  md << "Start poses (camera frame H in the pool frame W; the marker is at (1.25, 0, 0.35) m): front (−0.15, 0, 0.42) m, yaw 0°; "
        "left (−0.10, −0.35, 0.42) m, yaw 12°; right (−0.10, 0.35, 0.42) m, yaw −12° (scenarios/dock-*.yaml).\n\n";
  for (const auto& s : starts) {
    md << "### " << s << " (seed 1)\n\n![fitness](" << copy_plot(s, "fitness") << ")\n![position](" << copy_plot(s, "position")
       << ")\n![thrust](" << copy_plot(s, "thrust") << ")\n![trajectory xy](" << copy_plot(s, "trajectory_xy")
       << ") ![trajectory xz](" << copy_plot(s, "trajectory_xz") << ")\n\n";
  }
  md << "### dock-front with the paper's method alone (seed 1)\n\n![fitness](" << copy_plot("dock-front", "fitness", true)
     << ")\n![position](" << copy_plot("dock-front", "position", true) << ")\n\n";

  // --- regulation ------------------------------------------------------------------------------
  md << "## Regulation (paper §6.3–6.4)\n\n| scenario | estimator | RMS x / y / z [mm] | max x / y / z [mm] | RMS / max yaw [deg] | "
        "pushes: peak error on the pushed axis; recovery of every axis (the last to settle); the pushed axis alone |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& s : regulation) {
    for (bool paper : {false, true}) {
      const Job* j = by[KeyOf(s, paper)].front();
      const report::RegulationStats& r = j->regulation;
      md << "| " << s << " | " << (paper ? "paper's alone" : "ours") << " | " << F(1000 * r.rms[0]) << " / " << F(1000 * r.rms[1])
         << " / " << F(1000 * r.rms[2]) << " | " << F(1000 * r.max_abs[0]) << " / " << F(1000 * r.max_abs[1]) << " / "
         << F(1000 * r.max_abs[2]) << " | " << F(r.rms[3] * 180 / M_PI, 2) << " / " << F(r.max_abs[3] * 180 / M_PI, 2) << " | ";
      std::string pushes;
      for (const auto& p : j->summary.pushes) pushes += (pushes.empty() ? "" : "; ") + PushDetail(p);
      md << pushes << " |\n";
    }
  }
  md << "\nRegulation statistics are over t ≥ " << F(kRegulationSettleS, 0)
     << " s (after settling); for the push scenarios they include the pushes. "
        "Recovery: from the push's start until the errors stay inside the band for 2 s, counted from the push's end "
        "and searched up to the next push. *Every axis*: x, y and z within ±20 mm and yaw within ±2°, all at once (a yaw "
        "push swings the marker sideways in H, so the y error is what takes longest there); *the last to settle* is the axis "
        "that settles last on its own; *alone*: the pushed axis only. "
        "The sway loop's limit cycle reaches about ±20 mm without any push (the first row), so the every-axis recovery waits "
        "for a quiet stretch of that cycle.\n\n";
  for (const auto& s : regulation)
    md << "![" << s << " errors](" << copy_plot(s, "errors") << ")\n";
  md << "\n";

  // --- disturbed dockings ----------------------------------------------------------------------
  md << "## Docking under disturbances (beyond the paper, " << a.disturbed_seeds << " seeds each, ours only)\n\n"
     << "| scenario | docked | time to dock median / max [s] | lost-marker time median [s] | estimation error median / p95 / max [mm] | no pose |\n|---|---|---|---|---|---|\n";
  for (const auto& s : disturbed) {
    const report::DockingStats d = report::SummarizeDocking(SummariesOf(by[s]));
    const report::PooledEstimationError e = PooledOf(by[s]);
    md << "| " << s << " | " << d.docked << "/" << d.runs << " | " << F(d.time_to_dock_median_s) << " / " << F(d.time_to_dock_max_s)
       << " | " << F(d.lost_marker_median_s) << " | " << F(1000 * e.position_m.median, 2) << " / " << F(1000 * e.position_m.p95, 2)
       << " / " << F(1000 * e.position_m.max) << " | " << Percent(e.miss_rate) << " |\n";
  }
  md << "\n";

  // --- RM-GA vs full search --------------------------------------------------------------------
  md << "## RM-GA against the full search (paper §6.6, Fig. 31)\n\n"
     << fsc.poses << " pool-scene stereo frames at random poses around the servoing pose (x 0.45–0.75 m, |y| ≤ 0.08 m, "
     << "z −0.117…−0.017 m, |yaw| ≤ 4.6°, level), each fed as 30 still frames to the 4-DoF RM-GA with 9 generations per "
     << "frame; the full search scans the same 4-DoF box on a 41×41×21×11 grid, then four finer grids around its best. "
     << "Largest difference between the GA's best and the full search's best: " << F(fsc.max_yz_mm) << " mm in the y–z plane "
     << "(the paper's measure), " << F(fsc.max_3d_ga_mm) << " mm in 3D. Against the truth: GA alone median "
     << F(Median(fsc.ga_truth_mm)) << " mm (max " << F(Max(fsc.ga_truth_mm)) << "), with refinement median "
     << F(Median(fsc.refined_truth_mm), 2) << " mm (max " << F(Max(fsc.refined_truth_mm), 2) << "). "
     << "`stereodock landscape` draws the y–z landscape with the population (Fig. 31 d–f).\n\n";

  // --- differences -----------------------------------------------------------------------------
  md << "## Where ours differs from the paper, and why\n\n"
     << "- **A simulated vehicle, not the Kowa ROV.** The paper gives no hydrodynamic data. Our default vehicle "
        "(docs/vehicle.md) has the BlueROV2-scaled masses with the damping of a boxy tethered frame; with the "
        "BlueROV2-scaled damping alone, the paper's P laws do not settle in simulation (docs/control.md). Its thrusters "
        "lag by 0.15 s and saturate 0.3 V before 0 and 5 V; every command acts one frame (33 ms) after its image.\n"
     << "- **Gains and the sway on-level are ours.** The paper gives no gains. Its on/off sway law (eq. 2) is kept, but "
        "its full 0 V / 5 V (4.9 N) levels limit-cycle beyond ±20 mm in simulation; the on-level is "
     << F(dock_front.controller.sway_on_offset_v) << " V past neutral before dead-band compensation (≈ 1.8 N). The retries "
        "after leaving the tolerance, visible as several docking attempts, come from that limit cycle.";
  if (reg.max_abs[1] > 0.020)
    md << " Even so, the cycle in y reaches " << F(1000 * reg.max_abs[1]) << " mm at its peak while regulating (RMS "
       << F(1000 * reg.rms[1]) << " mm): " << F(1000 * (reg.max_abs[1] - 0.020)) << " mm past the paper's ±20 mm. "
       << "The damped sway law (`controller.sway_law: pd`, docs/control.md) holds it within 10 mm; the default "
          "stays the paper's law.";
  md << "\n"
     << "- **Time to dock** counts from the first detection to the docked state; the paper's 80 s is its whole visual-servoing "
        "phase on a real vehicle with a tether in the pool.\n"
     << "- **The fitness** samples the exact elliptical silhouette of each sphere (docs/fitness.md §2); the paper "
        "does not say how it projects its spheres.\n\n"
     << "Every addition of ours to the paper's system, and whether the shipped docking scenarios (all at the defaults; "
        "read from `scenarios/dock-front.yaml` as loaded, report/paper_differences.h) have it on. The paper's method alone "
        "above switches off the estimation items (refinement with its colour edges, partial pose and 0.85 rule; motion "
        "prediction) and keeps the rest.\n\n"
     << "| area | addition | on by default | the paper | where |\n|---|---|---|---|---|\n";
  for (const auto& add : report::AdditionsToThePaper(dock_front))
    md << "| " << add.area << " | " << Cell(add.name) << " | " << (add.on ? "**on**" : "off") << " | " << Cell(add.paper)
       << " | " << Cell(add.where) << " |\n";

  fs::create_directories(doc.parent_path().empty() ? fs::path(".") : doc.parent_path());
  std::ofstream out(doc);
  if (!out) throw InputError(a.doc, "--doc", "cannot write");
  out << md.str();
  std::cout << "wrote " << a.doc << " and " << fig_dir.string() << "/ (" << F(total_s / 60.0) << " min)\n";
  return 0;
}

// A suite file (report/suite_run.h, docs/suites.md): its runs under OUT/runs/, OUT/NAME.csv
// (one row per run) and OUT/NAME.md (one row per cell, also printed; and written to --doc
// when given). `seeds_given`: --seeds was on the command line; `out_given`: --out was.
int RunSuiteFile(const ReportArgs& a, bool seeds_given, bool out_given, bool doc_given) {
  const report::SuiteConfig config = report::LoadSuite(a.suite, a.scenarios);
  report::SuiteOptions o;
  o.seeds = seeds_given ? a.seeds : 0;
  o.overrides = io::ParseYamlOverrides(a.sets);
  o.threads = a.threads;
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
  report::SuiteDocInfo info;
  info.suite_path = a.suite;
  info.sets = a.sets;
  info.revision = SourceRevision();
  // The command without the options that change nothing in the files (--out, --threads, --no-plots).
  info.command = "stereodock report --suite " + a.suite + (seeds_given ? " --seeds " + std::to_string(a.seeds) : "") +
                 SetArguments(a.sets);
  const std::string md = report::FormatSuiteMarkdown(config, plan, runs, info);
  io::WriteFileBytes((out / (config.name + ".csv")).string(), report::FormatSuiteCsv(config, plan, runs), "--out");
  io::WriteFileBytes((out / (config.name + ".md")).string(), md, "--out");
  if (doc_given) io::WriteFileBytes(a.doc, md, "--doc");
  std::cout << md;
  std::cerr << "wrote " << (out / (config.name + ".md")).string() << " and " << config.name << ".csv (" << plan.runs
            << " runs, " << F(wall_s / 60.0) << " min)\n";
  return 0;
}

// One step of `report --all`: a report or a suite that makes figures of docs/.
struct AllStep {
  std::string name;    ///< "paper", "stress", "mismatch", "suite NAME"
  std::string writes;  ///< the document it writes
  std::string feeds;   ///< the pages of docs/ whose figures come from it
  std::function<int()> run;
};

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
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(STEREODOCK_SOURCE_DIR) / "suites"))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    ReportArgs s = a;
    s.suite = f.string();
    const report::SuiteConfig config = report::LoadSuite(s.suite, a.scenarios);
    s.out = a.out + "/suites/" + config.name;
    std::string feeds;
    for (const auto& d : config.docs) feeds += (feeds.empty() ? "" : ", ") + d;
    steps.push_back({"suite " + config.name, s.out + "/" + config.name + ".md", feeds,
                     [s, seeds_given] { return RunSuiteFile(s, seeds_given, true, false); }});
  }
  return steps;
}

// `report --all`: every step of AllSteps, each one's time printed, then the total; with
// `list`, only what it would run.
int RunAll(const ReportArgs& a, bool list, bool seeds_given) {
  const std::vector<AllStep> steps = AllSteps(a, seeds_given);
  if (list) {
    std::cout << "stereodock report --all runs, in this order (code at " << SourceRevision() << "):\n";
    for (std::size_t i = 0; i < steps.size(); ++i)
      std::cout << "  " << i + 1 << ". " << steps[i].name << ": writes " << steps[i].writes << " (figures of "
                << steps[i].feeds << ")\n";
    std::cout << "Not run by --all yet: the sweeps of docs/robustness.md (stereodock sweep sweeps/*.yaml), the "
                 "validation tables (stereodock validate, docs/validation.md), the benchmarks (docs/benchmarks.md), "
                 "the landscapes (stereodock landscape).\n";
    return 0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::string times;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto t = std::chrono::steady_clock::now();
    std::cerr << "=== [" << i + 1 << "/" << steps.size() << "] " << steps[i].name << "\n";
    const int rc = steps[i].run();
    const double min = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count() / 60.0;
    times += "  " + steps[i].name + ": " + F(min) + " min, " + steps[i].writes + "\n";
    if (rc != 0) return rc;
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60.0;
  std::cout << "stereodock report --all (code at " << SourceRevision() << ", " << a.threads << " runs in parallel):\n"
            << times << "  in all: " << F(total) << " min\n";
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
  sub->add_option("--doc-dir", args->doc_dir, "with --all: the directory for results.md and stress.md")
      ->capture_default_str();
  auto merge = std::make_shared<std::vector<std::string>>();
  auto no_plots = std::make_shared<bool>(false);
  sub->add_option("--merge", *merge,
                  "merge the shard directories of a sweep (`stereodock sweep FILE --shard K/N --out DIR`) into "
                  "--out: the files of the whole sweep (docs/campaigns.md)")
      ->expected(1, -1);
  sub->add_flag("--no-plots", *no_plots, "with --merge or a suite file: skip the matplotlib plots");
  return {sub, [args, sub, merge, no_plots, all, list] {
            if (sub->count("--merge")) {
              if (!sub->count("--out")) throw InputError("--merge", "--out", "must be given: the directory for the merged files");
              return RunMerge(*merge, args->out, !*no_plots);
            }
            ReportArgs a = *args;
            a.no_plots = *no_plots;
            if (*all) {
              if (!sub->count("--out")) a.out = "out/all";
              if (sub->count("--suite") || sub->count("--doc") || !a.sets.empty())
                throw InputError("--all", "--all", "runs every report and suite: not with --suite, --doc or --set");
              return RunAll(a, *list, sub->count("--seeds") > 0);
            }
            if (*list) throw InputError("--list", "--list", "only with --all");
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
