// The walk over a DICOM file's element headers that runs before GDCM (lumenDicomCheck.h): files
// built element by element, with the undefined lengths that sequences, items and encapsulated
// pixel data may have, must pass; an element, item or fragment announcing more bytes than the
// file has left must be refused naming the file and the element.
#include "lumenDicomCheck.h"
#include "lumenError.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

using namespace std::string_literals;

namespace
{
constexpr std::uint32_t Undefined = 0xFFFFFFFF;

void PutU16(std::string& out, unsigned v)
{
  out.push_back(static_cast<char>(v & 0xFF));
  out.push_back(static_cast<char>((v >> 8) & 0xFF));
}

void PutU32(std::string& out, std::uint32_t v)
{
  PutU16(out, v & 0xFFFF);
  PutU16(out, v >> 16);
}

/// An explicit VR element; OB, OW, SQ, UN and UT get the 32-bit length.
std::string Explicit(unsigned group, unsigned element, const std::string& vr,
  const std::string& value, std::uint32_t length)
{
  std::string out;
  PutU16(out, group);
  PutU16(out, element);
  out += vr;
  if (vr == "OB" || vr == "OW" || vr == "SQ" || vr == "UN" || vr == "UT")
  {
    PutU16(out, 0);
    PutU32(out, length);
  }
  else
  {
    PutU16(out, length);
  }
  return out + value;
}

std::string Explicit(
  unsigned group, unsigned element, const std::string& vr, const std::string& value)
{
  return Explicit(group, element, vr, value, static_cast<std::uint32_t>(value.size()));
}

/// An implicit VR element, an item or a delimiter (tag and 32-bit length).
std::string Implicit(
  unsigned group, unsigned element, std::uint32_t length, const std::string& value = "")
{
  std::string out;
  PutU16(out, group);
  PutU16(out, element);
  PutU32(out, length);
  return out + value;
}

/// The preamble, "DICM" and a file meta group naming `syntax`.
std::string Meta(const std::string& syntax)
{
  return std::string(128, '\0') + "DICM" + Explicit(0x0002, 0x0001, "OB", std::string("\0\1", 2)) +
    Explicit(0x0002, 0x0010, "UI", syntax);
}

const std::string ExplicitLE = std::string("1.2.840.10008.1.2.1") + '\0';
const std::string ImplicitLE = std::string("1.2.840.10008.1.2") + '\0';
const std::string DeflatedLE = "1.2.840.10008.1.2.1.99";

/// `data` compressed by zlib: raw deflate (window bits -15), as the deflated transfer syntax
/// has it, or with a gzip header and trailer (window bits 31), which GDCM reads too.
std::string Deflate(const std::string& data, int windowBits = -15)
{
  z_stream stream{};
  EXPECT_EQ(deflateInit2(&stream, 9, Z_DEFLATED, windowBits, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::vector<unsigned char> out(deflateBound(&stream, data.size()) + 32);
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  stream.avail_in = static_cast<uInt>(data.size());
  stream.next_out = out.data();
  stream.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&stream, Z_FINISH), Z_STREAM_END);
  deflateEnd(&stream);
  return std::string(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(stream.total_out));
}

/// The data set of a 3 x 4 CT slice of 16-bit signed pixels (value 10 x index - 100), explicit
/// VR little endian.
std::string CTSlice()
{
  const std::string uid = "1.2.826.0.1.3680043.2.1125.7";
  std::string pixels;
  for (int i = 0; i < 12; ++i)
  {
    PutU16(pixels, static_cast<unsigned>(10 * i - 100) & 0xFFFF);
  }
  return Explicit(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2\0"s) +
    Explicit(0x0008, 0x0018, "UI", uid + ".1.1") + Explicit(0x0008, 0x0060, "CS", "CT") +
    Explicit(0x0020, 0x000D, "UI", uid + ".1") + Explicit(0x0020, 0x000E, "UI", uid + ".2") +
    Explicit(0x0020, 0x0013, "IS", "1 ") + Explicit(0x0020, 0x0032, "DS", "-2\\-1.5\\10") +
    Explicit(0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0 ") + Explicit(0x0028, 0x0002, "US", "\1\0"s) +
    Explicit(0x0028, 0x0004, "CS", "MONOCHROME2 ") + Explicit(0x0028, 0x0010, "US", "\4\0"s) +
    Explicit(0x0028, 0x0011, "US", "\3\0"s) + Explicit(0x0028, 0x0030, "DS", "0.5\\0.5 ") +
    Explicit(0x0028, 0x0100, "US", "\x10\0"s) + Explicit(0x0028, 0x0101, "US", "\x10\0"s) +
    Explicit(0x0028, 0x0102, "US", "\x0f\0"s) + Explicit(0x0028, 0x0103, "US", "\1\0"s) +
    Explicit(0x7FE0, 0x0010, "OW", pixels);
}

/// A sequence of undefined length holding one item of undefined length, then encapsulated pixel
/// data: an empty offset table and one fragment of `fragment` announced bytes (4 present).
std::string EncapsulatedFile(std::uint32_t fragment)
{
  const std::string item = Implicit(0xFFFE, 0xE000, Undefined) +
    Explicit(0x0008, 0x1150, "UI", std::string("1.2") + '\0') + Implicit(0xFFFE, 0xE00D, 0);
  return Meta("1.2.840.10008.1.2.4.50") + Explicit(0x0008, 0x0060, "CS", "CT") +
    Explicit(0x0028, 0x0100, "US", "\x08\0"s) +
    Explicit(0x0008, 0x1140, "SQ", item + Implicit(0xFFFE, 0xE0DD, 0), Undefined) +
    Explicit(0x7FE0, 0x0010, "OB", "", Undefined) + Implicit(0xFFFE, 0xE000, 0) +
    Implicit(0xFFFE, 0xE000, fragment, "\xFF\xD8\xFF\xD9") + Implicit(0xFFFE, 0xE0DD, 0);
}

std::filesystem::path Write(
  const lumen::test::ScratchFolder& scratch, const std::string& name, const std::string& bytes)
{
  const std::filesystem::path path = scratch / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

/// The walk refuses `path` on one line naming the file and saying `why`.
void ExpectRefused(
  const std::filesystem::path& path, const std::string& why, std::uint64_t limit = 0)
{
  lumen::test::ExpectRefused([&] { lumen::io::detail::CheckDicom(path, limit); }, path, why);
}
} // namespace

TEST(DicomCheck, UndefinedLengthsOfSequencesItemsAndPixelDataPass)
{
  lumen::test::ScratchFolder scratch;
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "jpeg.dcm", EncapsulatedFile(4))));
  // Implicit VR: a sequence of defined length is entered, its item's elements checked.
  const std::string item = Implicit(0xFFFE, 0xE000, 12, Implicit(0x0008, 0x1150, 4, "1.2\0"s));
  const std::string implicit = Meta(ImplicitLE) + Implicit(0x0010, 0x0010, 4, "AB^C") +
    Implicit(0x0008, 0x1140, static_cast<std::uint32_t>(item.size()), item) +
    Implicit(0x7FE0, 0x0010, 4, "\1\0\2\0"s);
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "implicit.dcm", implicit)));
  // A bare data set, no preamble, and a file that is not DICOM at all are passed on.
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "bare.dcm",
    Implicit(0x0008, 0x0060, 2, "CT") + Implicit(0x0028, 0x0100, 2, "\x08\0"s) +
      Implicit(0x7FE0, 0x0010, 2, "ab"))));
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "notes.txt", "not DICOM\n")));
}

