// `import ird`: the library from Python (docs/python.md). Every function here calls the function
// the CLI's command calls (apps/ird/), with the same seeds, so the same inputs give
// the same numbers; settings are keyword arguments read through the field lists
// (settings_kwargs.hpp). Arrays go out as NumPy arrays, views without a copy where the library
// keeps the data (proxy weights, table features, posterior draws); long calls release the GIL.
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
namespace {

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

std::string type_name(py::handle value) { return py::str(py::type::of(value).attr("__name__")).cast<std::string>(); }

/// `envs`: a World, an Environment, or a sequence of Environments of one domain.
Borrowed borrow(py::handle envs, const std::string& where) {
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

std::vector<PyEnvironment> own(const std::shared_ptr<const Domain>& domain, EnvironmentSet set) {
  std::vector<PyEnvironment> out;
  for (auto& e : set) out.push_back({domain, std::shared_ptr<const Environment>(std::move(e))});
  return out;
}

/// Weights θ of the domain: k finite entries inside the proxy space.
Vector weights_of(const Eigen::Ref<const Vector>& theta, const Domain& d, const std::string& where) {
  Vector v = theta;
  check_in_box(v, d.proxy_space(), where);
  return v;
}

/// A read-only NumPy view of a row-major matrix kept alive by `base`.
py::array matrix_view(const FeatureMatrix& m, py::handle base) {
  py::array a(py::dtype::of<double>(), {m.rows(), m.cols()},
              {static_cast<py::ssize_t>(sizeof(double)) * m.cols(), static_cast<py::ssize_t>(sizeof(double))}, m.data(),
              base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
py::array int_view(const std::vector<int>& v, py::handle base) {
  py::array a(py::dtype::of<int>(), {static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(int))},
              v.data(), base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// Copies of library data as NumPy arrays.
py::array_t<double> vector_array(const Vector& v) {
  py::array_t<double> a(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}
py::array_t<double> rows_array(const std::vector<Vector>& rows, int k) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(k)});
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < k; ++j) a.mutable_at(i, j) = rows[i][j];
  return a;
}

Execution execution_of(py::handle threads, const std::string& where) { return {threads_of(threads, where), false}; }

// ---------------------------------------------------------------------------------------------
// Domains, worlds, environments, plans.

std::shared_ptr<const Domain> domain_of_kind(const std::string& kind, const py::dict& spec, const std::string& where) {
  json j = to_json(spec, where);
  if (j.contains("kind")) throw InputError(where + ": kind: set by the function (" + kind + ")");
  json full = {{"kind", kind}};
  for (auto it = j.begin(); it != j.end(); ++it) full[it.key()] = it.value();
  return make_domain(full, where);
}

PyWorld load_world(const std::string& path) {
  World w = read_world(path);
  return {w.domain, own(w.domain, std::move(w.environments))};
}

PyWorld world_from_json(py::handle document, const std::string& where) {
  World w = parse_world(to_json(document, where), where);
  return {w.domain, own(w.domain, std::move(w.environments))};
}

json world_to_json(const PyWorld& w) {
  Borrowed b = borrow(py::cast(w), "World");
  return world_json(*w.domain, b.set);
}

PyWorld random_world(const std::shared_ptr<const Domain>& d, int count, py::handle seed, const std::string& prefix) {
  if (count < 1) throw InputError("random_environments: count: expected an integer >= 1, got " + std::to_string(count));
  Rng rng(seed_of(seed, "random_environments: seed"));
  EnvironmentSet envs;
  for (int i = 0; i < count; ++i) envs.push_back(d->random_environment(rng, prefix + std::to_string(i + 1)));
  return {d, own(d, std::move(envs))};
}

py::object trajectory_or_none(const Plan& p) {
  if (!p.trajectory) return py::none();
  return py::cast(PyTrajectory{p.trajectory});
}

// ---------------------------------------------------------------------------------------------
// Tables.

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A float64 array of `value` (a list, an array); throws InputError naming `where` otherwise.
DoubleArray array_of(py::handle value, const std::string& where) {
  try {
    return py::cast<DoubleArray>(value);
  } catch (const py::error_already_set&) {
  } catch (const py::cast_error&) {
  }
  throw InputError(where + ": expected an array of numbers, got a " + type_name(value));
}

PyTables make_tables(py::handle envs, py::handle proxies, py::handle seed, py::handle threads) {
  Borrowed b = borrow(envs, "build_tables: envs");
  const Domain& d = *b.domain;
  auto samples = std::make_shared<ProxySamples>();
  if (PyLong_Check(proxies.ptr())) {
    const json m = to_json(proxies, "build_tables: proxies");
    if (!m.is_number_integer() || m.get<std::int64_t>() < 1 || m.get<std::int64_t>() > 10000000)
      throw InputError("build_tables: proxies: expected an integer in [1, 10000000] or an (M, k) array, got " +
                       m.dump());
    *samples =
        sample_proxies(d.proxy_space(), static_cast<int>(m.get<std::int64_t>()), seed_of(seed, "build_tables: seed"));
  } else {
    // Given proxies (M × k): each inside the proxy space; the seed is recorded as given.
    const DoubleArray a = array_of(proxies, "build_tables: proxies");
    if (a.ndim() != 2) throw InputError("build_tables: proxies: expected an integer M or an (M, k) array");
    FeatureMatrix w(a.shape(0), a.shape(1));
    for (py::ssize_t i = 0; i < a.shape(0); ++i)
      for (py::ssize_t j = 0; j < a.shape(1); ++j) w(i, j) = a.at(i, j);
    if (w.cols() != d.num_features() || w.rows() < 1)
      throw InputError("build_tables: proxies: expected an (M, " + std::to_string(d.num_features()) + ") array, got (" +
                       std::to_string(w.rows()) + ", " + std::to_string(w.cols()) + ")");
    for (Eigen::Index m = 0; m < w.rows(); ++m)
      check_in_box(w.row(m).transpose(), d.proxy_space(), "build_tables: proxies[" + std::to_string(m) + "]");
    samples->weights = w;
    samples->seed = seed_of(seed, "build_tables: seed");
  }
  const Execution ex = execution_of(threads, "build_tables: threads");
  auto tables = std::make_shared<std::vector<ProxyTable>>();
  {
    py::gil_scoped_release nogil;
    *tables = build_tables(b.set, *samples, ex);
  }
  return {b.domain, samples, tables};
}

PyTables load_tables(const std::string& path, py::handle envs) {
  Borrowed b = borrow(envs, "load_tables: envs");
  auto [proxies, tables] = parse_tables(read_json_file(path), path, *b.domain, b.set);
  return {b.domain, std::make_shared<ProxySamples>(std::move(proxies)),
          std::make_shared<std::vector<ProxyTable>>(std::move(tables))};
}

/// A table from arrays (bring your own features): distinct rows, their counts and the proxies'
/// assignment to rows; either of counts and assignment gives the other.
std::shared_ptr<ProxyTable> table_from_arrays(const FeatureMatrix& features, py::object counts, py::object assignment,
                                              const std::string& name) {
  const std::string where = "ProxyTable";
  auto t = std::make_shared<ProxyTable>();
  t->environment = name;
  t->features = features;
  const int n = static_cast<int>(features.rows());
  if (n < 1 || features.cols() < 1)
    throw InputError(where + ": features: expected an (n, k) array with n, k >= 1, got (" +
                     std::to_string(features.rows()) + ", " + std::to_string(features.cols()) + ")");
  if (!features.allFinite()) throw InputError(where + ": features: expected finite numbers");
  if (!assignment.is_none()) {
    t->assignment = assignment.cast<std::vector<int>>();
    t->counts.assign(static_cast<std::size_t>(n), 0);
    for (std::size_t m = 0; m < t->assignment.size(); ++m) {
      const int a = t->assignment[m];
      if (a < 0 || a >= n)
        throw InputError(where + ": assignment[" + std::to_string(m) + "]: expected a row in [0, " +
                         std::to_string(n - 1) + "], got " + std::to_string(a));
      ++t->counts[static_cast<std::size_t>(a)];
    }
    if (!counts.is_none() && counts.cast<std::vector<int>>() != t->counts)
      throw InputError(where + ": counts: differ from the rows' counts in assignment");
  } else {
    t->counts = counts.is_none() ? std::vector<int>(static_cast<std::size_t>(n), 1) : counts.cast<std::vector<int>>();
    if (static_cast<int>(t->counts.size()) != n)
      throw InputError(where + ": counts: expected " + std::to_string(n) + " entries (one per row), got " +
                       std::to_string(t->counts.size()));
    for (int i = 0; i < n; ++i) {
      if (t->counts[static_cast<std::size_t>(i)] < 1)
        throw InputError(where + ": counts[" + std::to_string(i) + "]: expected an integer >= 1, got " +
                         std::to_string(t->counts[static_cast<std::size_t>(i)]));
      t->assignment.insert(t->assignment.end(), static_cast<std::size_t>(t->counts[static_cast<std::size_t>(i)]), i);
    }
  }
  for (int i = 0; i < n; ++i)
    if (t->counts[static_cast<std::size_t>(i)] < 1)
      throw InputError(where + ": assignment: row " + std::to_string(i) + " has no proxy");
  t->status.assign(static_cast<std::size_t>(n), PlanStatus::kOptimal);
  t->plan_counts.add(PlanStatus::kOptimal, t->num_proxies());
  return t;
}

PyTables tables_from_list(const std::vector<std::shared_ptr<ProxyTable>>& list) {
  if (list.empty()) throw InputError("Tables: expected at least one ird.ProxyTable");
  auto tables = std::make_shared<std::vector<ProxyTable>>();
  const Eigen::Index k = list[0]->features.cols();
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i]->features.cols() != k)
      throw InputError("Tables: tables[" + std::to_string(i) + "]: expected " + std::to_string(k) +
                       " features as tables[0], got " + std::to_string(list[i]->features.cols()));
    tables->push_back(*list[i]);
  }
  auto proxies = std::make_shared<ProxySamples>();
  proxies->weights.resize(0, k);
  return {nullptr, proxies, tables};
}

