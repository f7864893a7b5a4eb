<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="HARDIPhantom" class="vtkBEHARDIPhantom" label="HARDI Phantom">
      <Documentation short_help="Multi-tensor HARDI phantom with ground-truth bundles."
                     long_help="The built-in default data: a seeded, noisy multi-tensor diffusion-weighted volume with known fiber bundles.">
        Generates a diffusion-weighted volume of two or three fiber bundles (crossing at a
        configurable angle, kissing, fanning, three-way crossing) from a multi-tensor model with
        seeded Rician noise, centred on the world origin (RAS mm). The output has the same arrays
        as the DWI Reader ("DWI", "BValues", "GradientDirections", "VoxelToRAS") plus ground
        truth: "BundleMask" (bit b set inside bundle b), "FiberCount", "TrueDirections" (three
        unit vectors, bundle 0, 1, 2) and "Fractions".
      </Documentation>
      <IntVectorProperty name="Configuration" command="SetConfiguration" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Crossing"/>
          <Entry value="1" text="Kissing"/>
          <Entry value="2" text="Fanning"/>
          <Entry value="3" text="Three-way crossing"/>
        </EnumerationDomain>
        <Documentation>Bundle layout. Crossing (default): two straight bundles in the axial
          plane crossing at CrossingAngle. Kissing: two curved bundles touching at the centre.
          Fanning: a fanning bundle crossed by a straight one. Three-way crossing: Crossing plus
          a bundle along the superior axis.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Dimensions" command="SetDimensions" number_of_elements="3"
                         default_values="40 40 20">
        <IntRangeDomain name="range" min="2 2 2" max="512 512 512"/>
        <Documentation>Volume size in voxels (default 40 x 40 x 20).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="VoxelSize" command="SetVoxelSize" number_of_elements="1"
                            default_values="2.0">
        <DoubleRangeDomain name="range" min="0.1" max="20"/>
        <Documentation>Isotropic voxel size in mm (default 2).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CrossingAngle" command="SetCrossingAngle" number_of_elements="1"
                            default_values="90">
        <DoubleRangeDomain name="range" min="0" max="90"/>
        <Documentation>Angle between bundle 0 and bundle 1 in degrees (default 90).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BundleRadius" command="SetBundleRadius" number_of_elements="1"
                            default_values="10">
        <DoubleRangeDomain name="range" min="0.5" max="100"/>
        <Documentation>Bundle radius in mm (default 10).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BValue" command="SetBValue" number_of_elements="1"
                            default_values="3000">
        <DoubleRangeDomain name="range" min="100" max="10000"/>
        <Documentation>Diffusion weighting of the shell in s/mm^2 (default 3000).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfDirections" command="SetNumberOfDirections"
                         number_of_elements="1" default_values="60">
        <IntRangeDomain name="range" min="6" max="512"/>
        <Documentation>Number of diffusion-weighted directions, evenly spread on the hemisphere
          (default 60).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfB0" command="SetNumberOfB0" number_of_elements="1"
                         default_values="1">
        <IntRangeDomain name="range" min="0" max="64"/>
        <Documentation>Number of b=0 volumes, placed first (default 1).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SNR" command="SetSNR" number_of_elements="1" default_values="25">
        <DoubleRangeDomain name="range" min="0" max="200"/>
        <Documentation>Signal-to-noise ratio S0/sigma of the Rician noise (default 25; 0 turns
          noise off).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfFibers" command="SetNumberOfFibers" number_of_elements="1"
                         default_values="200">
        <IntRangeDomain name="range" min="1" max="5000"/>
        <Documentation>Ground-truth fibers per bundle on the second output (polylines along
          each bundle's true direction field, cell array "Bundle"). Default 200.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1" default_values="1">
        <Documentation>Seed of the noise generator: the same seed gives the same data.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Bundles">
        <Property name="Configuration"/>
        <Property name="CrossingAngle"/>
        <Property name="BundleRadius"/>
        <Property name="NumberOfFibers"/>
      </PropertyGroup>
      <PropertyGroup label="Volume">
        <Property name="Dimensions"/>
        <Property name="VoxelSize"/>
      </PropertyGroup>
      <PropertyGroup label="Acquisition">
        <Property name="BValue"/>
        <Property name="NumberOfDirections"/>
        <Property name="NumberOfB0"/>
        <Property name="SNR"/>
        <Property name="Seed"/>
      </PropertyGroup>
      <OutputPort name="DWI" index="0"/>
      <OutputPort name="Fibers" index="1"/>
      <Hints>
        <ShowInMenu category="BundleExplorer"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
