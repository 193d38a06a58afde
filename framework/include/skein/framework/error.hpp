#pragma once
// Errors skein throws. Two kinds matter to a caller:
//  - InputError: the user gave something invalid (scenario file, option, command
//    line). The message says what, where (file:line, key) and what would be valid;
//    the `skein` tool prints it on one line and exits with status 2.
//  - Error: anything else skein detects (a broken invariant, an I/O failure).
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace skein {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InputError : public Error {
 public:
  using Error::Error;
};

// "a, b, c" — used by every error that lists the valid choices.
std::string join(const std::vector<std::string>& items, std::string_view separator = ", ");

// Always-on invariant check: a violated invariant is a bug in skein, not bad input.
[[noreturn]] void invariant_failed(const char* condition, const char* file, int line,
                                   std::string_view message);

}  // namespace skein

#define SKEIN_ASSERT(condition, message)                                  \
  do {                                                                    \
    if (!(condition)) {                                                   \
      ::skein::invariant_failed(#condition, __FILE__, __LINE__, message); \
    }                                                                     \
  } while (false)
