// The Markdown of the paper report (paper_report.h): one function per section.
#include "stereodock/report/paper_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "stereodock/report/order_statistics.h"
#include "stereodock/report/paper_differences.h"

namespace stereodock::report {

namespace {

std::string F(double v, int digits = 1) { return FixedOrDash(v, digits); }

// Text for a markdown table cell: a '|' (as in |e_x|) would end the cell.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// The runs with key `key` (ReportKey), none when there are none.
std::vector<const PaperRun*> Runs(const PaperResults& res, const std::string& key) {
  std::vector<const PaperRun*> v;
  const auto it = res.runs.find(key);
  if (it != res.runs.end())
    for (const PaperRun& run : it->second) v.push_back(&run);
  return v;
}

// The first run with key `key` (the regulation's one run). Throws std::invalid_argument.
const PaperRun& FirstRun(const PaperResults& res, const std::string& key) {
  const auto it = res.runs.find(key);
  if (it == res.runs.end() || it->second.empty()) throw std::invalid_argument("the paper report has no run of " + key);
  return it->second.front();
}

// The runs of the three starts together, ours or the paper's method alone.
std::vector<const PaperRun*> AllStarts(const PaperResults& res, bool paper) {
  std::vector<const PaperRun*> v;
  for (const auto& s : PaperStarts()) {
    const std::vector<const PaperRun*> runs = Runs(res, ReportKey(s, paper));
    v.insert(v.end(), runs.begin(), runs.end());
  }
  return v;
}

std::vector<const RunSummary*> SummariesOf(const std::vector<const PaperRun*>& runs) {
  std::vector<const RunSummary*> v;
  for (const PaperRun* r : runs) v.push_back(&r->summary);
  return v;
}

PooledEstimationError PooledOf(const std::vector<const PaperRun*>& runs) {
  std::vector<EstimationSamples> v;
  for (const PaperRun* r : runs) v.push_back(r->samples);
  return PoolEstimationError(v);
}

// The link of a seed-1 plot (results/FILE), the plot added to those to copy.
std::string Plot(std::vector<PaperPlot>* plots, const std::string& scenario, const std::string& name, bool paper = false) {
  PaperPlot p;
  p.key = ReportKey(scenario, paper);
  p.plot = name;
  p.file = (paper ? "paper-method_" : "") + scenario + "_" + name + ".png";
  plots->push_back(p);
  return "results/" + p.file;
}

std::string Percent(double fraction) { return std::isfinite(fraction) ? F(100.0 * fraction, 2) + " %" : "–"; }

// "median a, p95 b, max c mm over N frames with a pose (R runs); no pose in M of T frames (x %)".
std::string ErrorCell(const PooledEstimationError& p) {
  return "median " + F(1000 * p.position_m.median, 2) + ", p95 " + F(1000 * p.position_m.p95, 2) + ", max " +
         F(1000 * p.position_m.max) + " mm over " + std::to_string(p.with_pose) + " frames with a pose (" +
         std::to_string(p.runs) + " runs); no pose in " + std::to_string(p.missed) + " of " + std::to_string(p.frames) +
         " frames (" + Percent(p.miss_rate) + ")";
}

// The outcomes other than docked with the abort causes, e.g. "2 timeout, 3 aborted (3:
// docking suspended 20 times)"; "" if all docked.
std::string OtherOutcomes(const DockingStats& d) {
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
std::string RegulationCell(const RegulationStats& r) {
  return "after " + F(kPaperRegulationSettleS, 0) + " s: max abs error x " + F(1000 * r.max_abs[0]) + ", y " +
         F(1000 * r.max_abs[1]) + ", z " + F(1000 * r.max_abs[2]) + " mm, yaw " + F(r.max_abs[3] * 180 / M_PI, 2) +
         "°; fitness min " + F(r.fitness_min, 2) + ", mean " + F(r.fitness_mean, 2);
}

// The push cell of the side-by-side table: per pushed axis the worst of its pushes, every
// axis counted, then the pushed axis alone (the measure before every axis counted).
std::string PushCell(const PaperResults& res, bool paper_method) {
  std::string all, alone;
  for (const char* s : {"regulate-push-x", "regulate-push-y", "regulate-push-z", "regulate-push-yaw"}) {
    const std::vector<const PaperRun*> runs = Runs(res, ReportKey(s, paper_method));
    if (runs.empty()) continue;
    const auto& ps = runs.front()->summary.pushes;
    if (ps.empty()) continue;
    // The worst push: the latest every-axis recovery, one that never recovers counting as last.
    auto every_axis_s = [](const PushRecovery& p) { return p.all_recovered ? p.all_recovery_s : INFINITY; };
    const PushRecovery* worst = &ps.front();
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
std::string PushDetail(const PushRecovery& p) {
  const std::string peak = p.axis == "yaw" ? F(p.peak_error * 180 / M_PI) + "°" : F(1000 * p.peak_error) + " mm";
  return "t=" + F(p.start_s, 0) + " s: " + peak + "; every axis " +
         (p.all_recovered ? F(p.all_recovery_s) + " s" : std::string("not recovered")) + " (last: " + p.last_axis + "), " +
         p.axis + " alone " + (p.recovered ? F(p.recovery_s) + " s" : std::string("not recovered"));
}

// The figures of the three starts pooled, which several sections quote.
struct StartFigures {
  PooledEstimationError err_ours, err_paper;
  DockingStats dock_ours, dock_paper;
};

// The first section: how the document was made and what the two estimators are.
std::string IntroSection(const PaperReportOptions& o, const ReportStamp& stamp, double total_s) {
  std::ostringstream md;
  md << "# Results: the paper's experiments in simulation\n\n"
     << "Written by `stereodock report` (`build/release/bin/stereodock report --seeds " << o.seeds
     << "`), " << StampText(stamp, o.threads) << ", one core each; " << F(total_s / 60.0) << " min in all. "
     << "Every number below comes from that command; the raw runs (telemetry.csv, events.log, summary.json, plots) "
     << "are in `" << o.out_dir << "/<scenario>/seed_<n>/`, those of the paper's method alone in `" << o.out_dir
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
  return md.str();
}

// The side-by-side table against the paper's results, and how the pooled errors are counted.
std::string SideBySideSection(const PaperResults& res, const StartFigures& f) {
  const std::vector<std::string> starts = PaperStarts();
  const RegulationStats& reg = FirstRun(res, "regulate").regulation;
  const RegulationStats& reg_paper = FirstRun(res, ReportKey("regulate", true)).regulation;
  std::ostringstream md;
  auto docked_cell = [&](bool paper) {
    const DockingStats d = SummarizeDocking(SummariesOf(AllStarts(res, paper)));
    std::string c = std::to_string(d.docked) + "/" + std::to_string(d.runs) + " docked (";
    const char* names[] = {"front", "left", "right"};
    for (int i = 0; i < 3; ++i) {
      const DockingStats ds = SummarizeDocking(SummariesOf(Runs(res, ReportKey(starts[i], paper))));
      c += std::string(i ? ", " : "") + names[i] + " " + std::to_string(ds.docked) + "/" + std::to_string(ds.runs);
    }
    c += ")";
    const std::string other = OtherOutcomes(d);
    if (!other.empty()) c += "; not docked: " + other;
    return c;
  };
  auto time_cell = [&](const DockingStats& d) {
    if (d.docked == 0) return std::string("– (none docked)");
    return "median " + F(d.time_to_dock_median_s) + " s, max " + F(d.time_to_dock_max_s) + " s from the first detection (" +
           std::to_string(d.docked) + " docked runs)";
  };
  auto docking_error_cell = [&](const DockingStats& d) {
    if (d.runs_reaching_docking == 0) return std::string("– (never in the docking state)");
    return "RMS e_y / e_z in the docking state " + F(1000 * d.rms_y_docking_median_m) + " / " +
           F(1000 * d.rms_z_docking_median_m) + " mm (median over the " + std::to_string(d.runs_reaching_docking) +
           " runs that reached it); " + std::to_string(d.collisions) + " collisions";
  };
  md << "## Side by side with the paper's results\n\n"
     << "| experiment | paper | ours (simulation) | the paper's method alone (simulation) |\n|---|---|---|---|\n"
     << "| RM-GA pose vs full search (Fig. 31) | max difference 5 mm (y–z) | refined estimate within "
     << F(res.full_search.max_3d_refined_mm) << " mm of the full search's best in 3D | GA's best within " << F(res.full_search.max_yz_mm)
     << " mm of the full search's in y–z, " << F(res.full_search.max_3d_ga_mm) << " mm in 3D (9 generations, 30 frames, " << res.full_search.poses
     << " pool-scene frames) |\n"
     << "| pose estimation error (Fig. 16) | < 5 mm | " << ErrorCell(f.err_ours) << " | " << ErrorCell(f.err_paper) << " |\n"
     << "| regulating without disturbance (Fig. 17) | within ±20 mm; fitness kept high | " << RegulationCell(reg) << " | "
     << RegulationCell(reg_paper) << " |\n"
     << "| regulating with pushes (Figs. 19–22) | restored within a few to several tens of seconds | " << PushCell(res, false)
     << " | " << PushCell(res, true) << " |\n"
     << "| docking from front, left, right (Figs. 23–30) | docked from all three | " << docked_cell(false) << " | "
     << docked_cell(true) << " |\n"
     << "| docking time by visual servoing | under 80 s (compared work: 99 s) | " << time_cell(f.dock_ours) << " | "
     << time_cell(f.dock_paper) << " |\n"
     << "| errors while docking (Figs. 25, 28–30) | plotted, no figure given; docking needs \\|e_y\\|, \\|e_z\\| ≤ 20 mm | "
     << docking_error_cell(f.dock_ours) << " | " << docking_error_cell(f.dock_paper) << " |\n"
     << "| real-time rate | 9 generations × 60 per 33 ms on an i7-3770 | " << F(res.generations_refined, 0)
     << " generations × 60 per 33 ms with the refinement in the same 33 ms, one core of this machine | " << F(res.generations_ga, 0)
     << " generations × 60 per 33 ms, one core (" << F(res.generations_ga / 9.0) << "× the paper's 9) |\n\n"
     << "**Estimation error and misses** (the pose estimation row, and the columns of the docking tables below) are pooled "
        "over frames, per experiment: the frames are the control periods of all its runs in which the vehicle was servoing, "
        "docking or docked (states entered only after the first detection, in which it acts on the poses) and whose frame "
        "reached the estimator (frame guard verdict `fresh`: a dropped or frozen frame is the camera's miss, not the "
        "estimator's). The error is |p_est − p_true| (3-D, in H) over those frames that reported a pose (detected, finite), "
        "all runs together: median, nearest-rank p95 and maximum; *no pose* is the fraction of the frames that reported none "
        "(report/pooled_error.h).\n\n";
  return md.str();
}

// The pooled estimation error per axis, ours and the paper's method alone.
std::string PerAxisSection(const StartFigures& f) {
  std::ostringstream md;
  md << "### Estimation error per axis (the three starts pooled)\n\n"
     << "| estimator | frames with a pose | no pose | \\|x\\| median / p95 / max [mm] | \\|y\\| median / p95 / max [mm] | "
        "\\|z\\| median / p95 / max [mm] | \\|yaw\\| median / p95 / max [deg] |\n|---|---|---|---|---|---|---|\n";
  for (bool paper : {false, true}) {
    const PooledEstimationError& p = paper ? f.err_paper : f.err_ours;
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
  return md.str();
}

// The dockings from the three starts: the table, the runs that did not dock, the plots.
std::string DockingSection(const PaperResults& res, const PaperReportOptions& o, const StartFigures& f,
                           std::vector<PaperPlot>* plots) {
  const std::vector<std::string> starts = PaperStarts();
  std::ostringstream md;
  md << "## Docking from the paper's three starts (" << o.seeds << " seeds each)\n\n"
     << "| start | estimator | docked | time to dock median / max [s] | RMS e_y / e_z while docking [mm] | collisions | "
        "docking attempts (mean) | estimation error median / p95 / max [mm] | no pose |\n|---|---|---|---|---|---|---|---|---|\n";
  std::string not_docked;
  for (const auto& s : starts) {
    for (bool paper : {false, true}) {
      const auto& runs = Runs(res, ReportKey(s, paper));
      const DockingStats d = SummarizeDocking(SummariesOf(runs));
      const PooledEstimationError e = PooledOf(runs);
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
  if (f.dock_paper.docked < f.dock_paper.runs) {
    // The paper's method alone does not dock every run: say how its estimates differ from ours.
    md << "**The paper's method alone docked " << f.dock_paper.docked << " of " << f.dock_paper.runs << " runs** (ours "
       << f.dock_ours.docked << " of " << f.dock_ours.runs << "). Over its frames with a pose while servoing, docking or docked, its "
       << "yaw error has a median of " << F(f.err_paper.axis[3].median * 180 / M_PI) << "° (p95 "
       << F(f.err_paper.axis[3].p95 * 180 / M_PI) << "°; ours " << F(f.err_ours.axis[3].median * 180 / M_PI, 2) << "° and "
       << F(f.err_ours.axis[3].p95 * 180 / M_PI, 2) << "°), its depth error a p95 of " << F(1000 * f.err_paper.axis[0].p95)
       << " mm (ours " << F(1000 * f.err_ours.axis[0].p95, 2) << " mm), and " << Percent(f.err_paper.miss_rate)
       << " of its frames gave no pose (ours " << Percent(f.err_ours.miss_rate) << "); the controller acts on every fresh pose, "
       << "and docking was started " << F(f.dock_paper.docking_attempts_mean) << " times per run on average (ours "
       << F(f.dock_ours.docking_attempts_mean) << "). Its seed-1 run from the front is plotted below.\n\n";
  }
  md << "Start poses (camera frame H in the pool frame W; the marker is at (1.25, 0, 0.35) m): front (−0.15, 0, 0.42) m, yaw 0°; "
        "left (−0.10, −0.35, 0.42) m, yaw 12°; right (−0.10, 0.35, 0.42) m, yaw −12° (scenarios/dock-*.yaml).\n\n";
  for (const auto& s : starts) {
    md << "### " << s << " (seed 1)\n\n![fitness](" << Plot(plots, s, "fitness") << ")\n![position](" << Plot(plots, s, "position")
       << ")\n![thrust](" << Plot(plots, s, "thrust") << ")\n![trajectory xy](" << Plot(plots, s, "trajectory_xy")
       << ") ![trajectory xz](" << Plot(plots, s, "trajectory_xz") << ")\n\n";
  }
  md << "### dock-front with the paper's method alone (seed 1)\n\n![fitness](" << Plot(plots, "dock-front", "fitness", true)
     << ")\n![position](" << Plot(plots, "dock-front", "position", true) << ")\n\n";
  return md.str();
}

// The regulation without and with pushes: the table and the plots.
std::string RegulationSection(const PaperResults& res, std::vector<PaperPlot>* plots) {
  const std::vector<std::string> regulation = PaperRegulation();
  std::ostringstream md;
  md << "## Regulation (paper §6.3–6.4)\n\n| scenario | estimator | RMS x / y / z [mm] | max x / y / z [mm] | RMS / max yaw [deg] | "
        "pushes: peak error on the pushed axis; recovery of every axis (the last to settle); the pushed axis alone |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& s : regulation) {
    for (bool paper : {false, true}) {
      const PaperRun& j = FirstRun(res, ReportKey(s, paper));
      const RegulationStats& r = j.regulation;
      md << "| " << s << " | " << (paper ? "paper's alone" : "ours") << " | " << F(1000 * r.rms[0]) << " / " << F(1000 * r.rms[1])
         << " / " << F(1000 * r.rms[2]) << " | " << F(1000 * r.max_abs[0]) << " / " << F(1000 * r.max_abs[1]) << " / "
         << F(1000 * r.max_abs[2]) << " | " << F(r.rms[3] * 180 / M_PI, 2) << " / " << F(r.max_abs[3] * 180 / M_PI, 2) << " | ";
      std::string pushes;
      for (const auto& p : j.summary.pushes) pushes += (pushes.empty() ? "" : "; ") + PushDetail(p);
      md << pushes << " |\n";
    }
  }
  md << "\nRegulation statistics are over t ≥ " << F(kPaperRegulationSettleS, 0)
     << " s (after settling); for the push scenarios they include the pushes. "
        "Recovery: from the push's start until the errors stay inside the band for 2 s, counted from the push's end "
        "and searched up to the next push. *Every axis*: x, y and z within ±20 mm and yaw within ±2°, all at once (a yaw "
        "push swings the marker sideways in H, so the y error is what takes longest there); *the last to settle* is the axis "
        "that settles last on its own; *alone*: the pushed axis only. "
        "The sway loop's limit cycle reaches about ±20 mm without any push (the first row), so the every-axis recovery waits "
        "for a quiet stretch of that cycle.\n\n";
  for (const auto& s : regulation)
    md << "![" << s << " errors](" << Plot(plots, s, "errors") << ")\n";
  md << "\n";
  return md.str();
}

// The disturbed dockings (ours only).
std::string DisturbedSection(const PaperResults& res, const PaperReportOptions& o) {
  const std::vector<std::string> disturbed = PaperDisturbed();
  std::ostringstream md;
  md << "## Docking under disturbances (beyond the paper, " << o.disturbed_seeds << " seeds each, ours only)\n\n"
     << "| scenario | docked | time to dock median / max [s] | lost-marker time median [s] | estimation error median / p95 / max [mm] | no pose |\n|---|---|---|---|---|---|\n";
  for (const auto& s : disturbed) {
    const DockingStats d = SummarizeDocking(SummariesOf(Runs(res, s)));
    const PooledEstimationError e = PooledOf(Runs(res, s));
    md << "| " << s << " | " << d.docked << "/" << d.runs << " | " << F(d.time_to_dock_median_s) << " / " << F(d.time_to_dock_max_s)
       << " | " << F(d.lost_marker_median_s) << " | " << F(1000 * e.position_m.median, 2) << " / " << F(1000 * e.position_m.p95, 2)
       << " / " << F(1000 * e.position_m.max) << " | " << Percent(e.miss_rate) << " |\n";
  }
  md << "\n";
  return md.str();
}

// The RM-GA against the full search.
std::string FullSearchSection(const PaperResults& res) {
  std::ostringstream md;
  md << "## RM-GA against the full search (paper §6.6, Fig. 31)\n\n"
     << res.full_search.poses << " pool-scene stereo frames at random poses around the servoing pose (x 0.45–0.75 m, |y| ≤ 0.08 m, "
     << "z −0.117…−0.017 m, |yaw| ≤ 4.6°, level), each fed as 30 still frames to the 4-DoF RM-GA with 9 generations per "
     << "frame; the full search scans the same 4-DoF box on a 41×41×21×11 grid, then four finer grids around its best. "
     << "Largest difference between the GA's best and the full search's best: " << F(res.full_search.max_yz_mm) << " mm in the y–z plane "
     << "(the paper's measure), " << F(res.full_search.max_3d_ga_mm) << " mm in 3D. Against the truth: GA alone median "
     << F(Median(res.full_search.ga_truth_mm)) << " mm (max " << F(Max(res.full_search.ga_truth_mm)) << "), with refinement median "
     << F(Median(res.full_search.refined_truth_mm), 2) << " mm (max " << F(Max(res.full_search.refined_truth_mm), 2) << "). "
     << "`stereodock landscape` draws the y–z landscape with the population (Fig. 31 d–f).\n\n";
  return md.str();
}

// Where ours differs from the paper, and the table of our additions.
std::string DifferencesSection(const PaperResults& res) {
  const RegulationStats& reg = FirstRun(res, "regulate").regulation;
  std::ostringstream md;
  md << "## Where ours differs from the paper, and why\n\n"
     << "- **A simulated vehicle, not the Kowa ROV.** The paper gives no hydrodynamic data. Our default vehicle "
        "(docs/vehicle.md) has the BlueROV2-scaled masses with the damping of a boxy tethered frame; with the "
        "BlueROV2-scaled damping alone, the paper's P laws do not settle in simulation (docs/control.md). Its thrusters "
        "lag by 0.15 s and saturate 0.3 V before 0 and 5 V; every command acts one frame (33 ms) after its image.\n"
     << "- **Gains and the sway on-level are ours.** The paper gives no gains. Its on/off sway law (eq. 2) is kept, but "
        "its full 0 V / 5 V (4.9 N) levels limit-cycle beyond ±20 mm in simulation; the on-level is "
     << F(res.dock_front.controller.sway_on_offset_v) << " V past neutral before dead-band compensation (≈ 1.8 N). The retries "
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
  for (const auto& add : AdditionsToThePaper(res.dock_front))
    md << "| " << add.area << " | " << Cell(add.name) << " | " << (add.on ? "**on**" : "off") << " | " << Cell(add.paper)
       << " | " << Cell(add.where) << " |\n";
  return md.str();
}

}  // namespace

std::string FormatPaperMarkdown(const PaperResults& res, const PaperReportOptions& o, const ReportStamp& stamp, double total_s,
                                std::vector<PaperPlot>* plots) {
  StartFigures f;
  f.err_ours = PooledOf(AllStarts(res, false));
  f.err_paper = PooledOf(AllStarts(res, true));
  f.dock_ours = SummarizeDocking(SummariesOf(AllStarts(res, false)));
  f.dock_paper = SummarizeDocking(SummariesOf(AllStarts(res, true)));
  return IntroSection(o, stamp, total_s) + SideBySideSection(res, f) + PerAxisSection(f) + DockingSection(res, o, f, plots) +
         RegulationSection(res, plots) + DisturbedSection(res, o) + FullSearchSection(res) + DifferencesSection(res);
}

}  // namespace stereodock::report
