#pragma once
// Per-point attributes as io/ moves them: a list of named fields, each
// with the scalar type the input stores it in and a kind that says how it
// may be coded, and one column of native little-endian values per field.
// Native columns keep a LAS point's 30-odd attribute bytes at their size in
// memory and in bucket files, and give every value back exactly (a u64 or
// an i64 beyond 2^53 too); get() and set() convert through double for the
// math.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sspc::io {

// Pinned values: containers and bucket files store them.
enum class ScalarType : std::uint8_t {
  U8 = 1, I8 = 2, U16 = 3, I16 = 4, U32 = 5, I32 = 6, U64 = 7, I64 = 8, F32 = 9, F64 = 10,
};
std::size_t scalar_size(ScalarType type);
// "uint8", "int16", "float32", ...; from_name takes these and PLY's
// and PCD's spellings ("uchar", "ushort", "float", "double", ...).
const char* scalar_type_name(ScalarType type);
std::optional<ScalarType> scalar_type_from_name(std::string_view name);
std::optional<ScalarType> scalar_type_from_code(std::uint8_t code);
bool is_integer(ScalarType type);
// One little-endian value of `type` at `p`, as a double (exact but for
// 64-bit integers beyond 2^53); and its store, rounded to nearest and
// clamped to the type's range for integers.
double load_scalar(ScalarType type, const std::uint8_t* p);
void store_scalar(ScalarType type, std::uint8_t* p, double value);
// The range a value of `type` may take: values outside it (and NaN in an
// integer field) cannot be stored.
double scalar_min(ScalarType type);
double scalar_max(ScalarType type);

// Pinned values. A continuous attribute (intensity, colour, GPS time, scan
// angle) may be coded lossily within a step and be interpolated; a
// categorical one (classes, flags, returns, ids) is never averaged: every
// value given back is a value the input had.
enum class AttributeKind : std::uint8_t { Continuous = 0, Categorical = 1 };
const char* attribute_kind_name(AttributeKind kind);

struct AttributeField {
  std::string name;  // canonical snake_case (canonical_attribute_name)
  ScalarType type = ScalarType::F32;
  AttributeKind kind = AttributeKind::Continuous;
  bool operator==(const AttributeField&) const = default;
};

// The canonical snake_case name of an attribute as formats and tools spell
// it: "Intensity", "scalar_Intensity", "reflectance" -> "intensity";
// "GpsTime", "gps_time", "time" -> "gps_time"; "ReturnNumber" ->
// "return_number"; "r"/"red"/"diffuse_red" -> "red"; any other name is put
// in snake_case ("PointSourceId" -> "point_source_id", "My Field" ->
// "my_field").
std::string canonical_attribute_name(std::string_view spelled);
// The kind of a canonical name: the known continuous ones (intensity, red,
// green, blue, nir, gps_time, scan_angle) and categorical ones (the LAS
// classes, flags, returns and ids) by name; any other by type: floats are
// continuous, integers categorical.
AttributeKind default_attribute_kind(std::string_view canonical, ScalarType type);
AttributeField make_attribute_field(std::string_view spelled, ScalarType type);

// Throws Corrupted naming `where` when two fields share a name (a file
// whose fields cannot be told apart).
void check_unique_names(const std::vector<AttributeField>& fields, const std::string& where);

class AttributeTable {
 public:
  AttributeTable() = default;
  explicit AttributeTable(std::vector<AttributeField> fields);

  const std::vector<AttributeField>& fields() const { return fields_; }
  std::size_t field_count() const { return fields_.size(); }
  bool has_fields() const { return !fields_.empty(); }
  // Field index of a canonical name, or none.
  std::optional<std::size_t> find(std::string_view name) const;
  std::size_t size() const { return size_; }  // points

  // Point `point` of field `field` as a double (exact for every type but
  // 64-bit integers beyond 2^53).
  double get(std::size_t field, std::size_t point) const;
  // get() of the first `count` points (at most size(); Internal otherwise),
  // the field's type looked at once.
  std::vector<double> column_values(std::size_t field, std::size_t count) const;
  // get() of points [first, first + count) (within size(); Internal otherwise).
  std::vector<double> column_values(std::size_t field, std::size_t first, std::size_t count) const;
  // The largest |get()| of a field over all points (0 for none).
  double largest_magnitude(std::size_t field) const;
  // Stores `value` converted to the field's type: rounded to nearest for
  // integers, which must already be in range (check_value).
  void set(std::size_t field, std::size_t point, double value);
  // set() at every point i with values[i] (size() of them; Internal
  // otherwise), the field's type looked at once.
  void set_column(std::size_t field, std::span<const double> values);
  // set() at every point with one value.
  void fill(std::size_t field, double value);
  // A column's bytes, size() values. The mutable form unfolds a folded
  // column first; the const form throws Internal on one (see fold_repeats).
  std::span<const std::uint8_t> column(std::size_t field) const;
  std::span<std::uint8_t> column(std::size_t field);

  // From now on, while every value a column holds is the same, the column
  // keeps that value once rather than size() copies; a different value
  // unfolds it. A tile read back from its bucket files holds many such
  // columns (LAS formats carry fields no scanner fills), and it is the
  // tiles in flight that set the peak memory of a compression. Only for a
  // table that holds no point yet.
  void fold_repeats();
  // The value every point of `field` holds, when the column is folded and
  // not empty; none otherwise (an unfolded column may still be uniform).
  std::optional<double> folded_value(std::size_t field) const;

  // Room for `points` points in every unfolded column.
  void reserve(std::size_t points);
  // Resizes every column (new values are zero).
  void resize(std::size_t points);
  // Drops the values, keeps the fields.
  void clear() { resize(0); }
  // Appends point i of `from`, whose fields must be the same.
  void append(const AttributeTable& from, std::size_t i);
  // Appends every point of `from`, whose fields must be the same.
  void append_all(const AttributeTable& from);
  // Row k becomes what row order[k] was; `order` must be a permutation of
  // [0, size()) (Internal otherwise). A folded column stays folded.
  void reorder(std::span<const std::uint32_t> order);
  // Whether point a's values go before point b's, field after field by
  // their stored bytes: an order of points by their values alone, which
  // tells apart points the coordinates cannot (not an order by magnitude).
  bool values_before(std::size_t a, std::size_t b) const;

  // One point's values packed field after field, as bucket files hold
  // them: row_size() bytes.
  std::size_t row_size() const { return row_size_; }
  void write_row(std::size_t point, std::uint8_t* out) const;
  void append_row(const std::uint8_t* in);

 private:
  std::vector<AttributeField> fields_;
  std::vector<std::size_t> widths_;
  // Bytes of value `point` of `field`, wherever the column keeps it.
  const std::uint8_t* value_bytes(std::size_t field, std::size_t point) const;
  // Appends one value's bytes to `field`, which holds `held` values,
  // keeping the column folded while they repeat its value.
  void append_value(std::size_t field, const std::uint8_t* value, std::size_t held);
  // Writes out the `held` copies of a folded column's value.
  void unfold(std::size_t field, std::size_t held);

  std::vector<std::vector<std::uint8_t>> columns_;
  std::vector<bool> folded_;  // per field: columns_ holds one value for all
  std::size_t row_size_ = 0;
  std::size_t size_ = 0;
};

// Throws Corrupted naming `where` (the file and point) when `value`
// cannot be stored in `field`: NaN or infinite in any field, out of the
// type's range in an integer one. Every stored value is therefore finite.
void check_value(const AttributeField& field, double value, const std::string& where);

}  // namespace sspc::io
