#pragma once
// The robot line protocol (robot/PROTOCOL.md): one ASCII line per message,
//   VERB SP ID *(SP FIELD) "*" HH LF
// where HH is the XOR of every byte before '*', as two upper-case hex digits.
// Numbers are written with 17 significant digits so they round-trip exactly.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "visatec/engine/formats/pose.hpp"
#include "visatec/robot/robot_error.hpp"

namespace visatec::robot::protocol {

inline constexpr int kVersion = 1;
inline constexpr const char* kMagic = "VISATEC-ROBOT";
inline constexpr std::size_t kMaxLineLength = 512;  // bytes, without the LF

struct Message {
  std::string verb;        // upper case: HELLO, MOVE_TO, DONE, ...
  std::uint64_t id = 0;    // the request id a reply answers; 0 when unknown
  std::vector<std::string> fields;

  bool operator==(const Message&) const = default;
};

// The line for `message`, checksum and LF included. Throws RobotError(Protocol)
// when a field is empty, holds a space, '*' or a non-printable byte.
std::string encode(const Message& message);
// Parses one line (LF and an optional CR already removed). Throws
// RobotError(Protocol) naming the defect: length, non-ASCII byte, missing or
// wrong checksum, missing verb or id.
Message decode(std::string_view line);

std::uint8_t checksum(std::string_view body);

// 17 significant digits: decode(format_number(x)) == x for every finite double.
std::string format_number(double value);
// Strict: the whole field must be a finite number, else RobotError(Protocol).
double parse_number(std::string_view field);
std::int64_t parse_integer(std::string_view field);

// Six fields x y z rx ry rz.
void append_pose(std::vector<std::string>& fields, const Pose& pose);
// Reads the six fields starting at `offset`; RobotError(Protocol) when absent.
Pose parse_pose(const Message& message, std::size_t offset);

// Free text for ERR messages: one field per word; '*' and control bytes become '?'.
void append_text(std::vector<std::string>& fields, std::string_view text);
std::string join_text(const Message& message, std::size_t offset);

// Protocol names of the error codes (LIMIT, SYNTAX, ...), both ways.
const char* error_name(ErrorCode code);
std::optional<ErrorCode> error_from_name(std::string_view name);

}  // namespace visatec::robot::protocol
