# expect: 3:1: unknown top-level key 'node'; did you mean 'nodes'?
graph: typo
node:
  read: {type: image.Read, params: {path: x.png}}
