# tests for sim/ (ades_add_test calls)

# Scenario loading and the lighting/marking presets. Compiles its two sources directly so it
# does not wait on the rest of ades_sim (SUMO session, road network).
ades_add_test(test_scenario
  SOURCES test_scenario.cpp
          ${PROJECT_SOURCE_DIR}/sim/src/scenario.cpp
          ${PROJECT_SOURCE_DIR}/sim/src/environment.cpp
  LIBS yaml-cpp Eigen3::Eigen)
target_include_directories(test_scenario PRIVATE
  ${PROJECT_SOURCE_DIR}/sim/include ${PROJECT_SOURCE_DIR}/pipeline/include)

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
