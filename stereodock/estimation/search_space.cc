// Search space of the RM-GA and the candidate <-> pose mapping.
#include "stereodock/estimation/search_space.h"

#include <cmath>

#include "stereodock/estimation/search_space_fields.h"

namespace stereodock::estimation {

using geometry::Isometry3;
using geometry::PoseParams;
using geometry::Vec3;

bool SearchSpace::IsValid(std::string* why) const {
  // Every range is the field table's (search_space_fields.cc); the order of the bounds by hand.
  if (!params::CheckFields(SearchSpaceFields(), *this, why)) return false;
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(x_min_m < x_max_m)) return fail("x_min_m must be below x_max_m");
  if (!(y_min_m < y_max_m)) return fail("y_min_m must be below y_max_m");
  if (!(z_min_m < z_max_m)) return fail("z_min_m must be below z_max_m");
  return true;
}

optim::SearchBox SearchSpace::Box() const {
  optim::SearchBox b;
  b.lower = {x_min_m, y_min_m, z_min_m};
  b.upper = {x_max_m, y_max_m, z_max_m};
  const int n_eps = dof == SearchDof::kSix ? 3 : 1;
  for (int i = 0; i < n_eps; ++i) {
    b.lower.push_back(-epsilon_max);
    b.upper.push_back(epsilon_max);
  }
  return b;
}

Isometry3 SearchSpace::ToPose(const double* p) const {
  PoseParams pp;
  pp.position_m = Vec3(p[0], p[1], p[2]);
  pp.epsilon = dof == SearchDof::kSix ? Vec3(p[3], p[4], p[5]) : Vec3(0.0, 0.0, p[3]);
  return geometry::ToIsometry(pp);
}

std::vector<double> SearchSpace::FromPose(const Isometry3& H_T_M) const {
  const PoseParams pp = geometry::FromIsometry(H_T_M);
  std::vector<double> v = {pp.position_m.x(), pp.position_m.y(), pp.position_m.z()};
  if (dof == SearchDof::kSix) {
    v.insert(v.end(), {pp.epsilon.x(), pp.epsilon.y(), pp.epsilon.z()});
  } else {
    v.push_back(pp.epsilon.z());
  }
  return v;
}

bool SearchSpace::Contains(const Isometry3& H_T_M) const {
  const auto v = FromPose(H_T_M);
  const auto b = Box();
  for (int i = 0; i < b.dim(); ++i)
    if (v[i] < b.lower[i] || v[i] > b.upper[i]) return false;
  return true;
}

}  // namespace stereodock::estimation
