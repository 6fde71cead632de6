// The animation of a run: one self-contained HTML page (no scripts, fonts or images fetched)
// with a canvas, a small player in plain JavaScript and the run as a JSON blob. The map is
// embedded as a PNG data URL of the part in view; frames are thinned to kFramesPerSecond of
// simulated time and every number is rounded to 3 decimals, which keeps a 2-minute run at a
// few hundred kB.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathdeform/render/figures.hpp"
#include "pathdeform/sim/world.hpp"
#include "plot.hpp"
#include "scene.hpp"

namespace pathdeform::render {

namespace {

using nlohmann::json;

constexpr double kFramesPerSecond = 15.0;  ///< frames per simulated second
constexpr int kMaxPathPoints = 1500;       ///< samples kept per drawn path
constexpr int kGhosts = 16;                ///< faint footprints left along the way
constexpr double kCropAspect = 2.4;        ///< the map is embedded at least this wide / tall
constexpr double kDotsPerView = 900.0;     ///< far from the paths, one point per view/900

/// Rounded to 3 decimals (mm, ms); non-finite values become null.
json r3(double v) {
  if (!std::isfinite(v)) return nullptr;
  const double r = std::round(v * 1000.0) / 1000.0;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto b = (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16) |
                   (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8) |
                   static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 2]));
    out += kAlphabet[(b >> 18) & 63];
    out += kAlphabet[(b >> 12) & 63];
    out += kAlphabet[(b >> 6) & 63];
    out += kAlphabet[b & 63];
  }
  if (i < bytes.size()) {
    auto b = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    const bool two = i + 1 < bytes.size();
    if (two) b |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += kAlphabet[(b >> 18) & 63];
    out += kAlphabet[(b >> 12) & 63];
    out += two ? kAlphabet[(b >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

/// [x0, y0, x1, y1, ...]
json flat(const std::vector<Vec2>& points) {
  json a = json::array();
  for (const Vec2& p : points) {
    a.push_back(r3(p.x()));
    a.push_back(r3(p.y()));
  }
  return a;
}

/// The reference point (x, y) of a path, at most kMaxPathPoints of its samples (ends kept).
json pathXY(const Path& path, int n) {
  json a = json::array();
  if (path.sampleCount() == 0 || path.n() != n || n < 2) return a;
  const int count = path.sampleCount();
  const int stride = std::max(1, (count + kMaxPathPoints - 1) / kMaxPathPoints);
  for (int j = 0; j < count; j += stride) {
    a.push_back(r3(path.samples()(0, j)));
    a.push_back(r3(path.samples()(1, j)));
  }
  if ((count - 1) % stride != 0) {
    a.push_back(r3(path.samples()(0, count - 1)));
    a.push_back(r3(path.samples()(1, count - 1)));
  }
  return a;
}

/// Steps shown as frames: one per 1/kFramesPerSecond of simulated time, the last included.
std::vector<Eigen::Index> frameSteps(const sim::Trace& trace) {
  std::vector<Eigen::Index> steps;
  const double period = 1.0 / kFramesPerSecond;
  double next = -std::numeric_limits<double>::infinity();
  const auto count = static_cast<Eigen::Index>(trace.t.size());
  for (Eigen::Index j = 0; j < count; ++j) {
    if (!trace.q.col(j).allFinite()) continue;
    const double t = trace.t[static_cast<std::size_t>(j)];
    if (t >= next - 1e-9 || j == count - 1) {
      steps.push_back(j);
      next = std::isfinite(next) ? std::max(next + period, t - 0.5 * period) : t + period;
    }
  }
  return steps;
}

json animationData(const Scene& scenario, const sim::Trace& trace) {
  const KinematicModel& model = *scenario.model;
  const int n = model.n();
  const bool steps = scene::hasSteps(trace, n);
  const scene::Box v = scene::view(scenario, scene::interestBox(scenario, trace));

  json d;
  d["name"] = scenario.name;
  d["model"] = model.name();
  d["status"] = sim::to_string(trace.status);
  d["message"] = trace.message;
  d["n"] = n;
  d["coordinates"] = model.coordinateNames();
  d["fps"] = kFramesPerSecond;
  d["min_clearance"] = r3(trace.min_clearance);
  d["stops"] = trace.stops;
  d["view"] = {r3(v.x0), r3(v.y0), r3(v.x1), r3(v.y1)};

  d["map"] = nullptr;
  if (scenario.drawnMap()) {
    // The canvas keeps the view's aspect only while it fits the window: crop the map wider
    // (and taller) than the view so that the bands a window adds are not left blank.
    const double w = v.x1 - v.x0, h = v.y1 - v.y0;
    const double grow_x = 0.5 * std::max(0.0, kCropAspect * h - w);
    const double grow_y = 0.5 * std::max(0.0, w / kCropAspect - h);
    const plot::Raster crop = plot::cropRaster(*scene::mapRaster(*scenario.drawnMap()), v.x0 - grow_x,
                                               v.y0 - grow_y, v.x1 + grow_x, v.y1 + grow_y);
    if (!crop.empty()) {
      d["map"] = {{"png", "data:image/png;base64," + base64(plot::rasterPng(crop))},
                  {"x", crop.x},
                  {"y", crop.y},
                  {"yaw", crop.yaw},
                  {"resolution", crop.resolution},
                  {"width", crop.width},
                  {"height", crop.height},
                  {"name", scene::mapName(scenario)}};
    }
  }

  json known = json::array(), unmapped = json::array();
  for (const Polygon& p : scenario.polygons) known.push_back(flat(p));
  for (const Polygon& p : scenario.world_obstacles) unmapped.push_back(flat(p));
  d["known_polygons"] = known;
  // Points in view: all of those near the robot's paths, the others thinned to about one per
  // 1/kDotsPerView of the view (the first seen of each cell), the page stays small.
  const scene::NearRegion near = scene::nearRegion(scenario, trace);
  const double cell = std::max(v.x1 - v.x0, v.y1 - v.y0) / kDotsPerView;
  std::vector<Vec2> known_points;
  for (std::size_t i : scene::thinPoints(scenario.points, v, cell, near, scene::kMaxFarDots))
    known_points.push_back(scenario.points[i]);
  d["known_points"] = flat(known_points);
  d["unmapped_polygons"] = unmapped;

  // Scan points, with the time each was first seen (non-decreasing).
  const auto reveal = scene::scanRevealTimes(scenario, trace);
  json scan_xy = json::array(), scan_t = json::array();
  for (std::size_t i : scene::thinPoints(trace.scan_points, v, cell, near, scene::kMaxFarDots)) {
    const Vec2& p = trace.scan_points[i];
    scan_xy.push_back(r3(p.x()));
    scan_xy.push_back(r3(p.y()));
    scan_t.push_back(r3(reveal[i]));
  }
  d["scan"] = {{"xy", scan_xy}, {"t", scan_t}};

  d["planned"] = pathXY(trace.planned, n);
  d["final"] = pathXY(trace.final_path, n);
  json snaps = json::array();
  for (const auto& [t, path] : trace.snapshots) {
    if (path.sampleCount() == 0 || path.n() != n || !std::isfinite(t)) continue;
    snaps.push_back({{"t", r3(t)}, {"xy", pathXY(path, n)}});
  }
  std::stable_sort(snaps.begin(), snaps.end(), [](const json& a, const json& b) {
    return a["t"].get<double>() < b["t"].get<double>();
  });
  d["snapshots"] = snaps;

  json events = json::array();
  for (const auto& e : trace.deformations) {
    events.push_back({{"t", r3(e.t)},
                      {"sigma_a", r3(e.sigma_a)},
                      {"sigma_b", r3(e.sigma_b)},
                      {"iterations", e.iterations},
                      {"status", to_string(e.status)},
                      {"ms", r3(e.compute_time * 1e3)}});
  }
  d["events"] = events;
  json replans = json::array();
  for (const auto& r : trace.replans)
    replans.push_back({{"t", r3(r.t)}, {"reason", reactive::to_string(r.reason)}, {"planned", r.planned}});
  d["replans"] = replans;
  json holds = json::array();
  for (const auto& h : trace.holds)
    holds.push_back({{"start", r3(h.start)}, {"end", r3(h.end)}, {"reason", reactive::to_string(h.reason)}});
  d["holds"] = holds;

  std::vector<Body> bodies;
  json body_json = json::array();
  for (const Body& b : scenario.bodies) {
    if (b.frame < 0 || b.frame >= model.frameCount() || b.polygon.size() < 2) continue;
    bodies.push_back(b);
    body_json.push_back(
        {{"frame", b.frame}, {"name", model.frameName(b.frame)}, {"polygon", flat(b.polygon)}});
  }
  d["bodies"] = body_json;

  json ft = json::array(), fq = json::array(), fxy = json::array(), fs = json::array(),
       fp = json::array();
  if (steps) {
    const bool scaled = trace.speed_scale.size() == trace.t.size();
    for (const Eigen::Index j : frameSteps(trace)) {
      const auto q = trace.q.col(j);
      ft.push_back(r3(trace.t[static_cast<std::size_t>(j)]));
      json qj = json::array();
      for (int i = 0; i < n; ++i) qj.push_back(r3(q[i]));
      fq.push_back(qj);
      fxy.push_back(n >= 2 ? r3(q[0]) : json(nullptr));
      fxy.push_back(n >= 2 ? r3(q[1]) : json(nullptr));
      fs.push_back(scaled ? r3(trace.speed_scale[static_cast<std::size_t>(j)]) : json(nullptr));
      json polys = json::array();
      for (const Polygon& p : sim::footprints(model, bodies, q)) polys.push_back(flat(p));
      fp.push_back(polys);
    }
  }
  d["frames"] = {{"t", ft}, {"q", fq}, {"xy", fxy}, {"speed", fs}, {"footprints", fp}};
  d["duration"] = ft.empty() ? json(0.0) : ft.back();
  d["ghosts"] = kGhosts;
  return d;
}

// The page. Colours follow the figures (scene.hpp).
constexpr const char* kHead = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>pathdeform animation</title>
<style>
  body { font-family: sans-serif; margin: 10px 16px; background: #f4f4f4; color: #222; }
  #head { font-size: 17px; margin-bottom: 6px; }
  #view { background: #fff; border: 1px solid #bbb; display: block; }
  #strip { background: #fff; border: 1px solid #bbb; border-top: none; display: block; cursor: pointer; }
  .caption { font-size: 12px; color: #555; margin-top: 2px; }
  #bar { display: flex; align-items: center; gap: 12px; margin: 6px 0; font-size: 14px; }
  #bar button { min-width: 76px; font-size: 14px; }
  #slider { flex: 1; }
  #info { font-family: monospace; font-size: 13px; white-space: pre; }
  #legend { font-size: 13px; margin-top: 6px; display: flex; flex-wrap: wrap; gap: 4px 16px; }
  #legend span.sw { display: inline-block; width: 22px; height: 11px; margin-right: 5px;
                    vertical-align: middle; border: 1px solid #777; }
</style>
</head>
<body>
<div id="head"></div>
<canvas id="view" width="800" height="500"></canvas>
<canvas id="strip" width="800" height="54"></canvas>
<div class="caption">strip: speed scale over time (blue), deformation cycles (ticks), replans (tall purple ticks), path snapshots (triangles); click it to jump</div>
<div id="bar">
  <button id="play" type="button">Play</button>
  <input id="slider" type="range" min="0" max="0" step="1" value="0">
  <label>speed <select id="speed"><option value="1">x1</option><option value="2">x2</option><option value="4">x4</option></select></label>
</div>
<div id="info"></div>
<div id="legend"></div>
<noscript>This page needs JavaScript to play the run.</noscript>
<script type="application/json" id="pathdeform-data">)HTML";

constexpr const char* kTail = R"HTML(</script>
<script>
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('pathdeform-data').textContent);
  var F = D.frames, NF = F.t.length;
  var view = document.getElementById('view'), strip = document.getElementById('strip');
  var ctx = view.getContext('2d'), sctx = strip.getContext('2d');
  var slider = document.getElementById('slider'), playButton = document.getElementById('play');
  var speedSelect = document.getElementById('speed'), info = document.getElementById('info');
  var C = { free: '#fbfbf8', occupied: '#4a4a4a', unknown: '#c3ccd8', known: '#c7c7c7',
            knownEdge: '#737373', unmapped: 'rgba(160,68,44,0.78)', unmappedEdge: '#5e1f10',
            scan: '#e69f00', planned: '#404040', path: '#009e73', executed: '#000000',
            robot: '213,94,0', trailer: '0,114,178', event: '#d55e00' };
  var x0 = D.view[0], y0 = D.view[1], x1 = D.view[2], y1 = D.view[3];
  var W = 800, H = 500, S = 1, OX = 0, OY = 0, dpr = window.devicePixelRatio || 1;
  var cur = 0, frame = 0, playing = false, last = null, mapImage = null;
  var duration = NF > 0 ? F.t[NF - 1] : 0, start = NF > 0 ? F.t[0] : 0;

  document.title = 'pathdeform: ' + D.name;
  document.getElementById('head').textContent = D.name + '  \u00b7  model ' + D.model +
      '  \u00b7  ' + D.status + (D.message ? ' (' + D.message + ')' : '') +
      '  \u00b7  ' + D.events.length + ' deformation cycles  \u00b7  min clearance ' +
      (D.min_clearance === null ? '-' : D.min_clearance.toFixed(3) + ' m');
  slider.max = Math.max(NF - 1, 0);
  if (NF === 0) { playButton.disabled = true; slider.disabled = true; }

  function legend() {
    var items = [];
    if (D.map) items.push([D.map.name + ': free', C.free], [D.map.name + ': occupied', C.occupied], [D.map.name + ': unknown', C.unknown]);
    if (D.known_polygons.length || D.known_points.length) items.push(['known obstacles', C.known]);
    if (D.unmapped_polygons.length) items.push(['unmapped obstacles (seen by the laser only)', C.unmapped]);
    items.push(['scan points (as they are seen)', C.scan], ['planned path (dashed)', C.planned],
               ['current path (latest snapshot)', C.path], ['executed trajectory', C.executed]);
    D.bodies.forEach(function (b) {
      var rgb = b.frame === 0 ? C.robot : C.trailer;
      var name = b.name + ' footprint';
      if (!items.some(function (i) { return i[0] === name; })) items.push([name, 'rgba(' + rgb + ',0.5)']);
    });
    items.push(['deformation cycle (strip)', C.event]);
    var el = document.getElementById('legend');
    items.forEach(function (i) {
      var s = document.createElement('span');
      var sw = document.createElement('span');
      sw.className = 'sw';
      sw.style.background = i[1];
      s.appendChild(sw);
      s.appendChild(document.createTextNode(i[0]));
      el.appendChild(s);
    });
  }

  function layout() {
    var vw = Math.max(x1 - x0, 1e-6), vh = Math.max(y1 - y0, 1e-6);
    W = Math.max(320, Math.min(window.innerWidth - 36, 1600));
    H = Math.max(220, Math.min(window.innerHeight - 250, Math.round(W * vh / vw)));
    S = Math.min(W / vw, H / vh);
    OX = (W - vw * S) / 2;
    OY = (H - vh * S) / 2;
    [[view, W, H], [strip, W, 54]].forEach(function (c) {
      c[0].width = Math.round(c[1] * dpr);
      c[0].height = Math.round(c[2] * dpr);
      c[0].style.width = c[1] + 'px';
      c[0].style.height = c[2] + 'px';
    });
  }

  function world() { ctx.setTransform(dpr * S, 0, 0, -dpr * S, dpr * (OX - x0 * S), dpr * (OY + y1 * S)); }
  function screen() { ctx.setTransform(dpr, 0, 0, dpr, 0, 0); }
  function px(p) { return p / S; }

  function polyPath(a) {
    ctx.beginPath();
    for (var i = 0; i + 1 < a.length; i += 2) {
      if (a[i] === null || a[i + 1] === null) continue;
      if (i === 0) ctx.moveTo(a[i], a[i + 1]); else ctx.lineTo(a[i], a[i + 1]);
    }
    ctx.closePath();
  }
  function line(a, count, color, width, dash) {
    var n = Math.min(a.length, count === undefined ? a.length : 2 * count);
    if (n < 4) return;
    ctx.beginPath();
    var pen = false;
    for (var i = 0; i + 1 < n; i += 2) {
      if (a[i] === null || a[i + 1] === null) { pen = false; continue; }
      if (pen) ctx.lineTo(a[i], a[i + 1]); else { ctx.moveTo(a[i], a[i + 1]); pen = true; }
    }
    ctx.strokeStyle = color;
    ctx.lineWidth = px(width);
    ctx.setLineDash(dash ? dash.map(px) : []);
    ctx.stroke();
    ctx.setLineDash([]);
  }
  function fillPoly(a, fill, edge, width) {
    polyPath(a);
    if (fill) { ctx.fillStyle = fill; ctx.fill(); }
    if (edge) { ctx.strokeStyle = edge; ctx.lineWidth = px(width); ctx.stroke(); }
  }
  function upper(a, v) {  // number of entries <= v in a sorted array
    var lo = 0, hi = a.length;
    while (lo < hi) { var m = (lo + hi) >> 1; if (a[m] <= v + 1e-9) lo = m + 1; else hi = m; }
    return lo;
  }
  function footprint(polys, alpha, width) {
    polys.forEach(function (p, i) {
      var rgb = D.bodies[i] && D.bodies[i].frame === 0 ? C.robot : C.trailer;
      fillPoly(p, 'rgba(' + rgb + ',' + alpha + ')', 'rgb(' + rgb + ')', width);
    });
  }
  function marker(x, y, color, diamond) {
    if (x === null || y === null || x === undefined) return;
    var r = px(7);
    ctx.beginPath();
    if (diamond) { ctx.moveTo(x, y + r * 1.3); ctx.lineTo(x + r * 1.3, y); ctx.lineTo(x, y - r * 1.3); ctx.lineTo(x - r * 1.3, y); ctx.closePath(); }
    else ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.fillStyle = color; ctx.fill();
    ctx.strokeStyle = '#000'; ctx.lineWidth = px(1.5); ctx.stroke();
  }

  function draw() {
    screen();
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, W, H);
    world();
    if (mapImage && mapImage.complete && mapImage.naturalWidth > 0) {
      var m = D.map;
      ctx.save();
      ctx.imageSmoothingEnabled = false;
      ctx.translate(m.x, m.y);
      ctx.rotate(m.yaw);
      ctx.scale(m.resolution, m.resolution);
      ctx.translate(0, m.height);
      ctx.scale(1, -1);
      ctx.drawImage(mapImage, 0, 0);
      ctx.restore();
    }
    D.known_polygons.forEach(function (p) { fillPoly(p, C.known, C.knownEdge, 1); });
    ctx.fillStyle = '#333';
    for (var k = 0; k + 1 < D.known_points.length; k += 2) {
      ctx.beginPath(); ctx.arc(D.known_points[k], D.known_points[k + 1], px(2), 0, 2 * Math.PI); ctx.fill();
    }
    D.unmapped_polygons.forEach(function (p) { fillPoly(p, C.unmapped, C.unmappedEdge, 1.2); });

    var t = NF > 0 ? cur : 0;
    var seen = upper(D.scan.t, t), h = px(2.6);
    ctx.fillStyle = C.scan;
    ctx.beginPath();
    for (var i = 0; i < seen; ++i) ctx.rect(D.scan.xy[2 * i] - h / 2, D.scan.xy[2 * i + 1] - h / 2, h, h);
    ctx.fill();

    line(D.planned, undefined, C.planned, 1.8, [9, 5]);
    var snap = null;
    D.snapshots.forEach(function (s) { if (s.t <= t + 1e-9) snap = s; });
    if (snap) line(snap.xy, undefined, C.path, 2.8);
    else if (NF === 0) line(D.final, undefined, C.path, 2.8);

    if (NF > 0) {
      var every = Math.max(1, Math.round((NF - 1) / Math.max(D.ghosts - 1, 1)));
      for (var g = 0; g < frame; g += every) footprint(F.footprints[g], 0.06, 1);
      line(F.xy, frame + 1, C.executed, 3);
      footprint(F.footprints[frame], 0.3, 2.2);
    }
    if (D.planned.length >= 2) {
      marker(D.planned[0], D.planned[1], '#009e73', false);
      marker(D.planned[D.planned.length - 2], D.planned[D.planned.length - 1], '#f0e442', true);
    }

    screen();
    // Scale bar: a round length near 1/8 of the width.
    var target = W / 8 / S, p10 = Math.pow(10, Math.floor(Math.log10(target)));
    var len = [1, 2, 5, 10].map(function (f) { return f * p10; }).filter(function (l) { return l <= target; }).pop() || p10;
    ctx.fillStyle = 'rgba(255,255,255,0.85)';
    ctx.fillRect(8, H - 34, len * S + 16, 26);
    ctx.strokeStyle = '#000'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(16, H - 14); ctx.lineTo(16 + len * S, H - 14); ctx.stroke();
    ctx.fillStyle = '#000'; ctx.font = '12px sans-serif';
    ctx.fillText(len + ' m', 18, H - 19);

    ctx.font = 'bold 16px sans-serif';
    ctx.fillStyle = 'rgba(255,255,255,0.85)';
    ctx.fillRect(8, 8, 130, 26);
    ctx.fillStyle = '#000';
    ctx.fillText('t = ' + t.toFixed(1) + ' s', 16, 27);
    // A one-line label on a coloured band at (x, y): what the robot is doing now.
    function label(text, x, y, fill, ink) {
      ctx.font = '14px sans-serif';
      ctx.fillStyle = fill;
      ctx.fillRect(x, y, ctx.measureText(text).width + 16, 26);
      ctx.fillStyle = ink;
      ctx.fillText(text, x + 8, y + 18);
    }
    var recent = null;
    D.events.forEach(function (e) { if (e.t <= t + 1e-9 && t - e.t < 0.6) recent = e; });
    if (recent)
      label('deforming: ' + recent.iterations + ' iterations, ' + recent.ms.toFixed(1) + ' ms, ' + recent.status,
            146, 8, 'rgba(213,94,0,0.9)', '#fff');
    var banner = null;
    D.holds.forEach(function (h) { if (h.start <= t + 1e-9 && t < h.end) banner = 'held: ' + h.reason.replace(/_/g, ' '); });
    D.replans.forEach(function (r) {
      if (r.t <= t + 1e-9 && t - r.t < 1.5) banner = 'replanned (' + r.reason.replace(/_/g, ' ') + '): ' + (r.planned ? 'new path' : 'no path found');
    });
    if (banner) label(banner, 8, 40, 'rgba(204,121,167,0.92)', '#000');
    drawStrip(t);
    var done = 0;
    D.events.forEach(function (e) { if (e.t <= t + 1e-9) ++done; });
    var q = NF > 0 ? F.q[frame] : [];
    var extra = '';
    if (D.n === 4 && q.length === 4 && q[3] !== null) extra = '  ' + D.coordinates[3] + ' ' + q[3].toFixed(3) + ' rad';
    var status = NF === 0 ? 'no simulation steps: ' + D.status : (t >= duration - 1e-9 ? D.status : 'running (ends ' + D.status + ')');
    info.textContent = 't = ' + t.toFixed(2) + ' s / ' + duration.toFixed(2) + ' s   status: ' + status +
        '   speed scale ' + (NF > 0 && F.speed[frame] !== null ? F.speed[frame].toFixed(2) : '-') +
        '   deformation cycles ' + done + '/' + D.events.length + '   scan points ' + seen + extra;
  }

  function stripX(t) { return 8 + (W - 16) * (duration > start ? (t - start) / (duration - start) : 0); }
  function drawStrip(t) {
    sctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    sctx.fillStyle = '#fff';
    sctx.fillRect(0, 0, W, 54);
    sctx.strokeStyle = '#999'; sctx.lineWidth = 1;
    sctx.beginPath(); sctx.moveTo(8, 46.5); sctx.lineTo(W - 8, 46.5); sctx.stroke();
    sctx.strokeStyle = '#0072b2'; sctx.lineWidth = 1.5;
    sctx.beginPath();
    for (var i = 0; i < NF; ++i) {
      var y = 46 - 30 * (F.speed[i] === null ? 0 : F.speed[i]);
      if (i === 0) sctx.moveTo(stripX(F.t[i]), y); else sctx.lineTo(stripX(F.t[i]), y);
    }
    sctx.stroke();
    sctx.strokeStyle = C.event; sctx.lineWidth = 1.5;
    D.events.forEach(function (e) {
      var x = Math.round(stripX(e.t)) + 0.5;
      sctx.beginPath(); sctx.moveTo(x, 4); sctx.lineTo(x, 14); sctx.stroke();
    });
    sctx.strokeStyle = '#cc79a7'; sctx.lineWidth = 3;
    D.replans.forEach(function (r) {
      var x = Math.round(stripX(r.t)) + 0.5;
      sctx.beginPath(); sctx.moveTo(x, 2); sctx.lineTo(x, 30); sctx.stroke();
    });
    sctx.fillStyle = C.path;
    D.snapshots.forEach(function (s) {
      var x = stripX(s.t);
      sctx.beginPath(); sctx.moveTo(x - 4, 54); sctx.lineTo(x + 4, 54); sctx.lineTo(x, 48); sctx.closePath(); sctx.fill();
    });
    sctx.strokeStyle = '#000'; sctx.lineWidth = 2;
    var cx = stripX(t);
    sctx.beginPath(); sctx.moveTo(cx, 0); sctx.lineTo(cx, 54); sctx.stroke();
  }

  function frameAt(t) {
    var k = upper(F.t, t) - 1;
    return Math.max(0, Math.min(NF - 1, k));
  }
  function seek(t) {
    cur = Math.max(start, Math.min(duration, t));
    frame = frameAt(cur);
    slider.value = frame;
    draw();
  }
  function tick(now) {
    if (!playing) return;
    if (last !== null) {
      cur += (now - last) / 1000 * Number(speedSelect.value);
      if (cur >= duration) { cur = duration; setPlaying(false); }
      frame = frameAt(cur);
      slider.value = frame;
      draw();
    }
    last = now;
    if (playing) window.requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on && NF > 0;
    playButton.textContent = playing ? 'Pause' : 'Play';
    last = null;
    if (playing) window.requestAnimationFrame(tick);
  }
  playButton.addEventListener('click', function () {
    if (!playing && cur >= duration - 1e-9) seek(start);
    setPlaying(!playing);
  });
  slider.addEventListener('input', function () { seek(F.t[Number(slider.value)]); });
  strip.addEventListener('mousedown', function (ev) {
    var r = strip.getBoundingClientRect();
    seek(start + (ev.clientX - r.left - 8) / (W - 16) * (duration - start));
  });
  document.addEventListener('keydown', function (ev) {
    if (ev.key === ' ' && ev.target === document.body) { ev.preventDefault(); playButton.click(); }
  });
  window.addEventListener('resize', function () { layout(); draw(); });

  legend();
  layout();
  if (D.map) {
    mapImage = new Image();
    mapImage.onload = draw;
    mapImage.src = D.map.png;
  }
  // "animation.html#t=12.5" opens at that time.
  var hash = /t=([0-9.]+)/.exec(window.location.hash);
  seek(hash ? Number(hash[1]) : start);
})();
</script>
</body>
</html>
)HTML";

}  // namespace

void writeAnimation(const Scene& scenario, const sim::Trace& trace,
                    const std::string& file) {
  if (!scenario.model) throw std::runtime_error("writeAnimation: the scenario has no model");
  std::string blob = animationData(scenario, trace).dump();
  // Inside <script> only "</script" and "<!--" matter; no '<' at all is simplest.
  std::string safe;
  safe.reserve(blob.size());
  for (char c : blob) {
    if (c == '<') {
      safe += "\\u003c";
    } else {
      safe += c;
    }
  }
  try {
    plot::writeFileAtomically(file, kHead + safe + kTail);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("writeAnimation: ") + e.what());
  }
}

}  // namespace pathdeform::render
