// Stub of study mode (the skeleton's extension point); S2 replaces this file.
#include "ird/studio/study.hpp"

#include "ird/studio/server.hpp"

namespace ird::studio {

std::vector<std::string> study_schema() { return {}; }

void add_study_routes(httplib::Server&, Studio&) {}

}  // namespace ird::studio
