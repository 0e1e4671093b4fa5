// The studio's services without HTTP: a Studio that never binds a port, its StudyService's
// stage machine (every action in the wrong stage is 409; the order of stages is the paper's),
// the replayed sliders, and its DesignerService's Run and Combine agreeing with the library.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "ird/io/world_file.hpp"
#include "ird/studies/combine.hpp"
#include "ird/studio/designer.hpp"
#include "ird/studio/server.hpp"
#include "ird/studio/study.hpp"
#include "study_fixture.hpp"

namespace ird::studio {
namespace {

namespace fs = std::filesystem;

// The study tests' small grid project, with three previews per Combine.
std::string small_project(const fs::path& dir) { return testing::write_project(dir, 3); }

// The small project (one preview) with `samples` draws per chain.
std::string project_with_samples(const fs::path& dir, int samples) {
  const std::string path = testing::write_project(dir, 1);
  json j = json::parse(std::ifstream(path));
  j["inference"]["sampler"]["samples"] = samples;
  std::ofstream(path) << j.dump();
  return path;
}

class Services : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ird-services-" + new_token().substr(0, 8));
    fs::create_directories(dir_);
    StudioOptions o;
    o.db = (dir_ / "s.db").string();
    o.projects = {small_project(dir_)};
    o.web_dir = dir_.string();
    o.admin_token = "x";
    o.quiet = true;
    o.build_tables_at_start = false;
    if (const char* c = std::getenv("IRD_CACHE_DIR")) o.cache_dir = c;
    studio_ = std::make_unique<Studio>(o);  // never bound: no HTTP at all
  }
  void TearDown() override {
    studio_.reset();
    fs::remove_all(dir_);
  }
  // The HTTP status an action throws (0 when it does not throw; 400 for InputError).
  template <typename F>
  static int status_of(F&& f) {
    try {
      f();
      return 0;
    } catch (const HttpError& e) {
      return e.status();
    } catch (const InputError&) {
      return 400;
    }
  }
  const Project& project() { return studio_->project("grid"); }
  fs::path dir_;
  std::unique_ptr<Studio> studio_;
};

TEST_F(Services, StageNamesReadBack) {
  for (Stage s : {Stage::kInstructions, Stage::kCondition, Stage::kQuestionnaire, Stage::kDone})
    EXPECT_EQ(parse_stage(stage_name(s), "s"), s);
  EXPECT_THROW(parse_stage("Done", "s"), InputError);
}

TEST_F(Services, TheStageMachineAllowsEachActionOnlyInItsStage) {
  StudyService& study = studio_->study();
  const Project& p = project();
  NewStudy ns;
  ns.title = "t";
  ns.project = "grid";
  ns.truth = p.default_weights();
  ns.truth[0] = -0.2;
  ns.order = StudyOrder::kCounterbalanced;
  ns.participants = 2;
  const json created = study.create(ns);
  ASSERT_EQ(created["participants"].size(), 2u);
  const std::string token = created["participants"][1]["link"].get<std::string>().substr(7);  // joint first
  EXPECT_EQ(study.state(token)["stage"], "instructions");

  SliderEvent ev{-1, 0, -0.3};
  StudyRun joint_run;  // environment -1: every environment
  const std::map<DesignMode, std::array<int, 6>> answers{{DesignMode::kIndependent, {1, 2, 3, 4, 5, 6}},
                                                         {DesignMode::kJoint, {7, 6, 5, 4, 3, 2}}};
  // Instructions: only start.
  EXPECT_EQ(status_of([&] { study.slider(token, ev); }), 409);
  EXPECT_EQ(status_of([&] { study.run(token, joint_run); }), 409);
  EXPECT_EQ(status_of([&] { study.questionnaire(token, answers); }), 409);
  EXPECT_EQ(study.start(token, false)["stage"], "condition");
  EXPECT_EQ(status_of([&] { study.start(token, false); }), 409);

  // Condition 1 (joint): sliders of the joint set only; the state replays them.
  EXPECT_EQ(study.state(token)["current"], "joint");
  EXPECT_EQ(status_of([&] { study.slider(token, SliderEvent{0, 0, -0.3}); }), 400);
  study.slider(token, ev);
  const json s1 = study.state(token);
  EXPECT_EQ(s1["proxy"][p.features()[0]], -0.3);
  const json run = study.run(token, joint_run);
  EXPECT_EQ(run["runs"], 1);
  EXPECT_EQ(run["plans"].size(), p.world.environments.size());
  for (const auto& plan : run["plans"]) EXPECT_FALSE(plan.contains("reward"));  // never a reward
  EXPECT_EQ(status_of([&] { study.questionnaire(token, answers); }), 409);
  Vector joint_proxy = p.default_weights();
  joint_proxy[0] = -0.3;
  EXPECT_EQ(status_of([&] { study.submit(token, {DesignMode::kIndependent, {joint_proxy}}); }), 409);
  EXPECT_EQ(study.submit(token, {DesignMode::kJoint, {joint_proxy}})["current"], "independent");

  // Condition 2 (independent): one proxy per environment.
  std::vector<Vector> proxies(p.world.environments.size(), p.default_weights());
  EXPECT_EQ(status_of([&] { study.submit(token, {DesignMode::kIndependent, {p.default_weights()}}); }), 400);
  EXPECT_EQ(study.submit(token, {DesignMode::kIndependent, proxies})["stage"], "questionnaire");

  // Questionnaire, then done: nothing else is allowed.
  EXPECT_EQ(status_of([&] { study.slider(token, ev); }), 409);
  EXPECT_EQ(study.questionnaire(token, answers)["stage"], "done");
  EXPECT_EQ(status_of([&] { study.questionnaire(token, answers); }), 409);
  EXPECT_EQ(status_of([&] { study.state("no-such-token"); }), 404);

  // The export: two rows per participant in creation order (this one is the second), each
  // participant's conditions in the order done, with the answers given.
  const StudyExport x = study.export_study(created["study"]);
  ASSERT_EQ(x.rows.size(), 4u);
  EXPECT_FALSE(x.rows[0].likert.has_value());  // the first participant never started
  EXPECT_EQ(x.rows[2].measures.condition, DesignMode::kJoint);
  ASSERT_TRUE(x.rows[2].likert.has_value());
  EXPECT_EQ((*x.rows[2].likert)[0], 7);
  EXPECT_EQ(x.rows[2].measures.runs_total, 1);
  EXPECT_EQ(x.rows[2].measures.slider_events, 1);
  EXPECT_EQ(x.rows[3].measures.condition, DesignMode::kIndependent);
}

