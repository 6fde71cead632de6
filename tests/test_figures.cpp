// Figures: every file is written, PNGs decode at the expected size and are not blank, SVGs
// are SVG; degenerate inputs (no iterations, no snapshots, no obstacles, NaN, one sample)
// do not throw. Simulation figures and the animation: from a real closed-loop run and from
// hand-made traces, with and without an occupancy map (a small rotated one, the Nav2 depot,
// Willow Garage for size).

#include <cairo/cairo.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "../src/render/plot.hpp"   // private to pathdeform_render: the raster crop
#include "../src/render/scene.hpp"  // private too: the thinning of dense scans
#include "pathdeform/io/map_file.hpp"
#include "pathdeform/maps/occupancy_map.hpp"
#include "pathdeform/record.hpp"
#include "pathdeform/render/figures.hpp"
#include "pathdeform/render/scenario_scene.hpp"
#include "pathdeform/sim/simulation.hpp"

namespace pathdeform {
namespace {

namespace fs = std::filesystem;

Polygon box(double x0, double x1, double y0, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

/// A trailer on a straight 8 m path with a box obstacle and two loose points (spec §14).
io::Scenario trailerScenario() {
  io::Scenario sc;
  sc.name = "figures_test";
  sc.model = std::make_shared<Trailer>();
  sc.bodies = {Body(0, box(-0.4, 0.4, -0.3, 0.3)), Body(1, box(-1.4, -0.3, -0.35, 0.35))};
  Vec start = Vec::Zero(4);
  Vec u(2);
  u << 1.0, 0.0;
  sc.initial_path = integrateInputs(*sc.model, start, {{u, 8.0}}, 0.04);
  sc.points = {Vec2(2.5, 0.9), Vec2(5.5, -0.8)};
  sc.polygons = {box(3.85, 4.15, 0.15, 0.45)};
  sc.polygon_spacing = 0.05;
  return sc;
}

/// A unicycle on a straight 4 m path, nothing else: enough for an animation page.
io::Scenario unicycleScenarioForFigures() {
  io::Scenario sc;
  sc.name = "page_test";
  sc.model = std::make_shared<Unicycle>();
  sc.bodies = {Body(0, box(-0.3, 0.3, -0.2, 0.2))};
  Vec u(2);
  u << 1.0, 0.0;
  sc.initial_path = integrateInputs(*sc.model, Vec::Zero(3), {{u, 4.0}}, 0.04);
  return sc;
}

/// The initial path with y bent by `amount` sin^2(pi s / S): a stand-in for a deformed path.
Path bent(const Path& path, double amount) {
  Path p = path;
  for (int j = 0; j < p.sampleCount(); ++j) {
    const double f = std::sin(M_PI * j / p.cells());
    p.samples()(1, j) -= amount * f * f;
  }
  return p;
}

DeformationRecord handRecord(const io::Scenario& sc, int iterations) {
  DeformationRecord rec;
  rec.initial = sc.initial_path;
  rec.final = bent(sc.initial_path, 0.5);
  rec.result.status = Status::CollisionFree;
  rec.result.iterations = iterations;
  rec.snapshots.emplace_back(0, rec.initial);
  for (int i = 1; i < iterations; i += 3) {
    rec.snapshots.emplace_back(i, bent(sc.initial_path, 0.5 * i / iterations));
  }
  rec.snapshots.emplace_back(iterations, rec.final);
  for (int i = 1; i <= iterations; ++i) {
    IterationReport r;
    r.iteration = i;
    r.potential = 1100.0 - 10.0 * i;
    r.potential_monitor = 1280.0 - 12.0 * i;
    r.step = 0.03 / (1.0 + 0.1 * i);
    r.colliding_samples = std::max(0, 40 - 4 * i);
    r.min_clearance = -0.2 + 0.03 * i;
    r.max_u_perp = 3e-3 * std::exp(-0.3 * i);
    r.boundary_residual = 1e-15 * i;
    r.sigma_min = 0.1;
    rec.history.push_back(r);
  }
  return rec;
}

/// A fresh directory per test and process; removed afterwards unless
/// PATHDEFORM_KEEP_FIGURES is set (to look at the figures).
fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("pathdeform_test_figures_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

class Figures : public ::testing::Test {
 protected:
  fs::path dir(const std::string& name) {
    dirs_.push_back(freshDir(name));
    return dirs_.back();
  }
  void TearDown() override {
    if (std::getenv("PATHDEFORM_KEEP_FIGURES") != nullptr) return;
    std::error_code ec;
    for (const auto& d : dirs_) fs::remove_all(d, ec);
  }

 private:
  std::vector<fs::path> dirs_;
};

/// Decodes a PNG and checks its size (height within [min_height, max_height]) and that a fair
/// share of pixels differs from the background.
void expectPng(const fs::path& file, int width, int min_height, int max_height) {
  SCOPED_TRACE(file.string());
  cairo_surface_t* s = cairo_image_surface_create_from_png(file.string().c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), width);
  EXPECT_GE(cairo_image_surface_get_height(s), min_height);
  EXPECT_LE(cairo_image_surface_get_height(s), max_height);
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const auto background = *reinterpret_cast<const std::uint32_t*>(data);
  long inked = 0;
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < w; ++x) inked += row[x] != background ? 1 : 0;
  }
  cairo_surface_destroy(s);
  // Axes, text and curves cover well over 1 % of the image; a blank one has none.
  EXPECT_GT(inked, static_cast<long>(w) * h / 100) << "PNG looks blank";
}

void expectSvg(const fs::path& file) {
  SCOPED_TRACE(file.string());
  std::ifstream in(file);
  ASSERT_TRUE(in.good());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  EXPECT_LT(text.size(), 3u << 20) << "SVG larger than 3 MB";
}

void expectAllFigures(const std::vector<std::string>& files, const fs::path& dir) {
  struct Expected {
    std::string stem;
    int width, min_height, max_height;
  };
  // The workspace figure's height follows the aspect of the scene.
  const std::vector<Expected> expected{{"workspace", 1600, 480, 1200},
                                       {"inputs", 1400, 1000, 1000},
                                       {"configuration", 1400, 1000, 1000},
                                       {"convergence", 1400, 1000, 1000}};
  EXPECT_EQ(files.size(), 2 * expected.size());
  for (const auto& e : expected) {
    const fs::path png = dir / (e.stem + ".png"), svg = dir / (e.stem + ".svg");
    EXPECT_NE(std::find(files.begin(), files.end(), png.string()), files.end()) << png;
    EXPECT_NE(std::find(files.begin(), files.end(), svg.string()), files.end()) << svg;
    ASSERT_TRUE(fs::exists(png)) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    expectPng(png, e.width, e.min_height, e.max_height);
    expectSvg(svg);
  }
}

TEST_F(Figures, WritesEveryFigureAsPngAndSvg) {
  const auto sc = trailerScenario();
  const auto rec = handRecord(sc, 12);
  const auto out = dir("full");
  const auto files = render::writeFigures(render::sceneOf(sc), rec, out.string());
  expectAllFigures(files, out);
}

TEST_F(Figures, UnicycleAndCarModels) {
  for (const std::shared_ptr<const KinematicModel>& model :
       {std::shared_ptr<const KinematicModel>(std::make_shared<Unicycle>()),
        std::shared_ptr<const KinematicModel>(std::make_shared<Car>())}) {
    SCOPED_TRACE(model->name());
    auto sc = trailerScenario();
    sc.model = model;
    sc.bodies = {Body(0, box(-0.2, 0.5, -0.15, 0.15))};
    Vec start = Vec::Zero(model->n());
    Vec u(2);
    u << 1.0, 0.0;
    sc.initial_path = integrateInputs(*model, start, {{u, 8.0}}, 0.04);
    const auto rec = handRecord(sc, 5);
    const auto out = dir(model->name());
    expectAllFigures(render::writeFigures(render::sceneOf(sc), rec, out.string()), out);
  }
}

TEST_F(Figures, NoIterationsNoSnapshotsNoObstacles) {
  auto sc = trailerScenario();
  sc.points.clear();
  sc.polygons.clear();
  DeformationRecord rec;
  rec.initial = sc.initial_path;
  rec.final = sc.initial_path;
  rec.result.status = Status::CollisionFree;
  const auto out = dir("empty");
  std::vector<std::string> files;
  ASSERT_NO_THROW(files = render::writeFigures(render::sceneOf(sc), rec, out.string()));
  expectAllFigures(files, out);
}

TEST_F(Figures, EmptyRecordFallsBackToTheScenarioPath) {
  const auto sc = trailerScenario();
  const DeformationRecord rec;  // default: no paths at all, status InvalidInput
  const auto out = dir("no_paths");
  EXPECT_NO_THROW(render::writeFigures(render::sceneOf(sc), rec, out.string()));
}

TEST_F(Figures, NaNValuesAreSkipped) {
  const auto sc = trailerScenario();
  auto rec = handRecord(sc, 8);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  rec.final.samples()(1, 10) = nan;
  rec.final.samples()(3, 20) = nan;
  rec.snapshots[1].second.samples()(0, 5) = nan;
  rec.history[2].potential = nan;
  rec.history[3].max_u_perp = nan;
  rec.history[4].min_clearance = std::numeric_limits<double>::infinity();
  rec.history[5].step = 0.0;  // not drawable on a log axis
  const auto out = dir("nan");
  std::vector<std::string> files;
  ASSERT_NO_THROW(files = render::writeFigures(render::sceneOf(sc), rec, out.string()));
  expectAllFigures(files, out);
}

TEST_F(Figures, SingleSamplePath) {
  auto sc = trailerScenario();
  Path single;
  single.samples() = sc.initial_path.samples().leftCols(1);
  DeformationRecord rec;
  rec.initial = single;
  rec.final = single;
  rec.snapshots.emplace_back(1, single);
  rec.history.resize(1);
  rec.history[0].iteration = 1;
  const auto out = dir("single");
  std::vector<std::string> files;
  ASSERT_NO_THROW(files = render::writeFigures(render::sceneOf(sc), rec, out.string()));
  EXPECT_EQ(files.size(), 8u);
}

// The real deformer on the demo scenario, a few iterations on a coarse path: what the CLI does.
TEST_F(Figures, FromARecordedDeformation) {
  auto sc = io::parseScenario(io::demoScenarioText(), "demo");
  sc.settings.max_iterations = 4;
  const Path initial = sc.initial_path.resampled(100);
  Deformer deformer(*sc.model, sc.bodies, sc.settings);
  const ObstaclePoints points(sc.obstaclePoints());
  const DeformationRecord rec = recordDeformation(deformer, initial, points, 3);
  const auto out = dir("recorded");
  expectAllFigures(render::writeFigures(render::sceneOf(sc), rec, out.string()), out);
}

TEST_F(Figures, MissingDirectoryThrows) {
  const auto sc = trailerScenario();
  const auto rec = handRecord(sc, 3);
  const fs::path out = dir("missing") / "does_not_exist";
  EXPECT_THROW(render::writeFigures(render::sceneOf(sc), rec, out.string()), std::runtime_error);
}

TEST_F(Figures, UnwritableFileThrows) {
  const auto sc = trailerScenario();
  const auto rec = handRecord(sc, 3);
  const auto out = dir("unwritable");
  // A directory where the PNG should go: the file cannot be created.
  fs::create_directories(out / "workspace.png");
  EXPECT_THROW(render::writeFigures(render::sceneOf(sc), rec, out.string()), std::runtime_error);
}

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
}

