#include "io/attribute_blob.hpp"

#include <algorithm>

#include <cmath>

#include "error/error.hpp"
#include "io/byte_cursor.hpp"

namespace sspc::io {
namespace {

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > kMaxAttributeNameBytes) return false;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x21 || u > 0x7E) return false;
  }
  return true;
}

}  // namespace

std::vector<std::uint8_t> serialize_attribute_blob(const std::vector<StoredAttribute>& attributes) {
  if (attributes.empty() || attributes.size() > kMaxStoredAttributes)
    throw Error(ErrorCode::InvalidArgument, "attribute blob: " + std::to_string(attributes.size()) +
                                                " attributes (1 to 1024 can be stored)");
  ByteAppender out;
  out.put<std::uint8_t>(kAttributeBlobVersion);
  out.put<std::uint16_t>(static_cast<std::uint16_t>(attributes.size()));
  for (const StoredAttribute& a : attributes) {
    const bool continuous = a.field.kind == AttributeKind::Continuous;
    if (!valid_name(a.field.name))
      throw Error(ErrorCode::InvalidArgument, "attribute blob: name \"" + a.field.name + "\" cannot be stored");
    if (continuous ? !(std::isfinite(a.step) && a.step > 0) : a.step != 0)
      throw Error(ErrorCode::InvalidArgument, "attribute blob: " + a.field.name + ": step " + std::to_string(a.step));
    out.put<std::uint8_t>(static_cast<std::uint8_t>(a.field.name.size()));
    out.append({reinterpret_cast<const std::uint8_t*>(a.field.name.data()), a.field.name.size()});
    out.put<std::uint8_t>(static_cast<std::uint8_t>(a.field.type));
    out.put<std::uint8_t>(static_cast<std::uint8_t>(a.field.kind));
    out.put<std::uint8_t>(a.coder);
    if (a.adaptive && !continuous)
      throw Error(ErrorCode::InvalidArgument, "attribute blob: " + a.field.name + ": only continuous attributes adapt");
    out.put<double>(a.step);
    out.put<std::uint8_t>(a.adaptive ? 1 : 0);
  }
  return std::move(out.bytes());
}

std::vector<StoredAttribute> parse_attribute_blob(std::span<const std::uint8_t> bytes, const std::string& name) {
  ByteCursor in(bytes, name + ": attribute blob", 0);
  const auto fail = [&](ErrorCode code, const std::string& what) { throw Error(code, in.where() + what); };
  const auto version = in.get<std::uint8_t>("attribute blob version");
  if (version != kAttributeBlobVersion)
    fail(ErrorCode::VersionUnsupported, "attribute blob version " + std::to_string(version) + " (this build reads 1)");
  const auto count = in.get<std::uint16_t>("attribute count");
  if (count == 0 || count > kMaxStoredAttributes) fail(ErrorCode::Corrupted, std::to_string(count) + " attributes");
  std::vector<StoredAttribute> out;
  for (std::size_t i = 0; i < count; ++i) {
    StoredAttribute a;
    const auto length = in.get<std::uint8_t>("attribute name length");
    const auto raw = in.take(length, "attribute name");
    a.field.name.assign(raw.begin(), raw.end());
    if (!valid_name(a.field.name)) fail(ErrorCode::Corrupted, "attribute " + std::to_string(i) + ": bad name");
    const auto type = scalar_type_from_code(in.get<std::uint8_t>("scalar type"));
    if (!type) fail(ErrorCode::Corrupted, a.field.name + ": unknown scalar type");
    a.field.type = *type;
    const auto kind = in.get<std::uint8_t>("attribute kind");
    if (kind > 1) fail(ErrorCode::Corrupted, a.field.name + ": unknown kind " + std::to_string(kind));
    a.field.kind = static_cast<AttributeKind>(kind);
    a.coder = in.get<std::uint8_t>("attribute coder");
    a.step = in.get<double>("attribute step");
    const bool continuous = a.field.kind == AttributeKind::Continuous;
    if (continuous ? !(std::isfinite(a.step) && a.step > 0) : a.step != 0)
      fail(ErrorCode::Corrupted, a.field.name + ": step " + std::to_string(a.step));
    const auto flags = in.get<std::uint8_t>("attribute flags");
    if ((flags & ~1u) != 0 || ((flags & 1u) && !continuous))
      fail(ErrorCode::Corrupted, a.field.name + ": reserved flags set");
    a.adaptive = (flags & 1u) != 0;
    out.push_back(std::move(a));
  }
  if (in.remaining() != 0) fail(ErrorCode::Corrupted, std::to_string(in.remaining()) + " bytes after the attributes");
  std::vector<AttributeField> fields;
  for (const StoredAttribute& a : out) fields.push_back(a.field);
  try {
    check_unique_names(fields, name + ": attribute blob");
  } catch (const Error& e) {
    throw Error(ErrorCode::Corrupted, e.what());
  }
  return out;
}

