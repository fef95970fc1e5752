#include "core/npy.h"

#include <minizip/unzip.h>
#include <minizip/zip.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "core/error.h"
#include "core/fs.h"

namespace gm {
namespace {

size_t baseItemsize(DType t) {
  switch (t) {
    case DType::Float32:
      return 4;
    case DType::Float64:
      return 8;
    case DType::Int32:
      return 4;
    case DType::Int64:
      return 8;
    case DType::UInt8:
      return 1;
    case DType::Bool:
      return 1;
    default:
      return 0;  // strings: variable
  }
}

int64_t product(const std::vector<int64_t>& s) {
  return std::accumulate(s.begin(), s.end(), int64_t{1}, std::multiplies<int64_t>());
}

// --- UTF-8 <-> UTF-32 for numpy's '<U' arrays -------------------------------
void appendUtf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::vector<uint32_t> utf8ToUtf32(const std::string& s) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < s.size();) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    uint32_t cp;
    int n;
    if (c < 0x80) {
      cp = c;
      n = 1;
    } else if ((c >> 5) == 6) {
      cp = c & 0x1F;
      n = 2;
    } else if ((c >> 4) == 14) {
      cp = c & 0x0F;
      n = 3;
    } else {
      cp = c & 0x07;
      n = 4;
    }
    for (int k = 1; k < n && i + k < s.size(); ++k)
      cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(cp);
    i += n;
  }
  return out;
}

// --- header ------------------------------------------------------------------
struct Header {
  DType dtype;
  size_t itemsize;
  bool big_endian = false;
  bool fortran = false;
  std::vector<int64_t> shape;
};

std::string quotedValue(const std::string& h, const std::string& key, const std::string& what) {
  auto k = h.find("'" + key + "'");
  if (k == std::string::npos) throw IoError(what + ": npy header has no '" + key + "' field");
  auto colon = h.find(':', k);
  auto q1 = h.find_first_of("'\"[", colon + 1);
  if (q1 == std::string::npos) throw IoError(what + ": malformed '" + key + "' in npy header");
  if (h[q1] == '[') throw IoError(what + ": structured (record) dtypes are not supported");
  auto q2 = h.find(h[q1], q1 + 1);
  return h.substr(q1 + 1, q2 - q1 - 1);
}

// A non-negative decimal integer of the header (a dtype size, a dimension), at most `max`.
int64_t headerInt(const std::string& tok, int64_t max, const std::string& what, const char* field) {
  if (tok.empty() || tok.size() > 18 ||
      !std::all_of(tok.begin(), tok.end(), [](char c) { return c >= '0' && c <= '9'; }))
    throw IoError(what + ": npy header: expected a non-negative integer " + field + ", got '" +
                  tok.substr(0, 20) + "'");
  const int64_t v = std::stoll(tok);
  if (v > max)
    throw IoError(what + ": npy header: " + field + " " + tok + " is larger than " +
                  std::to_string(max));
  return v;
}

