#include "tools/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace sspc::tools {

namespace {

template <class T>
std::string chars_of(T value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace

std::string json_quote(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out += '"';
  for (const char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (byte < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(byte));
          out += escaped;
        } else {
          out += ch;  // UTF-8 passes through unchanged
        }
    }
  }
  out += '"';
  return out;
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  return chars_of(value);
}

void JsonObjectWriter::begin_field(std::string_view key) {
  if (!body_.empty()) body_ += ',';
  body_ += json_quote(key);
  body_ += ':';
}

JsonObjectWriter& JsonObjectWriter::add_string(std::string_view key, std::string_view value) {
  begin_field(key);
  body_ += json_quote(value);
  return *this;
}

JsonObjectWriter& JsonObjectWriter::add_number(std::string_view key, double value) {
  begin_field(key);
  body_ += json_number(value);
  return *this;
}

JsonObjectWriter& JsonObjectWriter::add_integer(std::string_view key, std::int64_t value) {
  begin_field(key);
  body_ += chars_of(value);
  return *this;
}

JsonObjectWriter& JsonObjectWriter::add_unsigned(std::string_view key, std::uint64_t value) {
  begin_field(key);
  body_ += chars_of(value);
  return *this;
}

JsonObjectWriter& JsonObjectWriter::add_bool(std::string_view key, bool value) {
  begin_field(key);
  body_ += value ? "true" : "false";
  return *this;
}

JsonObjectWriter& JsonObjectWriter::add_null(std::string_view key) {
  begin_field(key);
  body_ += "null";
  return *this;
}

JsonObjectWriter& JsonObjectWriter::add_object(std::string_view key, const JsonObjectWriter& value) {
  begin_field(key);
  body_ += value.str();
  return *this;
}

JsonObjectWriter& JsonObjectWriter::add_raw(std::string_view key, std::string_view json) {
  begin_field(key);
  body_ += json;
  return *this;
}

std::string JsonObjectWriter::str() const { return "{" + body_ + "}"; }

JsonObjectWriter& JsonObjectWriter::add_objects(std::string_view key,
                                                std::span<const JsonObjectWriter> values) {
  begin_field(key);
  body_ += '[';
  for (std::size_t i = 0; i < values.size(); ++i) body_ += (i ? "," : "") + values[i].str();
  body_ += ']';
  return *this;
}

JsonObjectWriter& JsonObjectWriter::add_numbers(std::string_view key, std::span<const double> values) {
  begin_field(key);
  body_ += '[';
  for (std::size_t i = 0; i < values.size(); ++i) body_ += (i ? "," : "") + json_number(values[i]);
  body_ += ']';
  return *this;
}

JsonObjectWriter& JsonObjectWriter::add_strings(std::string_view key, std::span<const std::string> values) {
  begin_field(key);
  body_ += '[';
  for (std::size_t i = 0; i < values.size(); ++i) body_ += (i ? "," : "") + json_quote(values[i]);
  body_ += ']';
  return *this;
}

}  // namespace sspc::tools
