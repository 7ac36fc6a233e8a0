# A scenario that names its methods: a lane peer and the sign peer only.
name: methods_peer
seed: 3
duration_s: 5
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: [E0]
methods: [houghp, peer]
expect:
  signs_peer.fp_per_frame: {max: 10}