/// Tables for `b`'s environments, in order (what the CLI checks when it reads a tables file).
void check_tables_match(const PyTables& t, const Borrowed& b, const std::string& where) {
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

// ---------------------------------------------------------------------------------------------
// Inference.

Prior prior_of(py::handle prior, const Box& box, const std::vector<std::string>& names, const std::string& where) {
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

DesignMode mode_of(py::handle mode, const DoubleArray& proxies, const std::string& where) {
  if (!mode.is_none()) {
    if (!py::isinstance<py::str>(mode))
      throw InputError(where + ": mode: expected \"independent\" or \"joint\", got a " + type_name(mode));
    return parse_mode(mode.cast<std::string>(), where + ": mode");
  }
  return proxies.ndim() == 1 ? DesignMode::kJoint : DesignMode::kIndependent;
}

std::vector<Vector> proxies_of(const DoubleArray& a, DesignMode mode, const Domain& d, std::size_t envs,
                               const std::string& where) {
  const int k = d.num_features();
  std::vector<Vector> out;
  const bool flat = a.ndim() == 1;
  const py::ssize_t rows = flat ? 1 : a.shape(0);
  if (a.ndim() > 2 || (flat ? a.shape(0) : a.shape(1)) != k)
    throw InputError(where + ": proxies: expected " +
                     std::string(mode == DesignMode::kJoint ? "(k,) or (1, k)" : "(environments, k)") +
                     " with k = " + std::to_string(k));
  const std::size_t expected = mode == DesignMode::kJoint ? 1 : envs;
  if (static_cast<std::size_t>(rows) != expected)
    throw InputError(where + ": proxies: " + mode_name(mode) + " design expects " + std::to_string(expected) +
                     " proxies, got " + std::to_string(rows));
  for (py::ssize_t r = 0; r < rows; ++r) {
    Vector v(k);
    for (int j = 0; j < k; ++j) v[j] = a.data()[r * k + j];
    check_in_box(v, d.proxy_space(), where + ": proxies[" + std::to_string(r) + "]");
    out.push_back(std::move(v));
  }
  return out;
}

PyPosterior make_posterior(SamplerResult r, DesignMode mode, double beta, std::vector<std::string> names) {
  PyPosterior p;
  p.summary = sampler_summary_json(r.summary, names);
  p.result = std::make_shared<SamplerResult>(std::move(r));
  p.mode = mode;
  p.beta = beta;
  p.names = std::move(names);
  return p;
}

double beta_of(double beta, const std::string& where) {
  if (!std::isfinite(beta) || !(beta > 0))
    throw InputError(where + ": beta: expected a finite number > 0, got " + json(beta).dump());
  return beta;
}

PyPosterior infer(py::handle envs, const PyTables& tables, py::handle proxies_arg, py::handle mode, double beta,
                  py::handle prior, const std::string& joint_normaliser, py::handle seed, py::handle threads,
                  const py::dict& sampler) {
  const std::string where = "infer";
  Borrowed b = borrow(envs, where + ": envs");
  const Domain& d = *b.domain;
  SamplerOptions so = read_kwargs<SamplerOptions>(sampler, where);
  so.seed = seed_of(seed, where + ": seed");
  beta_of(beta, where);
  const JointNormaliser normaliser = parse_joint_normaliser(joint_normaliser, where + ": joint_normaliser");
  const DoubleArray proxies = array_of(proxies_arg, where + ": proxies");
  const DesignMode m = mode_of(mode, proxies, where);
  std::vector<Vector> p = proxies_of(proxies, m, d, b.set.size(), where);
  check_tables_match(tables, b, where);
  Prior pr = prior_of(prior, d.proxy_space(), d.feature_names(), where + ": prior");
  const Execution ex = execution_of(threads, where + ": threads");
  SamplerResult r;
  {
    py::gil_scoped_release nogil;
    r = infer_posterior(d, b.set, *tables.tables, p, m, beta, pr, so, normaliser, ex);
  }
  return make_posterior(std::move(r), m, beta, d.feature_names());
}

PyPosterior infer_from_tables(const PyTables& tables, const FeatureMatrix& observations, py::object table_index,
                              const Vector& lower, const Vector& upper, double beta, py::handle prior,
                              const std::string& joint_normaliser, py::handle seed, py::handle threads,
                              const py::dict& sampler) {
  const std::string where = "infer_from_tables";
  SamplerOptions so = read_kwargs<SamplerOptions>(sampler, where);
  so.seed = seed_of(seed, where + ": seed");
  beta_of(beta, where);
  const JointNormaliser normaliser = parse_joint_normaliser(joint_normaliser, where + ": joint_normaliser");
  const int k = static_cast<int>(tables.tables->at(0).features.cols());
  if (lower.size() != k || upper.size() != k || !((upper - lower).array() > 0).all() || !lower.allFinite() ||
      !upper.allFinite())
    throw InputError(where + ": lower, upper: expected " + std::to_string(k) +
                     " finite bounds each, upper > lower, got " + format_vector(lower) + " and " +
                     format_vector(upper));
  const Box box{lower, upper};
  std::vector<int> index;
  if (table_index.is_none()) {
    for (Eigen::Index i = 0; i < observations.rows(); ++i) index.push_back(static_cast<int>(i));
  } else {
    index = table_index.cast<std::vector<int>>();
  }
  if (static_cast<Eigen::Index>(index.size()) != observations.rows() || observations.cols() != k)
    throw InputError(where + ": observations: expected (" + std::to_string(index.size()) + ", " + std::to_string(k) +
                     ") (one row per table_index entry), got (" + std::to_string(observations.rows()) + ", " +
                     std::to_string(observations.cols()) + ")");
  std::vector<Observation> obs;
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] < 0 || index[i] >= static_cast<int>(tables.tables->size()))
      throw InputError(where + ": table_index[" + std::to_string(i) + "]: expected a table in [0, " +
                       std::to_string(tables.tables->size() - 1) + "], got " + std::to_string(index[i]));
    Vector phi = observations.row(static_cast<Eigen::Index>(i)).transpose();
    check_finite(phi, where + ": observations[" + std::to_string(i) + "]");
    obs.push_back({index[i], phi});
  }
  std::vector<std::string> names;
  for (int j = 0; j < k; ++j) names.push_back("f" + std::to_string(j));
  Prior pr = prior_of(prior, box, names, where + ": prior");
  const Execution ex = execution_of(threads, where + ": threads");
  SamplerResult r;
  {
    py::gil_scoped_release nogil;
    LogLikelihood loglik(*tables.tables, obs, beta, normaliser);
    r = sample_posterior(loglik, pr, so, ex);
  }
  // Joint when one observation per table shares a proxy: the caller says so by the normaliser.
  return make_posterior(std::move(r), DesignMode::kIndependent, beta, names);
}

