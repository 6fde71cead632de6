// The adversarial generator: "a success is a proof" (issue 20).
//
// Seeded generation of WELL-FORMED but extreme scenario files for the three built-in models
// (extreme path steps, segment lengths and inputs, two-row and sideways `samples`, eta_max
// from 1e-6 to 1e308, d0, d1, clearance, thin walls, large polygons around the robot, far
// points, tiny and huge turning radii, coarse planner steps, simulation dt and timeout
// extremes, angles like 1e10, small generated maps). Each scenario is run through the real
// command line (`pathdeform deform`, `plan` when it has a goal, `simulate`) as a child
// process with a wall-clock bound, and the test asserts:
//
//  * the exit status is 0, 1 or 2 (no crash, no signal, no 3) and the child ends in time;
//  * exit 2 writes nothing; exit 1 writes its JSON with a non-success status;
//  * every exit 0 is a proof: the written result (result.json's path, trace.json's driven
//    trajectory) is accepted by the independent checker (include/pathdeform/check) against
//    the scenario's true world, with the motion between configurations subdivided so that no
//    body point moves more than kMotionResolution between two checked configurations; a
//    deformed or planned path also has max |u_perp| <= the documented admissibility tolerance
//    (DeformationSettings::admissibility_tolerance) and keeps its endpoints; a plan starts at
//    `path.start` and ends at `path.goal`; a simulation that reached its goal ends within
//    `simulation.goal_tolerance` of the path's end and of `path.goal`.
//
// The corpus (tests/robustness/adversarial_corpus/*.yaml: the classes and the minimal
// reproducers the generator found) is replayed on every run. A failing generated scenario is
// written, with its reason, to the failure folder (PATHDEFORM_ADVERSARIAL_FAILURES, default
// BUILD/tests/robustness/adversarial_failures) together with a reduced version (optional
// entries and list items removed while the same failure remains).
//
// Budget: PATHDEFORM_ADVERSARIAL_CASES generated scenarios (default: the CMake cache option
// of the same name), seed PATHDEFORM_ADVERSARIAL_SEED; per-run wall-clock bound
// PATHDEFORM_ADVERSARIAL_RUN_SECONDS. Docs: docs/reliability.md, "The adversarial generator".

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "pathdeform/check/checker.hpp"
#include "pathdeform/deformer.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/maps/occupancy_map.hpp"
#include "pathdeform/path.hpp"

extern char** environ;

namespace pathdeform {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const fs::path kCli = PATHDEFORM_CLI;
const fs::path kCorpus = PATHDEFORM_ADVERSARIAL_CORPUS;
const fs::path kDefaultFailures = PATHDEFORM_ADVERSARIAL_FAILURES;

/// Largest motion of any body point between two configurations the checker tests [m].
constexpr double kMotionResolution = 0.01;
/// At most this many configurations per checked result; past it the resolution is coarsened
/// (and the verdict says so).
constexpr long kMaxCheckedConfigurations = 3'000'000;

long envLong(const char* name, long fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return end && *end == '\0' ? x : fallback;
}

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeFile(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

std::string polygonText(const std::vector<Vec2>& p) {
  std::string s = "[";
  for (std::size_t i = 0; i < p.size(); ++i)
    s += (i ? ", " : "") + list({p[i].x(), p[i].y()});
  return s + "]";
}

std::vector<Vec2> box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// ------------------------------------------------------------------------------------------
// Child processes with a wall-clock bound.

struct ChildResult {
  int exit_code = -1;   ///< when it exited
  int signal = 0;       ///< when a signal ended it
  bool timed_out = false;
  double seconds = 0.0;
};

/// Runs argv[0] with argv, stdout and stderr to files; kills it (by its pid) after
/// `bound_seconds` of wall-clock time.
ChildResult runChild(const std::vector<std::string>& argv, const fs::path& out_file,
                     const fs::path& err_file, double bound_seconds) {
  ChildResult r;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    ADD_FAILURE() << "posix_spawn " << argv[0] << ": " << std::strerror(rc);
    return r;
  }
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (w == pid) {
      r.seconds = elapsed;
      break;
    }
    if (elapsed > bound_seconds) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      r.seconds = elapsed;
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(elapsed < 1.0 ? 2 : 20));
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

// ------------------------------------------------------------------------------------------
// Scenario specifications: dotted keys rendered as YAML; optional entries and list items can
// be removed (the reducer).

struct Entry {
  std::string key;                 ///< "path.planner.turning_radius"
  std::string value;               ///< YAML flow text of a scalar entry
  std::vector<std::string> items;  ///< items of a list entry
  bool is_list = false;
  bool required = false;  ///< never removed
  std::size_t min_items = 0;
};

struct Spec {
  std::string id;
  std::string model;
  std::string comment;  ///< header lines (without '#')
  std::vector<Entry> entries;
  std::map<std::string, std::string> side_files;  ///< name -> content (maps), next to the file

  void set(const std::string& key, const std::string& value, bool required = false) {
    for (Entry& e : entries)
      if (e.key == key) {
        e.value = value;
        e.required = e.required || required;
        return;
      }
    entries.push_back({key, value, {}, false, required, 0});
  }
  void setList(const std::string& key, std::vector<std::string> items, bool required = false,
               std::size_t min_items = 0) {
    entries.push_back({key, "", std::move(items), true, required, min_items});
  }
  bool has(const std::string& key) const {
    return std::any_of(entries.begin(), entries.end(),
                       [&](const Entry& e) { return e.key == key; });
  }

  std::string yaml() const {
    std::ostringstream out;
    std::istringstream c(comment);
    for (std::string line; std::getline(c, line);) out << "# " << line << "\n";
    // Groups entries by their dotted prefixes, in order of first appearance.
    std::function<void(const std::vector<const Entry*>&, std::size_t, int)> emit =
        [&](const std::vector<const Entry*>& group, std::size_t depth, int indent) {
          std::vector<std::string> order;
          std::map<std::string, std::vector<const Entry*>> children;
          for (const Entry* e : group) {
            std::size_t start = 0;
            for (std::size_t d = 0; d < depth; ++d) start = e->key.find('.', start) + 1;
            const std::size_t dot = e->key.find('.', start);
            const std::string head = e->key.substr(start, dot - start);
            if (!children.count(head)) order.push_back(head);
            children[head].push_back(e);
          }
          const std::string pad(indent, ' ');
          for (const std::string& head : order) {
            const auto& members = children[head];
            const Entry* leaf = nullptr;
            for (const Entry* e : members) {
              std::size_t start = 0;
              for (std::size_t d = 0; d < depth; ++d) start = e->key.find('.', start) + 1;
              if (e->key.find('.', start) == std::string::npos) leaf = e;
            }
            if (leaf && members.size() == 1) {
              if (leaf->is_list) {
                out << pad << head << ":\n";
                for (const std::string& item : leaf->items) out << pad << "  - " << item << "\n";
              } else {
                out << pad << head << ": " << leaf->value << "\n";
              }
            } else {
              out << pad << head << ":\n";
              emit(members, depth + 1, indent + 2);
            }
          }
        };
    std::vector<const Entry*> all;
    for (const Entry& e : entries) all.push_back(&e);
    emit(all, 0, 0);
    return out.str();
  }
};

// ------------------------------------------------------------------------------------------
// The true worlds, and the checks of one command's output.

struct Failure {
  std::string tag;     ///< class: "signal", "timeout", "exit", "written", "checker", "u_perp", ...
  std::string detail;  ///< one line
};

struct RunReport {
  std::string command;
  ChildResult child;
  std::string status;  ///< status in the JSON, when read
  std::vector<Failure> failures;
  std::string stderr_text;

