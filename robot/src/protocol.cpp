#include "visatec/robot/protocol.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace visatec::robot::protocol {

namespace {

[[noreturn]] void garbled(const std::string& why, std::string_view line) {
  // Show the line escaped, so a garbage frame is readable in the message.
  std::string shown;
  for (char c : line.substr(0, 80)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      shown += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", byte);
      shown += hex;
    }
  }
  if (line.size() > 80) shown += "...";
  throw RobotError(ErrorCode::Protocol, "garbled message (" + why + "): \"" + shown + "\"");
}

bool printable(char c) { return c > 0x20 && c < 0x7f; }

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::uint8_t checksum(std::string_view body) {
  std::uint8_t sum = 0;
  for (char c : body) sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

std::string encode(const Message& message) {
  std::string body = message.verb + " " + std::to_string(message.id);
  auto check_field = [&](const std::string& field) {
    if (field.empty()) throw RobotError(ErrorCode::Protocol, "cannot encode an empty field in " + message.verb);
    for (char c : field)
      if (!printable(c) || c == '*')
        throw RobotError(ErrorCode::Protocol, "cannot encode field \"" + field + "\" in " + message.verb);
  };
  check_field(message.verb);
  for (const auto& field : message.fields) {
    check_field(field);
    body += ' ';
    body += field;
  }
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\n", checksum(body));
  body += tail;
  if (body.size() - 1 > kMaxLineLength) throw RobotError(ErrorCode::Protocol, "message " + message.verb + " too long");
  return body;
}

Message decode(std::string_view line) {
  if (line.size() > kMaxLineLength) garbled("longer than " + std::to_string(kMaxLineLength) + " bytes", line);
  for (char c : line)
    if (!(printable(c) || c == ' ')) garbled("a byte that is not printable ASCII", line);
  const auto star = line.rfind('*');
  if (star == std::string_view::npos || star + 3 != line.size()) garbled("no checksum", line);
  const int high = hex_digit(line[star + 1]);
  const int low = hex_digit(line[star + 2]);
  if (high < 0 || low < 0) garbled("checksum is not two hex digits", line);
  const std::string_view body = line.substr(0, star);
  if (checksum(body) != high * 16 + low) garbled("wrong checksum", line);
  // A field never holds '*' (PROTOCOL.md): encode refuses one, so a line with
  // two would decode to a message that does not encode.
  if (body.find('*') != std::string_view::npos) garbled("'*' before the checksum", line);

  Message message;
  std::vector<std::string> words;
  std::size_t begin = 0;
  while (begin <= body.size()) {
    const auto end = body.find(' ', begin);
    const auto word = body.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin);
    if (word.empty()) garbled("empty field", line);
    words.emplace_back(word);
    if (end == std::string_view::npos) break;
    begin = end + 1;
  }
  if (words.size() < 2) garbled("no request id", line);
  for (char c : words[0])
    if (!((c >= 'A' && c <= 'Z') || c == '_')) garbled("verb is not upper case", line);
  message.verb = words[0];
  const auto& id = words[1];
  const auto [end, error] = std::from_chars(id.data(), id.data() + id.size(), message.id);
  if (error != std::errc() || end != id.data() + id.size()) garbled("request id is not a number", line);
  message.fields.assign(words.begin() + 2, words.end());
  return message;
}

std::string format_number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

double parse_number(std::string_view field) {
  double value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size() || !std::isfinite(value))
    throw RobotError(ErrorCode::Protocol, "\"" + std::string(field) + "\" is not a finite number");
  return value;
}

std::int64_t parse_integer(std::string_view field) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size())
    throw RobotError(ErrorCode::Protocol, "\"" + std::string(field) + "\" is not an integer");
  return value;
}

void append_pose(std::vector<std::string>& fields, const Pose& pose) {
  for (double v : pose.to_array()) fields.push_back(format_number(v));
}

Pose parse_pose(const Message& message, std::size_t offset) {
  if (message.fields.size() < offset + 6)
    throw RobotError(ErrorCode::Protocol, message.verb + " " + std::to_string(message.id) + ": needs a pose of 6 numbers at field " +
                                              std::to_string(offset + 1));
  std::array<double, 6> values{};
  for (std::size_t i = 0; i < 6; ++i) values[i] = parse_number(message.fields[offset + i]);
  return Pose::from_array(values);
}

void append_text(std::vector<std::string>& fields, std::string_view text) {
  std::string word;
  auto flush = [&] {
    if (!word.empty()) fields.push_back(word);
    word.clear();
  };
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == '\n') {
      flush();
    } else {
      word += (printable(c) && c != '*') ? c : '?';
    }
  }
  flush();
}

std::string join_text(const Message& message, std::size_t offset) {
  std::string text;
  for (std::size_t i = offset; i < message.fields.size(); ++i) {
    if (!text.empty()) text += ' ';
    text += message.fields[i];
  }
  return text;
}

const char* error_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::Rejected: return "LIMIT";
    case ErrorCode::Protocol: return "SYNTAX";
    case ErrorCode::Timeout: return "TIMEOUT";
    case ErrorCode::LinkLost: return "SESSION";
    case ErrorCode::Stopped: return "STOPPED";
    case ErrorCode::Busy: return "BUSY";
    case ErrorCode::Version: return "VERSION";
    case ErrorCode::Config: return "CONFIG";
  }
  return "INTERNAL";
}

std::optional<ErrorCode> error_from_name(std::string_view name) {
  for (auto code : {ErrorCode::Rejected, ErrorCode::Protocol, ErrorCode::Timeout, ErrorCode::LinkLost, ErrorCode::Stopped,
                    ErrorCode::Busy, ErrorCode::Version, ErrorCode::Config})
    if (name == error_name(code)) return code;
  return std::nullopt;
}

}  // namespace visatec::robot::protocol
