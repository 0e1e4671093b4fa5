// `import ird`: posterior inference and posterior files (bindings.hpp).
#include "bindings.hpp"

namespace ird::python {
namespace {

// ---------------------------------------------------------------------------------------------
// Inference.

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

}  // namespace

void bind_inference(py::module_& m) {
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
}

}  // namespace ird::python
