#pragma once
// Reading numbers and bools from text, shared by the YAML front end, literals
// and the graph builder. Numbers are read by hand, in base 10, with overflow
// detected: yaml-cpp's stream conversions read "010" as octal, throw on
// "1e999", and std::regex recursed once per character (a long scalar
// overflowed the stack).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace visatec::detail {

bool looks_like_int(std::string_view s);
// [-+]? (digits [. digits?] | . digits) ([eE] [-+]? digits)?, or .inf / .nan
bool looks_like_float(std::string_view s);
// A whole number in base 10; nullopt when it is none or does not fit 64 bits.
std::optional<std::int64_t> parse_int(std::string_view s);
// A float (looks_like_float); nullopt when it is none or overflows a double.
std::optional<double> parse_float(std::string_view s);
bool is_true(std::string_view s);
bool is_false(std::string_view s);
// The shortest text that reads back as the same double.
std::string format_double(double v);

}  // namespace visatec::detail