TEST_F(Services, DesignerRunEqualsThePlannerAndCombineEqualsTheLibrarysPipeline) {
  DesignerService& d = studio_->designer();
  const Project& p = project();
  const std::string id = d.create_session("grid")["session"];
  d.slider(id, SliderEvent{1, 2, -0.4});
  const json state = d.session_state(id);
  const std::string env = p.world.environments[1]->name();
  EXPECT_EQ(state["proxies"][env][p.features()[2]], -0.4);
  // Run: the stored proxy, planned; the same path as the environment's own planner.
  const json run = d.run(id, 1, std::nullopt);
  Vector w = p.default_weights();
  w[2] = -0.4;
  EXPECT_EQ(run["plans"][0]["trajectory"], p.world.environments[1]->plan(w).trajectory->to_json());
  EXPECT_EQ(run["runs"], 1);

  // Combine: the job's posterior summary and mean equal a direct call of the pipeline.
  const std::string job = d.combine(id, DesignMode::kIndependent);
  EXPECT_EQ(status_of([&] { d.combine(id, DesignMode::kJoint); }), 409);  // one per session
  json status;
  for (int i = 0; i < 1200; ++i) {
    status = studio_->jobs().status(job);
    if (status["state"] == "done" || status["state"] == "failed") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(status["state"], "done") << status.dump();
  CombineSetup setup;
  setup.domain = &p.domain();
  setup.training = &p.world.environments;
  auto tables = studio_->tables(p);
  setup.tables = tables.get();
  setup.beta = p.inference.beta;
  setup.sampler = p.inference.sampler;
  setup.risk = p.inference.risk;
  const json exported = d.export_session(id);
  std::vector<Vector> proxies;
  const json s2 = d.session_state(id);
  for (const auto& name : p.environment_names()) proxies.push_back(p.weights(s2["proxies"][name], "p"));
  const Combined direct = combine_proxies(setup, proxies, DesignMode::kIndependent);
  const json& marginals = status["result"]["marginals"];
  for (int k = 0; k < p.domain().num_features(); ++k)
    EXPECT_DOUBLE_EQ(marginals[static_cast<std::size_t>(k)]["mean"].get<double>(), direct.mean[k]);
  EXPECT_EQ(exported["posterior"]["draws"].size(), static_cast<std::size_t>(direct.posterior.posterior.draws.rows()));
  // Every preview's plans (planned at once on the pool) equal the library's, planned one by one.
  const json& previews = status["result"]["previews"];
  ASSERT_EQ(previews.size(), p.previews.size());
  ASSERT_GE(p.previews.size(), 2u);
  for (std::size_t i = 0; i < p.previews.size(); ++i) {
    EXPECT_EQ(previews[i]["environment"], p.previews[i]->name());
    EXPECT_EQ(previews[i]["mean"]["trajectory"], direct.plan_mean(*p.previews[i]).trajectory->to_json()) << i;
    EXPECT_EQ(previews[i]["risk_averse"]["trajectory"], direct.plan_risk_averse(*p.previews[i]).trajectory->to_json())
        << i;
  }
}

// The soak's database grew about 1 MB per Combine (issue 15): each Combine there opened a new
// session, and every session keeps its last posterior (~1 MB of JSON) for export. A session keeps
// one posterior, whatever the number of Combines, and stores it compressed; a database of an
// older server, which kept the text, still exports.
TEST(DesignerStore, ASessionKeepsOneCompressedPosteriorSoManyCombinesLeaveTheDatabaseBounded) {
  const fs::path dir = fs::temp_directory_path() / ("ird-posteriors-" + new_token().substr(0, 8));
  fs::create_directories(dir);
  StudioOptions o;
  o.db = (dir / "s.db").string();
  o.projects = {project_with_samples(dir, 2500)};  // 2 × 2500 draws: about 500 KB of JSON
  o.web_dir = dir.string();
  o.admin_token = "x";
  o.quiet = true;
  o.build_tables_at_start = false;
  if (const char* c = std::getenv("IRD_CACHE_DIR")) o.cache_dir = c;
  {
    Studio studio(o);
    DesignerService& d = studio.designer();
    const std::string id = d.create_session("grid")["session"];
    // Combine (after moving a slider, so each posterior differs); the job's result.
    auto combine = [&](int i) {
      d.slider(id, SliderEvent{0, 2, -0.1 - 0.05 * i});
      const std::string job = d.combine(id, DesignMode::kIndependent);
      json status;
      for (int t = 0; t < 6000; ++t) {
        status = studio.jobs().status(job);
        if (status["state"] == "done" || status["state"] == "failed") break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      return status;
    };
    // The database file's size with every commit in it.
    auto db_bytes = [&] {
      EXPECT_TRUE(studio.store().checkpoint());
      return fs::file_size(o.db);
    };
    std::uintmax_t after_two = 0;
    std::string text;
    for (int i = 0; i < 8; ++i) {
      const json status = combine(i);
      ASSERT_EQ(status["state"], "done") << status.dump();
      // Export has the posterior of the last Combine.
      const json exported = d.export_session(id);
      ASSERT_EQ(exported["posterior"]["draws"].size(), 5000u);
      EXPECT_EQ(exported["posterior"]["mean"], status["result"]["posterior"]["mean"]) << "Combine " << i;
      text = exported["posterior"].dump();
      // SQLite writes a replaced value to new pages before it frees the old ones, so the file
      // holds two posteriors' pages from the second Combine on, then mostly reuses them.
      if (i == 1) after_two = db_bytes();
    }
    const std::uintmax_t after_eight = db_bytes();

    // Stored as one compressed BLOB, well under the text's size (measured: about a third).
    sqlite3* other = nullptr;
    ASSERT_EQ(sqlite3_open(o.db.c_str(), &other), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(other, "SELECT typeof(posterior), length(posterior) FROM sessions WHERE id = ?", -1,
                                 &st, nullptr),
              SQLITE_OK);
    sqlite3_bind_text(st, 1, id.c_str(), -1, SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "blob");
    const auto stored = static_cast<std::size_t>(sqlite3_column_int64(st, 1));
    RecordProperty("posterior_text_bytes", std::to_string(text.size()));
    RecordProperty("posterior_stored_bytes", std::to_string(stored));
    RecordProperty("database_bytes_after_2_and_8_combines",
                   std::to_string(after_two) + " " + std::to_string(after_eight));
    EXPECT_LT(stored, text.size() / 2) << "stored " << stored << " bytes of a " << text.size() << "-byte posterior";
    // Six more Combines add at most two posteriors' pages (posteriors differ in size, so freed
    // pages are not always enough for the next), not one per Combine.
    EXPECT_LE(after_eight, after_two + 2 * stored)
        << "after 2 Combines " << after_two << ", after 8 " << after_eight << ", a posterior " << stored;
    EXPECT_LT(after_eight, 3 * text.size()) << after_eight;
    sqlite3_finalize(st);

    // An older server's database kept the text: it still exports.
    json older = json::parse(text);
    older["beta"] = 7;  // so the export is seen to come from this row
    ASSERT_EQ(sqlite3_prepare_v2(other, "UPDATE sessions SET posterior = ? WHERE id = ?", -1, &st, nullptr), SQLITE_OK);
    const std::string older_text = older.dump();
    sqlite3_bind_text(st, 1, older_text.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, id.c_str(), -1, SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_finalize(st);
    sqlite3_close(other);
    EXPECT_EQ(d.export_session(id)["posterior"], older);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ird::studio
