// NumPy's .npz archives (a zip of .npy arrays, what numpy.savez writes and numpy.load reads),
// through libzip: the binary proxy tables (docs/formats.md, "Binary proxy tables"). Only what
// ird stores: little-endian float64 and integer arrays in C order, and raw members (a JSON
// header).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ird {

/// An .npz archive being written: members in the order added, stored (not compressed), with a
/// fixed timestamp, so the same arrays give the same bytes.
class NpzWriter {
 public:
  /// A member holding `bytes` as they are (e.g. "header.json").
  void add_raw(const std::string& name, std::string bytes);
  /// A .npy member `name` ("proxies.npy"): float64, C order, `shape` (its product = values).
  void add_array(const std::string& name, const double* values, const std::vector<std::int64_t>& shape);
  /// A .npy member of int32 values.
  void add_array(const std::string& name, const std::int32_t* values, const std::vector<std::int64_t>& shape);
  /// The archive's bytes. Throws SystemError if libzip fails (out of memory).
  std::string finish() const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;
};

/// One .npy member's header.
struct NpyHeader {
  std::string descr;                ///< NumPy dtype string: "<f8", "<i4", "<i8", ...
  bool fortran_order = false;       ///< ird reads C order only
  std::vector<std::int64_t> shape;  ///< dimensions, outermost first
  std::int64_t count() const;       ///< product of the shape (1 for a scalar)
};

/// An .npz archive being read from bytes (a file read whole). Every error is an InputError
/// naming `where` (the file) and the member.
class NpzReader {
 public:
  /// Opens the archive; throws InputError when `bytes` is not a zip archive, or a damaged one.
  /// `bytes` must outlive the reader.
  NpzReader(std::string_view bytes, std::string where);
  ~NpzReader();
  NpzReader(const NpzReader&) = delete;
  NpzReader& operator=(const NpzReader&) = delete;

  /// Names of the members, in archive order.
  const std::vector<std::string>& names() const { return names_; }
  bool has(const std::string& name) const;
  /// A member's bytes, at most `max_bytes` (else InputError); its CRC is checked.
  std::string raw(const std::string& name, std::uint64_t max_bytes) const;
  /// Reads a float64 .npy member whose shape must equal `shape` into `out` (room for the
  /// shape's product). `shape_note` says in errors where the expected shape comes from.
  void read_doubles(const std::string& name, const std::vector<std::int64_t>& shape, double* out,
                    const std::string& shape_note) const;
  /// Reads an integer .npy member (int32 or int64, each value within int32) likewise.
  void read_ints(const std::string& name, const std::vector<std::int64_t>& shape, std::int32_t* out,
                 const std::string& shape_note) const;

 private:
  struct Member;
  std::unique_ptr<Member> open(const std::string& name) const;
  NpyHeader read_header(Member& m) const;
  void check_shape(const std::string& name, const NpyHeader& h, const std::vector<std::int64_t>& shape,
                   const std::string& shape_note) const;
  void read_exactly(Member& m, void* out, std::uint64_t n) const;
  void finish_member(Member& m) const;

  std::string_view bytes_;
  std::string where_;
  void* source_ = nullptr;   ///< zip_source_t*
  void* archive_ = nullptr;  ///< zip_t*
  std::vector<std::string> names_;
};

/// "(100, 5)": a shape as NumPy prints it.
std::string shape_string(const std::vector<std::int64_t>& shape);

}  // namespace ird