  std::string classKey() const {
    return failures.empty() ? "" : command + ":" + failures.front().tag;
  }
  std::string describe() const {
    std::ostringstream s;
    s << "pathdeform " << command << ": ";
    if (child.timed_out)
      s << "killed after " << num(std::round(child.seconds * 10) / 10) << " s";
    else if (child.signal)
      s << "signal " << child.signal;
    else
      s << "exit " << child.exit_code;
    if (!status.empty()) s << " (" << status << ")";
    for (const Failure& f : failures) s << "\n    [" << f.tag << "] " << f.detail;
    return s.str();
  }
};

std::string firstLine(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  if (line.size() > 300) line = line.substr(0, 300) + "...";
  return line;
}

double value(const json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

/// {"s": [...], "q": [[...], ...]} as a Path (NaN for null numbers).
std::optional<Path> readPath(const json& j, std::string& error) {
  try {
    const json& s = j.at("s");
    const json& q = j.at("q");
    if (s.size() < 2 || q.size() != s.size()) {
      error = "fewer than 2 samples or s and q of different sizes";
      return std::nullopt;
    }
    const int n = static_cast<int>(q.at(0).size());
    Mat m(n, static_cast<Eigen::Index>(q.size()));
    for (std::size_t c = 0; c < q.size(); ++c)
      for (int i = 0; i < n; ++i) m(i, static_cast<Eigen::Index>(c)) = value(q[c].at(i));
    return Path(value(s.back()), std::move(m));
  } catch (const std::exception& e) {
    error = e.what();
    return std::nullopt;
  }
}

/// Adds the map's cells of class `blocking` (as squares) that lie within `range` of the box.
void addMapCells(const maps::OccupancyMap& map, bool unknown_blocks, const Eigen::Vector4d& near,
                 check::World& world) {
  const double r = map.resolution();
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col) {
      const maps::Cell c = map.at(col, row);
      if (!(c == maps::Cell::Occupied || (unknown_blocks && c == maps::Cell::Unknown))) continue;
      const Vec2 m = map.cellCentre(col, row);
      if (m.x() < near[0] || m.y() < near[1] || m.x() > near[2] || m.y() > near[3]) continue;
      const double h = 0.5 * r;
      world.polygons.push_back(box(m.x() - h, m.y() - h, m.x() + h, m.y() + h));
    }
}

Eigen::Vector4d boxOf(const Mat& q, double grow) {
  Eigen::Vector4d b(q.row(0).minCoeff(), q.row(1).minCoeff(), q.row(0).maxCoeff(),
                    q.row(1).maxCoeff());
  return b + Eigen::Vector4d(-grow, -grow, grow, grow);
}

double bodyReach(const check::Robot& robot) {
  double reach = 0.0;
  for (const check::Footprint& f : robot.footprints)
    for (const Vec2& v : f.polygon)
      reach = std::max(reach, v.norm() + (f.frame == 1 ? robot.l_r : 0.0));
  return reach;
}

/// What deform and plan know: points, polygons, and the map's blocking cells.
check::World knownWorld(const io::Scenario& sc, const check::Robot& robot, const Mat& q) {
  check::World w;
  w.points = sc.points;
  for (const Polygon& p : sc.polygons) w.polygons.push_back(p);
  if (sc.map && q.cols() > 0 && q.allFinite())
    addMapCells(*sc.map, sc.unknown_is_occupied, boxOf(q, bodyReach(robot) + 1.0), w);
  return w;
}

/// What simulate's robot can hit: the map's occupied cells, the polygons, each point as a
/// 4 cm square, and world.obstacles.
check::World trueWorld(const io::Scenario& sc, const check::Robot& robot, const Mat& q) {
  check::World w;
  for (const Polygon& p : sc.polygons) w.polygons.push_back(p);
  for (const Vec2& p : sc.points)
    w.polygons.push_back(box(p.x() - 0.02, p.y() - 0.02, p.x() + 0.02, p.y() + 0.02));
  for (const Polygon& p : sc.world_obstacles) w.polygons.push_back(p);
  if (sc.map && q.cols() > 0 && q.allFinite())
    addMapCells(*sc.map, false, boxOf(q, bodyReach(robot) + 1.0), w);
  return w;
}

/// Collision test of the motion through the columns of q (linear interpolation, angles as
/// given: the paths are unwrapped), subdivided so that no body point moves more than
/// kMotionResolution between two tested configurations. param: s or t of each column.
check::CheckReport sweptCollisions(const check::Robot& robot, const check::World& world,
                                   const Mat& q, const std::vector<double>& param,
                                   std::string& note) {
  double radius[2] = {0.0, 0.0};
  for (const check::Footprint& f : robot.footprints)
    for (const Vec2& v : f.polygon) radius[f.frame] = std::max(radius[f.frame], v.norm());
  const Eigen::Index T = q.cols();
  std::vector<double> motion(T > 0 ? T - 1 : 0);
  double total = 0.0;
  for (Eigen::Index j = 0; j + 1 < T; ++j) {
    const Vec d = q.col(j + 1) - q.col(j);
    const double move = std::hypot(d[0], d[1]);
    double b = move + radius[0] * std::abs(d[2]);
    if (robot.kind == check::ModelKind::Trailer)
      b = std::max(b, move + robot.l_r * std::abs(d[2]) + radius[1] * std::abs(d[2] + d[3]));
    motion[j] = b;
    total += b;
  }
  double resolution = kMotionResolution;
  if (total / resolution > double(kMaxCheckedConfigurations)) {
    resolution = total / double(kMaxCheckedConfigurations);
    note = "motion checked every " + num(resolution) + " m only (path too long)";
  }
  std::vector<double> t;
  std::vector<Eigen::Index> from;
  std::vector<double> frac;
  for (Eigen::Index j = 0; j + 1 < T; ++j) {
    const long m = std::max(1L, static_cast<long>(std::ceil(motion[j] / resolution)));
    for (long i = 0; i < m; ++i) {
      from.push_back(j);
      frac.push_back(double(i) / double(m));
    }
  }
  Mat dense(q.rows(), static_cast<Eigen::Index>(from.size()) + (T > 0 ? 1 : 0));
  for (std::size_t k = 0; k < from.size(); ++k) {
    const Eigen::Index j = from[k];
    dense.col(Eigen::Index(k)) = q.col(j) + frac[k] * (q.col(j + 1) - q.col(j));
    t.push_back(param[j] + frac[k] * (param[j + 1] - param[j]));
  }
  if (T > 0) {
    dense.col(dense.cols() - 1) = q.col(T - 1);
    t.push_back(param[T - 1]);
  }
  check::CheckSettings cs;
  cs.refine = 1;
  cs.deviation_bound = std::numeric_limits<double>::infinity();
  return check::checkTrajectory(robot, world, dense, t, dense.col(0), 1.0, cs);
}

const char* successStatus(const std::string& command) {
  if (command == "deform") return "collision_free";
  if (command == "plan") return "planned";
  return "goal_reached";
}

std::string planarDistance(const Vec& a, const Vec& b) {
  return num(std::hypot(a[0] - b[0], a[1] - b[1]));
}

double angleGap(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)); }