TEST(DicomCheck, LengthsPastTheEndOfTheFileAreRefused)
{
  lumen::test::ScratchFolder scratch;
  ExpectRefused(Write(scratch, "fragment.dcm", EncapsulatedFile(1000)),
    "element (FFFE,E000) at byte 264 announces 1000 bytes, but the file has 12 left");
  // Inside an item of undefined length.
  const std::string item = Implicit(0xFFFE, 0xE000, Undefined) +
    Explicit(0x0008, 0x1150, "UI", "1.2", 0xF000) + Implicit(0xFFFE, 0xE00D, 0);
  ExpectRefused(Write(scratch, "nested.dcm",
                  Meta(ExplicitLE) + Explicit(0x0008, 0x1140, "SQ", item, Undefined)),
    "element (0008,1150)");
  // A 16-bit length of 0xFFFF is a length, not "undefined".
  ExpectRefused(
    Write(scratch, "short.dcm", Meta(ExplicitLE) + Explicit(0x0028, 0x0010, "US", "\2\0"s, 0xFFFF)),
    "element (0028,0010) at byte 174 announces 65535 bytes");
  // GDCM asserts on these two endings: a header cut after its tag, and no data set at all.
  ExpectRefused(Write(scratch, "cut.dcm",
                  Meta(ExplicitLE) + Explicit(0x0010, 0x0010, "PN", "A^B").substr(0, 6)),
    "it ends inside the header of element (0010,0010) at byte 174");
  ExpectRefused(Write(scratch, "meta-only.dcm", Meta(ExplicitLE)),
    "the file ends inside its file meta group, at byte 174");
  // GDCM's meta group reader asserts on an unknown VR of capital letters.
  ExpectRefused(Write(scratch, "vr.dcm",
                  std::string(128, '\0') + "DICM" + Explicit(0x0002, 0x0002, "UY", "1.2\0"s) +
                    Explicit(0x0008, 0x0060, "CS", "CT")),
    "element (0002,0002) at byte 132 of the file meta group has VR 'UY'");
  // GDCM's PixelFormat asserts on more than 4 samples per pixel.
  ExpectRefused(Write(scratch, "spp.dcm",
                  Meta(ExplicitLE) + Explicit(0x0028, 0x0002, "US", "\x17\0"s) +
                    Explicit(0x7FE0, 0x0010, "OW", "\0\0"s)),
    "element (0028,0002) at byte 174 gives 23 samples per pixel");
  // GDCM's Attribute asserts when an element of the image's size is written with another VR.
  ExpectRefused(Write(scratch, "rows-ut.dcm",
                  Meta(ExplicitLE) + Explicit(0x0028, 0x0010, "UT", "\2\0"s, 2) +
                    Explicit(0x7FE0, 0x0010, "OW", "\0\0"s)),
    "element (0028,0010) at byte 174 has VR 'UT'; DICOM gives it VR 'US' (GDCM aborts on it)");
  // An element without a VR in an explicit VR data set: GDCM reads on as if such elements had
  // two VR bytes and a 16-bit length, and only when that fails as implicit VR. Read the first
  // way, (0009,0010) is 8 bytes long and an OB of 1 GB follows, which GDCM allocated; read the
  // second way, the file is whole.
  const std::string fork = Implicit(0x0009, 0x0010, 14, "") + "\x10\x00\x10\x00OB\0\0"s +
    "\0\0\0\x40\0\0"s + Explicit(0x0008, 0x0060, "CS", "CT");
  ExpectRefused(Write(scratch, "vr16.dcm", Meta(ExplicitLE) + fork),
    "element (0010,0010) at byte 182 announces 1073741824 bytes");
  // A 16-bit length past the end on that reading is where GDCM's VR16 reading stops.
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "vr16-short.dcm",
    Meta(ExplicitLE) + Implicit(0x0009, 0x0010, 14, "") + "\x11\0\x10\0xx\xff\xff"s +
      std::string(6, '\0') + Explicit(0x0008, 0x0060, "CS", "CT"))));
  // ... and on 2 samples per pixel, or none.
  ExpectRefused(Write(scratch, "spp2.dcm",
                  Meta(ExplicitLE) + Explicit(0x0028, 0x0002, "US", "\2\0"s) +
                    Explicit(0x7FE0, 0x0010, "OW", "\0\0"s)),
    "element (0028,0002) at byte 174 gives 2 samples per pixel");
  ExpectRefused(Write(scratch, "spp0.dcm",
                  Meta(ExplicitLE) + Explicit(0x0028, 0x0002, "US", "") +
                    Explicit(0x7FE0, 0x0010, "OW", "\0\0"s)),
    "element (0028,0002) at byte 174 gives no samples per pixel");
  // In the file meta group GDCM reads an element without a known VR as implicit VR.
  ExpectRefused(Write(scratch, "meta-vr.dcm",
                  std::string(128, '\0') + "DICM" + "\2\0\0\0Uw\4\0t\0\0\0"s +
                    Explicit(0x0002, 0x0010, "UI", ExplicitLE)),
    "element (0002,0000) at byte 132 announces 292693 bytes");
  // A VR of two printable characters DICOM does not define is UN to GDCM: a 32-bit length.
  ExpectRefused(Write(scratch, "vr-digits.dcm",
                  Meta(ExplicitLE) +
                    "\x31\x2e\x32\x2e"
                    "82"
                    "6."
                    "0.1."s +
                    "CT"),
    "element (2E31,2E32) at byte 174 has VR '82', which DICOM does not define; read as UN");
  // GDCM's PixmapReader asserts on a PALETTE COLOR image without its colour lookup tables (a
  // prefix of the name is taken for it).
  ExpectRefused(Write(scratch, "palette.dcm",
                  Meta(ExplicitLE) + Explicit(0x0028, 0x0004, "CS", "PALETTE COL ") +
                    Explicit(0x7FE0, 0x0010, "OW", "\0\0"s)),
    "a PALETTE COLOR image whose red lookup table is missing or not the length its descriptor "
    "(0028,1101) gives");
  std::string tables;
  for (unsigned c = 0; c < 3; ++c)
  {
    tables += Explicit(0x0028, 0x1101 + c, "US", "\4\0\0\0\x10\0"s); // 4 entries of 16 bits
  }
  for (unsigned c = 0; c < 3; ++c)
  {
    tables += Explicit(0x0028, 0x1201 + c, "OW", std::string(8, '\x7f'));
  }
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "palette-whole.dcm",
    Meta(ExplicitLE) + Explicit(0x0028, 0x0004, "CS", "PALETTE COLOR ") + tables +
      Explicit(0x7FE0, 0x0010, "OW", "\0\0"s))));
  // GDCM's ImageCodec asserts on fewer bits stored than allocated but at 8, 16 or 32 allocated.
  ExpectRefused(
    Write(scratch, "bits24.dcm",
      Meta(ExplicitLE) + Explicit(0x0028, 0x0100, "US", "\x18\0"s) +
        Explicit(0x0028, 0x0101, "US", "\x10\0"s) + Explicit(0x7FE0, 0x0010, "OW", "\0\0"s)),
    "its pixels have 24 bits allocated; GDCM reads 1, 8, 12, 16, 32 or 64");
  ExpectRefused(
    Write(scratch, "bits12-8.dcm",
      Meta(ExplicitLE) + Explicit(0x0028, 0x0100, "US", "\x0c\0"s) +
        Explicit(0x0028, 0x0101, "US", "\x08\0"s) + Explicit(0x7FE0, 0x0010, "OW", "\0\0"s)),
    "its pixels have 12 bits allocated and 8 stored");
  ExpectRefused(
    Write(scratch, "bit-signed.dcm",
      Meta(ExplicitLE) + Explicit(0x0028, 0x0100, "US", "\1\0"s) +
        Explicit(0x0028, 0x0103, "US", "\1\0"s) + Explicit(0x7FE0, 0x0010, "OW", "\0\0"s)),
    "its pixels are of 1 bit and signed");
  // Bits stored above bits allocated are read as allocated, as GDCM reads them.
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "bits-over.dcm",
    Meta(ExplicitLE) + Explicit(0x0028, 0x0100, "US", "\x0c\0"s) +
      Explicit(0x0028, 0x0101, "US", "\x10\0"s) + Explicit(0x7FE0, 0x0010, "OW", "\0\0"s))));
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "bits12.dcm",
    Meta(ExplicitLE) + Explicit(0x0028, 0x0100, "US", "\x10\0"s) +
      Explicit(0x0028, 0x0101, "US", "\x0c\0"s) + Explicit(0x7FE0, 0x0010, "OW", "\0\0"s))));
  // GDCM's ExplicitDataElement asserts on an undefined length but on SQ, UN and pixel data.
  ExpectRefused(Write(scratch, "undefined-ut.dcm",
                  Meta(ExplicitLE) + Explicit(0x0008, 0x4100, "UT", "", Undefined) +
                    Implicit(0xFFFE, 0xE0DD, 0)),
    "element (0008,4100) at byte 174 has VR 'UT' and an undefined length");
  // GDCM's PixmapReader asserts on an ACR-NEMA recognition code that is not one it knows.
  ExpectRefused(Write(scratch, "recognition.dcm",
                  Meta(ExplicitLE) + Explicit(0x0008, 0x0010, "US", "\6\0"s) +
                    Explicit(0x7FE0, 0x0010, "OW", "\0\0"s)),
    "element (0008,0010) at byte 174, the ACR-NEMA recognition code, is neither empty nor");
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "acr-nema-code.dcm",
    Meta(ExplicitLE) + Explicit(0x0008, 0x0010, "SH", "ACR-NEMA 2.0") +
      Explicit(0x0008, 0x0060, "CS", "CT"))));
  // A bare data set of one cut header (GDCM's guess of its encoding asserted on it).
  ExpectRefused(Write(scratch, "five.dcm", "\x08\0\0\0?"s),
    "it ends inside the header of element (0008,0000) at byte 0");
  // Up to 3 bytes after the data set GDCM stops at, and so does the walk.
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(
    scratch, "tail.dcm", Meta(ExplicitLE) + Explicit(0x0008, 0x0060, "CS", "CT") + "\0\0\0"s)));
  // Implicit VR: the value of a 32-bit length.
  ExpectRefused(Write(scratch, "implicit.dcm",
                  Meta(ImplicitLE) + Implicit(0x7FE0, 0x0010, 0x40000000, "\1\0"s)),
    "announces 1073741824 bytes, but the file has 2 left");
}

