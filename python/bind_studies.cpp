// `import ird`: posterior planning, regret, feasible sets, designers, training sets,
// experiments and the analysis (bindings.hpp).
#include "bindings.hpp"

namespace ird::python {
namespace {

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

}  // namespace

void bind_studies(py::module_& m) {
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
}

}  // namespace ird::python
