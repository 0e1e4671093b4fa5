// The studio's HTTP layer, private to src/studio: cpp-httplib's server, reading request
// bodies and writing JSON replies, and the route tables of each module. Routes only parse a
// request, call a service (designer.hpp, study.hpp) and reply.
#pragma once

// ird's headers (Eigen) before httplib.h: httplib pulls in <resolv.h>, whose `_res` macro
// breaks Eigen's headers if they come after it.
#include "ird/studio/server.hpp"

#include <httplib.h>

namespace ird::studio {

struct Studio::Http {
  httplib::Server server;
  int listen_socket = -1;  ///< the bound socket, to raise httplib's listen backlog
};

/// The request body as a JSON object, by the library's strict parser (parse_json_text: the
/// byte of a syntax error, the JSON path of a repeated key or of a number too large for a
/// double): 400 otherwise, or when it is not an object. (Bodies over the bound never reach a
/// handler: 413.) `expected` says what the route takes, e.g. `{"project": id}`; an empty body
/// or one that is not an object is a 400 naming it.
json read_body(const httplib::Request& req, const std::string& expected);
/// Sends `j` with status `status` as compact application/json.
void send_json(httplib::Response& res, const json& j, int status = 200);
/// Sends JSON text already serialised.
void send_json_text(httplib::Response& res, std::string text, int status = 200);

/// gzip of `data` at `level` (1 fast .. 9 small); empty on failure.
std::string gzip(const std::string& data, int level);
/// Whether the request being answered on this worker thread accepts gzip (set by the server's
/// pre-routing handler, which takes Accept-Encoding away from httplib: server.cpp says why).
extern thread_local bool client_accepts_gzip;

/// Static front end (static_files.cpp): "/" index.html, "/admin" admin.html, "/study/<token>"
/// study.html, other paths files under web_dir. httplib hands over the path URL-decoded, so
/// "%2e%2e" arrives as "..": any "." or ".." segment is refused, and the resolved file must lie
/// inside web_dir. Vite's hashed bundles (/assets/name-HASH.js) never change: cached for a year,
/// immutable; pages and unhashed files are revalidated (ETag).
void add_static_routes(httplib::Server& http, const std::string& web_dir);

/// The designer's routes (projects, sessions, Run, Combine, jobs, export, import).
void add_designer_routes(httplib::Server& http, Studio& studio);
/// The study's routes (/api/admin/studies..., /api/study/{token}...).
void add_study_routes(httplib::Server& http, Studio& studio);

}  // namespace ird::studio
