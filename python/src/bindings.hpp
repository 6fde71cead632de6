#pragma once
// Shared pieces of the Python bindings: the numpy conversion of point lists, read-only views
// into C++-owned storage, keyword constructors and reprs for settings structs, size checks.
//
// Every translation unit of the module includes this header first, so that the caster for
// std::vector<Vec2> below is the one seen everywhere (it must not differ between units).

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <deque>
#include <sstream>
#include <string>
#include <vector>

#include "pathdeform/io/settings_schema.hpp"
#include "pathdeform/types.hpp"

namespace py = pybind11;

namespace pybind11::detail {

// Point lists (obstacle points, polygons, scan points) are (M, 2) float64 arrays of x, y [m]
// in Python. std::vector<Eigen::Vector2d> stores exactly M x 2 doubles row after row, so
// the conversion is one memcpy each way.
static_assert(sizeof(Eigen::Vector2d) == 2 * sizeof(double), "Vec2 must be two packed doubles");

template <>
struct type_caster<std::vector<Eigen::Vector2d>> {
  using Points = std::vector<Eigen::Vector2d>;
  PYBIND11_TYPE_CASTER(Points, const_name("numpy.ndarray[numpy.float64[m, 2]]"));

  bool load(handle src, bool convert) {
    if (!src || src.is_none() || PyUnicode_Check(src.ptr()) || PyBytes_Check(src.ptr()))
      return false;
    if (!convert && !array_t<double>::check_(src)) return false;
    auto arr = array_t<double, array::c_style | array::forcecast>::ensure(src);
    if (!arr) {
      PyErr_Clear();
      return false;
    }
    value.clear();
    if (arr.size() == 0) return true;  // [], np.empty((0, 2))
    if (arr.ndim() != 2 || arr.shape(1) != 2) {
      std::ostringstream why;
      why << "expected an (M, 2) array of points x, y [m] (got shape (";
      for (ssize_t i = 0; i < arr.ndim(); ++i) why << (i ? ", " : "") << arr.shape(i);
      why << (arr.ndim() == 1 ? ",))" : "))");
      throw value_error(why.str());
    }
    value.resize(static_cast<std::size_t>(arr.shape(0)));
    std::memcpy(static_cast<void*>(value.data()), arr.data(),
                static_cast<std::size_t>(arr.size()) * sizeof(double));
    return true;
  }

  static handle cast(const Points& points, return_value_policy /*policy*/, handle /*parent*/) {
    array_t<double> out({static_cast<ssize_t>(points.size()), static_cast<ssize_t>(2)});
    if (!points.empty())
      std::memcpy(out.mutable_data(), static_cast<const void*>(points.data()),
                  points.size() * sizeof(Eigen::Vector2d));
    return out.release();
  }
};

}  // namespace pybind11::detail

namespace pathdeform::python {

/// A read-only (M, 2) view of C++-owned points, kept alive by `owner`.
py::array pointsView(const std::vector<Vec2>& points, py::handle owner);
/// A read-only 1-D view of C++-owned doubles, kept alive by `owner`.
py::array valuesView(const std::vector<double>& values, py::handle owner);
/// A read-only view of a C++-owned matrix (column-major, as Eigen stores it).
py::array matrixView(const Mat& m, py::handle owner, bool writeable = false);

/// Throws ValueError "what: expected N values (got M)" unless v has n entries.
void checkSize(const Eigen::Ref<const Vec>& v, int n, const char* what);

/// Settings structs: keyword constructor (defaults from the C++ struct), __repr__ listing
/// every field, __copy__/__deepcopy__, and _fields (the names, in declaration order).
template <class T, class Cls>
void addStructProtocol(Cls& cls, const std::vector<std::string>& names) {
  const std::string type_name = py::str(cls.attr("__name__"));
  cls.def(py::init([names, type_name](const py::kwargs& kwargs) {
            py::object obj = py::cast(T{});
            for (const auto& [key, value] : kwargs) {
              const std::string k = py::str(key);
              bool known = false;
              for (const std::string& n : names) known = known || n == k;
              if (!known)
                throw py::type_error(type_name + "(): unexpected keyword argument '" + k + "'");
              obj.attr(key) = value;
            }
            return obj.cast<T>();
          }),
          ("Every field as a keyword argument; omitted fields keep their defaults: " +
           [&names] {
             std::string all;
             for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
             return all;
           }() + ".")
              .c_str());
  cls.def("__repr__", [names, type_name](py::handle self) {
    std::string out = type_name + "(";
    for (std::size_t i = 0; i < names.size(); ++i)
      out += (i ? ", " : "") + names[i] + "=" + std::string(py::repr(self.attr(names[i].c_str())));
    return out + ")";
  });
  cls.def("__copy__", [](const T& self) { return T(self); });
  cls.def("__deepcopy__", [](const T& self, py::dict) { return T(self); }, py::arg("memo"));
  py::list list;
  for (const std::string& n : names) list.append(n);
  cls.attr("_fields") = py::tuple(list);
}

/// Binds every setting of a settings struct from its table (io/settings_schema.hpp), with the
/// docstring "meaning [unit]; default D; valid V", and returns their names in order (the keys
/// of the scenario file) for addStructProtocol; fields the table leaves out are bound by hand.
template <class S, class Cls>
std::vector<std::string> bindSettings(Cls& cls) {
  static std::deque<std::string> docstrings;  // pybind11 keeps the pointers
  std::vector<std::string> names;
  const std::vector<io::SettingDoc> docs = io::documentation<S>();
  std::size_t row = 0;
  for (const io::Field<S>& field : io::schema<S>().fields) {
    const io::SettingDoc& doc = docs[row++];
    std::visit(
        [&](auto member) {
          if constexpr (!std::is_same_v<decltype(member), std::monostate>) {
            cls.def_readwrite(field.key, member,
                              docstrings.emplace_back(io::docstring(doc)).c_str());
            names.push_back(field.key);
          }
        },
        field.member);
  }
  return names;
}

/// Replaces __str__ of a bound enum by the C++ to_string spelling ("collision_free").
template <class E, class Cls, class ToString>
void setEnumStr(Cls& cls, ToString to_string) {
  cls.attr("__str__") =
      py::cpp_function([to_string](E value) { return to_string(value); }, py::is_method(cls));
}

void bindCore(py::module_& m);
void bindMapsPlanningSim(py::module_& m);
void bindIoAppRender(py::module_& m);

}  // namespace pathdeform::python
