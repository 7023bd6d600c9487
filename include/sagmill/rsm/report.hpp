#pragma once
// The whole response-surface analysis sag_fit runs, and its two outputs: a text report
// in the manner of R rsm's summary and Design-Expert's ANOVA, and the JSON model file
// (format "sagmill-rsm-model" version 1; see docs/rsm.md for its keys).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sagmill/rsm/canonical.hpp"
#include "sagmill/rsm/fit.hpp"

namespace sagmill::rsm {

struct AnalysisOptions {
  ModelOrder order = ModelOrder::quadratic;
  Goal goal = Goal::maximize;
  double level = 0.95;           ///< confidence level of the intervals
  double ridge_threshold = 0.1;  ///< canonical threshold as a fraction of max |λ|
  nlohmann::json generator;      ///< provenance (io::provenance_json)
  std::string command;           ///< the command line, for the report header
};

struct Analysis {
  AnalysisOptions options;
  ResponseSurfaceFit fit;
  FitSummary summary;
  CanonicalAnalysis canonical;
  Optimum optimum;
};

/// Fit, fit summary, canonical analysis and optimum search.
Analysis analyse(const DesignData& data, const AnalysisOptions& options);

/// The model file. Non-finite and unavailable numbers are null.
nlohmann::json model_json(const Analysis& a);

/// The text report; its first line is the provenance comment.
std::string format_report(const Analysis& a);

}  // namespace sagmill::rsm
