// The blob + triangulation baseline's options (estimation::BlobEstimatorOptions) as a field
// table (params/field_table.h): names, units, ranges and docs declared once. No scenario keys
// (`estimator.kind: blob` runs it at these defaults); BlobEstimatorOptions::IsValid checks
// these ranges (its fitness through FitnessOptions') and docs/parameters.md's table is
// generated from it.
#pragma once

#include "stereodock/estimation/blob_estimator.h"
#include "stereodock/params/field_table.h"

namespace stereodock::estimation {

const params::Table<BlobEstimatorOptions>& BlobFields();

}  // namespace stereodock::estimation
