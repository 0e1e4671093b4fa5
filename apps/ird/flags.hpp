// Command-line flags from field lists (ird/core/settings.hpp): one option per field, named
// after its JSON path with '_' and '.' written '-' ("risk_averse.samples" is
// --risk-averse-samples), its help the field's doc, its default shown, and a check whose
// message is the JSON reader's ("--chains: expected an integer in [1, 1024], got 2000").
// CLI11 is the app's dependency only, so this archive lives here and not in the library.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <map>
#include <set>
#include <string>

#include "ird/core/settings.hpp"
#include "ird/io/settings_json.hpp"

namespace ird::cli {

/// "risk_averse.samples" -> "--risk-averse-samples".
inline std::string flag_name(const std::string& path) {
  std::string flag = "--" + path;
  for (char& c : flag)
    if (c == '_' || c == '.') c = '-';
  return flag;
}

/// Parses all of `s` as a number of type T (a leading '+' allowed); false otherwise.
template <typename T>
bool parse_whole(const std::string& s, T& x) {
  const char* begin = s.data() + (s.size() > 1 && s[0] == '+' ? 1 : 0);  // from_chars refuses '+'
  auto [end, ec] = std::from_chars(begin, s.data() + s.size(), x);
  return ec == std::errc() && end == s.data() + s.size();
}

/// Which fields of a struct become flags, and how.
struct FlagOptions {
  std::string prefix;                          ///< JSON path of the struct in the command's settings ("risk_averse.")
  std::set<std::string> skip;                  ///< paths the command handles itself
  std::set<std::string> only;                  ///< if not empty: just these paths
  std::map<std::string, std::string> aliases;  ///< path -> extra short name ("-n")
  bool override_help = false;                  ///< help says "replaces the file's value" instead of a default
};

/// Registers a flag per visited field on a CLI11 command.
class FlagArchive {
 public:
  FlagArchive(CLI::App* app, FlagOptions options) : app_(app), o_(std::move(options)) {}

  template <class T>
  void Visit(const Field<T>& f) {
    const std::string path = o_.prefix + f.name;
    if (o_.skip.count(path) || (!o_.only.empty() && !o_.only.count(path))) return;
    const std::string flag = flag_name(path);
    const std::string names = o_.aliases.count(path) ? o_.aliases.at(path) + "," + flag : flag;
    constexpr FieldType type = Field<T>::type();
    std::string help = f.summary;
    if (o_.override_help) help = "Replaces the file's " + path + ": " + help;
    CLI::Option* option = nullptr;
    if constexpr (type == FieldType::kBoolean) {
      option = app_->add_flag(names + ",!--no-" + flag.substr(2), *f.value, help);
    } else if constexpr (type == FieldType::kChoice) {
      T* value = f.value;
      auto options = f.options;
      option = app_->add_option_function<std::string>(
                       names,
                       [value, options](const std::string& s) {
                         for (const auto& [name, v] : options)
                           if (s == name) *value = v;
                       },
                       help + " (" + f.expected() + ")")
                   ->check(validator(f));
      if (!o_.override_help) option->default_str(f.name_of(*f.value));
      return;
    } else if constexpr (type == FieldType::kString) {
      option = app_->add_option(names, *f.value, help);
    } else {
      option = app_->add_option(names, *f.value, help + " (" + f.expected() + ")")->check(validator(f));
    }
    if (!o_.override_help) option->capture_default_str();
  }

  template <class F>
  void Visit(const Section<F>& s) {
    FlagOptions sub = o_;
    sub.prefix += std::string(s.name) + ".";
    FlagArchive a(app_, std::move(sub));
    s.visit(&a);
  }

 private:
  // A check that parses the text as the field's type and applies its range; its message is the
  // JSON reader's. (CLI11's own Range lets NaN through and an unsigned option wraps "-1".)
  template <class T>
  static CLI::Validator validator(const Field<T>& f) {
    Field<T> copy = f;
    return CLI::Validator(
        [copy](std::string& s) -> std::string {
          bool ok = false;
          constexpr FieldType type = Field<T>::type();
          if constexpr (type == FieldType::kChoice) {
            for (const auto& o : copy.options) ok = ok || s == o.first;
          } else if constexpr (type == FieldType::kSeed) {
            std::uint64_t x = 0;
            ok = parse_whole(s, x);
          } else if constexpr (type == FieldType::kInteger) {
            long long x = 0;
            ok = parse_whole(s, x) && copy.limits.contains(static_cast<double>(x));
          } else {
            double x = 0;
            ok = parse_whole(s, x) && copy.limits.contains(x);
          }
          return ok ? "" : "expected " + copy.expected() + ", got " + s;
        },
        "");
  }

  CLI::App* app_;
  FlagOptions o_;
};

/// A flag for every field of `s` (see FlagOptions), which the flags write into as CLI11 parses.
template <class T>
void add_flags(CLI::App& app, T& s, FlagOptions options = {}) {
  FlagArchive a(&app, std::move(options));
  s.Serialize(&a);
}

/// Copies into `target` the fields among `paths` whose flags were given on `app` (registered
/// by add_flags on `flags` with only = paths), leaving the others as they are.
template <class T>
void apply_given_flags(const CLI::App& app, const T& flags, T& target, const std::set<std::string>& paths) {
  const json all = settings_json(flags);
  json given = json::object();
  for (const std::string& path : paths) {
    if (!app.count(flag_name(path))) continue;
    const json* from = &all;
    json* to = &given;
    std::size_t start = 0;
    for (std::size_t dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1) {
      from = &from->at(path.substr(start, dot - start));
      to = &(*to)[path.substr(start, dot - start)];
    }
    (*to)[path.substr(start)] = from->at(path.substr(start));
  }
  ObjectReader r(given, "command line");
  read_fields(r, target);
}

}  // namespace ird::cli