/// Files in `dir` whose name starts with '.' (the temporary files of an atomic write).
std::vector<std::string> hiddenFiles(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!name.empty() && name[0] == '.') names.push_back(name);
  }
  return names;
}

TEST_F(Figures, UnwritableFileThrowsNamingItAndLeavesNoTemporaryFile) {
  const auto sc = trailerScenario();
  const auto rec = handRecord(sc, 3);
  const auto out = dir("unwritable_named");
  fs::create_directories(out / "inputs.svg");  // the rename onto it fails
  try {
    render::writeFigures(render::sceneOf(sc), rec, out.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("inputs.svg"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(hiddenFiles(out).empty());
  // What was written before the failure is whole.
  expectPng(out / "workspace.png", 1600, 480, 1200);
}

// A folder nobody may write into: a clear error, nothing left. As root every folder is
// writable, so /proc stands in (no file can be created there).
TEST_F(Figures, UnwritableFolderThrowsAndLeavesNothing) {
  const auto sc = trailerScenario();
  const auto rec = handRecord(sc, 3);
  fs::path out = dir("read_only");
  const bool root = ::geteuid() == 0;
  if (root) {
    out = "/proc";
  } else {
    fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
  }
  try {
    render::writeFigures(render::sceneOf(sc), rec, out.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" + (out / "workspace.png").string()),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(render::writeAnimation(render::sceneOf(unicycleScenarioForFigures()), sim::Trace{},
                                      (out / "animation.html").string()),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(out / "workspace.png"));
  EXPECT_FALSE(fs::exists(out / "animation.html"));
  if (!root) {
    EXPECT_TRUE(fs::is_empty(out));
    fs::permissions(out, fs::perms::owner_all);
  }
}

// Two runs writing the same folder at once (two processes): every file decodes whole, no
// temporary file is left.
TEST_F(Figures, TwoRunsOnOneFolderLeaveWholeFiles) {
  const auto sc = trailerScenario();
  const auto out = dir("two_runs");
  std::vector<pid_t> children;
  for (int k = 0; k < 2; ++k) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int code = 0;
      try {
        for (int round = 0; round < 3; ++round) {
          render::writeFigures(render::sceneOf(sc), handRecord(sc, 6 + k), out.string());
          render::writeAnimation(render::sceneOf(unicycleScenarioForFigures()), sim::Trace{},
                                 (out / "animation.html").string());
        }
      } catch (...) {
        code = 1;
      }
      ::_exit(code);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  expectAllFigures({(out / "workspace.png").string(), (out / "workspace.svg").string(),
                    (out / "inputs.png").string(), (out / "inputs.svg").string(),
                    (out / "configuration.png").string(), (out / "configuration.svg").string(),
                    (out / "convergence.png").string(), (out / "convergence.svg").string()},
                   out);
  EXPECT_NE(readFile(out / "animation.html").find("</html>"), std::string::npos);
  EXPECT_TRUE(hiddenFiles(out).empty()) << hiddenFiles(out).front();
}

/// Distance from p to the polyline.
double polylineDistance(const std::vector<Vec2>& line, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < line.size(); ++i) {
    best = std::min(best, (p - line[i]).norm());
    if (i == 0) continue;
    const Vec2 a = line[i - 1], d = line[i] - a;
    const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
    best = std::min(best, (p - (a + t * d)).norm());
  }
  return best;
}

// The region that is never thinned holds every point within its radius of the polylines
// (seeded random polylines with short and long segments, random points), and reaches no
// farther than 1.8 radii.
TEST(DenseScans, NearRegionKeepsEveryPointWithinTheRadius) {
  std::mt19937 rng(20);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vec2> line;
    const int vertices = 2 + trial % 7;
    for (int i = 0; i < vertices; ++i) line.emplace_back(u(rng), u(rng));
    const double radius = 0.05 + 0.1 * trial;
    const render::scene::NearRegion near({line}, radius);
    for (int k = 0; k < 4000; ++k) {
      const Vec2 p(u(rng), u(rng));
      const double d = polylineDistance(line, p);
      if (d <= radius) ASSERT_TRUE(near.near(p)) << "trial " << trial << " d " << d;
      if (d > 1.8 * radius + 1e-9) ASSERT_FALSE(near.near(p)) << "trial " << trial << " d " << d;
    }
  }
}

// thinPoints: everything near kept, the rest capped, indices increasing.
TEST(DenseScans, ThinningKeepsNearPointsAndCapsTheOthers) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<Vec2> points(200000);
  for (auto& p : points) p = Vec2(u(rng), u(rng));
  const std::vector<Vec2> line{Vec2(-5.0, 0.0), Vec2(5.0, 0.0)};
  const render::scene::NearRegion near({line}, 0.5);
  const auto kept = render::scene::thinPoints(points, render::scene::Box{}, 0.04, near, 1000);
  ASSERT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  std::size_t within = 0, near_kept = 0, far_kept = 0;
  for (const auto& p : points) within += polylineDistance(line, p) <= 0.5 ? 1 : 0;
  for (std::size_t i : kept) (near.near(points[i]) ? near_kept : far_kept) += 1;
  EXPECT_GE(near_kept, within);
  EXPECT_LE(far_kept, 1000u);
  EXPECT_GT(far_kept, 300u);  // the clutter is still shown
}

