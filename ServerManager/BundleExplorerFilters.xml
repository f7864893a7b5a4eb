<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="HARDIModel" class="vtkBEHARDIModel" label="HARDI Model">
      <Documentation short_help="Q-ball (CSA) ODF, GFA, peaks and the ISMI class per voxel."
                     long_help="Fits real symmetric spherical harmonics to a DWI image (or takes SH input) and computes the constant-solid-angle ODF, GFA, up to three refined ODF peaks and the ISMI index.">
        Fits real symmetric spherical harmonics (order SHOrder, Laplace-Beltrami regularised by
        Lambda) to the b&gt;0 shell normalised by the mean b0 and computes the constant-solid-angle
        Q-ball ODF (Aganj et al. 2010), as DIPY's CsaOdfModel does. Outputs per voxel: SH (ODF
        coefficients, MRtrix basis, world frame), GFA, Peaks (up to 3 unit directions, refined
        on the continuous ODF), PeakValues, PeakCount, ISMI (0 isotropic, 1 single, 2 multiple
        fiber) and ISMIIndex. ISMI: isotropic when GFA &lt; ISMIGFAThreshold; otherwise multiple
        when the second peak reaches ISMIMultipleRatio of the first (both above the ODF minimum),
        single otherwise. ISMIIndex = GFA/ISMIGFAThreshold below 1 for isotropic voxels and
        1 + (second/first peak ratio) otherwise. An SH Image Reader output skips the fit.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>A DWI Reader or HARDI Phantom output (DWI array plus gradient table), or
          an SH Image Reader output.</Documentation>
      </InputProperty>
      <InputProperty name="Mask" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Hints><Optional/></Hints>
        <Documentation>Optional mask on the same grid: voxels where it is zero are skipped
          (all outputs zero).</Documentation>
      </InputProperty>
      <IntVectorProperty name="Model" command="SetModel" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="CSA"/>
          <Entry value="1" text="Q-ball"/>
          <Entry value="2" text="CSD"/>
        </EnumerationDomain>
        <Documentation>CSA (default): constant-solid-angle Q-ball ODF. Q-ball: the original
          Funk-Radon ODF (Descoteaux 2007). CSD: constrained spherical deconvolution (Tournier
          2007, as MRtrix dwi2fod csd): the fiber orientation distribution of order CSDSHOrder,
          non-negativity enforced on 300 directions; resolves crossings down to ~45 degrees.
          With CSD, SH holds the FOD, Peaks its refined maxima and GFA the GFA of the CSA ODF of
          the same signal (the FOD's own GFA mostly measures deconvolved noise in isotropic
          voxels), so the ISMI thresholds mean the same for both models.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CSDSHOrder" command="SetCSDSHOrder" number_of_elements="1" default_values="8">
        <EnumerationDomain name="enum">
          <Entry value="2" text="2"/>
          <Entry value="4" text="4"/>
          <Entry value="6" text="6"/>
          <Entry value="8" text="8"/>
        </EnumerationDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Model" value="2"/>
        </Hints>
        <Documentation>Even SH order of the CSD FOD (default 8, MRtrix's and DIPY's); needs at
          least (order+1)(order+2)/2 directions in the shell (45 for order 8).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Response" command="SetResponse" number_of_elements="5"
                            default_values="0 0 0 0 0">
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Model" value="2"/>
        </Hints>
        <Documentation>CSD single-fiber response as zonal SH coefficients (l = 0, 2, 4, 6, 8) of
          the b0-normalised signal on the fitted shell: an MRtrix response file row (dwi2response)
          divided by S0. All zero (default): estimated from the data (tensor FA, see
          ResponseFAThreshold); the response used is in the output's field data "Response". Give
          one when the data has too few single-fiber voxels, and in parallel runs, where each
          rank estimates it from its own piece.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ResponseFAThreshold" command="SetResponseFAThreshold"
                            number_of_elements="1" default_values="0.7">
        <DoubleRangeDomain name="range" min="0.05" max="0.99"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Model" value="2"/>
        </Hints>
        <Documentation>CSD response estimation: voxels whose diffusion-tensor FA reaches this
          (default 0.7, DIPY's) are single-fiber candidates; at least 20 are needed.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ResponseVoxels" command="SetResponseVoxels" number_of_elements="1"
                         default_values="300" panel_visibility="advanced">
        <IntRangeDomain name="range" min="10" max="100000"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Model" value="2"/>
        </Hints>
        <Documentation>CSD response estimation: of the candidates, the this many with the
          largest FA are used (default 300, as MRtrix dwi2response fa -number).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SHOrder" command="SetSHOrder" number_of_elements="1" default_values="6">
        <EnumerationDomain name="enum">
          <Entry value="2" text="2"/>
          <Entry value="4" text="4"/>
          <Entry value="6" text="6"/>
          <Entry value="8" text="8"/>
        </EnumerationDomain>
        <Documentation>Even spherical-harmonic order of the fit (default 6); needs at least
          (order+1)(order+2)/2 directions.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Lambda" command="SetLambda" number_of_elements="1" default_values="0.006">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Laplace-Beltrami regularisation weight (default 0.006, DIPY's).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="B0Threshold" command="SetB0Threshold" number_of_elements="1"
                            default_values="50" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="500"/>
        <Documentation>Volumes with b at or below this (s/mm^2) count as b0 (default 50).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinSeparationAngle" command="SetMinSeparationAngle"
                            number_of_elements="1" default_values="25">
        <DoubleRangeDomain name="range" min="0" max="90"/>
        <Documentation>Peaks closer than this (degrees) count as one (default 25).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RelativePeakThreshold" command="SetRelativePeakThreshold"
                            number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Peaks below this fraction of the largest (above the ODF minimum) are
          dropped (default 0.5).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaxPeaks" command="SetMaxPeaks" number_of_elements="1" default_values="3">
        <IntRangeDomain name="range" min="1" max="3"/>
        <Documentation>At most this many peaks per voxel (default 3).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PeakOverlapFit" command="SetPeakOverlapFit" number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool"/>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Model" value="2"/></Hints>
        <Documentation>CSD only: where two or three peaks are found, fit the FOD as a sum of
          single-fibre kernels (this model's FOD of the response itself) by weighted least
          squares on the sphere, started from the maxima, and report the fitted directions.
          Overlapping lobes pull the maxima of a crossing towards each other (about 1 degree at
          45 degrees without noise); the fit removes that pull. The maxima are kept where the fit
          does not describe separate populations (a weight below 0.1 of the largest, directions
          closer than MinSeparationAngle, or one moved more than 10 degrees). Default on.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ISMIGFAThreshold" command="SetISMIGFAThreshold"
                            number_of_elements="1" default_values="0.35">
        <DoubleRangeDomain name="range" min="0.001" max="1"/>
        <Documentation>ISMI: voxels with GFA below this are isotropic (default 0.35, between the
          phantom's noise-only background, GFA up to ~0.29, and its fiber voxels at b=3000 and
          SNR 30; data at b~1000 needs a lower value).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ISMIMultipleRatio" command="SetISMIMultipleRatio"
                            number_of_elements="1" default_values="0.6">
        <DoubleRangeDomain name="range" min="0.01" max="1"/>
        <Documentation>ISMI: a voxel is multiple-fiber when its second peak reaches this
          fraction of the first (default 0.6).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SphereSubdivisions" command="SetSphereSubdivisions"
                         number_of_elements="1" default_values="4" panel_visibility="advanced">
        <IntRangeDomain name="range" min="2" max="6"/>
        <Documentation>Icosphere subdivision level of the peak search sphere (default 4: 2562
          vertices); peaks are refined on the continuous ODF afterwards.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Model">
        <Property name="Model"/>
        <Property name="SHOrder"/>
        <Property name="CSDSHOrder"/>
        <Property name="Response"/>
        <Property name="ResponseFAThreshold"/>
        <Property name="ResponseVoxels"/>
        <Property name="Lambda"/>
        <Property name="B0Threshold"/>
      </PropertyGroup>
      <PropertyGroup label="Peaks">
        <Property name="MinSeparationAngle"/>
        <Property name="RelativePeakThreshold"/>
        <Property name="MaxPeaks"/>
        <Property name="PeakOverlapFit"/>
        <Property name="SphereSubdivisions"/>
      </PropertyGroup>
      <PropertyGroup label="ISMI">
        <Property name="ISMIGFAThreshold"/>
        <Property name="ISMIMultipleRatio"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BundleExplorer"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="FiberTracking" class="vtkBEFiberTracking" label="Fiber Tracking">
      <Documentation short_help="Deterministic HARDI tractography from a seed region."
                     long_help="Tracks fibers along the ODF maxima (Peaks) of a HARDI model from a seed sphere, box, mask or point set.">
        Deterministic tractography after the distance-based HARDI method the paper uses:
        fibers follow the per-voxel ODF maxima ("Peaks" from HARDI Model); in single-fiber voxels
        (ISMI 1) the main peak, in multiple-fiber voxels (ISMI 2) the peak closest to the
        incoming direction. Each fiber stops on leaving the volume or mask, low GFA, isotropic
        voxels, a sharp turn or the length cap, and records why. Output point arrays Tangent,
        GFA, ISMI, WMDistance (mm to the white-matter boundary, positive inside); cell arrays
        Length, SeedId, StopReason. The same fibers for any thread or rank count.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="9"/>
        <Documentation>Image with a 9-component "Peaks" point array (HARDI Model output), and
          optionally PeakCount, PeakValues, GFA and ISMI.</Documentation>
      </InputProperty>
      <InputProperty name="Seeds" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
        </DataTypeDomain>
        <Hints><Optional/></Hints>
        <Documentation>Optional seeds, used when SeedType is "Seeds input": a mask image
          (nonzero voxels are seeded, SeedsPerVoxel each) or any point set (its points).</Documentation>
      </InputProperty>
      <InputProperty name="Mask" command="SetInputConnection" port_index="2">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Hints><Optional/></Hints>
        <Documentation>Optional tracking mask on the same grid as Input (nonzero = inside);
          it also defines the white-matter boundary for WMDistance.</Documentation>
      </InputProperty>

      <IntVectorProperty name="SeedType" command="SetSeedType" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Sphere"/>
          <Entry value="1" text="Box"/>
          <Entry value="2" text="Seeds input"/>
        </EnumerationDomain>
        <Documentation>Where seeds come from: the seed sphere (default, with its 3D widget), the
          seed box, or the optional Seeds input.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SeedCenter" command="SetSeedCenter" number_of_elements="3"
                            default_values="0 0 0">
        <BoundsDomain name="range" mode="normal" default_mode="mid">
          <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
        </BoundsDomain>
        <Documentation>Centre of the seed sphere (world mm); defaults to the data's centre.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SeedRadius" command="SetSeedRadius" number_of_elements="1"
                            default_values="5">
        <DoubleRangeDomain name="range" min="0.1" max="100"/>
        <Documentation>Radius of the seed sphere in mm (default 5).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SeedBox" command="SetSeedBox" number_of_elements="6"
                            default_values="-5 5 -5 5 -5 5">
        <Documentation>Seed box as xmin xmax ymin ymax zmin zmax (world mm).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SeedsPerVoxel" command="SetSeedsPerVoxel" number_of_elements="1"
                         default_values="1">
        <IntRangeDomain name="range" min="1" max="64"/>
        <Documentation>Seeds per voxel of the seed region, jittered inside the voxel (default 1).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RandomSeed" command="SetRandomSeed" number_of_elements="1"
                         default_values="0">
        <Documentation>Seed of the jitter: the same value gives the same fibers.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="StepSize" command="SetStepSize" number_of_elements="1"
                            default_values="0.5">
        <DoubleRangeDomain name="range" min="0.05" max="5"/>
        <Documentation>Integration step in mm (default 0.5).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Integrator" command="SetIntegrator" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="RK2"/>
          <Entry value="1" text="RK4"/>
        </EnumerationDomain>
        <Documentation>Runge-Kutta order of the integration (default RK2).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Interpolation" command="SetInterpolation" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Trilinear"/>
          <Entry value="1" text="Nearest"/>
        </EnumerationDomain>
        <Documentation>Trilinear (default): weights the peak closest to the incoming direction in
          the 8 surrounding voxels. Nearest: that peak in the nearest voxel.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaxAngle" command="SetMaxAngle" number_of_elements="1"
                            default_values="45">
        <DoubleRangeDomain name="range" min="1" max="90"/>
        <Documentation>Largest direction change per step in degrees (default 45).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="PeakAngle" command="SetPeakAngle" number_of_elements="1"
                            default_values="15" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="90"/>
        <Documentation>A voxel's peak farther than this from the incoming direction is not
          followed (default 15 degrees; wider cones let fibers slide into the other bundle at
          45-degree crossings).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PeakAngleFallback" command="SetPeakAngleFallback"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Where no neighbouring peak lies within PeakAngle, accept peaks up to
          MaxAngle instead of stopping (default on).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ReferenceLength" command="SetReferenceLength"
                            number_of_elements="1" default_values="-1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="-1" max="20"/>
        <Documentation>Length of path (mm) over which the fiber's own direction (the chord from
          the point that far back to the current point) is the reference for choosing each
          voxel's peak and for the PeakAngle test; a second pass then re-centres the cone on that
          first estimate so that it follows real bends. -1 (default): one voxel (the smallest
          spacing), the scale the data resolve; 0: the last step, one pass, as before this
          option. A reference that moves with every step lets a few noise-merged peaks between
          two crossing bundles turn the fiber into the other bundle within a few steps; the
          chord is not moved by sub-voxel noise.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinLength" command="SetMinLength" number_of_elements="1"
                            default_values="10">
        <DoubleRangeDomain name="range" min="0" max="500"/>
        <Documentation>Fibers shorter than this (mm) are dropped (default 10).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxLength" command="SetMaxLength" number_of_elements="1"
                            default_values="300">
        <DoubleRangeDomain name="range" min="1" max="2000"/>
        <Documentation>Length cap in mm (default 300).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GFAThreshold" command="SetGFAThreshold" number_of_elements="1"
                            default_values="0.1">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Tracking stops where the interpolated GFA falls below this (default 0.1).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseISMI" command="SetUseISMI" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Use the ISMI class: stop in isotropic voxels, follow the main peak in
          single-fiber voxels (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Bidirectional" command="SetBidirectional" number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Track both ways from each seed (default on).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="PeaksArrayName" command="SetPeaksArrayName" number_of_elements="1"
                            default_values="Peaks" panel_visibility="advanced">
        <Documentation>The 9-component direction array to follow (default "Peaks"; the phantom's
          ground truth is "TrueDirections").</Documentation>
      </StringVectorProperty>

      <PropertyGroup label="Seed sphere" panel_widget="InteractiveSphere">
        <Property name="SeedCenter" function="Center"/>
        <Property name="SeedRadius" function="Radius"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="SeedType" value="0"/>
        </Hints>
      </PropertyGroup>
      <PropertyGroup label="Seeding">
        <Property name="SeedType"/>
        <Property name="SeedBox"/>
        <Property name="SeedsPerVoxel"/>
        <Property name="RandomSeed"/>
      </PropertyGroup>
      <PropertyGroup label="Stepping">
        <Property name="StepSize"/>
        <Property name="Integrator"/>
        <Property name="Interpolation"/>
        <Property name="MaxAngle"/>
        <Property name="PeakAngle"/>
        <Property name="PeakAngleFallback"/>
        <Property name="ReferenceLength"/>
      </PropertyGroup>
      <PropertyGroup label="Stopping">
        <Property name="MinLength"/>
        <Property name="MaxLength"/>
        <Property name="GFAThreshold"/>
        <Property name="UseISMI"/>
        <Property name="Bidirectional"/>
        <Property name="PeaksArrayName"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BundleExplorer"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
