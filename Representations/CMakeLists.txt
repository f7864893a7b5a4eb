# Mappers and representations (one class per file). The GLSL lives in ../Shaders and is
# compiled into the library (vtk_encode_string), so pvserver and pvbatch need no files.
if(NOT COMMAND vtk_encode_string)
  include(vtkEncodeString)
endif()

set(classes
  vtkBEStreamtubesMapper
  vtkBEStreamtubesRepresentation)

set(private_sources
  vtkBEStreamtubesMapperHelper.cxx)
set(private_headers
  vtkBEStreamtubesMapperHelper.h)

set(shaders
  vtkBEStreamtubesVS
  vtkBEStreamtubesGS
  vtkBEStreamtubesFS)
foreach(shader IN LISTS shaders)
  vtk_encode_string(
    INPUT "${CMAKE_CURRENT_SOURCE_DIR}/../Shaders/${shader}.glsl"
    NAME "${shader}"
    HEADER_OUTPUT shader_header
    SOURCE_OUTPUT shader_source)
  list(APPEND private_sources "${shader_source}")
  list(APPEND private_headers "${shader_header}")
endforeach()

# --- Fiber Hull representation (issue 7) ---
list(APPEND classes
  vtkBEFiberHullMapper
  vtkBEFiberHullSilhouetteMapper
  vtkBEFiberHullOverlayActor
  vtkBEFiberHullRepresentation)
list(APPEND private_sources vtkBEFiberHullMapperHelper.cxx)
list(APPEND private_headers vtkBEFiberHullMapperHelper.h)
foreach(shader IN ITEMS vtkBEFiberHullVS vtkBEFiberHullFS vtkBEFiberHullSilhouetteFS)
  vtk_encode_string(
    INPUT "${CMAKE_CURRENT_SOURCE_DIR}/../Shaders/${shader}.glsl"
    NAME "${shader}"
    HEADER_OUTPUT shader_header
    SOURCE_OUTPUT shader_source)
  list(APPEND private_sources "${shader_source}")
  list(APPEND private_headers "${shader_header}")
endforeach()

vtk_module_add_module(BundleExplorer::Representations
  CLASSES ${classes}
  SOURCES ${private_sources}
  PRIVATE_HEADERS ${private_headers})