Header parseHeader(const std::string& h, const std::string& what) {
  Header out;
  std::string descr = quotedValue(h, "descr", what);
  if (descr.size() < 2) throw IoError(what + ": bad dtype '" + descr + "'");
  char order = descr[0];
  char kind = descr[1];
  if (order != '<' && order != '>' && order != '|' && order != '=') {
    order = '|';
    kind = descr[0];
    descr = "|" + descr;
  }
  out.big_endian = order == '>';
  const size_t size =
      descr.size() > 2
          ? static_cast<size_t>(headerInt(descr.substr(2), 1 << 20, what, "dtype size"))
          : 0;
  if (kind == 'O')
    throw IoError(what + ": object (pickled) array; not readable without pickle support");
  if (kind == 'f' && size == 4)
    out.dtype = DType::Float32;
  else if (kind == 'f' && size == 8)
    out.dtype = DType::Float64;
  else if (kind == 'i' && size == 4)
    out.dtype = DType::Int32;
  else if (kind == 'i' && size == 8)
    out.dtype = DType::Int64;
  else if (kind == 'u' && size == 1)
    out.dtype = DType::UInt8;
  else if (kind == 'b' && size == 1)
    out.dtype = DType::Bool;
  else if (kind == 'U')
    out.dtype = DType::Unicode;
  else if (kind == 'S')
    out.dtype = DType::Bytes;
  else
    throw IoError(what + ": unsupported dtype '" + descr +
                  "' (expected f4, f8, i4, i8, u1, b1, U or S)");
  out.itemsize = kind == 'U' ? 4 * size : (kind == 'S' ? size : baseItemsize(out.dtype));
  if (out.itemsize == 0) throw IoError(what + ": dtype '" + descr + "' has items of 0 bytes");

  auto fk = h.find("'fortran_order'");
  if (fk == std::string::npos) throw IoError(what + ": npy header has no 'fortran_order'");
  out.fortran =
      h.find("True", fk) != std::string::npos && h.find("True", fk) < h.find_first_of(",}", fk);
  auto sk = h.find("'shape'");
  if (sk == std::string::npos) throw IoError(what + ": npy header has no 'shape'");
  auto p1 = h.find('(', sk), p2 = h.find(')', sk);
  if (p1 == std::string::npos || p2 == std::string::npos)
    throw IoError(what + ": malformed 'shape' in npy header");
  std::string dims = h.substr(p1 + 1, p2 - p1 - 1);
  size_t pos = 0;
  while (pos < dims.size()) {
    auto next = dims.find(',', pos);
    std::string tok = dims.substr(pos, next == std::string::npos ? std::string::npos : next - pos);
    tok.erase(std::remove_if(tok.begin(), tok.end(), ::isspace), tok.end());
    if (!tok.empty()) out.shape.push_back(headerInt(tok, int64_t{1} << 40, what, "dimension"));
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return out;
}

void byteswapInPlace(std::vector<uint8_t>& d, size_t unit) {
  if (unit <= 1) return;
  for (size_t i = 0; i + unit <= d.size(); i += unit) std::reverse(&d[i], &d[i] + unit);
}

// Fortran-ordered bytes -> C-ordered bytes.
std::vector<uint8_t> fortranToC(const std::vector<uint8_t>& in, const std::vector<int64_t>& shape,
                                size_t item) {
  const int nd = static_cast<int>(shape.size());
  const int64_t n = product(shape);
  std::vector<uint8_t> out(in.size());
  std::vector<int64_t> fstride(nd, 1);
  for (int d = 1; d < nd; ++d) fstride[d] = fstride[d - 1] * shape[d - 1];
  std::vector<int64_t> idx(nd, 0);
  for (int64_t c = 0; c < n; ++c) {
    int64_t f = 0;
    for (int d = 0; d < nd; ++d) f += idx[d] * fstride[d];
    std::memcpy(&out[c * item], &in[f * item], item);
    for (int d = nd - 1; d >= 0; --d) {
      if (++idx[d] < shape[d]) break;
      idx[d] = 0;
    }
  }
  return out;
}

std::string descrOf(const NpyArray& a) {
  switch (a.dtype) {
    case DType::Float32:
      return "<f4";
    case DType::Float64:
      return "<f8";
    case DType::Int32:
      return "<i4";
    case DType::Int64:
      return "<i8";
    case DType::UInt8:
      return "|u1";
    case DType::Bool:
      return "|b1";
    case DType::Unicode:
      return "<U" + std::to_string(a.itemsize / 4);
    case DType::Bytes:
      return "|S" + std::to_string(a.itemsize);
  }
  return "";
}

template <typename T>
T readAs(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

template <typename Out>
std::vector<Out> convertNumeric(const NpyArray& a) {
  const int64_t n = a.numel();
  std::vector<Out> out(n);
  const uint8_t* p = a.data.data();
  for (int64_t i = 0; i < n; ++i) {
    switch (a.dtype) {
      case DType::Float32:
        out[i] = static_cast<Out>(readAs<float>(p + 4 * i));
        break;
      case DType::Float64:
        out[i] = static_cast<Out>(readAs<double>(p + 8 * i));
        break;
      case DType::Int32:
        out[i] = static_cast<Out>(readAs<int32_t>(p + 4 * i));
        break;
      case DType::Int64:
        out[i] = static_cast<Out>(readAs<int64_t>(p + 8 * i));
        break;
      case DType::UInt8:
      case DType::Bool:
        out[i] = static_cast<Out>(p[i]);
        break;
      default:
        throw CheckError(std::string("npy: cannot convert a ") + dtypeName(a.dtype) +
                         " array to numbers");
    }
  }
  return out;
}

template <typename T>
NpyArray fromVector(const std::vector<T>& v, std::vector<int64_t> shape, DType t) {
  NpyArray a;
  a.dtype = t;
  a.shape = std::move(shape);
  a.itemsize = sizeof(T);
  GAMMA_CHECK(static_cast<int64_t>(v.size()) == a.numel(), "npy: ", v.size(),
              " values do not fill shape of ", a.numel(), " elements");
  a.data.resize(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(a.data.data(), v.data(), a.data.size());
  return a;
}

std::vector<uint8_t> readFileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(path + ": cannot open for reading");
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)),
                              std::istreambuf_iterator<char>());
}

}  // namespace

