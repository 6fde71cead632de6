// Python bindings of the core: types, models (with FieldModel defined by Python callables),
// geometry, paths, basis, potentials, the deformer and its recording.

#include "bindings.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "pathdeform/basis.hpp"
#include "pathdeform/deformer.hpp"
#include "pathdeform/geometry.hpp"
#include "pathdeform/model.hpp"
#include "pathdeform/models.hpp"
#include "pathdeform/path.hpp"
#include "pathdeform/potential.hpp"
#include "pathdeform/record.hpp"

namespace pathdeform::python {

using namespace pybind11::literals;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string shapeText(const py::array& a) {
  std::string out = "(";
  for (ssize_t i = 0; i < a.ndim(); ++i) out += (i ? ", " : "") + std::to_string(a.shape(i));
  return out + (a.ndim() == 1 ? ",)" : ")");
}

/// A KinematicModel whose fields (and optionally Jacobians and frame poses) are Python
/// callables. What is not supplied is differentiated exactly as pathdeform::FieldModel does
/// (central differences with step fd_step), by delegating to one.
class PythonFieldModel final : public KinematicModel {
 public:
  struct Frame {
    std::string name;
    py::object pose;      ///< pose(q) -> Pose2 or (x [m], y [m], heading [rad])
    py::object jacobian;  ///< jacobian(q) -> (3, n) d(x, y, heading)/dq, or None
  };

  PythonFieldModel(std::string name, int n, int k, py::object fields, std::vector<Frame> frames,
                   std::vector<int> angle_coordinates, std::vector<CoordinateBound> bounds,
                   double fd_step, py::object field_jacobian, py::object contracted_jacobian,
                   std::vector<std::string> coordinate_names)
      : fields_(std::move(fields)),
        field_jacobian_(std::move(field_jacobian)),
        contracted_jacobian_(std::move(contracted_jacobian)),
        frames_(std::move(frames)),
        names_(std::move(coordinate_names)),
        inner_(std::move(name), n, k, checkedFields(), innerFrames(), std::move(angle_coordinates),
               std::move(bounds), fd_step) {
    auto callable = [](const py::object& f) { return f.is_none() || PyCallable_Check(f.ptr()); };
    if (!callable(field_jacobian_) || !callable(contracted_jacobian_))
      throw std::invalid_argument("field model: field_jacobian and contracted_jacobian must be "
                                  "callables or None");
    for (const Frame& f : frames_)
      if (!PyCallable_Check(f.pose.ptr()) || !callable(f.jacobian))
        throw std::invalid_argument("field model: frame " + f.name +
                                    ": pose must be a callable, jacobian a callable or None");
    if (!names_.empty() && static_cast<int>(names_.size()) != n)
      throw std::invalid_argument("field model: coordinate_names needs " + std::to_string(n) +
                                  " names (got " + std::to_string(names_.size()) + ")");
  }
  PythonFieldModel(const PythonFieldModel&) = delete;
  PythonFieldModel& operator=(const PythonFieldModel&) = delete;

  ~PythonFieldModel() override {
    // The callables are Python objects: drop them with the GIL held (a C++ owner such as a
    // Scenario may be the last to let go, from code that runs without the GIL).
    if (!Py_IsInitialized() || _Py_IsFinalizing()) {
      fields_.release();
      field_jacobian_.release();
      contracted_jacobian_.release();
      for (Frame& f : frames_) f.pose.release(), f.jacobian.release();
      return;
    }
    py::gil_scoped_acquire gil;
    fields_ = py::object();
    field_jacobian_ = py::object();
    contracted_jacobian_ = py::object();
    frames_.clear();
  }

  std::string name() const override { return inner_.name(); }
  int n() const override { return inner_.n(); }
  int k() const override { return inner_.k(); }

  void fields(ConstVecRef q, MatRef B) const override { B = callFields(Vec(q)); }

  void fieldJacobian(int i, ConstVecRef q, MatRef dX) const override {
    if (field_jacobian_.is_none()) return inner_.fieldJacobian(i, q, dX);
    py::gil_scoped_acquire gil;
    dX = toMatrix(field_jacobian_(i, Vec(q)), n(), n(), "field_jacobian(i, q)");
  }

  void contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const override {
    if (!contracted_jacobian_.is_none()) {
      py::gil_scoped_acquire gil;
      A = toMatrix(contracted_jacobian_(Vec(q), Vec(u)), n(), n(), "contracted_jacobian(q, u)");
      return;
    }
    if (field_jacobian_.is_none()) return inner_.contractedJacobian(q, u, A);
    Mat dX(n(), n());
    A.setZero();
    for (int i = 0; i < n(); ++i) {
      fieldJacobian(i, q, dX);
      A += u[i] * dX;
    }
  }

  int frameCount() const override { return frames_.empty() ? 1 : static_cast<int>(frames_.size()); }
  std::string frameName(int frame) const override {
    if (frames_.empty()) return KinematicModel::frameName(frame);
    return frames_.at(static_cast<std::size_t>(frame)).name;
  }
  Pose2 framePose(int frame, ConstVecRef q, Mat3XRef J) const override {
    // Default frame "robot" = (q_0, q_1, q_2) with its exact Jacobian.
    if (frames_.empty()) return KinematicModel::framePose(frame, q, J);
    const Frame& f = frames_.at(static_cast<std::size_t>(frame));
    if (f.jacobian.is_none()) return inner_.framePose(frame, q, J);
    py::gil_scoped_acquire gil;
    const Vec qv(q);
    const Pose2 pose = toPose(f.pose(qv), f.name);
    J = toMatrix(f.jacobian(qv), 3, n(), ("frame " + f.name + " jacobian(q)").c_str());
    return pose;
  }
  std::vector<int> angleCoordinates() const override { return inner_.angleCoordinates(); }
  std::vector<CoordinateBound> bounds() const override { return inner_.bounds(); }
  std::vector<std::string> coordinateNames() const override {
    return names_.empty() ? KinematicModel::coordinateNames() : names_;
  }

  bool hasFieldJacobian() const { return !field_jacobian_.is_none(); }
  bool hasContractedJacobian() const { return !contracted_jacobian_.is_none(); }

