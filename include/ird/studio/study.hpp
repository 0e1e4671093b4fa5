// Study mode (owned by S2): measures, the study and participant routes. This is the skeleton's
// stub of the extension point; S2 replaces it.
#pragma once

// ird's headers (Eigen) before httplib.h, whose <resolv.h> defines a `_res` macro that breaks
// Eigen headers included after it.
#include "ird/studio/server.hpp"

#include <string>
#include <vector>

namespace ird::studio {

class Studio;

/// Schema statements of the study tables (idempotent: CREATE TABLE IF NOT EXISTS ...), run by
/// the Store when the Studio opens it, after the designer's.
std::vector<std::string> study_schema();

/// Registers the study routes (/api/admin/studies..., /api/study/...) on `http`. Admin routes
/// need no token check of their own: the Studio rejects /api/admin/* without the admin token
/// before routing.
void add_study_routes(httplib::Server& http, Studio& studio);

}  // namespace ird::studio
