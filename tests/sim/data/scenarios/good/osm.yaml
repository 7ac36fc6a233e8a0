# The OpenStreetMap network form.
name: osm
seed: 3
duration_s: 5
network: {osm: ../networks/tiny.osm}
ego: {route: ["10"]}
