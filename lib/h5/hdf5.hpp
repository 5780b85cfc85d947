#pragma once
// taifun::io — the only place in TAIFUN that touches HDF5.
//
// A small HighFive-style RAII layer over the HDF5 C API (serial libhdf5 1.10+, HL for dimension
// scales and file images). Every handle is move-only and closes itself. HDF5's own error printing
// is silenced (once per thread); every failing call throws
//   taifun::Error(ErrorKind::Io, "<file>:<object path>", "<action> (<innermost HDF5 message>)")
// e.g. "out.h5:/q: cannot create dataset (name already exists)".
//
// Layout conventions (what the analysis tools and Python readers rely on):
//  * HDF5 (and numpy/xarray) is ROW-MAJOR: a dataset of dims [rows, cols] stores row 0 first.
//    Matrices cross the boundary as Eigen row-major (`RowMatrix`); a column-major Eigen matrix
//    passed to write_matrix() is converted (copied) by Eigen::Ref, never reinterpreted.
//  * Strings are FIXED-length, null-terminated (H5T_STR_NULLTERM, size = bytes + 1), ASCII when
//    all bytes are 7-bit, else UTF-8. Bytes that are not valid UTF-8 (e.g. a Latin-1 input file,
//    a command line with binary arguments) are stored as U+FFFD, so every string declared UTF-8
//    decodes. No variable-length or compound types are written (except
//    the DIMENSION_LIST/REFERENCE_LIST attributes that the HL dimension-scale API maintains).
//  * Every dataset write takes `units` and `long_name` (written as attributes). Text datasets
//    (write_text) carry only `long_name`: CF gives strings no units.
//  * Groups and the root record link and attribute creation order (tracked + indexed) so that
//    netCDF/xarray list variables in the order they were written.
//  * Files use the default (earliest) format bounds, so h5py, netCDF-4 (ncdump, netcdf4-python)
//    and h5netcdf all read them.
//
// Error kinds: ErrorKind::Io for HDF5/system failures and for file content that is not what
// was asked for (missing object, wrong type or rank); ErrorKind::Internal for API misuse (values
// that do not fill the dims, a row of the wrong length, an attribute over 64 KiB).
//
// Closing: File::close(), File::close_to_image() and AtomicOutput::commit() refuse (Error Io,
// "cannot close: N object(s) ... still open") while other handles into the file are alive, so
// that a closed file is always complete. Destructors never throw.
//
// Thread safety: every function here that calls HDF5 (closing and destructors included) holds
// one process-wide lock inside h5/hdf5.cpp, so that several threads may use HDF5 at once with
// the non-thread-safe libhdf5 of Debian; callers never lock. One handle (and the objects of one
// file) is still used by one thread at a time.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace taifun::io {

using Dims = std::vector<std::uint64_t>;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Bytes = std::vector<std::uint8_t>;

// Maximum extent of an unlimited dimension (equal to H5S_UNLIMITED).
inline constexpr std::uint64_t kUnlimited = ~std::uint64_t{0};
// Attributes must stay below this size (object-header message limit); larger text goes into a
// string dataset (Group::write_text).
inline constexpr std::size_t kMaxAttributeBytes = 64 * 1024 - 1024;

namespace detail {
struct FileContext;  // display name and resources shared by every handle of one file
using ContextPtr = std::shared_ptr<FileContext>;

enum class HandleKind { File, Group, Dataset, Dataspace, Datatype, Attribute, PropList };

// Owner of one HDF5 identifier (hid_t, a 64-bit integer); closes it with the matching H5?close.
class Handle {
 public:
  Handle() = default;
  Handle(std::int64_t id, HandleKind kind) noexcept : id_(id), kind_(kind) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), kind_(o.kind_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle() { reset(); }

  std::int64_t id() const noexcept { return id_; }
  bool valid() const noexcept { return id_ >= 0; }
  // Closes the identifier; returns false if HDF5 reported an error (the id is released anyway).
  bool reset() noexcept;

 private:
  std::int64_t id_ = -1;
  HandleKind kind_ = HandleKind::PropList;
};
}  // namespace detail

// ---------------------------------------------------------------------------------------------
class Dataspace {
 public:
  Dataspace() = default;
  static Dataspace scalar();
  static Dataspace simple(const Dims& dims);
  static Dataspace simple(const Dims& dims, const Dims& maxdims);  // kUnlimited allowed
  static Dataspace adopt(std::int64_t id);                         // takes ownership

  std::int64_t id() const noexcept { return h_.id(); }
  bool is_scalar() const;
  int rank() const;
  Dims dims() const;
  Dims maxdims() const;
  std::uint64_t num_elements() const;

