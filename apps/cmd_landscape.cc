// `stereodock landscape`: the fitness landscape around the estimator's result (paper
// Figs. 16 and 31). Runs the estimator as `estimate` does, then full searches of the
// fitness over a y-z grid and an x-y grid through its best pose, writes CSVs, the RM-GA's
// final population and a summary, and plots them with scripts/plot_landscape.py.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/plot_script.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/pose_io.h"
#include "stereodock/optim/full_search.h"

extern char** environ;

namespace stereodock::apps {

namespace {

namespace fs = std::filesystem;

struct LandscapeArgs {
  EstimatorArgs est;
  double step_mm = 2.0;
  std::string out;
  bool no_plot = false;
};

/// One axis of a plane: a dimension of the candidate vector and its grid.
struct Axis {
  int dim = 0;
  std::string name;  ///< "x", "y" or "z"
  double lower = 0.0, upper = 0.0;
  int count = 0;
  double Value(int i) const { return lower + (upper - lower) * i / double(count - 1); }
};

struct PlaneResult {
  Axis a, b;                    ///< a is the outer (slower) index of `fitness`
  std::vector<double> fitness;  ///< a.count * b.count, row-major (b fastest)
  std::vector<double> best;     ///< full candidate vector at the full-search best
  double best_fitness = 0.0;
  long evaluations = 0;
};

Axis MakeAxis(int dim, const char* name, double lower, double upper, double step_m) {
  Axis ax;
  ax.dim = dim;
  ax.name = name;
  ax.lower = lower;
  ax.upper = upper;
  ax.count = std::max(2, static_cast<int>(std::lround((upper - lower) / step_m)) + 1);
  return ax;
}

/// Centroid (in grid coordinates) of the points that tie for the maximum and are connected
/// to the first maximum: a flat top (exactly equal fitness, common on clean images where
/// every sample point matches) is reported by its middle, not by its first corner.
std::pair<double, double> PeakCentroid(const std::vector<double>& f, int na, int nb) {
  const auto first = std::max_element(f.begin(), f.end()) - f.begin();
  const double top = f[static_cast<std::size_t>(first)];
  std::vector<char> seen(f.size(), 0);
  std::vector<long> stack = {first};
  seen[static_cast<std::size_t>(first)] = 1;
  double sa = 0.0, sb = 0.0;
  long n = 0;
  while (!stack.empty()) {
    const long k = stack.back();
    stack.pop_back();
    const int ia = static_cast<int>(k / nb), ib = static_cast<int>(k % nb);
    sa += ia;
    sb += ib;
    ++n;
    const int da[4] = {-1, 1, 0, 0}, db[4] = {0, 0, -1, 1};
    for (int d = 0; d < 4; ++d) {
      const int ja = ia + da[d], jb = ib + db[d];
      if (ja < 0 || jb < 0 || ja >= na || jb >= nb) continue;
      const long j = static_cast<long>(ja) * nb + jb;
      if (seen[static_cast<std::size_t>(j)] || f[static_cast<std::size_t>(j)] < top) continue;
      seen[static_cast<std::size_t>(j)] = 1;
      stack.push_back(j);
    }
  }
  return {sa / n, sb / n};
}

/// Full search over the plane spanned by axes a and b through `through` (the other
/// dimensions fixed there by a degenerate box). The best is then polished by three
/// finer 21x21 grids over +-2 cells around the peak, so that it does not depend on the
/// grid step.
PlaneResult SearchPlane(const estimation::PoseEstimator& est, const std::vector<double>& through,
                        const Axis& a, const Axis& b) {
  const optim::BatchObjective objective = [&est](const double* p, int n, double* f) {
    est.EvaluateCandidates(p, n, f);
  };
  PlaneResult r;
  r.a = a;
  r.b = b;
  Axis la = a, lb = b;
  for (int level = 0; level < 4; ++level) {
    optim::SearchBox box;
    box.lower = through;
    box.upper = through;
    box.lower[la.dim] = la.lower;
    box.upper[la.dim] = la.upper;
    box.lower[lb.dim] = lb.lower;
    box.upper[lb.dim] = lb.upper;
    optim::FullSearchOptions opt;
    opt.counts.assign(through.size(), 1);
    opt.counts[la.dim] = la.count;
    opt.counts[lb.dim] = lb.count;
    opt.keep_all = true;
    const optim::FullSearchResult s = optim::FullSearch(box, opt, objective);
    r.evaluations += s.evaluations;
    if (level == 0) r.fitness = s.all_fitness;
    const auto [ca, cb] = PeakCentroid(s.all_fitness, la.count, lb.count);
    const double step_a = (la.upper - la.lower) / (la.count - 1);
    const double step_b = (lb.upper - lb.lower) / (lb.count - 1);
    const double va = la.lower + ca * step_a, vb = lb.lower + cb * step_b;
    if (level == 0 || s.best_fitness >= r.best_fitness) {
      r.best = through;
      r.best[a.dim] = va;
      r.best[b.dim] = vb;
      double f = 0.0;
      objective(r.best.data(), 1, &f);
      r.evaluations += 1;
      // A centroid of a non-convex flat top may fall off it: keep the grid maximum then.
      if (f < s.best_fitness) r.best = s.best, f = s.best_fitness;
      r.best_fitness = f;
    }
    la.lower = std::max(a.lower, r.best[a.dim] - 2.0 * step_a);
    la.upper = std::min(a.upper, r.best[a.dim] + 2.0 * step_a);
    lb.lower = std::max(b.lower, r.best[b.dim] - 2.0 * step_b);
    lb.upper = std::min(b.upper, r.best[b.dim] + 2.0 * step_b);
    la.count = lb.count = 21;
  }
  return r;
}

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

void WritePlaneCsv(const std::string& path, const PlaneResult& r) {
  std::string s = r.a.name + "_m," + r.b.name + "_m,fitness\n";
  for (int i = 0; i < r.a.count; ++i)
    for (int j = 0; j < r.b.count; ++j)
      s += Fmt("%.6f", r.a.Value(i)) + "," + Fmt("%.6f", r.b.Value(j)) + "," +
           Fmt("%.6f", r.fitness[static_cast<std::size_t>(i) * r.b.count + j]) + "\n";
  io::WriteFileBytes(path, s, "--out");
}

/// The RM-GA's final population, best first, always with three epsilon columns (4-DoF
/// candidates have eps1 = eps2 = 0).
int WritePopulationCsv(const std::string& path, const estimation::PoseEstimator& est) {
  const bool six = est.options().space.dof == estimation::SearchDof::kSix;
  std::string s = "x_m,y_m,z_m,eps1,eps2,eps3,fitness,rank\n";
  int rank = 0;
  for (const auto& ind : est.ga().population()) {
    const std::vector<double> v = est.ga().Decode(ind);
    const double e1 = six ? v[3] : 0.0, e2 = six ? v[4] : 0.0, e3 = six ? v[5] : v[3];
    for (double x : {v[0], v[1], v[2]}) s += Fmt("%.6f", x) + ",";
    for (double e : {e1, e2, e3}) s += Fmt("%.6f", e) + ",";
    s += Fmt("%.6f", ind.fitness) + "," + std::to_string(++rank) + "\n";
  }
  io::WriteFileBytes(path, s, "--out");
  return rank;
}

nlohmann::ordered_json PlaneJson(const PlaneResult& r, const std::vector<double>& estimator,
                                 const std::vector<double>& ga, double estimator_fitness) {
  auto axis = [](const Axis& ax) {
    nlohmann::ordered_json j;
    j["min_m"] = ax.lower;
    j["max_m"] = ax.upper;
    j["count"] = ax.count;
    j["step_mm"] = (ax.upper - ax.lower) / (ax.count - 1) * 1e3;
    return j;
  };
  auto point = [&](const std::vector<double>& v) {
    nlohmann::ordered_json j;
    j[r.a.name + "_m"] = v[r.a.dim];
    j[r.b.name + "_m"] = v[r.b.dim];
    return j;
  };
  auto diff = [&](const std::vector<double>& v) {
    nlohmann::ordered_json j;
    const double da = (v[r.a.dim] - r.best[r.a.dim]) * 1e3,
                 db = (v[r.b.dim] - r.best[r.b.dim]) * 1e3;
    j[r.a.name] = da;
    j[r.b.name] = db;
    j["norm"] = std::hypot(da, db);
    return j;
  };
  nlohmann::ordered_json j;
  j["axes"] = {{r.a.name, axis(r.a)}, {r.b.name, axis(r.b)}};
  j["rows"] = r.a.count * r.b.count;
  j["full_search_best"] = point(r.best);
  j["full_search_best"]["fitness"] = r.best_fitness;
  j["estimator"] = point(estimator);
  j["estimator"]["fitness"] = estimator_fitness;
  j["estimator_minus_full_search_mm"] = diff(estimator);
  j["ga"] = point(ga);
  j["ga_minus_full_search_mm"] = diff(ga);
  j["evaluations"] = r.evaluations;
  return j;
}

int RunLandscape(const LandscapeArgs& a) {
  const Inputs in = LoadInputs(a.est);
  std::error_code ec;
  if (fs::exists(a.out) && !fs::is_directory(a.out))
    throw InputError(a.out, "--out", "exists and is not a directory");
  fs::create_directories(a.out, ec);
  if (ec) throw InputError(a.out, "--out", "cannot create directory: " + ec.message());

  const EstimationRun run = RunEstimation(in, a.est);
  const estimation::PoseEstimator& est = *run.estimator->rmga();
  const estimation::SearchSpace& space = est.options().space;
  const std::vector<double> best = space.FromPose(run.last.H_T_M);
  const std::vector<double> ga = space.FromPose(run.last.ga_H_T_M);
  const double step = a.step_mm * 1e-3;

  const PlaneResult yz =
      SearchPlane(est, best, MakeAxis(1, "y", space.y_min_m, space.y_max_m, step),
                  MakeAxis(2, "z", space.z_min_m, space.z_max_m, step));
  const PlaneResult xy =
      SearchPlane(est, best, MakeAxis(0, "x", space.x_min_m, space.x_max_m, step),
                  MakeAxis(1, "y", space.y_min_m, space.y_max_m, step));
  const fs::path dir(a.out);
  WritePlaneCsv((dir / "landscape_yz.csv").string(), yz);
  WritePlaneCsv((dir / "landscape_xy.csv").string(), xy);
  const int population = WritePopulationCsv((dir / "population.csv").string(), est);

  nlohmann::ordered_json summary;
  summary["estimator"] = RunToJson(run, a.est);
  summary["step_mm"] = a.step_mm;
  summary["fixed"] = {{"note",
                       "each plane passes through the estimator's final pose; the "
                       "other coordinates are fixed there"},
                      {"candidate", best}};
  summary["yz"] = PlaneJson(yz, best, ga, run.last.fitness);
  summary["xy"] = PlaneJson(xy, best, ga, run.last.fitness);
  summary["population"] = population;
  summary["files"] = {"landscape_yz.csv", "landscape_xy.csv", "population.csv", "summary.json"};
  io::WriteFileBytes((dir / "summary.json").string(), summary.dump(2) + "\n", "--out");

  std::printf(
      "landscape: %s/{landscape_yz.csv (%d rows), landscape_xy.csv (%d rows), "
      "population.csv (%d rows), summary.json}\n",
      a.out.c_str(), yz.a.count * yz.b.count, xy.a.count * xy.b.count, population);
  const geometry::Vec3 p = run.last.H_T_M.translation() * 1e3;
  std::printf("estimator: x %.2f y %.2f z %.2f mm, fitness %.4f (%s)\n", p.x(), p.y(), p.z(),
              run.last.fitness, run.last.detected ? "detected" : "not detected");
  for (const PlaneResult* r : {&yz, &xy}) {
    const auto j = PlaneJson(*r, best, ga, run.last.fitness);
    std::printf(
        "%s-%s plane: full-search best %s %.2f %s %.2f mm (F %.4f); estimator differs "
        "by %.2f mm, RM-GA alone by %.2f mm\n",
        r->a.name.c_str(), r->b.name.c_str(), r->a.name.c_str(), r->best[r->a.dim] * 1e3,
        r->b.name.c_str(), r->best[r->b.dim] * 1e3, r->best_fitness,
        j["estimator_minus_full_search_mm"]["norm"].get<double>(),
        j["ga_minus_full_search_mm"]["norm"].get<double>());
  }
  if (a.no_plot) return 0;
  const std::string problem = RunPlotScript("plot_landscape.py", {a.out});
  // Plots are a convenience: without them the CSVs are still the result.
  if (!problem.empty())
    std::cerr << "warning: plotting failed (" << problem << "); the CSV files in " << a.out
              << " are kept\n";
  else
    std::printf("plots: %s/landscape_yz.png, %s/landscape_xy.png\n", a.out.c_str(), a.out.c_str());
  return 0;
}

}  // namespace

Command AddLandscapeCommand(CLI::App& app) {
  auto a = std::make_shared<LandscapeArgs>();
  CLI::App* sub = app.add_subcommand(
      "landscape",
      "Estimate as `estimate` does, then full-search the fitness over y-z and x-y grids "
      "through the estimated pose; write CSVs, the RM-GA population, summary.json and plots.");
  AddEstimatorOptions(sub, &a->est);
  sub->add_option("--step-mm", a->step_mm, "grid step, mm")
      ->check(CLI::Range(0.5, 400.0))
      ->capture_default_str();
  sub->add_option("--out", a->out, "output directory (created if missing)")
      ->required()
      ->type_name("DIR");
  sub->add_flag("--no-plot", a->no_plot,
                "write the CSVs and summary only, do not run the plot script");
  return {sub, [a] { return RunLandscape(*a); }};
}

}  // namespace stereodock::apps
