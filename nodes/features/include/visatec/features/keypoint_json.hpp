#pragma once
// Keypoints as JSON, one file per tick:
//   {"tick": N, "keypoints": [{"x": .., "y": .., "response": .., <attribute>: .., ...}]}
// Non-finite values are written as null (JSON has no NaN) and read back as NaN.
#include <cstdint>
#include <filesystem>
#include <string>

#include "visatec/engine/formats/keypoints.hpp"

namespace visatec::features {

std::string keypoints_to_json(std::int64_t tick, const Keypoints& keypoints);

// Writes the file, creating its directories. Throws std::runtime_error naming the
// path and the cause when it cannot.
void write_keypoints_json(const std::filesystem::path& path, std::int64_t tick, const Keypoints& keypoints);

// Reads a file written by write_keypoints_json. Throws std::runtime_error naming the
// path and the cause for a missing or malformed file.
Keypoints read_keypoints_json(const std::filesystem::path& path, std::int64_t* tick = nullptr);

}  // namespace visatec::features