const char* dtypeName(DType t) {
  switch (t) {
    case DType::Float32:
      return "float32";
    case DType::Float64:
      return "float64";
    case DType::Int32:
      return "int32";
    case DType::Int64:
      return "int64";
    case DType::UInt8:
      return "uint8";
    case DType::Bool:
      return "bool";
    case DType::Unicode:
      return "unicode";
    case DType::Bytes:
      return "bytes";
  }
  return "?";
}

int64_t NpyArray::numel() const {
  return product(shape);
}
std::vector<double> NpyArray::toDoubles() const {
  return convertNumeric<double>(*this);
}
std::vector<float> NpyArray::toFloats() const {
  return convertNumeric<float>(*this);
}
std::vector<int64_t> NpyArray::toInt64s() const {
  return convertNumeric<int64_t>(*this);
}

std::string NpyArray::stringAt(int64_t i) const {
  GAMMA_CHECK(dtype == DType::Unicode || dtype == DType::Bytes, "npy: a ", dtypeName(dtype),
              " array holds no strings");
  GAMMA_CHECK(i >= 0 && i < numel(), "npy: string index ", i, " out of range");
  const uint8_t* p = data.data() + i * itemsize;
  std::string out;
  if (dtype == DType::Bytes) {
    for (size_t k = 0; k < itemsize && p[k] != 0; ++k) out += static_cast<char>(p[k]);
  } else {
    for (size_t k = 0; k < itemsize / 4; ++k) {
      uint32_t cp = readAs<uint32_t>(p + 4 * k);
      if (cp == 0) break;
      appendUtf8(out, cp);
    }
  }
  return out;
}

double NpyArray::scalar() const {
  GAMMA_CHECK(numel() == 1, "npy: expected a single value, got ", numel());
  return toDoubles()[0];
}

std::string NpyArray::scalarString() const {
  GAMMA_CHECK(numel() == 1, "npy: expected a single string, got ", numel());
  return stringAt(0);
}

