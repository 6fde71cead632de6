#pragma once
/// What the workspace figure, the simulation figures and the animation share, private to
/// pathdeform_render: the occupancy map as a raster, the view (region of interest) of a
/// scenario, its obstacles and the robot's footprints as plot items, and the reconstructed
/// times at which the scan points were first seen. Implemented in scene.cpp.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "pathdeform/render/figures.hpp"
#include "pathdeform/maps/occupancy_map.hpp"
#include "pathdeform/sim/simulation.hpp"
#include "plot.hpp"

namespace pathdeform::render::scene {

/// How a figure frames a scenario that has a map.
enum class MapView {
  RegionOfInterest,  ///< paths, footprints and obstacles, kMapViewMargin around them
  WholeMap,          ///< the map's bounds (and whatever lies outside them)
};
/// A building-sized map would shrink the robot to a dot and blow up the SVG.
inline constexpr MapView kDefaultMapView = MapView::RegionOfInterest;
inline constexpr double kMapViewMargin = 3.0;      ///< around the region of interest [m]
inline constexpr double kPlainViewMargin = 0.5;    ///< without a map [m]
inline constexpr std::size_t kMaxScanDots = 4000;  ///< scan points drawn per panel, away from the paths
inline constexpr std::size_t kMaxFarDots = 10000;  ///< obstacle points drawn away from the paths
/// Points within a body's bounding radius + min(d1, kNearMarginCap) of a body centre along a
/// drawn path are never thinned [m].
inline constexpr double kNearMarginCap = 1.0;

/// Shades of the map cells (distinct in grey print too) and of the obstacles.
inline const plot::Color kFreeCell = plot::Color::hex(0xFBFBF8);
inline const plot::Color kOccupiedCell = plot::Color::hex(0x4A4A4A);
inline const plot::Color kUnknownCell = plot::Color::hex(0xC3CCD8);
inline const plot::Color kKnownFill{0.78, 0.78, 0.78};
inline const plot::Color kKnownEdge{0.45, 0.45, 0.45};
inline const plot::Color kUnmappedFill = plot::Color::hex(0xA0442C, 0.78);
inline const plot::Color kUnmappedEdge = plot::Color::hex(0x5E1F10);
inline const plot::Color kScanColor = plot::Color::hex(0xE69F00);
inline const char* const kUnmappedLabel = "unmapped obstacles (seen by the laser only)";

/// An axis-aligned box [m]; empty until something finite is added.
struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;

  void add(const Vec2& p);
  void add(const Polygon& polygon);
  void add(const Box& box);
  bool valid() const { return x0 <= x1 && y0 <= y1; }
  Box grown(double margin) const { return {x0 - margin, y0 - margin, x1 + margin, y1 + margin}; }
};

/// Where points are never thinned: within `radius` of polylines. Conservative (a grid of
/// cells of a quarter radius): a point up to 1.8 radii away may count as near too, never one
/// closer than `radius` as far.
class NearRegion {
 public:
  NearRegion() = default;  ///< nothing is near
  NearRegion(const std::vector<std::vector<Vec2>>& polylines, double radius);
  bool near(const Vec2& p) const;
  bool empty() const { return cells_.empty(); }

 private:
  double cell_ = 1.0;
  std::unordered_set<std::uint64_t> cells_;
};

/// The region near the bodies along each path of `paths` (configurations as columns): body
/// centres' polylines, radius the largest bounding radius + min(d1, kNearMarginCap).
NearRegion nearRegion(const Scene& scenario, const std::vector<const Mat*>& paths);
/// The same for a run: planned, final, snapshot paths and the executed trajectory.
NearRegion nearRegion(const Scene& scenario, const sim::Trace& trace);

/// Indices (increasing) of the points to draw: every finite point in `near` (the plot draws
/// each device pixel once) and, of the others, the first in each `cell` x `cell` square, the
/// cell growing until at most `max_far` are left. Only points inside `box` when it is valid.
std::vector<std::size_t> thinPoints(const std::vector<Vec2>& points, const Box& box, double cell,
                                    const NearRegion& near, std::size_t max_far);
