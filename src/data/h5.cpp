#include "data/h5.h"

#include <H5Cpp.h>

#include <cstdio>
#include <map>

#include "core/error.h"
#include "core/fs.h"

namespace gm {
namespace {

std::vector<hsize_t> dims(int64_t rows, const std::vector<int64_t>& row) {
  std::vector<hsize_t> d = {static_cast<hsize_t>(rows)};
  for (int64_t r : row) d.push_back(static_cast<hsize_t>(r));
  return d;
}

// Calls fn with the group or dataset called `name` ("" or "/" is the root group).
template <typename F>
auto withObject(H5::H5File& f, const std::string& name, F fn) {
  if (name.empty() || name == "/") {
    H5::Group g = f.openGroup("/");
    return fn(static_cast<H5::H5Object&>(g));
  }
  if (f.nameExists(name) && f.childObjType(name) == H5O_TYPE_DATASET) {
    H5::DataSet d = f.openDataSet(name);
    return fn(static_cast<H5::H5Object&>(d));
  }
  H5::Group g = f.openGroup(name);
  return fn(static_cast<H5::H5Object&>(g));
}

// Objects are created without modification times: HDF5 records them by default, and a
// file written twice from the same inputs would then differ in a few bytes.
hid_t untimedObjects(hid_t plist) {
  H5Pset_obj_track_times(plist, false);
  return plist;
}

}  // namespace

struct H5Writer::Impl {
  std::string path, tmp;
  H5::H5File file;
  std::map<std::string, std::vector<int64_t>> rows;  // row shape per dataset
  std::map<std::string, int64_t> count;
  bool committed = false;
};

H5Writer::H5Writer(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->tmp = temporaryNameFor(path);
  try {
    impl_->file = H5::H5File(impl_->tmp, H5F_ACC_TRUNC);
  } catch (const H5::Exception& e) {
    throw IoError(path + ": cannot create HDF5 file: " + e.getDetailMsg());
  }
}

H5Writer::~H5Writer() {
  if (!impl_->committed) {
    try {
      impl_->file.close();
    } catch (...) {
    }
    std::remove(impl_->tmp.c_str());
  }
}

void H5Writer::createGroup(const std::string& name) {
  const hid_t gcpl = untimedObjects(H5Pcreate(H5P_GROUP_CREATE));
  const hid_t g = H5Gcreate2(impl_->file.getId(), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (g < 0) throw IoError(impl_->path + ": cannot create HDF5 group " + name);
  H5Gclose(g);
}

static void createExtendible(H5::H5File& f, const std::string& name,
                             const std::vector<int64_t>& row, const H5::PredType& type) {
  auto d0 = dims(0, row), dmax = dims(0, row);
  dmax[0] = H5S_UNLIMITED;
  H5::DataSpace space(static_cast<int>(d0.size()), d0.data(), dmax.data());
  H5::DSetCreatPropList p;
  auto chunk = dims(1, row);
  hsize_t per_row = 1;
  for (size_t i = 1; i < chunk.size(); ++i) per_row *= chunk[i];
  chunk[0] = std::max<hsize_t>(1, (1 << 18) / std::max<hsize_t>(1, per_row));  // ~1 MB chunks
  p.setChunk(static_cast<int>(chunk.size()), chunk.data());
  p.setShuffle();  // byte shuffle: floats compress better and faster
  p.setDeflate(1);
  untimedObjects(p.getId());
  f.createDataSet(name, type, space, p);
}

void H5Writer::createFloat(const std::string& name, const std::vector<int64_t>& row) {
  createExtendible(impl_->file, name, row, H5::PredType::NATIVE_FLOAT);
  impl_->rows[name] = row;
  impl_->count[name] = 0;
}

void H5Writer::createInt(const std::string& name, const std::vector<int64_t>& row) {
  createExtendible(impl_->file, name, row, H5::PredType::NATIVE_INT32);
  impl_->rows[name] = row;
  impl_->count[name] = 0;
}

template <typename T>
static void appendRows(H5Writer::Impl* im, const std::string& name, const T* data, int64_t rows,
                       const H5::PredType& type) {
  if (rows <= 0) return;
  GAMMA_CHECK(im->rows.count(name), "h5: dataset ", name, " was not created");
  H5::DataSet ds = im->file.openDataSet(name);
  const int64_t old = im->count[name];
  auto total = dims(old + rows, im->rows[name]);
  ds.extend(total.data());
  H5::DataSpace fs = ds.getSpace();
  auto start = dims(old, im->rows[name]);
  for (size_t i = 1; i < start.size(); ++i) start[i] = 0;
  auto cnt = dims(rows, im->rows[name]);
  fs.selectHyperslab(H5S_SELECT_SET, cnt.data(), start.data());
  H5::DataSpace ms(static_cast<int>(cnt.size()), cnt.data());
  ds.write(data, type, ms, fs);
  im->count[name] = old + rows;
}

void H5Writer::append(const std::string& name, const float* data, int64_t rows) {
  appendRows(impl_.get(), name, data, rows, H5::PredType::NATIVE_FLOAT);
}
void H5Writer::append(const std::string& name, const int32_t* data, int64_t rows) {
  appendRows(impl_.get(), name, data, rows, H5::PredType::NATIVE_INT32);
}

void H5Writer::writeStrings(const std::string& name, const std::vector<std::string>& values) {
  H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
  st.setCset(H5T_CSET_UTF8);
  hsize_t n = values.size();
  H5::DataSpace space(1, &n);
  H5::DSetCreatPropList p;
  untimedObjects(p.getId());
  H5::DataSet ds = impl_->file.createDataSet(name, st, space, p);
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (n) ds.write(ptrs.data(), st);
}

void H5Writer::attr(const std::string& object, const std::string& key, const std::string& value) {
  return withObject(impl_->file, object, [&](H5::H5Object& o) {
    H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
    st.setCset(H5T_CSET_UTF8);
    H5::Attribute a = o.createAttribute(key, st, H5::DataSpace(H5S_SCALAR));
    const char* p = value.c_str();
    a.write(st, &p);
  });
}

void H5Writer::attr(const std::string& object, const std::string& key, double value) {
  return withObject(impl_->file, object, [&](H5::H5Object& o) {
    H5::Attribute a =
        o.createAttribute(key, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
    a.write(H5::PredType::NATIVE_DOUBLE, &value);
  });
}

void H5Writer::attr(const std::string& object, const std::string& key,
                    const std::vector<int64_t>& v) {
  return withObject(impl_->file, object, [&](H5::H5Object& o) {
    hsize_t n = v.size();
    H5::Attribute a = o.createAttribute(key, H5::PredType::NATIVE_INT64, H5::DataSpace(1, &n));
    a.write(H5::PredType::NATIVE_INT64, v.data());
  });
}

void H5Writer::commit() {
  impl_->file.close();
  commitTemporary(impl_->tmp, impl_->path);
  impl_->committed = true;
}

// --- reading ------------------------------------------------------------------
struct H5Reader::Impl {
  std::string path;
  H5::H5File file;
};

// HDF5's C++ exceptions are not std::exceptions: every read turns them into an IoError
// naming the file and the object, so a damaged file gets a clear message.
template <typename F>
static auto guarded(const std::string& path, const std::string& object, F&& fn) {
  try {
    return fn();
  } catch (const H5::Exception& e) {
    throw IoError(path + ": '" + object + "': unreadable (HDF5: " + e.getDetailMsg() + ")");
  }
}

H5Reader::H5Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  if (!fileExists(path)) throw IoError(path + ": file not found");
  try {
    H5::Exception::dontPrint();
    impl_->file = H5::H5File(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    throw IoError(path + ": not a readable HDF5 file");
  }
}

H5Reader::~H5Reader() = default;
const std::string& H5Reader::path() const {
  return impl_->path;
}

bool H5Reader::has(const std::string& name) const {
  try {
    return impl_->file.nameExists(name);
  } catch (const H5::Exception&) {
    return false;
  }
}

std::vector<int64_t> H5Reader::shape(const std::string& name) const {
  if (!has(name)) throw IoError(impl_->path + ": dataset '" + name + "' is missing");
  return guarded(impl_->path, name, [&] {
    H5::DataSpace s = impl_->file.openDataSet(name).getSpace();
    std::vector<hsize_t> d(s.getSimpleExtentNdims());
    s.getSimpleExtentDims(d.data());
    return std::vector<int64_t>(d.begin(), d.end());
  });
}

template <typename T>
static std::vector<T> readRows(const H5Reader& r, H5::H5File& f, const std::string& name,
                               int64_t start, int64_t count, const H5::PredType& type) {
  auto shp = r.shape(name);
  GAMMA_CHECK(!shp.empty(), "h5: ", name, " is a scalar");
  if (count < 0) count = shp[0] - start;
  if (start < 0 || start + count > shp[0])
    throw IoError(r.path() + ": dataset '" + name + "': rows [" + std::to_string(start) + ", " +
                  std::to_string(start + count) + ") outside [0, " + std::to_string(shp[0]) + ")");
  H5::DataSet ds = f.openDataSet(name);
  H5::DataSpace fs = ds.getSpace();
  std::vector<hsize_t> st(shp.size(), 0), cnt(shp.begin(), shp.end());
  st[0] = start;
  cnt[0] = count;
  // The block's size, checked against what the dataset stores (gzip expands at most
  // 1032:1) before it is allocated: a damaged shape must not claim terabytes.
  const double stored = static_cast<double>(ds.getStorageSize());
  double want = sizeof(T);
  for (auto c : cnt) want *= static_cast<double>(c);
  if (want > 1032 * stored + (1 << 20))
    throw IoError(r.path() + ": dataset '" + name + "': a block of " + std::to_string(want) +
                  " bytes from " + std::to_string(stored) + " stored bytes");
  int64_t n = 1;
  for (auto c : cnt) n *= static_cast<int64_t>(c);
  std::vector<T> out(n);
  if (n == 0) return out;
  fs.selectHyperslab(H5S_SELECT_SET, cnt.data(), st.data());
  H5::DataSpace ms(static_cast<int>(cnt.size()), cnt.data());
  ds.read(out.data(), type, ms, fs);
  return out;
}

std::vector<float> H5Reader::readFloat(const std::string& name, int64_t start,
                                       int64_t count) const {
  return guarded(impl_->path, name, [&] {
    return readRows<float>(*this, impl_->file, name, start, count, H5::PredType::NATIVE_FLOAT);
  });
}
std::vector<int32_t> H5Reader::readInt(const std::string& name, int64_t start,
                                       int64_t count) const {
  return guarded(impl_->path, name, [&] {
    return readRows<int32_t>(*this, impl_->file, name, start, count, H5::PredType::NATIVE_INT32);
  });
}

std::vector<std::string> H5Reader::readStrings(const std::string& name) const {
  auto shp = shape(name);
  return guarded(impl_->path, name, [&] {
    H5::DataSet ds = impl_->file.openDataSet(name);
    if (ds.getTypeClass() != H5T_STRING || shp.size() > 1)
      throw IoError(impl_->path + ": dataset '" + name + "': expected a list of strings");
    H5::StrType st = ds.getStrType();
    if (!st.isVariableStr())
      throw IoError(impl_->path + ": dataset '" + name + "': expected variable-length strings");
    const int64_t n = shp.empty() ? 1 : shp[0];
    if (static_cast<double>(n) * 16 > 1032.0 * ds.getStorageSize() + (1 << 20))
      throw IoError(impl_->path + ": dataset '" + name + "': " + std::to_string(n) +
                    " strings in " + std::to_string(ds.getStorageSize()) + " stored bytes");
    std::vector<char*> ptrs(n, nullptr);
    if (!ptrs.empty()) ds.read(ptrs.data(), st);
    std::vector<std::string> out;
    for (char* p : ptrs) {
      out.emplace_back(p ? p : "");
      free(p);
    }
    return out;
  });
}

// Calls fn with attribute `key` of `object`; a missing attribute and HDF5's errors are
// IoErrors naming the file, the object and the key.
template <typename F>
static auto withAttribute(H5::H5File& f, const std::string& path, const std::string& object,
                          const std::string& key, F fn) {
  return guarded(path, object + "' attribute '" + key, [&] {
    return withObject(f, object, [&](H5::H5Object& o) {
      if (!o.attrExists(key))
        throw IoError(path + ": attribute '" + key + "' of '" + object + "' is missing");
      H5::Attribute a = o.openAttribute(key);
      return fn(a);
    });
  });
}

std::string H5Reader::attrString(const std::string& object, const std::string& key) const {
  return withAttribute(impl_->file, impl_->path, object, key, [](H5::Attribute& a) {
    std::string s;
    a.read(a.getStrType(), s);  // the stored type, so UTF-8 and ASCII both read
    return s;
  });
}

double H5Reader::attrDouble(const std::string& object, const std::string& key) const {
  return withAttribute(impl_->file, impl_->path, object, key, [](H5::Attribute& a) {
    double v = 0;
    a.read(H5::PredType::NATIVE_DOUBLE, &v);
    return v;
  });
}

std::vector<int64_t> H5Reader::attrInts(const std::string& object, const std::string& key) const {
  return withAttribute(impl_->file, impl_->path, object, key, [&](H5::Attribute& a) {
    // A list: rank 0 or 1 (getSimpleExtentDims writes one size per dimension).
    H5::DataSpace space = a.getSpace();
    if (space.getSimpleExtentNdims() > 1)
      throw IoError(impl_->path + ": attribute '" + key + "' of '" + object +
                    "': expected a list of integers");
    hsize_t n = 1;
    if (space.getSimpleExtentNdims() == 1) space.getSimpleExtentDims(&n);
    if (n > a.getStorageSize())
      throw IoError(impl_->path + ": attribute '" + key + "' of '" + object +
                    "': " + std::to_string(n) + " integers in " +
                    std::to_string(a.getStorageSize()) + " stored bytes");
    std::vector<int64_t> v(n);
    a.read(H5::PredType::NATIVE_INT64, v.data());
    return v;
  });
}

}  // namespace gm
