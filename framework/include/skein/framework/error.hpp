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

// A number for a message, to six significant digits ("942.478", "1e+300": not the 301
// digits std::to_string prints for 1e300; "inf", "nan").
std::string number_text(double value);

// A user's text for a message: at most `max_chars` characters (longer text is cut and
// says how long it was), control and non-ASCII bytes shown as \xNN, so that a binary
// file or a pasted blob never reaches the terminal raw.
std::string quoted_input(std::string_view text, std::size_t max_chars = 60);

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
