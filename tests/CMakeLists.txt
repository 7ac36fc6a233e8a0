find_package(GTest REQUIRED)
include(GoogleTest)

# ades_add_test(NAME SOURCES... LIBS libs... [LABELS labels...])
function(ades_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ades::options GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    ADES_SHARED_DATA="${ADES_SHARED_DATA}"
    ADES_SCENARIO_DIR="${ADES_SCENARIO_DIR}"
    ADES_MODEL_DIR="${ADES_MODEL_DIR}"
    ADES_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    ADES_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(labels unit)
  if(T_LABELS)
    set(labels ${T_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(pipeline)
add_subdirectory(sim)
add_subdirectory(renderer)
add_subdirectory(ground_truth)
add_subdirectory(harness)