NpyArray NpyArray::fromFloats(const std::vector<float>& v, std::vector<int64_t> s) {
  return fromVector(v, std::move(s), DType::Float32);
}
NpyArray NpyArray::fromDoubles(const std::vector<double>& v, std::vector<int64_t> s) {
  return fromVector(v, std::move(s), DType::Float64);
}
NpyArray NpyArray::fromInt32s(const std::vector<int32_t>& v, std::vector<int64_t> s) {
  return fromVector(v, std::move(s), DType::Int32);
}
NpyArray NpyArray::fromInt64s(const std::vector<int64_t>& v, std::vector<int64_t> s) {
  return fromVector(v, std::move(s), DType::Int64);
}
NpyArray NpyArray::fromUInt8s(const std::vector<uint8_t>& v, std::vector<int64_t> s, bool as_bool) {
  return fromVector(v, std::move(s), as_bool ? DType::Bool : DType::UInt8);
}
NpyArray NpyArray::unicodeScalar(const std::string& s) {
  auto cps = utf8ToUtf32(s);
  NpyArray a;
  a.dtype = DType::Unicode;
  a.itemsize = 4 * std::max<size_t>(1, cps.size());
  a.data.assign(a.itemsize, 0);
  if (!cps.empty()) std::memcpy(a.data.data(), cps.data(), 4 * cps.size());
  return a;
}
NpyArray NpyArray::bytesScalar(const std::string& s) {
  NpyArray a;
  a.dtype = DType::Bytes;
  a.itemsize = std::max<size_t>(1, s.size());
  a.data.assign(a.itemsize, 0);
  std::memcpy(a.data.data(), s.data(), s.size());
  return a;
}
NpyArray NpyArray::scalarDouble(double v) {
  return fromDoubles({v}, {});
}

NpyArray parseNpy(const std::vector<uint8_t>& b, const std::string& what) {
  static const uint8_t magic[6] = {0x93, 'N', 'U', 'M', 'P', 'Y'};
  if (b.size() < 10 || std::memcmp(b.data(), magic, 6) != 0)
    throw IoError(what + ": not an npy array (bad magic)");
  const int major = b[6];
  size_t hlen, hstart;
  if (major == 1) {
    hlen = b[8] | (b[9] << 8);
    hstart = 10;
  } else if (major == 2 || major == 3) {
    if (b.size() < 12) throw IoError(what + ": truncated npy header");
    hlen = b[8] | (b[9] << 8) | (b[10] << 16) | (static_cast<size_t>(b[11]) << 24);
    hstart = 12;
  } else {
    throw IoError(what + ": unsupported npy format version " + std::to_string(major));
  }
  if (hstart + hlen > b.size()) throw IoError(what + ": truncated npy header");
  Header h = parseHeader(std::string(b.begin() + hstart, b.begin() + hstart + hlen), what);
  NpyArray a;
  a.dtype = h.dtype;
  a.shape = h.shape;
  a.itemsize = h.itemsize;
  const size_t start = hstart + hlen;
  // The element count, checked against the bytes present before it is multiplied out (a
  // shape of huge dimensions must not overflow or allocate).
  const size_t avail = (b.size() - start) / a.itemsize;
  size_t numel = 1;
  if (std::find(a.shape.begin(), a.shape.end(), 0) != a.shape.end()) numel = 0;
  for (int64_t d : a.shape) {
    if (numel > 0 && numel > avail / static_cast<size_t>(d))
      throw IoError(what + ": data truncated: the shape needs more than the " +
                    std::to_string(b.size() - start) + " bytes present");
    numel *= static_cast<size_t>(d);
  }
  const size_t nbytes = numel * a.itemsize;
  if (b.size() - start < nbytes)
    throw IoError(what + ": data truncated: expected " + std::to_string(nbytes) + " bytes, found " +
                  std::to_string(b.size() - start));
  a.data.assign(b.begin() + start, b.begin() + start + nbytes);
  if (h.big_endian) byteswapInPlace(a.data, a.dtype == DType::Unicode ? 4 : a.itemsize);
  if (h.fortran && a.ndim() > 1) a.data = fortranToC(a.data, a.shape, a.itemsize);
  return a;
}

