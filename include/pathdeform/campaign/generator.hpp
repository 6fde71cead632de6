#pragma once
/// Random, reproducible campaign scenarios (issue 6). Every case is a function of
/// (campaign seed, model, index) alone, so that its outcome does not depend on which thread
/// runs it or in which order. The ranges of every random quantity are in docs/reliability.md.
///
/// Deformation cases are feasible by construction: a reference path R is drawn first (turns,
/// reversals, turns on the spot), a perturbed initial path P is made from it by a lateral
/// bump on one stretch, admissible and with the same endpoints, and obstacles are placed so
/// that they touch P's footprints, stay clear of R's swept footprints by clearance + 0.05 m,
/// and do not lie between R and P. R is then a collision-free path homotopic to P.
/// Closed-loop cases drive a straight corridor whose walls are known, with unknown boxes on
/// the path that always leave a gap wider than the robot.

#include <cstdint>
#include <string>
#include <vector>

#include "pathdeform/check/checker.hpp"
#include "pathdeform/io/scenario.hpp"

namespace pathdeform::campaign {

/// How a case is run and judged.
enum class CaseKind {
  Deform,      ///< offline deformation of P; success = collision_free
  ClosedLoop,  ///< reactive simulation (sim::simulate); success = goal_reached
};
/// "deform", "closed_loop".
std::string to_string(CaseKind kind);

/// The models a campaign knows: "unicycle", "trailer", "car".
const std::vector<std::string>& campaignModels();

struct GeneratorSettings {
  /// One case in this many is a closed-loop simulation (index % every == every - 1); 0: none.
  int closed_loop_every = 20;
};

/// The kind of case `index`: closed loop when index % closed_loop_every == closed_loop_every - 1.
CaseKind caseKind(int index, const GeneratorSettings& settings);

/// One generated case: the scenario to run and what the checker needs.
struct GeneratedCase {
  std::string model;  ///< "unicycle", "trailer", "car"
  int index = 0;
  std::uint64_t seed = 0;  ///< the case's own seed
  CaseKind kind = CaseKind::Deform;
  io::Scenario scenario;  ///< name "<model>_<index>"; everything a scenario file can hold
  check::World truth;     ///< the true obstacles: what the checker tests against
  Path reference;         ///< deform: the free reference path R (same endpoints as P)
  double reference_clearance = 0.0;  ///< deform: exact clearance of R from `truth` [m]
  int obstacles_on_path = 0;         ///< obstacles touching P (deform) or the planned path
};

/// The case's seed, a hash of (seed, model, index).
std::uint64_t caseSeed(std::uint64_t seed, const std::string& model, int index);

/// Generates case `index` of `model` for a campaign seed. Throws std::invalid_argument for an
/// unknown model.
GeneratedCase generateCase(const std::string& model, std::uint64_t seed, int index,
                           const GeneratorSettings& settings = {});

}  // namespace pathdeform::campaign
