// Strict command-line parsing every coop tool shares: a value must be the whole word ("10x" is
// not 10), and every error names the flag. C++14: the robot program includes it too.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "coop_tool.hpp"

namespace coop {
namespace tool {

/// A bad or unknown option: the tool prints it with its usage text and exits kExitUsage.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Walks the words of a command line, argv[0] excluded.
class Args {
 public:
  Args(int argc, const char* const* argv) : words_(argv + (argc > 0 ? 1 : 0), argv + argc) {}
  explicit Args(std::vector<std::string> words) : words_(std::move(words)) {}

  bool done() const { return next_ >= words_.size(); }
  const std::string& next() { return words_.at(next_++); }
  /// The word after `flag`; a flag at the end of the line is an error.
  const std::string& value(const std::string& flag) {
    if (done()) throw UsageError(flag + ": missing value");
    return next();
  }

 private:
  std::vector<std::string> words_;
  std::size_t next_ = 0;
};

inline std::uint64_t parse_u64(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || text[0] == '+' || *end != '\0' || errno == ERANGE)
    throw UsageError(flag + ": expected a non-negative integer, got '" + text + "'");
  return n;
}

/// An integer in [min, max].
inline long long parse_integer(const std::string& flag, const std::string& text, long long min,
                               long long max) {
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || n < min || n > max)
    throw UsageError(flag + ": expected an integer in " + std::to_string(min) + ".." +
                     std::to_string(max) + ", got '" + text + "'");
  return n;
}

namespace detail {
/// True if `text` is one finite number, the whole word.
inline bool whole_number(const std::string& text, double* x) {
  char* end = nullptr;
  *x = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(*x);
}
}  // namespace detail

/// Any finite number.
inline double parse_number(const std::string& flag, const std::string& text) {
  double x = 0.0;
  if (!detail::whole_number(text, &x))
    throw UsageError(flag + ": expected a number, got '" + text + "'");
  return x;
}

inline double parse_positive(const std::string& flag, const std::string& text) {
  double x = 0.0;
  if (!detail::whole_number(text, &x) || !(x > 0.0))
    throw UsageError(flag + ": expected a positive number, got '" + text + "'");
  return x;
}

/// "A<sep>B", e.g. "9x6" or "0.5,-0.25": the two halves as given; an error unless there are two.
inline std::pair<std::string, std::string> split_pair(const std::string& flag,
                                                      const std::string& text, char sep,
                                                      const std::string& form) {
  const std::size_t at = text.find(sep);
  if (at == std::string::npos || at == 0 || at + 1 == text.size() ||
      text.find(sep, at + 1) != std::string::npos)
    throw UsageError(flag + ": expected " + form + ", got '" + text + "'");
  return {text.substr(0, at), text.substr(at + 1)};
}

/// --help / -h (usage and the exit codes) and --version, the same in every tool: prints to
/// standard output and exits 0. Returns for any other word.
inline void exit_if_help_or_version(const std::string& word, const char* name, const char* usage) {
  if (word == "--help" || word == "-h") {
    std::printf("%s%s", usage, kExitCodesHelp);
  } else if (word == "--version") {
    std::printf("%s\n", version_line(name).c_str());
  } else {
    return;
  }
  std::exit(kExitOk);
}

/// `parse(words)` over argv; a UsageError goes to `fail(message)`, which prints it with the
/// tool's usage and exits kExitUsage.
template <class Parse, class Fail>
auto parse_or_fail(int argc, const char* const* argv, Parse parse, Fail fail) {
  Args words(argc, argv);
  decltype(parse(words)) options{};
  try {
    options = parse(words);
  } catch (const UsageError& e) {
    fail(e.what());
  }
  return options;
}

}  // namespace tool
}  // namespace coop
