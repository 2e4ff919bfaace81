#pragma once
// The ULog type system: basic types, format definitions ('F' messages: `name:type field;...`
// with fixed arrays, nested formats and `_padding` fields) and their flattening into scalar
// leaves at byte offsets, plus the typed key/value decoding of info and parameter messages.
// Everything here works on bytes that the caller has bounds-checked; nothing reads past a span.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace flemc {

/// Largest message payload [bytes]: the size field has 16 bits, so no format can be larger.
inline constexpr std::size_t kULogMaxMessageBytes = 65535;

/// Basic field types of the ULog format; kNested refers to another format by name.
enum class ULogBasicType {
  kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kInt64, kUInt64,
  kFloat, kDouble, kBool, kChar, kNested
};

/// Size in bytes of a basic type (0 for kNested, whose size comes from its format).
std::size_t ulogBasicTypeSize(ULogBasicType type);

/// One field of a format definition, e.g. `float[4] q`.
struct ULogField {
  std::string type_name;          ///< as written: "float", "uint64_t", or a nested format name
  ULogBasicType type = ULogBasicType::kUInt8;
  std::string name;               ///< field name, e.g. "q"
  bool is_array = false;          ///< written as type[N]
  std::size_t array_size = 0;     ///< N of type[N] (N = 0 occurs: empty info strings)
  bool is_padding = false;        ///< name starts with "_padding": its bytes are ignored

  /// Number of elements: N for an array, 1 for a scalar.
  std::size_t count() const { return is_array ? array_size : 1; }
};

/// A format definition 'F': `name:type0 field0;type1 field1;...`.
struct ULogFormat {
  std::string name;
  std::vector<ULogField> fields;
};

/// Value of an info 'I' / multi-info 'M' / parameter entry, decoded by its declared type.
struct ULogValue {
  std::string type_name;  ///< declared type, e.g. "char[40]", "int32_t", "float"
  std::string text;       ///< char arrays as text; numbers printed in full precision
  double number = 0.0;    ///< numeric value (0 for text)
  bool is_text = false;   ///< true for char arrays
};

/// A scalar leaf of a flattened format: where it lies and how it is encoded.
struct ULogLeaf {
  std::size_t offset = 0;  ///< byte offset inside the message data
  ULogBasicType type = ULogBasicType::kUInt8;
};

/// A format flattened into its numeric scalars (char arrays and padding left out).
struct ULogLayout {
  std::size_t size = 0;      ///< full size of the format [bytes]
  std::size_t min_size = 0;  ///< size without a trailing top-level padding field [bytes]
  std::optional<std::size_t> timestamp_offset;  ///< top-level `uint64_t timestamp`
  std::vector<ULogLeaf> leaves;
  std::vector<std::string> names;  ///< paths: `q[0]`, `esc[1].esc_rpm`, ...
};

/// True for a non-empty [A-Za-z0-9_]+ name.
bool isULogIdentifier(std::string_view s);

/// Parses a format definition; nullopt when malformed.
std::optional<ULogFormat> parseULogFormat(std::string_view text);

/// Parses a typed key "type name" or "type[N] name"; nullopt when malformed.
std::optional<ULogField> parseULogTypedName(std::string_view text);

/// Decodes an info/parameter value by its key's declared type; nullopt when the byte count
/// does not fit a numeric type or the type is nested.
std::optional<ULogValue> decodeULogValue(const ULogField& key, std::span<const std::uint8_t> bytes);

/// How much of a layout buildULogLayout() makes.
enum class ULogLayoutDetail {
  kLeaves,     ///< sizes, timestamp offset, every leaf and its name
  kSizesOnly,  ///< sizes and timestamp offset only (a topic that is counted, not decoded)
};

/// Flattens format `name` of `formats`; nullopt (and `error` says why) when a nested format is
/// missing, the nesting is deeper than 8 levels (a self-referencing format) or the format is
/// larger than a message can be. The work is bounded by the format's byte size: nested
/// elements of size 0 hold no leaf and are not walked.
std::optional<ULogLayout> buildULogLayout(const std::map<std::string, ULogFormat>& formats,
                                          const std::string& name, std::string& error,
                                          ULogLayoutDetail detail = ULogLayoutDetail::kLeaves);

/// Little-endian loads: an unsigned integer of `bytes` bytes (<= 8), a scalar as double.
std::uint64_t loadULogUnsigned(const std::uint8_t* p, std::size_t bytes);
double loadULogScalar(const std::uint8_t* p, ULogBasicType type);

/// Text of a char array, up to the first NUL if a writer padded with NULs.
std::string ulogText(std::span<const std::uint8_t> bytes);

}  // namespace flemc
