# Only the required keys: everything else takes its default.
name: minimal
seed: 7
duration_s: 1
network: {nodes: ../networks/tiny.nod.xml, edges: ../networks/tiny.edg.xml}
ego: {route: [E0]}