// A file without a preamble is walked when GDCM would read it as a bare data set, guessed from
// its first element as GDCM guesses; a file GDCM refuses on its own is left to it.
TEST(DicomCheck, BareDataSetsAreWalkedWhenGDCMWouldReadThem)
{
  lumen::test::ScratchFolder scratch;
  // A command group element with a valid VR: GDCM reads the file as explicit VR little endian
  // (and asserted on where this one led it); its OB announces more than the file holds.
  ExpectRefused(
    Write(scratch, "command.dcm",
      Explicit(0x0000, 0x0001, "OB", "", 0x00406000) + Explicit(0x0008, 0x0060, "CS", "CT")),
    "element (0000,0001) at byte 0 announces 4218880 bytes");
  // A private creator first, implicit VR.
  ExpectRefused(Write(scratch, "private.dcm", Implicit(0x0009, 0x0010, 0x1000, "GEMS")),
    "element (0009,0010) at byte 0 announces 4096 bytes");
  // ACR-NEMA big endian, explicit VR: the walk reads its lengths big endian.
  std::string bigEndian = "\x00\x08\x00\x60"
                          "CS"
                          "\x00\x02"
                          "CT"s;
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "acr-nema.dcm", bigEndian)));
  bigEndian[6] = '\x40';
  ExpectRefused(Write(scratch, "acr-nema-long.dcm", bigEndian),
    "element (0008,0060) at byte 0 announces 16386 bytes");
  // "??" is a VR to GDCM (its INVALID one): a cut header after it, and the VR itself, are refused.
  ExpectRefused(Write(scratch, "invalid-vr.dcm", "\x08\x32\0\0??"s),
    "it ends inside the header of element (3208,0000) at byte 0");
  ExpectRefused(Write(scratch, "invalid-vr-meta.dcm", Meta(ExplicitLE) + "\x08\0\x60\0??\2\0CT"s),
    "element (0008,0060) at byte 174 has VR '?"
    "?'");
  // A tag without a VR and not (0000,0000) of length 4: GDCM gives up on it cleanly, as on the
  // folder index files other systems leave beside the slices.
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(
    Write(scratch, ".DS_Store", "\0\0\0\1Bud1\0\0\x10\0"s + std::string(64, '\0'))));
}

