#include "settings_kwargs.hpp"

#include <climits>

namespace ird::python {

namespace {

std::string type_name(py::handle value) { return py::str(py::type::of(value).attr("__name__")).cast<std::string>(); }

// A Python int as a JSON integer in its own signedness; beyond 64 bits, a double (so a range
// check still reports it, as the JSON reader does a huge literal).
json integer_json(py::handle value) {
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow == 0) return json(static_cast<std::int64_t>(x));
  if (overflow > 0) {
    const unsigned long long u = PyLong_AsUnsignedLongLong(value.ptr());
    if (!PyErr_Occurred()) return json(static_cast<std::uint64_t>(u));
    PyErr_Clear();
  }
  return json(PyLong_AsDouble(value.ptr()));
}

}  // namespace

json to_json(py::handle value, const std::string& where) {
  // Scalars first; bool before int (a Python bool is an int).
  if (value.is_none()) return nullptr;
  if (PyBool_Check(value.ptr())) return value.cast<bool>();
  if (PyLong_Check(value.ptr())) return integer_json(value);
  if (PyFloat_Check(value.ptr())) return value.cast<double>();  // numpy.float64 too
  if (PyUnicode_Check(value.ptr())) return value.cast<std::string>();
  if (PyDict_Check(value.ptr())) {
    json out = json::object();
    for (auto [k, v] : value.cast<py::dict>()) {
      if (!PyUnicode_Check(k.ptr())) throw InputError(where + ": expected string keys, got a " + type_name(k));
      const std::string key = k.cast<std::string>();
      out[key] = to_json(v, where + ": " + key);
    }
    return out;
  }
  if (PyList_Check(value.ptr()) || PyTuple_Check(value.ptr())) {
    json out = json::array();
    std::size_t i = 0;
    for (py::handle item : value) out.push_back(to_json(item, where + "[" + std::to_string(i++) + "]"));
    return out;
  }
  // NumPy scalars and arrays: .tolist() gives plain Python (a scalar, or nested lists).
  if (py::hasattr(value, "dtype") && py::hasattr(value, "tolist")) {
    py::object plain = value.attr("tolist")();
    if (!py::hasattr(plain, "dtype")) return to_json(plain, where);
  }
  throw InputError(where + ": expected a number, string, boolean, list or dict, got a " + type_name(value));
}

py::object from_json(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return py::none();
    case json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float:
      return py::float_(j.get<double>());
    case json::value_t::string:
      return py::str(j.get<std::string>());
    case json::value_t::array: {
      py::list out;
      for (const json& v : j) out.append(from_json(v));
      return out;
    }
    case json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = from_json(it.value());
      return out;
    }
    default:
      return py::none();  // binary and discarded values: never produced by ird
  }
}

std::uint64_t seed_of(py::handle value, const std::string& where) {
  const json j = to_json(value, where);
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer() && j.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(j.get<std::int64_t>());
  throw InputError(where + ": expected an integer in [0, 18446744073709551615], got " + j.dump());
}

int threads_of(py::handle value, const std::string& where) {
  const json j = to_json(value, where);
  if (j.is_number_integer() && j.get<std::int64_t>() >= 0 && j.get<std::int64_t>() <= INT_MAX)
    return static_cast<int>(j.get<std::int64_t>());
  throw InputError(where + ": expected an integer >= 0 (0: all cores), got " + j.dump());
}

}  // namespace ird::python
