// The designer's storage: its tables (sessions, their proxies, their events) and the SQL that
// reads and writes them. Call every function inside Store::read or Store::transaction.
#pragma once

#include <string>
#include <vector>

#include "ird/studio/project.hpp"
#include "ird/studio/store.hpp"

namespace ird::studio {

class Studio;

/// The schema statements of the designer's tables.
std::vector<std::string> designer_schema();

/// A designer's session as stored, with its project.
struct SessionRow {
  std::string id;
  const Project* project = nullptr;
  std::vector<Vector> proxies;  ///< per training environment, in the project's order
  std::vector<int> runs;
  Vector joint;
  int joint_runs = 0;
};

/// Inserts a new session of `p` with every slider in the middle of the proxy space.
void insert_session(Store& s, const std::string& id, const Project& p);
/// The session `id`; HttpError 404 when unknown (or its project is not loaded).
SessionRow load_session(const Studio& studio, Store& s, const std::string& id);
/// Writes one slider's new value (environment e, or e < 0: the joint set).
void save_slider(Store& s, const SessionRow& session, int e, const Vector& w);
/// Writes every proxy and the joint weights back (after an import).
void save_proxies(Store& s, const SessionRow& session);
/// Counts a Run in environment e (e < 0: joint) with weights `w`, which become the panel's
/// proxy; returns the new run count.
int count_run(Store& s, const SessionRow& session, int e, const Vector& w);
/// An ird.posterior document's text as the store keeps it: zlib-compressed (level 6). A Combine's
/// posterior is about 1 MB of JSON, mostly its 10,000 draws; compressed it is a few times
/// smaller. Call outside the store's lock (it takes tens of milliseconds).
std::string pack_posterior(const std::string& posterior_text);
/// Keeps `packed` (from pack_posterior) as the session's posterior, replacing the last one: a
/// session keeps one posterior, whatever the number of Combines.
void save_posterior(Store& s, const std::string& id, const std::string& packed);
/// The session's posterior as ird.posterior JSON text, empty if none. Reads both the packed form
/// and the plain text older servers stored.
std::string load_posterior(Store& s, const std::string& id);
/// Logs an event: "slider" (feature, value), "run" (weights), "import". `environment` is a
/// name, or "" for the joint set / none.
void log_session_event(Store& s, const std::string& session, const std::string& type, const std::string& environment,
                       const std::string& feature, double value, const std::string& weights);

}  // namespace ird::studio