// Sequences and items must hold exactly what their lengths say (PS3.5 7.5): where they do not,
// GDCM guesses another length ("Item length is wrong") and can assert, so the walk refuses them.
TEST(DicomCheck, ItemsAndSequencesThatDoNotHoldWhatTheyAnnounceAreRefused)
{
  lumen::test::ScratchFolder scratch;
  const std::string uid = Explicit(0x0008, 0x1150, "UI", "1.2\0"s); // 12 bytes
  const auto sequence = [](const std::string& items, std::uint32_t length = Undefined)
  {
    return Explicit(0x0008, 0x1140, "SQ", items, length) +
      (length == Undefined ? Implicit(0xFFFE, 0xE0DD, 0) : "");
  };
  // Whole: an item of defined length in a sequence of defined length, and both undefined.
  const std::string item = Implicit(0xFFFE, 0xE000, 12, uid);
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "defined.dcm",
    Meta(ExplicitLE) + sequence(item, 20) + Explicit(0x0008, 0x0060, "CS", "CT"))));
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "undefined.dcm",
    Meta(ExplicitLE) +
      sequence(Implicit(0xFFFE, 0xE000, Undefined) + uid + Implicit(0xFFFE, 0xE00D, 0)))));
  // An item of defined length too short for its element: the sequence's value starts at 186,
  // the item's at 194 and ends at 198, the element runs from 194 to 206.
  ExpectRefused(Write(scratch, "short-item.dcm",
                  Meta(ExplicitLE) + sequence(Implicit(0xFFFE, 0xE000, 4) + uid)),
    "element (0008,1150) at byte 194 runs to byte 206, past the end of the item at byte 186 that "
    "holds it (byte 198)");
  // The same in a bare data set (no preamble), which GDCM reads through its ACR-NEMA guess.
  const std::string bare =
    Explicit(0x0008, 0x0060, "CS", "CT") + sequence(Implicit(0xFFFE, 0xE000, 4) + uid);
  ExpectRefused(
    Write(scratch, "short-item-bare.dcm", bare), "element (0008,1150) at byte 30 runs to byte 42");
  // A sequence of defined length shorter than its item.
  ExpectRefused(Write(scratch, "short-sequence.dcm", Meta(ExplicitLE) + sequence(item, 8)),
    "element (FFFE,E000) at byte 186 runs to byte 206, past the end of the sequence (0008,1140) "
    "at byte 174 that holds it (byte 194)");
  // An item of defined length closed by a delimiter; an item of undefined length closed by the
  // sequence's delimiter; an element outside any item of a sequence.
  ExpectRefused(
    Write(scratch, "item-delimiter.dcm",
      Meta(ExplicitLE) + sequence(Implicit(0xFFFE, 0xE000, 20, uid + Implicit(0xFFFE, 0xE00D, 0)))),
    "item delimiter at byte 206 is in the item at byte 186, which it does not end (its length "
    "is defined)");
  ExpectRefused(Write(scratch, "open-item.dcm",
                  Meta(ExplicitLE) + sequence(Implicit(0xFFFE, 0xE000, Undefined) + uid)),
    "sequence delimiter at byte 206 is in the item at byte 186, which it does not end");
  ExpectRefused(Write(scratch, "loose.dcm", Meta(ExplicitLE) + sequence(uid)),
    "element (0008,1150) at byte 186 is in the sequence (0008,1140) at byte 174, which holds "
    "items only");
  // A file that ends inside an item of undefined length (GDCM asserts on its missing delimiter).
  ExpectRefused(Write(scratch, "cut-item.dcm",
                  Meta(ExplicitLE) + Explicit(0x0008, 0x1140, "SQ", "", Undefined) +
                    Implicit(0xFFFE, 0xE000, Undefined) + uid),
    "it ends inside the item at byte 186, before its delimiter");
  // An item of undefined length left open when the item of defined length around it ends.
  const std::string inner =
    Explicit(0x0008, 0x1199, "SQ", "", Undefined) + Implicit(0xFFFE, 0xE000, Undefined) + uid;
  ExpectRefused(
    Write(scratch, "unclosed.dcm",
      Meta(ExplicitLE) +
        sequence(Implicit(0xFFFE, 0xE000, static_cast<std::uint32_t>(inner.size()), inner))),
    "the item at byte 186 ends at byte 226 inside the item at byte 206, which has no delimiter "
    "before it");
  // Pixel data as a sequence, or as UN of undefined length (GDCM's explicit/implicit reader
  // asserts on both).
  ExpectRefused(
    Write(scratch, "pixel-sq.dcm", Meta(ExplicitLE) + Explicit(0x7FE0, 0x0010, "SQ", "", 0)),
    "its pixel data (7FE0,0010) at byte 174 has VR 'SQ'; pixel data is OB or OW");
  ExpectRefused(Write(scratch, "pixel-un.dcm",
                  Meta(ExplicitLE) + Explicit(0x7FE0, 0x0010, "UN", "", Undefined) +
                    Implicit(0xFFFE, 0xE000, 0) + Implicit(0xFFFE, 0xE0DD, 0)),
    "its pixel data (7FE0,0010) at byte 174 has VR 'UN' (UN to GDCM) and an undefined length");
  // A sequence of VR UN and undefined length holds an implicit VR data set (CP-246).
  const std::string un = Explicit(0x0009, 0x1010, "UN", "", Undefined) +
    Implicit(0xFFFE, 0xE000, Undefined) + Implicit(0x0009, 0x1011, 4, "1234") +
    Implicit(0xFFFE, 0xE00D, 0) + Implicit(0xFFFE, 0xE0DD, 0);
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(
    Write(scratch, "un.dcm", Meta(ExplicitLE) + un + Explicit(0x0008, 0x0060, "CS", "CT"))));
}

