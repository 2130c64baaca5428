// basin/core/error.hpp — errors by kind (STYLE.md):
//   * bad arguments and wrong sizes at an API boundary → std::invalid_argument;
//   * bad files (missing, empty, malformed, hostile) → basin::FileError, whose message
//     names the file and the offending value;
//   * numerical trouble inside a cost → +inf or false, never an exception.
// The CLI turns exceptions into one-line messages and exit codes (2 usage, 1 failure).
#pragma once

#include <stdexcept>
#include <string>

namespace basin {

class FileError : public std::runtime_error {
 public:
  FileError(const std::string& path, const std::string& what)
      : std::runtime_error(path + ": " + what), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace basin
