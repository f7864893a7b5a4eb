# beCore: the VTK-free algorithm and file-format library. Everything here is testable with
# GoogleTest alone; the VTK modules are thin wrappers around it.
add_library(beCore STATIC
  src/Tractogram.cpp
  src/TckFormat.cpp
  src/TrkFormat.cpp
  src/TrxFormat.cpp
  src/GradientTable.cpp
  src/Phantom.cpp
  src/SphericalHarmonics.cpp
  src/SphereMesh.cpp
  src/HARDIModel.cpp
  src/HARDIModelCSD.cpp
  src/PeakFit.cpp
  src/SingleFiberResponse.cpp
  src/Tracking.cpp
  src/DistanceTransform.cpp
  src/MifFormat.cpp
)
target_include_directories(beCore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(ZLIB REQUIRED)
target_link_libraries(beCore PUBLIC Eigen3::Eigen PRIVATE PkgConfig::LIBZIP ZLIB::ZLIB)
target_compile_options(beCore PRIVATE -Wall -Wextra)
