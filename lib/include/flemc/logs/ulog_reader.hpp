#pragma once
// Native reader for PX4 ULog files (.ulg), the format documented at docs.px4.io ("ULog File
// Format"): a 16-byte header (magic, version, start timestamp) followed by a stream of messages
// [uint16 msg_size][uint8 msg_type][msg_size bytes], little endian.
//
// Handled messages: flag bits 'B' (incompatible flags, DATA_APPENDED with up to three appended
// offsets), formats 'F' (scalars, fixed arrays, nested message types, `_padding` fields),
// info 'I', multi-info 'M', parameters 'P', default parameters 'Q', subscriptions 'A'
// (multi_id = topic instance), removals 'R', data 'D', log strings 'L' and tagged 'C',
// sync markers 'S' and dropouts 'O'.
//
// Every subscription's data is decoded into columns per topic and instance: the top-level
// `timestamp` (uint64, microseconds since boot) kept exactly, and every other numeric scalar
// as a double column named by its path, arrays expanded (`q[0]`..`q[3]`), nested types joined
// by a dot (`esc[0].esc_rpm`). char arrays (strings) and `_padding` fields are not columns.
// 64-bit integers other than the timestamp lose precision above 2^53 when stored as double.
//
// Robustness: the reader never reads outside the file's bytes. A truncated file or a corrupted
// message ends the clean parse with a ULogIssue naming the byte offset and how much was
// parsed; the reader then looks for the next sync marker and resumes after it if one follows.
// The type system (formats, nested types, layouts) lives in ulog_format.hpp.
// Only a file that is not a ULog at all (unreadable, shorter than the header, wrong magic) or
// one whose flag bits demand features this reader does not know throws ULogError.
//
// Bounded work: what a file can make the reader build is bounded by its size and the stated
// limits of ULogReadOptions. Each format is flattened once (its layout shared by every
// subscription to it) and only for decoded topics; a filtered-out topic keeps its size and
// timestamp offset only. Zero-size nested elements (char[0] inside arrays) are not walked, so
// the work of a layout is bounded by its byte size. Decoded columns hold at most one double
// per data byte, and their total number over all topics is capped (max_decoded_columns).

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/logs/input_file.hpp"
#include "flemc/logs/ulog_format.hpp"

namespace flemc {

/// A file that cannot be read as a ULog at all (the message names the file and the reason).
class ULogError : public InputError {
 public:
  using InputError::InputError;
};

/// A parameter value change logged in the data section ('P' after the first subscription).
struct ULogParameterChange {
  std::uint64_t timestamp_us = 0;  ///< timestamp of the last data message before the change
  std::string name;
  double value = 0.0;
};

/// A default parameter 'Q'. default_types bit 0: system default, bit 1: current setup default.
struct ULogDefaultParameter {
  std::uint8_t default_types = 0;
  std::string name;
  double value = 0.0;
};

/// A logged text message 'L', or tagged 'C' (has_tag).
struct ULogLogMessage {
  std::uint8_t level = 0;          ///< ASCII '0' (emergency) .. '7' (debug), as logged
  bool has_tag = false;
  std::uint16_t tag = 0;
  std::uint64_t timestamp_us = 0;
  std::string text;
};

/// A dropout 'O': the logger lost `duration_ms` of data at this point.
struct ULogDropout {
  std::size_t file_offset = 0;     ///< byte offset of the dropout message
  std::uint64_t timestamp_us = 0;  ///< timestamp of the last data message before it
  std::uint16_t duration_ms = 0;
};

/// One topic instance (subscription name + multi_id) and its decoded data.
struct ULogTopic {
  std::string name;                         ///< uORB topic name, e.g. "vehicle_attitude"
  std::uint8_t multi_id = 0;                ///< instance (0 for the first)
  std::string format_name;                  ///< format the subscription names (== name)
  std::size_t message_count = 0;            ///< data messages received (decoded or not)
  std::size_t size_mismatch_count = 0;      ///< messages whose size did not fit the format
  std::vector<std::uint64_t> timestamp_us;  ///< top-level `timestamp` of each decoded message
  std::vector<std::string> column_names;    ///< flattened scalar field paths
  std::vector<std::vector<double>> columns; ///< columns[c][i]: field c of message i
  bool decoded = false;                     ///< false when filtered out or the format is unknown

