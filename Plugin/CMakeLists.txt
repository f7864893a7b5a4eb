# The BundleExplorer ParaView plugin: VTK modules (thin wrappers around beCore) plus the
# server-manager XML in ../ServerManager, which is the plugin's public API.
set(be_sm_xml
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerReaders.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerWriters.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/BundleExplorerSources.xml")

paraview_add_plugin(BundleExplorer
  VERSION "${PROJECT_VERSION}"
  MODULES BundleExplorer::IO
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/IO/vtk.module"
  SERVER_MANAGER_XML ${be_sm_xml})
