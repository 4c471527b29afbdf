# vtap engine: C++17 DEM library (vtap_core), pybind11 module vtap_engine._core, GoogleTest suite.
# The version lives only here; pyproject.toml reads it with scikit-build-core's regex provider.
cmake_minimum_required(VERSION 3.20)
project(vtap_engine VERSION 0.1.0 LANGUAGES CXX)

option(VTAP_ENGINE_TESTS "Build the GoogleTest suite (tests/cpp)" OFF)
option(VTAP_ENGINE_BENCH "Build the C++ micro-benchmarks (bench/*.cpp)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2, no -ffast-math: CGAL's filtered predicates rely on IEEE semantics (exactness of the triangulation).
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG -DCGAL_NDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG -DCGAL_NDEBUG")

# CGAL must not override our build type / flags.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
set(CGAL_DATA_DIR ".")
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)

# pybind11 from the venv of the interpreter that builds us (no build isolation).
if(NOT pybind11_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _pybind11_rc)
  if(_pybind11_rc EQUAL 0)
    set(pybind11_DIR "${_pybind11_dir}")
  endif()
endif()
find_package(pybind11 CONFIG REQUIRED)

# ---- core library ----------------------------------------------------------------------------------------------
file(GLOB VTAP_CORE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp")
add_library(vtap_core STATIC ${VTAP_CORE_SOURCES})
target_include_directories(vtap_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(vtap_core PUBLIC CGAL::CGAL Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_options(vtap_core PRIVATE -Wall -Wextra)

# Instruction set. make setup builds the engine on the machine that runs it, so by default ("auto") it targets the
# x86-64-v3 level (AVX2, FMA) when the build machine's CPU has it: the force loop then needs ~20 % fewer
# instructions and runs ~20 % faster (docs/performance.md). "generic" keeps baseline x86-64 (SSE2) code, for a
# build copied to other machines or run under valgrind; any other value is passed to -march.
# Fused multiply-adds round differently from a multiply and an add, so results differ in the last bits between
# builds; within one build they are bit-identical for any thread count (tests/test_world_state.py). CGAL's
# filtered predicates were derived for separately rounded operations: contact_detector.cpp gets no contraction.
set(VTAP_ENGINE_ARCH "auto" CACHE STRING "Instruction set of the engine: auto, generic, or a -march value")
include(CheckCXXCompilerFlag)
include(CheckCXXSourceRuns)
set(VTAP_ENGINE_MARCH "")
if(VTAP_ENGINE_ARCH STREQUAL "auto")
  check_cxx_compiler_flag("-march=x86-64-v3" VTAP_COMPILER_HAS_X86_64_V3)
  if(VTAP_COMPILER_HAS_X86_64_V3)
    check_cxx_source_runs("
      int main() {
        __builtin_cpu_init();
        return (__builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") &&
                __builtin_cpu_supports(\"bmi2\") && __builtin_cpu_supports(\"movbe\")) ? 0 : 1;
      }" VTAP_CPU_HAS_X86_64_V3)
    if(VTAP_CPU_HAS_X86_64_V3)
      set(VTAP_ENGINE_MARCH "x86-64-v3")
    endif()
  endif()
elseif(NOT VTAP_ENGINE_ARCH STREQUAL "generic")
  set(VTAP_ENGINE_MARCH "${VTAP_ENGINE_ARCH}")
endif()
if(VTAP_ENGINE_MARCH)
  message(STATUS "vtap engine: -march=${VTAP_ENGINE_MARCH}")
  target_compile_options(vtap_core PUBLIC "-march=${VTAP_ENGINE_MARCH}")
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/contact_detector.cpp" PROPERTIES
                              COMPILE_OPTIONS "-ffp-contract=off")
else()
  message(STATUS "vtap engine: generic x86-64 code")
endif()
target_compile_definitions(vtap_core PUBLIC VTAP_ENGINE_MARCH="${VTAP_ENGINE_MARCH}")
target_compile_definitions(vtap_core PUBLIC VTAP_ENGINE_VERSION="${PROJECT_VERSION}")

# ---- Python module ---------------------------------------------------------------------------------------------
file(GLOB VTAP_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp")
# build_info()["source_digest"]: a hash of every engine source and the -march, recomputed whenever one changes.
file(GLOB_RECURSE VTAP_DIGESTED_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*"
     "${CMAKE_CURRENT_SOURCE_DIR}/include/*" "${CMAKE_CURRENT_SOURCE_DIR}/bindings/*")
set(VTAP_DIGEST_HEADER "${CMAKE_CURRENT_BINARY_DIR}/generated/vtap_source_digest.hpp")
add_custom_command(OUTPUT "${VTAP_DIGEST_HEADER}"
                   COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}" "-DOUTPUT=${VTAP_DIGEST_HEADER}"
                           "-DMARCH=${VTAP_ENGINE_MARCH}" -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/source_digest.cmake"
                   DEPENDS ${VTAP_DIGESTED_FILES} "${CMAKE_CURRENT_SOURCE_DIR}/cmake/source_digest.cmake"
                   COMMENT "vtap engine: source digest" VERBATIM)
pybind11_add_module(_core MODULE ${VTAP_BINDING_SOURCES} "${VTAP_DIGEST_HEADER}")
target_include_directories(_core PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/bindings" "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(_core PRIVATE vtap_core)
install(TARGETS _core LIBRARY DESTINATION vtap_engine)

# ---- tests -----------------------------------------------------------------------------------------------------
if(VTAP_ENGINE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB VTAP_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/*.cpp")
  if(VTAP_TEST_SOURCES)
    add_executable(vtap_engine_tests ${VTAP_TEST_SOURCES})
    target_link_libraries(vtap_engine_tests PRIVATE vtap_core GTest::gtest GTest::gtest_main)
    # PRE_TEST: list the tests when ctest runs, not at build time (keeps the pip build from running test binaries).
    gtest_discover_tests(vtap_engine_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
  endif()
endif()

# ---- benchmarks (optional) ----------------------------------------------------------------------------------------
# Plain drivers (each bench/*.cpp has its own main), e.g. profile_step for perf/callgrind with symbols.
if(VTAP_ENGINE_BENCH)
  file(GLOB VTAP_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp")
  foreach(_src ${VTAP_BENCH_SOURCES})
    get_filename_component(_name "${_src}" NAME_WE)
    add_executable(${_name} "${_src}")
    target_link_libraries(${_name} PRIVATE vtap_core)
  endforeach()
endif()
