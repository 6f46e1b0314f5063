// `stereodock report`: runs the paper's experiments (SPEC §9) in simulation and writes
// docs/results.md with a side-by-side table against the paper, plus the plots of one
// representative run of each experiment. Runs are independent and spread over threads.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/plot_script.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/scenario_io.h"
#include "stereodock/optim/full_search.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/report/run_summary.h"
#include "stereodock/sim/closed_loop.h"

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
  std::string suite = "paper";  ///< paper (docs/results.md) or stress (docs/stress.md)
  int stress_seeds = 20;
};

struct Job {
  std::string scenario;
  std::uint64_t seed = 1;
  fs::path dir;
  bool plots = false;
  report::RunSummary summary;
  std::vector<sim::TelemetryRow> rows;
};

void RunJob(Job* job, const std::string& scenarios_dir) {
  sim::Scenario s = io::LoadScenario(scenarios_dir + "/" + job->scenario + ".yaml");
  s.seed = job->seed;
  s.disturbances.current.seed = s.seed * 7919 + 1;
  fs::create_directories(job->dir);
  sim::ClosedLoop loop(s, geometry::StereoRig::Default());
  std::ofstream csv(job->dir / "telemetry.csv");
  csv << sim::CsvHeader() << '\n';
  const auto t0 = std::chrono::steady_clock::now();
  while (!loop.Finished()) {
    job->rows.push_back(loop.Step());
    csv << sim::FormatCsvRow(job->rows.back()) << '\n';
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  csv.close();
  std::ofstream ev(job->dir / "events.log");
  for (const auto& e : loop.events()) ev << std::fixed << std::setprecision(3) << e.t_s << "  " << e.kind << ": " << e.text << '\n';
  job->summary = report::Summarize(s, job->rows, loop.events(), loop.outcome(),
                                   loop.state_machine().first_detection_time_s(), wall);
  std::ofstream(job->dir / "summary.json") << report::ToJson(job->summary).dump(2) << '\n';
  if (job->plots) RunPlotScript("plot_run.py", {job->dir.string(), "--title", s.name});
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
double Max(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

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

// Regulation statistics after settling (t >= settle): max |e| per axis and min fitness.
struct RegStats {
  double rms[4] = {0, 0, 0, 0}, max[4] = {0, 0, 0, 0}, min_f = 1.0, mean_f = 0.0;
};
RegStats Regulation(const std::vector<sim::TelemetryRow>& rows, double settle) {
  RegStats r;
  int n = 0;
  for (const auto& row : rows) {
    if (row.t_s < settle) continue;
    const double e[4] = {row.true_error.x_m, row.true_error.y_m, row.true_error.z_m, row.true_error.yaw_rad};
    for (int a = 0; a < 4; ++a) {
      r.rms[a] += e[a] * e[a];
      r.max[a] = std::max(r.max[a], std::abs(e[a]));
    }
    r.min_f = std::min(r.min_f, row.fitness);
    r.mean_f += row.fitness;
    ++n;
  }
  for (double& v : r.rms) v = std::sqrt(v / std::max(1, n));
  r.mean_f /= std::max(1, n);
  return r;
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

// Generations of 60 that fit in one 33 ms frame, on a pool-scene frame, one core.
double GenerationsPer33ms() {
  const auto rig = geometry::StereoRig::Default();
  const world::World w = world::DefaultWorld();
  const render::SceneRenderer renderer(rig, w, render::SceneRenderOptions{});
  const auto im = renderer.Render(renderer.VehiclePoseFor(geometry::MakeIsometry(geometry::Mat3::Identity(), geometry::Vec3(0.6, 0, -0.067))), {});
  estimation::EstimatorOptions o;
  o.refine_enabled = false;
  estimation::PoseEstimator est(rig, w.marker, o, 1);
  std::vector<int> g;
  for (int f = 0; f < 60; ++f) g.push_back(est.ProcessFrame(im.image[0], im.image[1], estimation::FrameBudget::Seconds(0.033)).generations);
  g.erase(g.begin(), g.begin() + 10);
  std::vector<double> d(g.begin(), g.end());
  return Median(d);
}

}  // namespace

using Jobs = std::vector<std::unique_ptr<Job>>;

void AddJob(Jobs* jobs, const ReportArgs& a, const std::string& scenario, std::uint64_t seed) {
  auto j = std::make_unique<Job>();
  j->scenario = scenario;
  j->seed = seed;
  j->dir = fs::path(a.out) / scenario / ("seed_" + std::to_string(seed));
  j->plots = seed == 1;
  jobs->push_back(std::move(j));
}

// Checks every scenario before anything runs, then runs the jobs on a.threads threads.
void RunJobs(const Jobs& jobs, const ReportArgs& a) {
  for (const auto& j : jobs) io::LoadScenario(a.scenarios + "/" + j->scenario + ".yaml");
  std::atomic<std::size_t> next{0};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      RunJob(jobs[i].get(), a.scenarios);
      std::lock_guard<std::mutex> lock(print);
      std::cerr << "[" << i + 1 << "/" << jobs.size() << "] " << jobs[i]->scenario << " seed " << jobs[i]->seed << ": "
                << jobs[i]->summary.outcome << "\n";
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, a.threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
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
    const sim::Scenario sc = io::LoadScenario(a.scenarios + "/" + name + ".yaml");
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

// Per run of the mismatch suite: the estimation error per axis against the truth (signed,
// in the true H) while the pose drove the thrusters, and where the rod ended up.
struct MismatchRunStats {
  double bias_mm[3] = {NAN, NAN, NAN};  ///< median of est - true, x y z
  double bias_yaw_deg = NAN;
  /// Rod tip from the hole axis while docked (the hold after docking): median and max, mm.
  double docked_radial_median_mm = NAN, docked_radial_max_mm = NAN;
};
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
  for (int k = 0; k < 3; ++k) st.bias_mm[k] = Median(d[k]);
  st.bias_yaw_deg = Median(yaw);
  std::vector<double> radial;
  for (const auto& r : rows)
    if (r.state == docking::DockingState::kDocked) radial.push_back(1000 * r.rod.radial_m);
  st.docked_radial_median_mm = Median(radial);
  st.docked_radial_max_mm = Max(radial);
  return st;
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
      const MismatchRunStats st = MismatchStats(j->rows);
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
        const MismatchRunStats st = MismatchStats(j->rows);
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

int RunReport(const ReportArgs& a) {
  if (a.suite == "stress") return RunStressReport(a);
  if (a.suite == "mismatch") return RunMismatchReport(a);
  const auto t_start = std::chrono::steady_clock::now();
  Jobs jobs;
  auto add = [&](const std::string& scenario, std::uint64_t seed) { AddJob(&jobs, a, scenario, seed); };
  const std::vector<std::string> starts = {"dock-front", "dock-left", "dock-right"};
  const std::vector<std::string> regulation = {"regulate", "regulate-push-x", "regulate-push-y", "regulate-push-z", "regulate-push-yaw"};
  const std::vector<std::string> disturbed = {"dock-front-current", "dock-front-bubbles", "dock-front-occluded",
                                              "dock-front-lighting", "dock-front-turbid", "dock-front-lost", "dock-front-drops",
                                              "dock-front-distractors"};
  for (const auto& s : starts)
    for (int k = 1; k <= a.seeds; ++k) add(s, k);
  for (const auto& s : regulation) add(s, 1);
  for (const auto& s : disturbed)
    for (int k = 1; k <= a.disturbed_seeds; ++k) add(s, k);
  RunJobs(jobs, a);
  std::cerr << "comparing the RM-GA with the full search...\n";
  const FullSearchComparison fsc = CompareWithFullSearch(10);
  const double gens = GenerationsPer33ms();
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  std::map<std::string, std::vector<const Job*>> by;
  for (const auto& j : jobs) by[j->scenario].push_back(j.get());

  // Copy the representative plots next to the document.
  const fs::path doc(a.doc);
  const fs::path fig_dir = doc.parent_path() / "results";
  fs::create_directories(fig_dir);
  auto copy_plot = [&](const std::string& scenario, const std::string& name) {
    const fs::path src = fs::path(a.out) / scenario / "seed_1" / (name + ".png");
    const fs::path dst = fig_dir / (scenario + "_" + name + ".png");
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
     << "are in `" << a.out << "/<scenario>/seed_<n>/`.\n\n"
     << "The estimator sees only the rendered stereo images (render/scene_renderer.h, docs/rendering.md); "
     << "errors are against the simulator's truth. The paper's results are from a real ROV in a pool; ours are "
     << "from the simulated vehicle of docs/vehicle.md with the controller of docs/control.md. "
     << "The GA runs the paper's 9 generations of 60 per 33 ms frame in every run (`estimator.generations: 9`), "
     << "with one frame of latency.\n\n";

  // --- side-by-side table ----------------------------------------------------------------------
  std::vector<double> dock_t, dock_y, dock_z;
  int docked = 0, total = 0;
  std::map<std::string, std::pair<int, int>> per_start;
  std::vector<double> est_median, est_p95, est_max;
  for (const auto& s : starts) {
    for (const Job* j : by[s]) {
      ++total;
      const bool ok = j->summary.outcome == "docked";
      docked += ok;
      per_start[s].first += ok;
      per_start[s].second += 1;
      if (ok) dock_t.push_back(j->summary.time_to_dock_s);
      const auto [ry, rz] = DockingRms(j->summary);
      if (std::isfinite(ry)) {
        dock_y.push_back(ry);
        dock_z.push_back(rz);
      }
      est_median.push_back(1000 * j->summary.est_position_error_median_m);
      est_p95.push_back(1000 * j->summary.est_position_error_p95_m);
      est_max.push_back(1000 * j->summary.est_position_error_max_m);
    }
  }
  const RegStats reg = Regulation(by["regulate"].front()->rows, 15.0);
  md << "## Side by side (SPEC §9)\n\n"
     << "| experiment | paper | ours (simulation) |\n|---|---|---|\n"
     << "| RM-GA pose vs full search (Fig. 31) | max difference 5 mm (y–z) | max " << F(fsc.max_yz_mm) << " mm in y–z, "
     << F(fsc.max_3d_ga_mm) << " mm in 3D (GA alone, 9 generations, 30 frames, " << fsc.poses
     << " pool-scene frames); refined estimate within " << F(fsc.max_3d_refined_mm) << " mm of the full search |\n"
     << "| pose estimation error (Fig. 16) | < 5 mm | while docking (" << total << " runs): median " << F(Median(est_median), 2)
     << " mm, p95 " << F(Median(est_p95), 2) << " mm (median over runs), worst frame " << F(Max(est_max)) << " mm |\n"
     << "| regulating without disturbance (Fig. 17) | within ±20 mm; fitness kept high | after 15 s: max abs error x "
     << F(1000 * reg.max[0]) << ", y " << F(1000 * reg.max[1]) << ", z " << F(1000 * reg.max[2]) << " mm, yaw "
     << F(reg.max[3] * 180 / M_PI, 2) << "°; fitness min " << F(reg.min_f, 2) << ", mean " << F(reg.mean_f, 2) << " |\n";
  md << "| regulating with pushes (Figs. 19–22) | restored within a few to several tens of seconds | ";
  for (const auto& s : {"regulate-push-x", "regulate-push-y", "regulate-push-z", "regulate-push-yaw"}) {
    const auto& ps = by[s].front()->summary.pushes;
    std::vector<double> rec;
    bool all = true;
    for (const auto& p : ps) {
      all &= p.recovered;
      rec.push_back(p.recovery_s);
    }
    md << ps.front().axis << ": " << (all ? F(Max(rec)) + " s" : std::string("NOT recovered")) << "; ";
  }
  md << "(worst of 2 pushes each) |\n"
     << "| docking from front, left, right (Figs. 23–30) | docked from all three | " << docked << "/" << total
     << " docked (front " << per_start["dock-front"].first << "/" << per_start["dock-front"].second << ", left "
     << per_start["dock-left"].first << "/" << per_start["dock-left"].second << ", right " << per_start["dock-right"].first
     << "/" << per_start["dock-right"].second << ") |\n"
     << "| docking time by visual servoing | under 80 s (compared work: 99 s) | median " << F(Median(dock_t))
     << " s, max " << F(Max(dock_t)) << " s from the first detection |\n"
     << "| real-time rate | 9 generations × 60 per 33 ms on an i7-3770 | " << F(gens, 0)
     << " generations × 60 per 33 ms on one core of this machine (" << F(gens / 9.0) << "× the paper's 9; refinement off) |\n\n";

  // --- docking ---------------------------------------------------------------------------------
  md << "## Docking from the paper's three starts (" << a.seeds << " seeds each)\n\n"
     << "| start | docked | time to dock median / max [s] | RMS e_y / e_z while docking [mm] | collisions | docking attempts (mean) |\n|---|---|---|---|---|---|\n";
  for (const auto& s : starts) {
    std::vector<double> t, ry, rz, att;
    int ok = 0, col = 0;
    for (const Job* j : by[s]) {
      ok += j->summary.outcome == "docked";
      if (j->summary.outcome == "docked") t.push_back(j->summary.time_to_dock_s);
      const auto [y, z] = DockingRms(j->summary);
      if (std::isfinite(y)) {
        ry.push_back(y);
        rz.push_back(z);
      }
      col += j->summary.collisions;
      att.push_back(j->summary.docking_attempts);
    }
    double mean_att = 0;
    for (double v : att) mean_att += v / att.size();
    md << "| " << s << " | " << ok << "/" << by[s].size() << " | " << F(Median(t)) << " / " << F(Max(t)) << " | "
       << F(Median(ry)) << " / " << F(Median(rz)) << " | " << col << " | " << F(mean_att) << " |\n";
  }
  md << "\nStart poses (camera frame H in the pool frame W; the marker is at (1.25, 0, 0.35) m): front (−0.15, 0, 0.42) m, yaw 0°; "
        "left (−0.10, −0.35, 0.42) m, yaw 12°; right (−0.10, 0.35, 0.42) m, yaw −12° (scenarios/dock-*.yaml).\n\n";
  for (const auto& s : starts) {
    md << "### " << s << " (seed 1)\n\n![fitness](" << copy_plot(s, "fitness") << ")\n![position](" << copy_plot(s, "position")
       << ")\n![thrust](" << copy_plot(s, "thrust") << ")\n![trajectory xy](" << copy_plot(s, "trajectory_xy")
       << ") ![trajectory xz](" << copy_plot(s, "trajectory_xz") << ")\n\n";
  }

  // --- regulation ------------------------------------------------------------------------------
  md << "## Regulation (paper §6.3–6.4)\n\n| scenario | RMS x / y / z [mm] | max x / y / z [mm] | RMS / max yaw [deg] | pushes: peak error, recovery |\n|---|---|---|---|---|\n";
  for (const auto& s : regulation) {
    const Job* j = by[s].front();
    const RegStats r = Regulation(j->rows, 15.0);
    md << "| " << s << " | " << F(1000 * r.rms[0]) << " / " << F(1000 * r.rms[1]) << " / " << F(1000 * r.rms[2]) << " | "
       << F(1000 * r.max[0]) << " / " << F(1000 * r.max[1]) << " / " << F(1000 * r.max[2]) << " | " << F(r.rms[3] * 180 / M_PI, 2)
       << " / " << F(r.max[3] * 180 / M_PI, 2) << " | ";
    for (const auto& p : j->summary.pushes)
      md << "t=" << F(p.start_s, 0) << " s: " << (p.axis == "yaw" ? F(p.peak_error * 180 / M_PI) + "°" : F(1000 * p.peak_error) + " mm")
         << ", " << (p.recovered ? F(p.recovery_s) + " s" : std::string("not recovered")) << "; ";
    md << " |\n";
  }
  md << "\nRegulation statistics are over t ≥ 15 s (after settling); for the push scenarios they include the pushes. "
        "Recovery: from the push's start until the error on its axis stays within ±20 mm (±2° for yaw) for 2 s.\n\n";
  for (const auto& s : regulation)
    md << "![" << s << " errors](" << copy_plot(s, "errors") << ")\n";
  md << "\n";

  // --- disturbed dockings ----------------------------------------------------------------------
  md << "## Docking under disturbances (beyond the paper, " << a.disturbed_seeds << " seeds each)\n\n"
     << "| scenario | docked | time to dock median / max [s] | lost-marker time median [s] | estimation error median / worst [mm] |\n|---|---|---|---|---|\n";
  for (const auto& s : disturbed) {
    std::vector<double> t, lost, em, ew;
    int ok = 0;
    for (const Job* j : by[s]) {
      ok += j->summary.outcome == "docked";
      if (j->summary.outcome == "docked") t.push_back(j->summary.time_to_dock_s);
      lost.push_back(j->summary.lost_marker_s);
      em.push_back(1000 * j->summary.est_position_error_median_m);
      ew.push_back(1000 * j->summary.est_position_error_max_m);
    }
    md << "| " << s << " | " << ok << "/" << by[s].size() << " | " << F(Median(t)) << " / " << F(Max(t)) << " | "
       << F(Median(lost)) << " | " << F(Median(em), 2) << " / " << F(Max(ew)) << " |\n";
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
        "BlueROV2-scaled damping alone, the paper's P laws do not settle in simulation (docs/control.md).\n"
     << "- **Gains and the sway on-level are ours.** The paper gives no gains. Its on/off sway law (eq. 2) is kept, but "
        "its full 0 V / 5 V (4.9 N) levels limit-cycle beyond ±20 mm in simulation; the on-level is 0.8 V past "
        "neutral before dead-band compensation (≈ 1.8 N). The retries after leaving the tolerance, visible as "
        "several docking attempts, come from that limit cycle.";
  if (reg.max[1] > 0.020)
    md << " Even so, the cycle in y reaches " << F(1000 * reg.max[1]) << " mm at its peak while regulating (RMS "
       << F(1000 * reg.rms[1]) << " mm): " << F(1000 * (reg.max[1] - 0.020)) << " mm past the paper's ±20 mm. "
       << "The damped sway law (`controller.sway_law: pd`, docs/control.md) holds it within 10 mm; the default "
          "stays the paper's law.";
  md << "\n"
     << "- **The refinement is beyond the paper.** It turns the GA's few-millimetre estimate into a sub-millimetre one; "
        "the paper's GA alone is reported in the full-search comparison and in docs/benchmarks.md.\n"
     << "- **Docking starts only once |e_x| ≤ 30 mm too** (the paper checks y and z only), so that the x_d ramp does not start "
        "while the vehicle is still far out; the lost-marker safety branch is beyond the paper.\n"
     << "- **Time to dock** counts from the first detection to the docked state; the paper's 80 s is its whole visual-servoing "
        "phase on a real vehicle with a tether in the pool.\n";

  fs::create_directories(doc.parent_path().empty() ? fs::path(".") : doc.parent_path());
  std::ofstream out(doc);
  if (!out) throw InputError(a.doc, "--doc", "cannot write");
  out << md.str();
  std::cout << "wrote " << a.doc << " and " << fig_dir.string() << "/ (" << F(total_s / 60.0) << " min)\n";
  return 0;
}

Command AddReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand("report", "run the paper's experiments in simulation and write docs/results.md");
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
                  "calibration and marker mismatch, --seeds seeds each (docs/mismatch.md)")
      ->check(CLI::IsMember({"paper", "stress", "mismatch"}))
      ->capture_default_str();
  sub->add_option("--stress-seeds", args->stress_seeds, "seeds per stress scenario")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  return {sub, [args, sub] {
            ReportArgs a = *args;
            if (a.suite == "stress" && sub->count("--doc") == 0) a.doc = "docs/stress.md";
            if (a.suite == "mismatch" && sub->count("--doc") == 0) a.doc = (fs::path(a.out) / "mismatch.md").string();
            return RunReport(a);
          }};
}

}  // namespace stereodock::apps
