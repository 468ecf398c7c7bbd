#pragma once
// The HTML trace page of `visatec trace html`.
#include <string>

#include "visatec/engine/trace.hpp"

namespace visatec::tools {

// One self-contained HTML page: per-thread timeline (zoom, pan, hover) and the
// per-node table. No network access needed.
std::string render_trace_html(const Trace& trace, const TraceSummary& summary);

}  // namespace visatec::tools