// ---------------------------------------------------------------------------------------------
// Regret, feasible sets, designers, studies.

py::dict regret(py::handle tests, const Vector& truth, const py::dict& policies, py::handle threads,
                const py::dict& risk_kwargs) {
  const std::string where = "regret";
  Borrowed b = borrow(tests, where + ": tests");
  const Domain& d = *b.domain;
  const Vector t = weights_of(truth, d, where + ": truth");
  const RiskAverseOptions risk = read_kwargs<RiskAverseOptions>(risk_kwargs, where);
  if (policies.empty()) throw InputError(where + ": policies: expected at least one weights array or ird.Posterior");
  std::vector<Policy> list;
  // In the CLI's order of a command line: what the caller lists, a posterior adding its mean and
  // its risk-averse plans (evaluate --posterior).
  for (auto [key, value] : policies) {
    const std::string name = py::str(key).cast<std::string>();
    if (py::isinstance<PyPosterior>(value)) {
      const PyPosterior& post = value.cast<const PyPosterior&>();
      if (post.names != d.feature_names())
        throw InputError(where + ": policies['" + name + "']: a posterior over other features");
      auto result = post.result;
      auto mean = std::make_shared<Vector>(result->posterior.mean());
      list.push_back({name + ", mean", [mean](const Environment& e) { return plan_with_mean(e, *mean); }});
      list.push_back({name + ", risk-averse", [result, mean, risk](const Environment& e) {
                        return plan_risk_averse(e, result->posterior.draws, *mean, risk);
                      }});
    } else {
      auto theta = std::make_shared<Vector>(weights_of(value.cast<Vector>(), d, where + ": policies['" + name + "']"));
      list.push_back({name, [theta](const Environment& e) { return e.plan(*theta); }});
    }
  }
  const Execution ex = execution_of(threads, where + ": threads");
  RegretReport r;
  {
    py::gil_scoped_release nogil;
    r = evaluate_regret(b.set, t, list, ex);
  }
  py::list status, planned_status;
  for (const auto& row : r.status) {
    py::list s;
    for (PlanStatus p : row) s.append(plan_status_name(p));
    status.append(s);
  }
  for (PlanStatus p : r.planned_status) planned_status.append(plan_status_name(p));
  Matrix regret_rows = r.regret;
  return py::dict("policies"_a = r.policies, "environments"_a = b.names, "mean"_a = vector_array(r.mean()),
                  "sd"_a = vector_array(r.sd()), "regret"_a = py::cast(regret_rows),
                  "planned"_a = vector_array(r.planned), "reference"_a = vector_array(r.reference), "status"_a = status,
                  "planned_status"_a = planned_status, "plan_status"_a = from_json(regret_status_json(r, b.names)));
}