// A scan of 300 000 points (clutter over 40 m x 40 m, a dense cluster by the path): the
// figures stay small (what is kept is the thinning tests' business).
TEST_F(Figures, DenseScanKeepsFilesSmall) {
  auto sc = trailerScenario();
  sc.polygons.clear();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-16.0, 24.0), near_x(3.0, 5.0), near_y(1.0, 1.2);
  sc.points.clear();
  for (int k = 0; k < 300000; ++k) sc.points.emplace_back(u(rng), u(rng));
  for (int k = 0; k < 2000; ++k) sc.points.emplace_back(near_x(rng), near_y(rng));
  const auto out = dir("dense");
  expectAllFigures(render::writeFigures(render::sceneOf(sc), handRecord(sc, 6), out.string()), out);
  EXPECT_LT(fs::file_size(out / "workspace.svg"), 3u << 20);
}

// ---------------------------------------------------------------------------------------
// Simulation figures and the animation

/// Pixels of a PNG that have exactly the colour 0xRRGGBB (opaque).
long countColour(const fs::path& file, std::uint32_t rgb) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(file.string().c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return -1;
  }
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  long count = 0;
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < w; ++x) count += row[x] == (0xFF000000u | rgb) ? 1 : 0;
  }
  cairo_surface_destroy(s);
  return count;
}