/// Checks an exit-0 deform or plan result: the path is a proof.
void checkPathResult(const std::string& command, const io::Scenario& sc, const json& doc,
                     RunReport& report) {
  std::string error;
  const std::optional<Path> path = readPath(doc.value("path", json::object()), error);
  if (!path) {
    report.failures.push_back({"output", "path unreadable: " + error});
    return;
  }
  const check::Robot robot = check::describe(*sc.model, sc.bodies);
  if (path->n() != robot.n()) {
    report.failures.push_back({"output", "path of " + std::to_string(path->n()) + " coordinates"});
    return;
  }
  Path initial = *path;
  if (command == "deform") {
    const std::optional<Path> ip = readPath(doc.value("initial_path", json::object()), error);
    if (!ip) {
      report.failures.push_back({"output", "initial_path unreadable: " + error});
      return;
    }
    initial = *ip;
    if (sc.initial_path.sampleCount() > 0) {
      const double moved =
          std::max((initial.front() - sc.initial_path.front()).lpNorm<Eigen::Infinity>(),
                   (initial.back() - sc.initial_path.back()).lpNorm<Eigen::Infinity>());
      if (!(moved <= 1e-9 * std::max(1.0, sc.initial_path.samples().cwiseAbs().maxCoeff())))
        report.failures.push_back(
            {"endpoints", "initial_path endpoints differ from the scenario's by " + num(moved)});
    }
  } else {
    // A plan goes from path.start to path.goal (the trailer's hitch angle is free at the goal).
    if (sc.start && sc.start->size() == path->n()) {
      const double d = (path->front() - *sc.start).lpNorm<Eigen::Infinity>();
      if (!(d <= 1e-6)) report.failures.push_back({"endpoints", "plan starts " + num(d) +
                                                                    " from path.start"});
    }
    if (sc.goal && sc.goal->size() == path->n()) {
      const Vec& g = *sc.goal;
      const Vec e = path->back();
      double d = std::max(std::abs(e[0] - g[0]), std::abs(e[1] - g[1]));
      d = std::max(d, angleGap(e[2], g[2]));
      if (robot.kind == check::ModelKind::Car) d = std::max(d, std::abs(e[3] - g[3]));
      if (!(d <= 1e-3))
        report.failures.push_back({"goal", "plan ends " + num(d) + " (m or rad) from path.goal"});
    }
  }

  check::CheckSettings cs;
  cs.refine = 1;
  const check::World world = knownWorld(sc, robot, path->samples());
  const check::CheckReport inv = check::checkPath(robot, world, *path, initial, cs);
  if (!inv.invariantsHold())
    for (const std::string& v : inv.violations)
      if (v.rfind("collision", 0) != 0) report.failures.push_back({"checker", v});
  if (inv.finite && command == "deform" && !sc.points.empty()) {
    // Success needs every sample `clearance` away from every obstacle point (docs/scenario.md),
    // or as far as the nearer endpoint when an endpoint is closer (it cannot move: the margin
    // is reduced to its clearance, include/pathdeform/deformer.hpp). The points are exact
    // (polygons are seen through boundary samples, so not tested here).
    check::World points;
    points.points = sc.points;
    const double gap = check::pathClearance(robot, points, *path, 1, 2.0);
    double margin = sc.settings.clearance;
    const Vec ends[] = {path->front(), path->back()};
    for (const Vec& end : ends) {
      Mat twice(end.size(), 2);
      twice << end, end;
      margin = std::min(margin, check::pathClearance(robot, world, Path(1.0, twice), 1, 2.0));
    }
    if (!(gap >= margin - 1e-9))
      report.failures.push_back({"clearance", "a sample is " + num(gap) +
                                                  " m from an obstacle point, below the margin " +
                                                  num(margin) + " (clearance " +
                                                  num(sc.settings.clearance) + ")"});
  }
  if (inv.finite) {
    std::vector<double> s(static_cast<std::size_t>(path->sampleCount()));
    for (int j = 0; j < path->sampleCount(); ++j) s[std::size_t(j)] = path->s(j);
    std::string note;
    const check::CheckReport swept = sweptCollisions(robot, world, path->samples(), s, note);
    if (!swept.collision_free)
      report.failures.push_back(
          {"collision", "checker: " + swept.violations.front() +
                            (note.empty() ? "" : "; " + note) + "; reported min_clearance " +
                            (command == "deform"
                                 ? doc["metrics"].value("min_clearance", json()).dump()
                                 : doc.value("min_clearance", json()).dump())});
    const double tolerance = sc.settings.admissibility_tolerance;
    const double dev = maxNonholonomicDeviation(*sc.model, *path);
    if (!(dev <= tolerance))
      report.failures.push_back({"u_perp", "max |u_perp| " + num(dev) +
                                               " above the admissibility tolerance " +
                                               num(tolerance)});
  }
}