  /// Index of a column by name, or -1.
  int columnIndex(std::string_view column_name) const;
  /// Column by name; throws std::out_of_range naming the topic and the column when absent.
  const std::vector<double>& column(std::string_view column_name) const;
  /// Timestamps in seconds relative to origin_us (0: seconds since boot), signed.
  std::vector<double> timesSeconds(std::uint64_t origin_us = 0) const;
};

/// What went wrong while parsing, with where.
struct ULogIssue {
  enum class Kind {
    kTruncated,        ///< a message extends past the end of the file (or of a segment)
    kCorrupted,        ///< an impossible message: unknown type, bad size, unknown msg_id, ...
    kResynchronised,   ///< parsing resumed after a sync marker following a corruption
    kBadDefinition,    ///< a format/info/parameter message that could not be decoded
    kUnknownFormat,    ///< a subscription names a format that is not defined (not decoded)
    kSizeMismatch,     ///< data message size does not match its format (message skipped)
  };
  Kind kind = Kind::kCorrupted;
  std::size_t offset = 0;  ///< byte offset in the file of the message concerned
  std::string message;     ///< full sentence for the user, naming the file and the offset
};

/// The flag bits message 'B'.
struct ULogFlagBits {
  bool present = false;
  std::array<std::uint8_t, 8> compat_flags{};
  std::array<std::uint8_t, 8> incompat_flags{};
  std::array<std::uint64_t, 3> appended_offsets{};
  /// incompat_flags[0] bit 0: data was appended at appended_offsets.
  bool dataAppended() const { return (incompat_flags[0] & 0x1u) != 0; }
};

/// A whole parsed log.
struct ULogData {
  std::string source;                       ///< file name (for messages)
  std::uint8_t version = 0;                 ///< header version byte
  std::uint64_t start_timestamp_us = 0;     ///< header timestamp: start of logging [us]
  ULogFlagBits flags;
  std::map<std::string, ULogFormat> formats;
  std::map<std::string, ULogValue> info;                       ///< 'I' by key name
  std::map<std::string, std::vector<ULogValue>> multi_info;    ///< 'M', continued pieces joined
  std::map<std::string, double> parameters;                    ///< first value of each 'P'
  std::vector<ULogParameterChange> parameter_changes;          ///< 'P' in the data section
  std::vector<ULogDefaultParameter> default_parameters;        ///< 'Q'
  std::vector<ULogTopic> topics;                               ///< in order of first subscription
  std::vector<ULogLogMessage> log_messages;
  std::vector<ULogDropout> dropouts;
  std::size_t sync_count = 0;               ///< sync markers seen
  std::size_t file_size = 0;                ///< bytes in the file
  std::size_t bytes_parsed = 0;             ///< bytes of header + valid messages consumed
  std::vector<ULogIssue> issues;            ///< empty for a clean file

  /// True when the whole file parsed without truncation or corruption.
  bool clean() const;
  /// Topic instance by name and multi_id, or nullptr.
  const ULogTopic* findTopic(std::string_view name, std::uint8_t multi_id = 0) const;
  /// All instances of a topic, ordered by multi_id.
  std::vector<const ULogTopic*> instances(std::string_view name) const;
  /// Sum of dropout durations [s].
  double totalDropoutSeconds() const;
};

/// Reader options. validate() names the broken rule.
struct ULogReadOptions {
  /// Topics whose data is decoded into columns; empty = all. Other topics are counted only.
  std::vector<std::string> topics;
  /// Resume after the next sync marker when a corrupted message is found (else stop there).
  bool resync_on_corruption = true;
  /// Issues of the same kind kept after this many (later ones only counted in the last).
  std::size_t max_issues_per_kind = 20;
  /// Columns decoded over all topic instances together [-]; a topic that would pass it is
  /// counted but not decoded (an issue says so). A large PX4 log decodes about 10 000.
  std::size_t max_decoded_columns = 200000;
  /// Largest file readULog() reads [bytes] (1 GiB: hours of a full PX4 log).
  std::size_t max_file_bytes = std::size_t{1} << 30;

  void validate() const;
};

/// Parses a ULog from memory; `source` names it in messages. Throws ULogError only when the
/// bytes are not a ULog (see the header comment); everything else is reported in issues.
ULogData parseULog(std::span<const std::uint8_t> bytes, std::string source,
                   const ULogReadOptions& options = {});

/// Reads and parses a .ulg file. Throws ULogError when it cannot be opened.
ULogData readULog(const std::string& path, const ULogReadOptions& options = {});

/// True when the bytes start with the ULog magic (used to tell ULog from CSV).
bool hasULogMagic(std::span<const std::uint8_t> bytes);

}  // namespace flemc
