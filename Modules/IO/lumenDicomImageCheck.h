// Internal: what GDCM's and ITK's image readers abort on in a DICOM file's image elements, checked
// before they read it. The walk over the file's element headers (lumenDicomCheck.cxx) hands each
// element's first bytes to DicomImageElements; once the walk is done, Check() refuses a pixel
// format GDCM cannot read (bits allocated and stored), a PALETTE COLOR image without its lookup
// tables, a colour image with a rescale (which ITK's reader applies as to one sample), an
// uncompressed colour model DICOM allows for compressed pixel data only, and an RT Dose whose
// grid frame offsets GDCM cannot read.
#ifndef lumenDicomImageCheck_h
#define lumenDicomImageCheck_h

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace lumen
{
namespace io
{
namespace detail
{

class DicomImageElements
{
public:
  /// An element of the data set: `value` holds its first bytes (up to 64 of its `length`), in
  /// the data set's byte order (`swap`: big endian); `topLevel` is false inside a sequence.
  void Keep(unsigned group, unsigned element, const std::string& value, std::uint32_t length,
    bool swap, bool topLevel);

  /// Pixel Data (7FE0,0010) of the data set (not in a sequence), of `length` (undefined when
  /// encapsulated).
  void KeepPixelData(std::uint32_t length, bool defined);

  /// Calls `refuse` (which throws) with why GDCM or ITK would abort on the image, if they would;
  /// `uncompressed`: its transfer syntax is one GDCM's RAW codec decodes.
  void Check(bool uncompressed, const std::function<void(const std::string&)>& refuse) const;

private:
  void CheckBits(const std::function<void(const std::string&)>& refuse) const;
  void CheckPalette(const std::function<void(const std::string&)>& refuse) const;
  void CheckRescale(const std::function<void(const std::string&)>& refuse) const;
  void CheckRTDose(const std::function<void(const std::string&)>& refuse) const;
  void CheckPixelDataLength(
    bool uncompressed, const std::function<void(const std::string&)>& refuse) const;
  std::string GdcmPhotometric() const;
  bool IsPalette() const;

  std::optional<std::string> Photometric;                      // the first (0028,0004)
  std::optional<std::array<unsigned, 3>> PaletteDescriptor[3]; // (0028,1101-1103)
  std::optional<std::uint32_t> PaletteData[3];                 // lengths of (0028,1201-1203)
  bool PaletteSegmented[3] = { false, false, false };          // (0028,1221-1223) present
  int Samples = -1;                             // the first (0028,0002), -1 when none
  std::optional<double> Intercept;              // the first (0028,1052)
  std::optional<double> Slope;                  // the first (0028,1053)
  int BitsAllocated = -1;                       // the first (0028,0100), -1 when none
  int PixelRepresentation = -1;                 // the first (0028,0103), -1 when none
  int BitsStored = -1;                          // the first (0028,0101), -1 when none
  std::optional<std::string> SOPClass[2];       // (0002,0002) and (0008,0016), outside sequences
  std::string Modality;                         // (0008,0060), outside sequences
  bool NumberOfFrames = false;                  // (0028,0008) in the data set (not in a sequence)
  std::optional<std::string> GridFrameOffsets;  // (3004,000C) in the data set, its first bytes
  std::uint32_t GridFrameOffsetsLength = 0;     // and its length
  unsigned Rows = 0, Columns = 0;               // (0028,0010-0011) in the data set
  long long Frames = 1;                         // (0028,0008) in the data set, as GDCM reads it
  bool PixelData = false;                       // (7FE0,0010) in the data set
  std::optional<std::uint32_t> PixelDataLength; // its length, when defined
};

} // namespace detail
} // namespace io
} // namespace lumen

#endif
