#include "app/output/hdf5_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace monovbi {

namespace {

// Debian's HDF5 is not built thread-safe, and a sweep writes its cases from several threads:
// every use of the library holds this lock.
std::mutex hdf5_mutex;

/// Rows per chunk of a column (65536 float64: 512 KiB, within the 1 MiB chunk cache of HDF5's
/// readers), the whole column when shorter: a longer chunk compresses a little better.
constexpr hsize_t kChunkRows = 65536;
/// Half the least number of entries in a node of a dataset's chunk index (a version-1 B-tree).
constexpr unsigned kChunkIndexK = 2;
/// zlib's level: 6 compresses these columns within a few per cent of 9, at half the time.
constexpr unsigned kDeflateLevel = 6;

/// The innermost message of HDF5's error stack (the cause, e.g. the system's error), or "".
std::string hdf5_cause() {
  std::string cause;
  // Already on an error's path: a walk that fails leaves the cause empty.
  (void)H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* error, void* data) -> herr_t {
        if (n == 0 && error->desc) *static_cast<std::string*>(data) = error->desc;
        return 0;
      },
      &cause);
  return cause;
}

/// The lock, and HDF5's printing of its error stack off (the errors are thrown, with their cause).
class Hdf5Session {
 public:
  Hdf5Session() : lock_(hdf5_mutex) {
    if (H5Eget_auto2(H5E_DEFAULT, &function_, &data_) < 0 || H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) < 0)
      throw std::runtime_error("cannot use the HDF5 library: H5Eget_auto2 or H5Eset_auto2 failed");
  }
  // Restoring the library's own printing cannot fail once it was read; a destructor reports nothing.
  ~Hdf5Session() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  Hdf5Session(const Hdf5Session&) = delete;
  Hdf5Session& operator=(const Hdf5Session&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

/// "cannot write FILE: STEP failed (WHAT): CAUSE".
class Failure {
 public:
  Failure(std::string verb, const std::filesystem::path& path) : verb_(std::move(verb)), file_(path.string()) {}
  [[noreturn]] void raise(const char* step, const std::string& what) const {
    const std::string cause = hdf5_cause();
    throw std::runtime_error(fmt::format("cannot {} {}: {} failed{}{}", verb_, file_, step,
                                         what.empty() ? "" : " (" + what + ")", cause.empty() ? "" : ": " + cause));
  }
  /// A herr_t: negative on failure.
  void check(herr_t status, const char* step, const std::string& what = {}) const {
    if (status < 0) raise(step, what);
  }

 private:
  std::string verb_, file_;
};

/// An HDF5 identifier, closed with its own function when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*closer)(hid_t), const Failure& failure, const char* step, const std::string& what = {})
      : id_(id), close_(closer) {
    if (id_ < 0) failure.raise(step, what);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);  // nothing to report from a destructor; a failed write was thrown already
  }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  /// Closes now, where the close's status matters (the file: its data are flushed).
  void close(const Failure& failure, const char* step) {
    const hid_t id = std::exchange(id_, H5I_INVALID_HID);
    failure.check(close_(id), step);
  }
  [[nodiscard]] hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// A variable-length UTF-8 string type (what h5py writes for a Python str; MATLAB's h5readatt
/// returns it as text).
Handle string_type(const Failure& failure) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, failure, "H5Tcopy");
  failure.check(H5Tset_size(type.get(), H5T_VARIABLE), "H5Tset_size");
  failure.check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset");
  return type;
}

void write_string_attribute(hid_t object, const std::string& name, const std::string& value, const Failure& failure,
                            const std::string& where) {
  const Handle type = string_type(failure);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, failure, "H5Screate", where + " " + name);
  const Handle attribute(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                         failure, "H5Acreate2", where + " " + name);
  const char* text = value.c_str();
  failure.check(H5Awrite(attribute.get(), type.get(), &text), "H5Awrite", where + " " + name);
}

void write_strings_attribute(hid_t object, const std::string& name, const std::vector<std::string>& values,
                             const Failure& failure, const std::string& where) {
  const Handle type = string_type(failure);
  const hsize_t count = values.size();
  const Handle space(H5Screate_simple(1, &count, nullptr), H5Sclose, failure, "H5Screate_simple", where + " " + name);
  const Handle attribute(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                         failure, "H5Acreate2", where + " " + name);
  std::vector<const char*> texts;
  for (const std::string& value : values) texts.push_back(value.c_str());
  if (!texts.empty()) failure.check(H5Awrite(attribute.get(), type.get(), texts.data()), "H5Awrite", where + " " + name);
}

void write_int_attribute(hid_t object, const std::string& name, int value, const Failure& failure,
                         const std::string& where) {
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, failure, "H5Screate", where + " " + name);
  const Handle attribute(H5Acreate2(object, name.c_str(), H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                         H5Aclose, failure, "H5Acreate2", where + " " + name);
  failure.check(H5Awrite(attribute.get(), H5T_NATIVE_INT, &value), "H5Awrite", where + " " + name);
}