/// Checks an exit-0 simulate trace: the driven trajectory is a proof and the goal is reached.
void checkTrace(const io::Scenario& sc, const json& doc, RunReport& report) {
  const check::Robot robot = check::describe(*sc.model, sc.bodies);
  const json& tr = doc.value("trajectory", json::object());
  const json& tj = tr.value("t", json::array());
  const json& qj = tr.value("q", json::array());
  if (tj.size() < 1 || qj.size() != tj.size()) {
    report.failures.push_back({"output", "trajectory missing or t and q of different sizes"});
    return;
  }
  Mat q(robot.n(), static_cast<Eigen::Index>(qj.size()));
  std::vector<double> t;
  for (std::size_t c = 0; c < qj.size(); ++c) {
    if (qj[c].size() != std::size_t(robot.n())) {
      report.failures.push_back({"output", "trajectory row of the wrong size"});
      return;
    }
    for (int i = 0; i < robot.n(); ++i) q(i, Eigen::Index(c)) = value(qj[c][std::size_t(i)]);
    t.push_back(value(tj[c]));
  }
  std::string error;
  const std::optional<Path> planned = readPath(doc.value("planned_path", json::object()), error);
  // Where the robot starts: the first sample of the scenario's path (with `reversed: true`
  // the end of its segments, not path.start), else the start it plans from.
  const Vec start = sc.initial_path.sampleCount() ? Vec(sc.initial_path.front())
                    : sc.start                    ? *sc.start
                    : planned                     ? Vec(planned->front())
                                                  : Vec(q.col(0));
  const double speed = sc.simulation.speed;
  // trace.json rounds to 1e-6: the start is compared to that, and the slip bound allows the
  // rounding of two positions over the shortest step.
  double dt_min = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < t.size(); ++k)
    if (t[k] > t[k - 1]) dt_min = std::min(dt_min, t[k] - t[k - 1]);
  check::CheckSettings cs;
  cs.refine = 1;
  cs.endpoint_tolerance = 2e-6 + 1e-15 * start.cwiseAbs().maxCoeff();
  if (std::isfinite(dt_min)) cs.deviation_bound += 3e-6 / (dt_min * speed);
  const check::World world = trueWorld(sc, robot, q);
  const check::CheckReport inv = check::checkTrajectory(robot, world, q, t, start, speed, cs);
  if (!inv.invariantsHold())
    for (const std::string& v : inv.violations)
      if (v.rfind("collision", 0) != 0) report.failures.push_back({"checker", v});
  if (!inv.finite) return;
  std::string note;
  const check::CheckReport swept = sweptCollisions(robot, world, q, t, note);
  if (!swept.collision_free)
    report.failures.push_back({"collision", "checker: " + swept.violations.front() +
                                                (note.empty() ? "" : "; " + note)});
  const Vec end = q.col(q.cols() - 1);
  const double tol = sc.simulation.goal_tolerance + 1e-5;
  if (planned && planned->sampleCount() > 0) {
    if (!(std::hypot(end[0] - planned->back()[0], end[1] - planned->back()[1]) <= tol))
      report.failures.push_back({"goal", "goal_reached " + planarDistance(end, planned->back()) +
                                             " m from the path's end (goal_tolerance " +
                                             num(sc.simulation.goal_tolerance) + ")"});
  }
  if (sc.goal && !(std::hypot(end[0] - (*sc.goal)[0], end[1] - (*sc.goal)[1]) <= tol))
    report.failures.push_back({"goal", "goal_reached " + planarDistance(end, *sc.goal) +
                                           " m from path.goal (goal_tolerance " +
                                           num(sc.simulation.goal_tolerance) + ")"});
}

constexpr double kSimulateWallBudget = 30.0;  // [s], simulation.max_wall_time of every case

struct Limits {
  double run_seconds = 60.0;
};

/// Runs one command on a scenario file and checks what it did.
RunReport runCommand(const std::string& command, const fs::path& scenario_file,
                     const fs::path& work, const std::optional<io::Scenario>& sc,
                     const std::string& load_error, const Limits& limits) {
  RunReport report;
  report.command = command;
  const fs::path out = work / ("out_" + command);
  fs::remove_all(out);
  const fs::path so = work / (command + ".stdout"), se = work / (command + ".stderr");
  report.child = runChild({kCli.string(), command, scenario_file.string(), "--out", out.string(),
                           "--no-figures", "--quiet"},
                          so, se, limits.run_seconds);
  report.stderr_text = readFile(se);
  const ChildResult& c = report.child;
  if (c.timed_out) {
    report.failures.push_back({"timeout", "still running after " + num(limits.run_seconds) +
                                              " s of wall-clock time: killed"});
    return report;
  }
  if (c.signal) {
    report.failures.push_back({"signal", "ended by signal " + std::to_string(c.signal) + " (" +
                                             strsignal(c.signal) + "); stderr: " +
                                             firstLine(report.stderr_text)});
    return report;
  }
  if (c.exit_code < 0 || c.exit_code > 2) {
    report.failures.push_back({"exit" + std::to_string(c.exit_code),
                               "exit " + std::to_string(c.exit_code) +
                                   "; stderr: " + firstLine(report.stderr_text)});
    return report;
  }
  const fs::path json_file = out / (command == "simulate" ? "trace.json" : "result.json");
  if (c.exit_code == 2) {
    if (fs::exists(json_file))
      report.failures.push_back({"written", "exit 2 (bad input) but " +
                                                json_file.filename().string() + " was written"});
    return report;
  }
  json doc;
  try {
    doc = json::parse(readFile(json_file));
  } catch (const std::exception& e) {
    report.failures.push_back({"output", "exit " + std::to_string(c.exit_code) + " but " +
                                             json_file.filename().string() +
                                             " is missing or not JSON"});
    return report;
  }
  report.status = doc.value("status", "");
  const std::string success = successStatus(command);
  if (c.exit_code == 1) {
    if (report.status == success)
      report.failures.push_back({"status", "exit 1 with the success status " + success});
    return report;
  }
  if (report.status != success) {
    report.failures.push_back({"status", "exit 0 with status " + report.status});
    return report;
  }
  if (!sc) {
    report.failures.push_back(
        {"accepted", "exit 0 but the library refuses the scenario: " + load_error});
    return report;
  }
  try {
    if (command == "simulate")
      checkTrace(*sc, doc, report);
    else
      checkPathResult(command, *sc, doc, report);
  } catch (const std::exception& e) {
    report.failures.push_back({"output", std::string("checking failed: ") + e.what()});
  }
  return report;
}

struct CaseReport {
  std::vector<RunReport> runs;
  bool failed() const {
    return std::any_of(runs.begin(), runs.end(),
                       [](const RunReport& r) { return !r.failures.empty(); });
  }
  std::string describe() const {
    std::string s;
    for (const RunReport& r : runs) s += "  " + r.describe() + "\n";
    return s;
  }
};

