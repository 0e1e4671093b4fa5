# ird_studio: the studio server as a library (projects, SQLite store, jobs, HTTP routes), linked
# by the `ird studio` command and the studio tests.
#
# cpp-httplib: Debian's package ships the declarations in /usr/include/httplib.h and the
# implementation in libcpp-httplib.so, built with OpenSSL, zlib and Brotli support. The header's
# class layouts depend on those CPPHTTPLIB_*_SUPPORT macros, so every file including it must
# see the same definitions as the library: take them from pkg-config (PkgConfig::HTTPLIB,
# PUBLIC) rather than use the header alone. The library carries its own OpenSSL/zlib/Brotli
# dependencies; the -dev packages it depends on provide the headers it includes.
# GLOBAL: the tests and the load benchmark talk to the server through httplib::Client.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(SQLite3 REQUIRED)

# Layers: storage (*_store.cpp: SQL and rows), services (designer_service.cpp,
# study_service.cpp), routes (*_routes.cpp) and the HTTP server (server.cpp, static_files.cpp, http.hpp: the
# only files that see httplib's server); project_tables.cpp builds each project's tables.
add_library(ird_studio
  project.cpp
  store.cpp
  jobs.cpp
  server.cpp
  static_files.cpp
  project_tables.cpp
  designer_store.cpp
  designer_service.cpp
  designer_routes.cpp
  study_store.cpp
  study_service.cpp
  study_export.cpp
  study_routes.cpp
  study_analysis.cpp
)
add_library(ird::studio ALIAS ird_studio)
set_target_properties(ird_studio PROPERTIES EXPORT_NAME studio
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
# Domain-free like core: the program registers the domain kinds its projects name. httplib is
# private (server.hpp does not include it); zlib: gzip of replies and static files.
find_package(ZLIB REQUIRED)
target_link_libraries(ird_studio PUBLIC ird_core
                      PRIVATE PkgConfig::HTTPLIB SQLite::SQLite3 ZLIB::ZLIB $<BUILD_INTERFACE:ird_warnings>)