 private:
  detail::Handle h_;
};

class Datatype {
 public:
  Datatype() = default;
  // Fixed-length, null-terminated string holding `bytes` characters (size bytes+1).
  static Datatype fixed_string(std::size_t bytes, bool utf8);
  static Datatype adopt(std::int64_t id);  // takes ownership

  std::int64_t id() const noexcept { return h_.id(); }

 private:
  detail::Handle h_;
};

class Attribute {
 public:
  Attribute() = default;
  const std::string& name() const noexcept { return name_; }
  std::int64_t id() const noexcept { return h_.id(); }
  Dataspace space() const;
  std::uint64_t num_elements() const;

  bool is_string() const;           // of a string type
  std::string read_string() const;  // fixed- or variable-length string, scalar or [1]
  double read_double() const;       // any numeric type, exactly one element
  std::int64_t read_int() const;    // integer type, exactly one element
  std::vector<double> read_doubles() const;
  std::vector<std::int64_t> read_ints() const;

 private:
  friend class Object;
  Attribute(detail::ContextPtr ctx, std::string where, std::string name, detail::Handle h)
      : ctx_(std::move(ctx)), where_(std::move(where)), name_(std::move(name)), h_(std::move(h)) {}
  [[noreturn]] void fail(std::string_view action) const;
  detail::ContextPtr ctx_;
  std::string where_;  // object path the attribute hangs on
  std::string name_;
  detail::Handle h_;
};

// ---------------------------------------------------------------------------------------------
// Something attributes hang on: a group (incl. the root of a file) or a dataset.
class Object {
 public:
  Object() = default;
  Object(Object&&) noexcept = default;
  Object& operator=(Object&&) noexcept = default;
  virtual ~Object() = default;

  std::int64_t id() const noexcept { return h_.id(); }
  bool valid() const noexcept { return h_.valid(); }
  const std::string& path() const noexcept { return path_; }  // absolute path in the file
  const std::string& file_name() const;                       // display name of the file
  std::string where() const;                                  // "<file>:<path>"
  void close();                                               // release the handle now

  // Attributes (an existing attribute of the same name is replaced).
  void set_string_attr(std::string_view name, std::string_view value) const;
  void set_double_attr(std::string_view name, double value) const;
  void set_int_attr(std::string_view name, std::int64_t value) const;
  void set_doubles_attr(std::string_view name, std::span<const double> values) const;
  void set_ints_attr(std::string_view name, std::span<const std::int64_t> values) const;

  bool has_attr(std::string_view name) const;
  std::vector<std::string> attr_names() const;
  Attribute open_attr(std::string_view name) const;
  std::string string_attr(std::string_view name) const { return open_attr(name).read_string(); }
  double double_attr(std::string_view name) const { return open_attr(name).read_double(); }
  std::int64_t int_attr(std::string_view name) const { return open_attr(name).read_int(); }
  std::vector<double> doubles_attr(std::string_view name) const {
    return open_attr(name).read_doubles();
  }
  std::vector<std::int64_t> ints_attr(std::string_view name) const {
    return open_attr(name).read_ints();
  }

 protected:
  Object(detail::ContextPtr ctx, std::string path, detail::Handle h)
      : ctx_(std::move(ctx)), path_(std::move(path)), h_(std::move(h)) {}
  [[noreturn]] void fail(std::string_view action) const;
  void write_attr(std::string_view name, std::int64_t file_type, std::int64_t mem_type,
                  const Dataspace& space, const void* data) const;
  std::string child_path(std::string_view name) const;

  detail::ContextPtr ctx_;
  std::string path_;
  detail::Handle h_;
};

class Dataset;
class AppendableDataset;

struct AppendOptions {
  std::uint64_t chunk_rows = 0;   // rows per chunk; 0 = automatic (about 64 KiB per chunk)
  std::uint64_t flush_rows = 64;  // K: buffered rows are written every K rows (and at close)
  int deflate = 0;                // 0 = none, 1..9 = gzip level (Error if the filter is missing)
  bool shuffle = false;           // byte-shuffle filter before deflate
  bool flush_file = true;  // H5Fflush after each block so a killed run leaves a readable file
  // Input error naming the field: flush_rows >= 1, deflate 0..9 (create_appendable calls it
  // first; a 0 was once made 1 and a negative level meant "none", silently).
  void validate() const;
};

enum class MemberKind { Group, Dataset, Other };
struct Member {
  std::string name;
  MemberKind kind;
};

class Group : public Object {
 public:
  Group() = default;