// The pixel data GDCM's RAW codec and ITK's reader copy: Bits Allocated must be there, and the
// pixel data must hold what the image's size needs (12-bit pixels exactly what they unpack to).
TEST(DicomCheck, PixelDataShorterThanTheImageOrWithoutBitsAllocatedIsRefused)
{
  lumen::test::ScratchFolder scratch;
  const auto image = [](const std::string& bits, const std::string& pixels)
  {
    return Meta(ExplicitLE) + Explicit(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2\0"s) +
      Explicit(0x0028, 0x0002, "US", "\1\0"s) + Explicit(0x0028, 0x0010, "US", "\2\0"s) +
      Explicit(0x0028, 0x0011, "US", "\3\0"s) + bits + Explicit(0x7FE0, 0x0010, "OW", pixels);
  };
  const std::string sixteen = Explicit(0x0028, 0x0100, "US", "\x10\0"s);
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(
    Write(scratch, "whole.dcm", image(sixteen, std::string(12, '\0')))));
  ExpectRefused(Write(scratch, "short.dcm", image(sixteen, std::string(10, '\0'))),
    "its pixel data holds 10 bytes, but 2 x 3 x 1 frame(s) x 1 sample(s) at 16 bits need 12");
  ExpectRefused(Write(scratch, "no-bits.dcm", image("", std::string(12, '\0'))),
    "it has pixel data but no Bits Allocated (0028,0100)");
  // 12-bit pixels: 6 of them pack into 9 bytes.
  const std::string twelve = Explicit(0x0028, 0x0100, "US", "\x0c\0"s);
  ExpectRefused(Write(scratch, "twelve.dcm", image(twelve, std::string(12, '\0'))),
    "its 12-bit pixel data holds 12 bytes, and 2 x 3 x 1 frame(s) x 1 sample(s) at 12 bits pack "
    "into 9");
}

