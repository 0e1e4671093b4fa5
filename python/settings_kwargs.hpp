// Settings from Python keyword arguments, through the field lists (ird/core/settings.hpp): the
// keywords are a struct's JSON keys (a nested struct is a dict under its key), converted to
// JSON and read by the same strict reader as every file (ird/io/settings_json.hpp), so a
// setting has one name, one default and one message everywhere: `ird.infer(..., chains=0)`
// raises ValueError("infer: chains: expected an integer in [1, 1024], got 0"), the text the
// CLI prints for `--chains 0` and for a file's "sampler.chains": 0.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <sstream>
#include <string>

#include "ird/core/settings.hpp"
#include "ird/io/settings_json.hpp"

namespace ird::python {

namespace py = pybind11;

/// A Python value as JSON: None, bool, int, float, str, list or tuple, dict with str keys,
/// NumPy scalars and arrays (as nested lists). Throws InputError naming `where` otherwise.
json to_json(py::handle value, const std::string& where);

/// JSON as plain Python: dict, list, int, float, str, bool, None.
py::object from_json(const json& j);

/// A seed argument: an integer in [0, 2^64 - 1]; throws InputError "`where`: expected ...".
std::uint64_t seed_of(py::handle value, const std::string& where);
/// A thread count: an integer >= 0 (0: all cores); throws InputError naming `where`.
int threads_of(py::handle value, const std::string& where);

/// The settings T from keyword arguments: exactly T's fields, each optional (missing: `base`'s
/// value, by default T's inline default); unknown keys, wrong types and values out of range are
/// InputError (ValueError in Python) naming `where` and the key, as the JSON reader words them.
/// A keyword given as None keeps its default (as a key left out of a file).
template <class T>
T read_kwargs(const py::dict& kwargs, const std::string& where, T base = T{}) {
  py::dict given;
  for (auto [key, value] : kwargs)
    if (!value.is_none()) given[key] = value;
  return read_settings<T>(to_json(given, where), where, std::move(base));
}

/// The docstring block of T's keywords, one per field of its list (nested structs as dicts):
/// "chains: int = 4\n    independent chains, run in parallel (an integer in [1, 1024])".
template <class T>
std::string kwargs_doc(const char* heading) {
  std::ostringstream out;
  out << heading << " (" << T::kSettingsName << ", the JSON format's keys; docs/defaults.md):\n";
  for (const FieldInfo& f : describe_fields(T{}, false)) {
    out << "    " << f.name;
    if (!f.nested_type.empty()) {
      out << ": dict (" << f.nested_type << ")\n        " << f.doc << "\n";
      continue;
    }
    out << ": " << field_type_name(f.type) << " = " << f.default_value.dump() << "\n        " << f.doc << " ("
        << f.expected << ")\n";
  }
  return out.str();
}

}  // namespace ird::python
