# expect: 7:13: node 'write' (pose.WriteJson): parameter 'path': has no {tick}
graph: pose_write_json_without_tick
nodes:
  write:
    type: pose.WriteJson
    params:
      path: out/hypotheses.json
