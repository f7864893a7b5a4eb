// MRtrix image format reader against files written by MRtrix3's mrconvert (Testing/Data/mif,
// made by make_fixtures.py from nibabel NIfTI ramps): every voxel, mapped to world by the
// .mif's transform and back to the NIfTI's voxel index by the NIfTI affine, holds the ramp
// value of that NIfTI voxel. MRtrix realigned the axes on import and the files use reversed
// and permuted strides, big-endian int16 with scaling and gzip.
#include "be/Error.h"
#include "be/MifFormat.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <fstream>
#include <string>

namespace {

const std::string kDir = std::string(BE_TEST_DATA_DIR) + "/mif/";

Eigen::Matrix4d niftiAffine()
{
  std::ifstream in(kDir + "affine.txt");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) in >> m(r, c);
  EXPECT_TRUE(in.good());
  return m;
}

void checkRamp(const std::string& name)
{
  SCOPED_TRACE(name);
  const be::MifHeader h = be::readMifHeader(kDir + name);
  ASSERT_EQ(h.dim.size(), 4u);
  const auto m = be::mifVoxelToRAS(h);
  Eigen::Matrix4d toWorld;
  for (int i = 0; i < 16; ++i) toWorld(i / 4, i % 4) = m[i];
  const Eigen::Matrix4d toNifti = niftiAffine().inverse() * toWorld;
  const std::vector<float> data = be::readMifData(kDir + name, h);
  const long long nx = h.dim[0], ny = h.dim[1], nz = h.dim[2], nv = h.dim[3];
  ASSERT_EQ(static_cast<long long>(data.size()), nx * ny * nz * nv);
  int checked = 0;
  for (long long k = 0; k < nz; ++k)
    for (long long j = 0; j < ny; ++j)
      for (long long i = 0; i < nx; ++i) {
        const Eigen::Vector4d n = toNifti * Eigen::Vector4d(double(i), double(j), double(k), 1.0);
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(n[c], std::round(n[c]), 1e-4) << "not on the NIfTI grid";
        for (long long v = 0; v < nv; ++v) {
          const double want = std::round(n[0]) + 10 * std::round(n[1]) + 100 * std::round(n[2]) + 1000.0 * v;
          ASSERT_NEAR(data[size_t((i + nx * (j + ny * k)) * nv + v)], want, 1e-3)
            << "voxel " << i << "," << j << "," << k << " volume " << v;
          ++checked;
        }
      }
  EXPECT_EQ(checked, 4 * 3 * 2 * 5);
}

} // namespace

TEST(MifFormat, ReversedPermutedStridesFromMrconvert) { checkRamp("ramp_strides.mif"); }

TEST(MifFormat, Int16BigEndianScaledGzipFromMrconvert) { checkRamp("ramp_int16.mif.gz"); }

TEST(MifFormat, HeaderFields)
{
  const be::MifHeader h = be::readMifHeader(kDir + "ramp_strides.mif");
  EXPECT_EQ(h.datatype, "Float32LE");
  EXPECT_EQ(h.rank, (std::vector<int>{ 0, 2, 1, 3 }));
  EXPECT_EQ(h.reversed, (std::vector<bool>{ true, false, true, false }));
  EXPECT_DOUBLE_EQ(h.vox[1], 3.0);
  EXPECT_EQ(h.dataOffset, 400);
  const be::MifHeader g = be::readMifHeader(kDir + "ramp_int16.mif.gz");
  EXPECT_DOUBLE_EQ(g.scaleOffset, 1.0);
  EXPECT_DOUBLE_EQ(g.scaleMultiplier, 0.5);
}

TEST(MifFormat, BadInputNamesTheFile)
{
  const std::string tmp = std::string(BE_TEST_TMP_DIR) + "/bad.mif";
  auto write = [&](const std::string& text) { std::ofstream(tmp, std::ios::binary) << text; };
  auto expectError = [&](const std::string& text, const std::string& part) {
    write(text);
    try {
      const be::MifHeader h = be::readMifHeader(tmp);
      be::readMifData(tmp, h);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const be::FormatError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(tmp), std::string::npos) << msg;
      EXPECT_NE(msg.find(part), std::string::npos) << msg;
    }
  };
  const std::string ok = "mrtrix image\ndim: 2,2,2\nvox: 1,1,1\nlayout: +0,+1,+2\ndatatype: Float32LE\n";
  expectError("nifti\n", "not an MRtrix image");
  expectError(ok + "file: . 200\n", "no END");
  expectError(ok + "END\n", "no 'file:'");
  expectError("mrtrix image\ndim: 2,2\nvox: 1,1\nlayout: +0,+1\ndatatype: Float32LE\nfile: . 100\nEND\n", "at least 3");
  expectError("mrtrix image\ndim: 2,2,2\nvox: 1,1,1\nlayout: +0,+0,+2\ndatatype: Float32LE\nfile: . 100\nEND\n", "permutation");
  expectError("mrtrix image\ndim: 2,2,2\nvox: 1,1,1\nlayout: +0,+1,+2\ndatatype: CFloat32LE\nfile: . 100\nEND\n", "unsupported");
  expectError("mrtrix image\ndim: 100000,100000,100000\nvox: 1,1,1\nlayout: +0,+1,+2\ndatatype: Float32LE\nfile: . 100\nEND\n",
              "not plausible");
  expectError("mrtrix image\ndim: 1e30,1,1\nvox: 1,1,1\nlayout: +0,+1,+2\ndatatype: Float32LE\nfile: . 100\nEND\n",
              "positive integer");
  expectError(ok + "file: . 100000\nEND\n", "truncated");
  std::string trunc = ok + "file: . 128\nEND\n";
  trunc.resize(128, ' ');
  expectError(trunc + "abcd", "truncated");
}
