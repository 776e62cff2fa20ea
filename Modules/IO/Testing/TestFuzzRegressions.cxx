// The inputs the fuzz targets (Testing/Fuzz) found to crash a reader, kept in the seed corpus as
// Testing/Fuzz/corpus/<reader>/regression-*, read by the normal build: each must now be refused
// with one lumen::Error of one line naming the file (or read), with no crash and no abort.
#include "lumenError.h"
#include "lumenMeshIO.h"
#include "lumenMetaImageCheck.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

namespace fs = std::filesystem;

TEST(FuzzRegressions, VolumeFilesThatCrashedAreRefusedOnOneLine)
{
  const fs::path corpus = fs::path(LUMEN_DATA_DIR) / ".." / "Testing" / "Fuzz" / "corpus";
  const std::map<std::string, std::string> extensions = { { "nrrd", ".nrrd" },
    { "metaimage", ".mha" }, { "nifti", ".nii" } };
  lumen::test::ScratchFolder scratch;
  int inputs = 0;
  for (const auto& [reader, ext] : extensions)
  {
    for (const fs::directory_entry& entry : fs::directory_iterator(corpus / reader))
    {
      if (entry.path().filename().string().rfind("regression-", 0) != 0)
      {
        continue;
      }
      SCOPED_TRACE(entry.path().filename().string());
      const fs::path input = scratch / (entry.path().stem().string() + ext);
      fs::copy_file(entry.path(), input, fs::copy_options::overwrite_existing);
      ++inputs;
      try
      {
        lumen::io::ReadVolume(input);
      }
      catch (const lumen::Error& e)
      {
        const std::string message = e.what();
        EXPECT_NE(message.find(input.filename().string()), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      }
    }
  }
  // The NIfTI header with a NaN in its sform (vnl's SVD aborted on it).
  EXPECT_GE(inputs, 1);
}

TEST(FuzzRegressions, NiftiWithANaNSformIsRefused)
{
  const fs::path input = fs::path(LUMEN_DATA_DIR) / ".." / "Testing" / "Fuzz" / "corpus" / "nifti" /
    "regression-nan-sform.nii";
  lumen::test::ScratchFolder scratch;
  fs::copy_file(input, scratch / "nan-sform.nii");
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch / "nan-sform.nii"); },
    scratch / "nan-sform.nii", "NaN or infinite");
}

// An sform of axes around 1e37 mm: ITK's single-precision SVD of it never ended (found by
// fuzzing).
TEST(FuzzRegressions, NiftiWithAHugeSformIsRefused)
{
  const fs::path input = fs::path(LUMEN_DATA_DIR) / ".." / "Testing" / "Fuzz" / "corpus" / "nifti" /
    "regression-huge-sform-svd-hang";
  lumen::test::ScratchFolder scratch;
  fs::copy_file(input, scratch / "huge-sform.nii");
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch / "huge-sform.nii"); },
    scratch / "huge-sform.nii", "holds a value past 1e6 mm");
}

namespace
{
const fs::path Corpus = fs::path(LUMEN_DATA_DIR) / ".." / "Testing" / "Fuzz" / "corpus";
} // namespace

// A compressed MetaImage whose zlib stream asks for a preset dictionary: MetaIO's inflate loop
// ends only on the stream's end or an error, and inflate answers "need a dictionary" forever.
TEST(FuzzRegressions, MetaImageWhoseZlibStreamNeedsADictionaryIsRefusedBeforeMetaIO)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "dictionary.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-zlib-dictionary-hang", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(input); }, input,
    "its compressed voxels are a zlib stream that needs a preset dictionary");
}

