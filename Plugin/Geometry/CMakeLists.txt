# beGeometry: the OpenVDB-based, VTK-free geometry of the plugin (fiber hull, distance to a
# surface, bundle intersection). Separate from beCore so that beCore stays light to build and
# link; the Filters module and the unit tests link it.
add_library(beGeometry STATIC
  src/FiberVolume.cpp
  src/MarchingTets.cpp
  src/MeshOps.cpp
  src/FiberHull.cpp
  src/SurfaceDistance.cpp
  src/FiberDistance.cpp
  src/Geodesic.cpp
  src/BundleIntersection.cpp
)
target_include_directories(beGeometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OpenVDB (and TBB) stay private: the public headers are plain C++.
target_link_libraries(beGeometry PRIVATE OpenVDB::openvdb)
target_compile_options(beGeometry PRIVATE -Wall -Wextra)
