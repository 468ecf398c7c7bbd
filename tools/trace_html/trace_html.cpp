// A self-contained HTML trace viewer: the events and the per-node table are
// embedded as JSON, drawn on a canvas by a few lines of plain JavaScript. No
// network access, no external script: the file can be mailed or archived.
#include <nlohmann/json.hpp>

#include "visatec/tools/trace_html.hpp"

namespace visatec::tools {

namespace {

const char* kPage = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>visatec trace: @TITLE@</title>
<style>
  body { font: 13px system-ui, sans-serif; margin: 16px; color: #222; }
  h1 { font-size: 18px; margin: 0 0 4px 0; }
  #status { color: #555; margin-bottom: 8px; }
  #timeline-box { position: relative; border: 1px solid #bbb; }
  canvas { display: block; width: 100%; cursor: grab; }
  #tooltip { position: absolute; pointer-events: none; background: #fffbe6; border: 1px solid #999;
             padding: 4px 6px; font-size: 12px; display: none; white-space: pre; }
  table { border-collapse: collapse; margin-top: 14px; }
  th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
  th { background: #f0f0f0; }
  td.name, th.name { text-align: left; }
  .swatch { display: inline-block; width: 10px; height: 10px; margin-right: 6px; }
  button { margin-right: 6px; }
</style>
</head>
<body>
<h1>visatec trace: @TITLE@</h1>
<div id="status">loading...</div>
<div><button id="reset">Reset zoom</button> wheel: zoom at the cursor, drag: pan, hover: details</div>
<div id="timeline-box"><canvas id="timeline" height="200"></canvas><div id="tooltip"></div></div>
<p id="critical"></p>
<table id="nodes"><thead><tr><th class="name">node</th><th class="name">type</th><th>calls</th><th>total ms</th>
<th>mean ms</th><th>p50 ms</th><th>p95 ms</th><th>max ms</th><th>share</th></tr></thead><tbody></tbody></table>
<script id="trace-data" type="application/json">@DATA@</script>
<script>
(function () {
  const data = JSON.parse(document.getElementById('trace-data').textContent);
  const events = data.events, summary = data.summary;
  const canvas = document.getElementById('timeline'), ctx = canvas.getContext('2d');
  const tooltip = document.getElementById('tooltip');
  const threads = [...new Set(events.map(e => e.tid))].sort((a, b) => a - b);
  const lane = new Map(threads.map((t, i) => [t, i]));
  const names = [...new Set(events.map(e => e.name))];
  const colour = name => 'hsl(' + ((names.indexOf(name) * 137.508) % 360) + ',60%,60%)';
  const laneHeight = 28, top = 22, left = 80;
  let end = 0;
  for (const e of events) end = Math.max(end, e.ts + e.dur);
  if (end <= 0) end = 1;
  let view = { start: 0, end: end };
  function resize() {
    canvas.width = canvas.clientWidth * (window.devicePixelRatio || 1);
    canvas.height = (top + laneHeight * Math.max(1, threads.length) + 8) * (window.devicePixelRatio || 1);
    canvas.style.height = (top + laneHeight * Math.max(1, threads.length) + 8) + 'px';
    draw();
  }
  const xOf = t => left + (t - view.start) / (view.end - view.start) * (canvas.clientWidth - left - 8);
  const tOf = x => view.start + (x - left) / (canvas.clientWidth - left - 8) * (view.end - view.start);
  function draw() {
    const scale = window.devicePixelRatio || 1;
    ctx.setTransform(scale, 0, 0, scale, 0, 0);
    ctx.clearRect(0, 0, canvas.clientWidth, canvas.clientHeight);
    ctx.fillStyle = '#333'; ctx.font = '11px sans-serif';
    const span = view.end - view.start;
    const raw = span / 8, magnitude = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = magnitude * (raw / magnitude < 2 ? 2 : raw / magnitude < 5 ? 5 : 10);
    for (let t = Math.ceil(view.start / step) * step; t <= view.end; t += step) {
      const x = xOf(t);
      ctx.fillRect(x, top - 6, 1, 4);
      ctx.fillText((t / 1000).toFixed(Math.max(0, 3 - Math.floor(Math.log10(step)))) + ' ms', x + 2, top - 8);
    }
    threads.forEach((t, i) => ctx.fillText('worker ' + t, 4, top + i * laneHeight + 17));
    for (const e of events) {
      if (e.ts + e.dur < view.start || e.ts > view.end) continue;
      const x0 = Math.max(left, xOf(e.ts)), x1 = Math.min(canvas.clientWidth - 8, xOf(e.ts + e.dur));
      const y = top + lane.get(e.tid) * laneHeight + 3;
      ctx.fillStyle = colour(e.name);
      ctx.fillRect(x0, y, Math.max(1, x1 - x0), laneHeight - 6);
      if (x1 - x0 > 40) { ctx.fillStyle = '#000'; ctx.fillText(e.name, x0 + 3, y + 15, x1 - x0 - 6); }
    }
  }
  function hit(x, y) {
    const i = Math.floor((y - top) / laneHeight);
    if (i < 0 || i >= threads.length) return null;
    const t = tOf(x), slack = (view.end - view.start) / canvas.clientWidth * 2;
    for (const e of events)
      if (lane.get(e.tid) === i && t >= e.ts - slack && t <= e.ts + e.dur + slack) return e;
    return null;
  }
  let drag = null;
  canvas.addEventListener('mousedown', ev => { drag = { x: ev.offsetX, view: { ...view } }; });
  window.addEventListener('mouseup', () => { drag = null; });
  canvas.addEventListener('mousemove', ev => {
    if (drag) {
      const dt = (ev.offsetX - drag.x) / (canvas.clientWidth - left - 8) * (drag.view.end - drag.view.start);
      view = { start: drag.view.start - dt, end: drag.view.end - dt };
      draw();
      return;
    }
    const e = hit(ev.offsetX, ev.offsetY);
    if (!e) { tooltip.style.display = 'none'; return; }
    tooltip.textContent = e.name + ' (' + e.cat + ')\ntick ' + e.tick + '\nstart ' + (e.ts / 1000).toFixed(3) +
      ' ms\nduration ' + (e.dur / 1000).toFixed(3) + ' ms\nworker ' + e.tid;
    tooltip.style.left = (ev.offsetX + 12) + 'px';
    tooltip.style.top = (ev.offsetY + 12) + 'px';
    tooltip.style.display = 'block';
  });
  canvas.addEventListener('mouseleave', () => { tooltip.style.display = 'none'; });
  canvas.addEventListener('wheel', ev => {
    ev.preventDefault();
    const t = tOf(ev.offsetX), factor = ev.deltaY < 0 ? 0.8 : 1.25;
    view = { start: t - (t - view.start) * factor, end: t + (view.end - t) * factor };
    draw();
  }, { passive: false });
  document.getElementById('reset').addEventListener('click', () => { view = { start: 0, end: end }; draw(); });
  window.addEventListener('resize', resize);

  const body = document.querySelector('#nodes tbody');
  for (const n of summary.nodes) {
    const row = document.createElement('tr');
    row.className = 'node-row';
    const cells = [n.node, n.type, n.calls, n.total_ms.toFixed(3), n.mean_ms.toFixed(3), n.p50_ms.toFixed(3),
                   n.p95_ms.toFixed(3), n.max_ms.toFixed(3), (100 * n.share).toFixed(1) + '%'];
    cells.forEach((c, i) => {
      const td = document.createElement('td');
      if (i < 2) td.className = 'name';
      if (i === 0) { const s = document.createElement('span'); s.className = 'swatch';
                     s.style.background = colour(n.node); td.appendChild(s); }
      td.appendChild(document.createTextNode(String(c)));
      row.appendChild(td);
    });
    body.appendChild(row);
  }
  document.getElementById('critical').textContent = 'Critical path (' + summary.critical_path_ms.toFixed(3) +
    ' ms per tick): ' + (summary.critical_path.join(' \u2192 ') || 'none');
  document.getElementById('status').textContent = events.length + ' events on ' + threads.length +
    ' threads, ' + summary.ticks + ' ticks, wall time ' + summary.wall_ms.toFixed(3) + ' ms';
  resize();
  document.body.dataset.rendered = String(events.length);
})();
</script>
</body>
</html>
)HTML";

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

}  // namespace

std::string render_trace_html(const Trace& trace, const TraceSummary& summary) {
  using nlohmann::json;
  json events = json::array();
  for (const auto& e : trace.events)
    events.push_back({{"name", e.name}, {"cat", e.category}, {"tick", e.tick}, {"tid", e.thread},
                      {"ts", e.start_us}, {"dur", e.duration_us}});
  json nodes = json::array();
  for (const auto& n : summary.nodes)
    nodes.push_back({{"node", n.node}, {"type", n.type}, {"calls", n.calls}, {"total_ms", n.total_ms},
                     {"mean_ms", n.mean_ms}, {"p50_ms", n.p50_ms}, {"p95_ms", n.p95_ms}, {"max_ms", n.max_ms},
                     {"share", n.share}});
  json data = {{"events", events},
               {"summary", {{"nodes", nodes}, {"wall_ms", summary.wall_ms}, {"ticks", summary.ticks},
                            {"critical_path", summary.critical_path}, {"critical_path_ms", summary.critical_path_ms}}}};
  // "</" inside a script element would end it early.
  std::string payload = replace_all(data.dump(-1, ' ', false, json::error_handler_t::replace), "</", "<\\/");
  std::string title = trace.graph_name.empty() ? "graph" : trace.graph_name;
  title = replace_all(replace_all(replace_all(title, "&", "&amp;"), "<", "&lt;"), ">", "&gt;");
  // One pass over the template: a title containing "@DATA@" (or data
  // containing "@TITLE@") must not be substituted again.
  std::string page;
  const std::string text = kPage;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t t = text.find("@TITLE@", at), d = text.find("@DATA@", at);
    const std::size_t next = std::min(t, d);
    if (next == std::string::npos) {
      page.append(text, at, std::string::npos);
      break;
    }
    page.append(text, at, next - at);
    page += next == t ? title : payload;
    at = next + (next == t ? 7 : 6);
  }
  return page;
}

}  // namespace visatec::tools
