// Binary proxy tables (.npz): the round trip against the JSON tables, and every kind of bad
// archive ending in an InputError that names the file, the member and what is wrong.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "ird/io/npz.hpp"
#include "ird/io/world_file.hpp"
#include "ird/tables/proxy_table.hpp"
#include "ird/tables/table_cache.hpp"

namespace ird {
namespace {

const World& train5() {
  static const World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
  return w;
}

struct Built {
  ProxySamples proxies;
  std::vector<ProxyTable> tables;
};
const Built& built() {
  static const Built b = [] {
    Built x;
    x.proxies = sample_proxies(train5().domain->proxy_space(), 300, 7);
    x.tables = build_tables(train5().environments, x.proxies, {1, false});
    return x;
  }();
  return b;
}

// The parts of an archive, to be changed one at a time and written again.
struct Parts {
  json header;
  FeatureMatrix proxies;
  std::vector<std::int32_t> assignment;  // environments × M
  std::vector<FeatureMatrix> features;
  std::vector<std::pair<std::string, std::string>> extra;  // raw members
  std::string bytes() const {
    NpzWriter w;
    w.add_raw("header.json", header.dump());
    w.add_array("proxies.npy", proxies.data(), {proxies.rows(), proxies.cols()});
    const auto e = static_cast<std::int64_t>(features.size());
    w.add_array("assignment.npy", assignment.data(), {e, static_cast<std::int64_t>(assignment.size()) / e});
    for (std::size_t i = 0; i < features.size(); ++i)
      w.add_array("features_" + std::to_string(i) + ".npy", features[i].data(),
                  {features[i].rows(), features[i].cols()});
    for (const auto& [name, b] : extra) w.add_raw(name, b);
    return w.finish();
  }
};

// The parts of the archive ird writes, read back with the reader's own members.
Parts parts_of_written() {
  const std::string bytes = tables_npz(built().proxies, built().tables);
  NpzReader z(bytes, "t.npz");
  Parts p;
  p.header = json::parse(z.raw("header.json", 1 << 24));
  const int m = built().proxies.size(), k = 5;
  p.proxies.resize(m, k);
  z.read_doubles("proxies.npy", {m, k}, p.proxies.data(), "");
  p.assignment.resize(static_cast<std::size_t>(5 * m));
  z.read_ints("assignment.npy", {5, m}, p.assignment.data(), "");
  for (int e = 0; e < 5; ++e) {
    const auto d = static_cast<int>(built().tables[e].num_distinct());
    FeatureMatrix f(d, k);
    z.read_doubles("features_" + std::to_string(e) + ".npy", {d, k}, f.data(), "");
    p.features.push_back(f);
  }
  return p;
}

auto load(const std::string& bytes) {
  return parse_tables_npz(bytes, "t.npz", *train5().domain, train5().environments);
}

// Loading `bytes` fails with an InputError whose message holds every one of `parts`.
void expect_bad(const std::string& bytes, const std::vector<std::string>& parts) {
  try {
    load(bytes);
    ADD_FAILURE() << "accepted; expected an error with " << parts.front();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("t.npz", 0), 0u) << what;  // names the file first
    for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "\"" << p << "\" not in: " << what;
  }
}

TEST(TablesNpz, RoundTripEqualsTheJsonTables) {
  const Built& b = built();
  const std::string bytes = tables_npz(b.proxies, b.tables);
  auto [proxies, tables] = load(bytes);
  // Every field, as the JSON writer sees it: proxies, trajectories, features, counts, statuses.
  EXPECT_EQ(tables_json(proxies, tables), tables_json(b.proxies, b.tables));
  EXPECT_EQ(proxies.weights, b.proxies.weights);  // bit for bit, not to 17 digits
  for (std::size_t e = 0; e < tables.size(); ++e) EXPECT_EQ(tables[e].features, b.tables[e].features);
  // The same tables give the same bytes (fixed timestamps), and JSON tables the same archive.
  EXPECT_EQ(tables_npz(b.proxies, b.tables), bytes);
  auto [jp, jt] = parse_tables(tables_json(b.proxies, b.tables), "t.json", *train5().domain, train5().environments);
  EXPECT_EQ(tables_npz(jp, jt), bytes);
  // Smaller than the JSON (8 bytes a weight against about 20 characters; the trajectories are
  // JSON in both).
  EXPECT_LT(bytes.size(), tables_json(b.proxies, b.tables).dump(1).size());
}

TEST(TablesNpz, FilesAreChosenByExtension) {
  const Built& b = built();
  const auto dir = std::filesystem::temp_directory_path() / ("ird-npz-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string npz = (dir / "t.npz").string(), js = (dir / "t.json").string();
  write_tables_file(npz, b.proxies, b.tables);
  write_tables_file(js, b.proxies, b.tables);
  std::ifstream f(npz, std::ios::binary);
  char magic[4] = {};
  f.read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), std::string("PK\x03\x04", 4));  // a zip archive
  EXPECT_EQ(read_json_file(js), tables_json(b.proxies, b.tables));
  for (const std::string& path : {npz, js}) {
    auto [p, t] = read_tables_file(path, *train5().domain, train5().environments);
    EXPECT_EQ(tables_json(p, t), tables_json(b.proxies, b.tables)) << path;
  }
  std::filesystem::remove_all(dir);
}

