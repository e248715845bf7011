#pragma once
// Builds one JSON object, field by field, for the machine-readable output of
// the subcommands. Numbers are written in the shortest form that reads back
// to the same double; NaN and infinities, which JSON cannot express, become
// null. Keys are written as given: the caller keeps them unique.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace sspc::tools {

class JsonObjectWriter {
 public:
  JsonObjectWriter& add_string(std::string_view key, std::string_view value);
  JsonObjectWriter& add_number(std::string_view key, double value);
  JsonObjectWriter& add_integer(std::string_view key, std::int64_t value);
  JsonObjectWriter& add_unsigned(std::string_view key, std::uint64_t value);
  JsonObjectWriter& add_bool(std::string_view key, bool value);
  JsonObjectWriter& add_null(std::string_view key);
  // Nests a finished object as the value of `key`.
  JsonObjectWriter& add_object(std::string_view key, const JsonObjectWriter& value);
  // Nests JSON text another writer made (a whole object or array) as is.
  JsonObjectWriter& add_raw(std::string_view key, std::string_view json);
  JsonObjectWriter& add_objects(std::string_view key, std::span<const JsonObjectWriter> values);
  JsonObjectWriter& add_numbers(std::string_view key, std::span<const double> values);
  JsonObjectWriter& add_strings(std::string_view key, std::span<const std::string> values);

  // The object as compact JSON text, without a trailing newline.
  std::string str() const;

 private:
  void begin_field(std::string_view key);

  std::string body_;
};

// `text` as a quoted JSON string literal.
std::string json_quote(std::string_view text);
// `value` as a JSON number (shortest round-trip form), or null.
std::string json_number(double value);

}  // namespace sspc::tools
