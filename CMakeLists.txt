cmake_minimum_required(VERSION 3.25)
project(crushlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CRUSHLAB_WERROR "Treat warnings as errors" OFF)
option(CRUSHLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CRUSHLAB_BUILD_TESTS "Build the tests" ON)

find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

# One floating-point contraction rule in every build: results are bitwise identical across thread counts.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -ffp-contract=off)
if(CRUSHLAB_WERROR)
  add_compile_options(-Werror)
endif()
if(CRUSHLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_library(crushlab_lib
  src/core/parallel.cpp
  src/model/ball_store.cpp
  src/model/wall.cpp
  src/model/contact_table.cpp
  src/contact/flat_joint_geometry.cpp
  src/contact/flat_joint.cpp
  src/search/neighbour_search.cpp
  src/engine/simulation.cpp
  src/engine/joints.cpp
  src/genesis/random_packing.cpp
  src/genesis/genesis.cpp
  src/genesis/specimen_metrics.cpp
  src/io/case_file.cpp
  src/io/case_build.cpp
  src/io/genesis_case.cpp
  src/io/csv_writer.cpp
  src/io/crack_log.cpp
  src/io/specimen_file.cpp
  src/io/vtk_writer.cpp
  src/io/run_directory.cpp
  src/app/run_case.cpp
  src/app/bench.cpp
  src/app/genesis_command.cpp
)
set_target_properties(crushlab_lib PROPERTIES OUTPUT_NAME crushlab)
target_include_directories(crushlab_lib PUBLIC src)

target_compile_definitions(crushlab_lib PUBLIC CRUSHLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(crushlab_lib PUBLIC OpenMP::OpenMP_CXX PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)

add_executable(crushlab src/app/main.cpp)
target_link_libraries(crushlab PRIVATE crushlab_lib CLI11::CLI11)

if(CRUSHLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
