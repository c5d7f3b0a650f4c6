#pragma once
// Errors: GEOGRAD_CHECK for conditions a user can cause (always on, throws
// geograd::Error with the message and the source location); GEOGRAD_ASSERT for
// internal invariants (compiled out under NDEBUG).
#include <cassert>
#include <sstream>
#include <stdexcept>
#include <string>

namespace geograd {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class ShapeError : public Error {  // wrong shapes or dtypes handed to an op
 public:
  using Error::Error;
};
class IoError : public Error {  // unreadable, truncated or malformed files
 public:
  using Error::Error;
};

namespace detail {
template <class... Args>
std::string concat(const Args&... args) {
  std::ostringstream s;
  (s << ... << args);
  return s.str();
}
}  // namespace detail

}  // namespace geograd

#define GEOGRAD_CHECK_AS(ErrorType, cond, ...)                              \
  do {                                                                      \
    if (!(cond)) throw ErrorType(::geograd::detail::concat(__VA_ARGS__));   \
  } while (0)
#define GEOGRAD_CHECK(cond, ...) GEOGRAD_CHECK_AS(::geograd::Error, cond, __VA_ARGS__)
#define GEOGRAD_CHECK_SHAPE(cond, ...) GEOGRAD_CHECK_AS(::geograd::ShapeError, cond, __VA_ARGS__)
#define GEOGRAD_ASSERT(cond) assert(cond)