// A compressed MetaImage whose ElementDataFile is NULs before "LOCAL" (so, to MetaIO, empty):
// MetaIO then asked for 2^63 bytes. And one whose CompressedDataSize passes the file's end,
// which MetaIO allocates before reading.
TEST(FuzzRegressions, MetaImageWithoutItsVoxelDataIsRefusedBeforeMetaIO)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "no-data.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-no-data-file-oom", input);
  lumen::test::ExpectRefused(
    [&] { lumen::io::ReadVolume(input); }, input, "its ElementDataFile names no voxel data");
  // A data file name of control characters, which does not exist: MetaIO read on from the
  // stream that failed to open.
  const fs::path missing = scratch / "missing.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-missing-data-file-oom", missing);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(missing); }, missing, "does not exist");
  // The same behind a field name "ElementDataFile\0", which MetaIO compares as a C string (and
  // "CompressedData = Trur", which MetaIO takes for true).
  const fs::path nul = scratch / "nul-in-name.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-nul-in-field-name-oom", nul);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(nul); }, nul, "does not exist");
  // And a line "ElementDataFile\0..." without '=': MetaIO takes the value after the next '=' or
  // ':' in the lines that follow, here none, so the data file's name is empty.
  const fs::path bare = scratch / "no-value.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-field-without-value-oom", bare);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(bare); }, bare,
    "names the field ElementDataFile without '=' and a value");
  // A line "ElerOfChannee" without '=' takes the value of the "ElementDataFile = LOCAL" line
  // after it, so to MetaIO the header ends at a later "ElementDataFile\0..." without a value,
  // where its stream fails and it asked for 2^63 bytes of compressed voxels.
  const fs::path later = scratch / "value-on-a-later-line.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-value-on-a-later-line-oom", later);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(later); }, later,
    "names the field ElementDataFile without '=' and a value");
  const fs::path big = scratch / "big.mha";
  std::ofstream(big, std::ios::binary)
    << "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_SHORT\n"
       "CompressedData = True\nCompressedDataSize = 100000000000\nElementDataFile = LOCAL\n"
       "x\x9c";
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(big); }, big,
    "CompressedDataSize = 100000000000, but 2 bytes follow its header");
}

// A MetaImage header line of 400 characters before its '=': MetaIO copied the unknown field's
// name into a record of 255 (a buffer overflow, which the fortified strcpy aborts on).
TEST(FuzzRegressions, MetaImageWithALongFieldNameIsRefusedBeforeMetaIO)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "long-name.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-long-field-name-overflow", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(input); }, input, "has a field name of");
}

// A MetaImage header announcing NDims = 2999...: MetaIO reads each per-dimension field that
// many times and ran past the fuzz target's 20 s limit.
TEST(FuzzRegressions, MetaImageWithBillionsOfDimensionsIsRefusedBeforeMetaIO)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "ndims.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-ndims-timeout", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(input); }, input,
    "not a valid MetaImage file (NDims = 299999999999999999999999…; an image has 1 to 10 "
    "dimensions)");
}

// NDims = 11 with a TransformMatrix of 121 numbers: MetaIO keeps 10 dimensions and 100 matrix
// entries, and wrote the rest past its arrays (a heap overflow inside MetaIO, found by fuzzing
// as a corrupted heap). NDims = 9e9: MetaIO reads it as a number, 9e9, and read that many
// values per dimension field. Both are refused; 10 dimensions still reach MetaIO.
TEST(FuzzRegressions, MetaImageWithMoreDimensionsThanMetaIOKeepsIsRefused)
{
  lumen::test::ScratchFolder scratch;
  const fs::path matrix = scratch / "matrix.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-matrix-overflow", matrix);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(matrix); }, matrix,
    "not a valid MetaImage file (NDims = 11; an image has 1 to 10 dimensions)");
  const fs::path exponent = scratch / "exponent.mha";
  fs::copy_file(Corpus / "metaimage" / "regression-metaio-ndims-exponent-hang", exponent);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(exponent); }, exponent,
    "not a valid MetaImage file (NDims = 9e9; an image has 1 to 10 dimensions)");
  // Ten dimensions with a 10 x 10 matrix pass the check (and MetaIO then reads the header).
  const fs::path ten = scratch / "ten.mha";
  {
    std::ofstream out(ten, std::ios::binary);
    out << "ObjectType = Image\nNDims = 10\nTransformMatrix =";
    for (int i = 0; i < 100; ++i)
    {
      out << (i % 11 == 0 ? " 1" : " 0");
    }
    out << "\nDimSize = 1 1 1 1 1 1 1 1 1 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
    out << '\0';
  }
  EXPECT_NO_THROW(lumen::io::detail::CheckMetaImageHeader(ten));
}