void write_column(hid_t group, const std::string& where, const std::string& name, const std::vector<double>& values,
                  const std::string& units, const Failure& failure) {
  const std::string what = where + "/" + name;
  const hsize_t rows = values.size();
  const Handle space(H5Screate_simple(1, &rows, nullptr), H5Sclose, failure, "H5Screate_simple", what);
  const Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, failure, "H5Pcreate", what);
  // No modification times: the same run writes the same bytes.
  failure.check(H5Pset_obj_track_times(properties.get(), false), "H5Pset_obj_track_times", what);
  if (rows > 0) {  // a chunk may not exceed a fixed dataset's size: an empty column stays contiguous
    const hsize_t chunk = std::min(rows, kChunkRows);
    failure.check(H5Pset_chunk(properties.get(), 1, &chunk), "H5Pset_chunk", what);
    failure.check(H5Pset_shuffle(properties.get()), "H5Pset_shuffle", what);
    failure.check(H5Pset_deflate(properties.get(), kDeflateLevel), "H5Pset_deflate", what);
  }
  const Handle dataset(H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, properties.get(),
                                  H5P_DEFAULT),
                       H5Dclose, failure, "H5Dcreate2", what);
  if (rows > 0)
    failure.check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dwrite",
                  what);
  write_string_attribute(dataset.get(), "units", units, failure, what);
}

void write_table(hid_t file, const Hdf5Table& table, const Failure& failure) {
  const History& h = *table.table;
  // Creation order tracked, so that h5py lists the columns in the CSV file's order.
  const Handle properties(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, failure, "H5Pcreate", table.group);
  failure.check(H5Pset_link_creation_order(properties.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
                "H5Pset_link_creation_order", table.group);
  failure.check(H5Pset_obj_track_times(properties.get(), false), "H5Pset_obj_track_times", table.group);
  const Handle group(H5Gcreate2(file, table.group.c_str(), H5P_DEFAULT, properties.get(), H5P_DEFAULT), H5Gclose,
                     failure, "H5Gcreate2", table.group);
  write_strings_attribute(group.get(), "columns", h.columns, failure, table.group);
  const int bits = mantissa_bits_for(table.digits);
  write_int_attribute(group.get(), "mantissa_bits", bits, failure, table.group);
  std::vector<double> column(h.rows.size());
  for (std::size_t j = 0; j < h.columns.size(); ++j) {
    for (std::size_t i = 0; i < h.rows.size(); ++i) column[i] = rounded_to_mantissa_bits(h.rows[i].at(j), bits);
    write_column(group.get(), table.group, h.columns[j], column, h.units.at(j), failure);
  }
}

/// A string attribute of `object` read back (variable or fixed length), as text.
std::string read_string_attribute(hid_t object, const std::string& name, const Failure& failure,
                                  const std::string& where) {
  const std::string what = where + " " + name;
  const Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, failure, "H5Aopen", what);
  const Handle stored(H5Aget_type(attribute.get()), H5Tclose, failure, "H5Aget_type", what);
  const H5T_class_t kind = H5Tget_class(stored.get());
  if (kind == H5T_NO_CLASS) failure.raise("H5Tget_class", what);
  if (kind != H5T_STRING) failure.raise("reading a string", what + ": not a string");
  const htri_t variable = H5Tis_variable_str(stored.get());
  failure.check(variable, "H5Tis_variable_str", what);
  if (variable > 0) {
    const Handle type = string_type(failure);
    char* text = nullptr;
    failure.check(H5Aread(attribute.get(), type.get(), &text), "H5Aread", what);
    std::string value = text ? text : "";
    failure.check(H5free_memory(text), "H5free_memory", what);
    return value;
  }
  const std::size_t size = H5Tget_size(stored.get());
  if (size == 0) failure.raise("H5Tget_size", what);
  std::string value(size, '\0');
  failure.check(H5Aread(attribute.get(), stored.get(), value.data()), "H5Aread", what);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

std::vector<std::string> read_strings_attribute(hid_t object, const std::string& name, const Failure& failure,
                                                const std::string& where) {
  const std::string what = where + " " + name;
  const Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, failure, "H5Aopen", what);
  const Handle space(H5Aget_space(attribute.get()), H5Sclose, failure, "H5Aget_space", what);
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) failure.raise("H5Sget_simple_extent_npoints", what);
  const Handle type = string_type(failure);
  std::vector<char*> texts(static_cast<std::size_t>(count), nullptr);
  std::vector<std::string> values;
  if (count == 0) return values;
  failure.check(H5Aread(attribute.get(), type.get(), texts.data()), "H5Aread", what);
  herr_t freed = 0;
  for (char* text : texts) {
    values.emplace_back(text ? text : "");
    freed = std::min(freed, H5free_memory(text));  // every one freed before a failure is reported
  }
  failure.check(freed, "H5free_memory", what);
  return values;
}

}  // namespace

int mantissa_bits_for(int digits) {
  if (digits <= 0) return 52;
  return std::min(52, static_cast<int>(std::ceil(digits * std::log2(10.0))) + 1);
}

