#include "ird/io/npz.hpp"

#include <zip.h>

#include <bit>
#include <cctype>
#include <cstring>
#include <limits>

#include "ird/core/common.hpp"

namespace ird {

static_assert(std::endian::native == std::endian::little, "the .npz reader and writer assume a little-endian host");

namespace {

// A timestamp inside the DOS range in every time zone (1980-01-02 UTC), so archives of the same
// arrays have the same bytes.
constexpr time_t kFixedMtime = 315619200;

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;

// The .npy v1.0 header of an array: magic, version, length, then the dict padded with spaces
// to a multiple of 64 bytes and ended by a newline, as NumPy writes it.
std::string npy_header(const char* descr, const std::vector<std::int64_t>& shape) {
  std::string dict =
      std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': " + shape_string(shape) + ", }";
  const std::size_t unpadded = kMagicSize + 4 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  std::string h(kMagic, kMagicSize);
  h.push_back('\x01');
  h.push_back('\x00');
  h.push_back(static_cast<char>(dict.size() & 0xff));
  h.push_back(static_cast<char>(dict.size() >> 8));
  return h + dict;
}

template <class T>
std::string npy_bytes(const char* descr, const T* values, const std::vector<std::int64_t>& shape) {
  std::int64_t n = 1;
  for (std::int64_t d : shape) n *= d;
  std::string out = npy_header(descr, shape);
  const std::size_t head = out.size();
  out.resize(head + static_cast<std::size_t>(n) * sizeof(T));
  if (n > 0) std::memcpy(out.data() + head, values, static_cast<std::size_t>(n) * sizeof(T));
  return out;
}

// Parser of the Python dict literal of a .npy header: {'descr': '<f8', 'fortran_order':
// False, 'shape': (3, 5), } with the keys in any order.
class DictParser {
 public:
  DictParser(std::string_view s, std::string where) : s_(s), where_(std::move(where)) {}
  NpyHeader parse() {
    NpyHeader h;
    bool descr = false, order = false, shape = false;
    expect('{');
    for (;;) {
      skip();
      if (peek() == '}') break;
      const std::string key = quoted();
      expect(':');
      if (key == "descr" && !descr) {
        h.descr = quoted();
        descr = true;
      } else if (key == "fortran_order" && !order) {
        h.fortran_order = boolean();
        order = true;
      } else if (key == "shape" && !shape) {
        h.shape = tuple();
        shape = true;
      } else {
        fail("unexpected key '" + key + "'");
      }
      skip();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      skip();
      if (peek() != '}') fail("expected ',' or '}'");
    }
    ++i_;
    skip();
    if (i_ != s_.size()) fail("text after the dict");
    if (!descr || !order || !shape) fail("expected the keys 'descr', 'fortran_order' and 'shape'");
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(where_ + ": bad .npy header (" + what + " at byte " + std::to_string(i_) + ")");
  }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  void expect(char c) {
    skip();
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  std::string quoted() {
    skip();
    const char q = peek();
    if (q != '\'' && q != '"') fail("expected a string");
    const std::size_t start = ++i_;
    while (i_ < s_.size() && s_[i_] != q) {
      if (s_[i_] == '\\') fail("escapes are not supported");
      ++i_;
    }
    if (i_ >= s_.size()) fail("unterminated string");
    return std::string(s_.substr(start, i_++ - start));
  }
  bool boolean() {
    skip();
    if (s_.substr(i_, 4) == "True") {
      i_ += 4;
      return true;
    }
    if (s_.substr(i_, 5) == "False") {
      i_ += 5;
      return false;
    }
    fail("expected True or False");
  }
  std::vector<std::int64_t> tuple() {
    std::vector<std::int64_t> dims;
    expect('(');
    for (;;) {
      skip();
      if (peek() == ')') break;
      if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("expected a dimension");
      std::int64_t d = 0;
      while (std::isdigit(static_cast<unsigned char>(peek()))) {
        if (d > (std::numeric_limits<std::int64_t>::max() - 9) / 10) fail("dimension too large");
        d = d * 10 + (s_[i_++] - '0');
      }
      dims.push_back(d);
      skip();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      if (peek() != ')') fail("expected ',' or ')'");
    }
    ++i_;
    if (dims.size() > 32) fail("more than 32 dimensions");
    return dims;
  }

  std::string_view s_;
  std::string where_;
  std::size_t i_ = 0;
};

std::string zip_message(zip_error_t* e) { return zip_error_strerror(e); }

}  // namespace

std::string shape_string(const std::vector<std::int64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

std::int64_t NpyHeader::count() const {
  std::int64_t n = 1;
  for (std::int64_t d : shape) n *= d;
  return n;
}

// ---------------------------------------------------------------------------------------------
void NpzWriter::add_raw(const std::string& name, std::string bytes) { members_.emplace_back(name, std::move(bytes)); }

void NpzWriter::add_array(const std::string& name, const double* values, const std::vector<std::int64_t>& shape) {
  members_.emplace_back(name, npy_bytes("<f8", values, shape));
}

void NpzWriter::add_array(const std::string& name, const std::int32_t* values, const std::vector<std::int64_t>& shape) {
  members_.emplace_back(name, npy_bytes("<i4", values, shape));
}

std::string NpzWriter::finish() const {
  // An archive in a growing memory buffer: libzip writes it there on zip_close.
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* buffer = zip_source_buffer_create(nullptr, 0, 0, &error);
  if (!buffer) throw SystemError("npz: cannot create a buffer: " + zip_message(&error));
  zip_t* za = zip_open_from_source(buffer, ZIP_TRUNCATE, &error);
  if (!za) {
    zip_source_free(buffer);
    throw SystemError("npz: cannot start an archive: " + zip_message(&error));
  }
  zip_source_keep(buffer);  // read after zip_close
  auto fail = [&](const std::string& what) {
    const std::string msg = "npz: " + what + ": " + zip_strerror(za);
    zip_discard(za);
    zip_source_free(buffer);
    throw SystemError(msg);
  };
  // Each member from its bytes (not copied by libzip: members_ outlives zip_close), stored.
  for (const auto& [name, bytes] : members_) {
    zip_source_t* s = zip_source_buffer(za, bytes.data(), bytes.size(), 0);
    if (!s) fail("cannot add " + name);
    const zip_int64_t i = zip_file_add(za, name.c_str(), s, ZIP_FL_ENC_UTF_8);
    if (i < 0) {
      zip_source_free(s);
      fail("cannot add " + name);
    }
    if (zip_set_file_compression(za, static_cast<zip_uint64_t>(i), ZIP_CM_STORE, 0) < 0 ||
        zip_file_set_mtime(za, static_cast<zip_uint64_t>(i), kFixedMtime, 0) < 0)
      fail("cannot set up " + name);
  }
  if (zip_close(za) < 0) fail("cannot write the archive");
  // The finished archive's bytes.
  std::string out;
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_source_open(buffer) < 0 || zip_source_stat(buffer, &st) < 0) {
    zip_source_free(buffer);
    throw SystemError("npz: cannot read the written archive");
  }
  out.resize(st.size);
  const zip_int64_t got = zip_source_read(buffer, out.data(), st.size);
  zip_source_close(buffer);
  zip_source_free(buffer);
  if (got < 0 || static_cast<zip_uint64_t>(got) != st.size) throw SystemError("npz: cannot read the written archive");
  return out;
}

// ---------------------------------------------------------------------------------------------
struct NpzReader::Member {
  std::string name;
  zip_file_t* file = nullptr;
  std::uint64_t size = 0;  ///< uncompressed bytes, as the archive says
  std::uint64_t read = 0;
  ~Member() {
    if (file) zip_fclose(file);
  }
};

NpzReader::NpzReader(std::string_view bytes, std::string where) : bytes_(bytes), where_(std::move(where)) {
  // libzip opens 0 bytes as an empty archive; an empty file is rather a mistake.
  if (bytes_.empty()) throw InputError(where_ + ": empty file, expected a .npz (zip) archive");
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* src = zip_source_buffer_create(bytes_.data(), bytes_.size(), 0, &error);
  if (!src) throw SystemError(where_ + ": cannot read: " + zip_message(&error));
  zip_t* za = zip_open_from_source(src, ZIP_RDONLY | ZIP_CHECKCONS, &error);
  if (!za) {
    const std::string msg = zip_message(&error);
    zip_error_fini(&error);
    zip_source_free(src);
    throw InputError(where_ + ": not a readable .npz (zip) archive: " + msg);
  }
  source_ = src;
  archive_ = za;
  const zip_int64_t n = zip_get_num_entries(za, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    const char* name = zip_get_name(za, static_cast<zip_uint64_t>(i), ZIP_FL_ENC_RAW);
    if (!name) throw InputError(where_ + ": member " + std::to_string(i) + " has no readable name");
    names_.emplace_back(name);
  }
}

NpzReader::~NpzReader() {
  if (archive_) zip_discard(static_cast<zip_t*>(archive_));  // frees the source too
}

bool NpzReader::has(const std::string& name) const {
  return zip_name_locate(static_cast<zip_t*>(archive_), name.c_str(), ZIP_FL_ENC_RAW) >= 0;
}

std::unique_ptr<NpzReader::Member> NpzReader::open(const std::string& name) const {
  auto* za = static_cast<zip_t*>(archive_);
  const zip_int64_t i = zip_name_locate(za, name.c_str(), ZIP_FL_ENC_RAW);
  if (i < 0) throw InputError(where_ + ": " + name + ": missing member");
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat_index(za, static_cast<zip_uint64_t>(i), 0, &st) < 0 || !(st.valid & ZIP_STAT_SIZE) ||
      !(st.valid & ZIP_STAT_COMP_SIZE))
    throw InputError(where_ + ": " + name + ": cannot read its size: " + zip_strerror(za));
  // What a member can hold is bounded by the file: stored, its own bytes; deflated, at most
  // about 1032 times them. So a forged size cannot make the reader allocate much more than the
  // file (a "zip bomb").
  if (st.comp_size > bytes_.size() || st.size > st.comp_size * 1100 + 4096)
    throw InputError(where_ + ": " + name + ": claims " + std::to_string(st.size) +
                     " bytes, more than the file can hold");
  auto m = std::make_unique<Member>();
  m->name = name;
  m->size = st.size;
  m->file = zip_fopen_index(za, static_cast<zip_uint64_t>(i), 0);
  if (!m->file) throw InputError(where_ + ": " + name + ": cannot open: " + zip_strerror(za));
  return m;
}

void NpzReader::read_exactly(Member& m, void* out, std::uint64_t n) const {
  if (n > m.size - m.read)
    throw InputError(where_ + ": " + m.name + ": truncated: " + std::to_string(m.size) + " bytes, expected at least " +
                     std::to_string(m.read + n));
  auto* p = static_cast<char*>(out);
  std::uint64_t done = 0;
  while (done < n) {
    const zip_int64_t got = zip_fread(m.file, p + done, n - done);
    if (got < 0) throw InputError(where_ + ": " + m.name + ": cannot read: " + zip_file_strerror(m.file));
    if (got == 0)
      throw InputError(where_ + ": " + m.name + ": truncated after " + std::to_string(m.read + done) + " bytes");
    done += static_cast<std::uint64_t>(got);
  }
  m.read += n;
}

void NpzReader::finish_member(Member& m) const {
  if (m.read != m.size)
    throw InputError(where_ + ": " + m.name + ": " + std::to_string(m.size - m.read) +
                     " bytes after the data its header describes");
  // Reading past the end makes libzip check the member's CRC.
  char extra;
  const zip_int64_t got = zip_fread(m.file, &extra, 1);
  if (got < 0) throw InputError(where_ + ": " + m.name + ": " + zip_file_strerror(m.file));
  if (got > 0) throw InputError(where_ + ": " + m.name + ": longer than the archive says");
}

std::string NpzReader::raw(const std::string& name, std::uint64_t max_bytes) const {
  auto m = open(name);
  if (m->size > max_bytes)
    throw InputError(where_ + ": " + name + ": " + std::to_string(m->size) + " bytes, more than the " +
                     std::to_string(max_bytes) + " allowed");
  std::string out(m->size, '\0');
  read_exactly(*m, out.data(), m->size);
  finish_member(*m);
  return out;
}

NpyHeader NpzReader::read_header(Member& m) const {
  char pre[10];
  read_exactly(m, pre, 8);
  if (std::memcmp(pre, kMagic, kMagicSize) != 0) throw InputError(where_ + ": " + m.name + ": not a .npy array");
  const int major = static_cast<unsigned char>(pre[6]);
  std::uint64_t len = 0;
  if (major == 1) {
    read_exactly(m, pre + 8, 2);
    len = static_cast<unsigned char>(pre[8]) | static_cast<std::uint64_t>(static_cast<unsigned char>(pre[9])) << 8;
  } else if (major == 2 || major == 3) {
    unsigned char l[4];
    read_exactly(m, l, 4);
    len = l[0] | static_cast<std::uint64_t>(l[1]) << 8 | static_cast<std::uint64_t>(l[2]) << 16 |
          static_cast<std::uint64_t>(l[3]) << 24;
    if (len > 1 << 20)
      throw InputError(where_ + ": " + m.name + ": a .npy header of " + std::to_string(len) + " bytes");
  } else {
    throw InputError(where_ + ": " + m.name + ": .npy format version " + std::to_string(major) +
                     ", expected 1, 2 or 3");
  }
  std::string dict(len, '\0');
  read_exactly(m, dict.data(), len);
  return DictParser(dict, where_ + ": " + m.name).parse();
}

void NpzReader::check_shape(const std::string& name, const NpyHeader& h, const std::vector<std::int64_t>& shape,
                            const std::string& shape_note) const {
  if (h.fortran_order)
    throw InputError(where_ + ": " + name + ": Fortran order; expected C order (numpy.ascontiguousarray)");
  if (h.shape != shape)
    throw InputError(where_ + ": " + name + ": shape " + shape_string(h.shape) + ", expected " + shape_string(shape) +
                     " (" + shape_note + ")");
}

void NpzReader::read_doubles(const std::string& name, const std::vector<std::int64_t>& shape, double* out,
                             const std::string& shape_note) const {
  auto m = open(name);
  const NpyHeader h = read_header(*m);
  if (h.descr != "<f8") throw InputError(where_ + ": " + name + ": dtype '" + h.descr + "', expected '<f8' (float64)");
  check_shape(name, h, shape, shape_note);
  read_exactly(*m, out, static_cast<std::uint64_t>(h.count()) * sizeof(double));
  finish_member(*m);
}

void NpzReader::read_ints(const std::string& name, const std::vector<std::int64_t>& shape, std::int32_t* out,
                          const std::string& shape_note) const {
  auto m = open(name);
  const NpyHeader h = read_header(*m);
  if (h.descr != "<i4" && h.descr != "<i8")
    throw InputError(where_ + ": " + name + ": dtype '" + h.descr + "', expected '<i4' or '<i8' (int32, int64)");
  check_shape(name, h, shape, shape_note);
  const auto n = static_cast<std::uint64_t>(h.count());
  if (h.descr == "<i4") {
    read_exactly(*m, out, n * sizeof(std::int32_t));
  } else {
    // int64 (NumPy's default integer): read in blocks, each value within int32.
    std::int64_t block[4096];
    for (std::uint64_t done = 0; done < n;) {
      const std::uint64_t b = std::min<std::uint64_t>(n - done, 4096);
      read_exactly(*m, block, b * sizeof(std::int64_t));
      for (std::uint64_t i = 0; i < b; ++i) {
        if (block[i] < std::numeric_limits<std::int32_t>::min() || block[i] > std::numeric_limits<std::int32_t>::max())
          throw InputError(where_ + ": " + name + ": value " + std::to_string(block[i]) + " at index " +
                           std::to_string(done + i) + " is outside int32");
        out[done + i] = static_cast<std::int32_t>(block[i]);
      }
      done += b;
    }
  }
  finish_member(*m);
}

}  // namespace ird
