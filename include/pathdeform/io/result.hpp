#pragma once
/// result.json (documented in docs/scenario.md).

#include <nlohmann/json.hpp>

#include "pathdeform/io/scenario.hpp"
#include "pathdeform/record.hpp"

namespace pathdeform::io {

/// {"s": [...], "q": [[...], ...]} with every sample.
nlohmann::json pathJson(const Path& path);
/// One history entry.
nlohmann::json reportJson(const IterationReport& report);
/// The whole result document: status, iterations, model, initial_path, path, metrics,
/// history, settings, message.
nlohmann::json resultJson(const Scenario& scenario, const DeformationRecord& record);

}  // namespace pathdeform::io
