// Real-time Multi-step GA: binary genes, two-point crossover, single-bit mutation,
// elitism and random re-seeding of the unselected part, population kept across frames.
#include "stereodock/optim/rmga.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stereodock/common/check.h"
#include "stereodock/optim/rmga_fields.h"

namespace stereodock::optim {

bool RmgaOptions::IsValid(std::string* why) const {
  // Every range is the field table's (rmga_fields.cc).
  return params::CheckFields(RmgaFields(), *this, why);
}

int RmgaOptions::num_selected() const {
  const int n = static_cast<int>(std::lround(selection_fraction * population_size));
  return std::clamp(n, 2, population_size);
}

const char* StopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kGenerations: return "generations";
    case StopReason::kDeadline: return "deadline";
  }
  return "unknown";
}

Rmga::Rmga(SearchBox box, RmgaOptions options, std::uint64_t seed)
    : box_(std::move(box)), options_(options), rng_(seed) {
  std::string why;
  if (!box_.IsValid(&why)) throw std::invalid_argument("RM-GA search box: " + why);
  if (box_.dim() > kMaxGenes)
    throw std::invalid_argument("RM-GA search box: at most 8 dimensions");
  if (!options_.IsValid(&why)) throw std::invalid_argument("RM-GA options: " + why);
  gene_max_ = (1u << options_.bits_per_gene) - 1u;
  population_.resize(options_.population_size);
  next_.resize(options_.population_size);
  params_scratch_.resize(static_cast<std::size_t>(options_.population_size) * box_.dim());
  fitness_scratch_.resize(options_.population_size);
  Randomize();
}

Rmga::Individual Rmga::RandomIndividual() {
  std::uniform_int_distribution<std::uint32_t> gene(0, gene_max_);
  Individual ind;
  for (int g = 0; g < box_.dim(); ++g) ind.genes[g] = static_cast<std::uint16_t>(gene(rng_));
  ind.fitness = -std::numeric_limits<double>::infinity();
  return ind;
}

void Rmga::Randomize() {
  for (auto& ind : population_) ind = RandomIndividual();
}

std::vector<double> Rmga::Decode(const Individual& ind) const {
  std::vector<double> x(box_.dim());
  for (int g = 0; g < box_.dim(); ++g) {
    x[g] = box_.lower[g] + (box_.upper[g] - box_.lower[g]) * ind.genes[g] / double(gene_max_);
  }
  return x;
}

Rmga::Individual Rmga::Encode(std::span<const double> x) const {
  STEREODOCK_CHECK(static_cast<int>(x.size()) == box_.dim());
  Individual ind;
  for (int g = 0; g < box_.dim(); ++g) {
    const double span = box_.upper[g] - box_.lower[g];
    const double u = span > 0.0 ? (x[g] - box_.lower[g]) / span : 0.0;
    const double q = std::round(std::clamp(u, 0.0, 1.0) * gene_max_);
    ind.genes[g] = static_cast<std::uint16_t>(q);
  }
  return ind;
}

void Rmga::Crossover(const Individual& a, const Individual& b, Individual* child) {
  // Two-point crossover on the concatenated chromosome (gene 0 first, MSB first):
  // bits [lo, hi) come from b, the rest from a.
  const int bits = options_.bits_per_gene;
  const int total = chromosome_bits();
  std::uniform_int_distribution<int> cut(0, total);
  int lo = cut(rng_), hi = cut(rng_);
  if (lo > hi) std::swap(lo, hi);
  for (int g = 0; g < box_.dim(); ++g) {
    const int g0 = g * bits, g1 = g0 + bits;
    const int s = std::max(lo, g0), e = std::min(hi, g1);
    std::uint32_t from_b = 0;  // mask of this gene's bits that come from b
    if (s < e) {
      // chromosome bit k maps to gene bit (bits - 1 - (k - g0)).
      const int top = bits - 1 - (s - g0), bottom = bits - 1 - (e - 1 - g0);
      from_b = ((1u << (top + 1)) - 1u) & ~((1u << bottom) - 1u);
    }
    child->genes[g] = static_cast<std::uint16_t>((a.genes[g] & ~from_b) | (b.genes[g] & from_b));
  }
}

