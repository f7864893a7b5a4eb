<ServerManagerConfiguration>
  <!-- Hull, distance coloring and bundle intersection (beGeometry, OpenVDB). -->
  <ProxyGroup name="filters">
    <SourceProxy name="FiberHull" class="vtkBEFiberHull" label="Fiber Hull">
      <Documentation short_help="Closed surface around a fiber bundle."
                     long_help="Rasterizes the fibers on a sparse grid, closes the volume, extracts a closed manifold surface and smooths it without letting it enter the fibers.">
        The paper's hull: volume rasterization of the fibers (tubes of FiberRadius on a sparse
        OpenVDB grid of VoxelSize), volume filtering (morphological closing by ClosingSteps
        voxels, dilation by DilationSteps), surface extraction (closed, manifold, free of
        self-intersections: OpenVDB's dual mesher, checked, with marching tetrahedra as the
        fallback) and surface smoothing (SmoothingIterations passes of
        SmoothingStrength). With KeepOutsideFibers the rasterized fiber volume is an obstacle
        the smoothed surface may not enter. One outward-oriented triangle surface with point
        Normals per bundle (cell array BundleArrayName) and connected component; cell arrays
        Bundle and HullId, field arrays HullVolume, RasterizedFiberVolume, VoxelSize and
        FiberRadius, SparseGridBytes (memory the sparse grids held at their largest). Editing: select fibers and Extract Selection (or Threshold on SeedId)
        and apply Fiber Hull to the result; the hull follows the selection.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>Fibers: line or polyline cells (Fiber Tracking, a tractogram reader,
          Extract Selection or Threshold of those).</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="VoxelSize" command="SetVoxelSize" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Voxel edge of the rasterization grid in mm (default 0: automatic, the
          longest side of the fibers' bounding box / 100, or 1 mm for a degenerate box).
          Halving it quadruples the surface's triangles.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FiberRadius" command="SetFiberRadius" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="20"/>
        <Documentation>Each fiber is rasterized as a tube of this radius in mm (default 0: one
          voxel).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ClosingSteps" command="SetClosingSteps" number_of_elements="1" default_values="2">
        <IntRangeDomain name="range" min="0" max="20"/>
        <Documentation>Morphological closing by a ball of this radius in voxels (default 2):
          fills the gaps between neighbouring fibers.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="DilationSteps" command="SetDilationSteps" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="20"/>
        <Documentation>Extra dilation by a ball of this radius in voxels after the closing
          (default 0).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SmoothingIterations" command="SetSmoothingIterations" number_of_elements="1" default_values="20">
        <IntRangeDomain name="range" min="0" max="500"/>
        <Documentation>Surface smoothing passes (default 20; 0 keeps the extracted surface).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SmoothingStrength" command="SetSmoothingStrength" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0.01" max="1"/>
        <Documentation>Fraction of the way to the neighbours' centroid a vertex moves per pass
          (default 0.5).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SmoothingMethod" command="SetSmoothingMethod" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Taubin"/>
          <Entry value="1" text="Laplacian"/>
        </EnumerationDomain>
        <Documentation>Taubin (default): alternating shrink and inflate steps, no shrinkage.
          Laplacian: plain umbrella smoothing, which shrinks the hull onto the fibers when
          KeepOutsideFibers is on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="KeepOutsideFibers" command="SetKeepOutsideFibers" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>While smoothing, no vertex may move into the rasterized fiber volume
          (default on): the hull keeps enclosing the fibers instead of cutting into complex
          bundles.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FillCavities" command="SetFillCavities" number_of_elements="1"
                         default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Drop the surfaces of empty voids enclosed by a hull, so that every hull
          is a solid (default on).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="BundleArrayName" command="SetBundleArrayName" number_of_elements="1"
                            default_values="Bundle" panel_visibility="advanced">
        <Documentation>Numeric cell array that groups fibers into bundles, one hull each
          (default "Bundle", as the phantom's fibers carry; ignored when absent; empty: all
          fibers together).</Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Rasterization">
        <Property name="VoxelSize"/>
        <Property name="FiberRadius"/>
        <Property name="BundleArrayName"/>
      </PropertyGroup>
      <PropertyGroup label="Volume filtering">
        <Property name="ClosingSteps"/>
        <Property name="DilationSteps"/>
        <Property name="FillCavities"/>
      </PropertyGroup>
      <PropertyGroup label="Surface smoothing">
        <Property name="SmoothingIterations"/>
        <Property name="SmoothingStrength"/>
        <Property name="SmoothingMethod"/>
        <Property name="KeepOutsideFibers"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BundleExplorer"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="FiberDistance" class="vtkBEFiberDistance" label="Fiber Distance">
      <Documentation short_help="Signed distance of every fiber point to a surface."
                     long_help="Adds HullDistance (mm, negative inside) per point: the distance to the Surface input, or to the fibers' own hull.">
        Distance coloring (paper 3.4): per point, the signed distance in mm (negative inside)
        to the Surface input (another bundle's hull, a segmentation, a Sphere), or, without
        one, to the fibers' own hull computed with the hull properties (each fiber to its own
        bundle's hull when BundleArrayName is present). Exact point-triangle distances (within
        0.02 mm), as exact far from the surface as near it. A surface that is not closed gives
        unsigned distances and a warning. Output point array HullDistance.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>Fibers (line or polyline cells); every point gets a distance.</Documentation>
      </InputProperty>
      <InputProperty name="Surface" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Hints><Optional/></Hints>
        <Documentation>Optional closed surface (polygons or triangle strips). Without it the
          fibers' own hull is used.</Documentation>
      </InputProperty>
      <StringVectorProperty name="ResultArrayName" command="SetResultArrayName" number_of_elements="1"
                            default_values="HullDistance" panel_visibility="advanced">
        <Documentation>Name of the output point array (default HullDistance).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="VoxelSize" command="SetVoxelSize" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Own hull only: voxel edge in mm (default 0: automatic, as Fiber Hull).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FiberRadius" command="SetFiberRadius" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="20"/>
        <Documentation>Own hull only: rasterization radius in mm (default 0: one voxel).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ClosingSteps" command="SetClosingSteps" number_of_elements="1"
                         default_values="2" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="20"/>
        <Documentation>Own hull only: closing radius in voxels (default 2).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="DilationSteps" command="SetDilationSteps" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="20"/>
        <Documentation>Own hull only: dilation in voxels (default 0).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SmoothingIterations" command="SetSmoothingIterations" number_of_elements="1"
                         default_values="20" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="500"/>
        <Documentation>Own hull only: smoothing passes (default 20).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SmoothingStrength" command="SetSmoothingStrength" number_of_elements="1"
                            default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="1"/>
        <Documentation>Own hull only: smoothing step (default 0.5).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="KeepOutsideFibers" command="SetKeepOutsideFibers" number_of_elements="1"
                         default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Own hull only: keep the smoothed hull out of the fibers (default on).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="BundleArrayName" command="SetBundleArrayName" number_of_elements="1"
                            default_values="Bundle" panel_visibility="advanced">
        <Documentation>Own hull only: cell array grouping fibers into bundles; each fiber is
          measured against its own bundle's hull (default "Bundle"; ignored when absent).</Documentation>
      </StringVectorProperty>
      <Hints>
        <ShowInMenu category="BundleExplorer"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="BundleIntersection" class="vtkBEBundleIntersection" label="Bundle Intersection">
      <Documentation short_help="Overlap of a hull with a second bundle."
                     long_help="Adds Overlap to the hull (distance along the surface to the overlap's outline, negative inside the other bundle) and outputs the overlap as an image mask.">
        Intersection marking (paper 4.2.1): the hull (Input) and the second bundle (Bundle:
        fibers, made solid as their hull volume, or a closed surface) are rasterized on one
        sparse grid of VoxelSize and intersected. Output 0 is the hull with point array
        Overlap: the distance in mm along the hull's surface to the outline of the part inside
        the other bundle, negative inside it, so a shader can draw Overlap &lt; 0 transparent
        and |Overlap| &lt; w as the outline; field array OverlapVolume (mm^3). Output 1 is an
        image mask OverlapMask (1 inside both bundles, 0 elsewhere) over the hull's bounding
        box, for a 3D-texture route.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>A closed hull surface (Fiber Hull output).</Documentation>
      </InputProperty>
      <InputProperty name="Bundle" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>The second bundle: fibers (line cells) or a closed surface (polygons).</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="VoxelSize" command="SetVoxelSize" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Voxel edge of the common grid and of the mask image in mm (default 0:
          automatic, the longest side of the hull's bounding box / 100).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FiberRadius" command="SetFiberRadius" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="20"/>
        <Documentation>Fibers on the Bundle port: rasterization radius in mm (default 0: one
          voxel).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ClosingSteps" command="SetClosingSteps" number_of_elements="1"
                         default_values="2" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="20"/>
        <Documentation>Fibers on the Bundle port: closing radius in voxels (default 2).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="DilationSteps" command="SetDilationSteps" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="20"/>
        <Documentation>Fibers on the Bundle port: dilation in voxels (default 0).</Documentation>
      </IntVectorProperty>
      <OutputPort name="Hull" index="0"/>
      <OutputPort name="OverlapMask" index="1"/>
      <Hints>
        <ShowInMenu category="BundleExplorer"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
