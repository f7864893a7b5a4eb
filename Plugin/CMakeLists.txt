# The BundleExplorer ParaView plugin: VTK modules (thin wrappers around beCore) plus the
# server-manager XML in ../ServerManager, which is the plugin's public API.
set(be_sm_xml
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerReaders.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerWriters.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerSources.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerFilters.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerGeometry.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerRepresentations.xml")

paraview_add_plugin(BundleExplorer
  VERSION "${PROJECT_VERSION}"
  MODULES BundleExplorer::IO BundleExplorer::Filters BundleExplorer::Representations
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/IO/vtk.module" "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Representations/vtk.module"
  SERVER_MANAGER_XML ${be_sm_xml})
