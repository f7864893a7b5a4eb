set(classes
  vtkBEFiberTracking
  vtkBEHARDIModel
  vtkBEFiberHull
  vtkBEFiberDistance
  vtkBEBundleIntersection)

vtk_module_add_module(BundleExplorer::Filters
  CLASSES ${classes}
  SOURCES vtkBEImageArrays.cxx vtkBEGeometryInput.cxx
  PRIVATE_HEADERS vtkBEImageArrays.h vtkBEGeometryInput.h)
vtk_module_link(BundleExplorer::Filters PRIVATE beCore)
# Hull, distance and intersection (OpenVDB inside; its headers stay out of the wrappers).
vtk_module_link(BundleExplorer::Filters PRIVATE beGeometry)