py::dict feasible(py::handle envs, const PyTables& tables, const Vector& truth) {
  const std::string where = "feasible_sets";
  Borrowed b = borrow(envs, where + ": envs");
  check_tables_match(tables, b, where);
  const Vector t = weights_of(truth, *b.domain, where + ": truth");
  FeasibleSets f;
  {
    py::gil_scoped_release nogil;
    f = feasible_sets(b.set, *tables.tables, t, b.domain->feasible_epsilon());
  }
  const std::size_t m = f.member.empty() ? 0 : f.member[0].size();
  py::array_t<bool> member({static_cast<py::ssize_t>(f.member.size()), static_cast<py::ssize_t>(m)});
  for (std::size_t e = 0; e < f.member.size(); ++e)
    for (std::size_t i = 0; i < m; ++i) member.mutable_at(e, i) = f.member[e][i];
  return py::dict("environments"_a = b.names, "epsilon"_a = b.domain->feasible_epsilon(),
                  "proxies"_a = (*tables.tables)[0].num_proxies(), "fraction"_a = f.fraction,
                  "intersection"_a = f.intersection, "member"_a = member);
}

py::array_t<double> design(py::handle envs, const Vector& truth, const std::string& mode, py::handle seed,
                           py::handle threads, const py::dict& kwargs) {
  const std::string where = "simulate_designer";
  Borrowed b = borrow(envs, where + ": envs");
  const DesignMode m = parse_mode(mode, where + ": mode");
  DesignerOptions o = read_kwargs<DesignerOptions>(kwargs, where);
  o.seed = seed_of(seed, where + ": seed");
  const Vector t = weights_of(truth, *b.domain, where + ": truth");
  const Execution ex = execution_of(threads, where + ": threads");
  std::vector<Vector> proxies;
  {
    py::gil_scoped_release nogil;
    proxies = simulate_designer(*b.domain, b.set, t, m, o, ex);
  }
  if (m == DesignMode::kJoint) return vector_array(proxies.at(0));
  return rows_array(proxies, b.domain->num_features());
}

py::dict slider_design(py::handle envs, const Vector& truth, const std::string& mode, py::handle seed,
                       const py::dict& kwargs) {
  const std::string where = "simulate_slider_designer";
  Borrowed b = borrow(envs, where + ": envs");
  const DesignMode m = parse_mode(mode, where + ": mode");
  const SliderDesignerOptions o = read_kwargs<SliderDesignerOptions>(kwargs, where);
  const Vector t = weights_of(truth, *b.domain, where + ": truth");
  Rng rng(seed_of(seed, where + ": seed"));
  std::vector<StudyEvent> log;
  std::int64_t clock_ms = 0;
  SliderSession session;
  {
    py::gil_scoped_release nogil;
    SliderDesigner designer(*b.domain, b.set, t, o);
    session = designer.design(m, rng, log, clock_ms);
  }
  py::list events;
  for (const StudyEvent& e : log)
    events.append(py::dict("type"_a = event_type_name(e.type), "time_ms"_a = e.time_ms,
                           "condition"_a = mode_name(e.condition), "environment"_a = e.environment,
                           "feature"_a = e.feature, "value"_a = e.value));
  py::object proxies = m == DesignMode::kJoint ? py::object(vector_array(session.proxies.at(0)))
                                               : py::object(rows_array(session.proxies, b.domain->num_features()));
  return py::dict("proxies"_a = proxies, "matched"_a = session.matched, "runs"_a = session.runs,
                  "seconds"_a = static_cast<double>(clock_ms) / 1000.0, "events"_a = events);
}

py::tuple training_set(const std::shared_ptr<Domain>& domain, const Vector& truth, py::handle seed, py::handle threads,
                       const py::dict& kwargs) {
  const std::string where = "generate_training_set";
  TrainingSetOptions o = read_kwargs<TrainingSetOptions>(kwargs, where);
  o.seed = seed_of(seed, where + ": seed");
  const Vector t = weights_of(truth, *domain, where + ": truth");
  const Execution ex = execution_of(threads, where + ": threads");
  std::pair<EnvironmentSet, TrainingSetSummary> r;
  {
    py::gil_scoped_release nogil;
    r = generate_training_set(*domain, t, o, nullptr, ex);
  }
  const TrainingSetSummary& s = r.second;
  py::dict summary("success"_a = s.success, "message"_a = s.message, "attempts"_a = s.attempts,
                   "feasible"_a = s.feasible, "intersection"_a = s.intersection);
  return py::make_tuple(PyWorld{domain, own(domain, std::move(r.first))}, summary);
}

py::dict experiment(const PyWorld& training, const Vector& truth, py::handle prior, py::handle threads,
                    const py::dict& kwargs) {
  const std::string where = "run_experiment";
  Borrowed b = borrow(py::cast(training), where + ": training");
  ExperimentConfig c = read_kwargs<ExperimentConfig>(kwargs, where);
  c.truth = weights_of(truth, *b.domain, where + ": truth");
  c.prior = prior_of(prior, b.domain->proxy_space(), b.domain->feature_names(), where + ": prior");
  World w{b.domain, std::move(b.set)};
  const Execution ex = execution_of(threads, where + ": threads");
  ExperimentResult r;
  {
    py::gil_scoped_release nogil;
    r = run_experiment(w, c, ex);
  }
  return from_json(experiment_result_json(r, w, c));
}

py::dict analyze(const std::string& path, py::object factors) {
  const bool is_json = std::filesystem::path(path).extension() == ".json";
  const analysis::StudyExport data = is_json ? analysis::read_study_json(path) : analysis::read_study_csv(path);
  analysis::AnalysisOptions options;
  if (!factors.is_none()) {
    options.factors_given = true;
    options.factors = factors.cast<std::vector<std::string>>();
  }
  analysis::StudyAnalysis a;
  {
    py::gil_scoped_release nogil;
    a = analysis::analyze_study(data, options);
  }
  return from_json(analysis::analysis_json(a, {}));
}

template <class T>
py::list fields_of() {
  py::list out;
  for (const FieldInfo& f : describe_fields(T{})) {
    py::dict row("name"_a = f.name, "type"_a = field_type_name(f.type), "default"_a = from_json(f.default_value),
                 "expected"_a = f.expected, "doc"_a = f.doc, "why"_a = f.why);
    if (f.type == FieldType::kChoice) row["choices"] = f.choices;
    out.append(row);
  }
  return out;
}

py::dict settings_fields() {
  return py::dict("GridSpec"_a = fields_of<grid::GridSpec>(), "ArmSpec"_a = fields_of<arm::ArmSpec>(),
                  "SamplerOptions"_a = fields_of<SamplerOptions>(), "DesignerOptions"_a = fields_of<DesignerOptions>(),
                  "RiskAverseOptions"_a = fields_of<RiskAverseOptions>(),
                  "TrainingSetOptions"_a = fields_of<TrainingSetOptions>(),
                  "SliderDesignerOptions"_a = fields_of<SliderDesignerOptions>(),
                  "ExperimentConfig"_a = fields_of<ExperimentConfig>());
}

