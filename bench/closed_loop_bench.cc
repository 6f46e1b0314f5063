// BM_ClosedLoop: the whole closed loop of `stereodock simulate scenarios/dock-front.yaml`
// (render both cameras, frame guard, estimator, state machine, controller, thrusters,
// vehicle dynamics), one iteration = one whole run from the start pose until docked (or
// the scenario's end). Counters: `x_realtime`, simulated seconds per wall second of the
// loop alone (Step until Finished, what a long run or the vehicle sees);
// `x_realtime_with_construction`, the same with the ClosedLoop constructor's wall time added
// (renderer ray tables and textures, ideal-view tables, estimator), what one short
// `stereodock simulate` run sees; `construction_s`, that constructor alone. Variants:
// the paper's 9 generations per frame, and the 33 ms time budget (whose estimator spends
// up to 33 ms of real time per frame by design, so it cannot be much faster than real
// time). Argument `rig` (bench/bench_scene.h): the rig the scene is rendered through and
// the estimator calibrated with. Figures in docs/benchmarks.md.
#include <chrono>
#include <string>

#include <benchmark/benchmark.h>

#include "bench/bench_scene.h"
#include "stereodock/sim/closed_loop.h"
#include "stereodock/sim/scenario_io.h"

namespace stereodock::bench {
namespace {

sim::Scenario DockFront(int generations, double budget_ms) {
  sim::Scenario s = sim::LoadScenario(std::string(STEREODOCK_SCENARIO_DIR) + "/dock-front.yaml");
  if (generations > 0) s.estimator.budget = estimation::FrameBudget::Generations(generations);
  if (budget_ms > 0) s.estimator.budget = estimation::FrameBudget::Seconds(1e-3 * budget_ms);
  return s;
}

void RunLoop(benchmark::State& state, const sim::Scenario& s) {
  const BenchRig which = static_cast<BenchRig>(state.range(0));
  const geometry::StereoRig rig = Scene(which).rig;
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  double sim_s = 0.0, wall_s = 0.0, construction_s = 0.0;
  long periods = 0;
  bool docked = true;
  for (auto _ : state) {
    const auto t_build = Clock::now();
    sim::ClosedLoop loop(s, rig);  // construction (ray tables, textures): timed apart
    const auto t0 = Clock::now();
    construction_s += seconds(t0 - t_build);
    while (!loop.Finished()) {
      benchmark::DoNotOptimize(loop.Step());
      ++periods;
    }
    wall_s += seconds(Clock::now() - t0);
    sim_s += loop.time_s();
    docked = docked && loop.outcome() == sim::Outcome::kDocked;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["x_realtime"] = sim_s / wall_s;
  state.counters["x_realtime_with_construction"] = sim_s / (wall_s + construction_s);
  state.counters["construction_s"] = construction_s / n;
  state.counters["sim_s"] = sim_s / n;
  state.counters["ms_per_period"] = 1e3 * wall_s / static_cast<double>(periods);
  state.SetLabel(std::string(docked ? "docked, " : "NOT DOCKED, ") + BenchRigName(which));
}

void BM_ClosedLoopDockFront9Generations(benchmark::State& state) { RunLoop(state, DockFront(9, 0.0)); }
BENCHMARK(BM_ClosedLoopDockFront9Generations)->ArgName("rig")->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Iterations(1)
    ->Unit(benchmark::kSecond)->UseRealTime();

void BM_ClosedLoopDockFrontBudget33ms(benchmark::State& state) { RunLoop(state, DockFront(0, 33.0)); }
BENCHMARK(BM_ClosedLoopDockFrontBudget33ms)->ArgName("rig")->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Iterations(1)
    ->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace stereodock::bench
