# The BundleExplorer ParaView plugin: VTK modules (thin wrappers around beCore) plus the
# server-manager XML in ../ServerManager, which is the plugin's public API.
set(be_sm_xml
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerReaders.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerWriters.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerSources.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerFilters.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerGeometry.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerRepresentations.xml")

# Color maps shipped with the plugin: the JSON (also importable by hand through ParaView's
# preset dialog) is embedded and registered when the plugin loads (ColorMaps/vtkBEColorMaps.cxx).
set(be_colormaps "${CMAKE_CURRENT_SOURCE_DIR}/ColorMaps/BundleExplorerColorMaps.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${be_colormaps}")
file(READ "${be_colormaps}" be_colormaps_json)
configure_file(ColorMaps/vtkBEColorMapsJSON.h.in "${CMAKE_CURRENT_BINARY_DIR}/vtkBEColorMapsJSON.h" @ONLY)

paraview_add_plugin(BundleExplorer
  VERSION "${PROJECT_VERSION}"
  SOURCES ColorMaps/vtkBEColorMaps.cxx
  MODULES BundleExplorer::IO BundleExplorer::Filters BundleExplorer::Representations
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/IO/vtk.module" "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Representations/vtk.module"
  SERVER_MANAGER_XML ${be_sm_xml})
target_include_directories(BundleExplorer PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(BundleExplorer PRIVATE ParaView::RemotingViews ParaView::RemotingServerManager
  ParaView::RemotingCore VTK::ParallelCore VTK::jsoncpp)