// The map shades of the figures (src/render/scene.hpp).
constexpr std::uint32_t kOccupiedShade = 0x4A4A4A, kUnknownShade = 0xC3CCD8;

/// A unicycle driving a straight 4 m path with an unmapped box in the way (the box is not in
/// the scenario's obstacles: the plan ignores it, the laser sees it).
io::Scenario unicycleScenario() {
  io::Scenario sc;
  sc.name = "sim_test";
  sc.model = std::make_shared<Unicycle>();
  sc.bodies = {Body(0, box(-0.3, 0.3, -0.2, 0.2))};
  Vec u(2);
  u << 1.0, 0.0;
  sc.initial_path = integrateInputs(*sc.model, Vec::Zero(3), {{u, 4.0}}, 0.04);
  sc.world_obstacles = {box(2.0, 2.3, -0.05, 0.35)};
  sc.polygons = {box(1.0, 1.3, -1.2, -0.9)};
  sc.simulation.timeout = 30.0;
  return sc;
}

/// The closed loop on the scenario, as `pathdeform simulate` runs it (without a map).
sim::Trace runSimulation(const io::Scenario& sc) {
  sim::SimulationInput in;
  in.model = sc.model;
  in.bodies = sc.bodies;
  in.planned = sc.initial_path;
  in.static_points = sc.obstaclePoints();
  std::vector<Polygon> truth = sc.polygons;
  truth.insert(truth.end(), sc.world_obstacles.begin(), sc.world_obstacles.end());
  in.world = sim::World(truth);
  in.lasers = sc.sensors;
  in.deformation = sc.settings;
  in.reactive = sc.reactive;
  in.follower = sc.follower;
  in.simulation = sc.simulation;
  return sim::simulate(in);
}

