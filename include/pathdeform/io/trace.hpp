#pragma once
/// trace.json of `pathdeform simulate` and the result.json of `pathdeform plan`
/// (documented in docs/scenario.md).

#include <nlohmann/json.hpp>

#include "pathdeform/io/scenario.hpp"
#include "pathdeform/planning/planner.hpp"
#include "pathdeform/sim/simulation.hpp"

namespace pathdeform::io {

/// status, message, model, scenario, trajectory {"t": [...], "q": [[...], ...]},
/// estimated_trajectory, planned_path, final_path, deformations [{t, sigma_a, sigma_b,
/// iterations, status, compute_time}], metrics {min_clearance, time_to_goal,
/// max_tracking_error, stops, max_bound_ratio, compute_time}, snapshots [{t, path}], and the
/// planning block when a plan was made.
nlohmann::json traceJson(const Scenario& scenario, const sim::Trace& trace,
                         const planning::PlanResult* plan = nullptr);

/// status (to_string(PlanStatus)), message, model, scenario, planning_time [s],
/// min_clearance [m], path {"s", "q"} (empty arrays when not planned), segments.
nlohmann::json planJson(const Scenario& scenario, const planning::PlanResult& plan);

/// The "planning" block of result.json (deform) and trace.json (simulate) when the scenario
/// was planned first: planJson without its path (the path is in the document already).
nlohmann::json planningJson(const Scenario& scenario, const planning::PlanResult& plan);

}  // namespace pathdeform::io