TEST(TablesNpz, TheRebuiltPartsLoadLikeTheOriginal) {
  // The test's own writer of parts gives an archive the reader accepts: the cases below differ
  // from it only in what they change.
  auto [p, t] = load(parts_of_written().bytes());
  EXPECT_EQ(tables_json(p, t), tables_json(built().proxies, built().tables));
}

TEST(TablesNpz, DamagedArchivesAreRejected) {
  const std::string good = tables_npz(built().proxies, built().tables);
  expect_bad("", {"empty file"});
  expect_bad(good.substr(0, good.size() / 2), {"not a readable .npz"});
  expect_bad(good.substr(0, good.size() - 1), {"not a readable .npz"});
  expect_bad("{\"format\": \"ird.proxy_tables\"}", {"not a readable .npz"});
  // A flipped byte inside proxies.npy's data: its CRC no longer matches.
  std::string flipped = good;
  const std::size_t at = good.find("\x93NUMPY") + 128 + 8 * 100;
  ASSERT_LT(at, good.find("assignment.npy"));
  flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
  expect_bad(flipped, {"proxies.npy", "CRC"});
}

TEST(TablesNpz, HeaderErrorsNameTheField) {
  Parts p = parts_of_written();
  p.header["version"] = 2;
  expect_bad(p.bytes(), {"t.npz (header.json): version", "format version 2", "reads version 1"});
  p = parts_of_written();
  p.header["format"] = "ird.proxy_tables";
  expect_bad(p.bytes(), {"header.json): format", "ird.proxy_tables_npz"});
  p = parts_of_written();
  p.header["colour"] = "blue";
  expect_bad(p.bytes(), {"header.json): colour", "unknown field"});
  p = parts_of_written();
  p.header["tables"][2]["fingerprint"] = "0000000000000000";
  expect_bad(p.bytes(), {"tables[2].fingerprint", "rebuild the tables"});
  p = parts_of_written();
  p.header["tables"][1]["plan_status"]["optimal"] = 1;
  expect_bad(p.bytes(), {"tables[1].plan_status", "tally"});
  p = parts_of_written();
  p.header["tables"][3]["trajectories"][1]["fixed_reward"] = 0.5;
  expect_bad(p.bytes(), {"tables[3].trajectories[1].fixed_reward", "does not match"});
  p = parts_of_written();
  p.header["tables"][3]["trajectories"][1].erase("fixed_reward");
  expect_bad(p.bytes(), {"tables[3].trajectories[1].fixed_reward", "missing"});
  p = parts_of_written();
  p.header["tables"][0]["trajectories"][0]["trajectory"]["path"][0] = json::array({5, 5});
  expect_bad(p.bytes(), {"tables[0].trajectories[0].trajectory.path"});
  NpzWriter w;
  w.add_raw("header.json", "{\"format\": ");
  expect_bad(w.finish(), {"header.json", "not JSON"});
}

TEST(TablesNpz, ShapesThatDisagreeWithTheHeaderAreRejected) {
  Parts p = parts_of_written();
  p.header["proxies"] = 299;
  expect_bad(p.bytes(), {"proxies.npy", "shape (300, 5), expected (299, 5)", "from header.json"});
  p = parts_of_written();
  p.header["features"] = 4;
  expect_bad(p.bytes(), {"header.json): features", "expected 5"});
  p = parts_of_written();
  p.features[3].conservativeResize(p.features[3].rows() - 1, Eigen::NoChange);
  expect_bad(p.bytes(), {"features_3.npy", "expected (" + std::to_string(p.features[3].rows() + 1) + ", 5)",
                         "trajectories in tables[3]"});
  p = parts_of_written();
  p.assignment.resize(p.assignment.size() - 5);
  expect_bad(p.bytes(), {"assignment.npy", "shape (5, 299), expected (5, 300)"});
  p = parts_of_written();
  p.header["tables"].erase(4);
  expect_bad(p.bytes(), {"header.json): tables", "expected 5 tables"});
}

