# expect: 2:1: must be a map with a 'nodes:' section
- just
- a list
