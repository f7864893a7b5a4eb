include(GoogleTest)

# --- fuzz: libFuzzer targets for each tractogram parser (clang only) -----------------------
set(BE_FUZZ_SECONDS 60 CACHE STRING "How long each fuzz test runs")
if(BE_FUZZ)
  foreach(fmt tck trk trx mif)
    add_executable(fuzz_${fmt} Fuzz/fuzz_${fmt}.cpp)
    target_compile_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${fmt} PRIVATE beCore)
    # The fuzzer adds what it finds to a corpus in the build tree, seeded from Testing/Fuzz.
    set(corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus_${fmt}")
    file(MAKE_DIRECTORY "${corpus}")
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/Fuzz/corpus/${fmt}")
      file(COPY "${CMAKE_CURRENT_SOURCE_DIR}/Fuzz/corpus/${fmt}/" DESTINATION "${corpus}")
    endif()
    add_test(NAME fuzz_${fmt}
      COMMAND fuzz_${fmt} -max_total_time=${BE_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10
        -print_final_stats=1 "${corpus}")
    set_tests_properties(fuzz_${fmt} PROPERTIES LABELS fuzz TIMEOUT 600)
  endforeach()
  return() # the fuzz build (clang, instrumented) builds nothing else
endif()


# --- unit: GoogleTest on the VTK-free library, no display ---------------------------------
add_executable(beUnitTests
  Unit/TestTractogramIO.cpp
  Unit/TestGradientTable.cpp
  Unit/TestPhantom.cpp
  Unit/TestSphericalHarmonics.cpp
  Unit/TestHARDIModel.cpp
  Unit/TestCSD.cpp
  Unit/TestPeakFit.cpp
  Unit/TestTracking.cpp
  Unit/TestMifFormat.cpp
)
target_link_libraries(beUnitTests PRIVATE beCore GTest::gtest_main)
# Geometry (OpenVDB, not in the fuzz build): fiber hull, distance, bundle intersection.
if(TARGET beGeometry)
  target_sources(beUnitTests PRIVATE Unit/TestFiberHull.cpp Unit/TestSurfaceDistance.cpp Unit/TestBundleIntersection.cpp)
  target_link_libraries(beUnitTests PRIVATE beGeometry)
  # the sparse-volume stages against the OpenVDB routines they stand in for (internal header)
  target_sources(beUnitTests PRIVATE Unit/TestVdbStages.cpp)
  target_include_directories(beUnitTests PRIVATE ${PROJECT_SOURCE_DIR}/Plugin/Geometry/src)
  target_link_libraries(beUnitTests PRIVATE OpenVDB::openvdb)
  # The same independent checks for the pvpython tests' meshes (BE_MESH_CHECK).
  add_executable(mesh_check Unit/mesh_check.cpp)
endif()
target_compile_definitions(beUnitTests PRIVATE
  BE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/Data"
  BE_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(beUnitTests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
# The sanitizer build is core-only (no OpenVDB), so the geometry's bad-input cases (empty,
# single-point and NaN fibers) also run under valgrind's memcheck: an out-of-bounds read fails.
find_program(BE_VALGRIND valgrind)
if(TARGET beGeometry AND BE_VALGRIND)
  add_test(NAME geometry_bad_input_memcheck
    COMMAND ${BE_VALGRIND} -q --error-exitcode=9 $<TARGET_FILE:beUnitTests> --gtest_filter=FiberHull.BadInput)
  set_tests_properties(geometry_bad_input_memcheck PROPERTIES LABELS unit TIMEOUT 600)
endif()

# --- benchmark: reader speed/memory CLI driven by Benchmarks/bench_tractogram_read.py ------
add_executable(bench_read Benchmarks/bench_read.cpp)
target_link_libraries(bench_read PRIVATE beCore)
# --- benchmark: HARDI model (2 threads) against DIPY, driven by Benchmarks/bench_hardi.py ---
find_package(Threads REQUIRED)
add_executable(bench_hardi Benchmarks/bench_hardi.cpp)
target_link_libraries(bench_hardi PRIVATE beCore Threads::Threads)

# Independent references for the gradient convention (MRtrix) and the signal model (DIPY).
set(be_tmp "${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_test(NAME fslgrad_mrtrix_fixture
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/Python/check_fslgrad_mrtrix.py ${be_tmp}/mrtrix_fixture)
set_tests_properties(fslgrad_mrtrix_fixture PROPERTIES FIXTURES_SETUP mrtrix_fixture LABELS unit)
add_test(NAME gradient_matches_mrtrix COMMAND beUnitTests --gtest_filter=GradientTable.MatchesMRtrix)
set_tests_properties(gradient_matches_mrtrix PROPERTIES FIXTURES_REQUIRED mrtrix_fixture LABELS unit
  ENVIRONMENT "BE_MRTRIX_FIXTURE_DIR=${be_tmp}/mrtrix_fixture")
add_test(NAME phantom_export COMMAND beUnitTests --gtest_filter=Phantom.ExportForDipyCheck)
set_tests_properties(phantom_export PROPERTIES FIXTURES_SETUP phantom_export LABELS unit
  ENVIRONMENT "BE_PHANTOM_EXPORT=${be_tmp}/phantom_export")
add_test(NAME phantom_matches_dipy
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/Python/check_phantom_dipy.py ${be_tmp}/phantom_export)
set_tests_properties(phantom_matches_dipy PROPERTIES FIXTURES_REQUIRED phantom_export LABELS unit)
# HARDI model (CSA ODF, GFA, peaks, ISMI) against DIPY CsaOdfModel + peaks_from_model.
add_executable(export_hardi Unit/export_hardi.cpp)
target_link_libraries(export_hardi PRIVATE beCore)
add_test(NAME hardi_export COMMAND export_hardi ${be_tmp}/hardi_export)
set_tests_properties(hardi_export PROPERTIES FIXTURES_SETUP hardi_export LABELS unit)
add_test(NAME hardi_matches_dipy
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/Python/check_hardi_dipy.py ${be_tmp}/hardi_export)
set_tests_properties(hardi_matches_dipy PROPERTIES FIXTURES_REQUIRED hardi_export LABELS unit)
# CSD (response, FOD peaks) beside MRtrix3 dwi2response fa / dwi2fod csd and DIPY CSD.
add_executable(export_csd Unit/export_csd.cpp)
target_link_libraries(export_csd PRIVATE beCore)
add_test(NAME csd_matches_peers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/Python/check_csd_peers.py $<TARGET_FILE:export_csd> ${be_tmp}/csd_export)
set_tests_properties(csd_matches_peers PROPERTIES LABELS unit TIMEOUT 600 SKIP_RETURN_CODE 77)
# Replaces operator new to count allocations, which ASan's allocator forbids
# (alloc-dealloc-mismatch): normal builds only.
if(NOT BE_SANITIZE)
  add_executable(hardi_no_alloc Unit/hardi_no_alloc.cpp)
  target_link_libraries(hardi_no_alloc PRIVATE beCore)
  add_test(NAME hardi_no_alloc COMMAND hardi_no_alloc)
  set_tests_properties(hardi_no_alloc PROPERTIES LABELS unit)
endif()

if(BE_CORE_ONLY)
  return()
endif()

# --- tests that need ParaView: pvpython, render, clientserver, mpi -------------------------
# (added by Testing/ParaView.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/ParaView.cmake OPTIONAL)
