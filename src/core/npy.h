#pragma once
// Reading and writing NumPy .npy arrays and .npz archives (stored or deflated
// members), without LibTorch so that data tools stay light.
//
// Supported dtypes: float32, float64, int32, int64, uint8, bool, and fixed-width
// unicode ('<U') and byte ('|S') strings, any rank including 0-d, C or Fortran
// order, either byte order. Object (pickled) arrays are reported as unreadable.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gm {

enum class DType { Float32, Float64, Int32, Int64, UInt8, Bool, Unicode, Bytes };

const char* dtypeName(DType t);

// One array, always held in C order and native (little-endian) byte order.
struct NpyArray {
  DType dtype = DType::Float64;
  std::vector<int64_t> shape;  // empty = 0-d scalar
  size_t itemsize = 8;         // bytes per element (strings: 4*chars or chars)
  std::vector<uint8_t> data;

  int64_t numel() const;
  int ndim() const { return static_cast<int>(shape.size()); }

  // Numeric elements converted to double / float / int64 (strings throw CheckError).
  std::vector<double> toDoubles() const;
  std::vector<float> toFloats() const;
  std::vector<int64_t> toInt64s() const;
  // String element i as UTF-8 (unicode or bytes arrays).
  std::string stringAt(int64_t i) const;
  // The only element of a 0-d or 1-element array.
  double scalar() const;
  std::string scalarString() const;

  // Builders.
  static NpyArray fromFloats(const std::vector<float>& v, std::vector<int64_t> shape);
  static NpyArray fromDoubles(const std::vector<double>& v, std::vector<int64_t> shape);
  static NpyArray fromInt32s(const std::vector<int32_t>& v, std::vector<int64_t> shape);
  static NpyArray fromInt64s(const std::vector<int64_t>& v, std::vector<int64_t> shape);
  static NpyArray fromUInt8s(const std::vector<uint8_t>& v, std::vector<int64_t> shape,
                             bool as_bool = false);
  // A 0-d unicode string (as AMASS stores `gender`).
  static NpyArray unicodeScalar(const std::string& s);
  static NpyArray bytesScalar(const std::string& s);
  static NpyArray scalarDouble(double v);
};

// Parse/serialise a whole .npy byte stream. `what` names the source in errors.
NpyArray parseNpy(const std::vector<uint8_t>& bytes, const std::string& what);
std::vector<uint8_t> serializeNpy(const NpyArray& a);

NpyArray readNpy(const std::string& path);
void writeNpy(const std::string& path, const NpyArray& a);

// An .npz archive opened for reading; members are parsed on demand so that a file
// with unreadable (object) members can still be used for the keys a caller needs.
class NpzReader {
 public:
  explicit NpzReader(const std::string& path);
  const std::string& path() const { return path_; }
  // Member names without the ".npy" suffix, in archive order.
  const std::vector<std::string>& keys() const { return keys_; }
  bool has(const std::string& key) const;
  // Throws IoError naming the file and key if missing or unreadable.
  NpyArray get(const std::string& key) const;

 private:
  std::string path_;
  std::vector<std::string> members_;  // the zip's member names, keys_ with their suffix
  std::vector<std::string> keys_;
};

struct NpzContents {
  std::map<std::string, NpyArray> arrays;
  // Keys that could not be parsed (e.g. pickled object arrays), with the reason.
  std::map<std::string, std::string> skipped;
};

// Reads every member; unreadable ones are listed in `skipped` instead of failing.
NpzContents readNpz(const std::string& path);

// Reads every member of a zip archive (an npz, a LibTorch checkpoint) and checks its CRC-32
// and stated size; IoError naming `path` and the member when one is damaged or the file is
// not a zip. For readers that trust the archive (LibTorch's crashes on some damaged ones).
void checkZipIntegrity(const std::string& path);

// The member names of a zip archive, in archive order; IoError naming `path` if it is not one.
std::vector<std::string> zipMemberNames(const std::string& path);
// One member's bytes (stored or deflated). Its stated size is checked against what its
// compressed bytes can hold before anything is allocated; IoError naming `path` and the
// member when it is missing or damaged.
std::vector<uint8_t> readZipMember(const std::string& path, const std::string& member);

// Writes atomically (temporary name, then rename). compress=true uses deflate like
// numpy.savez_compressed; false stores members like numpy.savez. Keys keep map order.
void writeNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays,
              bool compress = true);

}  // namespace gm
