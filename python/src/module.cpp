// The compiled extension pathdeform._pathdeform; the package pathdeform re-exports it.

#include "bindings.hpp"

namespace pathdeform::python {

namespace {

py::array readOnly(py::array a) {
  a.attr("flags").attr("writeable") = false;
  return a;
}

}  // namespace

py::array pointsView(const std::vector<Vec2>& points, py::handle owner) {
  const auto m = static_cast<ssize_t>(points.size());
  if (m == 0) return readOnly(py::array_t<double>({m, static_cast<ssize_t>(2)}));
  return readOnly(py::array_t<double>({m, static_cast<ssize_t>(2)},
                                      {static_cast<ssize_t>(sizeof(Vec2)),
                                       static_cast<ssize_t>(sizeof(double))},
                                      points.front().data(), owner));
}

py::array valuesView(const std::vector<double>& values, py::handle owner) {
  const auto m = static_cast<ssize_t>(values.size());
  if (m == 0) return readOnly(py::array_t<double>(m));
  return readOnly(py::array_t<double>({m}, {static_cast<ssize_t>(sizeof(double))}, values.data(),
                                      owner));
}

py::array matrixView(const Mat& m, py::handle owner, bool writeable) {
  const ssize_t rows = m.rows(), cols = m.cols();
  py::array view;
  if (m.size() == 0)
    view = py::array_t<double, py::array::f_style>({rows, cols});
  else
    view = py::array_t<double>({rows, cols},
                               {static_cast<ssize_t>(sizeof(double)),
                                static_cast<ssize_t>(sizeof(double)) * rows},
                               m.data(), owner);
  return writeable ? view : readOnly(view);
}

void checkSize(const Eigen::Ref<const Vec>& v, int n, const char* what) {
  if (v.size() != n)
    throw py::value_error(std::string(what) + ": expected " + std::to_string(n) +
                          " values (got " + std::to_string(v.size()) + ")");
}

}  // namespace pathdeform::python

PYBIND11_MODULE(_pathdeform, m) {
  m.doc() =
      "pathdeform: reactive path deformation for nonholonomic robots (Lamiraux, Bonnafous, "
      "Lefebvre 2004).\n\n"
      "Names, argument order and defaults are those of the C++ API (camelCase functions and "
      "methods such as integrateInputs, Deformer.deform, Path.samples; snake_case struct "
      "fields such as DeformationSettings.fourier_order). Submodules mirror the C++ "
      "namespaces: io, app, planning, sim, render, maps. Units: metres, radians, seconds; "
      "s is the path parameter [units of s].\n"
      "Arrays are float64 numpy arrays: a configuration q is (n,), a path's samples (n, N+1) "
      "(a view into the Path, no copy), point lists and polygons (M, 2) of x, y [m].\n"
      "Errors: pathdeform.ScenarioError (a ValueError) for a rejected scenario, with the "
      "CLI's message; ValueError for invalid arguments.";
#ifdef PATHDEFORM_VERSION
  m.attr("__version__") = PATHDEFORM_VERSION;
#endif
  pathdeform::python::bindCore(m);
  pathdeform::python::bindMapsPlanningSim(m);
  pathdeform::python::bindIoAppRender(m);
}