// A face naming vertex 7 of a 4-vertex object: vtk3DSImporter hands it on and vtkStripper's
// BuildLinks writes outside its link array (SEGV). Found before the 3DS check existed, which now
// refuses it.
TEST(FuzzRegressions, ThreeDSFaceIndexPastTheVerticesIsRefused)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "vtkstripper-segv.3ds";
  fs::copy_file(Corpus / "3ds" / "regression-vtkstripper-segv.3ds", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadMesh(input); }, input,
    "face 1 of a mesh uses vertex 7 but the mesh has 4 vertices");
}

// A material group naming a material the file does not define, whose name ends in a newline:
// the refusal quotes the name with that byte written as \x0A, so the message stays one line.
TEST(FuzzRegressions, ThreeDSMaterialNameIsQuotedOnOneLine)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "material.3ds";
  fs::copy_file(Corpus / "3ds" / "regression-material-name-newline.3ds", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadMesh(input); }, input,
    "names material 'wall\\x0A', which the file does not define");
}

// A slice of the slice-stack target (its first byte: PNG, one slice) whose IHDR fails its
// checksum (and whose height passes libpng's limit): libpng raises an error in png_read_info,
// and ITK 5.2's PNGImageIO::ReadImageInformation has no error jump set, so libpng aborted.
TEST(FuzzRegressions, PngSliceWithABadIHDRChecksumIsRefused)
{
  std::ifstream stream(Corpus / "slices" / "regression-png-ihdr-crc-abort", std::ios::binary);
  const std::string bytes(
    (std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(bytes.empty());
  ASSERT_EQ(bytes[0], '\0'); // the fuzz target's selector: PNG, one slice
  lumen::test::ScratchFolder scratch;
  const fs::path slice = scratch / "slice0.png";
  std::ofstream(slice, std::ios::binary) << bytes.substr(1);
  lumen::io::VolumeReadOptions options;
  options.StackSpacing = std::array<double, 3>{ 0.5, 0.5, 1.0 };
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path(), options); }, slice,
    "not a valid PNG file (IHDR: CRC error)");
  // The same file read on its own, not as a stack.
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(slice); }, slice, "IHDR: CRC error");
}

// Every slice-stack regression input, written as the fuzz target writes it: its first byte picks
// the slices' format (PNG, BMP, TIFF, JPEG) and how many copies the folder holds.
TEST(FuzzRegressions, SliceFilesThatCrashedAreRefusedOnOneLine)
{
  static const char* const Extensions[] = { ".png", ".bmp", ".tif", ".jpg" };
  int inputs = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(Corpus / "slices"))
  {
    if (entry.path().filename().string().rfind("regression-", 0) != 0)
    {
      continue;
    }
    SCOPED_TRACE(entry.path().filename().string());
    std::ifstream stream(entry.path(), std::ios::binary);
    const std::string bytes(
      (std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(bytes.empty());
    const auto selector = static_cast<unsigned char>(bytes[0]);
    lumen::test::ScratchFolder scratch;
    const int slices = 1 + ((selector >> 2) & 3);
    for (int k = 0; k < slices; ++k)
    {
      std::ofstream(
        scratch / ("slice" + std::to_string(k) + Extensions[selector & 3]), std::ios::binary)
        << bytes.substr(1);
    }
    ++inputs;
    lumen::io::VolumeReadOptions options;
    options.StackSpacing = std::array<double, 3>{ 0.5, 0.5, 1.0 };
    lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path(), options); },
      scratch / (std::string("slice0") + Extensions[selector & 3]), "not a valid");
  }
  EXPECT_GE(inputs, 4);
}

// A DICOM file whose data set (explicit VR little endian) holds an element without a valid VR,
// which GDCM then reads as implicit VR: its length, 1325400320 bytes, GDCM allocated and cleared
// before finding the file 611 bytes long (5 s here, 20 s and more under the sanitizers).
TEST(FuzzRegressions, DicomElementLongerThanTheFileIsRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-element-length-timeout.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "element (0000,0200) at byte 294 announces 1325400320 bytes, but the file has 309 left");
}

