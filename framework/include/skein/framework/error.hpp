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

// A user's value as an error message may show it: in single quotes, every byte that is
// not printable UTF-8 text written as \xNN, and a value longer than 60 characters cut
// to its first 60 with "..." and its length in bytes ('aaaa...' (5000 bytes)), so that
// binary input and megabyte scalars never reach the terminal raw.
std::string quote_input(std::string_view value);
// The same without the quotes and with the given cut, for names in the message's
// prefix (file names, key paths).
std::string printable_input(std::string_view value, std::size_t max_characters = 60);
// A file or directory name as a message shows it: quoted like quote_input, but cut
// only past 200 characters, because a path is what the user needs to find the file
// and build or CI trees easily pass 60.
std::string quote_path(std::string_view path);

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
