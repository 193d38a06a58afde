#include "skein/framework/error.hpp"
#include "utf8.hpp"

#include <string>

namespace skein {

namespace text {

Utf8Char decode_utf8(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(at);
  if (lead < 0x80) return {lead, 1};
  std::size_t length = 0;
  char32_t code_point = 0;
  char32_t smallest = 0;
  if ((lead & 0xE0) == 0xC0) {
    length = 2, code_point = lead & 0x1F, smallest = 0x80;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3, code_point = lead & 0x0F, smallest = 0x800;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4, code_point = lead & 0x07, smallest = 0x10000;
  } else {
    return {};
  }
  if (at + length > text.size()) return {};
  for (std::size_t i = 1; i < length; ++i) {
    if ((byte(at + i) & 0xC0) != 0x80) return {};
    code_point = (code_point << 6) | (byte(at + i) & 0x3F);
  }
  if (code_point < smallest || code_point > 0x10FFFF ||
      (code_point >= 0xD800 && code_point <= 0xDFFF)) {
    return {};
  }
  return {code_point, length};
}

std::string hex_byte(unsigned char byte) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  return std::string("\\x") + kDigits[byte >> 4] + kDigits[byte & 0xF];
}

}  // namespace text

namespace {

using text::decode_utf8;
using text::hex_byte;
using text::Utf8Char;

constexpr std::size_t kMaxShownCharacters = 60;
constexpr std::size_t kMaxShownPathCharacters = 200;

// Characters a terminal shows as themselves: printable ASCII and UTF-8 past the C1
// controls, without the invisible direction and line-separator controls that could
// make a message read differently from what it says.
bool shows_as_itself(char32_t c) {
  if (c < 0x80) return c >= 0x20 && c < 0x7F;
  if (c < 0xA0) return false;
  return !(c == 0x061C || c == 0x200E || c == 0x200F || (c >= 0x2028 && c <= 0x202E) ||
           (c >= 0x2066 && c <= 0x2069) || c == 0xFEFF);
}

struct Shown {
  std::string text;
  bool cut = false;
};
Shown show(std::string_view value, std::size_t max_characters) {
  Shown out;
  for (std::size_t at = 0; at < value.size();) {
    if (out.text.size() >= max_characters) {
      out.text += "...";
      out.cut = true;
      return out;
    }
    const Utf8Char c = decode_utf8(value, at);
    if (c.length > 0 && shows_as_itself(c.code_point)) {
      out.text.append(value.substr(at, c.length));
      at += c.length;
    } else {
      out.text += hex_byte(static_cast<unsigned char>(value[at]));
      ++at;
    }
  }
  return out;
}

std::string quoted(std::string_view value, std::size_t max_characters) {
  const Shown shown = show(value, max_characters);
  std::string out = "'" + shown.text + "'";
  if (shown.cut) out += " (" + std::to_string(value.size()) + " bytes)";
  return out;
}

}  // namespace

std::string printable_input(std::string_view value, std::size_t max_characters) {
  return show(value, max_characters).text;
}

std::string quote_input(std::string_view value) { return quoted(value, kMaxShownCharacters); }

std::string quote_path(std::string_view path) { return quoted(path, kMaxShownPathCharacters); }

}  // namespace skein
