// `ird defaults`: every settings struct's field list (name, type, default, range, doc, why) as
// JSON, or as the Markdown tables of docs/defaults.md (`--markdown`; a CTest test fails when the
// two differ).
#include "defaults_command.hpp"

#include <cctype>
#include <cmath>
#include <iostream>
#include <memory>

#include "ird/core/settings.hpp"
#include "settings_catalog.hpp"

namespace ird::cli {

namespace {

std::string cell(std::string text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string markdown() {
  std::string md;
  for (const SettingsEntry& e : settings_catalog()) {
    md += "## " + e.name + "\n\n`" + e.header + "`; " + e.used + ".\n\n";
    md += "| field | default | allowed | what | why |\n| --- | --- | --- | --- | --- |\n";
    for (const FieldInfo& f : e.describe(false)) {
      if (!f.nested_type.empty()) {
        std::string anchor;
        for (char c : f.nested_type) anchor += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        md += "| `" + f.name + "` | " + f.nested_type + " | see [" + f.nested_type + "](#" + anchor + ") | " +
              cell(f.doc) + " | |\n";
        continue;
      }
      md += "| `" + f.name + "` | " + cell(f.default_value.dump()) + " | " + cell(f.expected) + " | " + cell(f.doc) +
            " | " + cell(f.why) + " |\n";
    }
    md += "\n";
  }
  return md;
}

json fields_json() {
  json all = json::object();
  for (const SettingsEntry& e : settings_catalog()) {
    json fields = json::array();
    for (const FieldInfo& f : e.describe(true)) {
      json j = {
          {"name", f.name}, {"type", field_type_name(f.type)}, {"default", f.default_value}, {"expected", f.expected}};
      if (f.type == FieldType::kInteger || f.type == FieldType::kNumber) {
        // Integer bounds as integers, so a reader compares like with like.
        auto bound = [&f](double x) {
          return f.type == FieldType::kInteger ? json(static_cast<long long>(x)) : json(x);
        };
        if (std::isfinite(f.range.lo)) j[f.range.lo_open ? "above" : "minimum"] = bound(f.range.lo);
        if (std::isfinite(f.range.hi)) j[f.range.hi_open ? "below" : "maximum"] = bound(f.range.hi);
      }
      if (!f.choices.empty()) j["choices"] = f.choices;
      j["doc"] = f.doc;
      j["why"] = f.why;
      fields.push_back(std::move(j));
    }
    all[e.name] = {{"header", e.header}, {"used", e.used}, {"fields", std::move(fields)}};
  }
  return all;
}

}  // namespace

Command add_defaults(CLI::App& app) {
  auto markdown_flag = std::make_shared<bool>(false);
  app.add_flag("--markdown", *markdown_flag, "The tables of docs/defaults.md instead of JSON");
  return [markdown_flag] {
    if (*markdown_flag)
      std::cout << markdown();
    else
      std::cout << fields_json().dump(1) << "\n";
    std::cout << std::flush;
    if (!std::cout) throw InputError("standard output: write failed");
  };
}

}  // namespace ird::cli