/// A trace made by hand: the robot drives the scenario's path in `seconds`, with a constant
/// localisation offset, three deformation cycles, snapshots and scan points on the unmapped
/// obstacles.
sim::Trace handTrace(const io::Scenario& sc, double seconds, double dt = 0.02) {
  sim::Trace tr;
  const Path& path = sc.initial_path;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  tr.q.resize(sc.model->n(), steps + 1);
  tr.q_estimated.resize(sc.model->n(), steps + 1);
  for (int j = 0; j <= steps; ++j) {
    tr.t.push_back(j * dt);
    tr.q.col(j) = path.at(path.length() * j / steps);
    tr.q_estimated.col(j) = tr.q.col(j);
    tr.q_estimated(0, j) += 0.03;
    tr.speed_scale.push_back(j < steps / 2 ? 1.0 : 0.5);
  }
  tr.planned = path;
  tr.final_path = bent(path, 0.4);
  tr.snapshots = {{0.0, path}, {0.3 * seconds, bent(path, 0.2)}, {seconds, tr.final_path}};
  for (int k = 1; k <= 3; ++k) {
    sim::DeformationEvent e;
    e.t = 0.2 * k * seconds;
    e.iterations = 10 * k;
    e.compute_time = 0.004 * k;
    e.status = k == 3 ? Status::CollisionFree : Status::MaxIterations;
    tr.deformations.push_back(e);
  }
  for (const Polygon& p : sc.world_obstacles) {
    for (const Vec2& v : sampleBoundary(p, 0.05)) tr.scan_points.push_back(v);
  }
  tr.status = sim::SimStatus::GoalReached;
  tr.time_to_goal = seconds;
  tr.min_clearance = 0.12;
  return tr;
}

/// A small map in a rotated frame: free inside, an occupied wall across, unknown at the rim.
std::shared_ptr<const maps::OccupancyMap> rotatedMap() {
  const int w = 90, h = 50;
  std::vector<maps::Cell> cells(static_cast<std::size_t>(w * h), maps::Cell::Free);
  std::vector<std::int8_t> occ(cells.size(), 0);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const auto i = static_cast<std::size_t>(r * w + c);
      if (r < 3 || r >= h - 3 || c < 3 || c >= w - 3) {
        cells[i] = maps::Cell::Unknown;
        occ[i] = -1;
      } else if (r == 40 || (c == 60 && r > 25)) {
        cells[i] = maps::Cell::Occupied;
        occ[i] = 100;
      }
    }
  }
  Pose2 origin;
  origin.origin = Vec2(-1.5, -2.8);
  origin.heading = 0.3;
  return std::make_shared<const maps::OccupancyMap>(w, h, 0.1, origin, std::move(cells),
                                                    std::move(occ));
}

const std::vector<std::string> kSimStems{"simulation", "snapshots", "timeline"};

void expectSimulationFigures(const std::vector<std::string>& files, const fs::path& dir) {
  EXPECT_EQ(files.size(), 2 * kSimStems.size());
  for (const auto& stem : kSimStems) {
    const fs::path png = dir / (stem + ".png"), svg = dir / (stem + ".svg");
    EXPECT_NE(std::find(files.begin(), files.end(), png.string()), files.end()) << png;
    ASSERT_TRUE(fs::exists(png)) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    const int width = stem == "snapshots" ? 1800 : stem == "simulation" ? 1600 : 1400;
    expectPng(png, width, 300, 2600);
    expectSvg(svg);
  }
}

