// Checked conversions for the setters of bound request structs: a field set from Python gets a
// value of its C++ type or a ValueError naming the field, what was expected and what came. Type
// checks only; the value checks are the struct's own validate().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common.hpp"

namespace taskwrench::bindings::fields {

inline std::string repr_of(const py::handle& value) { return py::repr(value).cast<std::string>(); }

[[noreturn]] inline void refuse(const char* name, const char* expected, const py::handle& value) {
  throw py::value_error(std::string(name) + ": expected " + expected + ", got " + repr_of(value));
}

inline bool is_bool(const py::handle& value) {
  if (PyBool_Check(value.ptr())) return true;
  static const py::handle numpy_bool = py::module_::import("numpy").attr("bool_").cast<py::object>().release();
  return py::isinstance(value, numpy_bool);
}

inline bool is_integer(const py::handle& value) {
  if (is_bool(value)) return false;
  if (PyLong_Check(value.ptr())) return true;
  static const py::handle numpy_integer = py::module_::import("numpy").attr("integer").cast<py::object>().release();
  return py::isinstance(value, numpy_integer);
}

inline bool is_real(const py::handle& value) {
  if (is_integer(value) || PyFloat_Check(value.ptr())) return true;
  static const py::handle numpy_floating = py::module_::import("numpy").attr("floating").cast<py::object>().release();
  return py::isinstance(value, numpy_floating);
}

/// A real number (an int or a float, numpy's included; not a bool).
inline double real(const py::handle& value, const char* name) {
  if (!is_real(value)) refuse(name, "a number", value);
  return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
}

/// An integer (not a bool) within the range of int.
inline int integer(const py::handle& value, const char* name) {
  if (!is_integer(value)) refuse(name, "an integer", value);
  const long long v = py::int_(py::reinterpret_borrow<py::object>(value)).cast<long long>();
  if (v < INT32_MIN || v > INT32_MAX) refuse(name, "an integer of 32 bits", value);
  return static_cast<int>(v);
}

/// An integer >= 0 (not a bool).
inline std::uint64_t count(const py::handle& value, const char* name) {
  if (!is_integer(value)) refuse(name, "an integer >= 0", value);
  const py::int_ v(py::reinterpret_borrow<py::object>(value));
  if (v.cast<py::object>() < py::int_(0)) refuse(name, "an integer >= 0", value);
  const unsigned long long out = PyLong_AsUnsignedLongLong(v.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    refuse(name, "an integer >= 0 of 64 bits", value);
  }
  return out;
}

/// True or False (numpy's included).
inline bool flag(const py::handle& value, const char* name) {
  if (!is_bool(value)) refuse(name, "True or False", value);
  return py::cast<bool>(py::bool_(py::reinterpret_borrow<py::object>(value)));
}

/// A string.
inline std::string text(const py::handle& value, const char* name) {
  if (!py::isinstance<py::str>(value)) refuse(name, "a string", value);
  return value.cast<std::string>();
}

/// A sequence of strings (a list or a tuple; not a string itself), as a vector.
inline std::vector<std::string> texts(const py::handle& value, const char* name) {
  if (py::isinstance<py::str>(value) || !py::isinstance<py::sequence>(value))
    refuse(name, "a sequence of strings", value);
  std::vector<std::string> out;
  for (const py::handle item : py::reinterpret_borrow<py::sequence>(value)) {
    if (!py::isinstance<py::str>(item)) refuse(name, "a sequence of strings", value);
    out.push_back(item.cast<std::string>());
  }
  return out;
}

/// A sequence of real numbers (a 1-D array, a list or a tuple), as a vector.
inline std::vector<double> reals(const py::handle& value, const char* name) {
  if (py::isinstance<py::str>(value) || is_bool(value)) refuse(name, "a sequence of numbers", value);
  const VectorX v = vector_of(value, name, -1, false);
  return {v.data(), v.data() + v.size()};
}

/// A checked read-write property for a member of a bound struct: `convert` turns the Python
/// value into the member's type (one of the functions above) or raises ValueError.
template <typename Class, typename Member, typename Convert, typename... Options>
void property(py::class_<Class, Options...>& cls, const char* name, Member Class::*member,
              Convert convert, const char* doc) {
  cls.def_property(
      name, [member](const Class& c) { return c.*member; },
      [member, name, convert](Class& c, const py::object& v) {
        c.*member = static_cast<Member>(convert(v, name));
      },
      doc);
}

}  // namespace taskwrench::bindings::fields
