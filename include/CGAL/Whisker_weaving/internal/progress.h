// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_PROGRESS_H
#define CGAL_WHISKER_WEAVING_INTERNAL_PROGRESS_H

// Progress lines of a long call, at most one per interval (internal).

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <functional>
#include <string>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

// Sends printf-formatted lines to `sink` (when set), at most one per
// `interval` seconds, the first one `interval` seconds after construction:
// a call that ends within the interval says nothing.
class Progress_lines {
 public:
  Progress_lines(std::function<void(const std::string&)> sink, double interval)
      : sink_(std::move(sink)), interval_(interval), start_(std::chrono::steady_clock::now()) {}

  // seconds since construction
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  // true when a line may be sent now (then the next one waits an interval):
  // compute what the line needs only then
  bool due() {
    if (!sink_) return false;
    const double t = elapsed();
    if (t - last_ < interval_) return false;
    last_ = t;
    return true;
  }

  // sends a line, whatever the interval (call after `due()`)
  void say(const char* format, ...)
#if defined(__GNUC__)
      __attribute__((format(printf, 2, 3)))
#endif
  {
    if (!sink_) return;
    char line[256];
    va_list args;
    va_start(args, format);
    std::vsnprintf(line, sizeof line, format, args);
    va_end(args);
    sink_(line);
  }

 private:
  std::function<void(const std::string&)> sink_;
  double interval_;
  std::chrono::steady_clock::time_point start_;
  double last_ = 0;
};

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif  // CGAL_WHISKER_WEAVING_INTERNAL_PROGRESS_H