double rounded_to_mantissa_bits(double x, int bits) {
  x += 0.0;  // −0 as +0
  if (bits >= 52 || !std::isfinite(x)) return x;
  const int dropped = 52 - bits;
  const std::uint64_t pattern = std::bit_cast<std::uint64_t>(x), half = std::uint64_t{1} << (dropped - 1),
                      kept = ~((std::uint64_t{1} << dropped) - 1);
  // Round to nearest on the bit pattern: a carry into the exponent is the next power of two.
  const double rounded = std::bit_cast<double>((pattern + half) & kept);
  return std::isfinite(rounded) ? rounded : x;  // the largest doubles, kept rather than made inf
}

void write_hdf5_results(const std::filesystem::path& path, const std::vector<Hdf5Table>& tables,
                        const nlohmann::ordered_json& provenance) {
  const Hdf5Session session;
  const Failure failure("write", path);
  // The chunk index's B-tree nodes small (HDF5's default, 32, gives each column's one chunk
  // a 1.3 KiB node: more than a short run's compressed column); any HDF5 reader since 1.6 reads it.
  const Handle creation(H5Pcreate(H5P_FILE_CREATE), H5Pclose, failure, "H5Pcreate");
  failure.check(H5Pset_istore_k(creation.get(), kChunkIndexK), "H5Pset_istore_k");
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, creation.get(), H5P_DEFAULT), H5Fclose, failure, "H5Fcreate");
  if (provenance.is_object()) {
    for (const auto& [key, value] : provenance.items()) {
      if (value.is_string()) {
        write_string_attribute(file.get(), key, value.get<std::string>(), failure, "/");
      } else if (value.is_array() && std::all_of(value.begin(), value.end(), [](const auto& v) { return v.is_string(); })) {
        write_strings_attribute(file.get(), key, value.get<std::vector<std::string>>(), failure, "/");
      }
    }
    // The whole of it, the solver's and the bridge's settings too, as summary.json has it.
    write_string_attribute(file.get(), "provenance", provenance.dump(), failure, "/");
  }
  for (const Hdf5Table& table : tables) write_table(file.get(), table, failure);
  file.close(failure, "H5Fclose");
}

History read_hdf5_table(const std::filesystem::path& path, const std::string& group_name) {
  const Hdf5Session session;
  const Failure failure("read", path);
  const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, failure, "H5Fopen");
  const Handle group(H5Gopen2(file.get(), group_name.c_str(), H5P_DEFAULT), H5Gclose, failure, "H5Gopen2", group_name);
  History h;
  h.columns = read_strings_attribute(group.get(), "columns", failure, group_name);
  std::vector<std::vector<double>> columns;
  for (const std::string& name : h.columns) {
    const std::string what = group_name + "/" + name;
    const Handle dataset(H5Dopen2(group.get(), name.c_str(), H5P_DEFAULT), H5Dclose, failure, "H5Dopen2", what);
    const Handle space(H5Dget_space(dataset.get()), H5Sclose, failure, "H5Dget_space", what);
    const hssize_t rows = H5Sget_simple_extent_npoints(space.get());
    if (rows < 0) failure.raise("H5Sget_simple_extent_npoints", what);
    std::vector<double>& column = columns.emplace_back(static_cast<std::size_t>(rows));
    if (rows > 0)
      failure.check(H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, column.data()), "H5Dread",
                    what);
    if (column.size() != columns.front().size()) failure.raise("reading a column", what + ": not as long as the first");
    h.units.push_back(read_string_attribute(dataset.get(), "units", failure, what));
  }
  const std::size_t rows = columns.empty() ? 0 : columns.front().size();
  h.rows.assign(rows, std::vector<double>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j)
    for (std::size_t i = 0; i < rows; ++i) h.rows[i][j] = columns[j][i];
  return h;
}

std::map<std::string, std::string> read_hdf5_file_attributes(const std::filesystem::path& path) {
  const Hdf5Session session;
  const Failure failure("read", path);
  const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, failure, "H5Fopen");
  std::vector<std::string> names;
  failure.check(H5Aiterate2(
                    file.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
                    [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
                      static_cast<std::vector<std::string>*>(data)->emplace_back(name);
                      return 0;
                    },
                    &names),
                "H5Aiterate2", "/");
  std::map<std::string, std::string> attributes;
  for (const std::string& name : names) {
    const Handle attribute(H5Aopen(file.get(), name.c_str(), H5P_DEFAULT), H5Aclose, failure, "H5Aopen", name);
    const Handle space(H5Aget_space(attribute.get()), H5Sclose, failure, "H5Aget_space", name);
    const Handle type(H5Aget_type(attribute.get()), H5Tclose, failure, "H5Aget_type", name);
    const H5S_class_t shape = H5Sget_simple_extent_type(space.get());
    if (shape == H5S_NO_CLASS) failure.raise("H5Sget_simple_extent_type", name);
    const H5T_class_t kind = H5Tget_class(type.get());
    if (kind == H5T_NO_CLASS) failure.raise("H5Tget_class", name);
    if (kind == H5T_STRING && shape == H5S_SCALAR)
      attributes[name] = read_string_attribute(file.get(), name, failure, "/");
  }
  return attributes;
}

}  // namespace monovbi
