#include "lumenDicomCheck.h"

#include "lumenDicomImageCheck.h"
#include "lumenDicomInflate.h"
#include "lumenError.h"
#include "lumenJson.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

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
    this->Image.Check(this->Uncompressed, [this](const std::string& why) { this->Refuse(why); });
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
    this->Open.clear();
    unsigned char b[12] = {};
    for (;;)
    {
      this->CloseEnded(at);
      const std::uint64_t left = this->Size - at;
      if (left < 4)
      {
        if (metaGroup)
        {
          this->Refuse("the file ends inside its file meta group, at byte " + std::to_string(at));
        }
        // GDCM asserts that an item of undefined length ends with its delimiter.
        if (!this->Open.empty() && this->Open.back().What == Container::Item)
        {
          this->Refuse(std::string(this->Inflated ? "its inflated data set" : "it") +
            " ends inside the " + this->Name(this->Open.back()) + ", before its delimiter");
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
        at = this->Delimiter(element, at, this->D32(b + 4));
        continue;
      }
      this->CheckInSequence(group, element, at);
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
      // Inside a sequence of VR UN and undefined length, the data set is implicit VR (CP-246).
      const bool explicitHere = this->ExplicitVR && !this->InImplicit();
      const bool explicitVR = explicitHere && (metaGroup ? IsKnownVR(b + 4) : IsPrintableVR(b + 4));
      this->CheckTagAndVR(group, element, at, b, left, metaGroup, explicitVR);
      const char vr[2] = { static_cast<char>(b[4]), static_cast<char>(b[5]) };
      std::uint64_t value = at + 8;
      std::uint32_t length = 0;
      // GDCM reads a VR that DICOM does not define (in the data set; the file meta group's are
      // refused above) as UN: two reserved bytes and a 32-bit length, which it then allocates
      // and clears, 1.3 GB for the "MONO" of a Photometric Interpretation written with VR 'FS',
      // and as much for the "0.1." of a UID read as an element with VR '82'.
      const bool unknownVR = explicitVR && !IsKnownVR(b + 4);
      if (this->Inflated && explicitHere && !explicitVR)
      {
        return; // GDCM reads a deflated data set as explicit VR only, and stops here
      }
      if (explicitHere && !explicitVR && this->FirstWithoutVR == NoElement)
      {
        this->FirstWithoutVR = at;
      }
      const bool vr16 = !explicitVR && explicitHere && at >= this->VR16From;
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
      // Pixel data as a sequence, or as UN (an unknown VR too) of undefined length: GDCM's
      // ExplicitImplicitDataElement asserts on either.
      const bool sq = vr[0] == 'S' && vr[1] == 'Q';
      const bool un = unknownVR || (vr[0] == 'U' && vr[1] == 'N');
      if (explicitVR && group == 0x7FE0 && element == 0x0010 &&
        (sq || (un && length == UndefinedLength)))
      {
        this->Refuse("its pixel data (7FE0,0010)" + this->At(at) + " has VR '" +
          Excerpt(std::string(vr, vr + 2)) + "'" +
          (sq ? std::string() : std::string(" (UN to GDCM) and an undefined length")) +
          "; pixel data is OB or OW (GDCM aborts on it)");
      }
      if (group == 0x0008 && element == 0x0010 && length != 0)
      {
        this->RecognitionCode(at, value, length);
      }
      if (group == 0x7FE0 && element == 0x0010 && this->Open.empty())
      {
        this->Image.KeepPixelData(length, length != UndefinedLength);
      }
      if (length == UndefinedLength)
      {
        const bool encapsulated = group == 0x7FE0 && element == 0x0010;
        if (encapsulated && this->Size - value < 4)
        {
          this->Refuse("its pixel data" + this->At(at) +
            " has an undefined length and the file ends before its first item (GDCM aborts on "
            "it)");
        }
        this->Holds(group, element, at, value);
        const std::uint64_t tagAt = at;
        at = value; // a sequence (or pixel data) whose items follow
        if (encapsulated && !this->OffsetTableIsItem(value))
        {
          // GDCM's basic offset table reads the tag only and throws a parse exception without
          // a VR; on an explicit VR data set GDCM then seeks back six bytes (a tag and a VR)
          // and reads on as VR16, from two bytes before that tag; any other reading fails here.
          if (explicitHere && !this->Inflated && this->FirstWithoutVR == NoElement)
          {
            this->FirstWithoutVR = value - 2;
          }
          if (this->VR16From != value - 2)
          {
            return;
          }
          at = value - 2;
          continue;
        }
        this->Open.push_back({ encapsulated ? Container::Pixels : Container::Sequence, group,
          element, tagAt, NoElement, !explicitVR || unknownVR || (vr[0] == 'U' && vr[1] == 'N') });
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
      this->KeepImageElement(group, element, value, length);
      this->Holds(group, element, at, value + length);
      if (this->EntersValue(explicitVR, vr, value, length))
      {
        this->Open.push_back(
          { Container::Sequence, group, element, at, value + length, !explicitVR });
        at = value;
      }
      else
      {
        at = value + length;
      }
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

  /// A sequence, an item or encapsulated pixel data the walk is inside.
  struct Container
  {
    enum Kind
    {
      Sequence,
      Item,
      Pixels
    } What;
    unsigned Group, Element;
    std::uint64_t At; // its tag's byte
    std::uint64_t
      End;         // the byte after its value; NoElement: undefined length (a delimiter ends it)
    bool Implicit; // its data set is implicit VR (an SQ in implicit VR, or UN: CP-246)
  };

  bool InImplicit() const { return !this->Open.empty() && this->Open.back().Implicit; }

  std::string Name(const Container& c) const
  {
    const std::string what = c.What == Container::Item ? std::string("item")
      : c.What == Container::Pixels                    ? std::string("pixel data")
                                                       : "sequence " + Tag(c.Group, c.Element);
    return what + this->At(c.At);
  }

  /// The innermost container of defined length the walk is in, or null.
  const Container* Bounding() const
  {
    for (auto c = this->Open.rbegin(); c != this->Open.rend(); ++c)
    {
      if (c->End != NoElement)
      {
        return &*c;
      }
    }
    return nullptr;
  }

  /// Closes the containers of defined length that end at `at`. One that ends while a container
  /// of undefined length inside it is still open is refused: GDCM then reads past its end,
  /// guesses a new length ("Item length is wrong") and can assert.
  void CloseEnded(std::uint64_t at)
  {
    for (const Container* bound = this->Bounding(); bound && at >= bound->End;
         bound = this->Bounding())
    {
      if (&this->Open.back() != bound)
      {
        this->Refuse("the " + this->Name(*bound) + " ends at byte " + std::to_string(bound->End) +
          " inside the " + this->Name(this->Open.back()) + ", which has no delimiter before it");
      }
      this->Open.pop_back();
    }
  }

  /// Refuses an element (or item) from `at` to `end` that runs past the end of the sequence or
  /// item of defined length that holds it (PS3.5 7.5: an item's length is that of what it
  /// holds); GDCM's reader then guesses another length and can assert.
  void Holds(unsigned group, unsigned element, std::uint64_t at, std::uint64_t end) const
  {
    const Container* bound = this->Bounding();
    if (bound && end > bound->End)
    {
      this->Refuse("element " + Tag(group, element) + this->At(at) + " runs to byte " +
        std::to_string(end) + ", past the end of the " + this->Name(*bound) +
        " that holds it (byte " + std::to_string(bound->End) + ")");
    }
  }

  /// A sequence holds items only.
  void CheckInSequence(unsigned group, unsigned element, std::uint64_t at) const
  {
    if (!this->Open.empty() && this->Open.back().What == Container::Sequence)
    {
      this->Refuse("element " + Tag(group, element) + this->At(at) + " is in the " +
        this->Name(this->Open.back()) + ", which holds items only");
    }
  }

  /// An item, a fragment of encapsulated pixel data, or a delimiter, at `at` with the 32-bit
  /// `length` that follows its tag; returns where the walk goes on: into an item, past a
  /// fragment or a delimiter. An item opens in a sequence (or at the data set's top, where GDCM
  /// reads one too); a delimiter closes the item or sequence of undefined length it ends.
  std::uint64_t Delimiter(unsigned element, std::uint64_t at, std::uint32_t length)
  {
    const std::uint64_t value = at + 8;
    this->Holds(0xFFFE, element, at, value);
    const Container* top = this->Open.empty() ? nullptr : &this->Open.back();
    if (element == 0xE000)
    {
      const bool defined = length != UndefinedLength;
      if (defined && length > this->Size - value)
      {
        this->Fail(0xFFFE, element, at, length, value);
      }
      if (defined)
      {
        this->Holds(0xFFFE, element, at, value + length);
      }
      if (top && top->What == Container::Pixels)
      {
        return value + length; // a fragment is skipped
      }
      if (top && top->What == Container::Item)
      {
        this->Refuse("item" + this->At(at) + " is in the " + this->Name(*top) +
          ", which holds data elements, not items");
      }
      this->Open.push_back({ Container::Item, 0xFFFE, element, at,
        defined ? value + length : NoElement, this->InImplicit() });
      return value;
    }
    const bool itemEnd = element == 0xE00D;
    const bool sequenceEnd = element == 0xE0DD;
    if ((itemEnd || sequenceEnd) && !top && length != 0)
    {
      // GDCM reads a stray delimiter as an element of that length (4 GB for 0xFF000000).
      this->Refuse(std::string(itemEnd ? "item" : "sequence") + " delimiter" + this->At(at) +
        " ends no item or sequence and has length " + std::to_string(length) +
        " (a delimiter's length is 0)");
    }
    if ((itemEnd || sequenceEnd) && top)
    {
      const bool ends = top->End == NoElement &&
        (itemEnd ? top->What == Container::Item : top->What != Container::Item);
      if (!ends)
      {
        this->Refuse(std::string(itemEnd ? "item" : "sequence") + " delimiter" + this->At(at) +
          " is in the " + this->Name(*top) + ", which it does not end" +
          (top->End != NoElement ? " (its length is defined)" : ""));
      }
      this->Open.pop_back();
    }
    return value;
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

  /// Hands the first bytes of an element the image readers read to `Image` (which keeps the
  /// elements it needs; most are skipped here by their group).
  void KeepImageElement(unsigned group, unsigned element, std::uint64_t value, std::uint32_t length)
  {
    if (group != 0x0002 && group != 0x0008 && group != 0x0028 && group != 0x3004)
    {
      return;
    }
    std::string bytes(std::min<std::uint32_t>(length, 64), '\0');
    this->Read(value, reinterpret_cast<unsigned char*>(bytes.data()), bytes.size());
    this->Image.Keep(group, element, bytes, length, this->Swap, this->Open.empty());
  }

  /// (0028,0002) Samples per Pixel: GDCM's PixelFormat asserts (and so aborts) on any count
  /// but 1, 3 and 4, an empty value (read as 0) included.
  void SamplesPerPixel(std::uint64_t at, std::uint64_t value, std::uint32_t length)
  {
    unsigned char v[2] = {};
    const bool read = length != UndefinedLength && length >= 2 && this->Read(value, v, 2);
    const unsigned samples = read ? this->D16(v) : 0;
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
  std::vector<Container> Open;              // the containers the walk is in, innermost last
  bool LittleFromVR16 = false; // a big endian data set read little endian from VR16From on
  DicomImageElements Image;    // what GDCM's and ITK's image readers will make of the image
};

} // namespace

void CheckDicom(const fs::path& path, std::uint64_t limit)
{
  ElementWalker(path, limit).Run();
}

} // namespace detail
} // namespace io
} // namespace lumen