/// For a legend label: "N" when all `kept`, else "N, thinned away from the paths".
std::string countLabel(std::size_t total, std::size_t kept);

/// The world bounding box of the map's grid.
Box mapBox(const maps::OccupancyMap& map);
/// The map, one pixel per cell, in the shades above.
std::shared_ptr<const plot::Raster> mapRaster(const maps::OccupancyMap& map);

/// What a figure of the scenario should show, given the box of what matters in it: with a
/// map, that box grown by kMapViewMargin and kept within the map (or the map's bounds for
/// WholeMap); without one, the box grown by kPlainViewMargin. Never empty.
Box view(const Scene& scenario, const Box& interest, MapView mode = kDefaultMapView);
/// Fixes the panel's axes to the box.
void setView(plot::Panel& panel, const Box& box);

/// The raster under everything, with legend boxes for the free, occupied and unknown shades.
void addMap(plot::Panel& panel, const std::shared_ptr<const plot::Raster>& raster,
            const std::string& name = "map");
/// What the drawn map is called in a legend: "map" (known to the robot), or world.map's
/// name when only the true world's map is drawn.
std::string mapName(const Scene& scenario);
/// How far behind frame f's origin, along its x axis, a figure traces the frame (the
/// trailer's axle; 0 for a model the registry does not know) [m], and what that point is
/// called ("trailer axle", or "frame 1 origin").
double frameTraceOffset(const KinematicModel& model, int frame);
std::string frameTraceName(const KinematicModel& model);
/// obstacles.polygons (grey) and `points` (dark dots: obstacles.points as thinned by the
/// caller), labelled when `labels`; the label counts obstacles.points and those drawn.
void addKnownObstacles(plot::Panel& panel, const Scene& scenario,
                       const std::vector<Vec2>& points, bool labels = true);
/// world.obstacles in their distinct colour.
void addUnmappedObstacles(plot::Panel& panel, const Scene& scenario, bool labels = true);
/// Points as small dots, only those inside `box`: all of those in `near`, of the others at
/// most one per `cell` x `cell` square and at most kMaxScanDots (the cell grows until they
/// are). A long run keeps the SVG small; nothing near the robot's paths disappears.
void addScanPoints(plot::Panel& panel, const std::vector<Vec2>& points, const Box& box, double cell,
                   const NearRegion& near, const std::string& label);

/// The robot's (and trailer's) footprint at q: body 0 vermillion, the others blue; in the
/// legend as "<frame name> footprint<label_suffix>" unless label_suffix is nullopt.
void addFootprint(plot::Panel& panel, const Scene& scenario, ConstVecRef q,
                  double fill_alpha, double width,
                  const std::optional<std::string>& label_suffix = std::nullopt);
/// Box of the scenario's obstacles (polygons, points, world.obstacles).
Box obstacleBox(const Scene& scenario);
/// Box of the footprints at every `stride`-th column of q (and the last).
Box footprintBox(const Scene& scenario, const Mat& q, Eigen::Index stride);
/// What matters in a simulation: the planned, final and snapshot paths, the executed
/// trajectory with its footprints, the obstacles.
Box interestBox(const Scene& scenario, const sim::Trace& trace);

/// True when the trace has steps and its configurations match the model's dimension.
bool hasSteps(const sim::Trace& trace, int n);
/// About `count` step indices evenly spread in time, first and last included.
std::vector<Eigen::Index> evenTimes(const std::vector<double>& t, int count);
/// The step nearest to `time` (0 for an empty trace).
Eigen::Index nearestStep(const std::vector<double>& t, double time);

/// When each scan point was first seen [s]. The trace keeps the points in the order they were
/// seen but not their times: a point is given the first step, not earlier than the previous
/// point's, at which it lies within the laser's range and field of view of the estimated pose
/// (points are mapped through it). Non-decreasing; all 0 for a trace without steps.
std::vector<double> scanRevealTimes(const Scene& scenario, const sim::Trace& trace);

}  // namespace pathdeform::render::scene
