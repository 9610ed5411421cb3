// The three kinds of error (STYLE.md):
//  1. InputError: bad config, mesh, checkpoint or command line. Collective (every rank parses the
//     same bytes); main prints it on rank 0 and exits with code 2.
//  2. FaultFlags: rank-local runtime faults raised inside loops, checked once per step through
//     Collectives::throw_if_any so all ranks stop together.
//  3. DEM_ASSERT (debug only, inside loops) and DEM_CHECK (always on, at stage boundaries) for
//     programmer invariants.
#pragma once
#include <sstream>
#include <stdexcept>
#include <string>

namespace dem::core {

// Concatenates its arguments with operator<< (GCC 12 has no <format>).
template <typename... Args>
std::string str(const Args&... args) {
  std::ostringstream out;
  out.precision(17);
  (out << ... << args);
  return out.str();
}

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// A runtime fault that every rank agreed on (thrown after the per-step collective check).
class RuntimeFault : public std::runtime_error {
 public:
  explicit RuntimeFault(const std::string& message) : std::runtime_error(message) {}
};

// Rank-local fault flag: cheap to test, the first message is kept.
class FaultFlags {
 public:
  template <typename... Args>
  void raise(const Args&... args) {
    if (!raised_) message_ = str(args...);
    raised_ = true;
  }
  bool raised() const { return raised_; }
  const std::string& message() const { return message_; }
  void clear() {
    raised_ = false;
    message_.clear();
  }

 private:
  bool raised_ = false;
  std::string message_;
};

class InvariantError : public std::logic_error {
 public:
  explicit InvariantError(const std::string& message) : std::logic_error(message) {}
};

}  // namespace dem::core

#define DEM_CHECK(cond, ...)                                                               \
  do {                                                                                     \
    if (!(cond))                                                                           \
      throw ::dem::core::InvariantError(                                                   \
          ::dem::core::str(__FILE__, ":", __LINE__, ": check failed: " #cond " ", ##__VA_ARGS__)); \
  } while (0)

#ifdef NDEBUG
#define DEM_ASSERT(cond) ((void)0)
#else
#define DEM_ASSERT(cond) DEM_CHECK(cond)
#endif
