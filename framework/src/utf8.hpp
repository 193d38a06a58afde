#pragma once
// UTF-8 decoding for the framework's input checks and messages (private).
#include <cstddef>
#include <string>
#include <string_view>

namespace skein::text {

// The code point of the well-formed UTF-8 sequence starting at text[at] and its length
// in bytes; length 0 for a byte that does not start one (overlong forms, surrogates and
// values past U+10FFFF are not well formed).
struct Utf8Char {
  char32_t code_point = 0;
  std::size_t length = 0;
};
Utf8Char decode_utf8(std::string_view text, std::size_t at);

// "\xNN" for a byte shown in a message.
std::string hex_byte(unsigned char byte);

}  // namespace skein::text