// GDCM reads an RT Dose's spacing between frames from its Grid Frame Offset Vector with its Number
// of Frames, and asserts when that is missing or the vector holds one offset (as in real RT Doses
// of one frame).
TEST(DicomCheck, RTDoseWithoutWhatGDCMReadsItsFrameSpacingWithIsRefused)
{
  lumen::test::ScratchFolder scratch;
  const std::string dose = Meta(ExplicitLE) +
    Explicit(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.481.2\0"s) +
    Explicit(0x0008, 0x0060, "CS", "RTDOSE");
  const std::string offsets = Explicit(0x3004, 0x000C, "DS", "0\\5 ");
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(
    Write(scratch, "dose.dcm", dose + Explicit(0x0028, 0x0008, "IS", "2 ") + offsets)));
  ExpectRefused(Write(scratch, "no-frames.dcm", dose + offsets),
    "an RT Dose with a Grid Frame Offset Vector (3004,000C) but no Number of Frames (0028,0008)");
  ExpectRefused(
    Write(scratch, "one-offset.dcm",
      dose + Explicit(0x0028, 0x0008, "IS", "1 ") + Explicit(0x3004, 0x000C, "DS", "0 ")),
    "an RT Dose whose Grid Frame Offset Vector (3004,000C) holds one offset");
  // Another storage class does not read it.
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(Write(scratch, "ct.dcm",
    Meta(ExplicitLE) + Explicit(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2\0"s) + offsets)));
}

namespace
{
/// The preamble, "DICM" and a whole file meta group (its group length first, the CT image
/// storage class and the SOP instance of CTSlice) naming `syntax`.
std::string ImageMeta(const std::string& syntax)
{
  const std::string group = Explicit(0x0002, 0x0001, "OB", std::string("\0\1", 2)) +
    Explicit(0x0002, 0x0002, "UI", "1.2.840.10008.5.1.4.1.1.2\0"s) +
    Explicit(0x0002, 0x0003, "UI", "1.2.826.0.1.3680043.2.1125.7.1.1") +
    Explicit(0x0002, 0x0010, "UI", syntax);
  std::string length;
  PutU32(length, static_cast<std::uint32_t>(group.size()));
  return std::string(128, '\0') + "DICM" + Explicit(0x0002, 0x0000, "UL", length) + group;
}

/// A folder holding one file, `bytes`, as a DICOM series of one slice.
std::filesystem::path Series(
  const lumen::test::ScratchFolder& scratch, const std::string& name, const std::string& bytes)
{
  std::filesystem::create_directories(scratch / name);
  std::ofstream(scratch / name / "slice.dcm", std::ios::binary) << bytes;
  return scratch / name;
}
} // namespace

// The deflated transfer syntax: the data set after the file meta group is a raw deflate stream,
// which the walk inflates (as GDCM does) and walks as explicit VR little endian.
TEST(DicomCheck, DeflatedDataSetIsInflatedAndLoads)
{
  lumen::test::ScratchFolder scratch;
  const std::filesystem::path folder =
    Series(scratch, "deflated", ImageMeta(DeflatedLE) + Deflate(CTSlice()));
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(folder / "slice.dcm"));
  vtkSmartPointer<vtkImageData> image = lumen::io::ReadVolume(folder);
  ASSERT_EQ(image->GetDimensions()[0], 3);
  ASSERT_EQ(image->GetDimensions()[1], 4);
  ASSERT_EQ(image->GetDimensions()[2], 1);
  EXPECT_DOUBLE_EQ(image->GetScalarComponentAsDouble(0, 0, 0, 0), -100.0);
  EXPECT_DOUBLE_EQ(image->GetScalarComponentAsDouble(2, 3, 0, 0), 10.0);
  // GDCM skips a gzip header before the stream and ignores what follows the stream's end.
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(
    Write(scratch, "gzip.dcm", ImageMeta(DeflatedLE) + Deflate(CTSlice(), 31))));
  EXPECT_EQ(
    lumen::io::ReadVolume(Series(scratch, "gzip", ImageMeta(DeflatedLE) + Deflate(CTSlice(), 31)))
      ->GetNumberOfPoints(),
    12);
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(
    Write(scratch, "tail.dcm", ImageMeta(DeflatedLE) + Deflate(CTSlice()) + "trailing bytes")));
  // GDCM reads a deflated data set as explicit VR only and stops at an element without a VR
  // (which it refuses cleanly): the walk stops there too, where in an explicit VR data set it
  // reads on as GDCM's VR16 and implicit VR fallbacks do (vr16.dcm above).
  const std::string fork = Implicit(0x0009, 0x0010, 14, "") + "\x10\x00\x10\x00OB\0\0"s +
    "\0\0\0\x40\0\0"s + Explicit(0x0008, 0x0060, "CS", "CT");
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(
    Write(scratch, "deflated-vr16.dcm", Meta(DeflatedLE) + Deflate(fork))));
}

