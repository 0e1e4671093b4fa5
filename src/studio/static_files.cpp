// The front end's files as the studio serves them: pages by route, files under web_dir, each
// read and gzip-compressed once per version, with cache headers.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <sstream>

#include "http.hpp"

namespace ird::studio {

namespace {

std::string mime_type(const std::filesystem::path& p) {
  static const std::map<std::string, std::string> types = {{".html", "text/html; charset=utf-8"},
                                                           {".js", "text/javascript; charset=utf-8"},
                                                           {".mjs", "text/javascript; charset=utf-8"},
                                                           {".css", "text/css; charset=utf-8"},
                                                           {".json", "application/json"},
                                                           {".svg", "image/svg+xml"},
                                                           {".png", "image/png"},
                                                           {".jpg", "image/jpeg"},
                                                           {".jpeg", "image/jpeg"},
                                                           {".ico", "image/x-icon"},
                                                           {".wasm", "application/wasm"},
                                                           {".map", "application/json"},
                                                           {".txt", "text/plain; charset=utf-8"},
                                                           {".woff2", "font/woff2"},
                                                           {".woff", "font/woff"},
                                                           {".glb", "model/gltf-binary"}};
  auto it = types.find(p.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

// A static file as served: its bytes, once gzip-compressed (level 9, done once per file
// version), and its validator.
struct StaticFile {
  std::string body, gzipped, etag;
  std::filesystem::file_time_type mtime;
};

}  // namespace

void add_static_routes(httplib::Server& http, const std::string& web_dir) {
  auto cache = std::make_shared<std::pair<std::mutex, std::map<std::string, std::shared_ptr<const StaticFile>>>>();
  http.Get(R"(/.*)", [web_dir, cache](const httplib::Request& req, httplib::Response& res) {
    const std::string& path = req.path;
    if (path.rfind("/api/", 0) == 0 || path == "/api") throw HttpError(404, "no route GET " + path.substr(0, 200));
    std::string rel;
    static const std::regex study(R"(/study/[A-Za-z0-9_-]{1,128}/?)");
    if (path == "/" || path == "/index.html")
      rel = "index.html";
    else if (path == "/admin" || path == "/admin/")
      rel = "admin.html";
    else if (std::regex_match(path, study))
      rel = "study.html";
    else {
      std::stringstream parts(path);
      std::string segment;
      while (std::getline(parts, segment, '/')) {
        if (segment.empty()) continue;
        if (segment == "." || segment == ".." || segment.find('\\') != std::string::npos ||
            segment.find('\0') != std::string::npos)
          throw HttpError(404, "no file " + path.substr(0, 200));
        rel += (rel.empty() ? "" : "/") + segment;
      }
    }
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path root = fs::weakly_canonical(web_dir, ec);
    const fs::path file = fs::weakly_canonical(root / rel, ec);
    const auto [end, _] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
    if (ec || rel.empty() || end != root.end() || !fs::is_regular_file(file, ec)) {
      if (rel == "index.html" && !fs::is_directory(root, ec)) {
        res.set_content(
            "<!doctype html><title>ird studio</title><p>The front end is not built: run "
            "<code>cd web &amp;&amp; npm ci &amp;&amp; npm run build</code> (or <code>make build</code>), "
            "or pass <code>--web DIR</code>. The JSON API is at <code>/api/projects</code>.",
            "text/html; charset=utf-8");
        return;
      }
      throw HttpError(404, "no file " + path.substr(0, 200));
    }
    // The file, read and compressed once per version (mtime).
    const auto mtime = fs::last_write_time(file, ec);
    std::shared_ptr<const StaticFile> f;
    {
      std::lock_guard<std::mutex> lock(cache->first);
      auto it = cache->second.find(file.string());
      if (it != cache->second.end() && it->second->mtime == mtime) f = it->second;
    }
    if (!f) {
      auto made = std::make_shared<StaticFile>();
      std::ifstream in(file, std::ios::binary);
      std::stringstream buffer;
      buffer << in.rdbuf();
      made->body = buffer.str();
      made->mtime = mtime;
      made->gzipped = made->body.size() > 1024 ? gzip(made->body, 9) : std::string();
      made->etag =
          "\"" + std::to_string(made->body.size()) + "-" + std::to_string(mtime.time_since_epoch().count()) + "\"";
      std::lock_guard<std::mutex> lock(cache->first);
      cache->second[file.string()] = made;
      f = made;
    }
    const bool hashed = rel.rfind("assets/", 0) == 0;
    res.set_header("Cache-Control", hashed ? "public, max-age=31536000, immutable" : "no-cache");
    res.set_header("ETag", f->etag);
    if (req.get_header_value("If-None-Match") == f->etag) {
      res.status = 304;
      return;
    }
    std::string type = mime_type(file);
    if (type == "image/svg+xml" || type == "application/json") type += "; charset=utf-8";
    if (!f->gzipped.empty() && client_accepts_gzip) {
      res.body = f->gzipped;
      res.set_header("Content-Encoding", "gzip");
    } else {
      res.body = f->body;
    }
    res.set_header("Vary", "Accept-Encoding");
    res.set_header("Content-Type", type);
  });
}

}  // namespace ird::studio
