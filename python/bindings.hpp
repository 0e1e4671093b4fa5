// Internal to the Python module: the Python-side objects (an environment with its domain, plans,
// tables, posteriors), environments borrowed from Python lists, NumPy views of the library's
// arrays, and the checks every binding shares. Each bind_*.cpp adds one area's functions and
// classes to the module; module.cpp makes the module and calls them in order (a class must be
// registered before a later signature names it).
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ird/analysis/analysis.hpp"
#include "ird/analysis/study_export.hpp"
#include "ird/arm/arm_domain.hpp"
#include "ird/config.hpp"
#include "ird/domains/builtin.hpp"
#include "ird/evaluation/evaluation.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/grid/grid_domain.hpp"
#include "ird/inference/posterior.hpp"
#include "ird/io/formats.hpp"
#include "ird/io/world_file.hpp"
#include "ird/studies/experiment.hpp"
#include "ird/studies/slider_designer.hpp"
#include "ird/studies/training_set.hpp"
#include "ird/tables/proxy_table.hpp"
#include "settings_kwargs.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace ird::python {

// ---------------------------------------------------------------------------------------------
// Python-side objects.

/// An environment and the domain it belongs to (Python holds both).
struct PyEnvironment {
  std::shared_ptr<const Domain> domain;
  std::shared_ptr<const Environment> env;
};

/// A domain with environments of it.
struct PyWorld {
  std::shared_ptr<const Domain> domain;
  std::vector<PyEnvironment> environments;
};

struct PyTrajectory {
  std::shared_ptr<const Trajectory> t;
};

struct PyPlan {
  Plan plan;
  std::string environment;
};

/// Proxy tables with their proxies; `domain` is null for tables made from arrays.
struct PyTables {
  std::shared_ptr<const Domain> domain;
  std::shared_ptr<ProxySamples> proxies;
  std::shared_ptr<std::vector<ProxyTable>> tables;
};

/// Posterior draws with the sampler's summary as the posterior file writes it.
struct PyPosterior {
  std::shared_ptr<SamplerResult> result;  ///< draws and summary (a loaded file: draws only)
  json summary;                           ///< sampler_summary_json, or the loaded file's
  DesignMode mode = DesignMode::kIndependent;
  double beta = 0;
  std::vector<std::string> names;
};

// An environment owned by Python, seen by the library as one of an EnvironmentSet: every call
// is forwarded, so tables, regret and inference use Python's environments without copies.
class BorrowedEnvironment final : public Environment {
 public:
  explicit BorrowedEnvironment(std::shared_ptr<const Environment> e) : e_(std::move(e)) {}
  const std::string& name() const override { return e_->name(); }
  Plan plan(const Vector& theta, PlannerWorkspace* workspace) const override { return e_->plan(theta, workspace); }
  std::unique_ptr<PlannerWorkspace> make_workspace() const override { return e_->make_workspace(); }
  Vector features(const Trajectory& t) const override { return e_->features(t); }
  double distance(const Trajectory& a, const Trajectory& b) const override { return e_->distance(a, b); }
  std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& where) const override {
    return e_->parse_trajectory(j, where);
  }
  double fixed_reward(const Trajectory& t) const override { return e_->fixed_reward(t); }
  bool concurrent_planning() const override { return e_->concurrent_planning(); }
  std::vector<bool> features_present() const override { return e_->features_present(); }
  json to_json() const override { return e_->to_json(); }

 private:
  std::shared_ptr<const Environment> e_;
};

/// Environments of one domain, borrowed for a library call.
struct Borrowed {
  std::shared_ptr<const Domain> domain;
  EnvironmentSet set;
  std::vector<std::string> names;
};

inline std::string type_name(py::handle value) {
  return py::str(py::type::of(value).attr("__name__")).cast<std::string>();
}

/// `envs`: a World, an Environment, or a sequence of Environments of one domain.
inline Borrowed borrow(py::handle envs, const std::string& where) {
  std::vector<PyEnvironment> list;
  if (py::isinstance<PyWorld>(envs)) {
    list = envs.cast<const PyWorld&>().environments;
  } else if (py::isinstance<PyEnvironment>(envs)) {
    list = {envs.cast<PyEnvironment>()};
  } else if (py::isinstance<py::sequence>(envs) && !py::isinstance<py::str>(envs)) {
    std::size_t i = 0;
    for (py::handle item : envs) {
      if (!py::isinstance<PyEnvironment>(item))
        throw InputError(where + "[" + std::to_string(i) + "]: expected an ird.Environment, got a " + type_name(item));
      list.push_back(item.cast<PyEnvironment>());
      ++i;
    }
  } else {
    throw InputError(where + ": expected an ird.World or a list of ird.Environment, got a " + type_name(envs));
  }
  if (list.empty()) throw InputError(where + ": expected at least one environment");
  Borrowed b;
  b.domain = list[0].domain;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].domain != b.domain && list[i].domain->to_json() != b.domain->to_json())
      throw InputError(where + "[" + std::to_string(i) + "]: " + list[i].env->name() +
                       " belongs to another domain than " + list[0].env->name());
    b.set.push_back(std::make_unique<BorrowedEnvironment>(list[i].env));
    b.names.push_back(list[i].env->name());
  }
  return b;
}