// Each kind of element-level damage the walk refuses in an explicit VR data set, hidden in a
// deflated one, is refused the same way, at its byte of the inflated data set.
TEST(DicomCheck, DamageInADeflatedDataSetIsRefusedAsInAPlainOne)
{
  lumen::test::ScratchFolder scratch;
  const std::string item = Implicit(0xFFFE, 0xE000, Undefined) +
    Explicit(0x0008, 0x1150, "UI", "1.2", 0xF000) + Implicit(0xFFFE, 0xE00D, 0);
  struct Case
  {
    const char* Name;
    std::string DataSet;
    std::string Plain;    // what the walk says of it in an explicit VR data set
    std::string Deflated; // and in a deflated one
  };
  const Case cases[] = {
    { "long", Explicit(0x0028, 0x0010, "US", "\2\0"s, 0xFFFF),
      "element (0028,0010) at byte 174 announces 65535 bytes, but the file has 2 left",
      "element (0028,0010) at byte 0 of the inflated data set announces 65535 bytes, but the "
      "inflated data set has 2 left" },
    { "nested", Explicit(0x0008, 0x1140, "SQ", item, Undefined),
      "element (0008,1150) at byte 194 announces 61440 bytes",
      "element (0008,1150) at byte 20 of the inflated data set announces 61440 bytes" },
    { "cut",
      Explicit(0x0008, 0x0060, "CS", "CT") + Explicit(0x0010, 0x0010, "PN", "A^B").substr(0, 6),
      "it ends inside the header of element (0010,0010) at byte 184",
      "its inflated data set ends inside the header of element (0010,0010) at byte 10 of the "
      "inflated data set" },
    { "spp", Explicit(0x0028, 0x0002, "US", "\x17\0"s) + Explicit(0x7FE0, 0x0010, "OW", "\0\0"s),
      "element (0028,0002) at byte 174 gives 23 samples per pixel",
      "element (0028,0002) at byte 0 of the inflated data set gives 23 samples per pixel" },
    { "rows-ut", Explicit(0x0028, 0x0010, "UT", "\2\0"s, 2),
      "element (0028,0010) at byte 174 has VR 'UT'; DICOM gives it VR 'US'",
      "element (0028,0010) at byte 0 of the inflated data set has VR 'UT'; DICOM gives it VR "
      "'US'" },
    { "undefined-ut", Explicit(0x0008, 0x4100, "UT", "", Undefined) + Implicit(0xFFFE, 0xE0DD, 0),
      "element (0008,4100) at byte 174 has VR 'UT' and an undefined length",
      "element (0008,4100) at byte 0 of the inflated data set has VR 'UT' and an undefined "
      "length" },
    { "vr-digits",
      "\x31\x2e\x32\x2e"
      "82"
      "6."
      "0.1."s +
        "CT",
      "element (2E31,2E32) at byte 174 has VR '82', which DICOM does not define; read as UN",
      "element (2E31,2E32) at byte 0 of the inflated data set has VR '82', which DICOM does not "
      "define; read as UN" },
    { "bits24", Explicit(0x0028, 0x0100, "US", "\x18\0"s) + Explicit(0x7FE0, 0x0010, "OW", "\0\0"s),
      "its pixels have 24 bits allocated", "its pixels have 24 bits allocated" },
    { "palette",
      Explicit(0x0028, 0x0004, "CS", "PALETTE COLOR ") + Explicit(0x7FE0, 0x0010, "OW", "\0\0"s),
      "a PALETTE COLOR image whose red lookup table is missing",
      "a PALETTE COLOR image whose red lookup table is missing" },
    { "recognition", Explicit(0x0008, 0x0010, "US", "\6\0"s),
      "element (0008,0010) at byte 174, the ACR-NEMA recognition code, is neither",
      "element (0008,0010) at byte 0 of the inflated data set, the ACR-NEMA recognition code, is "
      "neither" },
  };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.Name);
    ExpectRefused(
      Write(scratch, std::string(c.Name) + ".dcm", Meta(ExplicitLE) + c.DataSet), c.Plain);
    ExpectRefused(
      Write(scratch, std::string(c.Name) + "-deflated.dcm", Meta(DeflatedLE) + Deflate(c.DataSet)),
      c.Deflated);
  }
  // GDCM takes (00FF,4AA5) for pixel data up to the end of the file, which it finds by seeking:
  // it cannot in a deflated data set, and aborts.
  const std::string pixels =
    Explicit(0x0008, 0x0060, "CS", "CT") + "\xff\x00\xa5\x4aOB\0\0"s + "\4\0\0\0\1\2\3\4"s;
  EXPECT_NO_THROW(
    lumen::io::detail::CheckDicom(Write(scratch, "digitex.dcm", Meta(ExplicitLE) + pixels)));
  ExpectRefused(Write(scratch, "digitex-deflated.dcm", Meta(DeflatedLE) + Deflate(pixels)),
    "element (00FF,4AA5) at byte 10 of the inflated data set, which GDCM reads as pixel data");
}

