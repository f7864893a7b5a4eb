cmake_minimum_required(VERSION 3.16)
project(BundleExplorer VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# BE_CORE_ONLY builds the VTK-free library with its unit tests and fuzzers, without ParaView:
# the sanitizer and fuzz builds use it.
option(BE_CORE_ONLY "Build only the VTK-free library, unit tests and fuzz targets" OFF)
option(BE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BE_FUZZ "Build libFuzzer targets (needs clang)" OFF)
include(CTest)

if(BE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# libzip's CMake config wants the zipcmp tools; pkg-config needs only libzip-dev.
if(BE_FUZZ)
  # Coverage instrumentation for the library the fuzzers exercise.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(Eigen3 REQUIRED NO_MODULE)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()

add_subdirectory(Plugin/Core)

# beGeometry (hull, distance, intersection) needs OpenVDB 10. The fuzz build does not build it,
# nor (for now) the sanitizer build: OpenVDB under ASan compiles for a very long time on 2 cores.
if(NOT BE_FUZZ AND NOT BE_SANITIZE)
  list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
  find_package(OpenVDB REQUIRED)
  add_subdirectory(Plugin/Geometry)
endif()

if(NOT BE_CORE_ONLY)
  # Only the server-side components: pvserver/pvbatch builds must not need Qt.
  find_package(ParaView REQUIRED COMPONENTS RemotingCore RemotingServerManager RemotingViews)
  # Optional Qt GUI glue (Plugin/Qt: click-to-place hull marker). ParaView's Qt components
  # abort the configure when one of the Qt5 modules they need is missing, so look for those
  # quietly first; without them the plugin builds without GUI code (pvserver/pvbatch/pvpython
  # never need it).
  option(BE_USE_QT "Build the Qt GUI glue when ParaView's Qt components and Qt5 are found" ON)
  set(BE_WITH_QT OFF)
  if(BE_USE_QT AND PARAVIEW_USE_QT)
    find_package(Qt5 5.15 QUIET COMPONENTS Core Gui Widgets OpenGL Network Svg Help)
    # The pq libraries' link interface names third-party targets that only these finds
    # create (Debian: libxml2-dev, libhdf5-dev, libnetcdf-dev, libboost-dev); a missing one
    # fails the generate step, so check them too.
    find_package(VTK QUIET COMPONENTS libxml2 hdf5 netcdf)
    find_package(Boost QUIET)
    set(be_qt_missing)
    foreach(t Qt5::Widgets Qt5::OpenGL Qt5::Svg Qt5::Help LibXml2::LibXml2 hdf5::hdf5 NetCDF::NetCDF Boost::boost)
      if(NOT TARGET ${t})
        list(APPEND be_qt_missing ${t})
      endif()
    endforeach()
    if(NOT be_qt_missing)
      find_package(ParaView QUIET COMPONENTS pqApplicationComponents pqComponents pqCore)
      if(TARGET ParaView::pqApplicationComponents)
        set(BE_WITH_QT ON)
      endif()
    else()
      message(STATUS "BundleExplorer: no Qt GUI glue, missing ${be_qt_missing}")
    endif()
  endif()
  message(STATUS "BundleExplorer Qt GUI glue: ${BE_WITH_QT}")
  # ParaView loads plugins as shared libraries.
  set(BUILD_SHARED_LIBS ON)
  include(GNUInstallDirs)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

  # paraview.plugin lives in Plugin/: paraview_plugin_build() add_subdirectory()s the folder
  # that holds it, which cannot be this one.
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
    PLUGINS ${plugins}
    DISABLE_XML_DOCUMENTATION ON)
  set(BE_PLUGIN_DIR
    "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins/BundleExplorer")
endif()

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
