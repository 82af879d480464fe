find_package(GTest REQUIRED)
include(GoogleTest)

# Default suite (label "default"); the slow tier has its own executable (label "slow").
add_executable(crushlab_tests
  core/vec3_test.cpp
  core/layers_test.cpp
  contact/flat_joint_geometry_test.cpp
  contact/flat_joint_test.cpp
  contact/flat_joint_choices_test.cpp
  contact/flat_joint_parameters_test.cpp
  contact/flat_joint_reference_test.cpp
  contact/parallel_bond_test.cpp
  contact/parallel_bond_parameters_test.cpp
  model/ball_store_test.cpp
  model/contact_table_test.cpp
  search/neighbour_search_test.cpp
  engine/determinism_test.cpp
  engine/intact_kernel_test.cpp
  engine/linear_kernel_test.cpp
  engine/parked_pairs_test.cpp
  genesis/genesis_test.cpp
  genesis/genesis_checkpoint_test.cpp
  genesis/bonded_model_test.cpp
  engine/prescribed_motion_test.cpp
  verification/collision_test.cpp
  verification/settling_test.cpp
  verification/rolling_test.cpp
  verification/flat_joint_breakage_test.cpp
  verification/parallel_bond_engine_test.cpp
  io/case_file_test.cpp
  io/cli_test.cpp
  io/cli_genesis_test.cpp
  io/lab_case_test.cpp
  io/checkpoint_test.cpp
  io/crack_log_test.cpp
  analysis/fragments_test.cpp
  analysis/cone_core_test.cpp
  analysis/breakage_test.cpp
  lab/curves_test.cpp
  lab/lab_procedure_test.cpp
  lab/paper_report_test.cpp
  calibration/calibration_test.cpp
)
target_link_libraries(crushlab_tests PRIVATE crushlab_lib GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(crushlab_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(crushlab_tests PRIVATE
  CRUSHLAB_EXE="$<TARGET_FILE:crushlab>"
  CRUSHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(crushlab_tests crushlab)
# Tests run two at a time (ctest -j2) with two OpenMP threads each: threads that wait must sleep, not spin.
gtest_discover_tests(crushlab_tests PROPERTIES LABELS default ENVIRONMENT OMP_WAIT_POLICY=PASSIVE DISCOVERY_TIMEOUT 60)

add_executable(crushlab_slow_tests
  verification/energy_gas_test.cpp
  genesis/paper_sphere_test.cpp
  genesis/genesis_checkpoint_slow_test.cpp
  lab/paper_quick_test.cpp
  calibration/fit_slow_test.cpp
  calibration/slurm_slow_test.cpp
)
target_link_libraries(crushlab_slow_tests PRIVATE crushlab_lib GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(crushlab_slow_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(crushlab_slow_tests PRIVATE
  CRUSHLAB_EXE="$<TARGET_FILE:crushlab>"
  CRUSHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(crushlab_slow_tests crushlab)
gtest_discover_tests(crushlab_slow_tests PROPERTIES LABELS slow ENVIRONMENT OMP_WAIT_POLICY=PASSIVE DISCOVERY_TIMEOUT 60)

# The Python module's tests (pytest, tests/python/), one ctest test per file, in the default suite; not in
# the sanitizer build, which has no module (docs/python.md).
if(CRUSHLAB_PYTHON)
  set(CRUSHLAB_PYTEST_FILES
    test_cases.py
    test_determinism.py
    test_simulation.py
    test_runs.py
    test_specimen.py
    test_calibration.py
    test_examples.py
    test_tools.py
  )
  foreach(_file IN LISTS CRUSHLAB_PYTEST_FILES)
    get_filename_component(_name "${_file}" NAME_WE)
    add_test(NAME python.${_name}
      COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/python/${_file}"
      WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/python")
    set_tests_properties(python.${_name} PROPERTIES LABELS default ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CRUSHLAB_EXE=$<TARGET_FILE:crushlab>;CRUSHLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_WAIT_POLICY=PASSIVE;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
