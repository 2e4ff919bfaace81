#include "flemc/logs/ulog_reader.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace flemc {
namespace {

constexpr std::array<std::uint8_t, 7> kFileMagic{0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35};
constexpr std::array<std::uint8_t, 8> kSyncMagic{0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
constexpr std::size_t kFileHeaderBytes = 16;      // magic (7) + version (1) + timestamp (8)
constexpr std::size_t kMessageHeaderBytes = 3;    // uint16 msg_size + uint8 msg_type
constexpr std::size_t kFlagBitsBytes = 8 + 8 + 3 * 8;
constexpr std::uint8_t kIncompatDataAppendedMask = 0x1;
std::uint16_t loadU16(const std::uint8_t* p) { return static_cast<std::uint16_t>(loadULogUnsigned(p, 2)); }
std::uint64_t loadU64(const std::uint8_t* p) { return loadULogUnsigned(p, 8); }

// ---------------------------------------------------------------- the parser

struct Subscription {
  std::size_t topic_index = 0;
  std::shared_ptr<const ULogLayout> layout;  // null when the format could not be resolved
  bool active = true;
};

// A format's layout, built once and shared by every subscription to it; a failure is kept
// with the number of formats known then (formats defined later may resolve it).
struct CachedLayout {
  std::shared_ptr<const ULogLayout> layout;
  std::string error;
  std::size_t formats_known = 0;
};

class Parser {
 public:
  Parser(std::span<const std::uint8_t> bytes, ULogData& out, const ULogReadOptions& options)
      : bytes_(bytes), out_(out), options_(options) {}

  void run() {
    parseFileHeader();
    std::size_t pos = kFileHeaderBytes;
    out_.bytes_parsed = kFileHeaderBytes;
    bool first_message = true;
    while (pos < bytes_.size()) {
      const std::size_t segment_end = segmentEnd(pos);
      if (segment_end - pos < kMessageHeaderBytes) {
        if (segment_end == bytes_.size()) {
          addIssue(ULogIssue::Kind::kTruncated, pos,
                   "the last " + std::to_string(segment_end - pos) +
                       " bytes do not hold a whole message header");
          break;
        }
        pos = segment_end;  // partial header before appended data: skip to it
        continue;
      }
      const std::size_t size = loadU16(bytes_.data() + pos);
      const auto type = static_cast<char>(bytes_[pos + 2]);
      const std::size_t payload = pos + kMessageHeaderBytes;
      std::string why;
      const bool flag_bits_slot = first_message;
      first_message = false;
      if (!plausibleHeader(type, size, why)) {
        if (!recover(pos, why)) break;
        continue;
      }
      if (size > segment_end - payload) {
        if (segment_end == bytes_.size()) {
          addIssue(ULogIssue::Kind::kTruncated, pos,
                   "message '" + std::string(1, type) + "' of " + std::to_string(size) +
                       " bytes extends past the end of the file");
          break;
        }
        pos = segment_end;  // cut message before appended data (the logger appends there)
        continue;
      }
      if (flag_bits_slot && type == 'B') {
        parseFlagBits(bytes_.subspan(payload, size));
      } else if (!handleMessage(type, pos, bytes_.subspan(payload, size), why)) {
        if (!recover(pos, why)) break;
        continue;
      }
      pos = payload + size;
      out_.bytes_parsed += kMessageHeaderBytes + size;
    }
    finishIssues();
  }

 private:
  // ------------------------------------------------------------ header and flags

  void parseFileHeader() {
    if (bytes_.size() < kFileHeaderBytes)
      throw ULogError(out_.source + ": not a ULog file: " + std::to_string(bytes_.size()) +
                      " bytes, shorter than the 16-byte header");
    if (!hasULogMagic(bytes_))
      throw ULogError(out_.source + ": not a ULog file: the first 7 bytes are not the ULog magic");
    out_.version = bytes_[7];
    out_.start_timestamp_us = loadU64(bytes_.data() + 8);
  }

  void parseFlagBits(std::span<const std::uint8_t> p) {
    // plausibleHeader() has checked p.size() >= kFlagBitsBytes.
    ULogFlagBits& f = out_.flags;
    f.present = true;
    std::copy_n(p.begin(), 8, f.compat_flags.begin());
    std::copy_n(p.begin() + 8, 8, f.incompat_flags.begin());
    for (std::size_t i = 0; i < 3; ++i) f.appended_offsets[i] = loadU64(p.data() + 16 + 8 * i);
    const bool unknown_incompat =
        (f.incompat_flags[0] & ~kIncompatDataAppendedMask) != 0 ||
        std::any_of(f.incompat_flags.begin() + 1, f.incompat_flags.end(),
                    [](std::uint8_t b) { return b != 0; });
    if (unknown_incompat)
      throw ULogError(out_.source +
                      ": the flag bits message sets incompatible flags this reader does not know "
                      "(the format requires refusing such a file)");
    if (f.dataAppended()) {
      for (std::uint64_t off : f.appended_offsets)
        if (off > kFileHeaderBytes && off < bytes_.size())
          segment_ends_.push_back(static_cast<std::size_t>(off));
      std::sort(segment_ends_.begin(), segment_ends_.end());
    }
  }

  // The end of the segment that contains pos: the next appended offset after it, or EOF.
  std::size_t segmentEnd(std::size_t pos) const {
    for (std::size_t end : segment_ends_)
      if (end > pos) return end;
    return bytes_.size();
  }

  // ------------------------------------------------------------ message checks

  static bool plausibleHeader(char type, std::size_t size, std::string& why) {
    std::size_t min_size = 0;
    switch (type) {
      case 'B': min_size = kFlagBitsBytes; break;
      case 'F': min_size = 3; break;    // "a:b c" at the very least
      case 'I': case 'P': min_size = 2; break;   // key_len + one key byte
      case 'M': case 'Q': min_size = 3; break;
      case 'A': min_size = 4; break;    // multi_id + msg_id + one name byte
      case 'R': case 'O': min_size = 2; break;
      case 'D': min_size = 2; break;
      case 'L': min_size = 9; break;    // level + timestamp
      case 'C': min_size = 11; break;   // level + tag + timestamp
      case 'S': min_size = kSyncMagic.size(); break;
      default:
        why = "unknown message type 0x" + hexByte(static_cast<std::uint8_t>(type));
        return false;
    }
    if (size < min_size) {
      why = "message '" + std::string(1, type) + "' of " + std::to_string(size) +
            " bytes is shorter than its fixed part (" + std::to_string(min_size) + " bytes)";
      return false;
    }
    return true;
  }

  static std::string hexByte(std::uint8_t b) {
    static constexpr char digits[] = "0123456789abcdef";
    return {digits[b >> 4], digits[b & 0xF]};
  }

  // Handles one message; returns false (with why) when its content is impossible.
  bool handleMessage(char type, std::size_t offset, std::span<const std::uint8_t> p,
                     std::string& why) {
    switch (type) {
      case 'B':
        addIssue(ULogIssue::Kind::kBadDefinition, offset,
                 "flag bits message not first after the header; ignored");
        return true;
      case 'F': handleFormat(offset, p); return true;
      case 'I': handleInfo(offset, p); return true;
      case 'M': handleMultiInfo(offset, p); return true;
      case 'P': handleParameter(offset, p); return true;
      case 'Q': handleDefaultParameter(offset, p); return true;
      case 'A': return handleSubscription(offset, p, why);
      case 'R': return handleRemove(p, why);
      case 'D': return handleData(offset, p, why);
      case 'L': case 'C': handleLogString(type == 'C', p); return true;
      case 'S':
        if (!std::equal(kSyncMagic.begin(), kSyncMagic.end(), p.begin())) {
          why = "sync message without the sync magic";
          return false;
        }
        ++out_.sync_count;
        return true;
      case 'O':
        out_.dropouts.push_back({offset, last_timestamp_us_, loadU16(p.data())});
        return true;
      default: break;
    }
    why = "unhandled message type";
    return false;
  }

  void handleFormat(std::size_t offset, std::span<const std::uint8_t> p) {
    const std::string text(p.begin(), p.end());
    auto format = parseULogFormat(text);
    if (!format) {
      addIssue(ULogIssue::Kind::kBadDefinition, offset,
               "format definition could not be parsed: '" + text.substr(0, 80) + "'");
      return;
    }
    if (out_.formats.count(format->name) != 0) {
      addIssue(ULogIssue::Kind::kBadDefinition, offset,
               "format '" + format->name + "' defined twice; the first definition is kept");
      return;
    }
    std::string name = format->name;
    out_.formats.emplace(std::move(name), std::move(*format));
  }

  // Splits [key_len][key][value] starting at p[skip]; returns false if key_len overruns.
  bool splitKeyValue(std::span<const std::uint8_t> p, std::size_t skip, ULogField& key,
                     std::span<const std::uint8_t>& value) {
    const std::size_t key_len = p[skip];
    if (key_len == 0 || skip + 1 + key_len > p.size()) return false;
    const std::string key_text(p.begin() + static_cast<std::ptrdiff_t>(skip + 1),
                               p.begin() + static_cast<std::ptrdiff_t>(skip + 1 + key_len));
    auto parsed = parseULogTypedName(key_text);
    if (!parsed) return false;
    key = std::move(*parsed);
    value = p.subspan(skip + 1 + key_len);
    return true;
  }

  void badKey(std::size_t offset, char type) {
    addIssue(ULogIssue::Kind::kBadDefinition, offset,
             "message '" + std::string(1, type) + "' has a key or value that cannot be decoded");
  }

  void handleInfo(std::size_t offset, std::span<const std::uint8_t> p) {
    ULogField key;
    std::span<const std::uint8_t> value_bytes;
    if (!splitKeyValue(p, 0, key, value_bytes)) return badKey(offset, 'I');
    auto value = decodeULogValue(key, value_bytes);
    if (!value) return badKey(offset, 'I');
    out_.info[key.name] = std::move(*value);
  }

  void handleMultiInfo(std::size_t offset, std::span<const std::uint8_t> p) {
    const bool is_continued = p[0] != 0;
    ULogField key;
    std::span<const std::uint8_t> value_bytes;
    if (!splitKeyValue(p, 1, key, value_bytes)) return badKey(offset, 'M');
    auto value = decodeULogValue(key, value_bytes);
    if (!value) return badKey(offset, 'M');
    auto& list = out_.multi_info[key.name];
    if (is_continued && !list.empty()) {
      list.back().text += value->text;
    } else {
      list.push_back(std::move(*value));
    }
  }

  void handleParameter(std::size_t offset, std::span<const std::uint8_t> p) {
    ULogField key;
    std::span<const std::uint8_t> value_bytes;
    if (!splitKeyValue(p, 0, key, value_bytes)) return badKey(offset, 'P');
    auto value = decodeULogValue(key, value_bytes);
    if (!value || value->is_text) return badKey(offset, 'P');
    if (in_data_section_) out_.parameter_changes.push_back({last_timestamp_us_, key.name, value->number});
    out_.parameters.emplace(key.name, value->number);  // keeps the first value
  }

  void handleDefaultParameter(std::size_t offset, std::span<const std::uint8_t> p) {
    ULogField key;
    std::span<const std::uint8_t> value_bytes;
    if (!splitKeyValue(p, 1, key, value_bytes)) return badKey(offset, 'Q');
    auto value = decodeULogValue(key, value_bytes);
    if (!value || value->is_text) return badKey(offset, 'Q');
    out_.default_parameters.push_back({p[0], key.name, value->number});
  }

  bool handleSubscription(std::size_t offset, std::span<const std::uint8_t> p, std::string& why) {
    in_data_section_ = true;
    const std::uint8_t multi_id = p[0];
    const std::uint16_t msg_id = loadU16(p.data() + 1);
    const std::string name = ulogText(p.subspan(3));
    if (!isULogIdentifier(name)) {
      why = "subscription with an invalid topic name";
      return false;
    }
    auto key = std::make_pair(name, multi_id);
    auto found = topic_index_.find(key);
    std::size_t topic_index = 0;
    if (found == topic_index_.end()) {
      topic_index = out_.topics.size();
      topic_index_.emplace(key, topic_index);
      ULogTopic topic;
      topic.name = name;
      topic.multi_id = multi_id;
      topic.format_name = name;
      out_.topics.push_back(std::move(topic));
    } else {
      topic_index = found->second;
    }
    Subscription sub;
    sub.topic_index = topic_index;
    const CachedLayout& cached = layoutOf(name);
    sub.layout = cached.layout;
    ULogTopic& topic = out_.topics[topic_index];
    if (!sub.layout) {
      addIssue(ULogIssue::Kind::kUnknownFormat, offset,
               "topic '" + name + "' cannot be decoded: " + cached.error);
    } else if (wanted(name) && !topic.decoded) {
      const std::size_t columns = sub.layout->names.size();
      if (decoded_columns_ + columns > options_.max_decoded_columns) {
        addIssue(ULogIssue::Kind::kUnknownFormat, offset,
                 "topic '" + name + "' instance " + std::to_string(multi_id) +
                     " not decoded: its " + std::to_string(columns) +
                     " columns would pass the limit of " +
                     std::to_string(options_.max_decoded_columns) + " decoded columns in all");
      } else {
        decoded_columns_ += columns;
        topic.column_names = sub.layout->names;
        topic.columns.assign(columns, {});
        topic.decoded = true;
      }
    } else if (topic.decoded && topic.column_names != sub.layout->names) {
      addIssue(ULogIssue::Kind::kUnknownFormat, offset,
               "topic '" + name + "' subscribed again with a different layout; not decoded");
      sub.layout.reset();
    }
    subscriptions_[msg_id] = std::move(sub);
    return true;
  }

  bool handleRemove(std::span<const std::uint8_t> p, std::string& why) {
    auto it = subscriptions_.find(loadU16(p.data()));
    if (it == subscriptions_.end()) {
      why = "remove message for a msg_id that was never subscribed";
      return false;
    }
    it->second.active = false;
    return true;
  }

  bool handleData(std::size_t offset, std::span<const std::uint8_t> p, std::string& why) {
    in_data_section_ = true;
    const std::uint16_t msg_id = loadU16(p.data());
    auto it = subscriptions_.find(msg_id);
    if (it == subscriptions_.end() || !it->second.active) {
      why = "data message for msg_id " + std::to_string(msg_id) + " without a subscription";
      return false;
    }
    Subscription& sub = it->second;
    ULogTopic& topic = out_.topics[sub.topic_index];
    ++topic.message_count;
    if (!sub.layout) return true;
    const ULogLayout& layout = *sub.layout;
    std::span<const std::uint8_t> data = p.subspan(2);
    if (data.size() < layout.min_size || data.size() > layout.size) {
      ++topic.size_mismatch_count;
      addIssue(ULogIssue::Kind::kSizeMismatch, offset,
               "data message of topic '" + topic.name + "' has " + std::to_string(data.size()) +
                   " bytes, its format " + std::to_string(layout.size) + "; skipped");
      return true;
    }
    if (layout.timestamp_offset) {
      const std::uint64_t t = loadU64(data.data() + *layout.timestamp_offset);
      topic.timestamp_us.push_back(t);
      last_timestamp_us_ = std::max(last_timestamp_us_, t);
    }
    if (topic.decoded) {
      for (std::size_t c = 0; c < layout.leaves.size(); ++c)
        topic.columns[c].push_back(loadULogScalar(data.data() + layout.leaves[c].offset,
                                                layout.leaves[c].type));
    }
    return true;
  }

  void handleLogString(bool tagged, std::span<const std::uint8_t> p) {
    ULogLogMessage m;
    m.level = p[0];
    m.has_tag = tagged;
    std::size_t at = 1;
    if (tagged) {
      m.tag = loadU16(p.data() + 1);
      at = 3;
    }
    m.timestamp_us = loadU64(p.data() + at);
    m.text = ulogText(p.subspan(at + 8));
    out_.log_messages.push_back(std::move(m));
  }

  // The layout of format `name`: full (leaves and names) for a decoded topic, sizes only for a
  // filtered-out one; built once per format.
  const CachedLayout& layoutOf(const std::string& name) {
    auto [it, inserted] = layouts_.try_emplace(name);
    CachedLayout& cached = it->second;
    if (!inserted && (cached.layout || cached.formats_known == out_.formats.size())) return cached;
    cached.formats_known = out_.formats.size();
    cached.error.clear();
    const ULogLayoutDetail detail =
        wanted(name) ? ULogLayoutDetail::kLeaves : ULogLayoutDetail::kSizesOnly;
    if (auto layout = buildULogLayout(out_.formats, name, cached.error, detail))
      cached.layout = std::make_shared<const ULogLayout>(std::move(*layout));
    return cached;
  }

  bool wanted(const std::string& name) const {
    return options_.topics.empty() ||
           std::find(options_.topics.begin(), options_.topics.end(), name) !=
               options_.topics.end();
  }

  // ------------------------------------------------------------ recovery and issues

  // Records the corruption at pos and moves pos past the next sync marker. Returns false when
  // parsing must stop.
  bool recover(std::size_t& pos, const std::string& why) {
    const std::string parsed = "parsed " + std::to_string(out_.bytes_parsed) + " of " +
                               std::to_string(bytes_.size()) + " bytes (" +
                               percent(out_.bytes_parsed) + ")";
    if (!options_.resync_on_corruption) {
      addIssue(ULogIssue::Kind::kCorrupted, pos, why + "; stopped, " + parsed);
      return false;
    }
    auto begin = bytes_.begin() + static_cast<std::ptrdiff_t>(pos + 1);
    auto found = std::search(begin, bytes_.end(), kSyncMagic.begin(), kSyncMagic.end());
    if (found == bytes_.end()) {
      addIssue(ULogIssue::Kind::kCorrupted, pos,
               why + "; no sync marker follows, stopped, " + parsed);
      return false;
    }
    addIssue(ULogIssue::Kind::kCorrupted, pos, why + "; " + parsed + " so far");
    const std::size_t resume =
        static_cast<std::size_t>(found - bytes_.begin()) + kSyncMagic.size();
    addIssue(ULogIssue::Kind::kResynchronised, resume,
             "resumed after the sync marker ending at byte " + std::to_string(resume) +
                 ", skipping " + std::to_string(resume - pos) + " bytes");
    ++out_.sync_count;
    pos = resume;
    return true;
  }

  std::string percent(std::size_t n) const {
    const double pct = 100.0 * static_cast<double>(n) / static_cast<double>(bytes_.size());
    std::ostringstream s;
    s.precision(3);
    s << pct << " %";
    return s.str();
  }

  void addIssue(ULogIssue::Kind kind, std::size_t offset, const std::string& what) {
    auto& count = issue_counts_[static_cast<int>(kind)];
    ++count;
    if (count > options_.max_issues_per_kind) return;
    out_.issues.push_back({kind, offset, out_.source + ": byte " + std::to_string(offset) + ": " + what});
  }

  void finishIssues() {
    for (auto [kind, count] : issue_counts_) {
      if (count <= options_.max_issues_per_kind) continue;
      const std::size_t more = count - options_.max_issues_per_kind;
      out_.issues.push_back({static_cast<ULogIssue::Kind>(kind), bytes_.size(),
                             out_.source + ": " + std::to_string(more) +
                                 " more issues of this kind not listed (" +
                                 std::to_string(count) + " in all)"});
    }
  }

  std::span<const std::uint8_t> bytes_;
  ULogData& out_;
  const ULogReadOptions& options_;
  std::vector<std::size_t> segment_ends_;
  std::unordered_map<std::uint16_t, Subscription> subscriptions_;
  std::map<std::pair<std::string, std::uint8_t>, std::size_t> topic_index_;
  std::map<int, std::size_t> issue_counts_;
  std::map<std::string, CachedLayout> layouts_;
  std::size_t decoded_columns_ = 0;
  std::uint64_t last_timestamp_us_ = 0;
  bool in_data_section_ = false;
};

}  // namespace

int ULogTopic::columnIndex(std::string_view column_name) const {
  for (std::size_t i = 0; i < column_names.size(); ++i)
    if (column_names[i] == column_name) return static_cast<int>(i);
  return -1;
}

const std::vector<double>& ULogTopic::column(std::string_view column_name) const {
  const int i = columnIndex(column_name);
  if (i < 0)
    throw std::out_of_range("topic '" + name + "' instance " + std::to_string(multi_id) +
                            " has no column '" + std::string(column_name) + "'" +
                            (decoded ? "" : " (its data was not decoded)"));
  return columns[static_cast<std::size_t>(i)];
}

std::vector<double> ULogTopic::timesSeconds(std::uint64_t origin_us) const {
  constexpr double kSecondsPerMicrosecond = 1e-6;
  std::vector<double> t(timestamp_us.size());
  std::transform(timestamp_us.begin(), timestamp_us.end(), t.begin(), [origin_us](std::uint64_t us) {
    // Difference first (exact in integers), so large epoch-based stamps keep microseconds.
    const double d = us >= origin_us ? static_cast<double>(us - origin_us)
                                     : -static_cast<double>(origin_us - us);
    return d * kSecondsPerMicrosecond;
  });
  return t;
}

bool ULogData::clean() const {
  return std::none_of(issues.begin(), issues.end(), [](const ULogIssue& i) {
    return i.kind == ULogIssue::Kind::kTruncated || i.kind == ULogIssue::Kind::kCorrupted;
  });
}

const ULogTopic* ULogData::findTopic(std::string_view name, std::uint8_t multi_id) const {
  for (const ULogTopic& t : topics)
    if (t.name == name && t.multi_id == multi_id) return &t;
  return nullptr;
}

std::vector<const ULogTopic*> ULogData::instances(std::string_view name) const {
  std::vector<const ULogTopic*> found;
  for (const ULogTopic& t : topics)
    if (t.name == name) found.push_back(&t);
  std::sort(found.begin(), found.end(),
            [](const ULogTopic* a, const ULogTopic* b) { return a->multi_id < b->multi_id; });
  return found;
}

double ULogData::totalDropoutSeconds() const {
  constexpr double kSecondsPerMillisecond = 1e-3;
  double total = 0.0;
  for (const ULogDropout& d : dropouts) total += d.duration_ms * kSecondsPerMillisecond;
  return total;
}

void ULogReadOptions::validate() const {
  if (max_issues_per_kind == 0)
    throw std::invalid_argument("ULogReadOptions: max_issues_per_kind must be at least 1");
  if (max_file_bytes == 0)
    throw std::invalid_argument("ULogReadOptions: max_file_bytes must be at least 1");
  for (const std::string& t : topics)
    if (t.empty()) throw std::invalid_argument("ULogReadOptions: topics holds an empty name");
}

bool hasULogMagic(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= kFileMagic.size() &&
         std::equal(kFileMagic.begin(), kFileMagic.end(), bytes.begin());
}

ULogData parseULog(std::span<const std::uint8_t> bytes, std::string source,
                   const ULogReadOptions& options) {
  options.validate();
  ULogData data;
  data.source = std::move(source);
  data.file_size = bytes.size();
  Parser(bytes, data, options).run();
  return data;
}

ULogData readULog(const std::string& path, const ULogReadOptions& options) {
  options.validate();
  std::string bytes;
  try {
    bytes = readInputFile(path, options.max_file_bytes, "ULog file");
  } catch (const InputError& e) {
    throw ULogError(e.what());  // unreadable: not a ULog at all
  }
  return parseULog({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, path,
                   options);
}

}  // namespace flemc
