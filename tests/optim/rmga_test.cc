// RM-GA behaviour: encoding, determinism, elitism, convergence on a static objective,
// tracking a moving optimum across frames (the "multi-step" property), re-seeding, and the
// deadline's stop rule on a fake clock (exact on any machine: no timed test).
#include "stereodock/optim/rmga.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "stereodock/common/check.h"

namespace stereodock::optim {
namespace {

SearchBox Box6() {
  SearchBox b;
  b.lower = {0.2, -0.4, -0.2, -0.15, -0.15, -0.15};
  b.upper = {1.0, 0.4, 0.2, 0.15, 0.15, 0.15};
  return b;
}

// A peaked objective (max 1 at `target`) with width `w` per dimension.
BatchObjective Peak(const std::vector<double>* target, double w) {
  return [target, w](const double* p, int n, double* f) {
    const int dim = static_cast<int>(target->size());
    for (int k = 0; k < n; ++k) {
      double d2 = 0;
      for (int d = 0; d < dim; ++d) {
        const double e = (p[k * dim + d] - (*target)[d]) / w;
        d2 += e * e;
      }
      f[k] = std::exp(-d2);
    }
  };
}

double Distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

TEST(RmgaTest, OptionsDefaultsArePaperTable2) {
  RmgaOptions o;
  EXPECT_EQ(o.population_size, 60);
  EXPECT_EQ(o.bits_per_gene, 12);
  EXPECT_EQ(o.num_selected(), 36);
  EXPECT_DOUBLE_EQ(o.mutation_rate, 0.1);
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.selection_fraction = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
}

TEST(RmgaTest, InvalidConstructionThrows) {
  SearchBox bad = Box6();
  bad.upper[0] = 0.0;
  EXPECT_THROW(Rmga(bad, RmgaOptions{}, 1), std::invalid_argument);
  RmgaOptions o;
  o.bits_per_gene = 20;
  EXPECT_THROW(Rmga(Box6(), o, 1), std::invalid_argument);
}

TEST(RmgaTest, EncodeDecodeRoundTripWithinQuantisation) {
  Rmga ga(Box6(), RmgaOptions{}, 1);
  const std::vector<double> x = {0.61, -0.1, 0.05, 0.01, -0.02, 0.1};
  const auto back = ga.Decode(ga.Encode(x));
  const SearchBox b = Box6();
  for (int d = 0; d < 6; ++d) EXPECT_LE(std::abs(back[d] - x[d]), 0.5 * (b.upper[d] - b.lower[d]) / 4095 + 1e-12);
  // Out-of-box values clamp to the bounds.
  const auto clamped = ga.Decode(ga.Encode(std::vector<double>{5, -5, 0, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(clamped[0], 1.0);
  EXPECT_DOUBLE_EQ(clamped[1], -0.4);
}

TEST(RmgaTest, SameSeedSameResultDifferentSeedDifferent) {
  const std::vector<double> target = {0.6, 0.1, -0.05, 0.02, 0.0, -0.03};
  const auto f = Peak(&target, 0.05);
  Rmga a(Box6(), {}, 42), b(Box6(), {}, 42), c(Box6(), {}, 43);
  StopRule stop;
  stop.max_generations = 20;
  RmgaSummary ra, rb, rc;
  for (int i = 0; i < 3; ++i) {
    ra = a.Step(f, stop);
    rb = b.Step(f, stop);
    rc = c.Step(f, stop);
  }
  EXPECT_EQ(ra.best, rb.best);
  EXPECT_EQ(ra.best_fitness, rb.best_fitness);
  EXPECT_NE(ra.best, rc.best);
}

TEST(RmgaTest, ElitismNeverLosesTheBestOnAStaticObjective) {
  const std::vector<double> target = {0.45, -0.2, 0.1, 0.05, -0.05, 0.08};
  const auto f = Peak(&target, 0.08);
  Rmga ga(Box6(), {}, 3);
  StopRule stop;
  stop.max_generations = 1;
  double best = -1.0;
  for (int i = 0; i < 200; ++i) {
    const RmgaSummary s = ga.Step(f, stop);
    EXPECT_GE(s.best_fitness, best);
    best = s.best_fitness;
    EXPECT_EQ(s.generations, 1);
    EXPECT_EQ(s.evaluations, 60 + 59);
  }
}

TEST(RmgaTest, PopulationIsSortedBestFirst) {
  const std::vector<double> target = {0.5, 0, 0, 0, 0, 0};
  Rmga ga(Box6(), {}, 4);
  StopRule stop;
  stop.max_generations = 5;
  ga.Step(Peak(&target, 0.1), stop);
  const auto pop = ga.population();
  ASSERT_EQ(pop.size(), 60u);
  for (std::size_t i = 1; i < pop.size(); ++i) EXPECT_GE(pop[i - 1].fitness, pop[i].fitness);
}

TEST(RmgaTest, ConvergesOnAStaticPeakOverManySeeds) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const SearchBox box = Box6();
  int converged = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> target(6);
    for (int d = 0; d < 6; ++d) target[d] = box.lower[d] + (0.1 + 0.8 * u(rng)) * (box.upper[d] - box.lower[d]);
    Rmga ga(box, {}, 100 + trial);
    StopRule stop;
    stop.max_generations = 100;
    RmgaSummary s;
    for (int frame = 0; frame < 30; ++frame) s = ga.Step(Peak(&target, 0.15), stop);
    converged += Distance(s.best, target) < 0.01;
  }
  EXPECT_GE(converged, 18);
}

TEST(RmgaTest, TracksAMovingOptimumAcrossFrames) {
  // The optimum moves 1 mm per frame in x and y (30 mm/s at 30 fps) with 20 generations
  // per frame, far fewer than a cold start needs: keeping the population between frames
  // tracks it; restarting from random every frame (the control) does not.
  auto run = [](bool keep_population) {
    std::vector<double> target = {0.5, -0.1, 0.0, 0.0, 0.0, 0.0};
    const auto f = Peak(&target, 0.05);
    Rmga ga(Box6(), {}, 6);
    StopRule cold;
    cold.max_generations = 300;
    ga.Step(f, cold);
    StopRule stop;
    stop.max_generations = 20;
    std::vector<double> err;
    for (int frame = 0; frame < 150; ++frame) {
      target[0] += 0.001;
      target[1] += 0.001;
      if (!keep_population) ga.Randomize();
      const RmgaSummary s = ga.Step(f, stop);
      err.push_back(std::hypot(s.best[0] - target[0], s.best[1] - target[1]));
    }
    std::sort(err.begin(), err.end());
    std::printf("tracking error (%s): median %.4f, p90 %.4f, max %.4f\n",
                keep_population ? "kept population" : "restarted", err[75], err[135], err.back());
    return err;
  };
  const auto kept = run(true), restarted = run(false);
  EXPECT_LT(kept[75], 0.01);
  EXPECT_LT(kept.back(), 0.03);
  EXPECT_GT(restarted[75], 3.0 * kept[75]);
}

TEST(RmgaTest, UnselectedPartIsReseededOverTheWholeBox) {
  // On a flat objective the re-seeded 40 % are uniform: they must span the box.
  const BatchObjective flat = [](const double*, int n, double* f) { std::fill(f, f + n, 0.0); };
  Rmga ga(Box6(), {}, 7);
  StopRule stop;
  stop.max_generations = 50;
  ga.Step(flat, stop);
  // After sorting with equal fitness the order is stable: the random ones are the last 24.
  const auto pop = ga.population();
  std::vector<double> xs;
  for (std::size_t i = 36; i < pop.size(); ++i) xs.push_back(ga.Decode(pop[i])[0]);
  const auto [mn, mx] = std::minmax_element(xs.begin(), xs.end());
  EXPECT_GT(*mx - *mn, 0.5 * 0.8);
}

TEST(RmgaTest, DeadlineInThePastRunsNoGeneration) {
  const std::vector<double> target = {0.5, 0, 0, 0, 0, 0};
  Rmga ga(Box6(), {}, 8);
  StopRule stop;
  stop.max_generations = 0;
  stop.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  const RmgaSummary s = ga.Step(Peak(&target, 0.1), stop);
  EXPECT_EQ(s.generations, 0);
  EXPECT_EQ(s.reason, StopReason::kDeadline);
  EXPECT_EQ(s.evaluations, 60);  // the carried population is still rescored
}

// A fake steady clock whose time moves only when the objective is called: each call (the
// rescoring, then one per generation) costs what `cost` says. What a deadline allows is then
// exact, whatever the machine's load.
struct FakeClock {
  using Clock = std::chrono::steady_clock;
  Clock::time_point now{};
  int calls = 0;
  TimeSource Source() {
    return [this] { return now; };
  }
  // `inner` scored, then the clock advanced by cost(call index).
  BatchObjective Costing(BatchObjective inner, std::function<Clock::duration(int)> cost) {
    return [this, inner, cost](const double* p, int n, double* f) {
      inner(p, n, f);
      now += cost(calls++);
    };
  }
};

TEST(RmgaTest, ADeadlineRunsExactlyTheGenerationsExpectedToEndByIt) {
  // 1 ms per call: the rescoring ends at 1 ms, generation k at (k + 1) ms. A deadline at
  // (m + 0.5) ms admits generation k while (k + 1) ms <= (m + 0.5) ms: m - 1 generations.
  using std::chrono::microseconds;
  const std::vector<double> target = {0.5, 0, 0, 0, 0, 0};
  for (const int budget_us : {500, 1500, 2500, 3500, 10500, 33500}) {
    FakeClock clock;
    Rmga ga(Box6(), {}, 11);
    StopRule stop;
    stop.max_generations = 0;
    stop.deadline = clock.now + microseconds(budget_us);
    stop.clock = clock.Source();
    const RmgaSummary s = ga.Step(clock.Costing(Peak(&target, 0.1), [](int) { return microseconds(1000); }), stop);
    const int expected = std::max(0, budget_us / 1000 - 1);
    EXPECT_EQ(s.generations, expected) << "budget " << budget_us << " us";
    EXPECT_EQ(s.reason, StopReason::kDeadline);
    EXPECT_EQ(s.evaluations, 60 + 59L * expected);
    EXPECT_EQ(clock.calls, 1 + expected);
    // It ended by the deadline (except a rescoring longer than the budget), and the next
    // generation would have passed it.
    if (expected > 0) {
      EXPECT_LE(clock.now, *stop.deadline);
    }
    EXPECT_GT(clock.now + microseconds(1000), *stop.deadline);
  }
}

TEST(RmgaTest, ADeadlineStopsWhenTheMeanGenerationWouldPassIt) {
  // Calls of 1-5 ms drawn at random; the stop rule of StopRule::deadline computed here in
  // exact integer nanoseconds: generation k + 1 starts iff end_k + mean <= deadline, where
  // mean is the mean of generations 1..k (for k = 0, the rescoring's duration). Deadlines lie
  // 1 ns past a whole millisecond, so that no case hangs on rounding.
  using std::chrono::nanoseconds;
  const std::vector<double> target = {0.5, 0, 0, 0, 0, 0};
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<int> cost_ms(1, 5), budget_ms(0, 80);
  int several = 0, overran = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<long long> cost_ns(200);
    for (auto& c : cost_ns) c = 1'000'000LL * cost_ms(rng);
    const long long deadline_ns = 1'000'000LL * budget_ms(rng) + 1;
    // The expected count.
    long long end_ns = cost_ns[0], sum_ns = cost_ns[0], count = 1;
    int expected = 0;
    while (end_ns * count + sum_ns <= deadline_ns * count) {  // end + sum / count <= deadline
      const long long c = cost_ns[expected + 1];
      end_ns += c;
      if (expected == 0) sum_ns = count = 0;  // from the first generation on, generations only
      sum_ns += c;
      ++count;
      ++expected;
    }
    FakeClock clock;
    Rmga ga(Box6(), {}, 100 + trial);
    StopRule stop;
    stop.max_generations = 0;
    stop.deadline = clock.now + nanoseconds(deadline_ns);
    stop.clock = clock.Source();
    const auto f = clock.Costing(Peak(&target, 0.1), [&](int k) { return nanoseconds(cost_ns[k]); });
    const RmgaSummary s = ga.Step(f, stop);
    ASSERT_EQ(s.generations, expected) << "trial " << trial << ", deadline " << deadline_ns << " ns";
    EXPECT_EQ(clock.now.time_since_epoch(), nanoseconds(end_ns)) << "trial " << trial;
    EXPECT_EQ(s.reason, StopReason::kDeadline);
    several += expected >= 3;
    overran += expected > 0 && end_ns > deadline_ns;
  }
  EXPECT_GT(several, 30);  // the trials were not all degenerate
  EXPECT_GT(overran, 0);   // a generation slower than the mean may pass the deadline, as documented
}

TEST(RmgaTest, AGenerationCountEndsTheStepBeforeTheDeadline) {
  // Both limits: whichever comes first (1 ms per call, 20.5 ms allow 19 generations).
  const std::vector<double> target = {0.5, 0, 0, 0, 0, 0};
  for (const int max_generations : {5, 19, 40}) {
    FakeClock clock;
    Rmga ga(Box6(), {}, 12);
    StopRule stop;
    stop.max_generations = max_generations;
    stop.deadline = clock.now + std::chrono::microseconds(20500);
    stop.clock = clock.Source();
    const RmgaSummary s =
        ga.Step(clock.Costing(Peak(&target, 0.1), [](int) { return std::chrono::milliseconds(1); }), stop);
    EXPECT_EQ(s.generations, std::min(max_generations, 19));
    EXPECT_EQ(s.reason, max_generations <= 19 ? StopReason::kGenerations : StopReason::kDeadline);
  }
}

TEST(RmgaTest, StopRuleWithoutLimitIsAnInvariantError) {
  Rmga ga(Box6(), {}, 9);
  StopRule stop;
  stop.max_generations = 0;
  const std::vector<double> target = {0.5, 0, 0, 0, 0, 0};
  EXPECT_THROW(ga.Step(Peak(&target, 0.1), stop), InvariantError);
}

TEST(RmgaTest, NonFiniteFitnessRanksLast) {
  const BatchObjective nan_half = [](const double* p, int n, double* f) {
    for (int k = 0; k < n; ++k) f[k] = p[k * 6] > 0.6 ? NAN : p[k * 6];
  };
  Rmga ga(Box6(), {}, 10);
  StopRule stop;
  stop.max_generations = 10;
  const RmgaSummary s = ga.Step(nan_half, stop);
  EXPECT_TRUE(std::isfinite(s.best_fitness));
  EXPECT_LE(s.best[0], 0.6);
}

TEST(RmgaTest, InjectKeepsOrderAndReplacesTheWorst) {
  const std::vector<double> target = {0.5, 0, 0, 0, 0, 0};
  Rmga ga(Box6(), {}, 11);
  StopRule stop;
  stop.max_generations = 3;
  ga.Step(Peak(&target, 0.1), stop);
  ga.Inject(target, 2.0);
  EXPECT_DOUBLE_EQ(ga.best().fitness, 2.0);
  EXPECT_LT(Distance(ga.Decode(ga.best()), target), 1e-3);
  EXPECT_EQ(ga.population().size(), 60u);
}

TEST(RmgaTest, FourDimensionalSearchWorks) {
  SearchBox b;
  b.lower = {0.2, -0.4, -0.2, -0.15};
  b.upper = {1.0, 0.4, 0.2, 0.15};
  const std::vector<double> target = {0.7, 0.12, -0.06, 0.05};
  Rmga ga(b, {}, 12);
  StopRule stop;
  stop.max_generations = 100;
  RmgaSummary s;
  for (int i = 0; i < 20; ++i) s = ga.Step(Peak(&target, 0.1), stop);
  EXPECT_LT(Distance(s.best, target), 0.005);
  EXPECT_EQ(ga.chromosome_bits(), 48);
}

}  // namespace
}  // namespace stereodock::optim