TEST(TablesNpz, ValuesThatAreNotAllowedAreRejected) {
  Parts p = parts_of_written();
  p.proxies(17, 3) = std::numeric_limits<double>::quiet_NaN();
  expect_bad(p.bytes(), {"proxies.npy[17, 3]", "nan is not finite"});
  p = parts_of_written();
  p.proxies(2, 0) = -std::numeric_limits<double>::infinity();
  expect_bad(p.bytes(), {"proxies.npy[2, 0]", "-inf is not finite"});
  p = parts_of_written();
  p.proxies(4, 1) = -1.5;
  expect_bad(p.bytes(), {"proxies.npy[4, 1]", "outside the proxy space"});
  p = parts_of_written();
  p.features[1](0, 2) = std::numeric_limits<double>::infinity();
  expect_bad(p.bytes(), {"features_1.npy[0, 2]", "inf is not finite"});
  p = parts_of_written();
  p.features[1](0, 2) += 0.5;
  expect_bad(p.bytes(), {"features_1.npy[0]", "does not match", "tables[1].trajectories[0]"});
  p = parts_of_written();
  p.assignment[2 * 300 + 9] = static_cast<std::int32_t>(built().tables[2].num_distinct());
  expect_bad(p.bytes(), {"assignment.npy[2, 9]", "not a trajectory index"});
  p = parts_of_written();
  p.assignment[7] = -1;
  expect_bad(p.bytes(), {"assignment.npy[0, 7]", "-1 is not a trajectory index"});
  // Every proxy of table 0 moved to trajectory 0: the others are nobody's optimum.
  p = parts_of_written();
  std::fill(p.assignment.begin(), p.assignment.begin() + 300, 0);
  expect_bad(p.bytes(), {"assignment.npy[0]", "no proxy has trajectory 1"});
}

TEST(TablesNpz, MembersMustBeExactlyIrds) {
  Parts p = parts_of_written();
  p.extra.emplace_back("notes.txt", "hello");
  expect_bad(p.bytes(), {"unexpected member \"notes.txt\""});
  p = parts_of_written();
  p.features.pop_back();  // features_4.npy missing (and the assignment's shape then says 4)
  p.assignment.resize(4 * 300);
  expect_bad(p.bytes(), {"assignment.npy", "expected (5, 300)"});
  NpzWriter w;
  w.add_raw("proxies.npy", "x");
  expect_bad(w.finish(), {"header.json: missing member"});
  // A member that is not a .npy array, and one of another dtype.
  p = parts_of_written();
  NpzWriter w2;
  w2.add_raw("header.json", p.header.dump());
  w2.add_raw("proxies.npy", "not an array");
  expect_bad(w2.finish(), {"proxies.npy", "not a .npy array"});
  NpzWriter w3;
  w3.add_raw("header.json", p.header.dump());
  std::vector<std::int32_t> ints(300 * 5, 0);
  w3.add_array("proxies.npy", ints.data(), {300, 5});
  expect_bad(w3.finish(), {"proxies.npy", "dtype '<i4', expected '<f8'"});
}