  Group create_group(std::string_view name) const;
  Group open_group(std::string_view name) const;
  Group require_group(std::string_view name) const;  // open, or create if missing
  bool exists(std::string_view path) const;          // relative "a/b" or absolute "/a/b"
  std::vector<Member> members() const;               // creation order when tracked, else by name
  Dataset open_dataset(std::string_view name) const;

  // 1-D datasets.
  Dataset write_vector(std::string_view name, std::span<const double> values,
                       std::string_view units, std::string_view long_name) const;
  Dataset write_vector(std::string_view name, std::span<const std::int64_t> values,
                       std::string_view units, std::string_view long_name) const;
  Dataset write_vector(std::string_view name, std::span<const std::int32_t> values,
                       std::string_view units, std::string_view long_name) const;
  // 2-D dataset [rows, cols] (row-major on disk); a column-major argument is converted.
  Dataset write_matrix(std::string_view name, const Eigen::Ref<const RowMatrix>& m,
                       std::string_view units, std::string_view long_name) const;
  // N-D dataset from a flat row-major (C order) buffer; values.size() must equal prod(dims).
  Dataset write_array(std::string_view name, std::span<const double> values, const Dims& dims,
                      std::string_view units, std::string_view long_name) const;
  Dataset write_array(std::string_view name, std::span<const std::int64_t> values, const Dims& dims,
                      std::string_view units, std::string_view long_name) const;
  // Large text (a raw input file, a JSON document): scalar fixed-length string dataset.
  Dataset write_text(std::string_view name, std::string_view text,
                     std::string_view long_name) const;
  // Index coordinate 0..n-1 (int64, units "1") made a dimension scale named `name`.
  Dataset create_index_scale(std::string_view name, std::uint64_t n,
                             std::string_view long_name) const;
  // Chunked dataset [unlimited, row_shape...] of doubles; row_shape {} gives a 1-D series.
  AppendableDataset create_appendable(std::string_view name, const Dims& row_shape,
                                      std::string_view units, std::string_view long_name,
                                      const AppendOptions& options = {}) const;

 protected:
  friend class File;
  using Object::Object;
  Dataset create_dataset(std::string_view name, std::int64_t file_type, const Dataspace& space,
                         std::int64_t dcpl) const;
  // The body of both write_array overloads: `count` values of memory type `mem_type` stored
  // as `file_type`, with units and long_name.
  Dataset write_numeric(std::string_view name, const void* values, std::size_t count,
                        std::int64_t file_type, std::int64_t mem_type, const Dims& dims,
                        std::string_view units, std::string_view long_name) const;
};

class Dataset : public Object {
 public:
  Dataset() = default;

  Dataspace space() const;
  Dims dims() const;
  int rank() const;
  std::uint64_t num_elements() const;

  std::vector<double> read_doubles() const;     // any numeric type, flat row-major
  std::vector<std::int64_t> read_ints() const;  // integer types, flat row-major
  RowMatrix read_matrix() const;                // rank 2 only
  // Rows [first, first + count) along the first dimension (e.g. a window of a time series),
  // flat row-major: count * (product of the other dims) values.
  std::vector<double> read_rows(std::uint64_t first, std::uint64_t count) const;
  std::string read_text() const;  // scalar (or 1-element) string dataset

  // Dimension scales (HL H5DS): make this 1-D dataset the coordinate of dimension `dim_name`
  // (use the dataset's own name so netCDF sees a coordinate variable), and attach a scale to
  // dimension `dim` of this dataset. Fixed dimensions must match the scale's length.
  void make_scale(std::string_view dim_name) const;
  bool is_scale() const;
  void attach_scale(const Dataset& scale, unsigned dim) const;

  // Raw write of a whole dataset / a hyperslab, used by AppendableDataset.
  void write_raw(std::int64_t mem_type, const void* data) const;

 private:
  friend class Group;
  friend class AppendableDataset;
  using Object::Object;
};

// Time-series dataset growing along its first (unlimited) dimension. Rows are buffered and
// written every AppendOptions::flush_rows rows, on flush(), on close() and in the destructor,
// so a run that stops early (exception, early return) still leaves every appended row on disk.
class AppendableDataset {
 public:
  AppendableDataset() = default;
  AppendableDataset(const AppendableDataset&) = delete;
  AppendableDataset& operator=(const AppendableDataset&) = delete;
  AppendableDataset(AppendableDataset&&) noexcept;
  AppendableDataset& operator=(AppendableDataset&&) noexcept;
  ~AppendableDataset();  // flushes; an error is reported on stderr (never thrown)

