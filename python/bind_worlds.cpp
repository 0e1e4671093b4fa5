// `import ird`: domains, plans, environments and worlds, proxy tables (bindings.hpp).
#include "bindings.hpp"

namespace ird::python {
namespace {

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
  auto [proxies, tables] = read_tables_file(path, *b.domain, b.set);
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
  t->fixed_reward.assign(static_cast<std::size_t>(n), 0.0);  // no domain: no fixed reward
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

}  // namespace

void bind_worlds(py::module_& m) {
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
            write_tables_file(path, *t.proxies, *t.tables);
          },
          "path"_a, "Writes the tables file as `ird tables -o path`: binary (.npz, NumPy reads it) or JSON.");

  m.def("build_tables", &make_tables, "envs"_a, py::kw_only(), "proxies"_a = 10000, "seed"_a = 1, "threads"_a = 0,
        "Plans M proxies in every environment, as `ird tables -m M --seed S`: proxies is M (drawn from the proxy "
        "space with `seed`) or an (M, k) array of given proxies. threads: 0 for all cores; the tables do not "
        "depend on it. Releases the GIL.");
  m.def("load_tables", &load_tables, "path"_a, "envs"_a,
        "Reads a tables file and checks it against the environments (names and fingerprints, in order).");
}

}  // namespace ird::python