std::string doc(const std::string& head, const std::string& kwargs = "") {
  return head + (kwargs.empty() ? "" : "\n\n" + kwargs);
}

}  // namespace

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

  // Domains.
  py::class_<Domain, std::shared_ptr<Domain>>(m, "Domain",
                                              "A family of environments sharing features and a proxy space.")
      .def_property_readonly("kind", &Domain::kind, "\"grid\" or \"arm\"")
      .def_property_readonly("feature_names", &Domain::feature_names, "the k features, in order")
      .def_property_readonly("num_features", &Domain::num_features)
      .def_property_readonly(
          "proxy_space",
          [](const Domain& d) {
            return py::make_tuple(vector_array(d.proxy_space().lower), vector_array(d.proxy_space().upper));
          },
          "(lower, upper): the box of weights where planning is defined, arrays of shape (k,)")
      .def_property_readonly("feasible_epsilon", &Domain::feasible_epsilon,
                             "trajectories within this distance count as the same behaviour")
      .def(
          "to_json", [](const Domain& d) { return from_json(d.to_json()); }, "the domain's settings as a dict")
      .def(
          "random_environments",
          [](const std::shared_ptr<Domain>& d, int count, py::object seed, const std::string& prefix) {
            return random_world(d, count, seed, prefix);
          },
          "count"_a, "seed"_a = 1, "prefix"_a = "env-",
          "`count` random environments named prefix1, prefix2, ... from one generator seeded `seed`, as `ird "
          "generate` (prefix \"env-\") and `ird evaluate` (\"test-\") draw them. Returns a World.")
      .def(
          "parse_environment",
          [](const std::shared_ptr<Domain>& d, py::object j) {
            return PyEnvironment{
                d, std::shared_ptr<const Environment>(d->parse_environment(to_json(j, "environment"), "environment"))};
          },
          "environment"_a, "An environment of this domain from its JSON (a dict, as in a world file).")
      .def("__repr__", [](const Domain& d) {
        return "<ird.Domain " + d.kind() + ", " + std::to_string(d.num_features()) + " features>";
      });

  m.def(
      "GridDomain",
      [](py::kwargs spec) { return std::const_pointer_cast<Domain>(domain_of_kind("grid", spec, "GridDomain")); },
      doc("The grid world (the paper's abstract domain). Keywords as a world file's \"domain\" object, besides "
          "\"kind\": terrains=[{\"name\", \"letter\"}...] and the field list below.",
          kwargs_doc<grid::GridSpec>("Keywords"))
          .c_str());
  m.def(
      "ArmDomain",
      [](py::kwargs spec) { return std::const_pointer_cast<Domain>(domain_of_kind("arm", spec, "ArmDomain")); },
      doc("The Jaco arm domain. Keywords as an arm world's \"domain\" object, besides \"kind\".",
          kwargs_doc<arm::ArmSpec>("Keywords"))
          .c_str());
  m.def(
      "make_domain",
      [](py::object spec) {
        return std::const_pointer_cast<Domain>(make_domain(to_json(spec, "make_domain: spec"), "make_domain: spec"));
      },
      "spec"_a, "A domain from its settings dict {\"kind\": \"grid\" | \"arm\", ...} (a world file's \"domain\").");
  m.def("domain_kinds", &domain_kinds, "The domain kinds world files may name.");

  // Trajectories and plans.
  py::class_<PyTrajectory>(m, "Trajectory", "A planned trajectory (opaque to inference).")
      .def(
          "to_json", [](const PyTrajectory& t) { return from_json(t.t->to_json()); },
          "the domain's JSON of it (a grid path; arm waypoints, end-effector points and frames)")
      .def_property_readonly("kind",
                             [](const PyTrajectory& t) -> std::string {
                               if (dynamic_cast<const grid::GridPath*>(t.t.get())) return "grid";
                               if (dynamic_cast<const arm::ArmTrajectory*>(t.t.get())) return "arm";
                               return "other";
                             })
      .def_property_readonly(
          "path",
          [](const PyTrajectory& t) -> py::object {
            const auto* g = dynamic_cast<const grid::GridPath*>(t.t.get());
            if (!g) return py::none();
            py::array_t<int> a({static_cast<py::ssize_t>(g->cells().size()), static_cast<py::ssize_t>(2)});
            for (std::size_t i = 0; i < g->cells().size(); ++i) {
              a.mutable_at(i, 0) = g->cells()[i].row;
              a.mutable_at(i, 1) = g->cells()[i].col;
            }
            return a;
          },
          "grid: the cells (row, col) start to goal, an int32 array (n, 2); None for other domains")
      .def_property_readonly(
          "waypoints",
          [](const PyTrajectory& t) -> py::object {
            const auto* a = dynamic_cast<const arm::ArmTrajectory*>(t.t.get());
            if (!a) return py::none();
            py::array_t<double> out(
                {static_cast<py::ssize_t>(a->waypoints().size()), static_cast<py::ssize_t>(arm::kDof)});
            for (std::size_t i = 0; i < a->waypoints().size(); ++i)
              for (int j = 0; j < arm::kDof; ++j) out.mutable_at(i, j) = a->waypoints()[i][j];
            return out;
          },
          "arm: joint angles per waypoint (rad), an array (n, 7); None for other domains")
      .def_property_readonly(
          "end_effector",
          [](const PyTrajectory& t) -> py::object {
            const auto* a = dynamic_cast<const arm::ArmTrajectory*>(t.t.get());
            if (!a) return py::none();
            py::array_t<double> out({static_cast<py::ssize_t>(a->end_effector().size()), static_cast<py::ssize_t>(3)});
            for (std::size_t i = 0; i < a->end_effector().size(); ++i)
              for (int j = 0; j < 3; ++j) out.mutable_at(i, j) = a->end_effector()[i][j];
            return out;
          },
          "arm: end-effector position per waypoint (m), an array (n, 3); None for other domains");

  py::class_<PyPlan>(m, "Plan", "One planner call's result: the trajectory, its features and how the call went.")
      .def_property_readonly(
          "features", [](const PyPlan& p) { return vector_array(p.plan.features); },
          "φ(ξ), float64 array (k,) (zeros without a trajectory)")
      .def_property_readonly(
          "status", [](const PyPlan& p) { return std::string(plan_status_name(p.plan.status)); },
          "\"optimal\", \"locally_optimal\", \"not_converged\" or \"infeasible\"")
      .def_property_readonly(
          "message", [](const PyPlan& p) { return p.plan.message; },
          "why, when the status is not optimal or locally optimal")
      .def_property_readonly("feasible", [](const PyPlan& p) { return p.plan.feasible(); })
      .def_property_readonly("environment", [](const PyPlan& p) { return p.environment; })
      .def_property_readonly(
          "trajectory", [](const PyPlan& p) { return trajectory_or_none(p.plan); },
          "an ird.Trajectory, or None when the task has no trajectory")
      .def(
          "reward",
          [](const PyPlan& p, const Vector& theta) {
            if (theta.size() != p.plan.features.size())
              throw InputError("Plan.reward: theta: expected " + std::to_string(p.plan.features.size()) + " weights");
            return reward(theta, p.plan.features);
          },
          "theta"_a, "θ·φ of the planned features")
      .def("__repr__", [](const PyPlan& p) {
        return "<ird.Plan " + p.environment + ": " + plan_status_name(p.plan.status) + ", features " +
               format_vector(p.plan.features) + ">";
      });

  // Environments and worlds.
  py::class_<PyEnvironment>(m, "Environment", "One environment of a domain.")
      .def_property_readonly("name", [](const PyEnvironment& e) { return e.env->name(); })
      .def_property_readonly("domain", [](const PyEnvironment& e) { return std::const_pointer_cast<Domain>(e.domain); })
      .def(
          "plan",
          [](const PyEnvironment& e, const Vector& theta) {
            const Vector t = weights_of(theta, *e.domain, e.env->name() + ": plan: theta");
            py::gil_scoped_release nogil;
            return PyPlan{e.env->plan(t), e.env->name()};
          },
          "theta"_a,
          "The optimal trajectory under reward θ·φ (θ: k weights inside the proxy space), as `ird plan`. Releases "
          "the GIL, so threads plan in parallel.")
      .def_property_readonly(
          "features_present", [](const PyEnvironment& e) { return e.env->features_present(); },
          "which features occur here (empty: all)")
      .def(
          "fingerprint", [](const PyEnvironment& e) { return fingerprint(*e.env); },
          "the 64-bit fingerprint tables record (hex)")
      .def("to_json", [](const PyEnvironment& e) { return from_json(e.env->to_json()); })
      .def(
          "distance",
          [](const PyEnvironment& e, const PyTrajectory& a, const PyTrajectory& b) {
            return e.env->distance(*a.t, *b.t);
          },
          "a"_a, "b"_a, "distance between two trajectories of this environment")
      .def("__repr__",
           [](const PyEnvironment& e) { return "<ird.Environment " + e.env->name() + " (" + e.domain->kind() + ")>"; });

  py::class_<PyWorld>(m, "World", "A domain and environments of it (a world file).")
      .def(py::init([](const std::shared_ptr<Domain>& d, const std::vector<PyEnvironment>& envs) {
             PyWorld w{d, envs};
             for (std::size_t i = 0; i < envs.size(); ++i)
               if (envs[i].domain != w.domain && envs[i].domain->to_json() != d->to_json())
                 throw InputError("World: environments[" + std::to_string(i) + "]: of another domain");
             return w;
           }),
           "domain"_a, "environments"_a)
      .def_property_readonly("domain", [](const PyWorld& w) { return std::const_pointer_cast<Domain>(w.domain); })
      .def_property_readonly("environments", [](const PyWorld& w) { return w.environments; })
      .def_property_readonly("names",
                             [](const PyWorld& w) {
                               std::vector<std::string> n;
                               for (const auto& e : w.environments) n.push_back(e.env->name());
                               return n;
                             })
      .def("__len__", [](const PyWorld& w) { return w.environments.size(); })
      .def("__getitem__",
           [](const PyWorld& w, py::ssize_t i) {
             const auto n = static_cast<py::ssize_t>(w.environments.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("World index out of range");
             return w.environments[static_cast<std::size_t>(i)];
           })
      .def("__iter__", [](const PyWorld& w) { return py::iter(py::cast(w.environments)); })
      .def(
          "to_json", [](const PyWorld& w) { return from_json(world_to_json(w)); }, "the world file's JSON")
      .def(
          "save", [](const PyWorld& w, const std::string& path) { write_json_file(path, world_to_json(w)); }, "path"_a,
          "Writes the world file (ird.environments), atomically.")
      .def("__repr__", [](const PyWorld& w) {
        return "<ird.World " + w.domain->kind() + ", " + std::to_string(w.environments.size()) + " environments>";
      });

  m.def("load_world", &load_world, "path"_a, "Reads a world file (ird.environments), as `ird ... --world`.");
  m.def(
      "world_from_json", [](py::object j) { return world_from_json(j, "world_from_json"); }, "document"_a,
      "A world from its JSON document (a dict in the world file's format).");

  // Tables.
  py::class_<ProxyTable, std::shared_ptr<ProxyTable>>(m, "ProxyTable",
                                                      "One environment's proxy table: the distinct optimal "
                                                      "trajectories over the M proxies, with multiplicities.")
      .def(py::init(&table_from_arrays), "features"_a, "counts"_a = py::none(), "assignment"_a = py::none(),
           "name"_a = "",
           "A table from arrays, for inference without a domain: features (n, k) of the distinct trajectories, "
           "counts (n,) of proxies per row (default ones), or assignment (M,) of each proxy's row.")
      .def_property_readonly("environment", [](const ProxyTable& t) { return t.environment; })
      .def_property_readonly("fingerprint", [](const ProxyTable& t) { return t.fingerprint; })
      .def_property_readonly(
          "features", [](py::object self) { return matrix_view(self.cast<const ProxyTable&>().features, self); },
          "φ of each distinct trajectory, float64 (distinct, k), a read-only view (no copy)")
      .def_property_readonly(
          "counts", [](py::object self) { return int_view(self.cast<const ProxyTable&>().counts, self); },
          "proxies per distinct trajectory, int32 (distinct,), a view; sums to M")
      .def_property_readonly(
          "assignment", [](py::object self) { return int_view(self.cast<const ProxyTable&>().assignment, self); },
          "per proxy: its trajectory's row, int32 (M,), a view")
      .def_property_readonly(
          "status",
          [](const ProxyTable& t) {
            std::vector<std::string> s;
            for (PlanStatus p : t.status) s.push_back(plan_status_name(p));
            return s;
          },
          "per distinct trajectory: the status of the plan that found it")
      .def_property_readonly("plan_counts", [](const ProxyTable& t) { return from_json(t.plan_counts.to_json()); })
      .def_property_readonly("trajectories",
                             [](const ProxyTable& t) {
                               std::vector<PyTrajectory> out;
                               for (const auto& x : t.trajectories) out.push_back({x});
                               return out;
                             })
      .def_property_readonly("num_proxies", &ProxyTable::num_proxies)
      .def_property_readonly("num_distinct", &ProxyTable::num_distinct);

  py::class_<PyTables>(m, "Tables", "Proxy tables of environments, built from the same M proxies.")
      .def(py::init(&tables_from_list), "tables"_a, "Tables from ird.ProxyTable objects made from arrays.")
      .def_property_readonly(
          "proxies", [](py::object self) { return matrix_view(self.cast<const PyTables&>().proxies->weights, self); },
          "the M proxies, float64 (M, k), a read-only view (no copy)")
      .def_property_readonly("seed", [](const PyTables& t) { return t.proxies->seed; })
      .def_property_readonly("tables",
                             [](const PyTables& t) {
                               std::vector<std::shared_ptr<ProxyTable>> out;
                               for (auto& x : *t.tables) out.emplace_back(t.tables, &x);
                               return out;
                             })
      .def("__len__", [](const PyTables& t) { return t.tables->size(); })
      .def("__getitem__",
           [](const PyTables& t, py::ssize_t i) {
             const auto n = static_cast<py::ssize_t>(t.tables->size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("Tables index out of range");
             return std::shared_ptr<ProxyTable>(t.tables, &(*t.tables)[static_cast<std::size_t>(i)]);
           })
      .def(
          "status_note", [](const PyTables& t) { return tables_status_note(*t.tables); },
          "lines naming tables with plans that did not converge or are infeasible (empty when all converged)")
      .def("to_json",
           [](const PyTables& t) {
             if (!t.domain) throw InputError("Tables.to_json: tables made from arrays have no trajectories to write");
             return from_json(tables_json(*t.proxies, *t.tables));
           })
      .def(
          "save",
          [](const PyTables& t, const std::string& path) {
            if (!t.domain) throw InputError("Tables.save: tables made from arrays have no trajectories to write");
            write_json_file(path, tables_json(*t.proxies, *t.tables));
          },
          "path"_a, "Writes the tables file (ird.proxy_tables), as `ird tables`.");

  m.def("build_tables", &make_tables, "envs"_a, py::kw_only(), "proxies"_a = 10000, "seed"_a = 1, "threads"_a = 0,
        "Plans M proxies in every environment, as `ird tables -m M --seed S`: proxies is M (drawn from the proxy "
        "space with `seed`) or an (M, k) array of given proxies. threads: 0 for all cores; the tables do not "
        "depend on it. Releases the GIL.");
  m.def("load_tables", &load_tables, "path"_a, "envs"_a,
        "Reads a tables file and checks it against the environments (names and fingerprints, in order).");

  // Inference.
  py::class_<PyPosterior>(m, "Posterior", "Posterior draws of the true weights and the sampler's summary.")
      .def_property_readonly(
          "draws",
          [](py::object self) { return matrix_view(self.cast<const PyPosterior&>().result->posterior.draws, self); },
          "float64 (chains × samples, k), chain-major, a read-only view (no copy)")
      .def_property_readonly("chains", [](const PyPosterior& p) { return p.result->posterior.chains; })
      .def_property_readonly("mean", [](const PyPosterior& p) { return vector_array(p.result->posterior.mean()); })
      .def_property_readonly("sd", [](const PyPosterior& p) { return vector_array(p.result->posterior.sd()); })
      .def_property_readonly(
          "summary", [](const PyPosterior& p) { return from_json(p.summary); },
          "the sampler's summary as the posterior file writes it: status, message, seed, "
          "acceptance (per chain), proposal_scale, rhat and ess (per feature), steps, wall_seconds")
      .def_property_readonly(
          "status", [](const PyPosterior& p) { return p.summary.value("status", ""); },
          "\"ok\", \"low_acceptance\" or \"not_converged\"")
      .def_property_readonly("is_success", [](const PyPosterior& p) { return p.summary.value("status", "") == "ok"; })
      .def_property_readonly("mode", [](const PyPosterior& p) { return mode_name(p.mode); })
      .def_property_readonly("beta", [](const PyPosterior& p) { return p.beta; })
      .def_property_readonly("feature_names", [](const PyPosterior& p) { return p.names; })
      .def(
          "to_json",
          [](const PyPosterior& p) {
            json j = posterior_json(*p.result, p.mode, p.beta, p.names);
            j["summary"] = p.summary;
            return from_json(j);
          },
          "the posterior file's JSON (ird.posterior)")
      .def(
          "save",
          [](const PyPosterior& p, const std::string& path) {
            json j = posterior_json(*p.result, p.mode, p.beta, p.names);
            j["summary"] = p.summary;
            write_json_file(path, j);
          },
          "path"_a, "Writes the posterior file, as `ird infer --out`.")
      .def("__repr__", [](const PyPosterior& p) {
        return "<ird.Posterior " + mode_name(p.mode) + ", " + std::to_string(p.result->posterior.draws.rows()) +
               " draws, " + p.summary.value("status", "") + ">";
      });

  m.def(
      "infer",
      [](py::object envs, const PyTables& tables, py::object proxies, py::object mode, double beta, py::object prior,
         const std::string& joint_normaliser, py::object seed, py::object threads, py::kwargs sampler) {
        return infer(envs, tables, proxies, mode, beta, prior, joint_normaliser, seed, threads, sampler);
      },
      "envs"_a, "tables"_a, "proxies"_a, py::kw_only(), "mode"_a = py::none(), "beta"_a = 20.0, "prior"_a = py::none(),
      "joint_normaliser"_a = "product", "seed"_a = 1, "threads"_a = 0,
      doc("Samples the posterior of the true weights from designed proxies, as `ird infer --seed S` with the same "
          "tables: the same seed gives the same draws. proxies: (environments, k) for independent design, (k,) for "
          "joint (mode: \"independent\" or \"joint\", default from the shape). prior: None (uniform on the proxy "
          "space) or a prior file's dict ({\"kind\": \"gaussian\", \"mean\": ..., \"sd\": ...}). Releases the GIL.",
          kwargs_doc<SamplerOptions>("Sampler keywords"))
          .c_str());
  m.def(
      "infer_from_tables",
      [](const PyTables& tables, const FeatureMatrix& observations, py::object table_index, const Vector& lower,
         const Vector& upper, double beta, py::object prior, const std::string& joint_normaliser, py::object seed,
         py::object threads, py::kwargs sampler) {
        return infer_from_tables(tables, observations, table_index, lower, upper, beta, prior, joint_normaliser, seed,
                                 threads, sampler);
      },
      "tables"_a, "observations"_a, py::kw_only(), "table_index"_a = py::none(), "lower"_a, "upper"_a, "beta"_a = 20.0,
      "prior"_a = py::none(), "joint_normaliser"_a = "product", "seed"_a = 1, "threads"_a = 0,
      doc("Inference only, on feature tables you bring (no domain): observations (n, k) are the features of the "
          "designed proxies' trajectories, observations[i] seen in table table_index[i] (default i); the prior "
          "lives on the box [lower, upper]. Same likelihood and sampler as infer.",
          kwargs_doc<SamplerOptions>("Sampler keywords"))
          .c_str());
  m.def(
      "load_posterior",
      [](const std::string& path, const std::shared_ptr<Domain>& d) {
        PosteriorFile f = parse_posterior(read_json_file(path), path, d->feature_names(), d->proxy_space());
        PyPosterior p;
        p.result = std::make_shared<SamplerResult>();
        p.result->posterior = std::move(f.posterior);
        p.summary = std::move(f.summary);
        p.mode = f.mode;
        p.beta = f.beta;
        p.names = d->feature_names();
        return p;
      },
      "path"_a, "domain"_a, "Reads a posterior file (ird.posterior) of the domain's features.");
  m.def(
      "load_proxies",
      [](const std::string& path, py::object envs) {
        Borrowed b = borrow(envs, "load_proxies: envs");
        ProxySet p =
            parse_proxies(read_json_file(path), path, b.names, b.domain->feature_names(), b.domain->proxy_space());
        py::object a = p.mode == DesignMode::kJoint ? py::object(vector_array(p.proxies.at(0)))
                                                    : py::object(rows_array(p.proxies, b.domain->num_features()));
        return py::make_tuple(a, mode_name(p.mode));
      },
      "path"_a, "envs"_a, "Reads a designed proxies file (ird.proxies): (proxies array, mode).");

  // Posterior planning, regret, feasible sets.
  m.def(
      "plan_with_mean",
      [](const PyEnvironment& e, const PyPosterior& p) {
        const Vector mean = p.result->posterior.mean();
        py::gil_scoped_release nogil;
        return PyPlan{plan_with_mean(*e.env, mean), e.env->name()};
      },
      "env"_a, "posterior"_a, "Plans with the posterior mean (maximises expected reward).");
  m.def(
      "plan_risk_averse",
      [](const PyEnvironment& e, const PyPosterior& p, py::kwargs kwargs) {
        const RiskAverseOptions o = read_kwargs<RiskAverseOptions>(kwargs, "plan_risk_averse");
        const Vector mean = p.result->posterior.mean();
        py::gil_scoped_release nogil;
        return PyPlan{plan_risk_averse(*e.env, p.result->posterior.draws, mean, o), e.env->name()};
      },
      "env"_a, "posterior"_a,
      doc("Risk-averse plan: the candidate maximising a lower quantile of reward over posterior draws.",
          kwargs_doc<RiskAverseOptions>("Keywords"))
          .c_str());
  m.def(
      "regret",
      [](py::object tests, const Vector& truth, const py::dict& policies, py::object threads, py::kwargs risk) {
        return regret(tests, truth, policies, threads, risk);
      },
      "tests"_a, "truth"_a, "policies"_a, py::kw_only(), "threads"_a = 0,
      doc("Regret against the true weights on test environments, as `ird evaluate`: policies maps a name to "
          "weights (planned as is) or to an ird.Posterior (adding \"name, mean\" and \"name, risk-averse\"). "
          "Returns a dict: policies, environments, mean and sd (P,), regret (T, P) (NaN for an infeasible plan), "
          "planned and reference (T,), status, planned_status, plan_status. Releases the GIL.",
          kwargs_doc<RiskAverseOptions>("Risk-averse keywords"))
          .c_str());
  m.def("feasible_sets", &feasible, "envs"_a, "tables"_a, "truth"_a,
        "Feasible-set sizes of the true weights, as `ird feasible`: a dict with fraction (per environment), "
        "intersection, member (bool (environments, M)), epsilon, proxies.");

  // Designers, training sets, experiments, analysis.
  m.def(
      "simulate_designer",
      [](py::object envs, const Vector& truth, const std::string& mode, py::object seed, py::object threads,
         py::kwargs kwargs) { return design(envs, truth, mode, seed, threads, kwargs); },
      "envs"_a, "truth"_a, "mode"_a = "independent", py::kw_only(), "seed"_a = 1, "threads"_a = 0,
      doc("The Boltzmann-rational simulated designer, as `ird design --seed S`: proxies (environments, k) for "
          "independent design, (k,) for joint.",
          kwargs_doc<DesignerOptions>("Designer keywords"))
          .c_str());
  m.def(
      "simulate_slider_designer",
      [](py::object envs, const Vector& truth, const std::string& mode, py::object seed, py::kwargs kwargs) {
        return slider_design(envs, truth, mode, seed, kwargs);
      },
      "envs"_a, "truth"_a, "mode"_a = "independent", py::kw_only(), "seed"_a = 1,
      doc("The slider-tuning simulated designer (a study participant in the studio: look, move a slider, Run), "
          "one condition with a generator seeded `seed`. Returns a dict: proxies ((environments, k), or (k,) for "
          "joint), matched (environments whose trajectory is the desired one), runs, seconds (the Keystroke-Level "
          "Model's time) and events (the studio's log of each action).",
          kwargs_doc<SliderDesignerOptions>("Keywords"))
          .c_str());
  m.def(
      "generate_training_set",
      [](const std::shared_ptr<Domain>& d, const Vector& truth, py::object seed, py::object threads,
         py::kwargs kwargs) { return training_set(d, truth, seed, threads, kwargs); },
      "domain"_a, "truth"_a, py::kw_only(), "seed"_a = 1, "threads"_a = 0,
      doc("A training set drawn by rejection, as `ird generate --training`: (World, summary dict); a set that "
          "could not be drawn within max_attempts has summary[\"success\"] False.",
          kwargs_doc<TrainingSetOptions>("Keywords"))
          .c_str());
  m.def(
      "run_experiment",
      [](const PyWorld& training, const Vector& truth, py::object prior, py::object threads, py::kwargs kwargs) {
        return experiment(training, truth, prior, threads, kwargs);
      },
      "training"_a, "truth"_a, py::kw_only(), "prior"_a = py::none(), "threads"_a = 0,
      doc("The paper's study on one training set (`ird demo`): simulated designers, both posteriors, regret on "
          "random test environments. Returns the results file's dict (ird.experiment_result).",
          kwargs_doc<ExperimentConfig>("Keywords"))
          .c_str());
  m.def("analyze", &analyze, "path"_a, "factors"_a = py::none(),
        "The analysis of a study export (a CSV, or the JSON export when the name ends in .json), as `ird analyze`: "
        "the ird.analysis document as a dict. factors: the between-subject factor columns (default: all).");
  m.def("settings_fields", &settings_fields,
        "Every settings struct's fields: name, type, default, expected, doc, why (the field lists).");
  m.attr("__name__") = real_name;
}

}  // namespace ird::python

PYBIND11_MODULE(_ird, m) { ird::python::bind(m); }