/// The JSON blob of an animation page, after checking that the page needs nothing from
/// outside: no URL outside the data blob, no external script, style or font.
nlohmann::json animationJson(const fs::path& file) {
  const std::string html = readFile(file);
  EXPECT_NE(html.find("<canvas"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  const std::string open = R"(<script type="application/json" id="pathdeform-data">)";
  const auto a = html.find(open);
  const auto b = html.find("</script>", a);
  if (a == std::string::npos || b == std::string::npos) {
    ADD_FAILURE() << "no JSON blob in " << file;
    return {};
  }
  const std::string blob = html.substr(a + open.size(), b - a - open.size());
  nlohmann::json data;
  EXPECT_NO_THROW(data = nlohmann::json::parse(blob));
  return data;
}

/// Frames at the page's rate over the trace, each with a footprint per body; scan reveal
/// times non-decreasing.
void expectFrames(const nlohmann::json& data, const sim::Trace& trace, std::size_t bodies) {
  const auto& frames = data.at("frames");
  const double fps = data.at("fps").get<double>();
  const double duration = trace.t.empty() ? 0.0 : trace.t.back() - trace.t.front();
  const auto count = frames.at("t").size();
  EXPECT_NEAR(static_cast<double>(count), trace.t.empty() ? 0.0 : duration * fps + 1.0, 2.0);
  EXPECT_EQ(frames.at("footprints").size(), count);
  EXPECT_EQ(frames.at("q").size(), count);
  EXPECT_EQ(frames.at("xy").size(), 2 * count);
  for (const auto& f : frames.at("footprints")) EXPECT_EQ(f.size(), bodies);
  const auto& reveal = data.at("scan").at("t");
  EXPECT_EQ(data.at("scan").at("xy").size(), 2 * reveal.size());
  for (std::size_t i = 1; i < reveal.size(); ++i) {
    EXPECT_LE(reveal[i - 1].get<double>(), reveal[i].get<double>() + 1e-12);
  }
  EXPECT_EQ(data.at("events").size(), trace.deformations.size());
}

std::string base64Decode(const std::string& text) {
  std::string out;
  int bits = 0;
  std::uint32_t acc = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else
      break;  // '='
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xFFu);
    }
  }
  return out;
}

TEST(RasterCrop, KeepsEveryPixelOfTheRectangle) {
  render::plot::Raster image;
  image.width = 40;
  image.height = 30;
  image.x = 1.0;
  image.y = -2.0;
  image.yaw = 0.3;
  image.resolution = 0.25;
  for (int i = 0; i < image.width * image.height; ++i) {
    image.rgb.push_back(static_cast<std::uint32_t>(i));
  }
  auto pixel = [](const render::plot::Raster& r, const Vec2& p) -> long {
    const double c = std::cos(r.yaw), s = std::sin(r.yaw);
    const Vec2 d = p - Vec2(r.x, r.y);
    const double u = (c * d.x() + s * d.y()) / r.resolution,
                 v = (-s * d.x() + c * d.y()) / r.resolution;
    const int col = static_cast<int>(std::floor(u)), row = static_cast<int>(std::floor(v));
    if (col < 0 || row < 0 || col >= r.width || row >= r.height) return -1;
    return r.rgb[static_cast<std::size_t>(row * r.width + col)];
  };
  const double x0 = 2.0, y0 = -0.5, x1 = 4.5, y1 = 1.5;
  const auto crop = render::plot::cropRaster(image, x0, y0, x1, y1);
  ASSERT_FALSE(crop.empty());
  EXPECT_LT(crop.width * crop.height, image.width * image.height / 2);
  const unsigned seed = 7;
  std::srand(seed);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p(x0 + (x1 - x0) * std::rand() / RAND_MAX, y0 + (y1 - y0) * std::rand() / RAND_MAX);
    const long want = pixel(image, p);
    if (want < 0) continue;
    ASSERT_EQ(pixel(crop, p), want) << "seed " << seed << " point " << p.transpose();
  }
  EXPECT_TRUE(render::plot::cropRaster(image, 100.0, 100.0, 101.0, 101.0).empty());
  const std::string png = render::plot::rasterPng(crop);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST_F(Figures, SimulationFiguresAndAnimationOfAClosedLoopRun) {
  const auto sc = unicycleScenario();
  const sim::Trace trace = runSimulation(sc);
  ASSERT_GT(trace.t.size(), 10u) << trace.message;
  const auto out = dir("sim_run");
  expectSimulationFigures(render::writeSimulationFigures(render::sceneOf(sc), trace, out.string()), out);
  const fs::path html = out / "animation.html";
  render::writeAnimation(render::sceneOf(sc), trace, html.string());
  const auto data = animationJson(html);
  expectFrames(data, trace, sc.bodies.size());
  EXPECT_TRUE(data.at("map").is_null());
  EXPECT_LT(fs::file_size(html), 1u << 20);
}

TEST_F(Figures, SimulationFiguresOnARotatedMap) {
  auto sc = unicycleScenario();
  sc.map = rotatedMap();
  const sim::Trace trace = handTrace(sc, 10.0);
  const auto out = dir("sim_map");
  expectSimulationFigures(render::writeSimulationFigures(render::sceneOf(sc), trace, out.string()), out);
  // The map is drawn: its occupied wall and unknown rim are in view.
  EXPECT_GT(countColour(out / "simulation.png", kOccupiedShade), 200);
  EXPECT_GT(countColour(out / "simulation.png", kUnknownShade), 200);
  EXPECT_GT(countColour(out / "snapshots.png", kOccupiedShade), 200);
  // The workspace figure of `deform` draws it too.
  const auto ws = dir("ws_map");
  expectAllFigures(render::writeFigures(render::sceneOf(sc), handRecord(sc, 6), ws.string()), ws);
  EXPECT_GT(countColour(ws / "workspace.png", kOccupiedShade), 200);

  const fs::path html = out / "animation.html";
  render::writeAnimation(render::sceneOf(sc), trace, html.string());
  const auto data = animationJson(html);
  expectFrames(data, trace, sc.bodies.size());
  ASSERT_TRUE(data.at("map").is_object());
  const std::string url = data["map"]["png"].get<std::string>();
  const std::string prefix = "data:image/png;base64,";
  ASSERT_EQ(url.rfind(prefix, 0), 0u);
  const std::string png = base64Decode(url.substr(prefix.size()));
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_NEAR(data["map"]["yaw"].get<double>(), 0.3, 1e-12);
}

