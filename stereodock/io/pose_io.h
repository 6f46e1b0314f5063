// Poses at the edges: the CLI's "x,y,z,roll_deg,pitch_deg,yaw_deg" string and the pose JSON
// of docs/files.md ({"position_m": [...], "quaternion_wxyz": [...], "yaw_deg": ..., "fitness": ...,
// "detected": ..., "generations": ...}). Metres and radians inside, degrees only here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/geometry/pose.h"

namespace stereodock::io {

/// Parses "x,y,z,roll_deg,pitch_deg,yaw_deg": six finite numbers separated by commas
/// (spaces around them allowed), position in metres, angles in degrees, rotation
/// R = Rz(yaw) * Ry(pitch) * Rx(roll) (geometry::RotationFromRollPitchYaw). Returns H_T_M.
/// Throws stereodock::InputError(source, field, reason), e.g. reason "expected 6
/// comma-separated numbers x,y,z,roll_deg,pitch_deg,yaw_deg, got 5" or "pitch_deg: 'abc'
/// is not a number".
geometry::Isometry3 ParsePoseString(const std::string& text,
                                    const std::string& source = "command line",
                                    const std::string& field = "--pose");

/// The inverse of ParsePoseString (shortest round-trip decimals).
std::string FormatPoseString(const geometry::Isometry3& H_T_M);

/// Unit quaternion (w, x, y, z) of R with w >= 0.
Eigen::Vector4d QuaternionWxyz(const geometry::Mat3& R);

/// {"position_m": [x, y, z], "quaternion_wxyz": [w, x, y, z], "roll_deg", "pitch_deg",
/// "yaw_deg"} of H_T_M (w >= 0; angles of geometry::RollPitchYaw).
nlohmann::ordered_json PoseToJson(const geometry::Isometry3& H_T_M);

/// The pose JSON (docs/files.md) of one estimator result, keys in this order: position_m,
/// quaternion_wxyz, yaw_deg, fitness, detected, generations, then roll_deg, pitch_deg,
/// refined, evaluations, and the RM-GA's own best before refinement (ga_fitness,
/// ga_position_m, ga_quaternion_wxyz). Callers append more keys (frames, time_ms, ...).
nlohmann::ordered_json EstimateToJson(const estimation::FrameEstimate& estimate);

/// The fields of a pose JSON that a consumer needs.
struct PoseRecord {
  geometry::Isometry3 H_T_M = geometry::Isometry3::Identity();
  double fitness = 0.0;
  bool detected = false;
  int generations = 0;
};

/// Reads position_m, quaternion_wxyz (normalised), fitness, detected and generations.
/// Throws stereodock::InputError(source, key, reason) when one is missing or malformed.
PoseRecord ParsePoseJson(const nlohmann::json& j, const std::string& source);

}  // namespace stereodock::io
