// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// A temporary folder for the writer tests, and the count of the writers'
// staged temporaries left in it.
#ifndef WW_TEST_UTIL_FILES_H
#define WW_TEST_UTIL_FILES_H

#include <cstddef>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>

namespace ww_test {

/// a fresh folder under the system's temporary folder, removed with its content at the end
struct Temp_dir {
  std::filesystem::path dir;
  explicit Temp_dir(const std::string& name) {
    std::random_device rd;
    dir = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(rd()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~Temp_dir() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  Temp_dir(const Temp_dir&) = delete;
  Temp_dir& operator=(const Temp_dir&) = delete;
  /// the staged temporaries (`.ww-tmp-*`) anywhere under the folder
  std::size_t count_temporaries() const {
    std::size_t n = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
      if (e.path().filename().string().find(".ww-tmp-") != std::string::npos) ++n;
    return n;
  }
};

}  // namespace ww_test

#endif
