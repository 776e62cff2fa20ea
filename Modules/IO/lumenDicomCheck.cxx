#include "lumenDicomCheck.h"

#include "lumenDicomInflate.h"
#include "lumenError.h"
#include "lumenJson.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace detail
{
namespace
{

constexpr std::uint32_t UndefinedLength = 0xFFFFFFFF;

/// VRs whose explicit header has two reserved bytes and a 32-bit length (PS3.5 7.1.2).
bool HasLongLength(const char vr[2])
{
  static const char* const Long[] = { "OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN",
    "UR", "UT", "UV" };
  for (const char* v : Long)
  {
    if (vr[0] == v[0] && vr[1] == v[1])
    {
      return true;
    }
  }
  return false;
}

/// The VRs of PS3.5 6.2; GDCM asserts on two other capital letters in the file meta group.
bool IsKnownVR(const unsigned char* bytes)
{
  static const char* const Known =
    "AEASATCSDADSDTFDFLISLOLTOBODOFOLOVOWPNSHSLSQSSSTSVTMUCUIULUNURUSUTUV";
  for (const char* v = Known; *v; v += 2)
  {
    if (bytes[0] == v[0] && bytes[1] == v[1])
    {
      return true;
    }
  }
  return false;
}

/// The VR DICOM gives an element that GDCM's image reader reads through gdcm::Attribute, which
/// asserts (and so aborts) when the file's VR is another (UN aside): the image's size, pixel
/// format, geometry and rescale, frames and instance number. Null for any other element.
const char* AttributeVR(unsigned group, unsigned element)
{
  struct Entry
  {
    unsigned Group, Element;
    const char* VR;
  };
  static const Entry Table[] = { { 0x0018, 0x0050, "DS" }, { 0x0018, 0x0088, "DS" },
    { 0x0018, 0x1063, "DS" }, { 0x0018, 0x602C, "FD" }, { 0x0018, 0x602E, "FD" },
    { 0x0020, 0x0013, "IS" }, { 0x0020, 0x0030, "DS" }, { 0x0020, 0x0032, "DS" },
    { 0x0020, 0x0035, "DS" }, { 0x0020, 0x0037, "DS" }, { 0x0028, 0x0002, "US" },
    { 0x0028, 0x0005, "US" }, { 0x0028, 0x0006, "US" }, { 0x0028, 0x0008, "IS" },
    { 0x0028, 0x0009, "AT" }, { 0x0028, 0x0010, "US" }, { 0x0028, 0x0011, "US" },
    { 0x0028, 0x0012, "US" }, { 0x0028, 0x0030, "DS" }, { 0x0028, 0x0100, "US" },
    { 0x0028, 0x0101, "US" }, { 0x0028, 0x0102, "US" }, { 0x0028, 0x0103, "US" },
    { 0x0028, 0x1052, "DS" }, { 0x0028, 0x1053, "DS" }, { 0x0028, 0x1054, "LO" },
    { 0x0028, 0x2110, "CS" }, { 0x0040, 0x9224, "FD" }, { 0x0040, 0x9225, "FD" },
    { 0x0048, 0x0006, "UL" }, { 0x0048, 0x0007, "UL" }, { 0x3004, 0x000C, "DS" },
    { 0x3004, 0x000E, "DS" } };
  for (const Entry& entry : Table)
  {
    if (entry.Group == group && entry.Element == element)
    {
      return entry.VR;
    }
  }
  return nullptr;
}

/// Whether GDCM's ExplicitDataElement reads an undefined length on this element without an
/// assertion: a sequence (but not as pixel data), UN, pixel data as OB or OW (encapsulated), or
/// the private pixel sequence (7FE1,1060) as OB.
bool UndefinedLengthAllowed(unsigned group, unsigned element, const char vr[2])
{
  const std::string v(vr, vr + 2);
  const bool pixelData = group == 0x7FE0 && element == 0x0010;
  if (v == "SQ")
  {
    return !pixelData;
  }
  return v == "UN" || (pixelData && (v == "OB" || v == "OW")) ||
    (group == 0x7FE1 && element == 0x1060 && v == "OB");
}

/// Whether GDCM's VR::GetVRTypeFromFile reads these two bytes as a VR: a known one, or any two
/// printable ASCII characters, which it reads as UN.
bool IsPrintableVR(const unsigned char* bytes)
{
  return bytes[0] >= ' ' && bytes[0] <= '~' && bytes[1] >= ' ' && bytes[1] <= '~';
}

/// "??", the name GDCM's VR table gives its INVALID VR.
bool IsInvalidVR(const unsigned char* bytes)
{
  return bytes[0] == '?' && bytes[1] == '?';
}

bool IsVR(const unsigned char* bytes)
{
  return bytes[0] >= 'A' && bytes[0] <= 'Z' && bytes[1] >= 'A' && bytes[1] <= 'Z';
}

class ElementWalker
{
public:
  ElementWalker(const fs::path& path, std::uint64_t limit)
    : Path(path)
    , Stream(path, std::ios::binary)
    , Limit(limit)
  {
    if (!this->Stream)
    {
      throw Error("cannot open " + Quoted(path));
    }
    this->Stream.seekg(0, std::ios::end);
    this->Size = static_cast<std::uint64_t>(this->Stream.tellg());
  }

  void Run()
  {
    unsigned char head[8] = {};
    std::uint64_t at = 0;
    if (this->Read(128, head, 4) && std::string(head, head + 4) == "DICM")
    {
      at = 132;
      this->ExplicitVR = true; // the file meta group is always explicit VR little endian
    }
    else if (!this->Read(0, head, std::min<std::uint64_t>(this->Size, 8)) || this->Size < 4 ||
      !this->BareDataSet(head))
    {
      return;
    }
    this->Walk(at);
    if (this->FirstWithoutVR != NoElement)
    {
      // GDCM reads an explicit VR data set whose element has no valid VR first as if such
      // elements had a 16-bit length after their two VR bytes (VR16ExplicitDataElement), and
      // only when that fails as implicit VR ones: the walk follows both readings. Both are
      // little endian, in a big endian data set too: the first from that element on, the
      // second from the start of the data set.
      const bool bigEndian = this->Swap;
      this->VR16From = this->FirstWithoutVR;
      this->LittleFromVR16 = bigEndian;
      this->Walk(at);
      if (bigEndian)
      {
        this->BigEndian = false;
        this->LittleFromVR16 = false;
        this->VR16From = NoElement;
        this->Walk(at);
      }
    }
    if (this->StopAfterMeta)
    {
      this->WalkInflated();
    }
    this->CheckBits();
    this->CheckPalette();
    this->CheckRescale();
    this->CheckUncompressedColour();
  }

private:
  /// A deflated data set: GDCM inflates it and reads it as explicit VR little endian, and so does
  /// the walk, from the byte where the file meta group ends.
  void WalkInflated()
  {
    this->Inflated = InflateDicomDataSet(this->Path, this->DataSetAt, this->Limit);
    this->Size = this->Inflated->size();
    this->ExplicitVR = true;
    this->Swap = false;
    this->Walk(0, false);
  }

  /// Whether GDCM reads a file without a preamble as a bare data set, guessed from its first
  /// element as FileMetaInformation::ReadCompat guesses: a first group 0002 or 0008 (0800: big
  /// endian), a private creator (element 0010), a valid VR after any other first tag (big endian
  /// when its group or element passes 00FF), or a (0000,0000) of length 4. Sets the VR and byte
  /// order the walk reads it with; GDCM refuses any other file cleanly.
  bool BareDataSet(const unsigned char* head)
  {
    const unsigned group = U16(head);
    const unsigned element = U16(head + 2);
    // GDCM's VR table holds "??" (its INVALID VR) as well, so it takes that for a VR too.
    const bool vr = this->Size >= 6 && (IsKnownVR(head + 4) || IsInvalidVR(head + 4));
    const bool nullTag = group == 0 && element == 0 && this->Size >= 8 && U32(head + 4) == 4;
    if (group != 0x0002 && group != 0x0008 && group != 0x0800 && element != 0x0010 && !vr &&
      !nullTag)
    {
      return false;
    }
    // After a first group 0002 or 0008, two capital letters make it explicit, as before GDCM.
    this->ExplicitVR =
      vr || (this->Size >= 6 && (group == 0x0002 || group == 0x0008) && IsVR(head + 4));
    this->DataSetExplicit = this->ExplicitVR ? 1 : 0;
    const bool otherGroup = group != 0x0002 && group != 0x0008 && element != 0x0010;
    this->BigEndian = group == 0x0800 || (otherGroup && vr && (group > 0xFF || element > 0xFF));
    return true;
  }

  static unsigned U16(const unsigned char* b) { return b[0] | (b[1] << 8); }

  static std::uint32_t U32(const unsigned char* b)
  {
    return static_cast<std::uint32_t>(U16(b)) | (static_cast<std::uint32_t>(U16(b + 2)) << 16);
  }

  /// A 16- and a 32-bit value of the data set: big endian after a big endian transfer syntax's
  /// file meta group (which is always little endian).
  unsigned D16(const unsigned char* b) const { return this->Swap ? (b[0] << 8) | b[1] : U16(b); }

  std::uint32_t D32(const unsigned char* b) const
  {
    return this->Swap ? (static_cast<std::uint32_t>(this->D16(b)) << 16) |
        static_cast<std::uint32_t>(this->D16(b + 2))
                      : U32(b);
  }

  bool Read(std::uint64_t at, unsigned char* into, std::uint64_t count)
  {
    if (at + count > this->Size)
    {
      return false;
    }
    if (this->Inflated)
    {
      std::memcpy(into, this->Inflated->data() + at, static_cast<std::size_t>(count));
      return true;
    }
    this->Stream.seekg(static_cast<std::streamoff>(at));
    this->Stream.read(reinterpret_cast<char*>(into), static_cast<std::streamsize>(count));
    return static_cast<bool>(this->Stream);
  }

  [[noreturn]] void Refuse(const std::string& why) const
  {
    throw Error("cannot read " + Quoted(this->Path) + ": not a valid DICOM file (" + why + ")");
  }

  /// Where an element is: its byte in the file, or in the inflated data set.
  std::string At(std::uint64_t at) const
  {
    return " at byte " + std::to_string(at) + (this->Inflated ? " of the inflated data set" : "");
  }

  static std::string Tag(unsigned group, unsigned element)
  {
    std::ostringstream tag;
    tag << std::hex << std::uppercase << std::setfill('0') << '(' << std::setw(4) << group << ','
        << std::setw(4) << element << ')';
    return tag.str();
  }

  [[noreturn]] void Fail(unsigned group, unsigned element, std::uint64_t at, std::uint64_t length,
    std::uint64_t value, const std::string& note = std::string()) const
  {
    this->Refuse("element " + Tag(group, element) + this->At(at) + note + " announces " +
      std::to_string(length) + " bytes, but " +
      (this->Inflated ? "the inflated data set" : "the file") + " has " +
      std::to_string(this->Size - value) + " left");
  }

  /// Whether the tag at `at` (the first after pixel data of undefined length) is an item's, as
  /// GDCM's basic offset table must be.
  bool OffsetTableIsItem(std::uint64_t at)
  {
    unsigned char b[4] = {};
    return this->Read(at, b, 4) && this->D16(b) == 0xFFFE && this->D16(b + 2) == 0xE000;
  }

  [[noreturn]] void Cut(unsigned group, unsigned element, std::uint64_t at) const
  {
    this->Refuse(std::string(this->Inflated ? "its inflated data set" : "it") +
      " ends inside the header of element " + Tag(group, element) + this->At(at));
  }

  /// Every element header from `at` to the end of the file (or of the inflated data set, which
  /// has no file meta group: `metaGroup` false), in file order: sequences and items are entered,
  /// not skipped, so the elements inside them are checked as well. GDCM asserts (and so aborts)
  /// when a tag is followed by less than the rest of its header, or when the file ends right
  /// after its file meta group; fewer than 4 bytes after the data set are left to GDCM, which
  /// stops at them.
  void Walk(std::uint64_t at, bool metaGroup = true)
  {
    bool encapsulated = false; // inside pixel data of undefined length: items are fragments
    unsigned char b[12] = {};
    for (;;)
    {
      const std::uint64_t left = this->Size - at;
      if (left < 4)
      {
        if (metaGroup)
        {
          this->Refuse("the file ends inside its file meta group, at byte " + std::to_string(at));
        }
        return;
      }
      this->Read(at, b, std::min<std::uint64_t>(left, 8));
      this->Swap = this->Swap && !(this->LittleFromVR16 && at >= this->VR16From);
      unsigned group = this->D16(b);
      unsigned element = this->D16(b + 2);
      if (metaGroup && group != 0x0002 && this->StopAfterMeta)
      {
        // GDCM's file meta group ends at the first tag of another group (an item's too), and a
        // deflated data set's stream starts there; what it inflates to is walked next.
        this->DataSetAt = at;
        return;
      }
      if (left < 8)
      {
        this->Cut(group, element, at);
      }
      if (group == 0xFFFE) // item, item or sequence delimiter: tag and 32-bit length, no VR
      {
        const std::uint32_t length = this->D32(b + 4);
        const std::uint64_t value = at + 8;
        if (element == 0xE000 && length != UndefinedLength && length > this->Size - value)
        {
          this->Fail(group, element, at, length, value);
        }
        // A fragment is skipped; a data set item is entered.
        at = value + (element == 0xE000 && encapsulated ? length : 0);
        encapsulated = encapsulated && element != 0xE0DD;
        continue;
      }
      if (metaGroup && group != 0x0002)
      {
        metaGroup = false;
        this->Swap = this->BigEndian && !(this->LittleFromVR16 && at >= this->VR16From);
        group = this->D16(b);
        element = this->D16(b + 2);
        // Without a transfer syntax, the first element of the data set tells (as GDCM guesses).
        this->ExplicitVR = this->DataSetExplicit < 0 ? IsVR(b + 4) : this->DataSetExplicit == 1;
      }
      // GDCM reads two printable characters as a VR (an unknown one as UN), and an element
      // without one first as VR16 and then as implicit VR (see Run), and so does this walk.
      // In the file meta group GDCM takes only a known VR for one (an element without one makes
      // it read the group as implicit VR).
      const bool explicitVR =
        this->ExplicitVR && (metaGroup ? IsKnownVR(b + 4) : IsPrintableVR(b + 4));
      this->CheckTagAndVR(group, element, at, b, left, metaGroup, explicitVR);
      const char vr[2] = { static_cast<char>(b[4]), static_cast<char>(b[5]) };
      std::uint64_t value = at + 8;
      std::uint32_t length = 0;
      // GDCM reads a VR that DICOM does not define (in the data set; the file meta group's are
      // refused above) as UN: two reserved bytes and a 32-bit length, which it then allocates
      // and clears, 1.3 GB for the "MONO" of a Photometric Interpretation written with VR 'FS',
      // and as much for the "0.1." of a UID read as an element with VR '82'.
      const bool unknownVR = explicitVR && !IsKnownVR(b + 4);
      if (this->Inflated && !explicitVR)
      {
        return; // GDCM reads a deflated data set as explicit VR only, and stops here
      }
      if (this->ExplicitVR && !explicitVR && this->FirstWithoutVR == NoElement)
      {
        this->FirstWithoutVR = at;
      }
      const bool vr16 = !explicitVR && this->ExplicitVR && at >= this->VR16From;
      if (vr16)
      {
        length = this->D16(b + 6); // GDCM's first reading: two VR bytes and a 16-bit length
      }
      else if (!explicitVR)
      {
        length = this->D32(b + 4);
      }
      else if (HasLongLength(vr) || unknownVR)
      {
        if (!this->Read(at, b, 12))
        {
          this->Cut(group, element, at);
        }
        length = this->D32(b + 8);
        value = at + 12;
      }
      else
      {
        length = this->D16(b + 6);
      }
      if (length == UndefinedLength && metaGroup)
      {
        // GDCM reads such an element as a sequence up to the end of the file, then asserts.
        this->Refuse("element " + Tag(group, element) + this->At(at) +
          " of the file meta group has an undefined length; file meta elements have defined "
          "lengths");
      }
      if (explicitVR && !unknownVR && length == UndefinedLength &&
        !UndefinedLengthAllowed(group, element, vr))
      {
        this->Refuse("element " + Tag(group, element) + this->At(at) + " has VR '" +
          std::string(vr, vr + 2) +
          "' and an undefined length, which only SQ, UN and encapsulated pixel data may have "
          "(GDCM aborts on it)");
      }
      if (group == 0x0008 && element == 0x0010 && length != 0)
      {
        this->RecognitionCode(at, value, length);
      }
      if (length == UndefinedLength)
      {
        encapsulated = group == 0x7FE0 && element == 0x0010;
        if (encapsulated && this->Size - value < 4)
        {
          this->Refuse("its pixel data" + this->At(at) +
            " has an undefined length and the file ends before its first item (GDCM aborts on "
            "it)");
        }
        at = value; // a sequence (or pixel data) whose items follow
        if (encapsulated && !this->OffsetTableIsItem(value))
        {
          // GDCM's basic offset table reads the tag only and throws a parse exception without
          // a VR; on an explicit VR data set GDCM then seeks back six bytes (a tag and a VR)
          // and reads on as VR16, from two bytes before that tag; any other reading fails here.
          if (this->ExplicitVR && !this->Inflated && this->FirstWithoutVR == NoElement)
          {
            this->FirstWithoutVR = value - 2;
          }
          if (this->VR16From != value - 2)
          {
            return;
          }
          encapsulated = false;
          at = value - 2;
        }
        continue;
      }
      if (length > this->Size - value && vr16)
      {
        return; // GDCM's VR16 reading fails here (at most 64 KB read) and reads the file again
      }
      if (length > this->Size - value)
      {
        this->Fail(group, element, at, length, value,
          unknownVR ? " has VR '" + Excerpt(std::string(vr, vr + 2)) +
              "', which DICOM does not define; read as UN (a 32-bit length), as GDCM reads it, it"
                    : std::string());
      }
      if (group == 0x0002 && element == 0x0010)
      {
        this->TransferSyntax(value, length);
      }
      if (group == 0x0028 && element == 0x0002)
      {
        this->SamplesPerPixel(at, value, length);
      }
      if (group == 0x0028 && (element == 0x0100 || element == 0x0101 || element == 0x0103) &&
        length == 2)
      {
        this->KeepBits(element, value);
      }
      if (group == 0x0028)
      {
        this->KeepPalette(element, value, length);
        this->KeepRescale(element, value, length);
      }
      at = value + (this->EntersValue(explicitVR, vr, value, length) ? 0 : length);
    }
  }

  /// What GDCM aborts on from an element's tag and VR bytes (`b`, `left` of them in the file)
  /// alone: an unknown VR of capital letters in the file meta group, the VR '??', an image
  /// element of another VR than DICOM's, and in a deflated data set the tag (00FF,4AA5).
  void CheckTagAndVR(unsigned group, unsigned element, std::uint64_t at, const unsigned char* b,
    std::uint64_t left, bool metaGroup, bool explicitVR) const
  {
    if (this->Inflated && group == 0x00FF && element == 0x4AA5)
    {
      // GDCM takes this tag for pixel data up to the end of the stream, which it finds by
      // seeking; a deflated data set cannot seek, and its assertion aborts the process.
      this->Refuse("element (00FF,4AA5)" + this->At(at) +
        ", which GDCM reads as pixel data to the end of the file, but cannot in a deflated "
        "data set (and aborts on it)");
    }
    if (metaGroup && IsVR(b + 4) && !IsKnownVR(b + 4))
    {
      this->Refuse("element " + Tag(group, element) + this->At(at) +
        " of the file meta group has VR '" + std::string(b + 4, b + 6) +
        "', which DICOM does not define");
    }
    if (this->ExplicitVR && left >= 6 && IsInvalidVR(b + 4))
    {
      this->Refuse("element " + Tag(group, element) + this->At(at) +
        " has VR '?"
        "?', which GDCM reads as its invalid VR and aborts on");
    }
    const std::string vr(b + 4, b + 6);
    const char* attributeVR = explicitVR ? AttributeVR(group, element) : nullptr;
    if (attributeVR && vr != attributeVR && vr != "UN")
    {
      this->Refuse("element " + Tag(group, element) + this->At(at) + " has VR '" + Excerpt(vr) +
        "'; DICOM gives it VR '" + attributeVR + "' (GDCM aborts on it)");
    }
  }

  /// A sequence of defined length is entered: explicitly by its VR, in implicit VR when its
  /// value starts with an item tag (as GDCM guesses too).
  bool EntersValue(bool explicitVR, const char vr[2], std::uint64_t value, std::uint32_t length)
  {
    if (explicitVR)
    {
      return vr[0] == 'S' && vr[1] == 'Q';
    }
    unsigned char item[4] = {};
    return length >= 8 && this->Read(value, item, 4) && this->D16(item) == 0xFFFE &&
      this->D16(item + 2) == 0xE000;
  }

  /// (0008,0010) Recognition Code, retired from ACR-NEMA: GDCM's PixmapReader asserts (and so
  /// aborts) unless a value that is there starts with "ACR-NEMA", "ACRNEMA" or "MIPS 2.0".
  void RecognitionCode(std::uint64_t at, std::uint64_t value, std::uint32_t length)
  {
    std::string code(8, '\0');
    const bool read = length != UndefinedLength && length <= this->Size - value &&
      this->Read(
        value, reinterpret_cast<unsigned char*>(code.data()), std::min<std::uint32_t>(length, 8));
    code.resize(read ? std::min<std::uint32_t>(length, 8) : 0);
    for (const char* known : { "ACR-NEMA", "ACRNEMA", "MIPS 2.0" })
    {
      if (read && code.compare(0, std::string(known).size(), known) == 0)
      {
        return;
      }
    }
    this->Refuse("element (0008,0010)" + this->At(at) +
      ", the ACR-NEMA recognition code, is neither empty nor 'ACR-NEMA', 'ACRNEMA' or 'MIPS 2.0' "
      "(GDCM aborts on it)");
  }

  /// Keeps the first Bits Allocated (0028,0100) and Bits Stored (0028,0101): the image's own,
  /// which come before any icon image's in tag order.
  void KeepBits(unsigned element, std::uint64_t value)
  {
    int& kept = element == 0x0100 ? this->BitsAllocated
      : element == 0x0101         ? this->BitsStored
                                  : this->PixelRepresentation;
    unsigned char v[2] = {};
    if (kept < 0 && this->Read(value, v, 2))
    {
      kept = static_cast<int>(this->D16(v));
    }
  }

  /// GDCM clears the bits above Bits Stored only for 16 and 32 bits allocated (and leaves 8
  /// alone); for any other count that differs from Bits Stored its ImageCodec asserts.
  void CheckBits() const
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
      this->Refuse("its pixels have " + std::to_string(allocated) +
        " bits allocated; GDCM reads 1, 8, 12, 16, 32 or 64");
    }
    if (allocated != 0 && allocated != stored && allocated != 8 && allocated != 16 &&
      allocated != 32)
    {
      this->Refuse("its pixels have " + std::to_string(allocated) + " bits allocated and " +
        std::to_string(stored) +
        " stored; GDCM reads fewer bits stored than allocated only at 8, 16 or 32 bits allocated "
        "(and aborts on this)");
    }
    if (allocated == 1 && this->PixelRepresentation > 0)
    {
      this->Refuse("its pixels are of 1 bit and signed (pixel representation " +
        std::to_string(this->PixelRepresentation) + "); GDCM aborts on that");
    }
  }

  /// Keeps the first Photometric Interpretation (0028,0004) and, per colour, the first palette
  /// descriptor (0028,1101-1103), lookup table length (0028,1201-1203) and segmented table
  /// (0028,1221-1223).
  void KeepPalette(unsigned element, std::uint64_t value, std::uint32_t length)
  {
    if (length == UndefinedLength || length > this->Size - value)
    {
      return;
    }
    if (element == 0x0004 && !this->Photometric)
    {
      std::string text(std::min<std::uint32_t>(length, 64), '\0');
      this->Read(value, reinterpret_cast<unsigned char*>(text.data()), text.size());
      this->Photometric = text;
    }
    for (unsigned c = 0; c < 3; ++c)
    {
      unsigned char d[6] = {};
      if (element == 0x1101 + c && !this->PaletteDescriptor[c] && length >= 6 &&
        this->Read(value, d, 6))
      {
        this->PaletteDescriptor[c] =
          std::array<unsigned, 3>{ this->D16(d), this->D16(d + 2), this->D16(d + 4) };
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
  }

  /// The Photometric Interpretation as GDCM's PhotometricInterpretation::GetPIType reads it:
  /// trimmed of spaces, up to a NUL, one of DICOM's terms exactly or else the first that starts
  /// with it ("" when none does).
  std::string GdcmPhotometric() const
  {
    static const char* const Terms[] = { "MONOCHROME1", "MONOCHROME2", "PALETTE COLOR", "RGB",
      "HSV", "ARGB", "CMYK", "YBR_FULL", "YBR_FULL_422", "YBR_PARTIAL_422", "YBR_PARTIAL_420",
      "YBR_ICT", "YBR_RCT" };
    if (!this->Photometric)
    {
      return "";
    }
    std::string pi = this->Photometric->substr(0, this->Photometric->find('\0'));
    pi.erase(0, std::min(pi.find_first_not_of(' '), pi.size()));
    pi.erase(pi.find_last_not_of(' ') + 1);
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

  /// GDCM's RAW codec (the uncompressed transfer syntaxes) asserts (and so aborts) on the
  /// colour models DICOM allows only for compressed pixel data.
  void CheckUncompressedColour() const
  {
    const std::string pi = this->GdcmPhotometric();
    if (this->Uncompressed &&
      (pi == "YBR_PARTIAL_422" || pi == "YBR_PARTIAL_420" || pi == "YBR_ICT"))
    {
      this->Refuse("its uncompressed pixels are in the colour model " + pi +
        ", which DICOM allows for compressed pixel data only (GDCM aborts on it)");
    }
  }

  /// Whether GDCM's PixmapReader takes the Photometric Interpretation for PALETTE COLOR (any
  /// prefix of it).
  bool IsPalette() const
  {
    if (!this->Photometric)
    {
      return false;
    }
    std::string pi = this->Photometric->substr(0, this->Photometric->find('\0'));
    pi.erase(0, std::min(pi.find_first_not_of(' '), pi.size()));
    pi.erase(pi.find_last_not_of(' ') + 1);
    const std::string palette = "PALETTE COLOR";
    return !pi.empty() && palette.compare(0, pi.size(), pi) == 0;
  }

  /// GDCM's PixmapReader takes a Photometric Interpretation that is a prefix of "PALETTE COLOR"
  /// for one, and then asserts (and so aborts) unless each colour has a lookup table whose
  /// length its descriptor gives, or a segmented one.
  void CheckPalette() const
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
        this->Refuse(std::string("a PALETTE COLOR image whose ") + Colours[c] +
          " lookup table is missing or not the length its descriptor (0028," + tag.str() +
          ") gives (GDCM aborts on it)");
      }
    }
  }

  /// Keeps the first Rescale Intercept (0028,1052) and Rescale Slope (0028,1053), read as
  /// GDCM's DS attribute reads them (a stream's leading number; none: 0 and 1, and a slope of 0
  /// is 1).
  void KeepRescale(unsigned element, std::uint64_t value, std::uint32_t length)
  {
    if ((element != 0x1052 && element != 0x1053) || length == UndefinedLength ||
      length > this->Size - value)
    {
      return;
    }
    std::string text(std::min<std::uint32_t>(length, 64), '\0');
    this->Read(value, reinterpret_cast<unsigned char*>(text.data()), text.size());
    std::istringstream in(text);
    double number = 0.0;
    if (!(in >> number))
    {
      return;
    }
    if (element == 0x1052 && !this->Intercept)
    {
      this->Intercept = number;
    }
    if (element == 0x1053 && !this->Slope)
    {
      this->Slope = number == 0.0 ? 1.0 : number;
    }
  }

  /// ITK's GDCMImageIO rescales the pixels by the slope and intercept as if each had one sample:
  /// on a colour image (several samples, or PALETTE COLOR, which becomes RGB) its buffer then
  /// has a length other than the image's, and it aborts.
  void CheckRescale() const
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
         << " (0028,1052-1053); ITK's DICOM reader rescales one-sample images only and aborts "
            "on it";
    this->Refuse(what.str());
  }

  /// (0028,0002) Samples per Pixel: GDCM's PixelFormat asserts (and so aborts) on any count
  /// but 1, 3 and 4, an empty value (read as 0) included.
  void SamplesPerPixel(std::uint64_t at, std::uint64_t value, std::uint32_t length)
  {
    unsigned char v[2] = {};
    const bool read = length != UndefinedLength && length >= 2 && this->Read(value, v, 2);
    const unsigned samples = read ? this->D16(v) : 0;
    if (this->Samples < 0)
    {
      this->Samples = static_cast<int>(samples);
    }
    if (samples != 1 && samples != 3 && samples != 4)
    {
      this->Refuse("element (0028,0002)" + this->At(at) + " gives " +
        (read ? std::to_string(samples) : std::string("no")) +
        " samples per pixel; DICOM images have 1, 3 or 4");
    }
  }

  /// (0002,0010): implicit VR little endian (1.2.840.10008.1.2), explicit VR big endian
  /// (1.2.840.10008.1.2.2) or explicit VR little endian (every other syntax; for deflated,
  /// 1.2.840.10008.1.2.1.99, once the data set is inflated).
  void TransferSyntax(std::uint64_t value, std::uint32_t length)
  {
    std::string uid(std::min<std::uint32_t>(length, 64), '\0');
    this->Read(value, reinterpret_cast<unsigned char*>(uid.data()), uid.size());
    while (!uid.empty() && (uid.back() == '\0' || uid.back() == ' '))
    {
      uid.pop_back();
    }
    this->DataSetExplicit = uid == "1.2.840.10008.1.2" ? 0 : 1;
    this->Uncompressed = uid == "1.2.840.10008.1.2" || uid == "1.2.840.10008.1.2.1" ||
      uid == "1.2.840.10008.1.2.2" || uid == "1.2.840.10008.1.2.1.99";
    this->BigEndian = uid == "1.2.840.10008.1.2.2";
    this->StopAfterMeta = uid == "1.2.840.10008.1.2.1.99";
  }

  fs::path Path;
  std::ifstream Stream;
  std::uint64_t Size = 0;
  bool ExplicitVR = false;
  int DataSetExplicit = -1;    // 1 explicit VR, 0 implicit VR, -1 not told by a transfer syntax
  bool StopAfterMeta = false;  // deflated: the data set is compressed
  bool Uncompressed = true;    // pixel data GDCM's RAW codec decodes (no transfer syntax: too)
  std::uint64_t Limit = 0;     // bytes its inflated data set may take (0: the memory available)
  std::uint64_t DataSetAt = 0; // where a deflated data set starts in the file
  std::optional<std::string> Inflated; // a deflated data set, inflated: what the walk reads
  bool BigEndian = false;              // explicit VR big endian (retired, still read by GDCM)
  bool Swap = false;                   // the walk is in a big endian data set
  static constexpr std::uint64_t NoElement = ~std::uint64_t(0);
  std::uint64_t FirstWithoutVR = NoElement; // the first element of an explicit VR data set
                                            // without a valid VR, where GDCM's reading forks
  std::uint64_t VR16From = NoElement;       // from here on read as GDCM's VR16 reader would
  bool LittleFromVR16 = false; // a big endian data set read little endian from VR16From on
  std::optional<std::string> Photometric;                      // the first (0028,0004)
  std::optional<std::array<unsigned, 3>> PaletteDescriptor[3]; // (0028,1101-1103)
  std::optional<std::uint32_t> PaletteData[3];                 // lengths of (0028,1201-1203)
  bool PaletteSegmented[3] = { false, false, false };          // (0028,1221-1223) present
  int Samples = -1;                // the first (0028,0002), -1 when none
  std::optional<double> Intercept; // the first (0028,1052)
  std::optional<double> Slope;     // the first (0028,1053)
  int BitsAllocated = -1;          // the first (0028,0100), -1 when none
  int PixelRepresentation = -1;    // the first (0028,0103), -1 when none
  int BitsStored = -1;             // the first (0028,0101), -1 when none
};

} // namespace

void CheckDicom(const fs::path& path, std::uint64_t limit)
{
  ElementWalker(path, limit).Run();
}

} // namespace detail
} // namespace io
} // namespace lumen
