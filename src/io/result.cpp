// result.json: the record of a deformation run as JSON (format in docs/scenario.md).

#include "pathdeform/io/result.hpp"

#include <cmath>

#include "pathdeform/io/settings_schema.hpp"

namespace pathdeform::io {

namespace {

/// A number, or null when it is not finite (JSON has no NaN or infinity).
nlohmann::json number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

nlohmann::json metricsJson(const PathMetrics& m) {
  return {
      {"min_clearance", number(m.min_clearance)},
      {"endpoint_error", number(m.endpoint_error)},
      {"max_nonholonomic_deviation", number(m.max_nonholonomic_deviation)},
      {"bounds_satisfied", m.bounds_satisfied},
  };
}

}  // namespace

nlohmann::json pathJson(const Path& path) {
  nlohmann::json s = nlohmann::json::array();
  nlohmann::json q = nlohmann::json::array();
  for (int j = 0; j < path.sampleCount(); ++j) {
    s.push_back(number(path.s(j)));
    nlohmann::json row = nlohmann::json::array();
    for (int i = 0; i < path.n(); ++i) row.push_back(number(path.samples()(i, j)));
    q.push_back(std::move(row));
  }
  return {{"s", std::move(s)}, {"q", std::move(q)}};
}

nlohmann::json reportJson(const IterationReport& r) {
  return {
      {"iteration", r.iteration},
      {"potential", number(r.potential)},
      {"potential_monitor", number(r.potential_monitor)},
      {"step", number(r.step)},
      {"correction_step", number(r.correction_step)},
      {"eta_norm", number(r.eta_norm)},
      {"colliding_samples", r.colliding_samples},
      {"min_clearance", number(r.min_clearance)},
      {"boundary_residual", number(r.boundary_residual)},
      {"sigma_min", number(r.sigma_min)},
      {"max_u_perp", number(r.max_u_perp)},
      {"predicted_decrease", number(r.predicted_decrease)},
  };
}

nlohmann::json resultJson(const Scenario& scenario, const DeformationRecord& record) {
  nlohmann::json history = nlohmann::json::array();
  for (const auto& report : record.history) history.push_back(reportJson(report));
  nlohmann::json result = {
      {"status", to_string(record.result.status)},
      {"message", record.result.message},
      {"iterations", record.result.iterations},
      {"model", scenario.model ? scenario.model->name() : std::string()},
      {"coordinates",
       scenario.model ? scenario.model->coordinateNames() : std::vector<std::string>{}},
      {"scenario", scenario.name},
      {"compute_time", number(record.compute_time)},
      {"initial_path", pathJson(record.initial)},
      {"path", pathJson(record.final)},
      {"metrics", metricsJson(record.metrics)},
      {"history", std::move(history)},
      {"settings", settingsJson(scenario.settings)},
  };
  return result;
}

}  // namespace pathdeform::io
