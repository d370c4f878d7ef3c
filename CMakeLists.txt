cmake_minimum_required(VERSION 3.20)
project(talus VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -ffp-contract=off: no fused multiply-add contraction, so results do not depend on
# which expressions the compiler chose to fuse (part of bit-reproducibility).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra -ffp-contract=off)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(Lua 5.4 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(doctest REQUIRED)

file(GLOB_RECURSE TALUS_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cpp)
list(FILTER TALUS_ENGINE_SOURCES EXCLUDE REGEX "engine/(examples|tools)/")
add_library(talus_engine STATIC ${TALUS_ENGINE_SOURCES})
target_include_directories(talus_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/engine)
target_include_directories(talus_engine SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(talus_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX ${HDF5_C_LIBRARIES})
target_compile_definitions(talus_engine PUBLIC TALUS_VERSION="${PROJECT_VERSION}")

add_executable(talus-quickstart engine/examples/quickstart.cpp)
target_link_libraries(talus-quickstart PRIVATE talus_engine)
add_executable(talus-bench-detect bench/detect_sizes.cpp)
target_link_libraries(talus-bench-detect PRIVATE talus_engine)
add_executable(talus-docgen engine/tools/docgen.cpp)
target_link_libraries(talus-docgen PRIVATE talus_engine)

enable_testing()
file(GLOB TALUS_ENGINE_TESTS CONFIGURE_DEPENDS tests/engine/*.cpp)
add_executable(engine-tests ${TALUS_ENGINE_TESTS})
target_link_libraries(engine-tests PRIVATE talus_engine doctest::doctest)
list(APPEND CMAKE_MODULE_PATH ${doctest_DIR})
include(doctest)
# Engine tests run one thread each unless a test sets its own count, so that ctest can
# run two test processes at once on two cores without oversubscribing them.
doctest_discover_tests(engine-tests PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME docs-contact-models-up-to-date
         COMMAND talus-docgen --check ${CMAKE_CURRENT_SOURCE_DIR}/docs/contact-models.md)
