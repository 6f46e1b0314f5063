// The estimator's library options (RefineOptions, RmgaOptions, SearchSpace, MaskOptions,
// FrameGuardOptions, FitnessOptions, EstimatorOptions' own members, MotionPredictionOptions,
// IdealViewOptions, BlobEstimatorOptions) check their ranges through their field tables (params::CheckFields).
// Property: each IsValid accepts and refuses exactly what its hand-written check did before
// the tables (kept below as the reference), on every field at and around the ends of its
// range and on seeded random mixes of such values; non-finite values aside, which a table
// always refuses (a hand-written `x > 0` let +inf through, and NaN where a key had no check:
// RefineOptions::acquire_below).
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/estimation/blob_fields.h"
#include "stereodock/estimation/estimator_options_fields.h"
#include "stereodock/estimation/fitness_fields.h"
#include "stereodock/estimation/frame_guard_fields.h"
#include "stereodock/estimation/refine_fields.h"
#include "stereodock/estimation/search_space_fields.h"
#include "stereodock/optim/rmga_fields.h"
#include "stereodock/vision/mask_fields.h"

namespace stereodock::estimation {
namespace {

// ---- the checks as they were written by hand (078b4d8) ----

bool LegacyRefineValid(const RefineOptions& o) {
  if (o.profile_directions < 8) return false;
  if (!(o.profile_step_px > 0.0 && o.profile_step_px <= 2.0)) return false;
  if (!(o.window_fraction > 0.0)) return false;
  if (!(o.window_min_px > 0.0)) return false;
  if (o.iterations < 1) return false;
  if (!(o.converged_m >= 0.0)) return false;
  if (!(o.huber_px > 0.0)) return false;
  if (!(o.radius_prior_sigma > 0.0)) return false;
  if (o.min_edges_per_camera < 3) return false;
  if (!(o.max_correction_m > 0.0)) return false;
  if (!(o.acquire_lateral_m > 0.0 && o.acquire_depth_m > 0.0)) return false;
  if (o.acquire_grid < 3) return false;
  if (o.acquire_levels < 1) return false;
  if (!(o.max_fit_rms_m > 0.0)) return false;
  if (!(o.partial_min_coverage >= 0.0 && o.partial_min_coverage <= 1.0)) return false;
  if (!(o.partial_max_rms_px > 0.0)) return false;
  if (!(o.partial_pair_tol_m > 0.0)) return false;
  if (!(o.partial_max_rms_frac >= 0.0 && o.partial_max_rms_frac < 1.0)) return false;
  if (!(o.partial_max_tilt_deg > 0.0 && o.partial_max_tilt_deg <= 180.0)) return false;
  if (!(o.colour_edge_window_fraction > 0.0)) return false;
  if (!(o.colour_edge_min_px >= 0.5 && o.colour_edge_max_px >= o.colour_edge_min_px)) return false;
  if (!(o.colour_edge_min_contrast_dn >= 0.0)) return false;
  if (!(o.colour_edge_max_shift_px > 0.0)) return false;
  // camera_tone came after 078b4d8 with its table rows: a gamma in 0.2..5 for either camera.
  for (const ToneResponse& t : o.camera_tone)
    if (!(t.gamma >= 0.2 && t.gamma <= 5.0)) return false;
  if (!(o.colour_edge_plateau_gap_px >= 0.25 && o.colour_edge_plateau_width_px >= 0.0)) return false;
  if (!(o.colour_edge_local_passes >= 0 && o.colour_edge_local_passes <= 8)) return false;
  if (!(o.colour_edge_limb_max >= 0.0 && o.colour_edge_limb_max < 1.0)) return false;
  if (!(o.colour_edge_limb_neighbours >= 1 && o.colour_edge_limb_neighbours <= 36)) return false;
  if (!(o.colour_edge_max_smear > 0.0)) return false;
  if (!(o.colour_edge_clip_dn > 0.0 && o.colour_edge_clip_dn <= 255.0)) return false;
  if (!(o.colour_edge_max_clipped >= 0.0 && o.colour_edge_max_clipped <= 1.0)) return false;
  if (!(o.partial_turn_max_deg > 0.0 && o.partial_turn_max_deg <= 90.0)) return false;
  if (o.partial_turn_min_edges < 3) return false;
  if (!(o.partial_turn_max_outside_fraction >= 0.0 && o.partial_turn_max_outside_fraction <= 1.0)) return false;
  if (o.partial_roll != PartialRoll::kLevel && o.partial_roll != PartialRoll::kInitial) return false;
  return true;
}

bool LegacyRmgaValid(const optim::RmgaOptions& o) {
  if (o.population_size < 3) return false;
  if (o.bits_per_gene < 1 || o.bits_per_gene > 16) return false;
  if (!(o.selection_fraction > 0.0 && o.selection_fraction <= 1.0)) return false;
  if (!(o.mutation_rate >= 0.0 && o.mutation_rate <= 1.0)) return false;
  return true;
}

bool LegacySearchSpaceValid(const SearchSpace& s) {
  for (double v : {s.x_min_m, s.x_max_m, s.y_min_m, s.y_max_m, s.z_min_m, s.z_max_m, s.epsilon_max})
    if (!std::isfinite(v)) return false;
  if (!(s.x_min_m < s.x_max_m)) return false;
  if (!(s.x_min_m > 0.0)) return false;
  if (!(s.y_min_m < s.y_max_m)) return false;
  if (!(s.z_min_m < s.z_max_m)) return false;
  if (!(s.epsilon_max > 0.0 && s.epsilon_max < 0.5)) return false;
  return true;
}

bool LegacyMaskValid(const vision::MaskOptions& o) {
  if (o.stats_step_px < 1 || o.stats_step_px > 64) return false;
  if (!(o.white_balance_strength >= 0.0 && o.white_balance_strength <= 1.0)) return false;
  if (!(o.max_gain >= 1.0 && o.max_gain <= 1.95)) return false;
  if (!(o.min_saturation >= 0.0 && o.min_saturation <= 0.99)) return false;
  if (!(o.grey_factor >= 0.0 && o.grey_factor <= 4.0)) return false;
  if (!(o.grey_hue_margin_deg >= 0.0 && o.grey_hue_margin_deg <= 180.0)) return false;
  if (!(o.noise_factor >= 0.0 && o.noise_factor <= 20.0)) return false;
  if (!(o.min_chroma_dn >= 0.0 && o.min_chroma_dn <= 128.0)) return false;
  if (!(o.value_fraction >= 0.0 && o.value_fraction <= 1.0)) return false;
  if (!(o.grey_surface_area_fraction >= 0.0 && o.grey_surface_area_fraction <= 1.0)) return false;
  return true;
}

bool LegacyFrameGuardValid(const FrameGuardOptions& o) {
  return o.black_max_mean >= 0.0 && o.black_max_mean < 255.0 && o.frozen_after >= 1;
}

// ---- and those of the second round of tables (ba294ee) ----

bool LegacyFitnessValid(const FitnessOptions& o) {
  if (o.inner_points < 1 || o.inner_points > 4096) return false;
  if (o.outer_points < 1 || o.outer_points > 4096) return false;
  if (!(o.outer_scale > 1.0 && o.outer_scale <= 4.0)) return false;
  if (!(o.outer_weight >= 0.0 && std::isfinite(o.outer_weight))) return false;
  return true;
}

bool LegacyPredictionValid(const MotionPredictionOptions& o) {
  return o.max_gap_s > 0.0 && std::isfinite(o.max_gap_s) && o.frame_period_s > 0.0 && std::isfinite(o.frame_period_s);
}

bool LegacyIdealViewValid(const IdealViewOptions& o) {
  return o.max_scale >= 1.0 && o.max_scale <= 4.0 && o.max_half_angle_deg > 10.0 && o.max_half_angle_deg < 89.0;
}

// EstimatorOptions' own members (its nested structs at their defaults here).
bool LegacyEstimatorOwnValid(const EstimatorOptions& o) {
  if (!(o.detection_threshold > -1.0 && o.detection_threshold <= 1.0)) return false;
  if (!(o.unconfirmed_detection_threshold >= 0.0 && o.unconfirmed_detection_threshold <= 1.0)) return false;
  if (!(o.refine_min_fitness > -1.0 && o.refine_min_fitness <= 1.0)) return false;
  if (!(o.partial_missing_min_fitness >= -1.0 && o.partial_missing_min_fitness <= 1.0)) return false;
  if (!(o.partial_missing_max_other >= -1.0 && o.partial_missing_max_other <= 1.0)) return false;
  if (!(o.boundary_margin_fraction >= 0.0 && o.boundary_margin_fraction < 0.5)) return false;
  if (o.threads < 1 || o.threads > 64) return false;
  return true;
}

bool LegacyBlobValid(const BlobEstimatorOptions& o) {
  if (o.min_area_px < 1) return false;
  if (o.candidates_per_colour < 1 || o.candidates_per_colour > 8) return false;
  if (!(o.epipolar_band_px >= 0.0 && std::isfinite(o.epipolar_band_px))) return false;
  if (o.centre != BlobCentre::kMoments && o.centre != BlobCentre::kEnclosingCircle && o.centre != BlobCentre::kAuto)
    return false;
  if (!(o.auto_fill_ratio > 0.0 && o.auto_fill_ratio <= 1.0)) return false;
  if (o.bias_iterations < 0 || o.bias_iterations > 20) return false;
  if (!(o.distance_tolerance_m > 0.0 && std::isfinite(o.distance_tolerance_m))) return false;
  if (!(o.max_reprojection_px > 0.0 && std::isfinite(o.max_reprojection_px))) return false;
  if (!(o.min_depth_m > 0.0 && std::isfinite(o.min_depth_m))) return false;
  if (!(o.max_fit_rms_m > 0.0 && std::isfinite(o.max_fit_rms_m))) return false;
  if (!(o.detection_threshold > -1.0 && o.detection_threshold <= 1.0)) return false;
  return LegacyFitnessValid(o.fitness);
}

// ---- the property ----

// Values worth trying for a field: the ends of its range and just beside them, zero, ±1, the
// default, a large value, NaN for a real (in member units; integers truncated by the setter).
template <typename S>
std::vector<double> Probes(const params::Field<S>& f) {
  if (f.kind == params::Kind::kBool) return {0.0, 1.0};
  if (f.kind == params::Kind::kChoice) {
    std::vector<double> v;
    for (std::size_t i = 0; i < f.choices.size(); ++i) v.push_back(static_cast<double>(i));
    return v;
  }
  const params::Range r = f.MemberRange();
  const double step = f.kind == params::Kind::kInteger ? 1.0 : 1e-9;
  std::vector<double> v = {0.0, 1.0, -1.0, 0.5, f.get(S{}), 1e6};
  if (f.kind == params::Kind::kNumber) v.push_back(std::nan(""));  // an integer member cannot hold one
  for (double end : {r.min, r.max}) {
    if (!std::isfinite(end)) continue;
    for (double d : {-step, 0.0, step}) v.push_back(end + d);
  }
  return v;
}

template <typename S>
void ExpectSameVerdicts(const params::Table<S>& table, const std::function<bool(const S&)>& legacy) {
  std::string why;
  ASSERT_TRUE(S{}.IsValid(&why)) << why;
  // Each field alone at each probe.
  for (const params::Field<S>& f : table) {
    for (double v : Probes(f)) {
      S s{};
      f.set(s, v);
      if (std::isnan(v)) EXPECT_FALSE(s.IsValid(&why)) << f.key << " = NaN";  // refused, unlike `x >= a` checks
      else EXPECT_EQ(s.IsValid(&why), legacy(s)) << f.key << " = " << v << ": " << why;
    }
  }
  // Several fields at once (the cross-field checks), seeded.
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 400; ++trial) {
    S s{};
    bool nan = false;
    for (const params::Field<S>& f : table) {
      if (std::uniform_int_distribution<int>(0, 3)(rng) != 0) continue;
      const std::vector<double> p = Probes(f);
      const double v = p[std::uniform_int_distribution<std::size_t>(0, p.size() - 1)(rng)];
      f.set(s, v);
      nan = nan || std::isnan(v);
    }
    if (nan) EXPECT_FALSE(s.IsValid(&why)) << "trial " << trial;
    else EXPECT_EQ(s.IsValid(&why), legacy(s)) << "trial " << trial << ": " << why;
  }
}

TEST(OptionFieldsTest, RefineOptionsAcceptWhatTheyAcceptedBefore) {
  ExpectSameVerdicts<RefineOptions>(RefineFields(), LegacyRefineValid);
}
TEST(OptionFieldsTest, RmgaOptionsAcceptWhatTheyAcceptedBefore) {
  ExpectSameVerdicts<optim::RmgaOptions>(optim::RmgaFields(), LegacyRmgaValid);
}
TEST(OptionFieldsTest, SearchSpaceAcceptsWhatItAcceptedBefore) {
  ExpectSameVerdicts<SearchSpace>(SearchSpaceFields(), LegacySearchSpaceValid);
}
TEST(OptionFieldsTest, MaskOptionsAcceptWhatTheyAcceptedBefore) {
  ExpectSameVerdicts<vision::MaskOptions>(vision::MaskFields(), LegacyMaskValid);
}
TEST(OptionFieldsTest, FrameGuardOptionsAcceptWhatTheyAcceptedBefore) {
  ExpectSameVerdicts<FrameGuardOptions>(FrameGuardFields(), LegacyFrameGuardValid);
}
TEST(OptionFieldsTest, FitnessOptionsAcceptWhatTheyAcceptedBefore) {
  ExpectSameVerdicts<FitnessOptions>(FitnessFields(), LegacyFitnessValid);
}
TEST(OptionFieldsTest, MotionPredictionOptionsAcceptWhatTheyAcceptedBefore) {
  ExpectSameVerdicts<MotionPredictionOptions>(MotionPredictionFields(), LegacyPredictionValid);
}
TEST(OptionFieldsTest, IdealViewOptionsAcceptWhatTheyAcceptedBefore) {
  ExpectSameVerdicts<IdealViewOptions>(IdealViewFields(), LegacyIdealViewValid);
}
TEST(OptionFieldsTest, EstimatorOptionsAcceptWhatTheyAcceptedBefore) {
  ExpectSameVerdicts<EstimatorOptions>(EstimatorOptionsFields(), LegacyEstimatorOwnValid);
}
TEST(OptionFieldsTest, BlobEstimatorOptionsAcceptWhatTheyAcceptedBefore) {
  ExpectSameVerdicts<BlobEstimatorOptions>(BlobFields(), LegacyBlobValid);
}

// The one difference, documented in docs/parameters.md: an infinity is refused by the table.
// (NaN likewise, above.)
TEST(OptionFieldsTest, InfinitiesAreRefused) {
  RefineOptions o;
  o.window_fraction = std::numeric_limits<double>::infinity();
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("window_fraction"), std::string::npos) << why;
}

