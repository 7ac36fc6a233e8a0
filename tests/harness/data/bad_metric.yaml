# An expectation names a metric that does not exist.
name: bad_metric
seed: 1
duration_s: 5
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: [E0]
expect:
  lanes.mht.recal: {min: 0.5}
