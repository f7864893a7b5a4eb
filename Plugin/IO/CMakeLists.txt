set(classes
  vtkBENIfTIReaderBase
  vtkBEDWIReader
  vtkBESHImageReader
  vtkBETractogramReader
  vtkBETractogramWriterBase
  vtkBETckWriter
  vtkBETrkWriter
  vtkBEHARDIPhantom)

vtk_module_add_module(BundleExplorer::IO
  CLASSES ${classes}
  SOURCES vtkBETractogramConversion.cxx
  PRIVATE_HEADERS vtkBETractogramConversion.h vtkBEImagePiece.h)
find_package(ZLIB REQUIRED)
vtk_module_link(BundleExplorer::IO PRIVATE beCore ZLIB::ZLIB)
