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
  </ProxyGroup>
</ServerManagerConfiguration>
