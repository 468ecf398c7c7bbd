#pragma once
// The one error type of the knowledge base: a file that is missing, malformed,
// truncated, corrupt or of another version, named in the message.
#include <stdexcept>

namespace visatec::knowledge {

class KnowledgeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace visatec::knowledge
