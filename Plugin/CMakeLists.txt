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

# Qt GUI glue, only where ParaView's Qt components were found (top-level BE_WITH_QT): the
# "Hull Marker" group of the Fiber Hull representation (panel_widget="BEHullMarker") with
# click-to-place on the hull. Without it the group falls back to plain number fields.
set(be_ui_interfaces)
set(be_ui_sources)
if(BE_WITH_QT)
  paraview_plugin_add_property_widget(
    KIND GROUP_WIDGET
    TYPE "BEHullMarker"
    CLASS_NAME pqBEHullMarkerPropertyWidget
    INTERFACES be_marker_interfaces
    SOURCES be_marker_sources)
  list(APPEND be_ui_interfaces ${be_marker_interfaces})
  list(APPEND be_ui_sources ${be_marker_sources}
    Qt/pqBEHullMarkerPropertyWidget.cxx Qt/pqBEHullMarkerPropertyWidget.h)
endif()

paraview_add_plugin(BundleExplorer
  VERSION "${PROJECT_VERSION}"
  SOURCES ColorMaps/vtkBEColorMaps.cxx ${be_ui_sources}
  UI_INTERFACES ${be_ui_interfaces}
  MODULES BundleExplorer::IO BundleExplorer::Filters BundleExplorer::Representations
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/IO/vtk.module" "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Representations/vtk.module"
  SERVER_MANAGER_XML ${be_sm_xml})
target_include_directories(BundleExplorer PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(BundleExplorer PRIVATE ParaView::RemotingViews ParaView::RemotingServerManager
  ParaView::RemotingCore VTK::ParallelCore VTK::jsoncpp)
if(BE_WITH_QT)
  target_include_directories(BundleExplorer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Qt")
  target_link_libraries(BundleExplorer PRIVATE ParaView::pqApplicationComponents
    ParaView::pqComponents ParaView::pqCore)
endif()
