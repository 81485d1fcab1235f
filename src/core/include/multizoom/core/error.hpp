#pragma once
/// Error types shared by every component. Bad input (configuration, files, command line) is an
/// InputError and ends the program with exit status 2; a failure during a run is a RunError (1).
#include <stdexcept>
#include <string>

namespace multizoom {

/// Invalid user input: the message names the file, key or dataset and what is wrong. Exit status 2.
class InputError : public std::runtime_error {
 public:
  /// Builds the error from a complete, user-facing message.
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// A failure while running (I/O error on output, numerical breakdown). Exit status 1.
class RunError : public std::runtime_error {
 public:
  /// Builds the error from a complete, user-facing message.
  explicit RunError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace multizoom