/// Runs the commands on a scenario file: deform, plan (when it has a goal, or `all`), simulate.
CaseReport runScenarioFile(const fs::path& file, const fs::path& work, const Limits& limits,
                           const std::vector<std::string>& only = {}) {
  CaseReport cr;
  std::optional<io::Scenario> sc;
  std::string load_error;
  try {
    sc = io::loadScenario(file.string());
  } catch (const std::exception& e) {
    load_error = e.what();
  }
  std::vector<std::string> commands = only;
  if (commands.empty()) {
    commands = {"deform"};
    if (!sc || sc->goal) commands.push_back("plan");
    commands.push_back("simulate");
  }
  for (const std::string& command : commands)
    cr.runs.push_back(runCommand(command, file, work, sc, load_error, limits));
  return cr;
}

// ------------------------------------------------------------------------------------------
// The generator.

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {}

  Spec make(const std::string& id, const std::string& model) {
    Spec s;
    s.id = id;
    s.model = model;
    const int n = model == "unicycle" ? 3 : 4;
    const double bound = model == "trailer" ? 1.2217 : model == "car" ? 0.4189 : 0.0;
    // How often an extreme value is drawn: most scenarios get one or two, so that they run
    // (a scenario with many extremes is refused at its first).
    wild_ = pick({0.03, 0.08, 0.15, 0.4});
    reach_ = model == "trailer" ? 2.4 : 0.6;
    s.set("robot.model", model, true);
    bodies(s);

    // The start: usually ordinary, sometimes an extreme angle.
    Vec start(n);
    start[0] = uniform(-5, 5);
    start[1] = uniform(-5, 5);
    start[2] = extreme() ? pick({1e10, -1e10, 1e3, 100.0 * M_PI, -300.0}) : uniform(-M_PI, M_PI);
    if (n == 4) start[3] = chance(0.5) ? 0.0 : uniform(-0.9, 0.9) * bound;

    // The path: segments, samples or a goal to plan to.
    const double kind = uniform(0, 1);
    Vec end = start;
    if (kind < 0.45) {
      end = segments(s, start, n);
    } else if (kind < 0.7) {
      end = samples(s, start, n);
    } else {
      end = goal(s, start, n, bound);
    }
    if (s.has("path.segments") && chance(0.12)) {
      // An informative goal that the given path may not reach.
      Vec g = end;
      if (chance(0.6)) {
        g[0] += uniform(-15, 15);
        g[1] += uniform(-15, 15);
      }
      s.set("path.goal", list(std::vector<double>(g.data(), g.data() + n)));
    }
    obstacles(s, start, end);
    deformation(s);
    simulation(s, n);
    if (chance(0.12)) map(s, start, end);
    return s;
  }

 private:
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  bool chance(double p) { return uniform(0, 1) < p; }
  bool extreme() { return chance(wild_); }
  double logUniform(double a, double b) {
    return std::exp(uniform(std::log(a), std::log(b)));
  }
  template <class T>
  T pick(std::initializer_list<T> options) {
    std::uniform_int_distribution<std::size_t> d(0, options.size() - 1);
    return *(options.begin() + d(rng_));
  }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }

  void bodies(Spec& s) {
    if (!extreme()) return;
    const double a = pick({0.02, 0.1, 2.0, 5.0});
    reach_ = (s.model == "trailer" ? 2.0 * a + 1.0 : 1.2 * a) + 0.1;
    std::vector<std::string> items = {"{frame: robot, polygon: " +
                                      polygonText(box(-a, -0.6 * a, a, 0.6 * a)) + "}"};
    if (s.model == "trailer")
      items.push_back("{frame: trailer, polygon: " +
                      polygonText(box(-1.3 * a - 0.2, -0.5 * a, -0.2, 0.5 * a)) + "}");
    s.setList("robot.bodies", items);
  }

  Vec segments(Spec& s, const Vec& start, int n) {
    s.set("path.start", list(std::vector<double>(start.data(), start.data() + n)), true);
    std::vector<std::string> items;
    const int count = integer(1, 3);
    double theta = start[2];
    Vec2 p(start[0], start[1]);
    for (int k = 0; k < count; ++k) {
      // Mostly drivable inputs; an extreme one in about a third of the segments.
      const bool wild = extreme();
      const double u1 = wild ? pick({1e6, -1e6, 1e3, 1e-6, 0.0, 100.0})
                             : pick({1.0, 1.0, 1.0, -1.0, 0.5, 2.0});
      double u2 = wild ? pick({1e-9, 1e3, 5.0, 50.0}) : pick({0.0, 0.0, 0.3, -0.5, 1.0});
      if (s.model == "car")
        u2 = wild ? pick({1e-9, 1e3, 2.0}) : pick({0.0, 0.0, 0.05, -0.1, 0.2});
      double length;
      if (u1 != 0.0) {
        const double travel = logUniform(0.01, 25.0);
        length = travel / std::abs(u1);
      } else {
        length = logUniform(1e-3, 5.0);
      }
      if (extreme()) length = pick({1e-6, 1e-9, 1e-3});
      items.push_back("{inputs: " + list({u1, u2}) + ", length: " + num(length) + "}");
      const double travel = u1 * length;
      p += travel * Vec2(std::cos(theta), std::sin(theta));
      if (s.model != "car") theta += u2 * length;
    }
    s.setList("path.segments", items, true, 1);
    if (extreme())
      s.set("path.step", num(pick({2.0, 0.5, 1e-3, 0.1, 0.15, 5.0, logUniform(1e-3, 3.0)})));
    if (chance(0.08)) s.set("path.reversed", "true");
    Vec end = start;
    end[0] = p.x();
    end[1] = p.y();
    end[2] = theta;
    return end;
  }

  Vec samples(Spec& s, const Vec& start, int n) {
    std::vector<Vec> rows = {start};
    const double mode = extreme() ? uniform(0, 0.3) : uniform(0.3, 1);
    const double d = logUniform(0.01, 30.0);
    const double th = start[2];
    if (mode < 0.15) {  // two rows, straight ahead
      Vec e = start;
      e[0] += d * std::cos(th);
      e[1] += d * std::sin(th);
      rows.push_back(e);
    } else if (mode < 0.3) {  // sideways: along the robot's own y axis
      const int count = integer(2, 40);
      for (int k = 1; k < count; ++k) {
        Vec e = start;
        e[0] -= d * k / (count - 1) * std::sin(th);
        e[1] += d * k / (count - 1) * std::cos(th);
        rows.push_back(e);
      }
    } else {  // a random walk, slightly inadmissible (or more)
      const int count = integer(3, 300);
      const double noise = extreme() ? pick({1e-2, 0.3}) : pick({0.0, 1e-4, 1e-3});
      Vec e = start;
      for (int k = 1; k < count; ++k) {
        const double step = std::min(d / count, extreme() ? 0.3 : pick({0.02, 0.05, 0.1}));
        e[2] += uniform(-0.05, 0.05);
        e[0] += step * std::cos(e[2]) + uniform(-noise, noise) * step;
        e[1] += step * std::sin(e[2]) + uniform(-noise, noise) * step;
        if (n == 4) e[3] = 0.0;
        rows.push_back(e);
      }
    }
    std::vector<std::string> items;
    for (const Vec& r : rows) items.push_back(list(std::vector<double>(r.data(), r.data() + n)));
    s.setList("path.samples", items, true, 2);
    if (extreme()) s.set("path.length", num(pick({1e-6, 1e6, 1.0, 100.0})));
    return rows.back();
  }

  Vec goal(Spec& s, const Vec& start, int n, double bound) {
    s.set("path.start", list(std::vector<double>(start.data(), start.data() + n)), true);
    Vec g = start;
    const double d = logUniform(1.0, 15.0);
    const double a = uniform(-M_PI, M_PI);
    g[0] += d * std::cos(a);
    g[1] += d * std::sin(a);
    g[2] = uniform(-M_PI, M_PI);
    if (n == 4) g[3] = s.model == "car" ? uniform(-0.5, 0.5) * bound : 0.0;
    s.set("path.goal", list(std::vector<double>(g.data(), g.data() + n)), true);
    s.set("path.planner.time_limit", num(pick({0.2, 0.5, 1.0})));
    if (extreme())
      s.set("path.planner.turning_radius", num(pick({1e-9, 1e-7, 1e-4, 0.01, 0.1, 20.0, 1e3, 1e6})));
    else if (chance(0.5))
      s.set("path.planner.turning_radius", num(pick({0.5, 1.0, 2.0})));
    if (chance(0.5)) s.set("path.planner.reverse", chance(0.5) ? "true" : "false");
    if (extreme()) s.set("path.planner.step", num(pick({2.0, 0.5, 5.0, 0.001, 0.1})));
    if (chance(0.3)) s.set("path.planner.clearance", num(pick({0.0, 0.01, 0.3, 1.0})));
    if (chance(0.3)) s.set("path.planner.seed", std::to_string(integer(0, 1000)));
    if (extreme()) s.set("path.step", num(pick({2.0, 0.5, 0.01, 0.15})));
    return g;
  }

  void obstacles(Spec& s, const Vec& start, const Vec& end) {
    std::vector<std::string> polygons, points;
    const Vec2 a(start[0], start[1]), b(end[0], end[1]);
    auto along = [&](double f) { return Vec2(a + f * (b - a)); };
    const Vec2 dir = (b - a).norm() > 1e-9 ? Vec2((b - a).normalized()) : Vec2(1.0, 0.0);
    const Vec2 side(-dir.y(), dir.x());
    // Obstacles keep off the endpoints, unless extreme (a start in collision is a status).
    const bool near_ends = extreme();
    auto clearOfEnds = [&](const Vec2& c, double size) {
      return near_ends || ((c - a).norm() > size + reach_ && (c - b).norm() > size + reach_);
    };
    if (chance(0.5)) {  // a box on the way
      const Vec2 c = along(uniform(0.2, 0.8)) + uniform(-0.6, 0.6) * side;
      const double h = logUniform(0.02, 1.0);
      if (clearOfEnds(c, 1.5 * h)) polygons.push_back(polygonText(box(c.x() - h, c.y() - h, c.x() + h, c.y() + h)));
    }
    if (chance(0.25)) {  // a thin wall (5 cm, or thinner) across the way
      const Vec2 c = along(uniform(0.3, 0.7));
      const double half = uniform(0.5, 4.0), w = pick({0.05, 0.05, 0.01, 0.001});
      const Vec2 p0 = c - half * side, p1 = c + half * side;
      if (clearOfEnds(c, half)) polygons.push_back(polygonText({p0 - 0.5 * w * dir, p1 - 0.5 * w * dir,
                                      p1 + 0.5 * w * dir, p0 + 0.5 * w * dir}));
    }
    if (extreme()) {  // a large polygon with the robot (or the path) inside
      const Vec2 c = chance(0.5) ? a : along(0.5);
      const double h = pick({10.0, 3.0, 50.0});
      polygons.push_back(polygonText(box(c.x() - h, c.y() - h, c.x() + h, c.y() + h)));
    }
    if (chance(0.12)) {  // a non-convex L beside the way
      const Vec2 c = along(uniform(0.2, 0.8)) + pick({-1.0, 1.0}) * uniform(0.5, 1.2) * side;
      if (clearOfEnds(c, 1.5)) polygons.push_back(polygonText({c, c + Vec2(1.0, 0.0), c + Vec2(1.0, 0.2), c + Vec2(0.2, 0.2),
                                      c + Vec2(0.2, 1.0), c + Vec2(0.0, 1.0)}));
    }
    if (chance(0.3)) {  // scattered points near the way
      const int count = integer(1, 40);
      for (int k = 0; k < count; ++k) {
        const Vec2 p = along(uniform(-0.1, 1.1)) + uniform(-1.5, 1.5) * side;
        if (clearOfEnds(p, 0.05)) points.push_back(list({p.x(), p.y()}));
      }
    }
    if (extreme()) {  // far away
      const double far = pick({1e4, 1e5, 1e6, 1e9});
      points.push_back(list({a.x() + far, a.y() - far}));
    }
    if (chance(0.4)) {  // a box the map does not show: only simulate's laser sees it
      const Vec2 c = along(uniform(0.3, 0.7)) + uniform(-0.5, 0.5) * side;
      const double h = extreme() ? pick({0.01, 3.0}) : logUniform(0.05, 0.5);
      if (clearOfEnds(c, 1.5 * h))
        s.setList("world.obstacles",
                  {polygonText(box(c.x() - h, c.y() - h, c.x() + h, c.y() + h))});
    }
    if (!polygons.empty()) s.setList("obstacles.polygons", polygons);
    if (!points.empty()) s.setList("obstacles.points", points);
    if (!polygons.empty() && chance(0.2)) s.set("obstacles.spacing", num(pick({0.01, 0.5, 2.0})));
  }

  void deformation(Spec& s) {
    if (chance(0.35)) {
      const double eta = !extreme() ? logUniform(1e-4, 0.1) : pick({1e-6, 0.3, 1.0, 1.0, 1e308});
      s.set("deformation.eta_max", num(eta));
    }
    double d0 = 0.1;
    if (extreme()) {
      d0 = pick({1e-160, 1e-4, 1e-4, 0.01, 0.5, 2.0, 99.0});
      s.set("deformation.d0", num(d0));
    }
    double d1 = 0.6;
    if (extreme() || d0 >= d1) {
      d1 = d0 * pick({1.001, 2.0, 6.0, 100.0});
      if (d1 > 100.0) d1 = std::max(100.0, d0 * 1.001);
      s.set("deformation.d1", num(d1));
    }
    if (chance(0.25))
      s.set("deformation.clearance", num(std::min(pick({0.0, 0.01, 0.05, 0.3}), 0.99 * d1)));
    if (chance(0.2)) s.set("deformation.fourier_order", std::to_string(pick({1, 2, 10, 50})));
    s.set("deformation.max_iterations", std::to_string(pick({50, 200, 500})));
    if (chance(0.15)) s.set("deformation.alpha", num(pick({0.0, 0.5})));
    if (chance(0.15)) s.set("deformation.direction", "simple");
    if (chance(0.1)) s.set("deformation.inside", "zero");
    if (chance(0.1)) s.set("deformation.decoupled_correction", "false");
    if (chance(0.1)) s.set("deformation.tangential_gradient", "keep");
  }

  void simulation(Spec& s, int n) {
    (void)n;
    // A heavy but legitimate run (a 10 m body, 200 iterations per scan at 50 Hz took 75 s on a
    // loaded machine) answers within this wall-clock budget: it ends as `timeout`, saying so.
    // The kill at PATHDEFORM_ADVERSARIAL_RUN_SECONDS (60 s) still catches a hang within a step.
    s.set("simulation.max_wall_time", num(kSimulateWallBudget));
    if (extreme()) s.set("simulation.dt", num(pick({0.001, 0.005, 0.1, 0.5, 1.0})));
    s.set("simulation.timeout", num(pick({1.0, 10.0, 30.0, 60.0})));
    if (extreme()) s.set("simulation.speed", num(pick({0.01, 0.05, 2.0, 10.0})));
    if (chance(0.2)) s.set("simulation.goal_tolerance", num(pick({1e-3, 0.05, 2.0})));
    if (chance(0.15)) s.set("simulation.safety_distance", num(pick({0.0, 0.2})));
    if (chance(0.15)) s.set("simulation.max_tracking_error", num(pick({0.0, 0.05})));
    if (chance(0.3)) {
      s.set("sensor.beams", std::to_string(pick({1, 31, 361})));
      s.set("sensor.rate", num(pick({1.0, 10.0, 50.0})));
      s.set("sensor.range", num(pick({0.5, 8.0, 30.0})));
    }
    if (chance(0.2)) s.set("reactive.iterations_per_cycle", std::to_string(pick({1, 40, 200})));
  }

  /// A small room map around start and end, with a one-cell internal wall sometimes.
  void map(Spec& s, const Vec& start, const Vec& end) {
    const double r = pick({0.05, 0.1, 0.1, 0.25});
    const double x0 = std::min(start[0], end[0]) - 3.0, y0 = std::min(start[1], end[1]) - 3.0;
    const double x1 = std::max(start[0], end[0]) + 3.0, y1 = std::max(start[1], end[1]) + 3.0;
    const int w = std::clamp(int(std::ceil((x1 - x0) / r)), 8, 600);
    const int h = std::clamp(int(std::ceil((y1 - y0) / r)), 8, 600);
    std::vector<unsigned char> px(std::size_t(w) * std::size_t(h), 254);
    auto set = [&](int col, int row_from_bottom, unsigned char v) {
      if (col < 0 || col >= w || row_from_bottom < 0 || row_from_bottom >= h) return;
      px[std::size_t(h - 1 - row_from_bottom) * std::size_t(w) + std::size_t(col)] = v;
    };
    for (int c = 0; c < w; ++c) {
      set(c, 0, 0);
      set(c, h - 1, 0);
    }
    for (int rr = 0; rr < h; ++rr) {
      set(0, rr, 0);
      set(w - 1, rr, 0);
    }
    if (chance(0.5)) {  // a one-cell wall across the middle, with a gap sometimes
      const int mid = w / 2;
      const int gap = chance(0.5) ? integer(1, h - 2) : -100;
      for (int rr = 0; rr < h; ++rr)
        if (std::abs(rr - gap) > 8) set(mid, rr, 0);
    }
    if (chance(0.3))  // an unknown band
      for (int c = w / 4; c < w / 4 + 3; ++c)
        for (int rr = 1; rr < h - 1; ++rr) set(c, rr, 205);
    std::string pgm = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
    pgm.append(px.begin(), px.end());
    s.side_files["room.pgm"] = pgm;
    s.side_files["room.yaml"] = "image: room.pgm\nresolution: " + num(r) + "\norigin: " +
                                list({x0, y0, 0.0}) +
                                "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    s.set("map", "room.yaml");
    if (chance(0.3)) s.set("map_unknown", "free");
  }

  std::mt19937_64 rng_;
  double wild_ = 0.1;
  double reach_ = 0.6;  ///< how far the bodies reach from (x, y) [m]
};

