#pragma once
// A comma-separated list of cue (input) names, as fusion.MultiCue's `ignore`
// parameter takes it to leave estimators out of the integration (the seed's
// configurations of 6.4.4: one algorithm alone, all without history, ...).
#include <string>
#include <vector>

namespace visatec::fusion {

// The names of `text` ("estimates_2, in_plane"; spaces around a name are
// dropped, "" is no name), each of which must be one of `known`. Throws
// std::invalid_argument naming the unknown or empty name and the known ones.
std::vector<std::string> parse_cue_names(const std::string& text, const std::vector<std::string>& known);

}  // namespace visatec::fusion
