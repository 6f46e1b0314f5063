// Real-time Multi-step GA (paper §4.2, Table 2; docs/fitness.md §3): a small binary-coded GA that
// runs as many generations as fit in one video frame and keeps its population from frame
// to frame, so that the search tracks a moving optimum. Generic: maximises any
// BatchObjective over a SearchBox.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "stereodock/optim/search_box.h"

namespace stereodock::optim {

/// Parameters of the RM-GA, defaults from paper Table 2.
struct RmgaOptions {
  int population_size = 60;        ///< individuals
  int bits_per_gene = 12;          ///< each gene is an unsigned binary integer of this width
  double selection_fraction = 0.6; ///< the fittest fraction that breeds (elite included)
  double mutation_rate = 0.1;      ///< probability that an offspring has one random bit flipped
  bool elitism = true;             ///< the best individual passes unchanged

  bool IsValid(std::string* why) const;
  /// Number of breeding individuals: round(selection_fraction * population_size), >= 2.
  int num_selected() const;
};

/// Where a deadline's "now" comes from: a function returning the current time of
/// std::chrono::steady_clock. Empty: std::chrono::steady_clock::now (the real clock). Tests
/// pass a fake clock whose time moves only as they say (e.g. a fixed step per fitness
/// evaluation), so that what a time budget allows is exact and independent of the machine.
/// Called only on the thread that runs the step.
using TimeSource = std::function<std::chrono::steady_clock::time_point()>;

/// When one frame's evolution stops. The first condition reached ends it.
struct StopRule {
  /// Fixed generation count (reproducible runs); <= 0 means "no limit, use the deadline".
  int max_generations = 9;
  /// Wall-clock deadline, read on `clock`. A generation starts only if it is expected to
  /// end by the deadline: now + expected duration <= deadline, where the expected duration
  /// is the mean of this step's generations so far (before the first: the duration of the
  /// rescoring of the carried population). The clock is read once before the rescoring and
  /// once at the end of each part (rescoring, every generation), so a generation's measured
  /// duration is everything between two readings. With generations of constant duration the
  /// step therefore ends by the deadline, and less than one generation before it.
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// The clock of `deadline` (empty: the real steady clock).
  TimeSource clock;
};

/// Why a frame's evolution stopped.
enum class StopReason {
  kGenerations,  ///< max_generations reached
  kDeadline,     ///< the next generation would not finish before the deadline
};
const char* StopReasonName(StopReason r);

/// Outcome of one frame (Ceres-style summary).
struct RmgaSummary {
  std::vector<double> best;   ///< decoded best candidate
  double best_fitness = 0.0;
  int generations = 0;        ///< generations bred and evaluated this frame
  long evaluations = 0;       ///< objective evaluations this frame (rescoring included)
  StopReason reason = StopReason::kGenerations;
};

/// The RM-GA with its persistent population.
///
/// Each frame (Step): the carried population is rescored on the new objective; then each
/// generation (1) sorts by fitness, (2) keeps the elite unchanged, (3) fills the rest of
/// the selected fraction with two-point-crossover offspring of two distinct parents drawn
/// uniformly from the selected fraction, each mutated with probability mutation_rate by a
/// single bit flip, and (4) re-seeds the remaining individuals uniformly over the box, so
/// that a new peak anywhere is found. Only new individuals are evaluated.
class Rmga {
 public:
  static constexpr int kMaxGenes = 8;

  struct Individual {
    std::array<std::uint16_t, kMaxGenes> genes{};
    double fitness = 0.0;
  };

  /// Throws std::invalid_argument when `box` or `options` is invalid.
  Rmga(SearchBox box, RmgaOptions options, std::uint64_t seed);

  /// Evolve on one frame's objective until `stop` says so.
  RmgaSummary Step(const BatchObjective& objective, const StopRule& stop);

  /// Population sorted by fitness, best first, as of the end of the last Step.
  std::span<const Individual> population() const { return population_; }
  const Individual& best() const { return population_.front(); }

  /// Decode an individual into a point of the box.
  std::vector<double> Decode(const Individual& ind) const;
  /// Nearest individual to `x` (clamped into the box).
  Individual Encode(std::span<const double> x) const;

  /// Put `x` with its known fitness into the population in place of the worst
  /// individual, keeping the order (used to carry a refined pose to the next frame).
  void Inject(std::span<const double> x, double fitness);

  /// Replace the whole population with uniformly random individuals.
  void Randomize();

  const SearchBox& box() const { return box_; }
  const RmgaOptions& options() const { return options_; }
  int chromosome_bits() const { return box_.dim() * options_.bits_per_gene; }

 private:
  Individual RandomIndividual();
  void Crossover(const Individual& a, const Individual& b, Individual* child);
  void Mutate(Individual* ind);
  void Evaluate(const BatchObjective& objective, int first, int count);
  void SortByFitness();

  SearchBox box_;
  RmgaOptions options_;
  std::mt19937_64 rng_;
  std::vector<Individual> population_;
  std::vector<Individual> next_;
  std::vector<double> params_scratch_;
  std::vector<double> fitness_scratch_;
  std::uint32_t gene_max_ = 0;
};

}  // namespace stereodock::optim
