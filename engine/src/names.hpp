#pragma once
// Names in messages: quoting, "did you mean" suggestions, lists, identifiers.
#include <string>
#include <vector>

namespace visatec::detail {

// 'text', cut when long so a pasted blob keeps the message readable.
std::string quote(const std::string& s);
// "; did you mean 'x'?" for the nearest candidate, or "".
std::string suggestion(const std::string& name, const std::vector<std::string>& candidates);
// "a, b, c", or "none".
std::string list_names(const std::vector<std::string>& names);
// Letters, digits and _, not starting with a digit.
bool is_identifier(const std::string& s);

}  // namespace visatec::detail
