# A lighting map without a preset starts from day.
name: lighting_override
seed: 7
duration_s: 1
network: {net: ../networks/tiny.net.xml}
ego: {route: [E0]}
lighting: {sun_elevation_deg: -5, sun_intensity: 0, ambient: 10, exposure: 2.5}
markings: {line_width_m: 0.5}