// A DICOM file whose Photometric Interpretation (0028,0004) has VR 'FS', which DICOM does not
// define: GDCM reads such a VR as UN, two reserved bytes and a 32-bit length, here the bytes
// "MONO" of "MONOCHROME2", and allocated and cleared 1.3 GB for it, five times (about 20 s),
// before finding the file 708 bytes long. The walk read it as a short VR and let it pass.
TEST(FuzzRegressions, DicomUnknownVRReadAsGDCMReadsItIsRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-unknown-vr-length-timeout.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "element (0028,0004) at byte 480 has VR 'FS', which DICOM does not define; read as UN (a "
    "32-bit length), as GDCM reads it, it announces 1330532173 bytes, but the file has 216 left");
}

// A file meta group whose first element, (0002,0000), has no VR and an undefined length: GDCM
// reads the group as implicit VR, takes the element for a sequence up to the end of the file,
// and its assertion in ReadImplicitDataElement aborted the process.
TEST(FuzzRegressions, DicomFileMetaElementOfUndefinedLengthIsRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-meta-undefined-length-assert.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "element (0002,0000) at byte 132 of the file meta group has an undefined length");
}

// An item delimiter outside any item, with length 0xFF000000 where DICOM gives delimiters 0:
// GDCM's scanner read it as an element of that length, allocating 4 GB (11 s here).
TEST(FuzzRegressions, DicomStrayDelimiterWithALengthIsRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-stray-delimiter-length-oom.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "ends no item or sequence and has length 4278190080 (a delimiter's length is 0)");
}

// A file of the explicit VR big endian transfer syntax, whose data set the walk left to GDCM: its
// first element announces 3217014719 bytes (big endian), which GDCM allocated and cleared (11 s
// here, over 240 s under the sanitizers). The walk now reads big endian data sets too.
TEST(FuzzRegressions, DicomBigEndianDataSetIsWalkedAndRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-big-endian-length-timeout.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "element (0800,BFBF) at byte 260 announces 3217014719 bytes, but the file has 158 left");
}

// An Image Position (Patient) written with VR UI: GDCM's Attribute<0020,0032> asserts that the
// file's VR agrees with the standard's, and aborted the process.
TEST(FuzzRegressions, DicomGeometryElementWithAnotherVRIsRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-attribute-vr-assert.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "element (0020,0032) at byte 344 has VR 'UI'; DICOM gives it VR 'DS'");
}

// The seed ct-int16-deflated.dcm with its Pixel Data announcing 1342177280 bytes in a data set
// of 96: while the walk left deflated data sets to GDCM, GDCM allocated and cleared 1.3 GB for
// it, twice (25 s and 2.6 GB here).
TEST(FuzzRegressions, DicomDeflatedElementLongerThanTheDataSetIsRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-deflated-length-timeout.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "element (7FE0,0010) at byte 340 of the inflated data set announces 1342177280 bytes, but the "
    "inflated data set has 96 left");
}

// The same seed with (00FF,4AA5) for the tag of its Pixel Data: GDCM reads that tag as pixel
// data up to the end of the file, which it finds by seeking, and a deflated data set cannot
// seek: its assertion aborted the process.
TEST(FuzzRegressions, DicomDeflatedTagGDCMSeeksOnIsRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-deflated-seek-assert.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "element (00FF,4AA5) at byte 340 of the inflated data set, which GDCM reads as pixel data");
}

// A bare data set whose first element, (0000,4100) with VR UT, makes GDCM guess explicit VR big
// endian. An element without a VR follows, and GDCM then reads the data set little endian (as
// VR16, then as explicit and implicit VR), where (0000,0000) at byte 28 announces 1778384896
// bytes, which GDCM allocated and cleared (over 180 s under the sanitizers). The walk followed
// those little endian readings for little endian data sets only.
TEST(FuzzRegressions, DicomBigEndianDataSetReadLittleEndianByGDCMIsRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-big-endian-fallback-timeout.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "element (0000,0000) at byte 28 announces 1778384896 bytes, but the file has 109 left");
}