fs::path workRoot() {
  const fs::path root = fs::temp_directory_path() /
                        ("pathdeform_adversarial_" + std::to_string(::getpid()));
  fs::create_directories(root);
  return root;
}

fs::path failureDir() {
  const char* v = std::getenv("PATHDEFORM_ADVERSARIAL_FAILURES");
  return v && *v ? fs::path(v) : kDefaultFailures;
}

Limits limits() {
  Limits l;
  l.run_seconds = double(envLong("PATHDEFORM_ADVERSARIAL_RUN_SECONDS", 60));
  return l;
}

fs::path writeSpec(const Spec& spec, const fs::path& dir) {
  fs::create_directories(dir);
  for (const auto& [name, content] : spec.side_files) writeFile(dir / name, content);
  const fs::path file = dir / "scenario.yaml";
  writeFile(file, spec.yaml());
  return file;
}

/// Removes optional entries and list items while `command` still fails with the same class.
Spec reduce(Spec spec, const std::string& command, const std::string& key, const fs::path& dir,
            const Limits& lim, int budget) {
  auto stillFails = [&](const Spec& candidate) {
    if (budget-- <= 0) return false;
    const fs::path file = writeSpec(candidate, dir);
    const CaseReport cr = runScenarioFile(file, dir, lim, {command});
    return cr.runs.front().classKey() == key;
  };
  bool progress = true;
  while (progress && budget > 0) {
    progress = false;
    for (std::size_t i = 0; i < spec.entries.size() && budget > 0; ++i) {
      Entry& e = spec.entries[i];
      if (!e.required) {
        Spec c = spec;
        c.entries.erase(c.entries.begin() + std::ptrdiff_t(i));
        if (stillFails(c)) {
          spec = c;
          progress = true;
          --i;
          continue;
        }
      }
      if (e.is_list && e.items.size() > std::max<std::size_t>(e.min_items, 1)) {
        for (std::size_t k = 0; k < spec.entries[i].items.size() && budget > 0; ++k) {
          if (spec.entries[i].items.size() <= std::max<std::size_t>(spec.entries[i].min_items, 1))
            break;
          Spec c = spec;
          c.entries[i].items.erase(c.entries[i].items.begin() + std::ptrdiff_t(k));
          if (stillFails(c)) {
            spec = c;
            progress = true;
            --k;
          }
        }
      }
    }
  }
  return spec;
}

