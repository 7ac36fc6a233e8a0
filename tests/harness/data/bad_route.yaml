# The route names an edge the network does not have: found when the world is built, which the
# run loop does on its render-ahead thread; the error must still reach the user.
name: bad_route
seed: 1
duration_s: 5
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: [NOPE]