TEST_F(Figures, SimulationFiguresOnTheDepotMap) {
  const std::string yaml = std::string(PATHDEFORM_SHARED_DIR) + "/data/maps/nav2_depot/depot.yaml";
  auto sc = unicycleScenario();
  sc.map = std::make_shared<const maps::OccupancyMap>(io::loadMap(yaml));
  Vec start(3);
  start << 2.0, 9.0, 0.0;
  Vec u(2);
  u << 1.0, 0.0;
  sc.initial_path = integrateInputs(*sc.model, start, {{u, 6.0}}, 0.04);
  sc.polygons.clear();
  sc.world_obstacles = {box(5.0, 5.4, 8.8, 9.3)};
  const sim::Trace trace = handTrace(sc, 14.0);
  const auto out = dir("depot");
  expectSimulationFigures(render::writeSimulationFigures(render::sceneOf(sc), trace, out.string()), out);
  EXPECT_GT(countColour(out / "simulation.png", kOccupiedShade), 50);
  const fs::path html = out / "animation.html";
  render::writeAnimation(render::sceneOf(sc), trace, html.string());
  expectFrames(animationJson(html), trace, sc.bodies.size());
}

// A building-sized map (962 x 1088 cells) and a short run: the view is the run's region, the
// files stay small.
TEST_F(Figures, BigMapKeepsFilesSmall) {
  const std::string yaml =
      std::string(PATHDEFORM_SHARED_DIR) + "/data/maps/willow_garage/willow-full-0.05.yaml";
  auto sc = unicycleScenario();
  sc.map = std::make_shared<const maps::OccupancyMap>(io::loadMap(yaml));
  Vec start(3);
  start << 20.0, 30.0, 0.0;
  Vec u(2);
  u << 1.0, 0.0;
  sc.initial_path = integrateInputs(*sc.model, start, {{u, 5.0}}, 0.04);
  sc.polygons.clear();
  sc.world_obstacles = {box(22.0, 22.4, 29.9, 30.4)};
  const sim::Trace trace = handTrace(sc, 12.0);
  const auto out = dir("willow");
  expectSimulationFigures(render::writeSimulationFigures(render::sceneOf(sc), trace, out.string()), out);
  for (const auto& stem : kSimStems)
    EXPECT_LT(fs::file_size(out / (stem + ".svg")), 1u << 20) << stem;
  const auto ws = dir("willow_ws");
  expectAllFigures(render::writeFigures(render::sceneOf(sc), handRecord(sc, 4), ws.string()), ws);
  EXPECT_LT(fs::file_size(ws / "workspace.svg"), 1u << 20);
  const fs::path html = out / "animation.html";
  render::writeAnimation(render::sceneOf(sc), trace, html.string());
  EXPECT_LT(fs::file_size(html), 1u << 20);
  expectFrames(animationJson(html), trace, sc.bodies.size());
}

// A two-minute trailer run in Willow Garage with many scan points: the page stays under
// 5 MB and every SVG under 3 MB (the limits we promise), frames at the page's rate.
TEST_F(Figures, TwoMinuteRunStaysSmall) {
  const std::string yaml =
      std::string(PATHDEFORM_SHARED_DIR) + "/data/maps/willow_garage/willow-full-0.05.yaml";
  auto sc = trailerScenario();
  sc.map = std::make_shared<const maps::OccupancyMap>(io::loadMap(yaml));
  Vec start = Vec::Zero(4);
  start << 12.0, 30.0, 0.0, 0.0;
  Vec u(2);
  u << 1.0, 0.0;
  Vec turn(2);
  turn << 1.0, 0.25;
  sc.initial_path = integrateInputs(*sc.model, start, {{u, 20.0}, {turn, 12.0}, {u, 20.0}}, 0.04);
  sc.polygons.clear();
  sc.points.clear();
  sc.world_obstacles = {box(20.0, 20.5, 30.3, 30.9), box(30.0, 30.6, 31.0, 31.5)};
  sim::Trace trace = handTrace(sc, 120.0);
  // 20 000 scan points in the order a forward laser sees them: 3 m ahead of the robot, up
  // to 3 m to either side.
  const unsigned seed = 11;
  std::srand(seed);
  const double S = sc.initial_path.length();
  trace.scan_points.clear();
  for (int k = 0; k < 20000; ++k) {
    const Vec q = sc.initial_path.at(std::min(S, S * k / 20000.0 + 3.0));
    const double side = 6.0 * std::rand() / RAND_MAX - 3.0;
    trace.scan_points.push_back(q.head<2>() + side * Vec2(-std::sin(q[2]), std::cos(q[2])));
  }
  const auto out = dir("two_minutes");
  expectSimulationFigures(render::writeSimulationFigures(render::sceneOf(sc), trace, out.string()), out);
  const fs::path html = out / "animation.html";
  render::writeAnimation(render::sceneOf(sc), trace, html.string());
  EXPECT_LT(fs::file_size(html), 5u << 20);
  expectFrames(animationJson(html), trace, sc.bodies.size());
}

