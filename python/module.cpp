// `import ird`: the library from Python (docs/python.md). Every function here calls the function
// the CLI's command calls (apps/ird/), with the same seeds, so the same inputs give
// the same numbers; settings are keyword arguments read through the field lists
// (settings_kwargs.hpp). Arrays go out as NumPy arrays, views without a copy where the library
// keeps the data (proxy weights, table features, posterior draws); long calls release the GIL.
// The module is made here; bind_worlds.cpp, bind_inference.cpp and bind_studies.cpp add its
// contents (bindings.hpp).
#include "bindings.hpp"

namespace ird::python {
namespace {

void bind(py::module_& m) {
  m.doc() =
      "ird: independent reward design (docs/python.md). The C++ library from Python: domains and environments, "
      "planning, proxy tables, posterior inference, regret, feasible sets and simulated designers, with NumPy "
      "arrays in and out. Bad input raises ValueError with the CLI's message.";
  // Classes and signatures say ird.Plan, not ird._ird.Plan: pybind11 names a class after the
  // module's __name__ when the class is made; the real name is restored at the end.
  const py::object real_name = m.attr("__name__");
  m.attr("__name__") = "ird";
  m.attr("__version__") = IRD_VERSION;
  m.attr("have_ipopt") = static_cast<bool>(IRD_HAVE_IPOPT);
  register_builtin_domains();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const SystemError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  bind_worlds(m);
  bind_inference(m);
  bind_studies(m);
  m.attr("__name__") = real_name;
}

}  // namespace
}  // namespace ird::python

PYBIND11_MODULE(_ird, m) { ird::python::bind(m); }