std::vector<std::uint8_t> encode_attribute_section(const std::vector<CodedAttributeStream>& streams) {
  ByteAppender out;
  out.put<std::uint16_t>(static_cast<std::uint16_t>(streams.size()));
  for (const CodedAttributeStream& s : streams) {
    if (s.bytes.size() > 0xFFFFFFFFu) throw Error(ErrorCode::LimitExceeded, "attribute stream over 4 GiB");
    out.put<std::uint16_t>(static_cast<std::uint16_t>(s.attribute));
    out.put<std::uint8_t>(s.step_exponent);
    out.put<std::uint32_t>(static_cast<std::uint32_t>(s.bytes.size()));
  }
  for (const CodedAttributeStream& s : streams) out.append(s.bytes);
  return std::move(out.bytes());
}

std::vector<AttributeStreamEntry> parse_attribute_section_head(std::span<const std::uint8_t> head,
                                                               std::uint64_t section_size,
                                                               const std::vector<StoredAttribute>& attributes,
                                                               const std::string& context) {
  const std::size_t attribute_count = attributes.size();
  ByteCursor in(head, context + ": attribute section", 0);
  const auto count = in.get<std::uint16_t>("attribute stream count");
  if (count > attribute_count)
    throw Error(ErrorCode::Corrupted, in.where() + std::to_string(count) + " attribute streams, the file has " +
                                          std::to_string(attribute_count) + " attributes");
  std::vector<AttributeStreamEntry> out(count);
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < count; ++i) {
    out[i].attribute = in.get<std::uint16_t>("stream attribute");
    out[i].step_exponent = in.get<std::uint8_t>("stream step exponent");
    out[i].size = in.get<std::uint32_t>("stream size");
    if (out[i].attribute >= attribute_count || (i > 0 && out[i].attribute <= out[i - 1].attribute))
      throw Error(ErrorCode::Corrupted, in.where() + "stream " + std::to_string(i) + " names attribute " +
                                            std::to_string(out[i].attribute) + " out of order or range");
    if (out[i].step_exponent > kMaxStepExponent ||
        (out[i].step_exponent != 0 && !attributes[out[i].attribute].adaptive))
      throw Error(ErrorCode::Corrupted, in.where() + "stream " + std::to_string(i) + " has step exponent " +
                                            std::to_string(out[i].step_exponent));
    total += out[i].size;
  }
  const std::uint64_t rest = section_size - std::min<std::uint64_t>(section_size, in.position());
  if (total != rest)
    throw Error(rest < total ? ErrorCode::Truncated : ErrorCode::Corrupted,
                in.where() + "streams of " + std::to_string(total) + " bytes in " + std::to_string(rest));
  return out;
}

std::vector<AttributeStream> parse_attribute_section(std::span<const std::uint8_t> bytes,
                                                     const std::vector<StoredAttribute>& attributes,
                                                     const std::string& context) {
  const std::vector<AttributeStreamEntry> entries =
      parse_attribute_section_head(bytes, bytes.size(), attributes, context);
  std::vector<AttributeStream> out(entries.size());
  std::size_t at = 2 + 7 * entries.size();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    out[i] = {entries[i].attribute, entries[i].step_exponent, bytes.subspan(at, entries[i].size)};
    at += entries[i].size;
  }
  return out;
}

}  // namespace sspc::io
