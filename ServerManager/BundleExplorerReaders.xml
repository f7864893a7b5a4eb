<ServerManagerConfiguration>
  <!-- Core readers: wrapped below by vtkFileSeriesReader so they take FileNames like every
       ParaView reader (a list of files becomes a time series). -->
  <ProxyGroup name="internal_sources">
    <SourceProxy name="DWIReaderCore" class="vtkBEDWIReader">
      <Documentation>Reads one diffusion-weighted NIfTI file with its FSL gradient table.</Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The 4D diffusion-weighted NIfTI-1/NIfTI-2 file (.nii or .nii.gz).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BValuesFile" command="SetBValuesFile" number_of_elements="1"
                            default_values="" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>FSL bvals file (one b-value per volume, s/mm^2). Empty (default): look
          beside the image for STEM.bval, STEM.bvals, then bvals in the same folder.</Documentation>
        <Hints><FileChooser extensions="bval bvals txt" file_description="FSL b-values"/></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="BVectorsFile" command="SetBVectorsFile" number_of_elements="1"
                            default_values="" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>FSL bvecs file (3 rows, one unit vector per volume, in FSL's image-axis
          convention). Empty (default): look beside the image for STEM.bvec, STEM.bvecs, then
          bvecs in the same folder. Directions are converted to world (RAS) space as MRtrix
          does: x is flipped when the image affine has a positive determinant.</Documentation>
        <Hints><FileChooser extensions="bvec bvecs txt" file_description="FSL b-vectors"/></Hints>
      </StringVectorProperty>
    </SourceProxy>

    <SourceProxy name="SHImageReaderCore" class="vtkBESHImageReader">
      <Documentation>Reads one spherical-harmonic NIfTI file.</Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The 4D image of SH coefficients: NIfTI (.nii, .nii.gz) or MRtrix
          (.mif, .mif.gz, as dwi2fod writes by default).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Basis" command="SetBasis" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="MRtrix"/>
          <Entry value="1" text="DIPY descoteaux07"/>
        </EnumerationDomain>
        <Documentation>Convention of the coefficients in the file. MRtrix (default): MRtrix3's
          basis in scanner space, as written by dwi2fod. DIPY descoteaux07: DIPY's default
          basis (legacy form of DIPY 1.6), fitted against FSL bvecs. The output "SH" array is
          always in the MRtrix basis and world (RAS) frame; lmax follows from the coefficient
          count.</Documentation>
      </IntVectorProperty>
    </SourceProxy>

    <SourceProxy name="TractogramReaderCore" class="vtkBETractogramReader">
      <Documentation>Reads one .trk, .tck or .trx tractogram.</Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The tractogram file.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="MinimumNumberOfPoints" command="SetMinimumNumberOfPoints"
                         number_of_elements="1" default_values="2">
        <IntRangeDomain name="range" min="1" max="1000"/>
        <Documentation>Streamlines with fewer points are skipped (reported as a warning).
          Default 2: a one-point streamline has no direction.</Documentation>
      </IntVectorProperty>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="sources">
    <SourceProxy name="DWIReader" class="vtkFileSeriesReader" label="DWI Reader"
                 file_name_method="SetFileName" si_class="vtkSIMetaReaderProxy">
      <Documentation short_help="Read diffusion-weighted NIfTI with FSL bvals/bvecs."
                     long_help="Reads a 4D diffusion-weighted NIfTI image and its FSL gradient table into world space.">
        Reads a diffusion-weighted NIfTI-1/NIfTI-2 volume (.nii, .nii.gz) and its FSL
        bvals/bvecs. The output image is placed in world (RAS mm) space from the sform
        (else qform, else the NIfTI default), with a direction matrix. Point array "DWI" holds
        all volumes as components; field data "BValues", "GradientDirections" (world space) and
        "VoxelToRAS" hold the acquisition and geometry.
      </Documentation>
      <SubProxy>
        <Proxy name="Reader" proxygroup="internal_sources" proxyname="DWIReaderCore"/>
        <ExposedProperties>
          <Property name="BValuesFile"/>
          <Property name="BVectorsFile"/>
        </ExposedProperties>
      </SubProxy>
      <StringVectorProperty name="FileNameInfo" command="GetCurrentFileName" information_only="1">
        <SimpleStringInformationHelper/>
      </StringVectorProperty>
      <StringVectorProperty name="FileNames" clean_command="RemoveAllFileNames" command="AddFileName"
                            animateable="0" number_of_elements="0" repeat_command="1"
                            panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The diffusion-weighted NIfTI file(s); several files become a time series.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="nii" filename_patterns="*.nii.gz" file_description="Diffusion-weighted NIfTI (with FSL bvals/bvecs)"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="SHImageReader" class="vtkFileSeriesReader" label="SH Image Reader"
                 file_name_method="SetFileName" si_class="vtkSIMetaReaderProxy">
      <Documentation short_help="Read spherical-harmonic (ODF/FOD) NIfTI volumes."
                     long_help="Reads SH coefficient volumes written by MRtrix dwi2fod or DIPY.">
        Reads a 4D NIfTI or MRtrix (.mif, .mif.gz) volume of even-order spherical-harmonic
        coefficients (MRtrix dwi2fod FODs, DIPY SH). lmax follows from the number of volumes. The output point array "SH" is
        converted to the MRtrix basis in world space; field data "SHLmax" and "SHBasis".
      </Documentation>
      <SubProxy>
        <Proxy name="Reader" proxygroup="internal_sources" proxyname="SHImageReaderCore"/>
        <ExposedProperties>
          <Property name="Basis"/>
        </ExposedProperties>
      </SubProxy>
      <StringVectorProperty name="FileNameInfo" command="GetCurrentFileName" information_only="1">
        <SimpleStringInformationHelper/>
      </StringVectorProperty>
      <StringVectorProperty name="FileNames" clean_command="RemoveAllFileNames" command="AddFileName"
                            animateable="0" number_of_elements="0" repeat_command="1"
                            panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The SH NIfTI file(s).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="nii mif" filename_patterns="*.nii.gz *.mif.gz" file_description="Spherical-harmonic image (NIfTI or MRtrix .mif: MRtrix/DIPY ODF, FOD)"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="TractogramReader" class="vtkFileSeriesReader" label="Tractogram Reader"
                 file_name_method="SetFileName" si_class="vtkSIMetaReaderProxy">
      <Documentation short_help="Read TrackVis .trk, MRtrix .tck and TRX .trx tractograms."
                     long_help="Reads streamlines as polylines in world (RAS mm) space.">
        Reads TrackVis .trk (v1, v2), MRtrix .tck (float32/64, either endianness) and TRX
        (.trx) tractograms as polylines in world (RAS mm) space, so they overlay a DWI Reader
        image of the same subject. Per-point scalars and per-streamline properties (.trk), and
        dpv/dps arrays (.trx), become point and cell arrays. In parallel runs each rank gets a
        share of the streamlines.
      </Documentation>
      <SubProxy>
        <Proxy name="Reader" proxygroup="internal_sources" proxyname="TractogramReaderCore"/>
        <ExposedProperties>
          <Property name="MinimumNumberOfPoints"/>
        </ExposedProperties>
      </SubProxy>
      <StringVectorProperty name="FileNameInfo" command="GetCurrentFileName" information_only="1">
        <SimpleStringInformationHelper/>
      </StringVectorProperty>
      <StringVectorProperty name="FileNames" clean_command="RemoveAllFileNames" command="AddFileName"
                            animateable="0" number_of_elements="0" repeat_command="1"
                            panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The tractogram file(s).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="trk tck trx" file_description="Tractograms (TrackVis, MRtrix, TRX)"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