  // One row of row_size() values (n must equal row_size()).
  void append_row(const double* row, std::size_t n);
  void append_row(std::span<const double> row) { append_row(row.data(), row.size()); }
  // `nrows` rows, row-major: nrows * row_size() values.
  void append_rows(const double* rows, std::size_t nrows);
  void append(double value) { append_row(&value, 1); }  // for 1-D series

  void flush();  // write buffered rows now
  void close();  // flush and release the dataset (throws on error)

  std::uint64_t rows() const noexcept { return written_ + buffered_rows(); }
  std::uint64_t row_size() const noexcept { return row_size_; }
  const Dims& row_shape() const noexcept { return row_shape_; }
  bool valid() const noexcept { return ds_.valid(); }
  // The underlying dataset, e.g. to make it a scale or attach scales to it.
  const Dataset& dataset() const noexcept { return ds_; }

 private:
  friend class Group;
  std::uint64_t buffered_rows() const noexcept {
    return row_size_ ? buffer_.size() / row_size_ : 0;
  }
  Dataset ds_;
  Dims row_shape_;
  std::uint64_t row_size_ = 0;
  std::uint64_t written_ = 0;
  std::uint64_t flush_rows_ = 64;
  bool flush_file_ = true;
  std::vector<double> buffer_;
};

// ---------------------------------------------------------------------------------------------
// A file is its root group plus the file handle.
class File : public Group {
 public:
  File() = default;
  File(File&&) noexcept = default;
  File& operator=(File&&) noexcept = default;
  ~File() override = default;  // closes (an in-memory image is discarded)

  // Create (truncate) a file on disk. `display_name` (default: path) names it in errors.
  static File create(const std::string& path, const std::string& display_name = "");
  // Create a file that must not exist yet (O_CREAT|O_EXCL, so a planted file or symlink at
  // `path` is never opened); mode 0666 & ~umask, or 0600 when `private_file`. When the name is
  // taken, *name_taken is set and an empty File returned (nullptr: an Error instead).
  static File create_new(const std::string& path, const std::string& display_name,
                         bool private_file, bool* name_taken);
  // Opens an existing file read-only. Only a regular file is opened (a FIFO, device or socket is
  // refused without blocking: HDF5 reads by offset); with `follow` false a symbolic link is
  // refused too (cache entries, point files).
  static File open_read(const std::string& path, const std::string& display_name = "",
                        bool follow = true);
  static File open_rw(const std::string& path, const std::string& display_name = "");
  // In-memory file (core driver, no backing store); take its bytes with close_to_image().
  static File create_in_memory(const std::string& display_name = "<memory>",
                               std::size_t increment = 1 << 20);
  // Open a file image (e.g. bytes from close_to_image or stdin) read-only; takes the bytes.
  static File open_image(Bytes bytes, const std::string& display_name = "<memory>");

  bool in_memory() const noexcept;
  std::int64_t file_id() const noexcept { return fh_.id(); }
  // Number of groups/datasets/attributes/datatypes of this file still open (root excluded).
  std::size_t open_objects() const;

  void flush() const;
  // Close now. Throws if other handles into the file are still open (destroy them first), so
  // that "closed" always means "complete on disk".
  void close();
  // Close ignoring errors (a file being thrown away, e.g. after a failed write). Unlike a failed
  // close(), it leaves no identifier registered with HDF5: a file whose close failed would
  // otherwise be closed again by HDF5's clean-up at exit, which crashes (HDF5 1.10).
  void abandon() noexcept;
  // Device and inode of a file on disk (sec2 driver); false for in-memory files.
  bool disk_identity(std::uint64_t* dev, std::uint64_t* ino) const;
  // In-memory files only: close and return the complete image, taken when HDF5 releases its
  // buffer at the final close (superblock and EOF final), trimmed to the stored EOF.
  Bytes close_to_image();

 private:
  File(detail::ContextPtr ctx, detail::Handle file, detail::Handle root);
  void close_impl(bool check_open);
  detail::Handle fh_;
};

// True if `bytes` start with an HDF5 signature at offset 0, 512, 1024, ...
bool looks_like_hdf5(std::span<const std::uint8_t> bytes);

// HDF5 keeps up to 64 MiB of freed memory on its free lists from now on (H5set_free_list_limits;
// its default is 1 MiB in all), so that the metadata cache every file open callocs (~0.6 MB)
// comes back from the list. For the fuzz harnesses, which open a file per input: under ASan
// every fresh block was an mmap with its page faults, 60 % of their time. The tools keep HDF5's
// defaults.
void reuse_freed_memory();

}  // namespace taifun::io
