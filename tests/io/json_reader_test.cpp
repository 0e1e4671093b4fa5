#include "ird/io/json_reader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace ird {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ObjectReader, NamesFileAndPath) {
  json j = json::parse(R"({"a": {"b": "x", "n": 1.5, "i": 3, "z": 1}})");
  ObjectReader top(j, "f.json");
  ObjectReader a(top.required("a"), top.path("a"));
  EXPECT_EQ(a.path("b"), "f.json: a.b");
  EXPECT_EQ(error_of([&] { a.number("b"); }), "f.json: a.b: expected a number, got \"x\"");
  EXPECT_EQ(error_of([&] { a.integer("n", 0, 10); }), "f.json: a.n: expected an integer, got 1.5");
  EXPECT_EQ(error_of([&] { a.integer("i", 5, 10); }), "f.json: a.i: expected an integer in [5, 10], got 3");
  EXPECT_EQ(error_of([&] { a.string("missing"); }), "f.json: a.missing: missing required field");
  a.number("n");
  a.integer("i", 0, 10);
  a.string("b");
  EXPECT_EQ(error_of([&] { a.finish(); }), "f.json: a.z: unknown field");
  EXPECT_EQ(error_of([] { ObjectReader(json::array(), "g.json"); }), "g.json: expected a JSON object, got array");
}

TEST(JsonInput, NonFiniteNumbersAndVectors) {
  json inf = json::array({INFINITY});
  EXPECT_NE(error_of([&] { require_number(inf[0], "w"); }).find("w: expected a finite number"), std::string::npos);
  EXPECT_EQ(error_of([] { require_vector(json::parse("[1, 2]"), "v", 3); }), "v: expected 3 numbers, got 2");
  std::vector<std::string> names{"a", "b"};
  EXPECT_EQ(error_of([&] { require_named_vector(json::parse(R"({"a": 1})"), "w", names); }), "w: b: missing required field");
  EXPECT_EQ(error_of([&] { require_named_vector(json::parse(R"({"a": 1, "b": 2, "c": 3})"), "w", names); }), "w: c: unknown field");
  Vector v = require_named_vector(json::parse(R"({"b": 2, "a": 1})"), "w", names);
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[1], 2);
  EXPECT_EQ(named_vector(v, names).dump(), R"({"a":1.0,"b":2.0})");
}

TEST(JsonFiles, MalformedAndMissingFilesAreNamed) {
  auto dir = std::filesystem::temp_directory_path() / "ird-json-test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.json") << "{\"a\": [1, 2";
  std::string e = error_of([&] { read_json_file((dir / "bad.json").string()); });
  EXPECT_NE(e.find("bad.json: malformed JSON at byte"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { read_json_file((dir / "none.json").string()); }).find("none.json: cannot open"), std::string::npos);
  std::ofstream(dir / "huge.json") << "{\"w\": 1e999}";
  e = error_of([&] { read_json_file((dir / "huge.json").string()); });
  EXPECT_NE(e.find("huge.json: "), std::string::npos) << e;
  EXPECT_NE(e.find("1e999"), std::string::npos) << e;
  // Writing replaces a file whole.
  write_json_file((dir / "out.json").string(), json{{"x", 1}});
  EXPECT_EQ(read_json_file((dir / "out.json").string())["x"], 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.json.tmp"));
}

TEST(JsonFiles, DuplicateKeysAreRejectedWithTheirPath) {
  auto dir = std::filesystem::temp_directory_path() / "ird-json-test";
  std::filesystem::create_directories(dir);
  auto error_in = [&](const std::string& text) {
    std::ofstream((dir / "dup.json").string()) << text;
    return error_of([&] { read_json_file((dir / "dup.json").string()); });
  };
  const std::string file = (dir / "dup.json").string();
  EXPECT_EQ(error_in(R"({"a": 1, "a": 2})"), file + ": a: duplicate key \"a\" (a key may appear only once in an object)");
  EXPECT_EQ(error_in(R"({"x": {"b": [1, {"c": 1, "d": 2, "c": 3}]}})").rfind(file + ": x.b[1].c: duplicate key \"c\"", 0), 0u);
  EXPECT_NE(error_in(R"({"e": [{"n": 1}, {"n": 1, "m": [1, 2], "m": 3}]})").find(": e[1].m: duplicate key \"m\""), std::string::npos);
  // The same key in different objects, or the same value twice, is fine.
  EXPECT_EQ(error_in(R"({"a": {"k": 1}, "b": {"k": 1}, "c": [{"k": 1}, {"k": 2}], "k": [1, 1]})"), "no error");
  EXPECT_EQ(read_json_file(file)["c"][1]["k"], 2);
  // Paths of too-large numbers are still found.
  EXPECT_NE(error_in(R"({"e": [{"n": 1}, {"n": [0, 1e999]}]})").find(": e[1].n[1]: expected a finite number, got 1e999"), std::string::npos);
}

TEST(JsonFiles, ADirectoryIsNamedAsSuch) {
  auto dir = std::filesystem::temp_directory_path() / "ird-json-test" / "folder.json";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(error_of([&] { read_json_file(dir.string()); }), dir.string() + ": is a directory, expected a JSON file");
}

}  // namespace
}  // namespace ird
