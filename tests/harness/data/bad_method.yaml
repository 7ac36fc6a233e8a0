# A method name that is not in the registry.
name: bad_method
seed: 1
duration_s: 5
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: [E0]
methods: [mht, hough3d]