inline std::vector<PyEnvironment> own(const std::shared_ptr<const Domain>& domain, EnvironmentSet set) {
  std::vector<PyEnvironment> out;
  for (auto& e : set) out.push_back({domain, std::shared_ptr<const Environment>(std::move(e))});
  return out;
}

/// Weights θ of the domain: k finite entries inside the proxy space.
inline Vector weights_of(const Eigen::Ref<const Vector>& theta, const Domain& d, const std::string& where) {
  Vector v = theta;
  check_in_box(v, d.proxy_space(), where);
  return v;
}

/// A read-only NumPy view of a row-major matrix kept alive by `base`.
inline py::array matrix_view(const FeatureMatrix& m, py::handle base) {
  py::array a(py::dtype::of<double>(), {m.rows(), m.cols()},
              {static_cast<py::ssize_t>(sizeof(double)) * m.cols(), static_cast<py::ssize_t>(sizeof(double))}, m.data(),
              base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
inline py::array int_view(const std::vector<int>& v, py::handle base) {
  py::array a(py::dtype::of<int>(), {static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(int))},
              v.data(), base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// Copies of library data as NumPy arrays.
inline py::array_t<double> vector_array(const Vector& v) {
  py::array_t<double> a(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}
inline py::array_t<double> rows_array(const std::vector<Vector>& rows, int k) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(k)});
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < k; ++j) a.mutable_at(i, j) = rows[i][j];
  return a;
}

inline Execution execution_of(py::handle threads, const std::string& where) {
  return {threads_of(threads, where), false};
}

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
/// A float64 array of `value` (a list, an array); throws InputError naming `where` otherwise.
inline DoubleArray array_of(py::handle value, const std::string& where) {
  try {
    return py::cast<DoubleArray>(value);
  } catch (const py::error_already_set&) {
  } catch (const py::cast_error&) {
  }
  throw InputError(where + ": expected an array of numbers, got a " + type_name(value));
}
/// Tables for `b`'s environments, in order (what the CLI checks when it reads a tables file).
inline void check_tables_match(const PyTables& t, const Borrowed& b, const std::string& where) {
  if (t.tables->size() != b.set.size())
    throw InputError(where + ": tables: expected " + std::to_string(b.set.size()) +
                     " tables (one per environment), got " + std::to_string(t.tables->size()));
  for (std::size_t i = 0; i < b.set.size(); ++i) {
    const ProxyTable& pt = (*t.tables)[i];
    if (pt.environment != b.names[i] || pt.fingerprint != fingerprint(*b.set[i]))
      throw InputError(where + ": tables[" + std::to_string(i) + "]: built for environment \"" + pt.environment +
                       "\", not for " + b.names[i] + " as it is");
  }
}
inline Prior prior_of(py::handle prior, const Box& box, const std::vector<std::string>& names,
                      const std::string& where) {
  if (prior.is_none()) return Prior::uniform(box);
  json j = to_json(prior, where);
  // Arrays for mean and sd are taken in the feature order (the file format names them).
  for (const char* key : {"mean", "sd"})
    if (j.is_object() && j.contains(key) && j[key].is_array() && j[key].size() == names.size()) {
      json named = json::object();
      for (std::size_t i = 0; i < names.size(); ++i) named[names[i]] = j[key][i];
      j[key] = named;
    }
  return parse_prior(j, where, box, names);
}

inline std::string doc(const std::string& head, const std::string& kwargs = "") {
  return head + (kwargs.empty() ? "" : "\n\n" + kwargs);
}

/// Domains, trajectories and plans, environments and worlds, proxy tables.
void bind_worlds(py::module_& m);
/// Posterior inference (independent, joint, on tables you bring) and posterior files.
void bind_inference(py::module_& m);
/// Posterior planning, regret, feasible sets, designers, training sets, experiments, analysis.
void bind_studies(py::module_& m);

}  // namespace ird::python