// The deflate stream itself: corrupt, cut short, or inflating past the memory the read may take
// (a deflate bomb), each refused in one line naming the file before GDCM reads it.
TEST(DicomCheck, CorruptCutOrHugeDeflateStreamsAreRefused)
{
  lumen::test::ScratchFolder scratch;
  const std::string meta = ImageMeta(DeflatedLE);
  const std::string at = "its deflated data set at byte " + std::to_string(meta.size());
  const std::string stream = Deflate(CTSlice());
  // 0xFF starts a block of the reserved type 3.
  ExpectRefused(Write(scratch, "corrupt.dcm", meta + "\xff"s + stream.substr(1)),
    at + " is not a valid deflate stream: invalid block type after 1 bytes");
  ExpectRefused(Write(scratch, "cut.dcm", meta + stream.substr(0, stream.size() - 3)),
    at + " ends after " + std::to_string(stream.size() - 3) +
      " bytes, before its deflate stream does");
  // 2 MB of zeros in a private OB element deflate to about 2 KB.
  const std::string bomb =
    Deflate(CTSlice().substr(0, 20) + Explicit(0x0009, 0x1010, "OB", std::string(2 << 20, '\0')));
  EXPECT_LT(bomb.size(), 4096u);
  ExpectRefused(Write(scratch, "bomb.dcm", meta + bomb),
    at + " inflates to more than 1048576 bytes, the memory limit of the read", 1 << 20);
  EXPECT_NO_THROW(lumen::io::detail::CheckDicom(scratch / "bomb.dcm", 3 << 20));
  lumen::io::VolumeReadOptions options;
  options.MemoryLimit = 1 << 20;
  const std::filesystem::path folder = Series(scratch, "bomb", meta + bomb);
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(folder, options); }, folder / "slice.dcm",
    "inflates to more than 1048576 bytes");
  // A gzip header GDCM would skip but then not inflate after, and one the file ends inside.
  std::string gzip = Deflate(CTSlice(), 31);
  gzip[2] = 7;
  ExpectRefused(Write(scratch, "gzip-method.dcm", meta + gzip),
    at + " starts with a gzip header of method 7 and flags 0");
  ExpectRefused(Write(scratch, "gzip-cut.dcm", meta + "\x1f\x8b\x08\x08"s + "name-without-end"),
    "the file ends inside the gzip header of its deflated data set");
}
