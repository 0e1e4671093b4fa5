#include "designer_store.hpp"

#include <zlib.h>

#include <stdexcept>

#include "ird/studio/server.hpp"

namespace ird::studio {

std::vector<std::string> designer_schema() {
  return {
      // A designer's session: its token is its capability. `joint` is the joint slider set,
      // `posterior` the last Combine's (or an imported) ird.posterior document: a BLOB, the
      // document's text zlib-compressed (pack_posterior), or its plain text (older servers).
      "CREATE TABLE IF NOT EXISTS sessions (id TEXT PRIMARY KEY, project TEXT NOT NULL, created REAL NOT NULL, "
      "joint TEXT NOT NULL, joint_runs INTEGER NOT NULL DEFAULT 0, posterior TEXT)",
      // One proxy per (session, training environment), with its run count.
      "CREATE TABLE IF NOT EXISTS session_proxies (session TEXT NOT NULL REFERENCES sessions(id), "
      "environment TEXT NOT NULL, weights TEXT NOT NULL, runs INTEGER NOT NULL DEFAULT 0, "
      "PRIMARY KEY (session, environment))",
      // Every slider change, run and import, timestamped (seconds since the epoch).
      "CREATE TABLE IF NOT EXISTS session_events (id INTEGER PRIMARY KEY, session TEXT NOT NULL REFERENCES "
      "sessions(id), "
      "time REAL NOT NULL, type TEXT NOT NULL, environment TEXT, feature TEXT, value REAL, weights TEXT)",
      "CREATE INDEX IF NOT EXISTS session_events_by_session ON session_events(session, id)",
  };
}

namespace {

// Stored weights are JSON objects written by the server; a project whose features changed
// since falls back to the middle of the proxy space.
Vector stored_weights(const Project& p, const std::string& text) {
  try {
    return p.weights(json::parse(text), "stored weights");
  } catch (const std::exception&) {
    return p.default_weights();
  }
}

}  // namespace

void insert_session(Store& s, const std::string& id, const Project& p) {
  const std::string middle = p.weights_json(p.default_weights()).dump();
  s.query("INSERT INTO sessions (id, project, created, joint) VALUES (?, ?, ?, ?)")
      .bind_all(id, p.id, now_seconds(), middle)
      .run();
  for (const auto& e : p.world.environments)
    s.query("INSERT INTO session_proxies (session, environment, weights) VALUES (?, ?, ?)")
        .bind_all(id, e->name(), middle)
        .run();
}

SessionRow load_session(const Studio& studio, Store& store, const std::string& id) {
  Statement& st = store.query("SELECT project, joint, joint_runs FROM sessions WHERE id = ?");
  st.bind_all(id);
  if (!st.step()) throw HttpError(404, "session: no session \"" + id.substr(0, 200) + "\"");
  SessionRow s;
  s.id = id;
  s.project = &studio.project(st.text(0));  // 404 if the server runs without it
  s.joint = stored_weights(*s.project, st.text(1));
  s.joint_runs = static_cast<int>(st.integer(2));
  const int n = static_cast<int>(s.project->world.environments.size());
  s.proxies.assign(static_cast<std::size_t>(n), s.project->default_weights());
  s.runs.assign(static_cast<std::size_t>(n), 0);
  Statement& px = store.query("SELECT environment, weights, runs FROM session_proxies WHERE session = ?");
  px.bind_all(id);
  while (px.step()) {
    const int e = s.project->environment_index(px.text(0));
    if (e < 0) continue;
    s.proxies[static_cast<std::size_t>(e)] = stored_weights(*s.project, px.text(1));
    s.runs[static_cast<std::size_t>(e)] = static_cast<int>(px.integer(2));
  }
  return s;
}

void save_slider(Store& s, const SessionRow& session, int e, const Vector& w) {
  const Project& p = *session.project;
  if (e < 0)
    s.query("UPDATE sessions SET joint = ? WHERE id = ?").bind_all(p.weights_json(w).dump(), session.id).run();
  else
    s.query("UPDATE session_proxies SET weights = ? WHERE session = ? AND environment = ?")
        .bind_all(p.weights_json(w).dump(), session.id, p.world.environments[static_cast<std::size_t>(e)]->name())
        .run();
}

void save_proxies(Store& store, const SessionRow& s) {
  const Project& p = *s.project;
  for (std::size_t e = 0; e < s.proxies.size(); ++e)
    store
        .query(
            "INSERT INTO session_proxies (session, environment, weights, runs) VALUES (?, ?, ?, 0) "
            "ON CONFLICT (session, environment) DO UPDATE SET weights = excluded.weights")
        .bind_all(s.id, p.world.environments[e]->name(), p.weights_json(s.proxies[e]).dump())
        .run();
  store.query("UPDATE sessions SET joint = ? WHERE id = ?").bind_all(p.weights_json(s.joint).dump(), s.id).run();
}

int count_run(Store& s, const SessionRow& session, int e, const Vector& w) {
  const Project& p = *session.project;
  const std::string text = p.weights_json(w).dump();
  const std::string& id = session.id;
  if (e < 0) {
    s.query("UPDATE sessions SET joint = ?, joint_runs = joint_runs + 1 WHERE id = ?").bind_all(text, id).run();
    Statement& q = s.query("SELECT joint_runs FROM sessions WHERE id = ?");
    q.bind_all(id);
    return q.step() ? static_cast<int>(q.integer(0)) : 0;
  }
  const std::string& env = p.world.environments[static_cast<std::size_t>(e)]->name();
  s.query(
       "INSERT INTO session_proxies (session, environment, weights, runs) VALUES (?, ?, ?, 1) "
       "ON CONFLICT (session, environment) DO UPDATE SET weights = excluded.weights, runs = runs + 1")
      .bind_all(id, env, text)
      .run();
  Statement& q = s.query("SELECT runs FROM session_proxies WHERE session = ? AND environment = ?");
  q.bind_all(id, env);
  return q.step() ? static_cast<int>(q.integer(0)) : 0;
}

std::string pack_posterior(const std::string& text) {
  uLongf size = compressBound(static_cast<uLong>(text.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(text.data()),
                static_cast<uLong>(text.size()), 6) != Z_OK)
    throw std::runtime_error("store: cannot compress a posterior of " + std::to_string(text.size()) + " bytes");
  out.resize(size);
  return out;
}

void save_posterior(Store& s, const std::string& id, const std::string& packed) {
  s.query("UPDATE sessions SET posterior = ? WHERE id = ?").bind_blob(1, packed).bind(2, id).run();
}

namespace {

// The text of a packed posterior; a stored BLOB that is not zlib data is an internal error.
std::string unpack_posterior(const std::string& packed) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw std::runtime_error("store: cannot start zlib");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(packed.data()));
  z.avail_in = static_cast<uInt>(packed.size());
  std::string out;
  char chunk[1 << 16];
  int rc = Z_OK;
  // Inflate chunk by chunk until the stream ends.
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(chunk);
    z.avail_out = sizeof chunk;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(chunk, sizeof chunk - z.avail_out);
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END)
    throw std::runtime_error("store: a stored posterior is not zlib data (" + std::to_string(rc) + ")");
  return out;
}

}  // namespace

std::string load_posterior(Store& store, const std::string& id) {
  Statement& st = store.query("SELECT posterior FROM sessions WHERE id = ?");
  st.bind_all(id);
  if (!st.step() || st.is_null(0)) return "";
  return st.is_blob(0) ? unpack_posterior(st.blob(0)) : st.text(0);
}

void log_session_event(Store& store, const std::string& session, const std::string& type,
                       const std::string& environment, const std::string& feature, double value,
                       const std::string& weights) {
  Statement& st = store.query(
      "INSERT INTO session_events (session, time, type, environment, feature, value, weights) VALUES (?, ?, ?, ?, ?, "
      "?, ?)");
  st.bind_all(session, now_seconds(), type);
  if (environment.empty())
    st.bind_null(4);
  else
    st.bind(4, environment);
  if (feature.empty())
    st.bind_null(5), st.bind_null(6);
  else
    st.bind(5, feature), st.bind(6, value);
  if (weights.empty())
    st.bind_null(7);
  else
    st.bind(7, weights);
  st.run();
}

}  // namespace ird::studio
