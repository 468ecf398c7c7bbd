# expect: 8:18: node 'estimate' (knowledge.Estimate): parameter 'knowledge':
graph: knowledge_estimate_missing_base
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  estimate:
    type: knowledge.Estimate
    params:
      knowledge: no/such/knowledge
    inputs: {image: read.image}
