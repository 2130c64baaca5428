// Shared by the loaders' hostile-input tests: write a text, load it, and check the refusal.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"

namespace basin::formats::test {

/// A fresh scratch folder under the system's temporary folder.
inline std::string scratch(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("basin_test_formats_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

/// `load(path)` must refuse `path` with a basin::FileError of one line that names the file
/// and contains `needle` (the field or the defect).
inline void expect_refused(const std::function<void(const std::string&)>& load, const std::string& path,
                           const std::string& needle) {
  try {
    load(path);
    ADD_FAILURE() << "accepted; expected an error naming '" << needle << "'";
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.rfind(path, 0), 0u) << what;  // the message begins with the file
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

/// `text` written to `path`, then expect_refused.
inline void expect_text_refused(const std::function<void(const std::string&)>& load, const std::string& path,
                                const std::string& text, const std::string& needle) {
  write_file_atomic(path, text);
  expect_refused(load, path, needle);
}

}  // namespace basin::formats::test
