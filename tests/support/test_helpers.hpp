// Small helpers shared by the unit tests: a scratch folder for files a test writes, and the
// message of an expected InputError.
#pragma once
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <system_error>

#include "core/errors.hpp"

namespace dem::testing {

// One fresh folder per test process (dem_unit_tests_<pid> under the system temp folder), removed
// at exit.
inline const std::filesystem::path& scratch_dir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      path = std::filesystem::temp_directory_path() / ("dem_unit_tests_" + std::to_string(::getpid()));
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

// Runs f, which must throw core::InputError, and returns its message.
template <typename F>
std::string input_error_message(F&& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  FAIL("expected an InputError");
  return {};
}

}  // namespace dem::testing
