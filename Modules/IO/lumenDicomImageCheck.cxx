#include "lumenDicomImageCheck.h"

#include <algorithm>
#include <sstream>

namespace lumen
{
namespace io
{
namespace detail
{
namespace
{

unsigned Value16(const std::string& value, bool swap)
{
  const auto b = [&](std::size_t i)
  { return static_cast<unsigned>(static_cast<unsigned char>(value[i])); };
  return value.size() < 2 ? 0 : swap ? (b(0) << 8) | b(1) : b(0) | (b(1) << 8);
}

/// A UID or code string without the NULs and spaces that pad it.
std::string Trimmed(std::string text)
{
  text = text.substr(0, text.find('\0'));
  text.erase(0, std::min(text.find_first_not_of(' '), text.size()));
  text.erase(text.find_last_not_of(' ') + 1);
  return text;
}

/// The leading number of a DS value, as GDCM's DS attribute reads it.
std::optional<double> LeadingNumber(const std::string& text)
{
  std::istringstream in(text);
  double number = 0.0;
  if (!(in >> number))
  {
    return std::nullopt;
  }
  return number;
}

const char* const RTDoseStorage = "1.2.840.10008.5.1.4.1.1.481.2";

} // namespace

void DicomImageElements::Keep(unsigned group, unsigned element, const std::string& value,
  std::uint32_t length, bool swap, bool topLevel)
{
  if (topLevel &&
    ((group == 0x0002 && element == 0x0002) || (group == 0x0008 && element == 0x0016)))
  {
    this->SOPClass[group == 0x0002 ? 0 : 1] = Trimmed(value);
  }
  if (topLevel && group == 0x0008 && element == 0x0060)
  {
    this->Modality = Trimmed(value);
  }
  if (topLevel && group == 0x0028 && element == 0x0008)
  {
    this->NumberOfFrames = true;
    // GDCM's IS attribute: the leading integer; more than one frame only when above 1.
    const std::optional<double> frames = LeadingNumber(value);
    this->Frames = frames && *frames > 1.0 ? static_cast<long long>(std::min(*frames, 1e9)) : 1;
  }
  if (topLevel && group == 0x0028 && (element == 0x0010 || element == 0x0011) && value.size() >= 2)
  {
    (element == 0x0010 ? this->Rows : this->Columns) = Value16(value, swap);
  }
  if (topLevel && group == 0x3004 && element == 0x000C)
  {
    this->GridFrameOffsets = value;
    this->GridFrameOffsetsLength = length;
  }
  if (group != 0x0028)
  {
    return;
  }
  // The first of each: the image's own, which come before any icon image's in tag order.
  int* bits = element == 0x0100 ? &this->BitsAllocated
    : element == 0x0101         ? &this->BitsStored
    : element == 0x0103         ? &this->PixelRepresentation
    : element == 0x0002         ? &this->Samples
                                : nullptr;
  if (bits && *bits < 0 && (length == 2 || element == 0x0002))
  {
    *bits = static_cast<int>(Value16(value, swap));
  }
  if (element == 0x0004 && !this->Photometric)
  {
    this->Photometric = value;
  }
  for (unsigned c = 0; c < 3; ++c)
  {
    if (element == 0x1101 + c && !this->PaletteDescriptor[c] && value.size() >= 6)
    {
      this->PaletteDescriptor[c] = std::array<unsigned, 3>{ Value16(value, swap),
        Value16(value.substr(2), swap), Value16(value.substr(4), swap) };
    }
    if (element == 0x1201 + c && !this->PaletteData[c])
    {
      this->PaletteData[c] = length;
    }
    if (element == 0x1221 + c)
    {
      this->PaletteSegmented[c] = true;
    }
  }
  const std::optional<double> number =
    element == 0x1052 || element == 0x1053 ? LeadingNumber(value) : std::nullopt;
  if (number && element == 0x1052 && !this->Intercept)
  {
    this->Intercept = number;
  }
  if (number && element == 0x1053 && !this->Slope)
  {
    this->Slope = *number == 0.0 ? 1.0 : *number; // GDCM reads a slope of 0 as 1
  }
}

void DicomImageElements::KeepPixelData(std::uint32_t length, bool defined)
{
  if (!this->PixelData)
  {
    this->PixelData = true;
    this->PixelDataLength = defined ? std::optional<std::uint32_t>(length) : std::nullopt;
  }
}

void DicomImageElements::Check(
  bool uncompressed, const std::function<void(const std::string&)>& refuse) const
{
  // What GDCM takes for an image: one with a storage class or, without one, a modality.
  const bool image = (this->SOPClass[0] && !this->SOPClass[0]->empty()) ||
    (this->SOPClass[1] && !this->SOPClass[1]->empty()) || !this->Modality.empty();
  if (this->PixelData && image && this->BitsAllocated <= 0)
  {
    // GDCM reads no Bits Allocated as 0, an unknown pixel format, whose Bits Stored (8) then
    // passes it; ITK asks the image for its scalar type, and GDCM asserts. Pixel data without
    // any sign of an image GDCM does not read as one, and says so.
    refuse("it has pixel data but no Bits Allocated (0028,0100) (or 0); GDCM aborts on that");
  }
  this->CheckBits(refuse);
  this->CheckPalette(refuse);
  this->CheckRescale(refuse);
  // GDCM's RAW codec (the uncompressed transfer syntaxes) asserts on the colour models DICOM
  // allows only for compressed pixel data.
  const std::string pi = this->GdcmPhotometric();
  if (uncompressed && (pi == "YBR_PARTIAL_422" || pi == "YBR_PARTIAL_420" || pi == "YBR_ICT"))
  {
    refuse("its uncompressed pixels are in the colour model " + pi +
      ", which DICOM allows for compressed pixel data only (GDCM aborts on it)");
  }
  this->CheckRTDose(refuse);
  this->CheckPixelDataLength(uncompressed, refuse);
}

/// GDCM clears the bits above Bits Stored only for 16 and 32 bits allocated (and leaves 8
/// alone); for any other count that differs from Bits Stored its ImageCodec asserts.
void DicomImageElements::CheckBits(const std::function<void(const std::string&)>& refuse) const
{
  // As GDCM's PixelFormat reads them: bit masks for counts, no bits allocated for 8, and bits
  // stored of 0 or more than allocated for as many as allocated.
  const auto count = [](int bits) {
    return bits == 0xFFFF ? 16 : bits == 0x0FFF ? 12 : bits == 0x00FF ? 8 : bits;
  };
  const int allocated = this->BitsAllocated < 0 ? 8 : count(this->BitsAllocated);
  int stored = this->BitsStored < 0 ? allocated : count(this->BitsStored);
  stored = stored == 0 || stored > allocated ? allocated : stored;
  if (allocated != 0 && allocated != 1 && allocated != 8 && allocated != 12 && allocated != 16 &&
    allocated != 32 && allocated != 64)
  {
    // 24 GDCM reads as 8-bit RGB whatever the samples per pixel, overrunning the image's
    // buffer; other counts as an unknown pixel type.
    refuse("its pixels have " + std::to_string(allocated) +
      " bits allocated; GDCM reads 1, 8, 12, 16, 32 or 64");
  }
  if (allocated != 0 && allocated != stored && allocated != 8 && allocated != 16 && allocated != 32)
  {
    refuse("its pixels have " + std::to_string(allocated) + " bits allocated and " +
      std::to_string(stored) +
      " stored; GDCM reads fewer bits stored than allocated only at 8, 16 or 32 bits allocated "
      "(and aborts on this)");
  }
  if (allocated == 1 && this->PixelRepresentation > 0)
  {
    refuse("its pixels are of 1 bit and signed (pixel representation " +
      std::to_string(this->PixelRepresentation) + "); GDCM aborts on that");
  }
}

/// The Photometric Interpretation as GDCM's PhotometricInterpretation::GetPIType reads it:
/// trimmed of spaces, up to a NUL, one of DICOM's terms exactly or else the first that starts
/// with it ("" when none does).
std::string DicomImageElements::GdcmPhotometric() const
{
  static const char* const Terms[] = { "MONOCHROME1", "MONOCHROME2", "PALETTE COLOR", "RGB", "HSV",
    "ARGB", "CMYK", "YBR_FULL", "YBR_FULL_422", "YBR_PARTIAL_422", "YBR_PARTIAL_420", "YBR_ICT",
    "YBR_RCT" };
  if (!this->Photometric)
  {
    return "";
  }
  const std::string pi = Trimmed(*this->Photometric);
  for (const char* term : Terms)
  {
    if (pi == term)
    {
      return term;
    }
  }
  for (const char* term : Terms)
  {
    if (!pi.empty() && std::string(term).compare(0, pi.size(), pi) == 0)
    {
      return term;
    }
  }
  return "";
}

/// Whether GDCM's PixmapReader takes the Photometric Interpretation for PALETTE COLOR (any
/// prefix of it).
bool DicomImageElements::IsPalette() const
{
  const std::string pi = this->Photometric ? Trimmed(*this->Photometric) : std::string();
  const std::string palette = "PALETTE COLOR";
  return !pi.empty() && palette.compare(0, pi.size(), pi) == 0;
}

/// GDCM's PixmapReader takes a Photometric Interpretation that is a prefix of "PALETTE COLOR"
/// for one, and then asserts (and so aborts) unless each colour has a lookup table whose
/// length its descriptor gives, or a segmented one.
void DicomImageElements::CheckPalette(const std::function<void(const std::string&)>& refuse) const
{
  if (!this->IsPalette())
  {
    return;
  }
  static const char* const Colours[] = { "red", "green", "blue" };
  for (unsigned c = 0; c < 3; ++c)
  {
    if (this->PaletteSegmented[c] && !this->PaletteData[c])
    {
      continue;
    }
    const auto& d = this->PaletteDescriptor[c];
    const std::uint64_t expected = d ? std::uint64_t((*d)[0] ? (*d)[0] : 65536) * (*d)[2] / 8 : 0;
    if (!this->PaletteData[c] || !d || expected != *this->PaletteData[c])
    {
      std::ostringstream tag;
      tag << std::hex << std::uppercase << (0x1101 + c);
      refuse(std::string("a PALETTE COLOR image whose ") + Colours[c] +
        " lookup table is missing or not the length its descriptor (0028," + tag.str() +
        ") gives (GDCM aborts on it)");
    }
  }
}

/// ITK's GDCMImageIO rescales the pixels by the slope and intercept as if each had one sample:
/// on a colour image (several samples, or PALETTE COLOR, which becomes RGB) its buffer then
/// has a length other than the image's, and it aborts.
void DicomImageElements::CheckRescale(const std::function<void(const std::string&)>& refuse) const
{
  const bool rescaled = this->Intercept.value_or(0.0) != 0.0 || this->Slope.value_or(1.0) != 1.0;
  if (!rescaled || (this->Samples <= 1 && !this->IsPalette()))
  {
    return;
  }
  std::ostringstream what;
  what << "a colour image ("
       << (this->IsPalette() ? std::string("PALETTE COLOR")
                             : std::to_string(this->Samples) + " samples per pixel")
       << ") with rescale slope " << this->Slope.value_or(1.0) << " and intercept "
       << this->Intercept.value_or(0.0)
       << " (0028,1052-1053); ITK's DICOM reader rescales one-sample images only and aborts on it";
  refuse(what.str());
}

/// Uncompressed pixel data must hold what Rows x Columns x frames x samples x Bits Allocated
/// need: GDCM's RAW codec copies that many bytes out of it (reading past its end when it decodes
/// through streams: big endian, YBR_FULL_422, 12 bits), and ITK asserts that it got them. 12-bit
/// pixels are packed, and GDCM asserts unless they fill exactly what they unpack to.
void DicomImageElements::CheckPixelDataLength(
  bool uncompressed, const std::function<void(const std::string&)>& refuse) const
{
  if (!uncompressed || !this->PixelDataLength)
  {
    return;
  }
  const auto count = [](int bits) {
    return bits == 0xFFFF ? 16 : bits == 0x0FFF ? 12 : bits == 0x00FF ? 8 : bits;
  };
  const std::uint64_t bits = static_cast<std::uint64_t>(count(this->BitsAllocated));
  const std::uint64_t samples = this->Samples < 0 ? 1 : static_cast<std::uint64_t>(this->Samples);
  const std::uint64_t values =
    std::uint64_t(this->Rows) * this->Columns * static_cast<std::uint64_t>(this->Frames) * samples;
  const std::uint64_t length = *this->PixelDataLength;
  if (values == 0)
  {
    return; // no image size: GDCM reads no pixels
  }
  const std::string size = std::to_string(this->Rows) + " x " + std::to_string(this->Columns) +
    " x " + std::to_string(this->Frames) + " frame(s) x " + std::to_string(samples) +
    " sample(s) at " + std::to_string(bits) + " bits";
  if (bits == 12)
  {
    if (length * 16 / 12 != values * 2)
    {
      refuse("its 12-bit pixel data holds " + std::to_string(length) + " bytes, and " + size +
        " pack into " + std::to_string((values * 12 + 7) / 8) +
        " (GDCM aborts on any other length)");
    }
    return;
  }
  // YBR_FULL_422 holds two samples a pixel (a luminance each, the chrominance shared by two).
  const std::uint64_t needed = bits == 1        ? (values + 7) / 8
    : this->GdcmPhotometric() == "YBR_FULL_422" ? (values * bits / 8) * 2 / 3
                                                : values * bits / 8;
  if (length < needed)
  {
    refuse("its pixel data holds " + std::to_string(length) + " bytes, but " + size + " need " +
      std::to_string(needed));
  }
}

/// An RT Dose gives the spacing between its frames as Grid Frame Offset Vector (3004,000C); GDCM
/// reads it, when it is there and not empty, with Number of Frames (0028,0008) and as at least two
/// offsets, without looking whether either is there, and asserts when one is missing (as in
/// RT Doses of one frame written without Number of Frames).
void DicomImageElements::CheckRTDose(const std::function<void(const std::string&)>& refuse) const
{
  // GDCM takes the storage class from the data set's SOP Class UID, else from the file meta
  // group's, else from the modality.
  const std::string storage = this->SOPClass[1] && !this->SOPClass[1]->empty() ? *this->SOPClass[1]
    : this->SOPClass[0]                                                        ? *this->SOPClass[0]
                                                                               : std::string();
  const bool dose = storage == RTDoseStorage || (storage.empty() && this->Modality == "RTDOSE");
  if (!dose || !this->GridFrameOffsets || this->GridFrameOffsetsLength == 0)
  {
    return;
  }
  if (!this->NumberOfFrames)
  {
    refuse("an RT Dose with a Grid Frame Offset Vector (3004,000C) but no Number of Frames "
           "(0028,0008), which GDCM reads with it (and aborts without)");
  }
  // DS values are at most 16 bytes long: a second one starts within the bytes kept.
  if (this->GridFrameOffsets->find('\\') == std::string::npos)
  {
    refuse("an RT Dose whose Grid Frame Offset Vector (3004,000C) holds one offset; GDCM reads the "
           "spacing between frames from the first two (and aborts on fewer)");
  }
}

} // namespace detail
} // namespace io
} // namespace lumen