// Every member reached by a table is a different one: setting a field's value changes what
// that field (and only it) reads.
template <typename S>
void ExpectDistinctMembers(const params::Table<S>& table) {
  for (const params::Field<S>& f : table) {
    S s{};
    const double before = f.get(s);
    const double other = f.kind == params::Kind::kBool || f.kind == params::Kind::kChoice ? 1.0 - before
                                                                                          : before + 1.0;
    f.set(s, other);
    EXPECT_EQ(f.get(s), other) << f.key;
    for (const params::Field<S>& g : table) {
      if (&g != &f) {
        EXPECT_EQ(g.get(s), g.get(S{})) << f.key << " moved " << g.key;
      }
    }
  }
}

TEST(OptionFieldsTest, EachKeyIsItsOwnMember) {
  ExpectDistinctMembers(RefineFields());
  ExpectDistinctMembers(optim::RmgaFields());
  ExpectDistinctMembers(SearchSpaceFields());
  ExpectDistinctMembers(vision::MaskFields());
  ExpectDistinctMembers(FrameGuardFields());
  ExpectDistinctMembers(FitnessFields());
  ExpectDistinctMembers(EstimatorOptionsFields());
  ExpectDistinctMembers(MotionPredictionFields());
  ExpectDistinctMembers(IdealViewFields());
  ExpectDistinctMembers(BlobFields());
}

}  // namespace
}  // namespace stereodock::estimation
