// Figures: every file is written, PNGs decode at the expected size and are not blank, SVGs
// are SVG; degenerate inputs (no iterations, no snapshots, no obstacles, NaN, one sample)
// do not throw.

#include <cairo/cairo.h>
#include <gtest/gtest.h>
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
#include <string>
#include <vector>

#include "pathdeform/record.hpp"
#include "pathdeform/render/figures.hpp"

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
  const auto files = render::writeFigures(sc, rec, out.string());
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
    expectAllFigures(render::writeFigures(sc, rec, out.string()), out);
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
  ASSERT_NO_THROW(files = render::writeFigures(sc, rec, out.string()));
  expectAllFigures(files, out);
}

TEST_F(Figures, EmptyRecordFallsBackToTheScenarioPath) {
  const auto sc = trailerScenario();
  const DeformationRecord rec;  // default: no paths at all, status InvalidInput
  const auto out = dir("no_paths");
  EXPECT_NO_THROW(render::writeFigures(sc, rec, out.string()));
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
  ASSERT_NO_THROW(files = render::writeFigures(sc, rec, out.string()));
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
  ASSERT_NO_THROW(files = render::writeFigures(sc, rec, out.string()));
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
  expectAllFigures(render::writeFigures(sc, rec, out.string()), out);
}

TEST_F(Figures, MissingDirectoryThrows) {
  const auto sc = trailerScenario();
  const auto rec = handRecord(sc, 3);
  const fs::path out = dir("missing") / "does_not_exist";
  EXPECT_THROW(render::writeFigures(sc, rec, out.string()), std::runtime_error);
}

TEST_F(Figures, UnwritableFileThrows) {
  const auto sc = trailerScenario();
  const auto rec = handRecord(sc, 3);
  const auto out = dir("unwritable");
  // A directory where the PNG should go: the file cannot be created.
  fs::create_directories(out / "workspace.png");
  EXPECT_THROW(render::writeFigures(sc, rec, out.string()), std::runtime_error);
}

}  // namespace
}  // namespace pathdeform
