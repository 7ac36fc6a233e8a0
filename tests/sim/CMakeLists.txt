# tests for sim/ (ades_add_test calls)

# Scenario loading and the lighting/marking presets.
ades_add_test(test_scenario SOURCES test_scenario.cpp LIBS ades::sim)


# Lane-border geometry (offsetPolyline, linkOppositeEdges, deriveBoundaries) on hand-made
# networks; no SUMO run.
ades_add_test(test_road_network
  SOURCES test_road_network.cpp
  LIBS ades::sim)

# buildNetwork: netconvert and netgenerate as child processes, their errors as exceptions.
ades_add_test(test_network_builder
  SOURCES test_network_builder.cpp
  LIBS ades::sim)

# SumoSession against libsumo in process on the networks in data/networks.
ades_add_test(test_sumo_session
  SOURCES test_sumo_session.cpp
  LIBS ades::sim)

ades_add_test(test_camera SOURCES test_camera.cpp LIBS ades::sim)

# Other traffic in the SUMO session.
ades_add_test(test_traffic SOURCES test_traffic.cpp LIBS ades::sim)

# Sign placement and scenery generation.
ades_add_test(test_world_builder SOURCES test_world_builder.cpp LIBS ades::sim)

# The sign catalog: ids, keys, codes, families and shapes, look-ups.
ades_add_test(test_sign_catalog SOURCES test_sign_catalog.cpp LIBS ades::sim)

# Scenario distributions: samplers, splits, determinism, the road generator, bad input.
ades_add_test(test_distribution SOURCES test_distribution.cpp LIBS ades::sim)