TEST(TablesNpz, NpyHeadersAreParsedStrictly) {
  // Headers as NumPy might write them, and broken ones, in place of proxies.npy's own.
  const Parts p = parts_of_written();
  auto with_header = [&](const std::string& dict, int major = 1) {
    std::string npy("\x93NUMPY", 6);
    npy.push_back(static_cast<char>(major));
    npy.push_back('\0');
    if (major == 1) {
      npy.push_back(static_cast<char>(dict.size() & 0xff));
      npy.push_back(static_cast<char>(dict.size() >> 8));
    } else {
      for (int i = 0; i < 4; ++i) npy.push_back(static_cast<char>((dict.size() >> (8 * i)) & 0xff));
    }
    npy += dict;
    npy.append(reinterpret_cast<const char*>(p.proxies.data()), sizeof(double) * 1500);
    NpzWriter w;
    w.add_raw("header.json", p.header.dump());
    w.add_raw("proxies.npy", npy);
    return w.finish();
  };
  // Accepted headers get as far as the next member (assignment.npy is missing here).
  for (const auto& [dict, major] : std::vector<std::pair<std::string, int>>{
           {"{'descr': '<f8', 'fortran_order': False, 'shape': (300, 5), }\n", 1},
           {"{\"shape\": (300,5), \"descr\": \"<f8\", \"fortran_order\": False}", 2},
           {"{'descr': '<f8', 'fortran_order': False, 'shape': (300, 5)}  \n", 3}})
    expect_bad(with_header(dict, major), {"assignment.npy: missing member"});
  expect_bad(with_header("{'descr': '<f8', 'fortran_order': True, 'shape': (300, 5), }"),
             {"proxies.npy", "Fortran order"});
  expect_bad(with_header("{'descr': '>f8', 'fortran_order': False, 'shape': (300, 5), }"),
             {"proxies.npy", "dtype '>f8'"});
  expect_bad(with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (300, 5, 1), }"),
             {"proxies.npy", "shape (300, 5, 1)"});
  expect_bad(with_header("{'descr': '<f8', 'fortran_order': False}"), {"proxies.npy", "bad .npy header"});
  expect_bad(with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (300, 5), 'x': 1}"),
             {"proxies.npy", "unexpected key 'x'"});
  expect_bad(with_header("{'descr': '<f8', 'fortran_order': Fals, 'shape': (300, 5)}"),
             {"proxies.npy", "expected True or False"});
  expect_bad(with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999, 5)}"),
             {"proxies.npy", "dimension too large"});
  expect_bad(with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (300, 5)}", 4),
             {"proxies.npy", ".npy format version 4"});
}

TEST(TablesNpz, TheCacheStoresBinaryTables) {
  const World& w = train5();
  const auto dir = (std::filesystem::temp_directory_path() / ("ird-npz-cache-" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  const ProxySamples& proxies = built().proxies;
  bool hit = true;
  auto first = cached_tables(*w.domain, w.environments, proxies, {1, false}, dir, &hit);
  EXPECT_FALSE(hit);
  const std::string file = dir + "/tables-" + table_cache_key(*w.domain, w.environments, proxies) + ".npz";
  ASSERT_TRUE(std::filesystem::exists(file));
  auto [p, t] = read_tables_file(file, *w.domain, w.environments);
  EXPECT_EQ(tables_json(p, t), tables_json(proxies, first));
  auto again = cached_tables(*w.domain, w.environments, proxies, {1, false}, dir, &hit);
  EXPECT_TRUE(hit);
  EXPECT_EQ(tables_json(proxies, again), tables_json(proxies, first));
  std::filesystem::remove_all(dir);
}

TEST(TablesNpz, TheCacheTurnsAnOlderJsonEntryIntoABinaryOne) {
  // The cache before the binary format kept tables-KEY.json: it is read (no planning), written
  // as tables-KEY.npz and removed.
  const World& w = train5();
  const auto dir = (std::filesystem::temp_directory_path() / ("ird-json-cache-" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const ProxySamples& proxies = built().proxies;
  const std::string stem = dir + "/tables-" + table_cache_key(*w.domain, w.environments, proxies);
  write_tables_file(stem + ".json", proxies, built().tables);
  bool hit = false;
  auto loaded = cached_tables(*w.domain, w.environments, proxies, {1, false}, dir, &hit);
  EXPECT_TRUE(hit);
  EXPECT_EQ(tables_json(proxies, loaded), tables_json(proxies, built().tables));
  EXPECT_TRUE(std::filesystem::exists(stem + ".npz"));
  EXPECT_FALSE(std::filesystem::exists(stem + ".json"));
  auto [p, t] = read_tables_file(stem + ".npz", *w.domain, w.environments);
  EXPECT_EQ(tables_json(p, t), tables_json(proxies, built().tables));
  // A damaged older entry is planned again, with a note, and the binary one written.
  std::filesystem::remove(stem + ".npz");
  std::ofstream(stem + ".json") << "{\"format\": \"ird.proxy_tables\"";
  testing::internal::CaptureStderr();
  auto rebuilt = cached_tables(*w.domain, w.environments, proxies, {1, false}, dir, &hit);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(hit);
  EXPECT_NE(err.find("rebuilding a cached table that did not load"), std::string::npos) << err;
  EXPECT_EQ(tables_json(proxies, rebuilt), tables_json(proxies, built().tables));
  EXPECT_TRUE(std::filesystem::exists(stem + ".npz"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ird
