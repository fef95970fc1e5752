#pragma once
// A small HDF5 layer for the prepared datasets: extendible, chunked, compressed
// datasets appended row by row, string datasets and attributes; hyperslab reads.
// The HDF5 headers stay in h5.cpp.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gm {

class H5Writer {
 public:
  // Writes to a temporary name next to `path`; commit() renames it into place, and a
  // writer destroyed without commit() removes the temporary file.
  explicit H5Writer(const std::string& path);
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  void createGroup(const std::string& name);
  // Extendible dataset with rows of shape `row` (the first dimension grows).
  void createFloat(const std::string& name, const std::vector<int64_t>& row);
  void createInt(const std::string& name, const std::vector<int64_t>& row);
  void append(const std::string& name, const float* data, int64_t rows);
  void append(const std::string& name, const int32_t* data, int64_t rows);
  void writeStrings(const std::string& name, const std::vector<std::string>& values);
  void attr(const std::string& object, const std::string& key, const std::string& value);
  void attr(const std::string& object, const std::string& key, double value);
  void attr(const std::string& object, const std::string& key, const std::vector<int64_t>& v);
  void commit();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

class H5Reader {
 public:
  explicit H5Reader(const std::string& path);  // IoError naming the file if unreadable
  ~H5Reader();
  const std::string& path() const;
  bool has(const std::string& name) const;
  std::vector<int64_t> shape(const std::string& name) const;
  // Rows [start, start+count) of a float/int dataset, flattened in C order.
  std::vector<float> readFloat(const std::string& name, int64_t start = 0,
                               int64_t count = -1) const;
  std::vector<int32_t> readInt(const std::string& name, int64_t start = 0,
                               int64_t count = -1) const;
  std::vector<std::string> readStrings(const std::string& name) const;
  std::string attrString(const std::string& object, const std::string& key) const;
  double attrDouble(const std::string& object, const std::string& key) const;
  std::vector<int64_t> attrInts(const std::string& object, const std::string& key) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gm