 private:
  FieldModel::FieldsFn checkedFields() {
    return [this](const Vec& q) { return callFields(q); };
  }
  std::vector<FieldModel::Frame> innerFrames() {
    std::vector<FieldModel::Frame> out;
    for (std::size_t i = 0; i < frames_.size(); ++i)
      out.push_back({frames_[i].name, [this, i](const Vec& q) {
                       py::gil_scoped_acquire gil;
                       return toPose(frames_[i].pose(q), frames_[i].name);
                     }});
    return out;
  }

  Mat callFields(const Vec& q) const {
    py::gil_scoped_acquire gil;
    return toMatrix(fields_(q), static_cast<int>(q.size()), static_cast<int>(q.size()),
                    "fields(q)");
  }

  Mat toMatrix(const py::object& value, int rows, int cols, const char* what) const {
    auto arr = py::array_t<double, py::array::forcecast>::ensure(value);
    if (!arr) {
      PyErr_Clear();
      throw std::invalid_argument("field model " + inner_name() + ": " + what +
                                  " must return a " + std::to_string(rows) + " x " +
                                  std::to_string(cols) + " array of numbers");
    }
    if (arr.ndim() != 2 || arr.shape(0) != rows || arr.shape(1) != cols)
      throw std::invalid_argument("field model " + inner_name() + ": " + what +
                                  " must return a " + std::to_string(rows) + " x " +
                                  std::to_string(cols) + " array (got shape " + shapeText(arr) +
                                  ")");
    return arr.cast<Mat>();
  }

  Pose2 toPose(const py::object& value, const std::string& frame) const {
    if (py::isinstance<Pose2>(value)) return value.cast<Pose2>();
    auto arr = py::array_t<double, py::array::forcecast>::ensure(value);
    if (!arr || arr.ndim() != 1 || arr.shape(0) != 3) {
      PyErr_Clear();
      throw std::invalid_argument("field model " + inner_name() + ": frame " + frame +
                                  ": pose(q) must return a Pose2 or (x, y, heading)");
    }
    return Pose2{Vec2(arr.at(0), arr.at(1)), arr.at(2)};
  }

  std::string inner_name() const { return inner_.name(); }

  py::object fields_, field_jacobian_, contracted_jacobian_;
  std::vector<Frame> frames_;
  std::vector<std::string> names_;
  FieldModel inner_;  // after the members its lambdas use
};

Mat callFields(const KinematicModel& model, ConstVecRef q) {
  checkSize(q, model.n(), "q");
  Mat B(model.n(), model.n());
  model.fields(q, B);
  return B;
}

/// The Python object of a Path argument and the Path in it.
Path& pathOf(const py::object& obj) { return obj.cast<Path&>(); }

void checkPathSize(const KinematicModel& model, const Path& path) {
  if (path.n() != model.n())
    throw py::value_error("path: configurations have " + std::to_string(path.n()) +
                          " coordinates, the model needs " + std::to_string(model.n()));
  if (path.sampleCount() < 2) throw py::value_error("path: empty (no samples)");
}

}  // namespace

