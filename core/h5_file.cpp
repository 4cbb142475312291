#include "core/h5_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"

namespace fdem::core {
namespace {

// Set once the system refused a write (H5File::any_close_failed): from then on no file is
// closed, HDF5 would write metadata that points past what reached the disk; each keeps what
// its last successful flush wrote.
bool g_close_failed = false;

struct Silence {  // HDF5 prints its own error stack by default; we throw our own messages
  Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const Silence g_silence;

[[noreturn]] void h5fail(const std::string& file, const std::string& what) {
  // A write the system refused (no space left, file-size limit) leaves errno set: say why.
  const int e = errno;
  if (e == ENOSPC || e == EFBIG || e == EDQUOT || e == EIO) g_close_failed = true;
  throw RunError("HDF5 file " + file + ": " + what +
                 (e == ENOSPC || e == EFBIG || e == EDQUOT || e == EIO
                      ? std::string(" (") + std::strerror(e) + ")"
                      : std::string()));
}

std::string parent_of(const std::string& p) {
  const auto k = p.find_last_of('/');
  return k == 0 || k == std::string::npos ? "/" : p.substr(0, k);
}

template <typename T>
hid_t mem_type();
template <>
hid_t mem_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
hid_t mem_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
hid_t mem_type<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
hid_t mem_type<std::uint8_t>() {
  return H5T_NATIVE_UINT8;
}

template <typename T>
void write_impl(hid_t file, const std::string& fname, const std::string& path,
                std::span<const T> data, const std::vector<std::uint64_t>& dims) {
  std::vector<hsize_t> d(dims.begin(), dims.end());
  hsize_t n = 1;
  for (auto x : d) n *= x;
  if (n != data.size()) h5fail(fname, path + ": data size does not match the dimensions");
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file, path.c_str(), H5P_DEFAULT);
  const hid_t space = H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t ds =
      H5Dcreate2(file, path.c_str(), mem_type<T>(), space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  if (ds < 0) {
    H5Sclose(space);
    h5fail(fname, "cannot create dataset " + path);
  }
  if (n > 0 && H5Dwrite(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0) {
    H5Dclose(ds);
    H5Sclose(space);
    h5fail(fname, "cannot write dataset " + path);
  }
  errno = 0;
  const herr_t closed = H5Dclose(ds);  // small datasets reach the file here
  H5Sclose(space);
  if (closed < 0) h5fail(fname, "cannot write dataset " + path);
}

// The largest stored number read (a long double; fdem writes 1, 4 and 8 bytes).
constexpr std::size_t kMaxElementBytes = 16;

// The bytes of one chunk of a chunked dataset (0 otherwise), the overflow saturated: HDF5
// allocates a chunk's buffer to read it, so a damaged file declaring chunks of gigabytes
// (fuzz finding 8, docs/reliability.md) is refused like a damaged extent.
hsize_t chunk_bytes(hid_t ds) {
  const hid_t dcpl = H5Dget_create_plist(ds);
  if (dcpl < 0) return 0;
  hsize_t bytes = 0;
  if (H5Pget_layout(dcpl) == H5D_CHUNKED) {
    std::array<hsize_t, H5S_MAX_RANK> c{};
    const int rank = H5Pget_chunk(dcpl, H5S_MAX_RANK, c.data());
    const hid_t type = H5Dget_type(ds);
    bytes = type >= 0 ? std::max<hsize_t>(H5Tget_size(type), 8) : 8;
    if (type >= 0) H5Tclose(type);
    for (int k = 0; k < rank; ++k) {
      if (c[k] != 0 && bytes > std::numeric_limits<hsize_t>::max() / c[k]) {
        bytes = std::numeric_limits<hsize_t>::max();
        break;
      }
      bytes *= c[k];
    }
  }
  H5Pclose(dcpl);
  return bytes;
}

template <typename T>
std::vector<T> read_impl(hid_t file, const std::string& fname, const std::string& path,
                         std::vector<std::uint64_t>* dims) {
  const hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw InputError(fname + ": dataset " + path + " not found");
  const hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> d(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, d.data(), nullptr);
  // The extent a damaged file declares is checked before it sizes a buffer: no overflow of
  // the product, and not far more bytes than the file has (fdem writes no compressed
  // datasets; the margin leaves room for other tools' compression).
  hsize_t n = 1, file_bytes = 0;
  bool too_big = false;
  for (auto x : d) {
    too_big |= x != 0 && n > std::numeric_limits<hsize_t>::max() / sizeof(T) / x;
    n *= x;
  }
  H5Fget_filesize(file, &file_bytes);
  const hsize_t limit = 64 * file_bytes + (hsize_t{64} << 20);
  // HDF5 converts each stored element to T in buffers sized by the stored element: a damaged
  // datatype of gigabytes per number (fuzz finding 8) sized them past any memory.
  const hid_t type = H5Dget_type(ds);
  const std::size_t stored = type >= 0 ? H5Tget_size(type) : 0;
  if (type >= 0) H5Tclose(type);
  if (stored == 0 || stored > kMaxElementBytes) {
    H5Sclose(space);
    H5Dclose(ds);
    throw InputError(fname + ": dataset " + path + " stores elements of " + std::to_string(stored) +
                     " bytes; numbers of 1 to " + std::to_string(kMaxElementBytes) +
                     " bytes expected (a damaged file)");
  }
  if (too_big || n * sizeof(T) > limit || chunk_bytes(ds) > limit) {
    H5Sclose(space);
    H5Dclose(ds);
    throw InputError(fname + ": dataset " + path +
                     " declares more values than the file can hold (a damaged file)");
  }
  std::vector<T> out(n);
  if (n > 0 && H5Dread(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    H5Sclose(space);
    H5Dclose(ds);
    throw InputError(fname + ": cannot read dataset " + path);
  }
  H5Sclose(space);
  H5Dclose(ds);
  if (dims) dims->assign(d.begin(), d.end());
  return out;
}

hid_t open_object(hid_t file, const std::string& fname, const std::string& obj) {
  const hid_t o = H5Oopen(file, obj.c_str(), H5P_DEFAULT);
  if (o < 0) throw InputError(fname + ": object " + obj + " not found");
  return o;
}

}  // namespace

H5File::H5File(const std::string& path, Mode mode) : path_(path) {
  hid_t f = -1;
  if (mode == Mode::Create) {
    f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) h5fail(path, "cannot create the file (does the folder exist and is it writable?)");
  } else {
    f = H5Fopen(path.c_str(), mode == Mode::Read ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
    if (f < 0) throw InputError(path + ": cannot open as an HDF5 file");
  }
  id_ = f;
}

H5File::~H5File() {
  // Never throws (close() reports); after a refused write the file is left as it is.
  if (id_ >= 0 && !g_close_failed && H5Fclose(id_) < 0) g_close_failed = true;
}
H5File::H5File(H5File&& o) noexcept : id_(o.id_), path_(std::move(o.path_)) { o.id_ = -1; }
H5File& H5File::operator=(H5File&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && !g_close_failed && H5Fclose(id_) < 0) g_close_failed = true;
    id_ = o.id_;
    path_ = std::move(o.path_);
    o.id_ = -1;
  }
  return *this;
}

bool H5File::exists(const std::string& object) const {
  // Check every link on the way: H5Lexists fails on a missing intermediate group.
  std::string p;
  std::size_t start = 1;
  while (start <= object.size()) {
    auto k = object.find('/', start);
    if (k == std::string::npos) k = object.size();
    p = object.substr(0, k);
    if (H5Lexists(id_, p.c_str(), H5P_DEFAULT) <= 0) return false;
    start = k + 1;
  }
  return true;
}

void H5File::ensure_group(const std::string& group) {
  if (group == "/" || exists(group)) return;
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t g = H5Gcreate2(id_, group.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  if (g < 0) h5fail(path_, "cannot create group " + group);
  H5Gclose(g);
}

void H5File::write(const std::string& ds, std::span<const double> d,
                   const std::vector<std::uint64_t>& dims) {
  write_impl(id_, path_, ds, d, dims);
}
void H5File::write(const std::string& ds, std::span<const std::int64_t> d,
                   const std::vector<std::uint64_t>& dims) {
  write_impl(id_, path_, ds, d, dims);
}
void H5File::write(const std::string& ds, std::span<const std::int32_t> d,
                   const std::vector<std::uint64_t>& dims) {
  write_impl(id_, path_, ds, d, dims);
}
void H5File::write(const std::string& ds, std::span<const std::uint8_t> d,
                   const std::vector<std::uint64_t>& dims) {
  write_impl(id_, path_, ds, d, dims);
}

void H5File::append(const std::string& path, double value) {
  hid_t ds;
  hsize_t n = 0;
  if (!exists(path)) {
    ensure_group(parent_of(path));
    hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 256;
    const hid_t space = H5Screate_simple(1, &zero, &unlimited);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &chunk);
    ds = H5Dcreate2(id_, path.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Pclose(dcpl);
    H5Sclose(space);
    if (ds < 0) h5fail(path_, "cannot create series " + path);
  } else {
    ds = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(ds);
    H5Sget_simple_extent_dims(space, &n, nullptr);
    H5Sclose(space);
  }
  hsize_t newsize = n + 1, one = 1;
  H5Dset_extent(ds, &newsize);
  const hid_t fspace = H5Dget_space(ds);
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, &n, nullptr, &one, nullptr);
  const hid_t mspace = H5Screate_simple(1, &one, nullptr);
  const herr_t st = H5Dwrite(ds, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, &value);
  H5Sclose(mspace);
  H5Sclose(fspace);
  H5Dclose(ds);
  if (st < 0) h5fail(path_, "cannot append to series " + path);
}

void H5File::attribute(const std::string& obj, const std::string& name, const std::string& value) {
  if (!exists(obj)) ensure_group(obj);
  const hid_t o = open_object(id_, path_, obj);
  if (H5Aexists(o, name.c_str()) > 0) H5Adelete(o, name.c_str());
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() > 0 ? value.size() : 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(o, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const std::string v = value.empty() ? std::string(1, '\0') : value;
  H5Awrite(a, type, v.data());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Oclose(o);
}

void H5File::attribute(const std::string& obj, const std::string& name, double value) {
  if (!exists(obj)) ensure_group(obj);
  const hid_t o = open_object(id_, path_, obj);
  if (H5Aexists(o, name.c_str()) > 0) H5Adelete(o, name.c_str());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(o, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(space);
  H5Oclose(o);
}

void H5File::attribute(const std::string& obj, const std::string& name, std::int64_t value) {
  if (!exists(obj)) ensure_group(obj);
  const hid_t o = open_object(id_, path_, obj);
  if (H5Aexists(o, name.c_str()) > 0) H5Adelete(o, name.c_str());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(o, name.c_str(), H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT64, &value);
  H5Aclose(a);
  H5Sclose(space);
  H5Oclose(o);
}

std::vector<double> H5File::read_doubles_exactly(const std::string& ds, std::size_t n) const {
  if (!exists(ds)) throw InputError(path() + ": dataset " + ds + " not found");
  auto v = read_doubles(ds);
  if (v.size() != n)
    throw InputError(path() + ": dataset " + ds + " has " + std::to_string(v.size()) +
                     " values, expected " + std::to_string(n));
  return v;
}

std::vector<double> H5File::read_doubles(const std::string& ds,
                                         std::vector<std::uint64_t>* dims) const {
  return read_impl<double>(id_, path_, ds, dims);
}
std::vector<std::int64_t> H5File::read_ints(const std::string& ds,
                                            std::vector<std::uint64_t>* dims) const {
  return read_impl<std::int64_t>(id_, path_, ds, dims);
}

bool H5File::has_attribute(const std::string& obj, const std::string& name) const {
  if (!exists(obj)) return false;
  const hid_t o = open_object(id_, path_, obj);
  const htri_t e = H5Aexists(o, name.c_str());
  H5Oclose(o);
  return e > 0;
}

std::string H5File::read_string_attribute(const std::string& obj, const std::string& name) const {
  const hid_t o = open_object(id_, path_, obj);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  if (a < 0) {
    H5Oclose(o);
    throw InputError(path_ + ": attribute " + obj + "@" + name + " not found");
  }
  const hid_t type = H5Aget_type(a);
  const std::size_t size = H5Tget_size(type);
  hsize_t file_bytes = 0;
  H5Fget_filesize(id_, &file_bytes);
  if (size > 64 * file_bytes + (hsize_t{64} << 20)) {  // a damaged type sizing the buffer
    H5Tclose(type);
    H5Aclose(a);
    H5Oclose(o);
    throw InputError(path_ + ": attribute " + obj + "@" + name + " declares a string of " +
                     std::to_string(size) + " bytes (a damaged file)");
  }
  std::string s(size, '\0');
  const hid_t mt = H5Tcopy(H5T_C_S1);
  H5Tset_size(mt, size);
  H5Aread(a, mt, s.data());
  H5Tclose(mt);
  H5Tclose(type);
  H5Aclose(a);
  H5Oclose(o);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

double H5File::read_double_attribute(const std::string& obj, const std::string& name) const {
  const hid_t o = open_object(id_, path_, obj);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  if (a < 0) {
    H5Oclose(o);
    throw InputError(path_ + ": attribute " + obj + "@" + name + " not found");
  }
  const hid_t type = H5Aget_type(a);
  const std::size_t stored = type >= 0 ? H5Tget_size(type) : 0;
  if (type >= 0) H5Tclose(type);
  if (stored == 0 || stored > kMaxElementBytes) {  // converted in a buffer of that size
    H5Aclose(a);
    H5Oclose(o);
    throw InputError(path_ + ": attribute " + obj + "@" + name + " stores a number of " +
                     std::to_string(stored) + " bytes (a damaged file)");
  }
  double v = 0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Oclose(o);
  return v;
}

std::vector<std::string> H5File::list(const std::string& group) const {
  std::vector<std::string> names;
  const hid_t g = H5Gopen2(id_, group.c_str(), H5P_DEFAULT);
  if (g < 0) return names;
  H5G_info_t info;
  H5Gget_info(g, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) continue;  // a link of a damaged file that cannot be named
    std::string s(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), len + 1, H5P_DEFAULT);
    names.push_back(s);
  }
  H5Gclose(g);
  return names;
}

std::vector<H5File::DatasetExtent> H5File::datasets() const {
  std::vector<std::string> names;
  auto visit = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->push_back(name);
    return 0;
  };
  H5Lvisit(id_, H5_INDEX_NAME, H5_ITER_INC, visit, &names);
  std::vector<DatasetExtent> out;
  for (const auto& n : names) {
    const std::string p = "/" + n;
    const hid_t o = H5Oopen(id_, p.c_str(), H5P_DEFAULT);
    if (o < 0) continue;
    if (H5Iget_type(o) == H5I_DATASET) {
      const hid_t space = H5Dget_space(o);
      const int rank = H5Sget_simple_extent_ndims(space);
      std::vector<hsize_t> d(rank > 0 ? rank : 0);
      if (rank > 0) H5Sget_simple_extent_dims(space, d.data(), nullptr);
      H5Sclose(space);
      out.push_back({p, std::vector<std::uint64_t>(d.begin(), d.end())});
    }
    H5Oclose(o);
  }
  return out;
}

void H5File::truncate(const std::string& dataset, std::uint64_t n) {
  const hid_t ds = H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT);
  if (ds < 0) h5fail(path_, "no dataset " + dataset + " to shorten");
  hsize_t size = n;
  const herr_t st = H5Dset_extent(ds, &size);
  H5Dclose(ds);
  if (st < 0) h5fail(path_, "cannot shorten " + dataset);
}

void H5File::remove(const std::string& object) {
  if (H5Ldelete(id_, object.c_str(), H5P_DEFAULT) < 0) h5fail(path_, "cannot remove " + object);
}

void H5File::flush() {
  if (id_ < 0) return;
  if (g_close_failed) h5fail(path_, "not written: an earlier write to the disk failed");
  errno = 0;
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0) h5fail(path_, "cannot write to the disk");
}

bool H5File::any_close_failed() { return g_close_failed; }

void H5File::close() {
  if (id_ >= 0 && g_close_failed) {
    id_ = -1;  // left as its last successful flush wrote it
    return;
  }
  if (id_ >= 0) {
    errno = 0;
    const herr_t st = H5Fclose(id_);
    id_ = -1;
    if (st < 0) {
      g_close_failed = true;
      h5fail(path_, "cannot write to the disk");
    }
  }
}

}  // namespace fdem::core