std::vector<uint8_t> serializeNpy(const NpyArray& a) {
  GAMMA_CHECK(a.data.size() == static_cast<size_t>(a.numel()) * a.itemsize,
              "npy: array data size does not match its shape");
  std::string shape = "(";
  for (size_t i = 0; i < a.shape.size(); ++i) {
    shape += std::to_string(a.shape[i]);
    if (a.shape.size() == 1 || i + 1 < a.shape.size()) shape += ",";
    if (i + 1 < a.shape.size()) shape += " ";
  }
  shape += ")";
  std::string header =
      "{'descr': '" + descrOf(a) + "', 'fortran_order': False, 'shape': " + shape + ", }";
  // numpy pads so that the data starts at a multiple of 64 bytes.
  size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::vector<uint8_t> out = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  out.push_back(header.size() & 0xFF);
  out.push_back((header.size() >> 8) & 0xFF);
  out.insert(out.end(), header.begin(), header.end());
  out.insert(out.end(), a.data.begin(), a.data.end());
  return out;
}

NpyArray readNpy(const std::string& path) {
  return parseNpy(readFileBytes(path), path);
}

void writeNpy(const std::string& path, const NpyArray& a) {
  auto bytes = serializeNpy(a);
  writeFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

// --- npz ---------------------------------------------------------------------
NpzReader::NpzReader(const std::string& path) : path_(path), members_(zipMemberNames(path)) {
  for (const std::string& n : members_)
    keys_.push_back(n.size() > 4 && n.substr(n.size() - 4) == ".npy" ? n.substr(0, n.size() - 4)
                                                                     : n);
}

bool NpzReader::has(const std::string& key) const {
  return std::find(keys_.begin(), keys_.end(), key) != keys_.end();
}

void checkZipIntegrity(const std::string& path) {
  unzFile uf = unzOpen64(path.c_str());
  if (!uf) throw IoError(path + ": not a zip archive");
  const uint64_t file_bytes = std::filesystem::file_size(path);
  std::vector<char> buf(1 << 16);
  std::string problem;
  int members = 0;
  for (int rc = unzGoToFirstFile(uf); rc == UNZ_OK && problem.empty();
       rc = unzGoToNextFile(uf), ++members) {
    unz_file_info64 info;
    char name[512] = {0};
    if (unzGetCurrentFileInfo64(uf, &info, name, sizeof(name) - 1, nullptr, 0, nullptr, 0) !=
        UNZ_OK) {
      problem = "an unreadable directory entry";
      break;
    }
    if (info.compressed_size > file_bytes) {
      problem = std::string("member ") + name + " claims more bytes than the file has";
      break;
    }
    if (unzOpenCurrentFile(uf) != UNZ_OK) {
      problem = std::string("member ") + name + " cannot be opened";
      break;
    }
    uint64_t got = 0;
    int r;
    while ((r = unzReadCurrentFile(uf, buf.data(), static_cast<unsigned>(buf.size()))) > 0) {
      got += static_cast<uint64_t>(r);
      if (got > info.uncompressed_size) break;
    }
    const int closed = unzCloseCurrentFile(uf);  // UNZ_CRCERROR when the CRC-32 differs
    if (r < 0 || closed != UNZ_OK || got != info.uncompressed_size)
      problem = std::string("member ") + name + " is damaged (its data or CRC-32 does not check)";
  }
  unzClose(uf);
  if (problem.empty() && members == 0) problem = "no members";
  if (!problem.empty()) throw IoError(path + ": damaged zip archive: " + problem);
}

std::vector<std::string> zipMemberNames(const std::string& path) {
  unzFile uf = unzOpen64(path.c_str());
  if (!uf) throw IoError(path + ": cannot open as a zip archive");
  std::vector<std::string> names;
  for (int rc = unzGoToFirstFile(uf); rc == UNZ_OK; rc = unzGoToNextFile(uf)) {
    unz_file_info64 info;
    char name[1024] = {0};
    if (unzGetCurrentFileInfo64(uf, &info, name, sizeof(name) - 1, nullptr, 0, nullptr, 0) !=
        UNZ_OK)
      break;
    names.emplace_back(name);
  }
  unzClose(uf);
  return names;
}

std::vector<uint8_t> readZipMember(const std::string& path, const std::string& member) {
  const std::string what = path + ": zip member '" + member + "'";
  unzFile uf = unzOpen64(path.c_str());
  if (!uf) throw IoError(path + ": cannot open as a zip archive");
  std::vector<uint8_t> bytes;
  int rc = unzLocateFile(uf, member.c_str(), 1);
  if (rc != UNZ_OK) {
    unzClose(uf);
    throw IoError(what + " is missing");
  }
  unz_file_info64 info;
  unzGetCurrentFileInfo64(uf, &info, nullptr, 0, nullptr, 0, nullptr, 0);
  // The member's stated size, checked against what its compressed bytes can hold
  // (deflate expands at most 1032:1) before anything is allocated.
  const uint64_t file_bytes = std::filesystem::file_size(path);
  const uint64_t most =
      info.compression_method == 0 ? info.compressed_size : 1032 * info.compressed_size + 1024;
  if (info.compressed_size > file_bytes || info.uncompressed_size > most) {
    unzClose(uf);
    throw IoError(what + " claims " + std::to_string(info.uncompressed_size) +
                  " bytes, more than its " + std::to_string(info.compressed_size) +
                  " compressed bytes can hold");
  }
  if (unzOpenCurrentFile(uf) == UNZ_OK) {
    bytes.resize(info.uncompressed_size);
    int64_t got = 0;
    while (got < static_cast<int64_t>(bytes.size())) {
      int r =
          unzReadCurrentFile(uf, bytes.data() + got,
                             static_cast<unsigned>(std::min<int64_t>(bytes.size() - got, 1 << 30)));
      if (r <= 0) break;
      got += r;
    }
    if (unzCloseCurrentFile(uf) != UNZ_OK || got != static_cast<int64_t>(bytes.size())) rc = -1;
  } else {
    rc = -1;
  }
  unzClose(uf);
  if (rc != UNZ_OK) throw IoError(what + " is corrupt or unreadable");
  return bytes;
}

NpyArray NpzReader::get(const std::string& key) const {
  const std::string what = path_ + ": key '" + key + "'";
  const auto it = std::find(keys_.begin(), keys_.end(), key);
  if (it == keys_.end()) throw IoError(what + " is missing");
  return parseNpy(readZipMember(path_, members_[static_cast<size_t>(it - keys_.begin())]), what);
}

NpzContents readNpz(const std::string& path) {
  NpzReader r(path);
  NpzContents c;
  for (const auto& k : r.keys()) {
    try {
      c.arrays.emplace(k, r.get(k));
    } catch (const IoError& e) {
      c.skipped.emplace(k, e.what());
    }
  }
  return c;
}

void writeNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays,
              bool compress) {
  const std::string tmp = temporaryNameFor(path);
  zipFile zf = zipOpen64(tmp.c_str(), APPEND_STATUS_CREATE);
  if (!zf) throw IoError(path + ": cannot create npz archive");
  bool ok = true;
  for (const auto& [key, arr] : arrays) {
    auto bytes = serializeNpy(arr);
    zip_fileinfo zi{};
    const std::string name = key + ".npy";
    const int zip64 = bytes.size() >= 0xFFFFFFFFull ? 1 : 0;
    if (zipOpenNewFileInZip64(zf, name.c_str(), &zi, nullptr, 0, nullptr, 0, nullptr,
                              compress ? Z_DEFLATED : 0, compress ? 6 : 0, zip64) != ZIP_OK) {
      ok = false;
      break;
    }
    size_t off = 0;
    while (ok && off < bytes.size()) {
      unsigned chunk = static_cast<unsigned>(std::min<size_t>(bytes.size() - off, 1u << 30));
      ok = zipWriteInFileInZip(zf, bytes.data() + off, chunk) == ZIP_OK;
      off += chunk;
    }
    ok = zipCloseFileInZip(zf) == ZIP_OK && ok;
    if (!ok) break;
  }
  ok = zipClose(zf, nullptr) == ZIP_OK && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw IoError(path + ": failed while writing npz archive");
  }
  commitTemporary(tmp, path);
}

}  // namespace gm