void bindCore(py::module_& m) {
  // --- types --------------------------------------------------------------------------------
  py::class_<Pose2>(m, "Pose2", "Planar pose X_WF of a frame: origin p_WF [m] and heading [rad].")
      .def(py::init([](const Vec2& origin, double heading) { return Pose2{origin, heading}; }),
           "origin"_a = Vec2(0.0, 0.0), "heading"_a = 0.0)
      .def_readwrite("origin", &Pose2::origin, "origin p_WF [m], shape (2,)")
      .def_readwrite("heading", &Pose2::heading, "heading [rad]")
      .def("apply", &Pose2::apply, "p_FQ"_a, "p_WQ [m] of a point given in this frame (p_FQ [m]).")
      .def("inverseApply", &Pose2::inverseApply, "p_WQ"_a,
           "p_FQ [m] of a point given in the world frame (p_WQ [m]).")
      .def("__repr__", [](const Pose2& p) {
        std::ostringstream out;
        out << "Pose2(origin=[" << p.origin.x() << ", " << p.origin.y()
            << "], heading=" << p.heading << ")";
        return out.str();
      });
  m.attr("kMaxDimension") = kMaxDimension;

  // --- models -------------------------------------------------------------------------------
  py::class_<CoordinateBound> bound(m, "CoordinateBound",
                                    "|q[index]| <= max_abs must hold along a path.");
  bound.def(py::init([](int index, double max_abs) { return CoordinateBound{index, max_abs}; }),
            "index"_a = 0, "max_abs"_a = 0.0)
      .def(py::init([](const py::tuple& t) {
             if (t.size() != 2) throw py::value_error("CoordinateBound: expected (index, max_abs)");
             return CoordinateBound{t[0].cast<int>(), t[1].cast<double>()};
           }),
           "pair"_a)
      .def_readwrite("index", &CoordinateBound::index, "coordinate index (0-based)")
      .def_readwrite("max_abs", &CoordinateBound::max_abs, "bound [rad] for angles")
      .def("__repr__", [](const CoordinateBound& b) {
        return "CoordinateBound(index=" + std::to_string(b.index) +
               ", max_abs=" + std::string(py::repr(py::float_(b.max_abs))) + ")";
      });
  py::implicitly_convertible<py::tuple, CoordinateBound>();

  py::class_<KinematicModel, std::shared_ptr<KinematicModel>>(
      m, "KinematicModel",
      "A driftless system q' = sum_i u_i X_i(q) with the extended field basis B(q) = [X_1 ... "
      "X_n]: the k control fields then n-k extra fields making B invertible (spec §2.2). "
      "Immutable.")
      .def("name", &KinematicModel::name)
      .def("n", &KinematicModel::n, "configuration dimension")
      .def("k", &KinematicModel::k, "number of real inputs (k < n)")
      .def("fields", &callFields, "q"_a, "B(q) = [X_1 ... X_n] as an (n, n) array.")
      .def(
          "fieldJacobian",
          [](const KinematicModel& self, int i, ConstVecRef q) {
            checkSize(q, self.n(), "q");
            if (i < 0 || i >= self.n()) throw py::index_error("field index out of range");
            Mat dX(self.n(), self.n());
            self.fieldJacobian(i, q, dX);
            return dX;
          },
          "i"_a, "q"_a, "dX_i/dq (n, n) for field index i in [0, n).")
      .def(
          "contractedJacobian",
          [](const KinematicModel& self, ConstVecRef q, ConstVecRef u) {
            checkSize(q, self.n(), "q");
            checkSize(u, self.n(), "u");
            Mat A(self.n(), self.n());
            self.contractedJacobian(q, u, A);
            return A;
          },
          "q"_a, "u"_a, "A(q, u) = sum_i u_i dX_i/dq (q), (n, n), spec §2.4.")
      .def("frameCount", &KinematicModel::frameCount, "number of body frames (frame 0 = robot)")
      .def(
          "frameName",
          [](const KinematicModel& self, int frame) {
            if (frame < 0 || frame >= self.frameCount()) throw py::index_error("frame out of range");
            return self.frameName(frame);
          },
          "frame"_a)
      .def(
          "framePose",
          [](const KinematicModel& self, int frame, ConstVecRef q) {
            checkSize(q, self.n(), "q");
            if (frame < 0 || frame >= self.frameCount()) throw py::index_error("frame out of range");
            FrameJacobian J(3, self.n());
            const Pose2 pose = self.framePose(frame, q, J);
            return py::make_tuple(pose, Mat(J));
          },
          "frame"_a, "q"_a,
          "(X_WF, J): the pose of body frame `frame` [m, m, rad] and its Jacobian "
          "d(x_F, y_F, heading_F)/dq, shape (3, n).")
      .def("angleCoordinates", &KinematicModel::angleCoordinates,
           "coordinates that are angles (unwrapped along a path)")
      .def("bounds", &KinematicModel::bounds, "bounds |q_i| <= max_abs [rad] every path respects")
      .def("coordinateNames", &KinematicModel::coordinateNames)
      .def("__repr__", [](const KinematicModel& self) {
        return "<pathdeform model " + self.name() + ": n=" + std::to_string(self.n()) +
               ", k=" + std::to_string(self.k()) + ">";
      });
  m.def("findFrame", &findFrame, "model"_a, "name"_a, "Index of a frame by name, or -1.");

  // The built-in models: their docstrings, parameter names and defaults from the registry
  // (models.hpp), which the scenario format, the docs and the campaign read too.
  auto described = [](const char* name) -> const ModelDescription& { return *findModel(name); };
  auto parameterDoc = [](const ModelDescription& d) {
    std::string doc;
    for (const ModelParameter& p : d.parameters)
      doc += (doc.empty() ? "" : "; ") + p.key + ": " + p.meaning + " [" + p.unit + "]";
    return doc;
  };
  auto defaultOf = [](const ModelDescription& d, std::size_t i) {
    return d.parameters.at(i).default_value;
  };
  const ModelDescription& unicycle = described("unicycle");
  const ModelDescription& trailer = described("trailer");
  const ModelDescription& car = described("car");
  py::class_<Unicycle, KinematicModel, std::shared_ptr<Unicycle>>(
      m, "Unicycle", (unicycle.summary + "; u_1 speed [m/s], u_2 turning rate [rad/s].").c_str())
      .def(py::init<>());
  py::class_<Trailer, KinematicModel, std::shared_ptr<Trailer>>(
      m, "Trailer",
      (trailer.summary + ". phi is the trailer angle relative to the robot; frame 1, "
                         "'trailer', has its origin at the hitch and its x axis along theta + phi.")
          .c_str())
      .def(py::init<double, double, double>(), py::arg(trailer.parameters.at(0).key.c_str()) = defaultOf(trailer, 0),
           py::arg(trailer.parameters.at(1).key.c_str()) = defaultOf(trailer, 1),
           py::arg(trailer.parameters.at(2).key.c_str()) = defaultOf(trailer, 2),
           parameterDoc(trailer).c_str())
      .def("l_r", &Trailer::l_r, "[m]")
      .def("l_t", &Trailer::l_t, "[m]")
      .def("maxHitchAngle", &Trailer::maxHitchAngle, "[rad]");
  py::class_<Car, KinematicModel, std::shared_ptr<Car>>(
      m, "Car",
      (car.summary + "; origin at the rear-axle midpoint; u_1 speed [m/s], u_2 steering rate "
                     "[rad/s].")
          .c_str())
      .def(py::init<double, double>(), py::arg(car.parameters.at(0).key.c_str()) = defaultOf(car, 0),
           py::arg(car.parameters.at(1).key.c_str()) = defaultOf(car, 1), parameterDoc(car).c_str())
      .def("wheelbase", &Car::wheelbase, "[m]")
      .def("maxSteering", &Car::maxSteering, "[rad]");
  // A unicycle or car towing trailers (issue 16).
  py::class_<Articulated::Link>(m, "TrailerLink",
                                "One towed trailer: hitch [m] behind the previous axle (negative: "
                                "ahead of it), length [m] from hitch to axle, max_angle [rad]")
      .def(py::init([](double hitch, double length, double max_angle) {
             return Articulated::Link{hitch, length, max_angle};
           }),
           "hitch"_a, "length"_a, "max_angle"_a = Articulated::Link{}.max_angle)
      .def_readwrite("hitch", &Articulated::Link::hitch)
      .def_readwrite("length", &Articulated::Link::length)
      .def_readwrite("max_angle", &Articulated::Link::max_angle);
  py::class_<Articulated, KinematicModel, std::shared_ptr<Articulated>>(
      m, "Articulated",
      "A unicycle or car ('unicycle', 'car') towing trailers: q = (x, y, theta, [steering], "
      "phi_1 .. phi_N), phi_i trailer i's heading relative to the body before it; frame i, "
      "'trailer<i>', has its origin at trailer i's hitch (docs/scenario.md, robot.trailers)")
      .def(py::init([](const std::string& tractor, std::vector<Articulated::Link> trailers,
                       double wheelbase, double max_steering) {
             if (tractor != "unicycle" && tractor != "car")
               throw py::value_error("tractor: expected 'unicycle' or 'car' (got '" + tractor +
                                     "')");
             return std::make_shared<Articulated>(tractor == "car" ? Articulated::Tractor::Car
                                                                   : Articulated::Tractor::Unicycle,
                                                  std::move(trailers), wheelbase, max_steering);
           }),
           "tractor"_a, "trailers"_a, "wheelbase"_a = defaultOf(car, 0),
           "max_steering"_a = defaultOf(car, 1))
      .def("trailers", &Articulated::trailers)
      .def("trailerCount", &Articulated::trailerCount)
      .def("firstTrailerCoordinate", &Articulated::firstTrailerCoordinate);

  // The registry itself.
  m.def(
      "models",
      [] {
        py::list out;
        for (const ModelDescription& d : builtInModels()) {
          py::list parameters;
          for (const ModelParameter& p : d.parameters) {
            py::dict entry;
            entry["key"] = p.key;
            entry["unit"] = p.unit;
            entry["default"] = p.default_value;
            entry["min"] = p.min;
            entry["max"] = p.max;
            entry["open_max"] = p.kind == ModelParameter::Kind::AngleBound;
            entry["meaning"] = p.meaning;
            parameters.append(entry);
          }
          py::dict entry;
          entry["name"] = d.name;
          entry["summary"] = d.summary;
          entry["parameters"] = parameters;
          entry["coordinates"] = d.coordinates;
          py::list inputs;
          for (const auto& [meaning, unit] : d.inputs) inputs.append(py::make_tuple(meaning, unit));
          entry["inputs"] = inputs;
          entry["planned"] = d.planning != PlanningKind::None;
          out.append(entry);
        }
        return out;
      },
      "The built-in models as the registry describes them (models.hpp): name, summary, "
      "parameters (key, unit, default, min, max, open_max, meaning), coordinates, inputs, "
      "planned.");
  m.def(
      "makeModel",
      [](const std::string& name, const py::dict& parameters) -> std::shared_ptr<KinematicModel> {
        const ModelDescription* d = findModel(name);
        if (!d)
          throw std::invalid_argument("unknown model \"" + name + "\" (expected " + modelNames() +
                                      ")");
        std::vector<double> values;
        std::size_t used = 0;
        for (const ModelParameter& p : d->parameters) {
          double v = p.default_value;
          if (parameters.contains(p.key.c_str())) {
            v = parameters[p.key.c_str()].cast<double>();
            ++used;
          }
          const bool open = p.kind == ModelParameter::Kind::AngleBound;
          if (!(v >= p.min && (open ? v < p.max : v <= p.max)))
            throw std::invalid_argument(name + "." + p.key + ": must be in [" + std::to_string(p.min) +
                                        ", " + (p.max_text.empty() ? std::to_string(p.max) : p.max_text) +
                                        (open ? ")" : "]") + " " + p.unit);
          values.push_back(v);
        }
        if (used != parameters.size())
          for (const auto& item : parameters) {
            const std::string key = py::str(item.first);
            bool known = false;
            for (const ModelParameter& p : d->parameters) known = known || p.key == key;
            if (!known) throw std::invalid_argument(name + ": unknown parameter \"" + key + "\"");
          }
        return std::const_pointer_cast<KinematicModel>(
            std::shared_ptr<const KinematicModel>(d->make(values)));
      },
      "name"_a, "parameters"_a = py::dict(),
      "A built-in model by its scenario name, from a dict of its parameters (the others take "
      "their defaults). Raises ValueError for an unknown name or parameter, or a value out of "
      "range.");
  m.def(
      "modelName",
      [](const KinematicModel& model) -> std::optional<std::string> {
        const ModelDescription* d = describeModel(model);
        if (!d) return std::nullopt;
        return d->name;
      },
      "model"_a, "The scenario name of a built-in model, or None (a FieldModel).");

  py::class_<PythonFieldModel, KinematicModel, std::shared_ptr<PythonFieldModel>> field_model(
      m, "FieldModel",
      "A model defined in Python by its vector fields.\n\n"
      "fields(q) -> (n, n) array B(q) = [X_1 ... X_n]: the k control fields, then n-k extra "
      "fields that make B invertible (spec §2.2; for a rolling robot the transposed no-slip "
      "constraint covectors). q is a float64 array of n values.\n"
      "frames: body frames, the first one 'robot'; each a FieldModel.Frame(name, pose, "
      "jacobian=None) or a tuple (name, pose[, jacobian]) with pose(q) -> Pose2 or (x [m], y "
      "[m], heading [rad]) and jacobian(q) -> (3, n). Empty: frame 'robot' = (q_0, q_1, q_2) "
      "with its exact Jacobian.\n"
      "angle_coordinates: indices of the angles; bounds: CoordinateBound or (index, max_abs "
      "[rad]) pairs; fd_step: the central finite-difference step for what is not given.\n"
      "field_jacobian(i, q) -> (n, n) dX_i/dq and contracted_jacobian(q, u) -> (n, n) sum_i "
      "u_i dX_i/dq are optional: without them the Jacobians are central finite differences, "
      "exactly as pathdeform::FieldModel in C++; with them the model reproduces an analytic "
      "built-in model to round-off. The deformation uses contracted_jacobian only; given "
      "field_jacobian alone, it is summed.\n"
      "The callables run with the GIL held; an exception they raise stops the C++ call and is "
      "re-raised.");
  py::class_<PythonFieldModel::Frame>(field_model, "Frame", "A body frame of a FieldModel.")
      .def(py::init([](std::string name, py::object pose, py::object jacobian) {
             return PythonFieldModel::Frame{std::move(name), std::move(pose), std::move(jacobian)};
           }),
           "name"_a, "pose"_a, "jacobian"_a = py::none())
      .def(py::init([](const py::tuple& t) {
             if (t.size() < 2 || t.size() > 3)
               throw py::value_error("FieldModel.Frame: expected (name, pose[, jacobian])");
             return PythonFieldModel::Frame{t[0].cast<std::string>(), t[1],
                                            t.size() == 3 ? py::object(t[2]) : py::object(py::none())};
           }),
           "spec"_a)
      .def_readonly("name", &PythonFieldModel::Frame::name)
      .def_readonly("pose", &PythonFieldModel::Frame::pose)
      .def_readonly("jacobian", &PythonFieldModel::Frame::jacobian);
  py::implicitly_convertible<py::tuple, PythonFieldModel::Frame>();
  field_model
      .def(py::init([](std::string name, int n, int k, py::object fields,
                       std::vector<PythonFieldModel::Frame> frames, std::vector<int> angles,
                       std::vector<CoordinateBound> bounds, double fd_step,
                       py::object field_jacobian, py::object contracted_jacobian,
                       std::optional<std::vector<std::string>> names) {
             if (!PyCallable_Check(fields.ptr()))
               throw py::type_error("FieldModel: fields must be a callable fields(q) -> (n, n)");
             return std::make_shared<PythonFieldModel>(
                 std::move(name), n, k, std::move(fields), std::move(frames), std::move(angles),
                 std::move(bounds), fd_step, std::move(field_jacobian),
                 std::move(contracted_jacobian), names.value_or(std::vector<std::string>{}));
           }),
           "name"_a, "n"_a, "k"_a, "fields"_a, "frames"_a = std::vector<PythonFieldModel::Frame>{},
           "angle_coordinates"_a = std::vector<int>{2},
           "bounds"_a = std::vector<CoordinateBound>{}, "fd_step"_a = 1e-6, py::kw_only(),
           "field_jacobian"_a = py::none(), "contracted_jacobian"_a = py::none(),
           "coordinate_names"_a = py::none())
      .def_property_readonly("has_field_jacobian", &PythonFieldModel::hasFieldJacobian)
      .def_property_readonly("has_contracted_jacobian", &PythonFieldModel::hasContractedJacobian);

  // --- geometry -----------------------------------------------------------------------------
  m.def("isConvexCounterClockwise", &isConvexCounterClockwise, "polygon"_a,
        "True for a convex counter-clockwise polygon ((M, 2) vertices [m]) of >= 3 distinct "
        "vertices.");
  m.def("signedArea", &signedArea, "polygon"_a, "[m^2], positive for counter-clockwise.");
  py::class_<BoundaryPoint>(m, "BoundaryPoint")
      .def_readonly("point", &BoundaryPoint::point, "closest boundary point [m]")
      .def_readonly("distance", &BoundaryPoint::distance, "|p - point| [m]")
      .def_readonly("inside", &BoundaryPoint::inside, "p strictly inside the polygon");
  m.def(
      "closestBoundaryPoint",
      [](const Polygon& polygon, const Vec2& p) {
        if (!isConvexCounterClockwise(polygon))
          throw py::value_error("polygon: not convex and counter-clockwise");
        return closestBoundaryPoint(polygon, p);
      },
      "convex_ccw"_a, "p"_a, "Closest point on the boundary of a convex ccw polygon to p [m].");
  m.def("pointInPolygon", &pointInPolygon, "polygon"_a, "p"_a,
        "Even-odd point-in-polygon test, any simple polygon.");
  m.def(
      "sampleBoundary",
      [](const Polygon& polygon, double spacing) {
        if (!(spacing > 0.0) || !std::isfinite(spacing))
          throw py::value_error("spacing: must be a positive number");
        return sampleBoundary(polygon, spacing);
      },
      "polygon"_a, "spacing"_a,
      "(M, 2) points on the polygon's boundary at most `spacing` [m] apart, vertices included.");

  py::class_<Body>(m, "Body", "A rigid body of the robot: a convex polygon fixed in a body frame.")
      .def(py::init<int, Polygon>(), "frame"_a, "polygon"_a,
           "frame: index in the model (0 = robot); polygon: (M, 2) vertices p_FV [m] in that "
           "frame, counter-clockwise.")
      .def_readonly("frame", &Body::frame)
      .def_readonly("polygon", &Body::polygon, "(M, 2) vertices in the frame [m]")
      .def_readonly("box_min", &Body::box_min, "bounding box, in the frame [m]")
      .def_readonly("box_max", &Body::box_max)
      .def_readonly("center", &Body::center, "centre of the bounding box [m]")
      .def_readonly("radius", &Body::radius, "bounding circle about center [m]")
      .def("__repr__", [](const Body& b) {
        return "Body(frame=" + std::to_string(b.frame) + ", " + std::to_string(b.polygon.size()) +
               " vertices)";
      });

  // --- paths --------------------------------------------------------------------------------
  py::class_<Path>(m, "Path",
                   "N+1 configurations q_j = q(s_j), s_j = j S / N, the columns of an (n, N+1) "
                   "array; angles unwrapped. samples() is a writeable view (no copy), valid while "
                   "the Path exists and keeps its size.")
      .def(py::init<>())
      .def(py::init<double, Mat>(), "length"_a, "samples"_a,
           "length: S > 0 [units of s]; samples: (n, N+1) with N >= 1 (copied into the Path).")
      .def("n", &Path::n)
      .def("cells", &Path::cells, "N")
      .def("sampleCount", &Path::sampleCount, "N+1")
      .def("length", &Path::length, "S [units of s]")
      .def("step", &Path::step, "h = S/N")
      .def("s", &Path::s, "j"_a, "s_j = j h")
      .def(
          "samples",
          [](py::object self) { return matrixView(pathOf(self).samples(), self, true); },
          "The (n, N+1) samples as a writeable view into the Path (column-major).")
      .def(
          "sample",
          [](py::object self, int j) {
            const Path& p = pathOf(self);
            if (j < 0 || j >= p.sampleCount()) throw py::index_error("sample index out of range");
            return py::array_t<double>({static_cast<ssize_t>(p.n())}, {sizeof(double)},
                                       p.samples().data() + static_cast<std::ptrdiff_t>(j) * p.n(),
                                       self);
          },
          "j"_a, "q_j, a view (n,) into the Path.")
      .def("front", [](const Path& p) { return Vec(p.front()); }, "q_0 (a copy)")
      .def("back", [](const Path& p) { return Vec(p.back()); }, "q_N (a copy)")
      .def("at", &Path::at, "s"_a, "Linear interpolation at s in [0, S] (clamped).")
      .def(
          "resampled",
          [](const Path& p, int cells) {
            if (cells < 1) throw py::value_error("cells: must be at least 1");
            return p.resampled(cells);
          },
          "cells"_a, "The same path with `cells` uniform cells (linear interpolation).")
      .def("reversed", &Path::reversed, "The configurations in reverse order.")
      .def("__copy__", [](const Path& p) { return Path(p); })
      .def("__deepcopy__", [](const Path& p, py::dict) { return Path(p); }, "memo"_a)
      .def("__repr__", [](const Path& p) {
        std::ostringstream out;
        out << "Path(n=" << p.n() << ", cells=" << (p.sampleCount() ? p.cells() : 0)
            << ", length=" << p.length() << ")";
        return out.str();
      });

  py::class_<InputSegment>(m, "InputSegment", "Inputs held constant over a stretch of s.")
      .def(py::init([](Vec inputs, double length) { return InputSegment{std::move(inputs), length}; }),
           "inputs"_a, "length"_a, "inputs: k values (u_1 .. u_k); length [units of s] > 0")
      .def(py::init([](const py::tuple& t) {
             if (t.size() != 2) throw py::value_error("InputSegment: expected (inputs, length)");
             return InputSegment{t[0].cast<Vec>(), t[1].cast<double>()};
           }),
           "pair"_a)
      .def_readwrite("inputs", &InputSegment::inputs, "k values (u_1 .. u_k)")
      .def_readwrite("length", &InputSegment::length, "extent of s [units of s]")
      .def("__repr__", [](const InputSegment& s) {
        std::ostringstream out;
        out << "InputSegment(inputs=[";
        for (Eigen::Index i = 0; i < s.inputs.size(); ++i) out << (i ? ", " : "") << s.inputs[i];
        out << "], length=" << s.length << ")";
        return out.str();
      });
  py::implicitly_convertible<py::tuple, InputSegment>();

  py::class_<PathMotion> motion(m, "PathMotion", "How frame 0 moves along a path (pathMotion).");
  motion.def(py::init<>())
      .def_readwrite("length", &PathMotion::length, "distance travelled by frame 0's origin [m]")
      .def_readwrite("reversed_length", &PathMotion::reversed_length,
                     "the part of it driven backward [m]")
      .def_readwrite("cusps", &PathMotion::cusps, "changes of the direction of travel")
      .def_readwrite("turns_in_place", &PathMotion::turns_in_place,
                     "runs of cells that turn frame 0 without moving its origin")
      .def_readwrite("max_curvature", &PathMotion::max_curvature,
                     "largest |d heading / d distance| over moving cells [1/m]");
  addStructProtocol<PathMotion>(
      motion, {"length", "reversed_length", "cusps", "turns_in_place", "max_curvature"});
  m.def("pathMotion", &pathMotion, "model"_a, "path"_a, "still"_a = 1e-9,
        "The motion of frame 0 along the path, cell by cell: length, reversed length, cusps, "
        "turns on the spot, largest curvature; cells moving less than `still` [m] carry no "
        "direction.");

  m.def("integrateInputs", &integrateInputs, "model"_a, "start"_a, "segments"_a, "max_step"_a,
        py::call_guard<py::gil_scoped_release>(),
        "Integrates q' = sum_{i<k} u_i X_i(q) from `start` over the segments (InputSegment or "
        "(inputs, length) pairs) with the implicit midpoint scheme (spec §8), on a uniform grid "
        "with step at most max_step [units of s].");
  m.def(
      "recoverInputs",
      [](const KinematicModel& model, const Path& path) {
        checkPathSize(model, path);
        Mat u;
        py::gil_scoped_release release;
        recoverInputs(model, path, u);
        return u;
      },
      "model"_a, "path"_a,
      "Cell inputs of the extended system u_{j+1/2} = B(qbar_j)^-1 (q_{j+1} - q_j)/h, (n, N).");
  m.def(
      "unwrapAngles",
      [](const KinematicModel& model, Eigen::Ref<Mat> samples) {
        if (samples.rows() != model.n())
          throw py::value_error("samples: expected " + std::to_string(model.n()) + " rows");
        Mat copy = samples;
        unwrapAngles(model, copy);
        samples = copy;
      },
      "model"_a, "samples"_a.noconvert(),
      "Unwraps every angle coordinate along the samples, in place (an (n, M) float64 array in "
      "Fortran order, e.g. Path.samples()).");

  // --- basis --------------------------------------------------------------------------------
  py::class_<FourierBasis>(m, "FourierBasis",
                           "p = k (2 order + 1) input perturbations e_i : [0, S] -> R^k (spec §3.2).")
      .def(py::init([](int k, int order) {
             if (k < 1 || order < 0) throw py::value_error("FourierBasis: k >= 1, order >= 0");
             return FourierBasis(k, order);
           }),
           "k"_a, "order"_a)
      .def("k", &FourierBasis::k)
      .def("order", &FourierBasis::order, "q")
      .def("size", &FourierBasis::size, "p")
      .def("component", &FourierBasis::component, "i"_a, "input component that e_i drives")
      .def("value", &FourierBasis::value, "i"_a, "s"_a, "S"_a, "e_i(s) on [0, S]")
      .def(
          "evaluate",
          [](const FourierBasis& b, double s, double S) {
            Mat out(b.k(), b.size());
            b.evaluate(s, S, out);
            return out;
          },
          "s"_a, "S"_a, "All p functions at s: (k, p), column i = e_i(s).");

  // --- obstacles and potentials -------------------------------------------------------------
  py::class_<ObstaclePoints>(m, "ObstaclePoints",
                             "Obstacle points p_WP [m] in the world frame, in a k-d tree.")
      .def(py::init<>())
      .def(py::init<std::vector<Vec2>>(), "points"_a, "points: (M, 2) array of x, y [m] (copied).")
      .def(
          "points", [](py::object self) { return pointsView(self.cast<ObstaclePoints&>().points(), self); },
          "The points, a read-only (M, 2) view (no copy).")
      .def("size", &ObstaclePoints::size)
      .def("empty", &ObstaclePoints::empty)
      .def("__len__", &ObstaclePoints::size)
      .def("nearest", &ObstaclePoints::nearest, "centre"_a,
           "Index of the point nearest to centre [m], or -1 when empty.")
      .def(
          "forEachWithin",
          [](const ObstaclePoints& self, const Vec2& centre, double radius,
             const std::function<void(std::size_t)>& visit) {
            std::vector<std::size_t> found;
            self.forEachWithin(centre, radius, [&found](std::size_t i) { found.push_back(i); });
            for (std::size_t i : found) visit(i);
          },
          "centre"_a, "radius"_a, "visit"_a,
          "Calls visit(index) for every point with |p - centre| <= radius [m].")
      .def("__repr__", [](const ObstaclePoints& o) {
        return "ObstaclePoints(" + std::to_string(o.size()) + " points)";
      });

  py::enum_<InsideMode> inside(m, "InsideMode", "How a point inside a body counts (spec §11).");
  inside.value("Penetration", InsideMode::Penetration, "[I] v(0) + |f(0)| depth (default)")
      .value("Zero", InsideMode::Zero, "the paper: no value and no gradient");
  setEnumStr<InsideMode>(inside, [](InsideMode v) { return to_string(v); });

  py::class_<PotentialShape> shape(m, "PotentialShape", "v(d) and |f(d)| of one point, (29).");
  shape.def_readwrite("d0", &PotentialShape::d0, "force bound at contact [m]")
      .def_readwrite("d1", &PotentialShape::d1, "range of influence [m]")
      .def("value", &PotentialShape::value, "d"_a, "v(d), d >= 0 [m]")
      .def("force", &PotentialShape::force, "d"_a, "|f(d)| = -dv/dd");
  addStructProtocol<PotentialShape>(shape, {"d0", "d1"});

  py::class_<PotentialValue> pvalue(m, "PotentialValue");
  pvalue.def_readwrite("U", &PotentialValue::U, "potential with the chosen inside mode")
      .def_readwrite("U_monitor", &PotentialValue::U_monitor, "inside points count v(0)")
      .def_readwrite("min_distance", &PotentialValue::min_distance,
                     "signed distance of the nearest point [m], capped at d1");
  addStructProtocol<PotentialValue>(pvalue, {"U", "U_monitor", "min_distance"});

  py::class_<ObstaclePotential>(m, "ObstaclePotential",
                                "U(q) = sum of v over points and bodies, (30), with its gradient.")
      .def(py::init<const KinematicModel&, const std::vector<Body>&, PotentialShape, InsideMode>(),
           "model"_a, "bodies"_a, "shape"_a = PotentialShape{}, "inside"_a = InsideMode::Penetration,
           py::keep_alive<1, 2>())
      .def(
          "evaluate",
          [](const ObstaclePotential& self, const ObstaclePoints& points, ConstVecRef q) {
            Vec grad = Vec::Zero(q.size());
            const PotentialValue v = self.evaluate(points, q, grad);
            return py::make_tuple(v, grad);
          },
          "points"_a, "q"_a, "(PotentialValue, grad (n,)) at q.")
      .def("clearance", &ObstaclePotential::clearance, "points"_a, "q"_a, "cap"_a = kInf,
           "Signed clearance [m] (negative inside a body), min(..., cap).")
      .def("shape", &ObstaclePotential::shape);

  py::class_<BoundPotential>(m, "BoundPotential",
                             "Potential keeping |q_i| <= max_abs for each bound (spec §10).")
      .def(py::init<std::vector<CoordinateBound>, PotentialShape>(), "bounds"_a, "shape"_a)
      .def(
          "evaluate",
          [](const BoundPotential& self, ConstVecRef q) {
            Vec grad = Vec::Zero(q.size());
            const double value = self.evaluate(q, grad);
            return py::make_tuple(value, grad);
          },
          "q"_a, "(value, grad (n,)).")
      .def("satisfied", &BoundPotential::satisfied, "q"_a)
      .def("bounds", &BoundPotential::bounds);

  // --- the deformer -------------------------------------------------------------------------
  py::enum_<Status> status(m, "Status",
                           "How a deformation run ended; str() gives the result.json spelling.");
  status.value("CollisionFree", Status::CollisionFree)
      .value("MaxIterations", Status::MaxIterations)
      .value("TimeBudget", Status::TimeBudget)
      .value("Stalled", Status::Stalled)
      .value("EndpointInCollision", Status::EndpointInCollision)
      .value("RankDeficient", Status::RankDeficient)
      .value("NumericalFailure", Status::NumericalFailure)
      .value("InvalidInput", Status::InvalidInput);
  setEnumStr<Status>(status, [](Status v) { return to_string(v); });

  py::enum_<Direction> direction(m, "Direction", "Direction formula (spec §5).");
  direction.value("Optimal", Direction::Optimal).value("Simple", Direction::Simple);
  setEnumStr<Direction>(direction, [](Direction v) { return to_string(v); });

  py::enum_<TangentialGradient> tangential(m, "TangentialGradient",
                                           "The component of grad U along the path (spec §15.1).");
  tangential.value("Remove", TangentialGradient::Remove).value("Keep", TangentialGradient::Keep);
  setEnumStr<TangentialGradient>(tangential, [](TangentialGradient v) { return to_string(v); });

  m.def("to_string", py::overload_cast<Status>(&to_string), "status"_a);
  m.def("to_string", py::overload_cast<Direction>(&to_string), "direction"_a);
  m.def("to_string", py::overload_cast<TangentialGradient>(&to_string), "mode"_a);
  m.def("to_string", py::overload_cast<InsideMode>(&to_string), "inside"_a);

  py::class_<DeformationSettings> settings(m, "DeformationSettings",
                                           "Every parameter of the deformation (docs/scenario.md).");
  settings.def("validate", &DeformationSettings::validate,
               "Empty when valid, otherwise 'field: reason'.");
  addStructProtocol<DeformationSettings>(settings, bindSettings<DeformationSettings>(settings));

  py::class_<IterationReport> report(m, "IterationReport",
                                     "Diagnostics of one iteration (spec §17).");
  report.def_readwrite("iteration", &IterationReport::iteration, "1-based")
      .def_readwrite("potential", &IterationReport::potential, "V = int U ds before the update")
      .def_readwrite("potential_monitor", &IterationReport::potential_monitor,
                     "V_c before the update")
      .def_readwrite("step", &IterationReport::step, "delta tau")
      .def_readwrite("correction_step", &IterationReport::correction_step,
                     "step of the correction (decoupled only)")
      .def_readwrite("eta_norm", &IterationReport::eta_norm, "|eta|_inf before scaling")
      .def_readwrite("colliding_samples", &IterationReport::colliding_samples,
                     "samples closer than clearance, after the update")
      .def_readwrite("min_clearance", &IterationReport::min_clearance,
                     "smallest signed clearance after the update [m]")
      .def_readwrite("boundary_residual", &IterationReport::boundary_residual,
                     "|L lambda + eta_1(S)|")
      .def_readwrite("sigma_min", &IterationReport::sigma_min, "smallest singular value of LP")
      .def_readwrite("max_u_perp", &IterationReport::max_u_perp,
                     "max over cells of |u_perp| before the update")
      .def_readwrite("predicted_decrease", &IterationReport::predicted_decrease,
                     "mu^T lambda of the obstacle part (<= 0)")
      .def_readwrite("updated", &IterationReport::updated,
                     "False when the step was refused (rank deficiency, non-finite)");
  addStructProtocol<IterationReport>(
      report, {"iteration", "potential", "potential_monitor", "step", "correction_step",
               "eta_norm", "colliding_samples", "min_clearance", "boundary_residual", "sigma_min",
               "max_u_perp", "predicted_decrease", "updated"});

  py::class_<DeformationResult> result(m, "DeformationResult", "Outcome of a run.");
  result.def_readwrite("status", &DeformationResult::status)
      .def_readwrite("iterations", &DeformationResult::iterations)
      .def_readwrite("message", &DeformationResult::message,
                     "reason when not CollisionFree (may be empty)");
  addStructProtocol<DeformationResult>(result, {"status", "iterations", "message"});

  py::class_<Deformer::Internals>(m, "DeformerInternals",
                                  "The last iteration's lambda (p), mu (p), eta_1(S) (n), L (n, p) "
                                  "and the Gram matrix G (p, p).")
      .def_readonly("lambda_", &Deformer::Internals::lambda)
      .def_readonly("mu", &Deformer::Internals::mu)
      .def_readonly("eta1_end", &Deformer::Internals::eta1_end)
      .def_readonly("L", &Deformer::Internals::L)
      .def_readonly("G", &Deformer::Internals::G);

  py::class_<Deformer>(m, "Deformer",
                       "Deforms paths of one model and robot geometry (Table I, spec §12). Keeps "
                       "the model alive. Not thread-safe.")
      .def(py::init<const KinematicModel&, std::vector<Body>, DeformationSettings>(), "model"_a,
           "bodies"_a, "settings"_a = DeformationSettings{}, py::keep_alive<1, 2>())
      .def("settings", &Deformer::settings, py::return_value_policy::reference_internal)
      .def("model", &Deformer::model, py::return_value_policy::reference)
      .def("bodies", &Deformer::bodies)
      .def(
          "deform",
          [](Deformer& self, const py::object& path_obj, const ObstaclePoints& obstacles,
             const py::object& callback) {
            Path& path = pathOf(path_obj);
            const bool has_callback = !callback.is_none();
            // Called after every iteration: the user's callback, and a check for Ctrl-C.
            const IterationCallback cb = [&](const IterationReport& r, const Path&) {
              py::gil_scoped_acquire gil;
              if (PyErr_CheckSignals() != 0) throw py::error_already_set();
              if (has_callback) callback(r, path_obj);
            };
            py::gil_scoped_release release;
            return self.deform(path, obstacles, cb);
          },
          "path"_a, "obstacles"_a, "callback"_a = py::none(),
          "Deforms `path` in place until it is collision-free or a budget ends; the first and "
          "last samples never change. callback(report: IterationReport, path: Path) is called "
          "after every iteration; an exception it raises stops the run and propagates.")
      .def(
          "iterate",
          [](Deformer& self, Path& path, const ObstaclePoints& obstacles) {
            checkPathSize(self.model(), path);
            py::gil_scoped_release release;
            self.prepare(path);  // sizes the workspace when needed: always safe to call
            return self.iterate(path, obstacles);
          },
          "path"_a, "obstacles"_a,
          "One iteration of Table I on `path` (in place), without the stop test; returns its "
          "IterationReport.")
      .def(
          "prepare",
          [](Deformer& self, const Path& path) {
            checkPathSize(self.model(), path);
            self.prepare(path);
          },
          "path"_a, "Sizes the workspace for a path (iterate does it too).")
      .def(
          "collidingSamples",
          [](const Deformer& self, const Path& path, const ObstaclePoints& obstacles) {
            checkPathSize(self.model(), path);
            double lowest = 0.0;
            const int count = self.collidingSamples(path, obstacles, &lowest);
            return py::make_tuple(count, lowest);
          },
          "path"_a, "obstacles"_a,
          "(count, min_clearance [m]): samples within clearance of a point or violating a bound.")
      .def(
          "clearance",
          [](const Deformer& self, ConstVecRef q, const ObstaclePoints& obstacles, double cap) {
            checkSize(q, self.model().n(), "q");
            return self.clearance(q, obstacles, cap);
          },
          "q"_a, "obstacles"_a, "cap"_a = kInf, "Signed clearance of one configuration [m].")
      .def("internals", &Deformer::internals);

  // --- recording ----------------------------------------------------------------------------
  py::class_<PathMetrics> metrics(m, "PathMetrics", "Quality figures of a deformed path.");
  metrics.def_readwrite("min_clearance", &PathMetrics::min_clearance, "[m]")
      .def_readwrite("endpoint_error", &PathMetrics::endpoint_error, "[m, rad]")
      .def_readwrite("max_nonholonomic_deviation", &PathMetrics::max_nonholonomic_deviation,
                     "max over cells of |u_perp|")
      .def_readwrite("bounds_satisfied", &PathMetrics::bounds_satisfied);
  addStructProtocol<PathMetrics>(
      metrics, {"min_clearance", "endpoint_error", "max_nonholonomic_deviation", "bounds_satisfied"});
  m.def(
      "measure",
      [](const Deformer& deformer, const Path& reference, const Path& path,
         const ObstaclePoints& obstacles) {
        checkPathSize(deformer.model(), path);
        checkPathSize(deformer.model(), reference);
        py::gil_scoped_release release;
        return measure(deformer, reference, path, obstacles);
      },
      "deformer"_a, "reference"_a, "path"_a, "obstacles"_a,
      "Measures `path` against `reference` (for the endpoints) and the obstacles.");

  py::class_<DeformationRecord>(m, "DeformationRecord",
                                "Everything a run produced. history and snapshots are copied "
                                "into Python lists on each access.")
      .def(py::init<>())
      .def_readwrite("initial", &DeformationRecord::initial)
      .def_readwrite("final", &DeformationRecord::final)
      .def_readwrite("result", &DeformationRecord::result)
      .def_readwrite("history", &DeformationRecord::history, "one IterationReport per iteration")
      .def_readwrite("snapshots", &DeformationRecord::snapshots,
                     "(iteration, Path) pairs, iteration 0 = initial")
      .def_readwrite("metrics", &DeformationRecord::metrics)
      .def_readwrite("compute_time", &DeformationRecord::compute_time, "[s]");
  m.def(
      "recordDeformation",
      [](Deformer& deformer, const Path& initial, const ObstaclePoints& obstacles,
         int snapshot_count) {
        py::gil_scoped_release release;
        return recordDeformation(deformer, initial, obstacles, snapshot_count);
      },
      "deformer"_a, "initial"_a, "obstacles"_a, "snapshot_count"_a = 6,
      "Deforms a copy of `initial` and records the history, up to snapshot_count intermediate "
      "paths, and the metrics.");
}

}  // namespace pathdeform::python
