<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ================================================================== -->
    <RepresentationProxy name="BEStreamtubesRepresentation"
                         class="vtkBEStreamtubesRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="SurfaceRepresentation">
      <Documentation short_help="Polylines drawn as shaded streamtubes.">
        ParaView's Surface representation with polylines drawn as streamtubes: a geometry
        shader turns each line segment into a view-oriented quad, through which the fragment
        shader ray-casts the segment's piece of tube (mitered at gentle joints, rounded by a
        sphere at sharp joints and fiber ends, so there are no gaps or kinks from any view,
        end-on included), shades it with the view's lights, draws a black outline band and
        writes the depth of the round surface, so tubes intersect each other and surfaces
        correctly. Coloring by arrays,
        lookup tables, opacity, picking and selection work as for Surface. Polygons and other
        cells keep the Surface look. Changing the streamtube properties re-executes no filter.
      </Documentation>

      <DoubleVectorProperty name="TubeRadius"
                            command="SetTubeRadius"
                            number_of_elements="1"
                            default_values="0.25">
        <BoundsDomain name="bounds" mode="scaled_extent" scale_factor="0.004">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          Tube radius in world units (the data's units, e.g. mm). Defaults to 0.4% of the
          largest extent of the data when it is shown, else 0.25.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="OutlineWidth"
                            command="SetOutlineWidth"
                            number_of_elements="1"
                            default_values="0.15">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Width of the black outline band along the tube's silhouette, as a fraction of the
          tube radius (0 to 1). 0 turns the outline off. Default 0.15.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="ColorCoding"
                         command="SetColorCoding"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Color Map" />
          <Entry value="1" text="Direction" />
          <Entry value="2" text="ISMI" />
          <Entry value="3" text="Hull Distance" />
        </EnumerationDomain>
        <Documentation>
          How the tubes are colored. "Color Map": ParaView's usual coloring (solid color, or
          the array chosen for coloring through its lookup table, with scalar bar and color map
          editor). "Direction": the absolute local tangent as RGB (x red, y green, z blue).
          "ISMI": the ISMIArrayName point array, isotropic (0) white, single fiber (1) yellow,
          multiple fibers (2) red. "Hull Distance": the DistanceArrayName point array, red at
          distance 0 (near the hull) to white at MaxDistance and beyond (absolute values). A
          missing array draws the lookup table's NaN color. Default "Color Map".
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="DepthMode"
                         command="SetDepthMode"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic" />
          <Entry value="1" text="Folded Strip" />
          <Entry value="2" text="Exact" />
        </EnumerationDomain>
        <Documentation>
          How the tubes' fragments get the depth of their round surface (so tubes cut through
          each other and through surfaces correctly). "Folded Strip": the tube's strip is
          folded towards the viewer onto the tube (within 0.074 radii of the round surface,
          0.207 for tubes under 4 pixels in radius), which lets the GPU skip hidden fragments
          before shading them; where wide tubes cut through each other the curves show faint
          corners. "Exact": the ray cast's depth per fragment; dense bundles render slower,
          most on software rendering (Mesa llvmpipe: about twice the frame time).
          "Automatic" (default): the folded strip while the tubes are under 4 pixels in radius
          at the centre of the data (the error is then under a pixel), exact depth for wider
          ones. Representations/README.md has the measurements.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="MaxDistance"
                            command="SetMaxDistance"
                            number_of_elements="1"
                            default_values="5.0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Distance (world units) at which the "Hull Distance" coding reaches white. Default 5.
        </Documentation>
      </DoubleVectorProperty>

      <StringVectorProperty name="ISMIArrayName"
                            command="SetISMIArrayName"
                            number_of_elements="1"
                            default_values="ISMI">
        <Documentation>
          Point array read by the "ISMI" coding (values 0, 1, 2). Default "ISMI", as written
          by Fiber Tracking.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="DistanceArrayName"
                            command="SetDistanceArrayName"
                            number_of_elements="1"
                            default_values="HullDistance">
        <Documentation>
          Point array read by the "Hull Distance" coding. Default "HullDistance".
        </Documentation>
      </StringVectorProperty>

      <DoubleVectorProperty name="GPUBufferBytes"
                            command="GetGPUBufferBytes"
                            information_only="1"
                            number_of_elements="1"
                            default_values="0"
                            panel_visibility="never">
        <SimpleDoubleInformationHelper />
        <Documentation>
          Bytes of vertex and index buffers the streamtubes mapper holds on the GPU of the
          rendering process (0 before the first render). For benchmarks.
        </Documentation>
      </DoubleVectorProperty>
      <!-- End of BEStreamtubesRepresentation -->
    </RepresentationProxy>

    <!-- ================================================================== -->
    <Extension name="GeometryRepresentation">
      <Documentation>
        Adds "Streamtubes" to the representation types of polygonal and multiblock data.
      </Documentation>
      <RepresentationType subproxy="StreamtubesRepresentation"
                          text="Streamtubes"
                          subtype="Surface" />
      <SubProxy>
        <Proxy name="StreamtubesRepresentation"
               proxygroup="representations"
               proxyname="BEStreamtubesRepresentation" />
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Streamtubes">
            <Property name="TubeRadius" />
            <Property name="OutlineWidth" />
            <Property name="ColorCoding" />
            <Property name="MaxDistance" />
            <Property name="DepthMode" panel_visibility="advanced" />
            <Property name="ISMIArrayName" panel_visibility="advanced" />
            <Property name="DistanceArrayName" panel_visibility="advanced" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="Streamtubes" />
            </Hints>
          </PropertyGroup>
          <Property name="GPUBufferBytes" panel_visibility="never" />
        </ExposedProperties>
      </SubProxy>
    </Extension>

    <!-- ================================================================== -->
    <Extension name="UnstructuredGridRepresentation">
      <Documentation>
        Adds "Streamtubes" to the representation types of unstructured grids (line cells).
      </Documentation>
      <RepresentationType subproxy="StreamtubesRepresentation"
                          text="Streamtubes"
                          subtype="Surface" />
      <SubProxy>
        <Proxy name="StreamtubesRepresentation"
               proxygroup="representations"
               proxyname="BEStreamtubesRepresentation" />
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Streamtubes">
            <Property name="TubeRadius" />
            <Property name="OutlineWidth" />
            <Property name="ColorCoding" />
            <Property name="MaxDistance" />
            <Property name="DepthMode" panel_visibility="advanced" />
            <Property name="ISMIArrayName" panel_visibility="advanced" />
            <Property name="DistanceArrayName" panel_visibility="advanced" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="Streamtubes" />
            </Hints>
          </PropertyGroup>
          <Property name="GPUBufferBytes" panel_visibility="never" />
        </ExposedProperties>
      </SubProxy>
    </Extension>
    <!-- ================================================================== -->
    <!-- Fiber Hull (issue 7) -->
    <RepresentationProxy name="BEFiberHullRepresentation"
                         class="vtkBEFiberHullRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="SurfaceRepresentation">
      <Documentation short_help="A fiber hull with Phong shading, silhouettes and cutaways.">
        ParaView's Surface representation for a fiber hull: Phong shading with the view's
        lights, screen-space silhouettes found from neighbouring depth values, back faces
        (the hull's inner wall) drawn, and cutaways that reveal the fibers inside: around a
        marker on the hull, around the viewport centre, where the hull faces the viewer, or on
        one side of a plane (with the cross-section outlined). Overlaps with another bundle
        (the Overlap array of Bundle Intersection) can be drawn transparent with a light-blue
        outline. Every property here is a shader parameter: changing it re-executes no filter.
      </Documentation>

      <InputProperty name="DummyInput" is_internal="1">
        <Documentation>
          The representation's input again, only so that the plane and marker widgets in the
          panel know the data's bounds (linked to Input by the geometry representation).
        </Documentation>
      </InputProperty>

      <IntVectorProperty name="CutawayMode" command="SetCutawayMode"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None" />
          <Entry value="1" text="Marker" />
          <Entry value="2" text="ViewCenter" />
          <Entry value="3" text="ViewVector" />
          <Entry value="4" text="Plane" />
        </EnumerationDomain>
        <Documentation>
          Which part of the hull is cut away. "None" (default): the whole hull. "Marker": a
          sphere of MarkerRadius around MarkerPosition (view-independent). "ViewCenter": a
          circle around the viewport centre of CutawayRadius with a CutawaySmoothness
          fall-off; it follows the camera. "ViewVector": see-through where the hull faces the
          viewer (|normal . view vector| at least FacingThreshold), rising smoothly to opaque
          where it turns away. "Plane": the side of the plane (PlaneOrigin, PlaneNormal) the
          normal points to, with the cross-section outlined in PlaneOutlineColor.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="MarkerPosition" command="SetMarkerPosition"
                            number_of_elements="3" default_values="0 0 0">
        <BoundsDomain name="range" mode="normal" default_mode="mid">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          Centre of the Marker cutaway in world coordinates, a point on the hull. In the GUI:
          turn on "Click to Place on Hull" and left-click the hull (the marker
          snaps to the surface point under the cursor and the Marker cutaway turns on), drag
          the handle, or press P over the hull. Defaults to the centre of the data when shown.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="MarkerRadius" command="SetMarkerRadius"
                            number_of_elements="1" default_values="10">
        <BoundsDomain name="range" mode="scaled_extent" scale_factor="0.25">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          Radius of the Marker cutaway in world units (0 or more). Defaults to a quarter of
          the data's largest extent when shown, else 10.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="CutawayRadius" command="SetCutawayRadius"
                            number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Radius of the ViewCenter cutaway as a fraction of the viewport's shorter side
          (0 to 1). Default 0.25.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="CutawaySmoothness" command="SetCutawaySmoothness"
                            number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Width of the soft transition (0 to 1; 0 is a hard edge). ViewCenter: the radial
          fall-off as a fraction of CutawayRadius. ViewVector: the rise from see-through to
          opaque, in units of |normal . view vector|. Default 0.25.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="FacingThreshold" command="SetFacingThreshold"
                            number_of_elements="1" default_values="0.6">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          ViewVector cutaway: |normal . view vector| at and above which the hull is
          see-through (0 to 1). Small values show the fibers, large values more of the hull.
          Default 0.6.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="PlaneOrigin" command="SetPlaneOrigin"
                            number_of_elements="3" default_values="0 0 0">
        <BoundsDomain name="range" mode="normal" default_mode="mid">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          A point of the Plane cutaway's plane (world coordinates). Defaults to the centre of
          the data when shown.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="PlaneNormal" command="SetPlaneNormal"
                            number_of_elements="3" default_values="1 0 0">
        <DoubleRangeDomain name="range" />
        <Documentation>
          Normal of the Plane cutaway's plane; the side it points to is cut away. Need not be
          unit length; a zero vector means 1 0 0. Default 1 0 0.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="PlaneOutlineColor" command="SetPlaneOutlineColor"
                            number_of_elements="3" default_values="1 1 0">
        <DoubleRangeDomain name="range" min="0 0 0" max="1 1 1" />
        <Documentation>
          Color of the cross-section outline of the Plane cutaway. Default yellow (1 1 0).
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="PlaneOutlineWidth" command="SetPlaneOutlineWidth"
                            number_of_elements="1" default_values="3">
        <DoubleRangeDomain name="range" min="0" max="20" />
        <Documentation>
          Width of the Plane cutaway's cross-section outline in pixels (0 turns it off).
          Default 3.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="CutawayOpacity" command="SetCutawayOpacity"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Opacity (relative to the hull's Opacity) of what a cutaway cuts away, 0 to 1. 0
          (default) removes it; larger values leave a faint hull over the fibers.
        </Documentation>
      </DoubleVectorProperty>


      <IntVectorProperty name="DitheredTransparency" command="SetDitheredTransparency"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Draws the partial opacity of cutaways (soft edges, ViewVector, CutawayOpacity) and of
          intersection marking as a 4x4 screen-door pattern instead of blending: the hull then
          stays opaque for ParaView (no depth peeling), which is several times faster on
          software rendering, at the price of a stipple pattern. The hull's own Opacity is
          still blended. Default off.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="FarWallOnly" command="SetFarWallOnly"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          For the ViewCenter and ViewVector cutaways: on (default), they open every wall of
          the hull in front of its far wall, so that only the far wall stays behind the fibers,
          also where the near wall folds (bumpy hulls of real tractograms showed the inner
          sides of such folds as dark specks inside the cut). Costs one more depth-only draw
          of the hull per frame. Off: they open the outward-facing wall only.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="AlwaysDepthPeel" command="SetAlwaysDepthPeel"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Sends the hull's partial opacity (soft cutaway edges, ViewVector, CutawayOpacity,
          intersection marking) always through ParaView's depth peeling. Off (default): when
          this hull is the only partly transparent object in the view (nothing else
          translucent, no volume, the hull's own Opacity 1 and no texture, not split across MPI
          ranks), its partly transparent fragments are instead blended over the finished opaque
          image, inner wall before outer wall, which is several times faster; partly
          transparent layers that overlap on screen (folds) are then blended in drawing order
          rather than by depth, exact only for the convex parts of the hull.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="TranslucencyRoute" command="GetTranslucencyRoute"
                         information_only="1" number_of_elements="1" default_values="0"
                         panel_visibility="never">
        <SimpleIntInformationHelper />
        <Documentation>
          How the last frame drew the hull: 0 opaque, 1 blended after the opaque pass, 2
          ParaView's depth peeling (for tests).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SilhouettePass" command="GetSilhouettePass"
                         information_only="1" number_of_elements="1" default_values="0"
                         panel_visibility="never">
        <SimpleIntInformationHelper />
        <Documentation>
          How the last frame drew the silhouettes: 0 not at all, 1 with a hull depth pass of
          their own, 2 from the hull's own draw (an opaque hull, not split across ranks: the
          hull is drawn once, offscreen, and composited with its silhouettes) (for tests).
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="SilhouetteWidth" command="SetSilhouetteWidth"
                            number_of_elements="1" default_values="1.5">
        <DoubleRangeDomain name="range" min="0" max="10" />
        <Documentation>
          Width of the screen-space silhouettes in pixels (0 to 10; 0 turns them off). They
          mark depth jumps of the hull as drawn, cutaways applied: the outer contour, folds and
          the rims of cuts. Default 1.5.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="SilhouetteColor" command="SetSilhouetteColor"
                            number_of_elements="3" default_values="0 0 0">
        <DoubleRangeDomain name="range" min="0 0 0" max="1 1 1" />
        <Documentation>Color of the silhouettes. Default black.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="SilhouetteDepthThreshold" command="SetSilhouetteDepthThreshold"
                            number_of_elements="1" default_values="0.02">
        <DoubleRangeDomain name="range" min="0.0001" max="1" />
        <Documentation>
          Relative depth jump per pixel that counts as a silhouette inside the hull (folds,
          cut rims): the step to a nearer neighbour, beyond what the surface's own slope gives
          there; the contour against the background is always drawn. Smaller values find
          more edges (down to creases). Default 0.02.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="IntersectionMarking" command="SetIntersectionMarking"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Marks where this hull overlaps another bundle: needs the point array
          OverlapArrayName (Bundle Intersection writes "Overlap": negative inside the other
          bundle, the distance along the surface to the overlap's outline). The overlapping
          region is drawn with IntersectionOpacity and its outline in IntersectionColor.
          Works with every cutaway mode. Default off.
        </Documentation>
      </IntVectorProperty>

      <StringVectorProperty name="OverlapArrayName" command="SetOverlapArrayName"
                            number_of_elements="1" default_values="Overlap">
        <Documentation>
          Point array read by IntersectionMarking. Default "Overlap", as written by Bundle
          Intersection. Without it the hull is drawn unmarked.
        </Documentation>
      </StringVectorProperty>

      <DoubleVectorProperty name="IntersectionOpacity" command="SetIntersectionOpacity"
                            number_of_elements="1" default_values="0.2">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Opacity (relative to the hull's) of the overlapping region, 0 to 1. Default 0.2.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="IntersectionColor" command="SetIntersectionColor"
                            number_of_elements="3" default_values="0.55 0.8 1">
        <DoubleRangeDomain name="range" min="0 0 0" max="1 1 1" />
        <Documentation>
          Color of the overlap outline. Default light blue (0.55 0.8 1).
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="IntersectionWidth" command="SetIntersectionWidth"
                            number_of_elements="1" default_values="3">
        <DoubleRangeDomain name="range" min="0" max="20" />
        <Documentation>
          Width of the overlap outline in pixels (0 turns it off). Default 3.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ShaderBuilds" command="GetShaderBuilds" information_only="1"
                         number_of_elements="1" default_values="0" panel_visibility="never">
        <SimpleIntInformationHelper />
        <Documentation>
          How often the hull's shaders were generated on the rendering process (for tests:
          moving a cutaway must not change it).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="BufferBuilds" command="GetBufferBuilds" information_only="1"
                         number_of_elements="1" default_values="0" panel_visibility="never">
        <SimpleIntInformationHelper />
        <Documentation>
          How often the hull's vertex buffers were built on the rendering process (for tests).
        </Documentation>
      </IntVectorProperty>
      <!-- End of BEFiberHullRepresentation -->
    </RepresentationProxy>

    <!-- Fiber Hull (issue 7) -->
    <Extension name="GeometryRepresentation">
      <Documentation>Adds "Fiber Hull" to the representation types of surfaces.</Documentation>
      <RepresentationType subproxy="FiberHullRepresentation" text="Fiber Hull" subtype="Surface" />
      <SubProxy>
        <Proxy name="FiberHullRepresentation" proxygroup="representations"
               proxyname="BEFiberHullRepresentation" />
        <LinkProperties>
          <Property name="DummyInput" with_property="Input" />
        </LinkProperties>
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Fiber Hull">
            <Property name="CutawayMode" />
            <Property name="CutawayOpacity" />
            <Property name="DitheredTransparency" />
            <Property name="FarWallOnly" panel_visibility="advanced" />
            <Property name="AlwaysDepthPeel" panel_visibility="advanced" />
            <Property name="SilhouetteWidth" />
            <Property name="SilhouetteColor" />
            <Property name="SilhouetteDepthThreshold" panel_visibility="advanced" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Marker" panel_widget="BEHullMarker">
            <Property function="WorldPosition" name="MarkerPosition" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Marker Radius">
            <Property name="MarkerRadius" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull View Cutaway">
            <Property name="CutawayRadius" />
            <Property name="CutawaySmoothness" />
            <Property name="FacingThreshold" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Cutting Plane" panel_widget="InteractivePlane">
            <Property function="Origin" name="PlaneOrigin" />
            <Property function="Normal" name="PlaneNormal" />
            <Property function="Input" name="DummyInput" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Plane Outline">
            <Property name="PlaneOutlineColor" />
            <Property name="PlaneOutlineWidth" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Intersection Marking">
            <Property name="IntersectionMarking" />
            <Property name="OverlapArrayName" panel_visibility="advanced" />
            <Property name="IntersectionOpacity" />
            <Property name="IntersectionColor" />
            <Property name="IntersectionWidth" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <Property name="ShaderBuilds" panel_visibility="never" />
          <Property name="BufferBuilds" panel_visibility="never" />
          <Property name="TranslucencyRoute" panel_visibility="never" />
          <Property name="SilhouettePass" panel_visibility="never" />
        </ExposedProperties>
      </SubProxy>
    </Extension>

    <!-- Fiber Hull on unstructured grids (a hull thresholded, or read from a .vtu): the same
         subproxy and panel as for surfaces above (proxy XML has no include, so it is repeated) -->
    <Extension name="UnstructuredGridRepresentation">
      <Documentation>Adds "Fiber Hull" to the representation types of unstructured grids (their outer surface).</Documentation>
      <RepresentationType subproxy="FiberHullRepresentation" text="Fiber Hull" subtype="Surface" />
      <SubProxy>
        <Proxy name="FiberHullRepresentation" proxygroup="representations"
               proxyname="BEFiberHullRepresentation" />
        <LinkProperties>
          <Property name="DummyInput" with_property="Input" />
        </LinkProperties>
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Fiber Hull">
            <Property name="CutawayMode" />
            <Property name="CutawayOpacity" />
            <Property name="DitheredTransparency" />
            <Property name="FarWallOnly" panel_visibility="advanced" />
            <Property name="AlwaysDepthPeel" panel_visibility="advanced" />
            <Property name="SilhouetteWidth" />
            <Property name="SilhouetteColor" />
            <Property name="SilhouetteDepthThreshold" panel_visibility="advanced" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Marker" panel_widget="BEHullMarker">
            <Property function="WorldPosition" name="MarkerPosition" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Marker Radius">
            <Property name="MarkerRadius" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull View Cutaway">
            <Property name="CutawayRadius" />
            <Property name="CutawaySmoothness" />
            <Property name="FacingThreshold" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Cutting Plane" panel_widget="InteractivePlane">
            <Property function="Origin" name="PlaneOrigin" />
            <Property function="Normal" name="PlaneNormal" />
            <Property function="Input" name="DummyInput" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Plane Outline">
            <Property name="PlaneOutlineColor" />
            <Property name="PlaneOutlineWidth" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hull Intersection Marking">
            <Property name="IntersectionMarking" />
            <Property name="OverlapArrayName" panel_visibility="advanced" />
            <Property name="IntersectionOpacity" />
            <Property name="IntersectionColor" />
            <Property name="IntersectionWidth" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fiber Hull" />
            </Hints>
          </PropertyGroup>
          <Property name="ShaderBuilds" panel_visibility="never" />
          <Property name="BufferBuilds" panel_visibility="never" />
          <Property name="TranslucencyRoute" panel_visibility="never" />
          <Property name="SilhouettePass" panel_visibility="never" />
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
