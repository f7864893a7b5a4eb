include(GoogleTest)

# --- unit: GoogleTest on the VTK-free library, no display ---------------------------------
add_executable(beUnitTests
  Unit/TestTractogramIO.cpp
  Unit/TestGradientTable.cpp
  Unit/TestPhantom.cpp
  Unit/TestSphericalHarmonics.cpp
)
target_link_libraries(beUnitTests PRIVATE beCore GTest::gtest_main)
target_compile_definitions(beUnitTests PRIVATE
  BE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/Data"
  BE_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(beUnitTests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# --- fuzz: libFuzzer targets for each tractogram parser (clang only) -----------------------
if(BE_FUZZ)
  foreach(fmt tck trk trx)
    add_executable(fuzz_${fmt} Fuzz/fuzz_${fmt}.cpp)
    target_compile_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${fmt} PRIVATE beCore)
  endforeach()
endif()

if(BE_CORE_ONLY)
  return()
endif()

# --- tests that need ParaView: pvpython, render, clientserver, mpi -------------------------
# (added by Testing/ParaView.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/ParaView.cmake OPTIONAL)
