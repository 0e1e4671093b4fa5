#include "ird/io/json_reader.hpp"
#include "ird/io/text_file.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <unistd.h>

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
  EXPECT_EQ(error_of([&] { require_named_vector(json::parse(R"({"a": 1})"), "w", names); }),
            "w: b: missing required field");
  EXPECT_EQ(error_of([&] { require_named_vector(json::parse(R"({"a": 1, "b": 2, "c": 3})"), "w", names); }),
            "w: c: unknown field");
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
  EXPECT_NE(error_of([&] { read_json_file((dir / "none.json").string()); }).find("none.json: cannot open"),
            std::string::npos);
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
  EXPECT_EQ(error_in(R"({"a": 1, "a": 2})"),
            file + ": a: duplicate key \"a\" (a key may appear only once in an object)");
  EXPECT_EQ(
      error_in(R"({"x": {"b": [1, {"c": 1, "d": 2, "c": 3}]}})").rfind(file + ": x.b[1].c: duplicate key \"c\"", 0),
      0u);
  EXPECT_NE(error_in(R"({"e": [{"n": 1}, {"n": 1, "m": [1, 2], "m": 3}]})").find(": e[1].m: duplicate key \"m\""),
            std::string::npos);
  // The same key in different objects, or the same value twice, is fine.
  EXPECT_EQ(error_in(R"({"a": {"k": 1}, "b": {"k": 1}, "c": [{"k": 1}, {"k": 2}], "k": [1, 1]})"), "no error");
  EXPECT_EQ(read_json_file(file)["c"][1]["k"], 2);
  // Paths of too-large numbers are still found.
  EXPECT_NE(
      error_in(R"({"e": [{"n": 1}, {"n": [0, 1e999]}]})").find(": e[1].n[1]: expected a finite number, got 1e999"),
      std::string::npos);
}

TEST(JsonFiles, ADirectoryIsNamedAsSuch) {
  auto dir = std::filesystem::temp_directory_path() / "ird-json-test" / "folder.json";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(error_of([&] { read_json_file(dir.string()); }), dir.string() + ": is a directory, expected a JSON file");
}

// Issue 15, finding 2: inputs were slurped whole before parsing, so `-w /dev/zero` read
// without bound.
TEST(JsonFilesDeathTest, AnEndlessDeviceFailsAtItsFirstByte) {
  // In a child killed after 20 s, so a regression fails instead of filling memory.
  EXPECT_EXIT(
      {
        alarm(20);
        const std::string e = error_of([] { read_json_file("/dev/zero"); });
        std::exit(e.rfind("/dev/zero: malformed JSON at byte 1", 0) == 0 ? 0 : 3);
      },
      ::testing::ExitedWithCode(0), "");
}

// Writes `first`, then `chunk` `times` times (-1: until the reader closes the pipe), into a
// pipe from another thread; path() is the reader's end (/dev/fd/N), as a shell's <(...) gives.
struct PipeWriter {
  int fds[2];
  std::thread writer;
  PipeWriter(std::string first, std::string chunk, long times) {
    std::signal(SIGPIPE, SIG_IGN);
    EXPECT_EQ(pipe(fds), 0);
    writer = std::thread([this, first, chunk, times]() mutable {
      if (write(fds[1], first.data(), first.size()) < 0) times = 0;
      for (long i = 0; i != times; ++i)
        if (write(fds[1], chunk.data(), chunk.size()) < 0) break;
      close(fds[1]);
    });
  }
  std::string path() const { return "/dev/fd/" + std::to_string(fds[0]); }
  ~PipeWriter() {
    close(fds[0]);
    writer.join();
  }
};

TEST(JsonFiles, PipesAreParsedAsTheyAreReadUpToTheLimit) {
  {
    PipeWriter p(R"({"a": [1, 2, 3]})", "", 0);
    EXPECT_EQ(read_json_file(p.path())["a"][2], 3);
  }
  {
    PipeWriter endless("", std::string(4096, ' '), -1);  // whitespace forever
    EXPECT_EQ(error_of([&] { read_json_file(endless.path(), 1 << 20); }),
              endless.path() + ": more than 1048576 bytes (1 MiB), the most an input may have");
  }
  {
    PipeWriter trailing("{}", std::string(4096, ' '), 1000);  // complete, but more than the cap
    EXPECT_NE(error_of([&] { read_json_file(trailing.path(), 1 << 20); }).find("more than 1048576 bytes"),
              std::string::npos);
  }
}

// Text inputs (the CSV export `ird analyze` reads) have the same bounds; `ird analyze /dev/zero`
// read forever (issue 15, found by the fault-injection test).
TEST(TextFiles, DevicesPipesAndDirectoriesAreBounded) {
  EXPECT_EXIT(
      {
        alarm(20);
        const std::string e = error_of([] { read_text_file("/dev/zero", "a CSV file"); });
        std::exit(e == "/dev/zero: a NUL byte at byte 0, expected a CSV file (text)" ? 0 : 3);
      },
      ::testing::ExitedWithCode(0), "");
  {
    PipeWriter p("a,b\n1,2\n", "", 0);
    EXPECT_EQ(read_text_file(p.path(), "a CSV file"), "a,b\n1,2\n");
  }
  {
    PipeWriter endless("", std::string(4096, 'x'), -1);
    EXPECT_EQ(error_of([&] { read_text_file(endless.path(), "a CSV file", 1 << 20); }),
              endless.path() + ": more than 1048576 bytes, the most an input may have");
  }
  const auto dir = std::filesystem::temp_directory_path() / "ird-text-test";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(error_of([&] { read_text_file(dir.string(), "a CSV file"); }),
            dir.string() + ": is a directory, expected a CSV file");
  std::ofstream(dir / "big.csv") << std::string(2000, 'x');
  EXPECT_EQ(error_of([&] { read_text_file((dir / "big.csv").string(), "a CSV file", 1000); }),
            (dir / "big.csv").string() + ": more than 1000 bytes, the most an input may have");
  EXPECT_EQ(read_text_file((dir / "big.csv").string(), "a CSV file").size(), 2000u);
  std::ofstream(dir / "nul.csv", std::ios::binary) << std::string("a,b\n1,") << '\0' << "2\n";
  EXPECT_EQ(error_of([&] { read_text_file((dir / "nul.csv").string(), "a CSV file"); }),
            (dir / "nul.csv").string() + ": a NUL byte at byte 6, expected a CSV file (text)");
  EXPECT_NE(error_of([&] { read_text_file((dir / "missing.csv").string(), "a CSV file"); }).find("cannot open"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(JsonFiles, ARegularFileOverTheLimitIsRefusedBeforeReading) {
  auto file = std::filesystem::temp_directory_path() / "ird-json-test" / "big.json";
  std::filesystem::create_directories(file.parent_path());
  {
    std::ofstream out(file);
    out << "[" << std::string(2 << 20, ' ') << "1]";
  }
  const auto size = std::filesystem::file_size(file);
  EXPECT_EQ(error_of([&] { read_json_file(file.string(), 1 << 20); }),
            file.string() + ": is " + std::to_string(size) +
                " bytes, more than the 1048576 bytes (1 MiB) an input file may have");
  EXPECT_EQ(read_json_file(file.string(), 4 << 20)[0], 1);  // under a larger limit it parses
}

}  // namespace
}  // namespace ird