// Found by fuzzing: explicit VR pixel data of undefined length followed by a tag that is not an
// item's. GDCM's basic offset table read that tag and threw, and GDCM read the data set again as
// VR16 from two bytes before it, which ended the file inside an element's header: GDCM asserted.
TEST(FuzzRegressions, DicomOffsetTableThatIsNoItemIsReadAsGDCMReadsItAndRefused)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-offset-table-vr16-assert.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "it ends inside the header of element (0016,001D) at byte 714");
}

// Found by fuzzing: three samples per pixel with a rescale intercept of -1024. ITK's GDCMImageIO
// rescaled the buffer as one-sample pixels, so its length no longer matched the image's, and ITK
// asserted.
TEST(FuzzRegressions, DicomColourImageWithARescaleIsRefusedBeforeITK)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-itk-colour-rescale-assert.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "a colour image (3 samples per pixel) with rescale slope 1 and intercept -1024");
}

// Found by fuzzing: uncompressed pixels whose Photometric Interpretation "YBR_PARTIAL_" GDCM reads
// as YBR_PARTIAL_422, a colour model its RAW codec asserts on.
TEST(FuzzRegressions, DicomUncompressedYBRPartialIsRefusedBeforeGDCM)
{
  lumen::test::ScratchFolder scratch;
  const fs::path input = scratch / "input.dcm";
  fs::copy_file(Corpus / "dicom" / "regression-gdcm-raw-ybr-partial-assert.dcm", input);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); }, input,
    "its uncompressed pixels are in the colour model YBR_PARTIAL_422");
}

// Every DICOM regression file, each the one file of its folder as the fuzz target reads it: the
// elements longer than the file, and files on which GDCM's assertions aborted (the file ends
// with its file meta group; it ends inside an element's header). One ("-undecodable-") passes the
// walk and is refused when GDCM cannot decode its RLE pixel data (where GDCM leaked, suppressed in
// lsan.supp). Those named "-contained" pass the walk and GDCM's assertions still abort on them:
// the child process GDCM reads in ends, and the error names the folder.
TEST(FuzzRegressions, DicomFilesThatCrashedAreRefusedOnOneLine)
{
  int inputs = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(Corpus / "dicom"))
  {
    if (entry.path().filename().string().rfind("regression-", 0) != 0)
    {
      continue;
    }
    SCOPED_TRACE(entry.path().filename().string());
    lumen::test::ScratchFolder scratch;
    const fs::path input = scratch / "input.dcm";
    fs::copy_file(entry.path(), input);
    ++inputs;
    const std::string name = entry.path().filename().string();
    const bool undecodable = name.find("-undecodable-") != std::string::npos;
    const bool contained = name.find("-contained") != std::string::npos;
    lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(scratch.path()); },
      undecodable || contained ? scratch.path() : input,
      undecodable ? "its compressed pixel data cannot be decoded"
        : contained
        ? "GDCM crashed on it (SIGABRT, Aborted); the file is damaged or in a form GDCM cannot read"
        : "not a valid DICOM file");
  }
  EXPECT_GE(inputs, 3);
}

// Every 3DS regression file: the face index past the vertices, and a mesh with a second vertex
// list, whose first vtk3DSImporter dropped without freeing it (a leak under the sanitizers).
TEST(FuzzRegressions, ThreeDSFilesThatCrashedOrLeakedAreRefusedOnOneLine)
{
  int inputs = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(Corpus / "3ds"))
  {
    if (entry.path().filename().string().rfind("regression-", 0) != 0)
    {
      continue;
    }
    SCOPED_TRACE(entry.path().filename().string());
    lumen::test::ScratchFolder scratch;
    const fs::path input = scratch / "input.3ds";
    fs::copy_file(entry.path(), input);
    ++inputs;
    lumen::test::ExpectRefused([&] { lumen::io::ReadMesh(input); }, input, "not a valid 3DS file");
  }
  EXPECT_GE(inputs, 3);
}