void Rmga::Mutate(Individual* ind) {
  std::uniform_int_distribution<int> bit(0, chromosome_bits() - 1);
  const int k = bit(rng_);
  const int g = k / options_.bits_per_gene;
  const int b = options_.bits_per_gene - 1 - k % options_.bits_per_gene;
  ind->genes[g] = static_cast<std::uint16_t>(ind->genes[g] ^ (1u << b));
}

void Rmga::Evaluate(const BatchObjective& objective, int first, int count) {
  if (count <= 0) return;
  const int dim = box_.dim();
  for (int i = 0; i < count; ++i) {
    const auto x = Decode(population_[first + i]);
    std::copy(x.begin(), x.end(), params_scratch_.begin() + static_cast<std::ptrdiff_t>(i) * dim);
  }
  objective(params_scratch_.data(), count, fitness_scratch_.data());
  for (int i = 0; i < count; ++i) {
    const double f = fitness_scratch_[i];
    population_[first + i].fitness = std::isfinite(f) ? f : -std::numeric_limits<double>::infinity();
  }
}

void Rmga::SortByFitness() {
  std::stable_sort(population_.begin(), population_.end(),
                   [](const Individual& a, const Individual& b) { return a.fitness > b.fitness; });
}

RmgaSummary Rmga::Step(const BatchObjective& objective, const StopRule& stop) {
  STEREODOCK_CHECK_MSG(stop.max_generations > 0 || stop.deadline.has_value(),
                       "a stop rule needs a generation count or a deadline");
  using Clock = std::chrono::steady_clock;
  const auto now = [&stop] { return stop.clock ? stop.clock() : Clock::now(); };
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  const int n = options_.population_size;
  const int n_sel = options_.num_selected();
  const int n_elite = options_.elitism ? 1 : 0;

  RmgaSummary summary;
  const auto t0 = now();
  // The images changed: every carried individual is scored again.
  Evaluate(objective, 0, n);
  summary.evaluations += n;
  SortByFitness();
  // One reading per boundary: the end of one part is the start of the next, so the
  // measured durations leave nothing out (StopRule::deadline).
  auto t_end = now();
  double mean_gen_s = seconds(t_end - t0);

  std::uniform_int_distribution<int> parent(0, n_sel - 1);
  std::bernoulli_distribution mutate(options_.mutation_rate);
  while (true) {
    if (stop.max_generations > 0 && summary.generations >= stop.max_generations) {
      summary.reason = StopReason::kGenerations;
      break;
    }
    if (stop.deadline) {
      const auto expected_end =
          t_end + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(mean_gen_s));
      if (expected_end > *stop.deadline) {
        summary.reason = StopReason::kDeadline;
        break;
      }
    }
    const auto t_start = t_end;
    // Breed from the selected (fittest) fraction; population_ is sorted, best first.
    for (int i = 0; i < n_elite; ++i) next_[i] = population_[i];
    for (int i = n_elite; i < n_sel; ++i) {
      const int a = parent(rng_);
      int b = parent(rng_);
      while (b == a) b = parent(rng_);
      Crossover(population_[a], population_[b], &next_[i]);
      if (mutate(rng_)) Mutate(&next_[i]);
    }
    for (int i = n_sel; i < n; ++i) next_[i] = RandomIndividual();
    population_.swap(next_);
    Evaluate(objective, n_elite, n - n_elite);
    summary.evaluations += n - n_elite;
    SortByFitness();
    ++summary.generations;
    t_end = now();
    mean_gen_s += (seconds(t_end - t_start) - mean_gen_s) / summary.generations;
  }
  summary.best = Decode(population_.front());
  summary.best_fitness = population_.front().fitness;
  return summary;
}

void Rmga::Inject(std::span<const double> x, double fitness) {
  Individual ind = Encode(x);
  ind.fitness = fitness;
  population_.back() = ind;
  SortByFitness();
}

}  // namespace stereodock::optim
