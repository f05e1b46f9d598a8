#pragma once
// The first step of every command that works on a point file: read it, analyse it (sections
// 3-6) with progress, and optionally orient the normals outward (libreconstruct). One place, so
// that analyze, normals, orient, smooth, soup, repair and reconstruct treat input alike.

#include "commands.hpp"

#include "onering/analysis/point_analysis.hpp"
#include "onering/core/io/point_io.hpp"
#include "onering/reconstruct/orientation.hpp"

#include <optional>
#include <string>

namespace onering::cli {

struct AnalysedInput {
  io::ReadResult read;
  PointAnalysis analysis;
  std::optional<OrientationResult> orientation;  ///< set by orient_input
  AnalysisReport report;                         ///< the analysis' counts (noise refit, statuses)
  double read_seconds = 0, analysis_seconds = 0;
};

/// Reads o.input (InputError names the file) and analyses it; `label` names the progress line.
AnalysedInput read_and_analyse(const AnalysisInput& o, const char* label);

/// Orients the analysis' normals outward with o.orientation (progress line "orient") and writes
/// them into it.
void orient_input(AnalysedInput& a, const AnalysisInput& o);

/// The analysis summary on stdout: classes, confidence, ring size, statuses, duplicates, the noise refit.
void print_analysis_summary(const PointAnalysis& a, const AnalysisReport& report);

/// "N points could not be oriented with confidence" and the components, on stdout.
void print_orientation_summary(const OrientationResult& o);

/// The same as a JSON object, for the --report files of the commands that orient.
std::string orientation_json(const OrientationResult& o);

}  // namespace onering::cli
