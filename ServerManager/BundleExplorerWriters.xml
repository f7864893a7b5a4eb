<ServerManagerConfiguration>
  <ProxyGroup name="internal_writers">
    <Proxy name="TckWriterCore" class="vtkBETckWriter">
      <Documentation>Writes polylines as an MRtrix .tck file.</Documentation>
    </Proxy>
    <Proxy name="TrkWriterCore" class="vtkBETrkWriter">
      <Documentation>Writes polylines as a TrackVis .trk file.</Documentation>
    </Proxy>
  </ProxyGroup>

  <!-- vtkParallelSerialWriter gathers distributed pieces on one rank before writing. -->
  <ProxyGroup name="writers">
    <WriterProxy name="TckWriter" class="vtkParallelSerialWriter" label="MRtrix Tracks Writer"
                 base_proxygroup="internal_writers" base_proxyname="ParallelSerialWriter"
                 file_name_method="SetFileName" supports_parallel="1">
      <Documentation short_help="Write polylines as an MRtrix .tck tractogram.">
        Writes the polylines of the input as MRtrix .tck (Float32LE, world RAS mm), readable by
        MRtrix (tckinfo, tckview), nibabel and DIPY. Arrays are not stored: .tck has none.
      </Documentation>
      <SubProxy>
        <Proxy name="Writer" proxygroup="internal_writers" proxyname="TckWriterCore"/>
      </SubProxy>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type" composite_data_supported="0">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>The polylines to write.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            panel_visibility="never">
        <Documentation>The .tck file to write.</Documentation>
      </StringVectorProperty>
      <Hints>
        <WriterFactory extensions="tck" file_description="MRtrix Tracks"/>
      </Hints>
    </WriterProxy>

    <WriterProxy name="TrkWriter" class="vtkParallelSerialWriter" label="TrackVis Tracks Writer"
                 base_proxygroup="internal_writers" base_proxyname="ParallelSerialWriter"
                 file_name_method="SetFileName" supports_parallel="1">
      <Documentation short_help="Write polylines as a TrackVis .trk tractogram.">
        Writes the polylines of the input as TrackVis .trk v2. One-component point arrays become
        per-point scalars and cell arrays per-streamline properties (at most 10 of each). The
        volume reference (vox_to_ras, dimensions, voxel size) comes from the field data a .trk
        or .trx reader left; otherwise a 1 mm identity reference covering the data is written.
      </Documentation>
      <SubProxy>
        <Proxy name="Writer" proxygroup="internal_writers" proxyname="TrkWriterCore"/>
      </SubProxy>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type" composite_data_supported="0">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>The polylines to write.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            panel_visibility="never">
        <Documentation>The .trk file to write.</Documentation>
      </StringVectorProperty>
      <Hints>
        <WriterFactory extensions="trk" file_description="TrackVis Tracks"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