TEST_F(Figures, TrailerTraceShowsTheHitchAngle) {
  auto sc = trailerScenario();
  sc.world_obstacles = {box(5.0, 5.3, 0.2, 0.6)};
  sim::Trace trace = handTrace(sc, 16.0);
  for (Eigen::Index j = 0; j < trace.q.cols(); ++j)
    trace.q(3, j) = 0.3 * std::sin(0.5 * trace.t[j]);
  const auto out = dir("sim_trailer");
  expectSimulationFigures(render::writeSimulationFigures(render::sceneOf(sc), trace, out.string()), out);
  // Five timeline rows for n = 4 (the hitch angle), four otherwise.
  cairo_surface_t* s = cairo_image_surface_create_from_png((out / "timeline.png").string().c_str());
  EXPECT_EQ(cairo_image_surface_get_height(s), 60 + 250 * 5);
  cairo_surface_destroy(s);
  const fs::path html = out / "animation.html";
  render::writeAnimation(render::sceneOf(sc), trace, html.string());
  expectFrames(animationJson(html), trace, sc.bodies.size());
}

TEST_F(Figures, DegenerateTracesDoNotThrow) {
  const auto sc = unicycleScenario();
  std::vector<std::pair<std::string, sim::Trace>> cases;
  cases.emplace_back("empty", sim::Trace{});  // no steps, no paths
  sim::Trace planned_only;
  planned_only.planned = sc.initial_path;
  planned_only.status = sim::SimStatus::Timeout;
  cases.emplace_back("planned_only", planned_only);
  sim::Trace bare = handTrace(sc, 6.0);
  bare.deformations.clear();
  bare.snapshots.clear();
  bare.scan_points.clear();
  bare.q_estimated.resize(0, 0);
  bare.speed_scale.clear();
  cases.emplace_back("bare", bare);
  sim::Trace one = handTrace(sc, 0.02);
  one.t.resize(1);
  one.q = one.q.leftCols(1).eval();
  one.q_estimated = one.q;
  one.speed_scale.resize(1);
  cases.emplace_back("one_step", one);
  sim::Trace nan = handTrace(sc, 4.0);
  nan.q(0, 10) = std::numeric_limits<double>::quiet_NaN();
  nan.min_clearance = std::numeric_limits<double>::infinity();
  nan.snapshots.emplace_back(std::numeric_limits<double>::quiet_NaN(), sc.initial_path);
  cases.emplace_back("nan", nan);
  sim::Trace mismatched = handTrace(sc, 4.0);
  mismatched.t.pop_back();  // t and q disagree: drawn as a trace without steps
  cases.emplace_back("mismatched", mismatched);
  for (const auto& [name, trace] : cases) {
    SCOPED_TRACE(name);
    const auto out = dir("degenerate_" + name);
    std::vector<std::string> files;
    ASSERT_NO_THROW(files = render::writeSimulationFigures(render::sceneOf(sc), trace, out.string()));
    expectSimulationFigures(files, out);
    const fs::path html = out / "animation.html";
    ASSERT_NO_THROW(render::writeAnimation(render::sceneOf(sc), trace, html.string()));
    const auto data = animationJson(html);
    if (name == "empty" || name == "planned_only" || name == "mismatched") {
      EXPECT_EQ(data.at("frames").at("t").size(), 0u);
    }
  }
  auto with_map = sc;
  with_map.map = rotatedMap();
  const auto out = dir("degenerate_map");
  EXPECT_NO_THROW(render::writeSimulationFigures(render::sceneOf(with_map), sim::Trace{}, out.string()));
  EXPECT_NO_THROW(render::writeAnimation(render::sceneOf(with_map), sim::Trace{}, (out / "a.html").string()));
}

TEST_F(Figures, SimulationOutputErrorsThrow) {
  const auto sc = unicycleScenario();
  const sim::Trace trace = handTrace(sc, 2.0);
  const fs::path missing = dir("sim_missing") / "does_not_exist";
  EXPECT_THROW(render::writeSimulationFigures(render::sceneOf(sc), trace, missing.string()), std::runtime_error);
  EXPECT_THROW(render::writeAnimation(render::sceneOf(sc), trace, (missing / "a.html").string()),
               std::runtime_error);
}

}  // namespace
}  // namespace pathdeform