std::string headerFor(const std::string& what, const CaseReport& cr) {
  std::string h = what + "\n";
  std::istringstream lines(cr.describe());
  for (std::string line; std::getline(lines, line);) h += line + "\n";
  return h;
}

// ------------------------------------------------------------------------------------------
// The tests.

// Every scenario of the corpus (the classes, the reproducers the generator found):
// each command ends 0, 1 or 2 in time, and every success is a proof.
TEST(Adversarial, Corpus) {
  ASSERT_TRUE(fs::exists(kCli)) << kCli;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kCorpus))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 10u) << kCorpus;
  const fs::path root = workRoot() / "corpus";
  const Limits lim = limits();
  int failed = 0;
  for (const fs::path& f : files) {
    const fs::path work = root / f.stem();
    fs::create_directories(work);
    const CaseReport cr = runScenarioFile(f, work, lim);
    std::cout << (cr.failed() ? "FAIL " : "ok   ") << f.filename().string() << "\n"
              << cr.describe();
    if (cr.failed()) {
      ++failed;
      ADD_FAILURE() << f.filename().string() << "\n" << cr.describe();
    } else {
      fs::remove_all(work);
    }
  }
  std::cout << failed << " of " << files.size() << " corpus scenarios fail\n";
}

// Inputs a user can give that are not plain files: a FIFO as the scenario (must not block),
// a scenario whose file name is not UTF-8 (Latin-1).
TEST(Adversarial, SpecialFiles) {
  const fs::path root = workRoot() / "special";
  fs::create_directories(root);
  const Limits lim{20.0};
  const fs::path fifo = root / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string command : {"deform", "plan", "simulate"}) {
    const RunReport r = runCommand(command, fifo, root, std::nullopt, "a FIFO", lim);
    EXPECT_TRUE(r.failures.empty()) << "FIFO scenario: " << r.describe();
  }
  const fs::path latin1 = root / "caf\xe9.yaml";
  writeFile(latin1, readFile(kCorpus / "tutorial_step_2.yaml"));
  std::optional<io::Scenario> sc;
  std::string error;
  try {
    sc = io::loadScenario(latin1.string());
  } catch (const std::exception& e) {
    error = e.what();
  }
  for (const std::string command : {"deform", "simulate"}) {
    const RunReport r = runCommand(command, latin1, root, sc, error, lim);
    EXPECT_TRUE(r.failures.empty()) << "Latin-1 file name: " << r.describe();
  }
}

