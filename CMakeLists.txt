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
# For the machine it is built on: AVX's three-operand instructions shorten the vector
# code of the contact laws (CF 6 core, one thread: 8 % faster). With contraction off the
# results are the same bits as without it; build with -DTALUS_NATIVE=OFF for a binary
# that runs on any x86-64. AVX-512 is left out: 3-vectors gain nothing from it, and
# GCC 12 warns falsely inside Eigen's AVX-512 code.
option(TALUS_NATIVE "Compile for the building machine's processor (-march=native)" ON)
if(TALUS_NATIVE)
  add_compile_options(-march=native -mno-avx512f)
endif()
# Without AVX, GCC notes that the force laws' four-lane vectors (contact/lanes.hpp), passed
# by value, change the ABI: they never cross a library boundary (inline, one set of flags).
add_compile_options(-Wno-psabi)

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
# Eigen's 3-vectors in scalar arithmetic, not a two-lane packet plus one: GCC builds many
# 3-vectors (cross products, constructors) one component at a time on the stack, and a
# packet load of two such components cannot take them from the store buffer, a stall
# each time (perf: 11 % of the bond loop at one spot). Without the packets the contact
# laws run 4-12 % faster (cases 1-3, one thread, best of four). PUBLIC: every target must
# see Eigen the same way.
target_compile_definitions(talus_engine PUBLIC EIGEN_UNALIGNED_VECTORIZE=0)
# Eigen and the standard headers every file includes, parsed once per target instead of
# once per file: a clean build on 2 cores takes about a third less time (make test's
# 10-minute budget includes the build).
set(TALUS_COMMON_HEADERS <Eigen/Geometry> <vector> <algorithm> <cmath> <functional> <map> <random> <memory>)
target_precompile_headers(talus_engine PRIVATE ${TALUS_COMMON_HEADERS})

# The Lua layer. Debian's liblua5.4-c++ is Lua compiled as C++: lua_error unwinds with an
# exception, so destructors in binding functions run. libedit gives the REPL line editing.
find_library(TALUS_LUA_CXX_LIBRARY NAMES lua5.4-c++ REQUIRED)
find_path(TALUS_EDITLINE_INCLUDE_DIR editline/readline.h REQUIRED)
find_library(TALUS_EDITLINE_LIBRARY NAMES edit REQUIRED)
file(GLOB TALUS_LUA_SOURCES CONFIGURE_DEPENDS lua/*.cpp)
list(FILTER TALUS_LUA_SOURCES EXCLUDE REGEX "lua/main.cpp$")
add_library(talus_lua STATIC ${TALUS_LUA_SOURCES})
target_include_directories(talus_lua PUBLIC ${LUA_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/lua
                           PRIVATE ${TALUS_EDITLINE_INCLUDE_DIR})
target_link_libraries(talus_lua PUBLIC talus_engine ${TALUS_LUA_CXX_LIBRARY} ${TALUS_EDITLINE_LIBRARY})
target_compile_definitions(talus_lua PRIVATE TALUS_SOURCE_STDLIB="${CMAKE_CURRENT_SOURCE_DIR}/stdlib")
target_precompile_headers(talus_lua REUSE_FROM talus_engine)
add_executable(talus lua/main.cpp)
target_link_libraries(talus PRIVATE talus_lua)
add_executable(talus-bench-detect bench/detect_sizes.cpp)
target_link_libraries(talus-bench-detect PRIVATE talus_engine)
add_executable(talus-docgen engine/tools/docgen.cpp)
target_link_libraries(talus-docgen PRIVATE talus_engine)

enable_testing()
file(GLOB TALUS_ENGINE_TESTS CONFIGURE_DEPENDS tests/engine/*.cpp)
add_executable(engine-tests ${TALUS_ENGINE_TESTS})
target_link_libraries(engine-tests PRIVATE talus_engine doctest::doctest)
target_precompile_headers(engine-tests PRIVATE <doctest/doctest.h> ${TALUS_COMMON_HEADERS})
# main.cpp defines DOCTEST_CONFIG_IMPLEMENT before it includes doctest: no precompiled copy
set_source_files_properties(tests/engine/main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
list(APPEND CMAKE_MODULE_PATH ${doctest_DIR})
include(doctest)
# Engine tests run one thread each unless a test sets its own count, so that ctest can
# run two test processes at once on two cores without oversubscribing them.
# (passive waiting: a test that runs two threads beside another test must not spin)
doctest_discover_tests(engine-tests PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
add_test(NAME docs-contact-models-up-to-date
         COMMAND talus-docgen --check ${CMAKE_CURRENT_SOURCE_DIR}/docs/contact-models.md)
add_test(NAME docs-lua-reference-up-to-date
         COMMAND talus run stdlib/talus/docgen.lua check=docs/lua-reference.md
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})

# Lua suites: one ctest test per file, run by `talus test` from the source tree.
file(GLOB TALUS_LUA_TESTS CONFIGURE_DEPENDS tests/lua/test_*.lua)
foreach(t ${TALUS_LUA_TESTS})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME lua-${n} COMMAND talus test ${t} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(lua-${n} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;TALUS_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/test-out")
endforeach()
