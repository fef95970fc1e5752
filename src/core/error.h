#pragma once
// Typed errors for the library boundary. Config and I/O errors always carry the
// file (and key or member) they are about, so a user can fix the input.
#include <sstream>
#include <stdexcept>
#include <string>

// The namespace is `gm`, not `gamma`: glibc declares a function gamma() in <math.h>.
namespace gm {

// A bad or unreadable input file (npz/npy/json/obj): names the file and what was expected.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A config key that is unknown, of the wrong type or out of range.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A violated precondition inside the library (shapes, sizes, argument values).
class CheckError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
template <typename... Args>
std::string concat(const Args&... args) {
  std::ostringstream os;
  (os << ... << args);
  return os.str();
}
}  // namespace detail

}  // namespace gm

// GAMMA_CHECK(cond, "message parts", value, ...) throws gm::CheckError.
#define GAMMA_CHECK(cond, ...)                                              \
  do {                                                                      \
    if (!(cond)) throw ::gm::CheckError(::gm::detail::concat(__VA_ARGS__)); \
  } while (0)