// The seeded generator: PATHDEFORM_ADVERSARIAL_CASES scenarios, models in turn.
TEST(Adversarial, Generated) {
  ASSERT_TRUE(fs::exists(kCli)) << kCli;
  const long cases = envLong("PATHDEFORM_ADVERSARIAL_CASES", PATHDEFORM_ADVERSARIAL_DEFAULT_CASES);
  const long seed = envLong("PATHDEFORM_ADVERSARIAL_SEED", 20);
  const long reduce_budget = envLong("PATHDEFORM_ADVERSARIAL_REDUCE", 40);
  const bool verbose = envLong("PATHDEFORM_ADVERSARIAL_VERBOSE", 0) != 0;
  const Limits lim = limits();
  const fs::path root = workRoot() / "generated";
  const fs::path failures = failureDir();
  // Failures of an earlier run with this seed are stale.
  if (fs::exists(failures))
    for (const auto& e : fs::directory_iterator(failures))
      if (e.path().filename().string().rfind("s" + std::to_string(seed) + "_", 0) == 0)
        fs::remove_all(e.path());
  Generator gen(static_cast<std::uint64_t>(seed));
  const char* models[] = {"unicycle", "trailer", "car"};
  std::map<std::string, int> classes;   // class key -> count
  std::map<std::string, int> outcomes;  // "deform exit 0" -> count
  std::set<std::string> reduced;
  int failed = 0;
  for (long index = 0; index < cases; ++index) {
    const std::string model = models[index % 3];
    const std::string id = "s" + std::to_string(seed) + "_" + std::to_string(index) + "_" + model;
    Spec spec = gen.make(id, model);
    spec.comment = "adversarial generator, seed " + std::to_string(seed) + ", case " +
                   std::to_string(index);
    const fs::path work = root / id;
    const fs::path file = writeSpec(spec, work);
    const CaseReport cr = runScenarioFile(file, work, lim);
    if (verbose) {
      std::cout << id << "\n" << cr.describe();
      for (const RunReport& r : cr.runs)
        if (r.child.exit_code == 2) std::cout << "    " << firstLine(r.stderr_text) << "\n";
    }
    for (const RunReport& r : cr.runs)
      ++outcomes[r.command + " " +
                 (r.child.timed_out ? std::string("timeout")
                  : r.child.signal  ? "signal"
                                    : "exit " + std::to_string(r.child.exit_code))];
    if (!cr.failed()) {
      fs::remove_all(work);
      continue;
    }
    ++failed;
    ADD_FAILURE() << id << "\n" << cr.describe();
    Spec failing = spec;
    failing.comment = headerFor("FAILS: adversarial generator, seed " + std::to_string(seed) +
                                    ", case " + std::to_string(index),
                                cr);
    writeSpec(failing, failures / id);
    for (const RunReport& r : cr.runs) {
      if (r.failures.empty()) continue;
      const std::string key = r.classKey();
      ++classes[key];
      if (reduced.count(key) || reduce_budget <= 0) continue;
      reduced.insert(key);
      const fs::path rdir = failures / (id + "_reduced_" + r.command);
      Spec small = reduce(spec, r.command, key, rdir, lim, int(reduce_budget));
      const fs::path rfile = writeSpec(small, rdir);
      const CaseReport again = runScenarioFile(rfile, rdir, lim, {r.command});
      small.comment = headerFor("FAILS (reduced): " + key + ", from " + id, again);
      writeSpec(small, rdir);
      std::cout << "reduced " << key << " -> " << (rdir / "scenario.yaml").string() << "\n";
    }
  }
  std::cout << "adversarial generator: seed " << seed << ", " << cases << " scenarios, " << failed
            << " failing; outcomes:";
  for (const auto& [k, v] : outcomes) std::cout << " [" << k << ": " << v << "]";
  std::cout << "\nfailure classes:";
  for (const auto& [k, v] : classes) std::cout << " [" << k << ": " << v << "]";
  std::cout << "\nfailing scenarios in " << failures.string() << "\n";
}

}  // namespace
}  // namespace pathdeform
